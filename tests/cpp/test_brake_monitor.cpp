// Brake monitor (deceleration monitoring of an SS1 stop, IEC 61800-5-2): synthetic speed
// estimates of a stop whose brake delivers a share k of its torque, after the dead time and
// with the first-order lag of kinematics.hpp; a healthy brake passes, a 30 % brake or a failed
// one is a BrakeFault within dead time + lag + 20 ms, on exact estimates and through the
// tracking observer on the paper's noisy sensor.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "predstop/brake_monitor.hpp"
#include "predstop/observer.hpp"

namespace {

using predstop::BrakeCheck;
using predstop::BrakeMonitor;
using predstop::BrakeMonitorParams;
using predstop::BrakeMonitorPhase;
using predstop::Estimate;
using predstop::Status;

constexpr double kTs = 1e-3;         // sample period [s]
constexpr double kCommand = 0.1;     // brake command instant t_c [s]
constexpr double kDead = 0.02;       // τ_d [s]
constexpr double kLag = 0.005;       // τ_b [s]
constexpr double kDecel = 40.0;      // a_e of the healthy brake: 0.02 N·m / 5e-4 kg·m² [rad/s²]

//! The stop: ω0 until t_c + τ_d, then ω̇ = −(a_c + k·a_e·(1 − e^{−u/τ_b})) − load, until rest.
struct SyntheticStop {
  double speed0 = 2.5;      // ω0, signed [rad/s]
  double share = 1.0;       // k, share of the brake torque delivered
  double friction = 0.0;    // a_c, acting at once [rad/s²]
  double load = 0.0;        // deceleration lost to a load (negative: it accelerates) [rad/s²]

  double speed(double t) const {
    const double u = t - kCommand - kDead;
    const double dir = speed0 > 0 ? 1.0 : -1.0;
    if (u <= 0) return speed0;
    const double brake = share * kDecel * (u - kLag * (1.0 - std::exp(-u / kLag)));
    const double v = std::abs(speed0) - brake - (friction - load) * u;
    if (v <= 0 && friction - load + share * kDecel > 0) return 0.0;
    return dir * v;
  }
};

template <class Scalar>
BrakeMonitorParams<Scalar> monitor_params(bool motor_braking = false) {
  BrakeMonitorParams<Scalar> p;
  p.expected_deceleration = Scalar(kDecel);
  p.dead_time = Scalar(kDead);
  p.brake_lag = Scalar(kLag);
  p.fraction = Scalar(0.5);
  p.window = Scalar(0.01);
  p.rest_speed = Scalar(1e-3);
  p.motor_braking = motor_braking;
  return p;
}

//! Runs the monitor over the stop for 1 s; returns the last check.
template <class Scalar>
BrakeCheck<Scalar> run(BrakeMonitor<Scalar>& m, const SyntheticStop& stop, double noise_rms = 0,
                       unsigned seed = 1) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, noise_rms > 0 ? noise_rms : 1.0);
  BrakeCheck<Scalar> last;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * kTs;
    if (k == static_cast<int>(std::lround(kCommand / kTs))) m.arm(Scalar(kCommand));
    const double w = stop.speed(t) + (noise_rms > 0 ? noise(rng) : 0.0);
    last = m.update(Estimate<Scalar>{Scalar(t), Scalar(0), Scalar(w), Scalar(0)});
    if (last.status != Status::Ok) break;
  }
  return last;
}

template <class Scalar>
class BrakeMonitorTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BrakeMonitorTest, Scalars);

TYPED_TEST(BrakeMonitorTest, AHealthyBrakePassesAndTheStopEndsAtRest) {
  using S = TypeParam;
  for (double w0 : {2.5, -2.5, 0.5, 20.0}) {
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    SyntheticStop stop;
    stop.speed0 = w0;
    const auto c = run(m, stop);
    EXPECT_EQ(c.status, Status::Ok) << w0 << " at " << c.fault_time;
    EXPECT_EQ(c.phase, BrakeMonitorPhase::Stopped) << w0;
    EXPECT_FALSE(c.motor_braking);
  }
}

TYPED_TEST(BrakeMonitorTest, ABrakeAtThirtyPercentIsDetectedWithinDeadTimeLagAnd20ms) {
  using S = TypeParam;
  for (bool motor : {false, true}) {
    for (double w0 : {2.5, -2.5, 20.0}) {
      BrakeMonitor<S> m;
      ASSERT_EQ(m.configure(monitor_params<S>(motor)), Status::Ok);
      SyntheticStop stop;
      stop.speed0 = w0;
      stop.share = 0.3;
      const auto c = run(m, stop);
      EXPECT_EQ(c.status, Status::BrakeFault) << w0;
      EXPECT_EQ(c.phase, BrakeMonitorPhase::Fault);
      EXPECT_GE(double(c.fault_time), kCommand + kDead + kLag);
      EXPECT_LE(double(c.fault_time), kCommand + kDead + kLag + 0.020 + 1e-9) << w0;
      EXPECT_EQ(c.motor_braking, motor);
      EXPECT_EQ(double(c.direction), w0 > 0 ? 1.0 : -1.0);
      EXPECT_LT(c.measured_deceleration, c.required_deceleration);
      // 30 % of the lag-weighted expectation (the required value is half of it).
      EXPECT_NEAR(double(c.measured_deceleration), 0.3 * 2.0 * double(c.required_deceleration),
                  1e-3 * kDecel);
      // Latched: later samples do not clear it.
      EXPECT_EQ(m.update({S(0.9), S(0), S(0), S(0)}).status, Status::BrakeFault);
    }
  }
}

