// The per-sample stop loop (sim/stop_loop.hpp) on the selected controller
// (sim/selected_controller.hpp), as the engine and the replay call it: a stop controller is armed
// only by motion towards the target or by a fault, a fault hides the estimate from the
// controller, the first stop is latched with its fire time (never before the sample) + τ_d, and
// the selection's traits follow the configuration's kinds.
#include <gtest/gtest.h>

#include <cmath>

#include "predstop/sim/experiment_config.hpp"
#include "predstop/sim/selected_controller.hpp"
#include "predstop/sim/stop_loop.hpp"

namespace {

namespace ps = predstop::sim;
using predstop::CommandKind;
using predstop::Estimate;
using predstop::StopPhase;

ps::ControllerSettings settings_of(const ps::ExperimentConfig& config) {
  const ps::ExperimentConfig c = ps::prepared(config);
  ps::ControllerSettings s;
  s.predictive = c.predictive;
  s.drive_aware = ps::drive_aware_params(c);
  s.reactive = c.reactive;
  s.ramp = c.ramp;
  s.pid = c.pid;
  return s;
}

// The paper's predictive stop with the constant-speed predictor, configured.
void select_constant_speed(ps::ExperimentConfig& c, ps::SelectedController& controller) {
  c.predictor = ps::PredictorKind::ConstantSpeed;
  controller.select(c);
  controller.configure(settings_of(c));
}

TEST(SimStopLoop, TraitsFollowTheConfiguredKinds) {
  ps::ExperimentConfig c;
  ps::SelectedController controller;
  controller.select(c);  // paper: drive-aware predictive stop, braking adaptation, brake mode
  EXPECT_TRUE(controller.traits().stop_based);
  EXPECT_TRUE(controller.traits().drive_aware);
  EXPECT_TRUE(controller.traits().learns_braking);
  EXPECT_TRUE(controller.traits().identifies_drive);
  EXPECT_FALSE(controller.traits().blends);
  EXPECT_FALSE(controller.traits().ramp);
  c.blend.enabled = true;
  c.predictor = ps::PredictorKind::ConstantSpeed;
  c.adaptation.kind = ps::AdaptationKind::Terminal;
  controller.select(c);
  EXPECT_TRUE(controller.traits().blends);
  EXPECT_FALSE(controller.traits().drive_aware);
  EXPECT_TRUE(controller.traits().corrects_terminal);
  EXPECT_FALSE(controller.traits().identifies_drive);
  c.controller = ps::ControllerKind::Ramp;  // blend and adaptation belong to the predictive stop
  controller.select(c);
  EXPECT_TRUE(controller.traits().ramp);
  EXPECT_FALSE(controller.traits().blends);
  EXPECT_FALSE(controller.traits().adapts);
  c.controller = ps::ControllerKind::Pid;
  controller.select(c);
  EXPECT_FALSE(controller.traits().stop_based);
  c.controller = ps::ControllerKind::Callback;
  controller.select(c);
  EXPECT_TRUE(controller.traits().callback);
}

TEST(SimStopLoop, ArmsOnlyTowardsTheTargetAndLatchesTheFirstStop) {
  ps::ExperimentConfig c;
  ps::SelectedController controller;
  select_constant_speed(c, controller);
  ps::StopLoop loop;
  const double arm_speed = 0.05;  // [rad/s]
  const double dead_time = 0.02;  // [s]
  loop.begin(true, 1.0, arm_speed, dead_time);
  const predstop::DriveSignals<double> drive{};

  // At rest, and moving away from the target: not armed, Drive, no prediction.
  Estimate<double> est{0.0, 0.0, -0.5, 0.0};
  ps::StopStep s = loop.step(controller, 0.0, est, false, drive);
  EXPECT_FALSE(loop.armed());
  EXPECT_EQ(s.command.kind, CommandKind::Drive);
  EXPECT_EQ(s.phase, StopPhase::Driving);

  // Towards the target far from it: armed, still driving.
  est = Estimate<double>{0.001, 0.1, 2.4, 0.0};
  s = loop.step(controller, 0.001, est, false, drive);
  EXPECT_TRUE(loop.armed());
  EXPECT_FALSE(loop.latched());

  // Cruising on at 1 kHz: the stop is latched once, its fire time not before its sample.
  double t = 0.001;
  for (int k = 2; k < 1000 && !s.stop; ++k) {
    t = 0.001 * k;
    s = loop.step(controller, t, Estimate<double>{t, 0.1 + 2.4 * (t - 0.001), 2.4, 0.0}, false,
                  drive);
    EXPECT_EQ(s.latched_now, s.stop) << k;
  }
  ASSERT_TRUE(s.stop);
  EXPECT_TRUE(loop.latched());
  EXPECT_GE(loop.fire_time(), t);
  EXPECT_LT(loop.fire_time(), t + 0.001);
  EXPECT_DOUBLE_EQ(loop.actuation_time(), loop.fire_time() + dead_time);
  EXPECT_FALSE(loop.due(t));
  EXPECT_TRUE(loop.due(loop.actuation_time()));
  loop.set_actuated();
  EXPECT_FALSE(loop.due(loop.actuation_time()));
  const double fire = loop.fire_time();
  s = loop.step(controller, t + 0.001, Estimate<double>{t + 0.001, 0.1 + 2.4 * t, 2.4, 0.0}, false,
                drive);
  EXPECT_FALSE(s.latched_now);
  EXPECT_DOUBLE_EQ(loop.fire_time(), fire);
}

TEST(SimStopLoop, AFaultArmsAndHidesTheEstimate) {
  ps::ExperimentConfig c;
  ps::SelectedController controller;
  select_constant_speed(c, controller);
  ps::StopLoop loop;
  loop.begin(true, 1.0, 0.05, 0.02);
  const ps::StopStep s =
      loop.step(controller, 0.0, Estimate<double>{0.0, 0.0, 0.0, 0.0}, true, {});
  EXPECT_TRUE(loop.armed());
  EXPECT_TRUE(std::isnan(s.seen.angle));
  EXPECT_TRUE(std::isnan(s.seen.speed));
  EXPECT_TRUE(std::isnan(s.seen.acceleration));
  EXPECT_EQ(s.command.kind, CommandKind::Brake);  // the fault path brakes at once
  EXPECT_TRUE(s.latched_now);
  EXPECT_EQ(s.phase, StopPhase::Fault);
  EXPECT_DOUBLE_EQ(loop.fire_time(), 0.0);
}

}  // namespace
