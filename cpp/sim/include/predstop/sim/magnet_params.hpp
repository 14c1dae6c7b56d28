#pragma once
//! \file magnet_params.hpp
//! Configuration of the magnet sensor path (eq. 11: B(θ) = B0·sin(θ + φ)): the
//! field model and its distortions or field table, the front end (field noise, ADC, channel
//! skew), a magnet-loss event, and how the decoder in the loop is calibrated. SensorParams::model
//! selects the model; these fields are used (and validated) only when it is not Ideal.
//!
//! Harmonic model, per channel the same waveform w(ψ) = cos ψ + Σ_{k=2..4} h_k cos kψ:
//!   bx = B0·(o_x + w(θ_x))
//!   by = B0·(o_y + (1 + g)·w(θ_y + δ − π/2))      (w(ψ − π/2) = sin ψ for an ideal waveform)
//! with offsets o, gain mismatch g, non-orthogonality δ (by leads bx by 90° + δ), harmonics h_k —
//! the sensor model the decoder's calibration inverts (magnet_decoder.hpp). Offsets 1 % → 0.57°
//! 1st-harmonic angle error, gain 1 % → 0.29° 2nd, h3 1 % → 0.57° 4th.
//! Table model: bx(θ), by(θ) over one turn (e.g. from magpylib), periodic cubic interpolation;
//! the table is the field as read, the harmonic model's distortions do not apply to it.
//! One channel (eq. 11): the x channel only, mounted so that it reads B0·sin(θ + φ):
//! bx = B0·(o_x + w(θ + φ − π/2)), or the table's bx at θ + φ − π/2; by is not converted.

#include <cstdint>
#include <string>
#include <vector>

#include "predstop/magnet_decoder.hpp"
#include "predstop/sim/paper.hpp"

namespace predstop::sim {

//! Which sensor model produces the measured angle.
enum class SensorModel : std::uint8_t {
  Ideal = 0,  //!< AngleSensor: delayed true angle + noise, quantized per revolution
  Harmonic,   //!< field channels from the harmonic model above, decoded by MagnetDecoder
  Table,      //!< field channels interpolated from a field table, decoded by MagnetDecoder
};

//! Where the decoder's calibration comes from.
enum class CalibrationSource : std::uint8_t {
  None = 0,  //!< nominal: zero offsets, unit gain ratio, no phase or harmonics, amplitude B0
  Fit,       //!< fitted at setup by calibrate() from a slow turn of the same sensor model
  Given,     //!< MagnetSensorParams::calibration as given
};

struct MagnetSensorParams {
  int channels{2};  //!< 2: the (bx, by) pair, atan2; 1: bx only, asin on eq. 11's monotonic branch

  // --- harmonic model ---------------------------------------------------------------------------
  //! B0 [T]; for the table model the nominal amplitude is the table's own (√2 × rms of bx).
  double amplitude_t{paper::magnet_amplitude_t};
  double offset_x_rel{0.0};       //!< o_x, bx offset [fraction of B0]
  double offset_y_rel{0.0};       //!< o_y, by offset [fraction of B0]
  double gain_mismatch_rel{0.0};  //!< g, by amplitude / bx amplitude − 1 [1], > −1
  double phase_error_rad{0.0};    //!< δ, non-orthogonality: by leads bx by 90° + δ [rad]
  double harmonic2_rel{0.0};      //!< h2, 2nd harmonic of each channel's waveform [fraction]
  double harmonic3_rel{0.0};      //!< h3, 3rd harmonic [fraction]
  double harmonic4_rel{0.0};      //!< h4, 4th harmonic [fraction]
  //! φ of eq. 11 with one channel [rad] (the decoder knows it: it is the mounting angle).
  double single_channel_phase_rad{paper::magnet_single_channel_phase_rad};

  // --- table model ------------------------------------------------------------------------------
  //! Shaft angles of the table [rad]: >= 4, strictly increasing, spanning less than one turn
  //! (the table is periodic: after the last entry comes the first, one turn later).
  std::vector<double> table_angle_rad{};
  std::vector<double> table_bx_t{};  //!< bx at each angle [T]
  std::vector<double> table_by_t{};  //!< by at each angle [T]

  // --- front end --------------------------------------------------------------------------------
  double field_noise_rms_t{paper::magnet_field_noise_rms_t};  //!< white noise per channel [T]
  int adc_bits{paper::magnet_adc_bits};  //!< ADC resolution per channel [bit]; 0 = no ADC
  double adc_full_scale_t{paper::magnet_adc_full_scale_t};  //!< ADC range ±full scale [T]
  //! Two channels: by is converted skew_s after bx [s] (bx at t − latency − skew, by at
  //! t − latency); 0 = simultaneous sampling.
  double skew_s{0.0};
  //! The magnet's field is 0 for every reading converted at or after this instant [s] (sensor
  //! offsets and noise remain); negative = never.
  double field_loss_time_s{-1.0};

  // --- decoder in the loop ----------------------------------------------------------------------
  CalibrationSource calibration_source{CalibrationSource::None};
  MagnetCalibration<double> calibration{};  //!< used when calibration_source = Given
  //! Readings of the calibration turn (calibration_source = Fit), evenly spread over one turn.
  int calibration_samples{paper::magnet_calibration_samples};
  //! Two channels: |B| below field_low_rel × amplitude flags FieldLow (magnet lost) [1].
  double field_low_rel{MagnetDecoderParams<double>{}.field_low};
  //! Two channels: |B| above field_high_rel × amplitude flags FieldHigh [1].
  double field_high_rel{MagnetDecoderParams<double>{}.field_high};
  //! One channel: usable |θ + φ| [rad], <= π/2; readings beyond it flag OutOfRange.
  double single_channel_range_rad{MagnetDecoderParams<double>{}.single_channel_range};
};

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …". Checks the fields of
//! `model` (the table arrays only for Table); nothing for Ideal.
void validate(const MagnetSensorParams& params, SensorModel model,
              const std::string& prefix = "sensor.magnet");

}  // namespace predstop::sim