TYPED_TEST(BrakeMonitorTest, AFailedBrakeAndALoadThatWinsAreBrakeFaults) {
  using S = TypeParam;
  SyntheticStop failed;
  failed.share = 0.0;
  SyntheticStop runaway;  // the load accelerates the shaft more than the brake decelerates it
  runaway.load = 60.0;
  for (const auto& stop : {failed, runaway}) {
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>(true)), Status::Ok);
    const auto c = run(m, stop);
    EXPECT_EQ(c.status, Status::BrakeFault);
    EXPECT_LE(double(c.fault_time), kCommand + kDead + kLag + 0.020 + 1e-9);
    EXPECT_TRUE(c.motor_braking);
  }
}

//! The stop seen through the tracking observer: angle of the synthetic stop (integrated at
//! 0.1 ms) + 0.05° rms noise, the paper's sensor, sampled at 1 kHz. Returns the last check.
template <class Scalar>
BrakeCheck<Scalar> run_observed(BrakeMonitor<Scalar>& m, const SyntheticStop& stop, unsigned seed) {
  predstop::TrackingObserverParams<Scalar> op;
  op.bandwidth = Scalar(200);
  op.acceleration_filter_time = Scalar(0.02);  // (tf + Ts)·bw = 4.2: well damped
  op.sample_period = Scalar(kTs);
  predstop::TrackingObserver<Scalar> observer;
  if (observer.configure(op) != Status::Ok) return {};
  observer.reset(Scalar(stop.speed0));
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 0.05 * 3.141592653589793 / 180.0);
  double angle = 0;
  BrakeCheck<Scalar> last;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * kTs;
    if (k > 0) {
      for (int i = 0; i < 10; ++i) {
        const double s0 = t - kTs + i * kTs / 10;
        angle += 0.5 * (stop.speed(s0) + stop.speed(s0 + kTs / 10)) * kTs / 10;
      }
    }
    observer.update(Scalar(t), Scalar(angle + noise(rng)));
    if (k == static_cast<int>(std::lround(kCommand / kTs))) m.arm(Scalar(kCommand));
    last = m.update(observer.estimate());
    if (last.status != Status::Ok) break;
  }
  return last;
}

TYPED_TEST(BrakeMonitorTest, ThroughTheTrackingObserverAWeakBrakeIsCaughtAndAHealthyOneIsNot) {
  using S = TypeParam;
  // The check waits for the estimate too: dead time + 10 ms (≈ 2/bw) before it starts.
  const double estimate_lag = 0.010;
  double latest = 0;
  int false_trips = 0;
  int missed = 0;
  int first_window = 0;
  for (unsigned seed = 1; seed <= 40; ++seed) {
    BrakeMonitorParams<S> p = monitor_params<S>();
    p.dead_time = S(kDead + estimate_lag);
    p.rest_speed = S(0.05);  // a noisy estimate never reads exactly 0
    BrakeMonitor<S> healthy;
    ASSERT_EQ(healthy.configure(p), Status::Ok);
    false_trips += run_observed(healthy, SyntheticStop{}, seed).status != Status::Ok;
    BrakeMonitor<S> weak;
    ASSERT_EQ(weak.configure(p), Status::Ok);
    SyntheticStop weak_stop;
    weak_stop.share = 0.3;
    const auto c = run_observed(weak, weak_stop, seed);
    if (c.status == Status::BrakeFault) {
      const double after = double(c.fault_time) - (kCommand + kDead + kLag);
      latest = std::max(latest, after);
      first_window += after <= estimate_lag + 0.020 + 1e-9;
    } else {
      ++missed;
    }
  }
  EXPECT_EQ(false_trips, 0);
  EXPECT_EQ(missed, 0);
  // Detected in the first or second window after dead time + lag + the estimate's 10 ms (a
  // window lost to noise costs one window, T_w = 10 ms, plus a sample).
  EXPECT_LE(latest, estimate_lag + 2 * 0.010 + 2 * kTs + 1e-9);
  std::printf("through the observer: weak brake detected at most %.1f ms after dead time + lag "
              "(%d of 40 within 20 ms of the estimate allowance)\n",
              latest * 1e3, first_window);
}

