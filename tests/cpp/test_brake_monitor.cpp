// Brake monitor (deceleration monitoring of an SS1 stop, IEC 61800-5-2): synthetic angles of a
// stop whose brake delivers a share k of its torque, after the dead time and with the
// first-order lag of kinematics.hpp. A healthy brake passes; a 30 % brake, a failed one or a load
// that wins is a BrakeFault within dead time + lag + 20 ms on exact angles; on the paper's noisy
// 12-bit sensor at 1 kHz and 250 Hz a 30 % brake is suspected within dead time + lag + 20 ms and
// the fault confirmed later, while a healthy one is suspected now and then and never confirmed.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>

#include "predstop/brake_monitor.hpp"

namespace {

using predstop::BrakeCheck;
using predstop::BrakeMonitor;
using predstop::BrakeMonitorParams;
using predstop::BrakeMonitorPhase;
using predstop::Estimate;
using predstop::Status;
using predstop::kBrakeMonitorConfidence;
using predstop::kBrakeMonitorFaultMargin;
using predstop::kBrakeMonitorSuspicionMargin;

constexpr double kTs = 1e-3;         // sample period [s]
constexpr double kCommand = 0.1003;  // brake command instant t_c, between samples [s]
constexpr double kDead = 0.02;       // τ_d [s]
constexpr double kLag = 0.005;       // τ_b [s]
constexpr double kDecel = 40.0;      // a_e of the healthy brake: 0.02 N·m / 5e-4 kg·m² [rad/s²]
constexpr double kDeadline = kCommand + kDead + kLag + 0.020;  // latest detection allowed [s]
constexpr double kPi = 3.141592653589793;

//! The stop along its direction: speed ω0 + c·u until the bridge goes off at u = τ_d (c, the
//! drive's acceleration, also before t_c), then ω̇ = −(a_c − load) − k·a_e·(1 − e^{−s/τ_b})
//! until rest, where it stays.
struct SyntheticStop {
  double speed0 = 2.5;       // ω at t_c, signed [rad/s]
  double drive_accel = 0.0;  // c, along the motion, until the bridge is off [rad/s²]
  double share = 1.0;        // k, share of the brake torque delivered
  double friction = 0.0;     // a_c, acting once the bridge is off [rad/s²]
  double load = 0.0;         // acceleration a load adds along the motion [rad/s²]

