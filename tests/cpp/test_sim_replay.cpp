// The log replay (sim/replay.hpp): the engine's own measured samples replayed through the same
// observer and stop give the engine's estimates and command instant to rounding, for both
// predictors and with or without the logged speed reference; field samples go through the
// decoder; a NaN sample faults and brakes at once; a bad call is a ConfigError.
#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "predstop/sim/errors.hpp"
#include "predstop/sim/experiment.hpp"
#include "predstop/sim/replay.hpp"

namespace {

namespace ps = predstop::sim;

ps::ReplayLog log_of(const ps::Result& r, bool with_reference) {
  ps::ReplayLog log;
  log.samples = r.t_s.size();
  log.time_s = r.t_s.data();
  log.angle_rad = r.theta_meas_rad.data();
  log.current_a = r.current_meas_a.data();
  log.speed_reference_rad_s = with_reference ? r.speed_reference_rad_s.data() : nullptr;
  return log;
}

void expect_same_as_engine(const ps::ExperimentConfig& c, bool with_reference) {
  ps::Experiment engine(c);
  const ps::Result r = engine.run();
  ASSERT_TRUE(std::isfinite(r.brake_fire_time_s));
  const ps::ReplayResult p = ps::replay(c, log_of(r, with_reference));
  ASSERT_EQ(p.theta_est_rad.size(), r.t_s.size());
  for (std::size_t k = 0; k < r.t_s.size(); ++k) {
    ASSERT_NEAR(p.theta_est_rad[k], r.theta_est_rad[k], 1e-12) << k;
    ASSERT_NEAR(p.omega_est_rad_s[k], r.omega_est_rad_s[k], 1e-9) << k;
    ASSERT_EQ(p.command_kind[k], r.command_kind[k]) << k;
  }
  EXPECT_NEAR(p.command_time_s, r.brake_fire_time_s, 1e-12);
  EXPECT_NEAR(p.command_rest_angle_rad, r.theta_rad.back(), 0.1 * 3.14159265358979323846 / 180.0);
  EXPECT_EQ(p.fault_status, predstop::Status::Ok);
  EXPECT_TRUE(std::isnan(p.fault_time_s));
}

TEST(Replay, DriveAwareStopOnPaperIsTheEngines) { expect_same_as_engine(ps::ExperimentConfig{}, true); }

TEST(Replay, WithoutTheLoggedReferenceTheDriveRampIsRebuilt) {
  expect_same_as_engine(ps::ExperimentConfig{}, false);
}

TEST(Replay, ConstantSpeedStopOnTheTrackingObserverIsTheEngines) {
  ps::ExperimentConfig c;
  c.predictor = ps::PredictorKind::ConstantSpeed;
  c.observer_kind = ps::ObserverKind::Tracking;
  ps::Experiment engine(c);
  const ps::Result r = engine.run();
  const ps::ReplayResult p = ps::replay(c, log_of(r, true));
  EXPECT_NEAR(p.command_time_s, r.brake_fire_time_s, 1e-12);
}

TEST(Replay, FieldSamplesGoThroughTheDecoder) {
  const ps::ExperimentConfig c;
  ps::Experiment engine(c);
  const ps::Result r = engine.run();
  std::vector<double> bx, by;
  for (double a : r.theta_meas_rad) {
    bx.push_back(0.02 + 0.5 * std::cos(a));
    by.push_back(0.5 * std::sin(a));
  }
  predstop::MagnetDecoderParams<double> decoder;
  decoder.calibration.offset_x = 0.02;
  decoder.calibration.amplitude = 0.5;
  ps::ReplayLog log = log_of(r, true);
  log.angle_rad = nullptr;
  log.bx = bx.data();
  log.by = by.data();
  const ps::ReplayResult p = ps::replay(c, log, &decoder);
  EXPECT_NEAR(p.command_time_s, r.brake_fire_time_s, 1e-9);
  EXPECT_THROW(ps::replay(c, log, nullptr), ps::ConfigError);
}

TEST(Replay, ANanSampleFaultsAndBrakesAtOnce) {
  const ps::ExperimentConfig c;
  ps::Experiment engine(c);
  const ps::Result r = engine.run();
  std::vector<double> angle = r.theta_meas_rad;
  angle[200] = std::nan("");
  ps::ReplayLog log = log_of(r, true);
  log.angle_rad = angle.data();
  const ps::ReplayResult p = ps::replay(c, log);
  EXPECT_DOUBLE_EQ(p.fault_time_s, r.t_s[200]);
  EXPECT_DOUBLE_EQ(p.command_time_s, r.t_s[200]);
  EXPECT_NE(p.decoder_flags[200], 0u);
  EXPECT_NE(p.fault_status, predstop::Status::Ok);
}

TEST(Replay, BadCallsAreConfigErrors) {
  ps::ExperimentConfig c;
  const std::vector<double> t{0.0, 0.001};
  ps::ReplayLog log;
  EXPECT_THROW(ps::replay(c, log), ps::ConfigError);  // no samples
  log.samples = 2;
  log.time_s = t.data();
  EXPECT_THROW(ps::replay(c, log), ps::ConfigError);  // no angle, no field
  log.angle_rad = t.data();
  c.controller = ps::ControllerKind::Pid;
  EXPECT_THROW(ps::replay(c, log), ps::ConfigError);
}

}  // namespace
