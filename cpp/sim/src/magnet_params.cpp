// Validation of the magnet sensor path's configuration; see magnet_params.hpp.
#include "predstop/sim/magnet_params.hpp"

#include <cmath>
#include <cstddef>

#include "check.hpp"

namespace predstop::sim {

namespace {

constexpr double kHalfPi = 1.57079632679489661923;
constexpr double kTwoPi = 6.283185307179586476925286766559;

void validate_harmonic(const MagnetSensorParams& p, const std::string& prefix) {
  check::positive(p.amplitude_t, prefix, "amplitude_t", "T");
  check::finite(p.offset_x_rel, prefix, "offset_x_rel", "fraction of amplitude");
  check::finite(p.offset_y_rel, prefix, "offset_y_rel", "fraction of amplitude");
  if (!(std::isfinite(p.gain_mismatch_rel) && p.gain_mismatch_rel > -1.0))
    check::fail(prefix, "gain_mismatch_rel", "must be finite and > -1 [1]");
  if (!(std::isfinite(p.phase_error_rad) && std::abs(p.phase_error_rad) < kHalfPi))
    check::fail(prefix, "phase_error_rad", "must be finite with |phase_error_rad| < pi/2 [rad]");
  check::finite(p.harmonic2_rel, prefix, "harmonic2_rel", "fraction of amplitude");
  check::finite(p.harmonic3_rel, prefix, "harmonic3_rel", "fraction of amplitude");
  check::finite(p.harmonic4_rel, prefix, "harmonic4_rel", "fraction of amplitude");
}

void validate_table(const MagnetSensorParams& p, const std::string& prefix) {
  const std::size_t n = p.table_angle_rad.size();
  if (n < 4) check::fail(prefix, "table_angle_rad", "needs at least 4 entries [rad]");
  if (p.table_bx_t.size() != n)
    check::fail(prefix, "table_bx_t", "must have as many entries as table_angle_rad [T]");
  if (p.table_by_t.size() != n)
    check::fail(prefix, "table_by_t", "must have as many entries as table_angle_rad [T]");
  for (std::size_t i = 0; i < n; ++i) {
    check::finite(p.table_angle_rad[i], prefix, "table_angle_rad", "rad");
    check::finite(p.table_bx_t[i], prefix, "table_bx_t", "T");
    check::finite(p.table_by_t[i], prefix, "table_by_t", "T");
    if (i > 0 && !(p.table_angle_rad[i] > p.table_angle_rad[i - 1]))
      check::fail(prefix, "table_angle_rad", "must be strictly increasing [rad]");
  }
  if (!(p.table_angle_rad[n - 1] - p.table_angle_rad[0] < kTwoPi))
    check::fail(prefix, "table_angle_rad", "must span less than one turn (periodic table) [rad]");
  double sum2 = 0.0;
  for (const double bx : p.table_bx_t) sum2 += bx * bx;
  if (!(sum2 > 0.0)) check::fail(prefix, "table_bx_t", "must not be all zero [T]");
}

}  // namespace

void validate(const MagnetSensorParams& p, SensorModel model, const std::string& prefix) {
  if (model == SensorModel::Ideal) return;
  if (p.channels != 1 && p.channels != 2) check::fail(prefix, "channels", "must be 1 or 2");
  if (model == SensorModel::Harmonic) validate_harmonic(p, prefix);
  if (model == SensorModel::Table) validate_table(p, prefix);
  check::finite(p.single_channel_phase_rad, prefix, "single_channel_phase_rad", "rad");
  check::non_negative(p.field_noise_rms_t, prefix, "field_noise_rms_t", "T");
  if (p.adc_bits < 0 || p.adc_bits > 32)
    check::fail(prefix, "adc_bits", "must be in [0, 32] (0 = no ADC) [bit]");
  check::positive(p.adc_full_scale_t, prefix, "adc_full_scale_t", "T");
  check::non_negative(p.skew_s, prefix, "skew_s", "s");
  check::finite(p.field_loss_time_s, prefix, "field_loss_time_s", "s (negative = never)");
  switch (p.calibration_source) {
    case CalibrationSource::None: break;
    case CalibrationSource::Fit:
      if (p.channels != 2)
        check::fail(prefix, "calibration_source",
                    "'fit' needs channels = 2 (calibrate() fits the two-channel ellipse); use "
                    "'none' or 'given'");
      if (p.calibration_samples < 64 || p.calibration_samples > 1000000)
        check::fail(prefix, "calibration_samples", "must be in [64, 1e6] [samples per turn]");
      break;
    case CalibrationSource::Given:
      if (const Status s = predstop::validate(p.calibration); s != Status::Ok)
        throw ConfigError(prefix, s);
      break;
    default: check::fail(prefix, "calibration_source", "unknown calibration source");
  }
  if (!(std::isfinite(p.field_low_rel) && p.field_low_rel >= 0.0 && p.field_low_rel < 1.0))
    check::fail(prefix, "field_low_rel", "must be in [0, 1) [fraction of amplitude]");
  if (!(std::isfinite(p.field_high_rel) && p.field_high_rel > 1.0))
    check::fail(prefix, "field_high_rel", "must be finite and > 1 [fraction of amplitude]");
  if (!(std::isfinite(p.single_channel_range_rad) && p.single_channel_range_rad > 0.0 &&
        p.single_channel_range_rad <= kHalfPi))
    check::fail(prefix, "single_channel_range_rad", "must be in (0, pi/2] [rad]");
}

}  // namespace predstop::sim
