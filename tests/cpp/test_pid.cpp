// Position PID baseline: bounded integrator under saturation (anti-windup), no derivative kick
// on a setpoint step, first-order derivative filter, faults on bad input.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "predstop/pid.hpp"

namespace {

using predstop::CommandKind;
using predstop::Pid;
using predstop::PidParams;
using predstop::Status;

template <class Scalar>
class PidTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(PidTest, Scalars);

template <class S>
PidParams<S> params() {
  PidParams<S> p;
  p.kp = S(20);
  p.ki = S(200);
  p.kd = S(0.5);
  p.derivative_filter_time = S(2e-3);
  p.output_limit = S(2.5);
  p.sample_period = S(1e-3);
  return p;
}

TYPED_TEST(PidTest, IntegratorStaysBoundedUnderSaturation) {
  using S = TypeParam;
  Pid<S> pid;
  auto p = params<S>();
  p.target = S(100);  // far away: the output saturates for the whole run
  ASSERT_EQ(pid.configure(p), Status::Ok);
  for (int k = 0; k < 100000; ++k) {
    const auto cmd = pid.step({S(k) * S(1e-3), S(0), S(0), S(0)});
    ASSERT_EQ(cmd.kind, CommandKind::SpeedReference);
    ASSERT_EQ(cmd.speed_reference, S(2.5));
    ASSERT_LE(std::abs(pid.integral()), S(2.5));
  }
  // Without anti-windup the integral would be ki·e·t = 200·100·100 = 2e6; it is <= the limit.
  // Leaving saturation: once the error reverses the output follows immediately (no wind-down).
  pid.set_target(S(-1));
  const auto cmd = pid.step({S(100), S(0), S(0), S(0)});
  EXPECT_LT(cmd.speed_reference, S(0));
}

TYPED_TEST(PidTest, NoDerivativeKickOnSetpointStep) {
  using S = TypeParam;
  Pid<S> pid;
  auto p = params<S>();
  p.ki = S(0);
  p.kd = S(5);  // a derivative on the error would kick by kd·Δ/Ts = 5000
  p.output_limit = S(1e6);
  ASSERT_EQ(pid.configure(p), Status::Ok);
  for (int k = 0; k < 50; ++k) pid.step({S(k) * S(1e-3), S(0.3), S(0), S(0)});
  const S before = pid.step({S(0.05), S(0.3), S(0), S(0)}).speed_reference;
  pid.set_target(S(1.3));
  const S after = pid.step({S(0.051), S(0.3), S(0), S(0)}).speed_reference;
  EXPECT_NEAR(after - before, S(20) * S(1.3), S(1e-3));  // exactly kp·Δθ_ref
}

TYPED_TEST(PidTest, DerivativeFilterIsFirstOrder) {
  using S = TypeParam;
  Pid<S> pid;
  auto p = params<S>();
  p.kp = S(0);
  p.ki = S(0);
  p.kd = S(1);
  p.output_limit = S(1e6);
  ASSERT_EQ(pid.configure(p), Status::Ok);
  // Ramp θ = 2·t: the filtered rate approaches 2 with the filter's time constant.
  S last = 0;
  for (int k = 0; k <= 100; ++k) last = pid.step({S(k) * S(1e-3), S(2e-3) * S(k), S(0), S(0)}).speed_reference;
  EXPECT_NEAR(last, S(-2), S(1e-4));
  EXPECT_NEAR(pid.filtered_rate(), S(2), S(1e-4));
}

// Within ±δ of the target the P and I terms see no error (the output stays 0 on a shaft at rest
// in the band); outside it they see |e| − δ, so the output is continuous at the band's edge.
TYPED_TEST(PidTest, DeadbandShrinksTheErrorContinuously) {
  using S = TypeParam;
  auto p = params<S>();
  p.kd = S(0);
  p.deadband = S(0.01);
  for (const S angle : {S(0.995), S(1.005), S(1.0)}) {  // |e| <= δ
    Pid<S> pid;
    p.target = S(1);
    ASSERT_EQ(pid.configure(p), Status::Ok);
    for (int k = 0; k < 10; ++k)
      EXPECT_EQ(pid.step({S(k) * S(1e-3), angle, S(0), S(0)}).speed_reference, S(0));
    EXPECT_EQ(pid.integral(), S(0));
  }
  Pid<S> pid;
  p.target = S(1);
  p.ki = S(0);
  ASSERT_EQ(pid.configure(p), Status::Ok);
  // e = 0.05 rad: the P term sees 0.04 rad, kp·0.04 = 0.8 rad/s (1.0 rad/s without the band).
  EXPECT_NEAR(pid.step({S(0), S(0.95), S(0), S(0)}).speed_reference, S(0.8), S(1e-5));
  EXPECT_NEAR(pid.step({S(1e-3), S(1.05), S(0), S(0)}).speed_reference, S(-0.8), S(1e-5));
}

TYPED_TEST(PidTest, BadInputFaultsAndBadParametersAreNamed) {
  using S = TypeParam;
  Pid<S> pid;
  auto p = params<S>();
  p.kp = S(-1);
  EXPECT_EQ(pid.configure(p), Status::InvalidGains);
  p = params<S>();
  p.output_limit = S(0);
  EXPECT_EQ(pid.configure(p), Status::InvalidOutputLimit);
  p = params<S>();
  p.sample_period = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(pid.configure(p), Status::InvalidSamplePeriod);
  p = params<S>();
  p.deadband = S(-1e-3);
  EXPECT_EQ(pid.configure(p), Status::InvalidDeadband);
  p.deadband = std::numeric_limits<S>::infinity();
  EXPECT_EQ(pid.configure(p), Status::InvalidDeadband);
  p = params<S>();
  ASSERT_EQ(pid.configure(p), Status::Ok);
  const auto cmd = pid.step({S(0), std::numeric_limits<S>::infinity(), S(0), S(0)});
  EXPECT_EQ(cmd.kind, CommandKind::Brake);
  EXPECT_EQ(cmd.status, Status::Fault);
  EXPECT_TRUE(pid.faulted());
  EXPECT_FALSE(std::isnan(cmd.speed_reference));
}

}  // namespace
