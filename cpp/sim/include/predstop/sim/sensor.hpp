#pragma once
//! \file sensor.hpp
//! The sensor configuration and the ideal angle sensor of the closed loop (docs/design.md §3:
//! sensor.sample(θ_true(t_k − latency))): true angle delayed by the latency, plus white Gaussian
//! noise, colored noise and rare spikes (angle_disturbance.hpp), then quantized to N bits per
//! revolution. The output is the unwrapped measured angle the observer consumes.
//! SensorParams::model selects this ideal model or the magnet path (magnet_sensor.hpp: field
//! channels from the same delayed true angle, decoded by MagnetDecoder in the engine), which
//! shares the latency, colored-noise and spike fields and has its own in SensorParams::magnet.
//!
//! Every sample draws the same four random numbers whatever the parameters, so changing one noise
//! level leaves the other noise sequences unchanged.

#include <cstdint>
#include <string>

#include "predstop/sim/angle_disturbance.hpp"
#include "predstop/sim/delay_line.hpp"
#include "predstop/sim/magnet_params.hpp"
#include "predstop/sim/noise.hpp"
#include "predstop/sim/paper.hpp"

namespace predstop::sim {

struct SensorParams {
  double latency_s{paper::sensor_latency_s};                        //!< measurement age [s]
  double white_noise_rms_rad{paper::sensor_white_noise_rms_rad};    //!< white noise rms [rad]
  double colored_noise_rms_rad{paper::sensor_colored_noise_rms_rad};  //!< Gauss–Markov rms [rad]
  double colored_noise_time_s{paper::sensor_colored_noise_time_s};  //!< correlation time τ_c [s]
  double spike_probability{paper::sensor_spike_probability};        //!< per sample, in [0, 1]
  double spike_amplitude_rad{paper::sensor_spike_amplitude_rad};    //!< ± spike size [rad]
  int resolution_bits{paper::sensor_resolution_bits};  //!< counts/rev = 2^bits; 0 = no quantizing
  SensorModel model{SensorModel::Ideal};  //!< ideal angle sensor or a magnet field model
  MagnetSensorParams magnet{};            //!< the magnet path (model = Harmonic or Table)
};

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …" (the magnet fields as
//! "<prefix>.magnet.<field>: …", checked only for a magnet model).
void validate(const SensorParams& params, const std::string& prefix = "sensor");

class AngleSensor {
 public:
  //! Validates and sizes the history for `latency_s` at the sample period (allocates). The ideal
  //! model whatever SensorParams::model says.
  AngleSensor(const SensorParams& params, double sample_period_s, std::uint64_t seed);

  //! Forget the history, restart the random sequence from `seed`, draw the colored noise's initial
  //! value from its stationary distribution.
  void reset(std::uint64_t seed) noexcept;
  //! Record the true shaft state at time t (once per sample, increasing t).
  void record(double t, double angle, double speed) noexcept;
  //! Measured angle at sample time t: θ_true(t − latency) + noise, quantized [rad].
  double measure(double t) noexcept;

 private:
  double latency_s_;
  double white_noise_rms_rad_;
  double quantum_rad_{0.0};  // 2π / 2^bits, 0 = ideal
  AngleDisturbance disturbance_;
  DelayLine history_;
  NormalSource random_;
};

}  // namespace predstop::sim
