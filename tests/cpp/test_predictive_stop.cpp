// Predictive stop (eq. 12–16) in the ideal world: exact measurements, constant braking
// deceleration after an exact dead time, sample periods 0.1–10 ms → rest within 1e-6 rad of the
// target (double) in 10^4 random cases; plus the state machine, late targets and faults.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ideal_world.hpp"
#include "predstop/predictive_stop.hpp"

namespace {

using predstop::CommandKind;
using predstop::PredictiveStop;
using predstop::PredictiveStopParams;
using predstop::Status;
using predstop::StopPhase;
using predstop::testing::first_fire_time;
using predstop::testing::IdealWorld;
using predstop::testing::uniform;

template <class Scalar>
class PredictiveStopTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(PredictiveStopTest, Scalars);

// Rest tolerance: 1e-6 rad in double; float carries ~1e-7 relative on θ and t.
template <class Scalar>
constexpr double rest_tol() {
  return sizeof(Scalar) == sizeof(double) ? 1e-6 : 2e-4;
}

struct Case {
  IdealWorld world;
  double target;
  double ts;
};

// A random approach whose command instant lies ahead of the first sample.
Case random_case(std::mt19937_64& rng, bool with_acceleration) {
  Case c{};
  const double dir = uniform(rng, 0, 1) < 0.5 ? -1.0 : 1.0;
  const double speed = uniform(rng, 0.5, 20.0);
  c.world.speed = dir * speed;
  c.world.deceleration = uniform(rng, 10.0, 1000.0);
  c.world.dead_time = uniform(rng, 0.0, 0.05);
  c.world.acceleration = with_acceleration ? dir * uniform(rng, -0.2, 0.2) * c.world.deceleration
                                           : 0.0;
  c.world.start_angle = uniform(rng, -10, 10);
  c.ts = std::pow(10.0, uniform(rng, -4, -2));  // 0.1–10 ms
  const double reach = speed * c.world.dead_time + speed * speed / (2 * c.world.deceleration);
  c.target = c.world.start_angle + dir * (reach * 1.5 + uniform(rng, 0.05, 3.0));
  // A decelerating approach must still be moving at 2× the distance to the target.
  const double distance = std::fabs(c.target - c.world.start_angle);
  if (c.world.acceleration * dir < 0 && speed * speed < 4 * std::fabs(c.world.acceleration) * distance)
    c.world.acceleration = -dir * speed * speed / (4 * distance);
  return c;
}

template <class S>
PredictiveStopParams<S> params_for(const Case& c) {
  PredictiveStopParams<S> p;
  p.target = static_cast<S>(c.target);
  p.inertia = S(1e-3);
  p.brake_torque = static_cast<S>(c.world.deceleration * 1e-3);  // ε_b = T_b / J
  p.dead_time = static_cast<S>(c.world.dead_time);
  p.sample_period = static_cast<S>(c.ts);
  return p;
}

TYPED_TEST(PredictiveStopTest, IdealWorldStopsOnTargetForAnySamplePeriod) {
  using S = TypeParam;
  std::mt19937_64 rng(1212);
  double worst = 0;
  for (int n = 0; n < 10000; ++n) {
    const Case c = random_case(rng, false);
    PredictiveStop<S> ctrl;
    ASSERT_EQ(ctrl.configure(params_for<S>(c)), Status::Ok);
    const double fire = first_fire_time<S>(ctrl, c.world, c.ts);
    ASSERT_TRUE(std::isfinite(fire));
    const double error = c.world.rest_angle(fire) - c.target;
    worst = std::fmax(worst, std::fabs(error));
    ASSERT_LE(std::fabs(error), rest_tol<S>())
        << "case " << n << " ts=" << c.ts << " speed=" << c.world.speed;
    // Scheduled ahead, or Braking when the instant coincides with the sample itself.
    ASSERT_TRUE(ctrl.phase() == StopPhase::StopScheduled || ctrl.phase() == StopPhase::Braking);
  }
  std::printf("worst |rest − target| over 10^4 cases: %.3e rad\n", worst);
}

TYPED_TEST(PredictiveStopTest, IdealWorldWithApproachAcceleration) {
  using S = TypeParam;
  std::mt19937_64 rng(99);
  for (int n = 0; n < 2000; ++n) {
    const Case c = random_case(rng, true);
    PredictiveStop<S> ctrl;
    ASSERT_EQ(ctrl.configure(params_for<S>(c)), Status::Ok);
    const double fire = first_fire_time<S>(ctrl, c.world, c.ts);
    ASSERT_TRUE(std::isfinite(fire));
    EXPECT_NEAR(c.world.rest_angle(fire), c.target, 5 * rest_tol<S>()) << "case " << n;
  }
}

// With a spring-back at rest the shaft settles C·J·a back from its peak: the stop aims that far
// past the target, so the settled angle (not the peak) lands on it, in both directions.
TYPED_TEST(PredictiveStopTest, SpringBackAtRestIsAimedPast) {
  using S = TypeParam;
  std::mt19937_64 rng(4242);
  for (int n = 0; n < 2000; ++n) {
    const Case c = random_case(rng, false);
    PredictiveStopParams<S> p = params_for<S>(c);
    const double settle = 1e-3;  // [rad]
    p.rest_compliance = static_cast<S>(settle / (c.world.deceleration * 1e-3));  // C·J·a = settle
    PredictiveStop<S> rigid, springy;
    ASSERT_EQ(rigid.configure(params_for<S>(c)), Status::Ok);
    ASSERT_EQ(springy.configure(p), Status::Ok);
    const double dir = c.world.speed > 0 ? 1.0 : -1.0;
    const S w = static_cast<S>(c.world.speed);
    EXPECT_NEAR(static_cast<double>(springy.reach(w, S(0))),
                static_cast<double>(rigid.reach(w, S(0))) - dir * settle, 10 * rest_tol<S>());
    const double fire = first_fire_time<S>(springy, c.world, c.ts);
    ASSERT_TRUE(std::isfinite(fire));
    const double settled = c.world.rest_angle(fire) - dir * settle;
    ASSERT_NEAR(settled, c.target, 2 * rest_tol<S>()) << "case " << n;
  }
}

TYPED_TEST(PredictiveStopTest, EmitsTheExactInstantBetweenSamples) {
  using S = TypeParam;
  // Paper numbers: 2.5 rad/s, T_b/J = 40 rad/s², τ_d = 20 ms → command at 0.5770685 s (eq. 15–16).
  IdealWorld world{0.0, 2.5, 0.0, 40.0, 0.02};
  const double target = M_PI / 2;
  for (const double ts : {1e-4, 1e-3, 1e-2}) {
    PredictiveStop<S> ctrl;
    PredictiveStopParams<S> p;
    p.target = S(target);
    p.sample_period = S(ts);
    ASSERT_EQ(ctrl.configure(p), Status::Ok);
    const double expected = (target - 2.5 * 0.02 - 2.5 * 2.5 / 80.0) / 2.5;
    double fired_at = -1;
    double fire = 0;
    for (int k = 0; k < 100000 && fired_at < 0; ++k) {
      const auto cmd = ctrl.step(world.measure<S>(k * ts));
      if (cmd.kind == CommandKind::Brake) {
        fired_at = k;
        fire = static_cast<double>(cmd.fire_time);
      }
    }
    ASSERT_GE(fired_at, 0);
    EXPECT_NEAR(fire, expected, sizeof(S) == 8 ? 1e-12 : 1e-6) << "ts=" << ts;
    // Emitted at the last sample before the instant, not after it.
    EXPECT_LE(fired_at * ts, fire + 1e-9);
    EXPECT_GT((fired_at + 1) * ts, fire);
  }
}

TYPED_TEST(PredictiveStopTest, StateMachineRunsToStopped) {
  using S = TypeParam;
  PredictiveStop<S> ctrl;
  PredictiveStopParams<S> p;
  p.target = S(1);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  IdealWorld world{0.0, 2.5, 0.0, 40.0, 0.02};
  EXPECT_EQ(ctrl.phase(), StopPhase::Driving);
  const double fire = first_fire_time<S>(ctrl, world, 1e-3);
  EXPECT_EQ(ctrl.phase(), StopPhase::StopScheduled);
  auto cmd = ctrl.step({S(fire + 1e-3), S(1), S(2.5), S(0)});
  EXPECT_EQ(ctrl.phase(), StopPhase::Braking);
  EXPECT_EQ(cmd.kind, CommandKind::Brake);
  EXPECT_NEAR(predstop::seconds_of(cmd.fire_time), S(fire), S(1e-6));
  cmd = ctrl.step({S(fire + 0.2), S(1), S(0), S(0)});
  EXPECT_EQ(ctrl.phase(), StopPhase::Stopped);
  EXPECT_EQ(cmd.kind, CommandKind::Hold);
  ctrl.reset();
  EXPECT_EQ(ctrl.phase(), StopPhase::Driving);
}

TYPED_TEST(PredictiveStopTest, TooCloseBrakesNowAndReportsOvershoot) {
  using S = TypeParam;
  // 2.5 rad/s, reach = 0.05 + 0.078125 = 0.128125 rad, but only 0.1 rad to go.
  PredictiveStop<S> ctrl;
  PredictiveStopParams<S> p;
  p.target = S(0.1);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  const auto cmd = ctrl.step({S(0.3), S(0), S(2.5), S(0)});
  EXPECT_EQ(cmd.kind, CommandKind::Brake);
  EXPECT_EQ(cmd.fire_time, S(0.3));
  EXPECT_NEAR(cmd.predicted_overshoot, S(0.028125), S(1e-6));
  EXPECT_NEAR(cmd.predicted_stop_angle, S(0.128125), S(1e-6));
  EXPECT_EQ(ctrl.phase(), StopPhase::Braking);
}

TYPED_TEST(PredictiveStopTest, NegativeDirectionMirrorsPositive) {
  using S = TypeParam;
  IdealWorld fwd{0.0, 3.0, 0.0, 50.0, 0.01};
  IdealWorld back{0.0, -3.0, 0.0, 50.0, 0.01};
  PredictiveStopParams<S> p;
  p.brake_torque = S(50 * 5e-4);
  p.dead_time = S(0.01);
  PredictiveStop<S> a, b;
  p.target = S(2);
  ASSERT_EQ(a.configure(p), Status::Ok);
  p.target = S(-2);
  ASSERT_EQ(b.configure(p), Status::Ok);
  const double fa = first_fire_time<S>(a, fwd, 1e-3);
  const double fb = first_fire_time<S>(b, back, 1e-3);
  EXPECT_NEAR(fa, fb, 1e-6);
  EXPECT_NEAR(fwd.rest_angle(fa), 2.0, rest_tol<S>());
  EXPECT_NEAR(back.rest_angle(fb), -2.0, rest_tol<S>());
}

TYPED_TEST(PredictiveStopTest, FrictionAwareReachUsesTheExactDistance) {
  using S = TypeParam;
  PredictiveStopParams<S> p;
  p.inertia = S(5e-4);
  p.brake_torque = S(0.02);
  p.coulomb_torque = S(0.002);
  p.viscous_coefficient = S(1e-4);
  p.dead_time = S(0.02);
  PredictiveStop<S> ctrl;
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  const double a = 0.022 / 5e-4, b = 1e-4 / 5e-4;
  const double expected = 2.5 * 0.02 + (2.5 / b - a / (b * b) * std::log1p(b * 2.5 / a));
  EXPECT_NEAR(ctrl.reach(S(2.5), S(0)), expected, 1e-6);
  EXPECT_NEAR(ctrl.reach(S(-2.5), S(0)), -expected, 1e-6);
}

TYPED_TEST(PredictiveStopTest, NonFiniteMeasurementFaultsAndBrakes) {
  using S = TypeParam;
  PredictiveStop<S> ctrl;
  PredictiveStopParams<S> p;
  p.target = S(3);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  ctrl.step({S(0.001), S(0.0025), S(2.5), S(0)});
  for (const S bad : {std::numeric_limits<S>::quiet_NaN(), std::numeric_limits<S>::infinity()}) {
    PredictiveStop<S> c2 = ctrl;
    const auto cmd = c2.step({S(0.002), bad, S(2.5), S(0)});
    EXPECT_EQ(cmd.status, Status::Fault);
    EXPECT_EQ(cmd.kind, CommandKind::Brake);
    EXPECT_TRUE(predstop::is_finite(cmd.fire_time));
    EXPECT_TRUE(std::isfinite(cmd.predicted_stop_angle));
    EXPECT_EQ(cmd.fire_time, S(0.001));  // the last finite sample instant
    EXPECT_EQ(c2.phase(), StopPhase::Fault);
    EXPECT_EQ(c2.fault_reason(), Status::NonFiniteMeasurement);
    // Latched: a good sample afterwards still brakes.
    EXPECT_EQ(c2.step({S(0.003), S(0.0075), S(2.5), S(0)}).kind, CommandKind::Brake);
  }
  PredictiveStop<S> unconfigured;
  EXPECT_EQ(unconfigured.step({S(0), S(0), S(1), S(0)}).kind, CommandKind::Brake);
  EXPECT_EQ(unconfigured.fault_reason(), Status::NotConfigured);
}

TYPED_TEST(PredictiveStopTest, InvalidParametersNameTheField) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  struct Bad {
    void (*mutate)(PredictiveStopParams<S>&);
    Status status;
    const char* field;
  };
  const Bad cases[] = {
      {[](PredictiveStopParams<S>& p) { p.inertia = S(0); }, Status::InvalidInertia, "inertia"},
      {[](PredictiveStopParams<S>& p) { p.inertia = S(-1); }, Status::InvalidInertia, "inertia"},
      {[](PredictiveStopParams<S>& p) { p.brake_torque = S(0); }, Status::InvalidBrakeTorque,
       "brake_torque"},
      {[](PredictiveStopParams<S>& p) { p.dead_time = S(-1e-3); }, Status::InvalidDeadTime,
       "dead_time"},
      {[](PredictiveStopParams<S>& p) { p.sample_period = S(0); }, Status::InvalidSamplePeriod,
       "sample_period"},
      {[](PredictiveStopParams<S>& p) { p.sample_period = std::numeric_limits<S>::infinity(); },
       Status::InvalidSamplePeriod, "sample_period"},
      {[](PredictiveStopParams<S>& p) { p.target = std::numeric_limits<S>::quiet_NaN(); },
       Status::InvalidTarget, "target"},
      {[](PredictiveStopParams<S>& p) { p.brake_lag = S(-1); }, Status::InvalidBrakeLag,
       "brake_lag"},
      {[](PredictiveStopParams<S>& p) { p.fire_time_filter = S(-1e-3); },
       Status::InvalidFireTimeFilter, "fire_time_filter"},
      {[](PredictiveStopParams<S>& p) { p.fire_time_filter = std::numeric_limits<S>::infinity(); },
       Status::InvalidFireTimeFilter, "fire_time_filter"},
      {[](PredictiveStopParams<S>& p) { p.rest_compliance = S(-1e-3); },
       Status::InvalidRestCompliance, "rest_compliance"},
      {[](PredictiveStopParams<S>& p) { p.rest_compliance = std::numeric_limits<S>::quiet_NaN(); },
       Status::InvalidRestCompliance, "rest_compliance"},
      {[](PredictiveStopParams<S>& p) { p.rest_compliance = std::numeric_limits<S>::infinity(); },
       Status::InvalidRestCompliance, "rest_compliance"},
      {[](PredictiveStopParams<S>& p) { p.rest_compliance = S(3); },  // 0.12 rad > 0.1 rad
       Status::InvalidRestCompliance, "rest_compliance"},
      {[](PredictiveStopParams<S>& p) {  // a spring-back C·(T_b + T_c) beyond the scalar
         p.brake_torque = S(2);
         p.rest_compliance = std::numeric_limits<S>::max();
       },
       Status::InvalidRestCompliance, "rest_compliance"},
  };
  (void)nan;
  for (const Bad& bad : cases) {
    PredictiveStopParams<S> p;
    bad.mutate(p);
    PredictiveStop<S> ctrl;
    EXPECT_EQ(ctrl.configure(p), bad.status);
    EXPECT_STREQ(predstop::status_field(bad.status), bad.field);
    EXPECT_NE(std::string(predstop::status_message(bad.status)).find(bad.field),
              std::string::npos);
    // A rejected configuration leaves the controller unusable (it brakes), never half-set.
    EXPECT_EQ(ctrl.step({S(0), S(0), S(1), S(0)}).kind, CommandKind::Brake);
  }
}

}  // namespace

