// Reactive stop (paper Fig. 1) in the ideal world: it fires at the first sample at or past the
// target and overshoots by the detection lag + ω·τ_d + ω²/(2ε) (eq. 5).
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "ideal_world.hpp"
#include "predstop/reactive_stop.hpp"

namespace {

using predstop::CommandKind;
using predstop::ReactiveStop;
using predstop::ReactiveStopParams;
using predstop::Status;
using predstop::StopPhase;
using predstop::testing::first_fire_time;
using predstop::testing::IdealWorld;
using predstop::testing::uniform;

template <class Scalar>
class ReactiveStopTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(ReactiveStopTest, Scalars);

TYPED_TEST(ReactiveStopTest, OvershootIsDelayTravelPlusBrakingDistance) {
  using S = TypeParam;
  std::mt19937_64 rng(5);
  const double tol = sizeof(S) == 8 ? 1e-9 : 2e-4;
  for (int n = 0; n < 2000; ++n) {
    const double dir = (n % 2) ? 1.0 : -1.0;
    const double w = dir * uniform(rng, 0.5, 10);
    const double decel = uniform(rng, 10, 500);
    const double td = uniform(rng, 0, 0.05);
    const double ts = std::pow(10.0, uniform(rng, -4, -2));
    const IdealWorld world{0.0, w, 0.0, decel, td};
    const double target = dir * uniform(rng, 0.5, 3.0);
    ReactiveStop<S> ctrl;
    ReactiveStopParams<S> p;
    p.target = S(target);
    ASSERT_EQ(ctrl.configure(p), Status::Ok);
    const double fire = first_fire_time<S>(ctrl, world, ts);
    // Independent expectation: the first sample instant at which |θ| >= |θ_ref|.
    const double expected_fire = std::ceil(target / w / ts - 1e-9) * ts;
    // float rounds θ_k and θ_ref, so a sample on the boundary may fall either side.
    ASSERT_NEAR(fire, expected_fire, sizeof(S) == 8 ? 1e-12 : ts * 1.001);
    const double overshoot = dir * (world.rest_angle(fire) - target);
    const double detection_lag = std::fabs(w) * (fire - target / w);
    const double formula = detection_lag + std::fabs(w) * td + w * w / (2 * decel);
    ASSERT_NEAR(overshoot, formula, tol * (1 + formula)) << "case " << n;
    ASSERT_GT(overshoot, std::fabs(w) * td + w * w / (2 * decel) - tol);
  }
}

TYPED_TEST(ReactiveStopTest, PaperNumbersOvershootAboutSevenDegrees) {
  using S = TypeParam;
  // 2.5 rad/s, τ_d = 20 ms, ε = 40 rad/s²: 0.05 + 0.078125 rad ≈ 7.34° plus the detection lag.
  const IdealWorld world{0.0, 2.5, 0.0, 40.0, 0.02};
  ReactiveStop<S> ctrl;
  ReactiveStopParams<S> p;
  p.target = S(M_PI / 2);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  const double fire = first_fire_time<S>(ctrl, world, 1e-3);
  const double overshoot_deg = (world.rest_angle(fire) - M_PI / 2) * 180 / M_PI;
  EXPECT_GT(overshoot_deg, 7.34);
  EXPECT_LT(overshoot_deg, 7.34 + 2.5e-3 * 180 / M_PI + 1e-6);
}

TYPED_TEST(ReactiveStopTest, FaultsOnNonFiniteAndBadParameters) {
  using S = TypeParam;
  ReactiveStop<S> ctrl;
  ReactiveStopParams<S> p;
  p.target = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(ctrl.configure(p), Status::InvalidTarget);
  p.target = S(1);
  p.rest_speed = S(-1);
  EXPECT_EQ(ctrl.configure(p), Status::InvalidRestSpeed);
  p.rest_speed = S(1e-3);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  const auto cmd = ctrl.step({S(0.01), S(0.2), std::numeric_limits<S>::quiet_NaN(), S(0)});
  EXPECT_EQ(cmd.kind, CommandKind::Brake);
  EXPECT_EQ(cmd.status, Status::Fault);
  EXPECT_TRUE(predstop::is_finite(cmd.fire_time));
  EXPECT_EQ(ctrl.phase(), StopPhase::Fault);
}

}  // namespace

namespace {

TYPED_TEST(ReactiveStopTest, SpeedNoiseAtRestNeverBrakes) {
  using S = TypeParam;
  ReactiveStop<S> ctrl;
  ReactiveStopParams<S> p;
  p.target = S(-1.5);
  ASSERT_EQ(ctrl.configure(p), Status::Ok);
  std::mt19937_64 rng(8);
  for (int k = 0; k < 1000; ++k) {
    const S noise = static_cast<S>(uniform(rng, -0.05, 0.05));
    ASSERT_EQ(ctrl.step({S(k) * S(1e-3), S(0), noise, S(0)}).kind, CommandKind::Drive);
  }
  // Once the move reaches the target it brakes, whatever the sign of the speed estimate.
  EXPECT_EQ(ctrl.step({S(1.001), S(-1.5), S(0.01), S(0)}).kind, CommandKind::Brake);
}

}  // namespace
