// The closed loop of `paper` through the magnet path (field channels → MagnetDecoder → observer):
// calibrated distortions keep the predictive stop within ±0.5°, uncalibrated ones do not; a
// field table; the ramp stop; magnet loss → fault and brake at once; spikes rejected by the
// observer's gate; no NaN in the log; determinism.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdint>
#include <cstring>
#include <string>
#include <vector>

#include "predstop/magnet_decoder.hpp"
#include "predstop/sim/experiment.hpp"

namespace ps = predstop::sim;

namespace {

constexpr double kPi = 3.14159265358979323846;
constexpr double kDeg = kPi / 180.0;

// `paper` with the two-channel magnet path and the distortions of a cheap sensor: 1 % offsets,
// 2 % gain mismatch, 1° non-orthogonality, 1 % 3rd harmonic.
ps::ExperimentConfig distorted(ps::CalibrationSource source, std::uint64_t seed = 1) {
  ps::ExperimentConfig c;
  c.simulation.seed = seed;
  c.sensor.model = ps::SensorModel::Harmonic;
  ps::MagnetSensorParams& m = c.sensor.magnet;
  m.offset_x_rel = 0.01;
  m.offset_y_rel = 0.01;
  m.gain_mismatch_rel = 0.02;
  m.phase_error_rad = 1.0 * kDeg;
  m.harmonic3_rel = 0.01;
  m.calibration_source = source;
  return c;
}

// A misaligned magnet's field table (field against +x at θ = 0, channels ±0.7 % apart, giving a
// 0.4° 2nd-harmonic error, and a 3rd harmonic), 360 entries over one turn.
void set_synthetic_table(ps::ExperimentConfig& c) {
  c.sensor.model = ps::SensorModel::Table;
  ps::MagnetSensorParams& m = c.sensor.magnet;
  const double b0 = 0.082;
  for (int i = 0; i < 360; ++i) {
    const double a = 2.0 * kPi * i / 360.0;
    m.table_angle_rad.push_back(a);
    m.table_bx_t.push_back(-b0 * (1.007 * std::cos(a) + 0.003 * std::cos(3.0 * a)));
    m.table_by_t.push_back(-b0 * (0.993 * std::sin(a) - 0.003 * std::sin(3.0 * a)));
  }
}

ps::Result run(const ps::ExperimentConfig& c) { return ps::Experiment(c).run(); }

void expect_no_nan(const ps::Result& r) {
  for (const auto* v : {&r.t_s, &r.theta_rad, &r.omega_rad_s, &r.current_a, &r.brake_torque_nm,
                        &r.voltage_v, &r.theta_meas_rad, &r.theta_est_rad, &r.omega_est_rad_s})
    for (const double x : *v) ASSERT_TRUE(std::isfinite(x));
}

// Index of the sample at time t [s] (Ts = 1 ms).
std::size_t index_at(double t) { return static_cast<std::size_t>(std::lround(t / 1e-3)); }

}  // namespace

TEST(MagnetLoop, CalibratedDistortionsStayWithinHalfADegree) {
  double worst_fit = 0.0;
  double worst_none = 0.0;
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const ps::Result fit = run(distorted(ps::CalibrationSource::Fit, seed));
    const ps::Result none = run(distorted(ps::CalibrationSource::None, seed));
    ASSERT_TRUE(fit.settled && none.settled);
    EXPECT_LT(std::abs(fit.final_error_rad), 0.5 * kDeg) << "seed " << seed;
    // Uncalibrated, the 1 % x offset alone reads 0.57° short at 90°: the shaft stops past it.
    EXPECT_GT(std::abs(none.final_error_rad), std::abs(fit.final_error_rad) + 0.3 * kDeg)
        << "seed " << seed;
    for (const std::uint32_t flags : fit.decoder_flags) ASSERT_EQ(flags, 0u);
    expect_no_nan(fit);
    worst_fit = std::fmax(worst_fit, std::abs(fit.final_error_rad));
    worst_none = std::fmax(worst_none, std::abs(none.final_error_rad));
  }
  RecordProperty("worst_final_error_fit_deg", std::to_string(worst_fit / kDeg));
  RecordProperty("worst_final_error_none_deg", std::to_string(worst_none / kDeg));
}

