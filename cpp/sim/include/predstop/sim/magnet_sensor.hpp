#pragma once
//! \file magnet_sensor.hpp
//! The magnet sensor of the closed loop (docs/design.md §3: sensor.sample(θ_true(t_k − latency)) →
//! raw field (bx, by) + noise + quantization), the field-producing counterpart of AngleSensor
//! behind the same record()/measure() pair. At sample time t:
//!   θ_x = θ_true(t − latency − skew), θ_y = θ_true(t − latency)  (one channel: no skew)
//!   d = colored noise + spike (AngleDisturbance), angle-equivalent: both channels are taken at
//!       θ + d, which rotates the field vector without changing |B| (drift and EMI that mimic
//!       motion; the decoder cannot flag them, the observer's outlier gate can reject spikes)
//!   (bx, by) = MagnetField::channels(θ_x + d, θ_y + d, s), s = 0 once t − latency >=
//!       field_loss_time_s (the magnet lost; sensor offsets and noise remain), else 1
//!   each channel + white field noise (field_noise_rms_t), then the ADC: clipped to ±full scale,
//!       rounded to 2·full_scale/2^bits (mid-tread, two's-complement code range)
//! The ideal sensor's white_noise_rms_rad and resolution_bits do not apply; latency and the
//! colored/spike parameters of SensorParams do. Every sample draws three normals and two
//! uniforms whatever the parameters: deterministic from the seed.

#include <cstdint>

#include "predstop/sim/angle_disturbance.hpp"
#include "predstop/sim/delay_line.hpp"
#include "predstop/sim/magnet_field.hpp"
#include "predstop/sim/noise.hpp"
#include "predstop/sim/sensor.hpp"

namespace predstop::sim {

class MagnetSensor {
 public:
  //! Validates `params` (prefix "sensor"; model must not be Ideal), builds the field model and
  //! sizes the history for latency + skew at the sample period (allocates).
  MagnetSensor(const SensorParams& params, double sample_period_s, std::uint64_t seed);

  //! Forget the history, restart the random sequence from `seed`.
  void reset(std::uint64_t seed) noexcept;
  //! Record the true shaft state at time t (once per sample, increasing t).
  void record(double t, double angle, double speed) noexcept;
  //! The converted channels at sample time t [T] (see the file comment).
  FieldPair measure(double t) noexcept;
  //! One conversion at shaft angle θ [rad] of a shaft at rest, field present, no angle-equivalent
  //! disturbance: field model + white field noise + ADC (the calibration turn; draws 2 normals).
  FieldPair convert_at(double theta) noexcept;

 private:
  FieldPair front_end(FieldPair f, double n_x, double n_y) const noexcept;
  double adc(double value) const noexcept;

  DelayLine history_;  // first: its size is computed after validating the parameters
  MagnetField field_;
  bool two_channels_;
  double latency_s_;
  double skew_s_;             // 0 with one channel
  double field_loss_time_s_;  // negative = never
  double noise_rms_t_;
  double lsb_{0.0};       // 2·full_scale / 2^bits, 0 = no ADC
  double code_max_{0.0};  // 2^(bits−1) − 1
  AngleDisturbance disturbance_;
  NormalSource random_;
};

}  // namespace predstop::sim