namespace {

TYPED_TEST(PredictiveStopTest, SpeedNoiseAtRestNeverBrakes) {
  using S = TypeParam;
  // At rest the speed estimate is noise of either sign; moving "away" must not count as having
  // passed the target: the direction of the move is latched from θ_ref − θ at the first sample.
  PredictiveStop<S> ctrl;
  PredictiveStopParams<S> p;
  p.target = S(1.5);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  std::mt19937_64 rng(4);
  for (int k = 0; k < 1000; ++k) {
    const S noise = static_cast<S>(uniform(rng, -0.05, 0.05));
    const auto cmd = ctrl.step({S(k) * S(1e-3), S(0), noise, S(0)});
    ASSERT_EQ(cmd.kind, CommandKind::Drive) << "sample " << k;
  }
  EXPECT_EQ(ctrl.phase(), StopPhase::Driving);
}

}  // namespace

namespace {

// The averaged command instant: t + τ is constant at constant speed and constant acceleration
// (eq. 8–16), so the average is exact there, whatever its time constant.
TYPED_TEST(PredictiveStopTest, AveragedFireTimeIsExactInTheIdealWorld) {
  using S = TypeParam;
  std::mt19937_64 rng(77);
  for (int n = 0; n < 500; ++n) {
    const Case c = random_case(rng, n % 2 == 1);
    PredictiveStopParams<S> p = params_for<S>(c);
    p.fire_time_filter = static_cast<S>(uniform(rng, 1e-3, 0.1));
    PredictiveStop<S> ctrl;
    ASSERT_EQ(ctrl.configure(p), Status::Ok);
    const double fire = first_fire_time<S>(ctrl, c.world, c.ts);
    ASSERT_TRUE(std::isfinite(fire));
    EXPECT_NEAR(c.world.rest_angle(fire), c.target, 5 * rest_tol<S>()) << "case " << n;
  }
}

// Paper numbers with white noise on θ̂ (0.02°) and ω̂ (0.02 rad/s): averaging the command
// instant over 30 ms shrinks the scatter of the rest angle, without a bias.
TYPED_TEST(PredictiveStopTest, AveragedFireTimeReducesNoiseScatter) {
  using S = TypeParam;
  const IdealWorld world{0.0, 2.5, 0.0, 40.0, 0.02};
  const double target = M_PI / 2;
  const double ts = 1e-3;
  auto scatter = [&](double filter, double& mean) {
    std::mt19937_64 rng(5);
    std::normal_distribution<double> angle_noise(0.0, 0.02 * M_PI / 180);
    std::normal_distribution<double> speed_noise(0.0, 0.02);
    double sum = 0, sum2 = 0;
    const int runs = 300;
    for (int n = 0; n < runs; ++n) {
      PredictiveStop<S> ctrl;
      PredictiveStopParams<S> p;
      p.target = S(target);
      p.sample_period = S(ts);
      p.use_acceleration = false;
      p.fire_time_filter = S(filter);
      EXPECT_EQ(ctrl.configure(p), Status::Ok);
      double fire = std::nan("");
      for (int k = 0; k < 2000 && std::isnan(fire); ++k) {
        const double t = k * ts;
        predstop::Estimate<S> e = world.measure<S>(t);
        e.angle += static_cast<S>(angle_noise(rng));
        e.speed += static_cast<S>(speed_noise(rng));
        const auto cmd = ctrl.step(e);
        if (cmd.kind == CommandKind::Brake) fire = static_cast<double>(cmd.fire_time);
      }
      EXPECT_TRUE(std::isfinite(fire));
      const double error = world.rest_angle(fire) - target;
      sum += error;
      sum2 += error * error;
    }
    mean = sum / runs;
    return std::sqrt(sum2 / runs - mean * mean);
  };
  double raw_mean = 0, averaged_mean = 0;
  const double raw = scatter(0.0, raw_mean);
  const double averaged = scatter(0.03, averaged_mean);
  EXPECT_LT(averaged, 0.4 * raw);
  EXPECT_LT(std::fabs(averaged_mean), 0.5 * raw);
}

// A new target starts a new average: the previous move's instant does not linger.
TYPED_TEST(PredictiveStopTest, NewTargetRestartsTheAverage) {
  using S = TypeParam;
  const IdealWorld world{0.0, 2.5, 0.0, 40.0, 0.02};
  PredictiveStopParams<S> p;
  p.target = S(10);
  p.fire_time_filter = S(0.05);
  PredictiveStop<S> ctrl;
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  for (int k = 0; k < 100; ++k) ctrl.step(world.measure<S>(k * 1e-3));
  ctrl.set_target(S(M_PI / 2));
  const double fire = first_fire_time<S>(ctrl, world, 1e-3);
  EXPECT_NEAR(world.rest_angle(fire), M_PI / 2, 5 * rest_tol<S>());
}

}  // namespace