// The table's field points against +x at θ = 0: the calibrated zero is ≈ ±π, and at rest on 0
// the raw electrical angle flips between +π and −π with the noise. The single-turn absolute
// reading still starts at 0, not a turn off, whichever side the first sample falls.
TEST(MagnetLoop, FieldTableWithFittedCalibration) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u, 6u}) {
    ps::ExperimentConfig c;
    c.simulation.seed = seed;
    set_synthetic_table(c);
    c.sensor.magnet.calibration_source = ps::CalibrationSource::Fit;
    ps::Experiment e(c);
    EXPECT_NEAR(std::abs(e.calibration().calibration.angle_offset), kPi, 0.01);
    const ps::Result r = e.run();
    EXPECT_NEAR(r.theta_meas_rad[0], 0.0, 0.5 * kDeg) << "seed " << seed;
    ASSERT_TRUE(r.settled) << "seed " << seed;
    EXPECT_LT(std::abs(r.final_error_rad), 0.5 * kDeg) << "seed " << seed;
    // The decoded angle follows the true one (the table's 180° zero is calibrated away).
    EXPECT_NEAR(r.theta_meas_rad.back(), r.theta_rad.back(), 0.5 * kDeg);
  }
}

TEST(MagnetLoop, RampStopThroughTheMagnetPath) {
  ps::ExperimentConfig c = distorted(ps::CalibrationSource::Fit);
  c.controller = ps::ControllerKind::Ramp;
  const ps::Result r = run(c);
  ASSERT_TRUE(r.settled);
  EXPECT_TRUE(std::isfinite(r.ramp_start_time_s));
  EXPECT_LT(std::abs(r.final_error_rad), 0.5 * kDeg);
  EXPECT_EQ(r.phase.back(), static_cast<std::uint8_t>(predstop::StopPhase::Stopped));
}

TEST(MagnetLoop, SingleChannelPath) {
  ps::ExperimentConfig c;
  c.sensor.model = ps::SensorModel::Harmonic;
  c.sensor.magnet.channels = 1;  // eq. 11, φ = −45°: the move spans −45°…+45°
  const ps::Result r = run(c);
  ASSERT_TRUE(r.settled);
  for (const std::uint32_t flags : r.decoder_flags) ASSERT_EQ(flags, 0u);
  EXPECT_LT(std::abs(r.final_error_rad), 0.5 * kDeg);
}

// Magnet lost (field → 0) while cruising: FieldLow at the next sample, the predictive stop
// faults there and the brake command fires at that very sample.
TEST(MagnetLoop, MagnetLossFaultsAndBrakesWithinOneSample) {
  for (const ps::ControllerKind kind :
       {ps::ControllerKind::Predictive, ps::ControllerKind::Reactive, ps::ControllerKind::Ramp}) {
    ps::ExperimentConfig c = distorted(ps::CalibrationSource::Fit);
    c.controller = kind;
    c.sensor.magnet.field_loss_time_s = 0.3005;  // the 0.3010 s reading is the first without field
    const ps::Result r = run(c);
    const std::size_t k = index_at(0.301);
    ASSERT_EQ(r.decoder_flags[k - 1], 0u);
    EXPECT_TRUE(r.decoder_flags[k] & predstop::flag_bit(predstop::DecoderFlag::FieldLow));
    for (std::size_t j = k; j < r.t_s.size(); ++j) ASSERT_NE(r.decoder_flags[j], 0u);
    EXPECT_EQ(r.phase[k - 1], static_cast<std::uint8_t>(predstop::StopPhase::Driving));
    EXPECT_EQ(r.phase[k], static_cast<std::uint8_t>(predstop::StopPhase::Fault));
    EXPECT_EQ(r.command_kind[k], static_cast<std::uint8_t>(predstop::CommandKind::Brake));
    EXPECT_DOUBLE_EQ(r.brake_fire_time_s, r.t_s[k]);
    EXPECT_DOUBLE_EQ(r.actuation_time_s, r.t_s[k] + 0.02);
    EXPECT_EQ(r.phase.back(), static_cast<std::uint8_t>(predstop::StopPhase::Fault));
    EXPECT_TRUE(r.settled);
    // The log keeps numbers: the decoder's last good angle, the observer's last estimate.
    expect_no_nan(r);
    EXPECT_EQ(r.theta_meas_rad.back(), r.theta_meas_rad[k - 1]);
    EXPECT_TRUE(std::isfinite(r.final_error_rad));
  }
}