  double direction() const { return speed0 > 0 ? 1.0 : -1.0; }
  double coast() const { return friction - load; }
  // Along the motion, after the bridge is off (s >= 0), ignoring rest.
  double free_speed(double s) const {
    const double va = std::abs(speed0) + drive_accel * kDead;
    return va - coast() * s - share * kDecel * (s - kLag * (1.0 - std::exp(-s / kLag)));
  }
  double free_angle(double s) const {
    const double va = std::abs(speed0) + drive_accel * kDead;
    const double g = 0.5 * s * s - kLag * s + kLag * kLag * (1.0 - std::exp(-s / kLag));
    return va * s - 0.5 * coast() * s * s - share * kDecel * g;
  }
  //! The instant after the bridge is off at which the shaft rests (∞: it never does) [s].
  double rest() const {
    if (free_speed(10.0) > 0) return std::numeric_limits<double>::infinity();
    double lo = 0, hi = 10.0;
    for (int i = 0; i < 200; ++i) (free_speed(0.5 * (lo + hi)) > 0 ? lo : hi) = 0.5 * (lo + hi);
    return lo;
  }
  //! (angle, speed) at t, both signed.
  void at(double t, double rest_s, double& angle, double& speed) const {
    const double u = t - kCommand;
    const double d = direction();
    if (u <= kDead) {
      angle = d * (std::abs(speed0) * u + 0.5 * drive_accel * u * u);
      speed = d * (std::abs(speed0) + drive_accel * u);
      return;
    }
    const double angle_a = std::abs(speed0) * kDead + 0.5 * drive_accel * kDead * kDead;
    const double s = std::min(u - kDead, rest_s);
    angle = d * (angle_a + free_angle(s));
    speed = u - kDead >= rest_s ? 0.0 : d * free_speed(s);
  }
};

template <class Scalar>
BrakeMonitorParams<Scalar> monitor_params(bool motor_braking = false) {
  BrakeMonitorParams<Scalar> p;
  p.expected_deceleration = Scalar(kDecel);
  p.dead_time = Scalar(kDead);
  p.brake_lag = Scalar(kLag);
  p.fraction = Scalar(0.68);
  p.window = Scalar(0.02);
  p.history = Scalar(0.04);
  p.rest_speed = Scalar(1e-3);
  p.motor_braking = motor_braking;
  return p;
}

//! What run() saw of the suspicion: its first instant (NaN without) [s].
struct Seen {
  double suspect_time = std::numeric_limits<double>::quiet_NaN();
};

//! Runs the monitor over the stop from t = 0 to 1 s, sampled every ts, with optional white angle
//! noise [rad] and a 12-bit quantization; the speed it sees is exact. Returns the last check.
template <class Scalar>
BrakeCheck<Scalar> run(BrakeMonitor<Scalar>& m, const SyntheticStop& stop, double noise_rms = 0,
                       unsigned seed = 1, bool quantize = false, double ts = kTs,
                       Seen* seen = nullptr) {
  std::mt19937_64 rng(seed);
  std::normal_distribution<double> noise(0.0, 1.0);
  const double lsb = 2.0 * kPi / 4096.0;
  const double rest_s = stop.rest();
  BrakeCheck<Scalar> last;
  bool armed = false;
  const int samples = static_cast<int>(std::lround(1.0 / ts));
  for (int k = 0; k <= samples; ++k) {
    const double t = k * ts;
    if (!armed && t >= kCommand) {
      m.arm(Scalar(kCommand));
      armed = true;
    }
    double angle = 0, speed = 0;
    stop.at(t, rest_s, angle, speed);
    angle += 1.0 + noise_rms * noise(rng);  // 1 rad: away from 0
    if (quantize) angle = lsb * std::round(angle / lsb);
    last = m.update(Estimate<Scalar>{Scalar(t), Scalar(angle), Scalar(speed), Scalar(0)});
    if (seen && last.suspected && std::isnan(seen->suspect_time)) seen->suspect_time = t;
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
  for (double w0 : {2.5, -2.5, 0.5, 7.0}) {
    for (double accel : {0.0, 25.0, -10.0}) {
      BrakeMonitor<S> m;
      ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
      SyntheticStop stop;
      stop.speed0 = w0;
      stop.drive_accel = accel;
      const auto c = run(m, stop);
      EXPECT_EQ(c.status, Status::Ok) << w0 << " " << accel << " at " << predstop::seconds_of(c.fault_time);
      EXPECT_EQ(c.phase, BrakeMonitorPhase::Stopped) << w0 << " " << accel;
      EXPECT_FALSE(c.motor_braking);
    }
  }
}

TYPED_TEST(BrakeMonitorTest, ABrakeAtThirtyPercentIsDetectedWithinDeadTimeLagAnd20ms) {
  using S = TypeParam;
  for (bool motor : {false, true}) {
    for (double w0 : {2.5, -2.5, 7.0}) {
      for (double accel : {0.0, 25.0}) {  // at cruise, or still on the start ramp
        BrakeMonitor<S> m;
        ASSERT_EQ(m.configure(monitor_params<S>(motor)), Status::Ok);
        SyntheticStop stop;
        stop.speed0 = w0;
        stop.share = 0.3;
        stop.drive_accel = accel;
        const auto c = run(m, stop);
        EXPECT_EQ(c.status, Status::BrakeFault) << w0;
        EXPECT_EQ(c.phase, BrakeMonitorPhase::Fault);
        EXPECT_GE(double(c.fault_time), kCommand + kDead + kLag);
        EXPECT_LE(double(c.fault_time), kDeadline + 1e-9) << w0;
        EXPECT_EQ(c.motor_braking, motor);
        EXPECT_EQ(double(c.direction), w0 > 0 ? 1.0 : -1.0);
        // The fit of exact angles measures the brake's share itself.
        EXPECT_NEAR(double(c.measured_deceleration), 0.3 * kDecel, 2e-3 * kDecel) << w0 << " " << accel;
        EXPECT_NEAR(double(c.required_deceleration), 0.68 * kDecel, 1e-6 * kDecel);
        // Latched: later samples do not clear it.
        EXPECT_EQ(m.update({S(0.9), S(1), S(0), S(0)}).status, Status::BrakeFault);
      }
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
    EXPECT_LE(double(c.fault_time), kDeadline + 1e-9);
    EXPECT_TRUE(c.motor_braking);
  }
}

//! Upper end of a count's one-sided 99.9 % band for `n` trials at a rate `p` (normal
//! approximation, at least one: a rate of 0 still allows the design's ~1e-5).
double count_bound(int n, double p) {
  const double mean = n * p;
  return std::max(1.0, mean + 3.1 * std::sqrt(mean * (1.0 - p)) + 0.5);
}

//! The paper's sensor (0.05° rms white noise and a 12-bit quantization, ≈ 1 mrad rms per
//! sample) and friction (T_c/J = 4 rad/s², known): 44 rad/s² healthy, 16 at 30 %.
template <class S>
BrakeMonitorParams<S> papers_sensor_params() {
  const double noise = 0.05 * kPi / 180.0;
  const double lsb = 2.0 * kPi / 4096.0;
  auto p = monitor_params<S>();
  p.expected_deceleration = S(kDecel + 4.0);
  p.coast_deceleration = S(4.0);
  p.angle_noise = S(std::sqrt(noise * noise + lsb * lsb / 12.0));
  return p;
}

TYPED_TEST(BrakeMonitorTest, OnThePapersSensorAWeakBrakeIsSuspectedInTimeAndConfirmedAHealthyOneNever) {
  using S = TypeParam;
  const double noise = 0.05 * kPi / 180.0;
  const auto p = papers_sensor_params<S>();
  // Per rate: the healthy stops' suspicion rate expected from the fit's σ at its first
  // judgement with these 40 ms of history (σ ≈ 4 rad/s² at 1 kHz: 14/σ − k_s = 1.5 σ, 6.7 %; at
  // 250 Hz σ ≈ 8–13 by the phase: ~62 %), at most.
  struct Rate {
    double ts;
    int healthy;
    int weak;
    double suspicion;  // design rate of a healthy stop's (false) suspicion, at most
  };
  for (const Rate rate : {Rate{1e-3, 2000, 200, 0.067}, Rate{4e-3, 2000, 200, 0.62}}) {
    int suspected = 0, confirmed = 0, weak_in_time = 0, weak_confirmed = 0, weak_late = 0;
    double latest_confirmation = 0;
    for (int i = 0; i < rate.healthy; ++i) {
      const unsigned seed = 1 + static_cast<unsigned>(i);
      SyntheticStop healthy;
      healthy.drive_accel = i % 2 ? 25.0 : 0.0;  // at cruise, or still on the start ramp
      healthy.friction = 4.0;
      BrakeMonitor<S> h;
      ASSERT_EQ(h.configure(p), Status::Ok);
      Seen seen;
      const auto c = run(h, healthy, noise, seed, true, rate.ts, &seen);
      suspected += !std::isnan(seen.suspect_time);
      confirmed += c.status != Status::Ok;
      if (i >= rate.weak) continue;
      SyntheticStop weak = healthy;
      weak.share = 0.3;
      BrakeMonitor<S> w;
      ASSERT_EQ(w.configure(p), Status::Ok);
      Seen weak_seen;
      const auto d = run(w, weak, noise, 100000 + seed, true, rate.ts, &weak_seen);
      weak_in_time += weak_seen.suspect_time <= kDeadline + 1e-9;
      weak_late += std::isnan(weak_seen.suspect_time) || weak_seen.suspect_time > kDeadline + 1e-9;
      if (d.status == Status::BrakeFault) {
        ++weak_confirmed;
        latest_confirmation = std::max(latest_confirmation, double(d.fault_time) - kCommand);
        EXPECT_GE(double(d.fault_time) + 1e-6, weak_seen.suspect_time);  // acting comes first
      }
    }
    SCOPED_TRACE(rate.ts);
    // A healthy brake is never confirmed faulty (4.5 σ at the first judgement: ~1e-5 a stop).
    EXPECT_LE(confirmed, count_bound(rate.healthy, 1e-5) - 1.0);
    // It is suspected at most at the design rate (its band for this many stops).
    EXPECT_LE(suspected, count_bound(rate.healthy, rate.suspicion));
    // A 30 % brake is suspected within τ_d + τ_b + 20 ms (missed with <= 4e-4 a stop) ...
    EXPECT_LE(weak_late, count_bound(rate.weak, 4e-4) - 1.0);
    EXPECT_EQ(weak_in_time + weak_late, rate.weak);
    // ... and the fault is confirmed before the stop ends (156 ms at 16 rad/s² from 2.5 rad/s).
    EXPECT_EQ(weak_confirmed, rate.weak);
    EXPECT_LE(latest_confirmation, 0.1);
    std::printf("%g Hz: healthy suspected %d / %d, confirmed %d; 30 %% brake suspected in time "
                "%d / %d, confirmed %d, latest %.1f ms after the command\n",
                1.0 / rate.ts, suspected, rate.healthy, confirmed, weak_in_time, rate.weak,
                weak_confirmed, 1e3 * latest_confirmation);
  }
}

TYPED_TEST(BrakeMonitorTest, ASlowStopsWeakBrakeIsSuspectedEvenWhenItsNoisyFitReadsRest) {
  // From 30–45 °/s a healthy brake rests within ~15 ms of the onset, a 30 % one after ~40 ms:
  // at 250 Hz the first judgement has five noisy samples past the onset, and their curvature
  // often reads the weak brake's shaft at rest within two samples (the fitted speed). The shaft
  // still moves under a brake at the threshold, which the fit cannot rule out: suspected in
  // time. (Before that rule, 27 of these 200 passed unsuspected.) A healthy one at the
  // same speeds is never confirmed faulty.
  using S = TypeParam;
  const double noise = 0.05 * kPi / 180.0;
  const auto p = papers_sensor_params<S>();
  constexpr int kStops = 200;
  int weak_in_time = 0, healthy_confirmed = 0;
  for (int i = 0; i < kStops; ++i) {
    const unsigned seed = 7 + static_cast<unsigned>(i);
    SyntheticStop weak;
    weak.speed0 = (30.0 + 15.0 * i / kStops) * kPi / 180.0;
    weak.friction = 4.0;
    weak.share = 0.3;
    BrakeMonitor<S> w;
    ASSERT_EQ(w.configure(p), Status::Ok);
    Seen seen;
    run(w, weak, noise, seed, true, 4e-3, &seen);
    weak_in_time += seen.suspect_time <= kDeadline + 1e-9;
    SyntheticStop healthy = weak;
    healthy.share = 1.0;
    BrakeMonitor<S> h;
    ASSERT_EQ(h.configure(p), Status::Ok);
    healthy_confirmed += run(h, healthy, noise, 50000 + seed, true, 4e-3).status != Status::Ok;
  }
  EXPECT_EQ(weak_in_time, kStops);
  EXPECT_EQ(healthy_confirmed, 0);
  std::printf("30-45 deg/s at 250 Hz: 30 %% brake suspected in time %d / %d\n", weak_in_time,
              kStops);
}

TYPED_TEST(BrakeMonitorTest, TheHealthySpreadWidensTheJudgementAndTheLagsShareFades) {
  using S = TypeParam;
  // A healthy brake at the edge of its torque scatter: 3 σ weak (91 % of its torque, 3 % σ).
  auto plain = papers_sensor_params<S>();
  plain.angle_noise = S(0);
  auto spread = plain;
  spread.deceleration_std = S(0.03 * kDecel);
  spread.brake_lag_std = S(5e-4);
  SyntheticStop edge;
  edge.speed0 = 7.0;
  edge.friction = 4.0;
  edge.share = 0.91;
  BrakeMonitor<S> m;
  ASSERT_EQ(m.configure(spread), Status::Ok);
  m.arm(S(kCommand));
  const double rest_s = edge.rest();
  double first_std = 0, last_std = 0;
  for (int k = 0; k <= 1000; ++k) {
    const double t = k * kTs;
    double angle = 0, speed = 0;
    edge.at(t, rest_s, angle, speed);
    const auto c = m.update(Estimate<S>{S(t), S(angle + 1.0), S(speed), S(0)});
    ASSERT_EQ(c.status, Status::Ok) << t;
    if (c.phase == BrakeMonitorPhase::Checking) {
      if (first_std == 0) first_std = double(c.deceleration_std);
      last_std = double(c.deceleration_std);
    }
    if (c.phase == BrakeMonitorPhase::Stopped) break;
  }
  // Noise-free: σ is the spread alone, √(σ_a² + (∂b̂/∂τ_b σ_τ)²); the lag's share fades as the
  // samples pin the deceleration down, σ_a stays.
  EXPECT_GT(first_std, 0.03 * kDecel * 1.05);
  EXPECT_LT(last_std, first_std);
  EXPECT_GE(last_std, 0.03 * kDecel * (1.0 - 1e-4));
  BrakeMonitor<S> unwidened;
  ASSERT_EQ(unwidened.configure(plain), Status::Ok);
  EXPECT_EQ(run(unwidened, edge).status, Status::Ok);  // 0.91 share: above the threshold anyway
}

TYPED_TEST(BrakeMonitorTest, FrictionCountsAndAStopBeforeTheFirstJudgementPasses) {
  using S = TypeParam;
  for (double w0 : {0.05, 0.5}) {  // at rest before t_c + τ_d + τ_b + T_w
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    SyntheticStop slow;
    slow.speed0 = w0;
    const auto c = run(m, slow);
    EXPECT_EQ(c.status, Status::Ok) << w0;
    EXPECT_EQ(c.phase, BrakeMonitorPhase::Stopped) << w0;
  }
  // A 30 % brake plus strong, known friction still decelerates by more than 68 % of a_e.
  auto p = monitor_params<S>();
  p.expected_deceleration = S(kDecel + 60.0);
  p.coast_deceleration = S(60.0);
  BrakeMonitor<S> f;
  ASSERT_EQ(f.configure(p), Status::Ok);
  SyntheticStop with_friction;
  with_friction.share = 0.3;
  with_friction.friction = 60.0;  // 72 of the expected 100 rad/s²
  with_friction.speed0 = 6.0;
  const auto c = run(f, with_friction);
  EXPECT_EQ(c.status, Status::Ok) << predstop::status_message(c.status) << " " << predstop::seconds_of(c.fault_time) << " "
                                  << c.measured_deceleration;
  EXPECT_NEAR(double(c.measured_deceleration), 60.0 + 0.3 * kDecel, 2e-3 * kDecel);
}

TYPED_TEST(BrakeMonitorTest, ANoisierSensorHoldsTheJudgementUntilTheFitIsPrecise) {
  using S = TypeParam;
  const double noise = 0.2 * kPi / 180.0;  // 4× the paper's: σ_b ≈ 18 rad/s² at the deadline
  int false_trips = 0;
  double earliest = 1.0;
  for (unsigned seed = 1; seed <= 50; ++seed) {
    auto p = monitor_params<S>();
    p.angle_noise = S(noise);
    SyntheticStop fast;
    fast.speed0 = 7.0;
    BrakeMonitor<S> h;
    ASSERT_EQ(h.configure(p), Status::Ok);
    false_trips += run(h, fast, noise, seed).status != Status::Ok;
    SyntheticStop weak = fast;
    weak.share = 0.3;
    BrakeMonitor<S> w;
    ASSERT_EQ(w.configure(p), Status::Ok);
    const auto c = run(w, weak, noise, 1000 + seed);
    ASSERT_EQ(c.status, Status::BrakeFault) << seed;
    earliest = std::min(earliest, double(c.fault_time));
    EXPECT_LE(kBrakeMonitorConfidence * double(c.deceleration_std),
              (1.0 - 0.68) * kDecel + 1e-6);
  }
  EXPECT_EQ(false_trips, 0);
  EXPECT_GT(earliest, kDeadline);  // later than on the paper's sensor: the fit needs the time
}

TYPED_TEST(BrakeMonitorTest, WithoutHistoryTheFitStillMeasuresTheBrake) {
  using S = TypeParam;
  auto p = monitor_params<S>();
  p.history = S(0);
  BrakeMonitor<S> m;
  ASSERT_EQ(m.configure(p), Status::Ok);
  SyntheticStop weak;
  weak.share = 0.3;
  const auto c = run(m, weak);
  EXPECT_EQ(c.status, Status::BrakeFault);
  EXPECT_NEAR(double(c.measured_deceleration), 0.3 * kDecel, 5e-3 * kDecel);
}

TYPED_TEST(BrakeMonitorTest, NothingIsJudgedBeforeArmingOrBeforeDeadTimeLagAndWindow) {
  using S = TypeParam;
  BrakeMonitor<S> m;
  ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
  double angle = 0;
  for (int k = 0; k < 100; ++k) {  // the shaft accelerates: no brake command, no check
    const double w = 1.0 + k * 0.1;
    angle += w * kTs;
    const auto c = m.update({S(k * kTs), S(angle), S(w), S(0)});
    ASSERT_EQ(c.status, Status::Ok);
    ASSERT_EQ(c.phase, BrakeMonitorPhase::Idle);
  }
  m.arm(S(0.1003));
  // Up to the sample before the last one at or before t_c + τ_d + τ_b + T_w = 0.1453 s: still
  // accelerating, nothing judged.
  for (int k = 100; k <= 144; ++k) {
    const double w = 1.0 + k * 0.1;
    angle += w * kTs;
    const auto c = m.update({S(k * kTs), S(angle), S(w), S(0)});
    ASSERT_EQ(c.status, Status::Ok) << k;
    ASSERT_EQ(c.phase, BrakeMonitorPhase::Waiting) << k;
  }
  // The first judgement: a shaft that keeps accelerating has no brake at all.
  const double w = 1.0 + 145 * 0.1;
  const auto c = m.update({S(0.145), S(angle + w * kTs), S(w), S(0)});
  EXPECT_TRUE(c.suspected);
  EXPECT_EQ(c.status, Status::BrakeFault);
  EXPECT_LT(double(c.measured_deceleration), 0.0);
  m.reset();
  EXPECT_EQ(m.phase(), BrakeMonitorPhase::Idle);
}

TYPED_TEST(BrakeMonitorTest, SamplesThatCannotBeJudgedLatchAFault) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  for (int which : {0, 1, 2}) {  // NaN speed, NaN angle, NaN time
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    m.arm(S(0));
    ASSERT_EQ(m.update({S(0.001), S(0), S(2), S(0)}).status, Status::Ok);
    Estimate<S> bad{S(0.002), S(0.002), S(2), S(0)};
    if (which == 0) {
      bad.speed = nan;
    } else if (which == 1) {
      bad.angle = nan;
    } else {
      bad.time = nan;
    }
    const auto c = m.update(bad);
    EXPECT_EQ(c.status, Status::NonFiniteMeasurement) << which;
    EXPECT_EQ(c.phase, BrakeMonitorPhase::Fault);
    EXPECT_EQ(m.update({S(0.003), S(0.004), S(2), S(0)}).status, Status::NonFiniteMeasurement);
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
  {  // finite but absurd angles overflow the fit: a fault, never a NaN verdict
    BrakeMonitor<S> m;
    ASSERT_EQ(m.configure(monitor_params<S>()), Status::Ok);
    m.arm(S(0));
    const S huge = std::numeric_limits<S>::max() / S(4);
    BrakeCheck<S> c;
    for (int k = 1; k <= 100 && c.status == Status::Ok; ++k)
      c = m.update({S(k * kTs), (k % 2 ? huge : -huge), S(2), S(0)});
    EXPECT_NE(c.status, Status::Ok);
    EXPECT_TRUE(std::isfinite(double(c.measured_deceleration)));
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
  check([](auto& p) { p.coast_deceleration = S(kDecel); }, Status::InvalidCoastDeceleration,
        "coast_deceleration");
  check([&](auto& p) { p.coast_deceleration = -inf; }, Status::InvalidCoastDeceleration,
        "coast_deceleration");
  check([&](auto& p) { p.dead_time = inf; }, Status::InvalidDeadTime, "dead_time");
  check([](auto& p) { p.brake_lag = S(-1); }, Status::InvalidBrakeLag, "brake_lag");
  check([](auto& p) { p.fraction = S(0); }, Status::InvalidBrakeFraction, "fraction");
  check([](auto& p) { p.fraction = S(1.5); }, Status::InvalidBrakeFraction, "fraction");
  check([](auto& p) { p.window = S(0); }, Status::InvalidMonitorWindow, "window");
  check([](auto& p) { p.history = S(-1e-3); }, Status::InvalidMonitorHistory, "history");
  check([&](auto& p) { p.angle_noise = inf; }, Status::InvalidAngleNoise, "angle_noise");
  check([](auto& p) { p.rest_speed = S(-1); }, Status::InvalidRestSpeed, "rest_speed");
  check([](auto& p) { p.deceleration_std = S(-1); }, Status::InvalidMonitorSpread,
        "deceleration_std");
  check([&](auto& p) { p.brake_lag_std = inf; }, Status::InvalidMonitorSpread, "deceleration_std");
  EXPECT_STRNE(predstop::status_message(Status::BrakeFault), "unknown status");
}

}  // namespace