TYPED_TEST(BrakeMonitorTest, FrictionCountsAndAStopInsideTheFirstWindowPasses) {
  using S = TypeParam;
  BrakeMonitor<S> m;
  ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
  SyntheticStop slow;
  slow.speed0 = 0.05;  // at rest 1–2 ms after the check starts
  EXPECT_EQ(run(m, slow).phase, BrakeMonitorPhase::Stopped);
  // A 30 % brake plus strong friction still decelerates by more than half of a_e: no fault.
  BrakeMonitor<S> f;
  ASSERT_EQ(f.configure(monitor_params<S>()), Status::Ok);
  SyntheticStop with_friction;
  with_friction.share = 0.3;
  with_friction.friction = 20.0;
  EXPECT_EQ(run(f, with_friction).status, Status::Ok);
}

TYPED_TEST(BrakeMonitorTest, NothingIsCheckedBeforeArmingOrInsideTheDeadTimeAndLag) {
  using S = TypeParam;
  BrakeMonitor<S> m;
  ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
  for (int k = 0; k < 100; ++k) {  // the shaft accelerates: no brake command, no check
    const auto c = m.update({S(k * kTs), S(0), S(1.0 + k * 0.1), S(0)});
    ASSERT_EQ(c.status, Status::Ok);
    ASSERT_EQ(c.phase, BrakeMonitorPhase::Idle);
  }
  m.arm(S(0.1));
  for (int k = 100; k <= 124; ++k) {  // up to t_c + τ_d + τ_b: still accelerating, no fault
    const auto c = m.update({S(k * kTs), S(0), S(1.0 + k * 0.1), S(0)});
    ASSERT_EQ(c.status, Status::Ok) << k;
    ASSERT_EQ(c.phase, BrakeMonitorPhase::Waiting) << k;
  }
  EXPECT_EQ(m.update({S(0.125), S(0), S(13.5), S(0)}).phase, BrakeMonitorPhase::Checking);
  m.reset();
  EXPECT_EQ(m.phase(), BrakeMonitorPhase::Idle);
}

TYPED_TEST(BrakeMonitorTest, SamplesThatCannotBeJudgedLatchAFault) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  {
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    m.arm(S(0));
    ASSERT_EQ(m.update({S(0.001), S(0), S(2), S(0)}).status, Status::Ok);
    const auto c = m.update({S(0.002), S(0), nan, S(0)});
    EXPECT_EQ(c.status, Status::NonFiniteMeasurement);
    EXPECT_EQ(c.phase, BrakeMonitorPhase::Fault);
    EXPECT_EQ(m.update({S(0.003), S(0), S(2), S(0)}).status, Status::NonFiniteMeasurement);
  }
  {
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    m.arm(S(0));
    ASSERT_EQ(m.update({S(0.5), S(0), S(2), S(0)}).status, Status::Ok);
    EXPECT_EQ(m.update({S(0.1), S(0), S(2), S(0)}).status, Status::NonIncreasingTime);
  }
  {
    BrakeMonitor<S> m;
    m.arm(S(0));
    EXPECT_EQ(m.update({S(0.1), S(0), S(2), S(0)}).status, Status::NotConfigured);
  }
  {
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    m.arm(std::numeric_limits<S>::infinity());
    EXPECT_EQ(m.update({S(0.1), S(0), S(2), S(0)}).status, Status::NonFiniteMeasurement);
  }
}

TYPED_TEST(BrakeMonitorTest, RejectsInvalidParametersNamingTheField) {
  using S = TypeParam;
  const auto check = [](auto mutate, Status expected, const char* field) {
    auto p = monitor_params<S>();
    mutate(p);
    BrakeMonitor<S> m;
    EXPECT_EQ(m.configure(p), expected);
    EXPECT_STREQ(predstop::status_field(expected), field);
    EXPECT_FALSE(m.configured());
  };
  const S inf = std::numeric_limits<S>::infinity();
  check([](auto& p) { p.expected_deceleration = S(0); }, Status::InvalidDeceleration,
        "deceleration");
  check([&](auto& p) { p.dead_time = inf; }, Status::InvalidDeadTime, "dead_time");
  check([](auto& p) { p.brake_lag = S(-1); }, Status::InvalidBrakeLag, "brake_lag");
  check([](auto& p) { p.fraction = S(0); }, Status::InvalidBrakeFraction, "fraction");
  check([](auto& p) { p.fraction = S(1.5); }, Status::InvalidBrakeFraction, "fraction");
  check([](auto& p) { p.window = S(0); }, Status::InvalidMonitorWindow, "window");
  check([](auto& p) { p.rest_speed = S(-1); }, Status::InvalidRestSpeed, "rest_speed");
  EXPECT_STRNE(predstop::status_message(Status::BrakeFault), "unknown status");
}

TYPED_TEST(BrakeMonitorTest, ExpectedMeanFollowsTheBrakeLag) {
  using S = TypeParam;
  BrakeMonitor<S> m;
  ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
  m.arm(S(kCommand));
  // Over [τ_b, 3τ_b] after the dead time: a_e·(1 − τ_b(e^-1 − e^-3)/(2τ_b)).
  const double t0 = kCommand + kDead + kLag;
  const double expected = kDecel * (1.0 - (std::exp(-1.0) - std::exp(-3.0)) / 2.0);
  EXPECT_NEAR(double(m.expected_mean(S(t0), S(t0 + 2 * kLag))), expected, 1e-4 * expected);
}

}  // namespace
