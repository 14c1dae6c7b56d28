// The drive-aware stop in the closed loop: the three mechanisms that make the paper's
// constant-speed prediction miss off its operating point (a speed-loop transient at the
// command, a move too short for cruise, the acceleration the speed loop keeps producing during
// the dead time) — each fails with the constant-speed predictor and lands with the drive-aware one.
#include <gtest/gtest.h>

#include <cmath>

#include "predstop/sim/experiment.hpp"
#include "quiet_sensors.hpp"

namespace {

namespace ps = predstop::sim;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

// `paper` with noise-free sensors, so that only the prediction is measured.
ps::ExperimentConfig quiet(double speed_dps, double target_deg) {
  ps::ExperimentConfig c;
  c.target_rad = target_deg * kDeg;
  c.drive.cruise_speed_rad_s = speed_dps * kDeg;
  ps::testing::quiet_sensors(c);
  c.simulation.duration_s = 8.0;
  // Without noise the gate's yardstick (the innovations' own spread) is ~0, so every small
  // model error (the start's presliding) widens the d pole in bursts: 0.09° on the first case.
  // The gate is a matter of noisy estimates; these tests measure the prediction.
  c.current_observer.disturbance_gate = 0.0;
  return c;
}

// What landed before: the constant-speed predictor on the tracking observer, 30 ms average.
ps::ExperimentConfig constant_speed(ps::ExperimentConfig c) {
  c.predictor = ps::PredictorKind::ConstantSpeed;
  c.observer_kind = ps::ObserverKind::Tracking;
  c.predictive.fire_time_filter = 0.03;
  return c;
}

double final_error_deg(const ps::ExperimentConfig& c) {
  ps::Experiment e(c);
  const ps::Result r = e.run();
  EXPECT_TRUE(r.settled);
  return r.final_error_rad / kDeg;
}

struct Case {
  const char* mechanism;
  double speed_dps;
  double target_deg;
};

class Mechanism : public ::testing::TestWithParam<Case> {};

TEST_P(Mechanism, FailsWithConstantSpeedAndLandsWithTheDriveModel) {
  const Case c = GetParam();
  const double old_error = final_error_deg(constant_speed(quiet(c.speed_dps, c.target_deg)));
  const double new_error = final_error_deg(quiet(c.speed_dps, c.target_deg));
  EXPECT_GT(std::abs(old_error), 0.5) << c.mechanism;
  EXPECT_LT(std::abs(new_error), 0.06) << c.mechanism;  // ≥ 10× better
}

INSTANTIATE_TEST_SUITE_P(
    DriveAwareStop, Mechanism,
    ::testing::Values(Case{"command in the speed loop's transient", 300.0, 60.0},
                      Case{"triangular move: fires while accelerating", 400.0, 15.0},
                      Case{"acceleration during the dead time", 200.0, 30.0}));

TEST(DriveAwareLoop, ReverseAndOtherSampleRatesLand) {
  for (const double ts : {4e-3, 2.5e-4}) {
    ps::ExperimentConfig c = quiet(-250.0, -200.0);
    c.simulation.sample_period_s = ts;
    EXPECT_LT(std::abs(final_error_deg(c)), 0.06) << ts;
  }
}

TEST(DriveAwareLoop, AMoveTooShortToStopBrakesAtOnce) {
  ps::ExperimentConfig c = quiet(400.0, 0.3);
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_TRUE(std::isfinite(r.brake_fire_time_s));
  // Armed at ω̂ > 0.25 rad/s, the first prediction is already late: it brakes at that sample.
  std::size_t first_armed = 0;
  while (first_armed < r.t_s.size() && r.omega_est_rad_s[first_armed] <= c.drive.stop_arm_speed_rad_s)
    ++first_armed;
  EXPECT_NEAR(r.brake_fire_time_s, r.t_s[first_armed], 1e-12);
  EXPECT_GT(r.overshoot_rad, 0.0);
}

}  // namespace
