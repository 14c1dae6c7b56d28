#pragma once
//! \file magnet_decoding.hpp
//! Setup of the decoder in the loop (docs/design.md §3: decoder.decode(bx, by) → θ_meas, flags): its
//! calibration per MagnetSensorParams::calibration_source and its parameters.
//!   none  — the nominal calibration: zero offsets, unit gain ratio, no phase error, no
//!           harmonics, amplitude = MagnetField::nominal_amplitude(); the sensor's distortions
//!           go uncorrected
//!   fit   — an end-of-line calibration on a bench: one slow turn of the same sensor (same field
//!           model, white field noise and ADC; a shaft at rest at each of calibration_samples
//!           angles evenly spread over the turn, so skew, latency, colored noise and spikes play
//!           no part, and the magnet is present) whose reference angle the bench knows (a
//!           stepper's commanded angle or a reference encoder); predstop::calibrate() fits the
//!           ellipse (offsets, gain ratio, non-orthogonality), the Fourier error table and the
//!           zero (angle_offset) against that reference. The readings have their own random
//!           sequence, derived from the run's seed, so they do not shift the run's noise.
//!   given — MagnetSensorParams::calibration as given
//! Decoder parameters: two-channel or single-channel mode from `channels`, the field band and
//! the single-channel phase/range of MagnetSensorParams.

#include <cstdint>

#include "predstop/calibration.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/sim/sensor.hpp"

namespace predstop::sim {

//! The decoder calibration of a magnet `params` (validated; model not Ideal); for `fit`, the
//! fitted calibration with its residual over the turn. Throws ConfigError
//! "sensor.magnet.calibration_source: …" when the fit fails. Allocates (setup only).
CalibrationFit<double> magnet_calibration(const SensorParams& params, double sample_period_s,
                                          std::uint64_t seed);

//! MagnetDecoderParams for a magnet `params` (validated) and the calibration in use.
MagnetDecoderParams<double> magnet_decoder_params(const SensorParams& params,
                                                  const MagnetCalibration<double>& calibration);

}  // namespace predstop::sim