// A magnet lost before the move is under way arms the stop controller by the fault itself.
TEST(MagnetLoop, MagnetLossAtRestBrakesBeforeArming) {
  ps::ExperimentConfig c = distorted(ps::CalibrationSource::Fit);
  c.sensor.magnet.field_loss_time_s = 0.0;
  const ps::Result r = run(c);
  EXPECT_DOUBLE_EQ(r.brake_fire_time_s, 1e-3);  // the 0 s reading was converted before the loss
  EXPECT_EQ(r.phase.back(), static_cast<std::uint8_t>(predstop::StopPhase::Fault));
  expect_no_nan(r);
}

// Single-sample 10° spikes (5 % of the samples): angle-equivalent, so the decoder cannot flag
// them; with the observer's outlier gate on they do not trigger a premature stop.
TEST(MagnetLoop, SpikesWithTheOutlierGateDoNotStopEarly) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ps::ExperimentConfig c = distorted(ps::CalibrationSource::Fit, seed);
    const ps::Result clean = run(c);
    c.sensor.spike_probability = 0.05;
    c.sensor.spike_amplitude_rad = 10.0 * kDeg;
    c.observer.outlier_gate = 2.0 * kDeg;
    c.current_observer.outlier_gate = 2.0 * kDeg;
    const ps::Result spiky = run(c);
    int spikes = 0;
    for (std::size_t k = 0; k < spiky.t_s.size(); ++k)
      spikes += std::abs(spiky.theta_meas_rad[k] - spiky.theta_rad[k]) > 5.0 * kDeg;
    EXPECT_GT(spikes, 10);
    for (const std::uint32_t flags : spiky.decoder_flags) ASSERT_EQ(flags, 0u);
    EXPECT_NEAR(spiky.brake_fire_time_s, clean.brake_fire_time_s, 2e-3) << "seed " << seed;
    EXPECT_LT(std::abs(spiky.final_error_rad), 0.5 * kDeg) << "seed " << seed;
  }
}

TEST(MagnetLoop, SameSeedIdenticalArrays) {
  ps::ExperimentConfig c = distorted(ps::CalibrationSource::Fit, 21);
  c.sensor.magnet.skew_s = 5e-5;
  c.sensor.spike_probability = 0.01;
  const ps::Result a = run(c);
  const ps::Result b = run(c);
  ASSERT_EQ(a.theta_meas_rad.size(), b.theta_meas_rad.size());
  EXPECT_EQ(0, std::memcmp(a.theta_meas_rad.data(), b.theta_meas_rad.data(),
                           a.theta_meas_rad.size() * sizeof(double)));
  EXPECT_EQ(a.theta_rad, b.theta_rad);
  EXPECT_EQ(a.decoder_flags, b.decoder_flags);
  c.simulation.seed = 22;
  EXPECT_NE(run(c).theta_meas_rad[10], a.theta_meas_rad[10]);
}

TEST(MagnetLoop, ConfigErrorsNameTheSensorField) {
  ps::ExperimentConfig c;
  c.sensor.model = ps::SensorModel::Table;
  try {
    ps::Experiment e(c);
    FAIL() << "expected a ConfigError";
  } catch (const ps::ConfigError& e) {
    EXPECT_EQ(std::string(e.what()).rfind("sensor.magnet.table_angle_rad: ", 0), 0u) << e.what();
  }
}
