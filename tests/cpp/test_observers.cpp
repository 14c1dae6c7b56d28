// Speed observers: the tracking observer and the (θ, ω, α) Kalman filter
// against a difference + first-order low-pass estimator at equal velocity lag; tracking of a
// 1000 rad/s² ramp, outlier gating, latency compensation, faults. Sensor as in the `paper`
// scenario: Ts = 1 ms, 0.05° rms angle noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <functional>
#include <limits>
#include <random>
#include <vector>

#include "predstop/kalman_observer.hpp"
#include "predstop/observer.hpp"

namespace {

using predstop::KalmanObserver;
using predstop::KalmanObserverParams;
using predstop::Status;
using predstop::TrackingObserver;
using predstop::TrackingObserverParams;

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180.0;
constexpr double kTs = 1e-3;               // sample period [s]
constexpr double kNoise = 0.05 * kDeg;     // angle noise [rad rms]

//! Reference tunings used throughout: lags of 20–40 ms, as suits a 2.5 rad/s cruise.
template <class Scalar>
TrackingObserverParams<Scalar> tracking_params() {
  TrackingObserverParams<Scalar> p;
  p.bandwidth = Scalar(50);
  p.acceleration_filter_time = Scalar(0.08);  // (tf + Ts)·bw ≈ 4: well damped
  p.sample_period = Scalar(kTs);
  return p;
}

template <class Scalar>
KalmanObserverParams<Scalar> kalman_params() {
  KalmanObserverParams<Scalar> p;
  p.process_noise = Scalar(10);
  p.measurement_noise = Scalar(kNoise * kNoise);
  return p;
}

template <class Observer>
struct Traits;
template <class Scalar>
struct Traits<TrackingObserver<Scalar>> {
  using S = Scalar;
  static constexpr const char* name = "tracking observer";
  static TrackingObserverParams<Scalar> params() { return tracking_params<Scalar>(); }
  static void set_gate(TrackingObserverParams<Scalar>& p) { p.outlier_gate = Scalar(1 * kDeg); }
};
template <class Scalar>
struct Traits<KalmanObserver<Scalar>> {
  using S = Scalar;
  static constexpr const char* name = "Kalman filter";
  static KalmanObserverParams<Scalar> params() { return kalman_params<Scalar>(); }
  static void set_gate(KalmanObserverParams<Scalar>& p) { p.outlier_gate = Scalar(5); }  // 5σ
};

template <class Observer, class Params>
Observer make(const Params& p) {
  Observer o;
  EXPECT_EQ(o.configure(p), Status::Ok);
  return o;
}

//! Speed estimates of an estimator over a sampled angle sequence.
using SpeedEstimator = std::function<std::vector<double>(const std::vector<double>&)>;

template <class Observer, class Params>
SpeedEstimator observer_speeds(const Params& p) {
  return [p](const std::vector<double>& angles) {
    using S = typename Traits<Observer>::S;
    Observer o = make<Observer>(p);
    std::vector<double> w;
    for (std::size_t k = 0; k < angles.size(); ++k) {
      o.update(S(double(k) * kTs), S(angles[k]));
      w.push_back(double(o.estimate().speed));
    }
    return w;
  };
}

//! The baseline: (θ_k − θ_{k−1})/Ts through a first-order low-pass of time constant τ.
SpeedEstimator baseline_speeds(double tau) {
  return [tau](const std::vector<double>& angles) {
    std::vector<double> w;
    double y = 0.0;
    for (std::size_t k = 0; k < angles.size(); ++k) {
      const double d = k == 0 ? 0.0 : (angles[k] - angles[k - 1]) / kTs;
      y = (tau * y + kTs * d) / (tau + kTs);
      w.push_back(y);
    }
    return w;
  };
}

//! Velocity lag: the response to an angle ramp θ = ω0·(t − t0) starting at t0, measured as the
//! time ω̂ needs to reach (1 − 1/e)·ω0 — the time constant for the first-order baseline.
double velocity_lag(const SpeedEstimator& f) {
  const double w0 = 10.0;
  const std::size_t k0 = 200;
  std::vector<double> angles(1500, 0.0);
  for (std::size_t k = k0; k < angles.size(); ++k) angles[k] = w0 * double(k - k0) * kTs;
  const std::vector<double> w = f(angles);
  const double level = (1.0 - std::exp(-1.0)) * w0;
  for (std::size_t k = k0 + 1; k < w.size(); ++k)
    if (w[k] >= level)
      return (double(k - 1 - k0) + (level - w[k - 1]) / (w[k] - w[k - 1])) * kTs;
  return std::numeric_limits<double>::infinity();
}

//! rms of ω̂ − ω at a constant 2.5 rad/s with 0.05° rms angle noise, after 1 s of settling.
double speed_noise_rms(const SpeedEstimator& f) {
  std::mt19937_64 rng(2024);
  std::normal_distribution<double> noise(0.0, kNoise);
  std::vector<double> angles;
  for (int k = 0; k < 5000; ++k) angles.push_back(2.5 * k * kTs + noise(rng));
  const std::vector<double> w = f(angles);
  double sum2 = 0.0;
  for (std::size_t k = 1000; k < w.size(); ++k) sum2 += (w[k] - 2.5) * (w[k] - 2.5);
  return std::sqrt(sum2 / double(w.size() - 1000));
}

//! The baseline time constant whose velocity lag equals `lag` (bisection; lag grows with τ).
double baseline_tau_for_lag(double lag) {
  double lo = 0.0, hi = 1.0;
  for (int i = 0; i < 60; ++i) {
    const double mid = 0.5 * (lo + hi);
    (velocity_lag(baseline_speeds(mid)) < lag ? lo : hi) = mid;
  }
  return 0.5 * (lo + hi);
}

template <class Observer>
class ObserverTest : public ::testing::Test {};
using Observers = ::testing::Types<TrackingObserver<float>, TrackingObserver<double>,
                                   KalmanObserver<float>, KalmanObserver<double>>;
TYPED_TEST_SUITE(ObserverTest, Observers);

TYPED_TEST(ObserverTest, ThreeTimesLessSpeedNoiseThanLowPassAtEqualLag) {
  using T = Traits<TypeParam>;
  const SpeedEstimator observer = observer_speeds<TypeParam>(T::params());
  const double lag = velocity_lag(observer);
  const double tau = baseline_tau_for_lag(lag);
  const double noise = speed_noise_rms(observer);
  const double baseline = speed_noise_rms(baseline_speeds(tau));
  std::printf("[%s, %s] velocity lag %.2f ms: omega noise %.4f rad/s rms; difference + "
              "low-pass (tau %.2f ms, lag %.2f ms): %.4f rad/s rms; ratio %.2f\n",
              T::name, sizeof(typename T::S) == 4 ? "float" : "double", lag * 1e3, noise,
              tau * 1e3, velocity_lag(baseline_speeds(tau)) * 1e3, baseline, baseline / noise);
  EXPECT_NEAR(velocity_lag(baseline_speeds(tau)), lag, 1e-6);
  EXPECT_GE(baseline / noise, 3.0);
}

// The lag/noise trade-off: the advantage over the low-pass grows as √(lag/Ts), so it is
// largest for the slow lags that suit a 2.5 rad/s cruise and shrinks toward bw·Ts → 0.5.
TEST(ObserverTradeoff, NoiseRatioAtEqualLagAcrossTunings) {
  const auto report = [](const char* name, double setting, const SpeedEstimator& f) {
    const double lag = velocity_lag(f);
    const double ratio = speed_noise_rms(baseline_speeds(baseline_tau_for_lag(lag))) /
                         speed_noise_rms(f);
    std::printf("[%s %g] velocity lag %.2f ms, noise ratio vs low-pass %.2f\n", name, setting,
                lag * 1e3, ratio);
    EXPECT_GT(ratio, 1.0);
    return ratio;
  };
  double previous = std::numeric_limits<double>::infinity();
  for (const double bw : {25.0, 50.0, 100.0, 200.0}) {
    auto p = tracking_params<double>();
    p.bandwidth = bw;
    p.acceleration_filter_time = 4.0 / bw;
    const double ratio = report("tracking bw", bw, observer_speeds<TrackingObserver<double>>(p));
    EXPECT_LT(ratio, previous);
    previous = ratio;
  }
  previous = std::numeric_limits<double>::infinity();
  for (const double q : {1.0, 10.0, 1e3, 1e5}) {
    auto p = kalman_params<double>();
    p.process_noise = q;
    const double ratio = report("Kalman q", q, observer_speeds<KalmanObserver<double>>(p));
    EXPECT_LT(ratio, previous);
    previous = ratio;
  }
}

TYPED_TEST(ObserverTest, TracksAnAccelerationRampWithoutSteadyBias) {
  using T = Traits<TypeParam>;
  using S = typename T::S;
  const double alpha = 1000.0;  // [rad/s²]
  for (const bool noisy : {false, true}) {
    TypeParam o = make<TypeParam>(T::params());
    std::mt19937_64 rng(9);
    std::normal_distribution<double> noise(0.0, noisy ? kNoise : 0.0);
    double sum_w = 0.0, sum_a = 0.0, sum_theta = 0.0;
    int n = 0;
    for (int k = 0; k < 1500; ++k) {
      const double t = k * kTs;
      const double tr = t < 0.2 ? 0.0 : t - 0.2;  // 10 rad/s cruise, then the ramp
      const double theta = 10.0 * t + 0.5 * alpha * tr * tr;
      const double w = 10.0 + alpha * tr;
      ASSERT_NE(o.update(S(t), S(theta + noise(rng))), Status::Fault);
      if (k >= 1200) {  // one second into the ramp: the transient is over
        const auto e = o.estimate();
        sum_w += double(e.speed) - w;
        sum_a += double(e.acceleration) - alpha;
        sum_theta += double(e.angle) - theta;
        ++n;
      }
    }
    // Float stores θ ≈ 1000 rad with a 6e-5 rad step; with noise the 0.3 s mean of θ̂ − θ
    // still scatters by ~1e-4 rad.
    const double angle_tol = noisy ? 3e-4 : sizeof(S) == 4 ? 2e-4 : 1e-6;
    std::printf("[%s, %s, %s] ramp bias: angle %.2e rad, speed %.2e rad/s, accel %.2e rad/s^2\n",
                T::name, sizeof(S) == 4 ? "float" : "double", noisy ? "noisy" : "noise-free",
                sum_theta / n, sum_w / n, sum_a / n);
    EXPECT_LT(std::abs(sum_theta / n), angle_tol);
    EXPECT_LT(std::abs(sum_w / n), 0.02);   // a type-II loop would lag by 2α/bw = 40 rad/s
    EXPECT_LT(std::abs(sum_a / n), 2.0);    // 0.2 % of α
  }
}

TYPED_TEST(ObserverTest, GateRejectsSingleSampleSpikes) {
  using T = Traits<TypeParam>;
  using S = typename T::S;
  auto p = T::params();
  T::set_gate(p);
  for (const bool gated : {true, false}) {
    auto q = p;
    if (!gated) q.outlier_gate = S(0);
    TypeParam o = make<TypeParam>(q);
    std::mt19937_64 rng(4);
    std::normal_distribution<double> noise(0.0, kNoise);
    double angle_dev = 0.0, speed_dev = 0.0, quiet_speed_dev = 0.0;
    int rejected = 0;
    for (int k = 0; k < 4000; ++k) {
      const double t = k * kTs;
      const double theta = 2.5 * t;
      const bool spike = k >= 2000 && k % 250 == 0;  // 8 isolated 10° spikes
      const Status s = o.update(S(t), S(theta + noise(rng) + (spike ? 10.0 * kDeg : 0.0)));
      if (k >= 1000) rejected += s == Status::OutlierRejected;  // after the acquisition
      const auto e = o.estimate();
      const double da = std::abs(double(e.angle) - theta);
      const double dw = std::abs(double(e.speed) - 2.5);
      if (k >= 1000 && k < 2000) quiet_speed_dev = std::fmax(quiet_speed_dev, dw);
      if (k >= 2000) {
        angle_dev = std::fmax(angle_dev, da);
        speed_dev = std::fmax(speed_dev, dw);
      }
    }
    std::printf("[%s, %s, gate %s] with 10 deg spikes: max |angle error| %.3f deg, max |speed "
                "error| %.3f rad/s (%.3f without spikes), %d rejected\n",
                T::name, sizeof(S) == 4 ? "float" : "double", gated ? "on" : "off",
                angle_dev / kDeg, speed_dev, quiet_speed_dev, rejected);
    if (gated) {
      EXPECT_EQ(rejected, 8);
      EXPECT_LT(angle_dev, 0.5 * kDeg);
      EXPECT_LT(speed_dev, 2.0 * quiet_speed_dev + 0.01);
    } else {
      EXPECT_GT(speed_dev, 5.0 * quiet_speed_dev);  // what the gate prevents
    }
  }
}

TYPED_TEST(ObserverTest, ReLocksOnAPersistentJump) {
  using T = Traits<TypeParam>;
  using S = typename T::S;
  auto p = T::params();
  T::set_gate(p);
  TypeParam o = make<TypeParam>(p);
  int rejected = 0;
  for (int k = 0; k < 3000; ++k) {
    const double t = k * kTs;
    const double theta = 2.5 * t + (k >= 2000 ? 10.0 * kDeg : 0.0);  // e.g. a re-mounted sensor
    const Status s = o.update(S(t), S(theta));
    if (k >= 1000) rejected += s == Status::OutlierRejected;  // after the acquisition
    if (k == 2000 + p.max_consecutive_outliers + 1) {
      EXPECT_NEAR(double(o.estimate().angle), theta, 0.01 * kDeg);
    }
  }
  EXPECT_EQ(rejected, p.max_consecutive_outliers);
  EXPECT_NEAR(double(o.estimate().angle), 2.5 * 2.999 + 10.0 * kDeg, 0.01 * kDeg);
  EXPECT_NEAR(double(o.estimate().speed), 2.5, 0.01);
}

TYPED_TEST(ObserverTest, CompensatesTheMeasurementLatency) {
  using T = Traits<TypeParam>;
  using S = typename T::S;
  auto p = T::params();
  p.latency = S(2e-3);  // the angle is 2 ms old when it arrives
  TypeParam o = make<TypeParam>(p);
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kTs;
    const double tm = t - 2e-3;  // measurement instant
    const double tr = tm < 0.5 ? 0.0 : tm - 0.5;
    o.update(S(t), S(2.5 * tm + 0.5 * 40.0 * tr * tr));  // cruise, then 40 rad/s²
  }
  const double t = 1999 * kTs, tr = t - 0.5;
  const auto e = o.estimate();
  const double tol = sizeof(S) == 4 ? 1e-4 : 1e-6;  // uncompensated: ωL ≈ 0.13 rad
  EXPECT_NEAR(double(e.angle), 2.5 * t + 20.0 * tr * tr, tol);
  EXPECT_NEAR(double(e.speed), 2.5 + 40.0 * tr, 100 * tol);
}

TYPED_TEST(ObserverTest, NonFiniteInputLatchesAFault) {
  using T = Traits<TypeParam>;
  using S = typename T::S;
  TypeParam o = make<TypeParam>(T::params());
  for (int k = 0; k < 100; ++k) o.update(S(k * kTs), S(2.5 * k * kTs));
  const auto before = o.estimate();
  EXPECT_EQ(o.update(S(0.1), std::numeric_limits<S>::quiet_NaN()), Status::Fault);
  EXPECT_TRUE(o.faulted());
  EXPECT_EQ(o.update(S(0.101), S(0.2525)), Status::Fault);  // latched
  const auto after = o.estimate();
  EXPECT_EQ(after.angle, before.angle);
  EXPECT_EQ(after.speed, before.speed);
  o.reset();
  EXPECT_FALSE(o.faulted());
  EXPECT_EQ(o.update(S(0.2), S(0.5)), Status::Ok);
}

// A time that goes back is skipped (NonIncreasingTime, estimate unchanged) by every observer;
// the tracking observer answered Ok and moved its estimate's time back to 0.5 s.
TYPED_TEST(ObserverTest, SkipsATimeThatGoesBackAndReacquiresAfterAFew) {
  using T = Traits<TypeParam>;
  using S = typename T::S;
  TypeParam o = make<TypeParam>(T::params());
  ASSERT_EQ(o.update(S(1), S(0)), Status::Ok);
  ASSERT_EQ(o.update(S(1.001), S(0.0025)), Status::Ok);
  const auto before = o.estimate();
  EXPECT_EQ(o.update(S(0.5), S(0.003)), Status::NonIncreasingTime);
  EXPECT_EQ(o.update(S(1.001), S(0.003)), Status::NonIncreasingTime);  // equal: no increase
  const auto after = o.estimate();
  EXPECT_EQ(after.time, before.time);
  EXPECT_EQ(after.angle, before.angle);
  EXPECT_EQ(after.speed, before.speed);
  EXPECT_FALSE(o.faulted());
  EXPECT_EQ(o.update(S(1.002), S(0.005)), Status::Ok);  // the next increasing time is used
  // A clock reset: after max_consecutive_outliers (3) skipped samples the observer re-acquires.
  for (int k = 0; k < 3; ++k) EXPECT_EQ(o.update(S(0.1), S(7)), Status::NonIncreasingTime) << k;
  EXPECT_EQ(o.update(S(0.1), S(7)), Status::Ok);
  EXPECT_EQ(o.estimate().time, S(0.1));
  EXPECT_EQ(o.update(S(0.101), S(7)), Status::Ok);
  EXPECT_NEAR(double(o.estimate().angle), 7.0, 1e-3);
}

template <class Scalar>
class KalmanTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(KalmanTest, Scalars);

TYPED_TEST(KalmanTest, SkipsNonIncreasingTimeAndKeepsACovariance) {
  using S = TypeParam;
  auto o = make<KalmanObserver<S>>(kalman_params<S>());
  std::mt19937_64 rng(1);
  std::normal_distribution<double> noise(0.0, kNoise);
  for (int k = 0; k < 20000; ++k) o.update(S(k * kTs), S(2.5 * k * kTs + noise(rng)));
  EXPECT_EQ(o.update(S(19999 * kTs), S(50)), Status::NonIncreasingTime);
  const auto& P = o.covariance();
  EXPECT_TRUE(P.allFinite());
  EXPECT_LT((P - P.transpose()).norm(), 1e-6 * P.norm());
  for (int i = 0; i < 3; ++i) EXPECT_GT(P(i, i), S(0));
  EXPECT_LT(double(P(0, 0)), kNoise * kNoise);  // filtering beats a single measurement
}

template <class Scalar>
class ObserverParamsTest : public ::testing::Test {};
TYPED_TEST_SUITE(ObserverParamsTest, Scalars);

TYPED_TEST(ObserverParamsTest, KalmanRejectsInvalidParameters) {
  using S = TypeParam;
  const auto check = [](auto mutate, Status expected) {
    auto p = kalman_params<S>();
    mutate(p);
    KalmanObserver<S> o;
    EXPECT_EQ(o.configure(p), expected);
    EXPECT_EQ(o.update(S(0), S(0)), Status::Fault);  // unconfigured
  };
  check([](auto& p) { p.process_noise = S(0); }, Status::InvalidProcessNoise);
  check([](auto& p) { p.measurement_noise = -S(1); }, Status::InvalidMeasurementNoise);
  check([](auto& p) { p.latency = std::numeric_limits<S>::infinity(); }, Status::InvalidLatency);
  check([](auto& p) { p.outlier_gate = -S(1); }, Status::InvalidOutlierGate);
  check([](auto& p) { p.max_consecutive_outliers = 0; }, Status::InvalidMaxConsecutiveOutliers);
  check([](auto& p) { p.initial_speed_std = S(0); }, Status::InvalidInitialUncertainty);
  EXPECT_STREQ(predstop::status_field(Status::InvalidProcessNoise), "process_noise");
}

TYPED_TEST(ObserverParamsTest, TrackingRejectsInvalidParameters) {
  using S = TypeParam;
  const auto check = [](auto mutate, Status expected) {
    auto p = tracking_params<S>();
    mutate(p);
    TrackingObserver<S> o;
    EXPECT_EQ(o.configure(p), expected);
  };
  check([](auto& p) { p.bandwidth = S(0); }, Status::InvalidBandwidth);
  check([](auto& p) { p.bandwidth = S(600); }, Status::InvalidBandwidth);  // bw·Ts > 0.5
  check([](auto& p) { p.sample_period = S(0); }, Status::InvalidSamplePeriod);
  check([](auto& p) { p.latency = -S(1); }, Status::InvalidLatency);
  check([](auto& p) { p.acceleration_filter_time = S(0.01); },  // (tf + Ts)·bw < 2
        Status::InvalidAccelerationFilterTime);
  check([](auto& p) { p.outlier_gate = std::numeric_limits<S>::quiet_NaN(); },
        Status::InvalidOutlierGate);
  check([](auto& p) { p.max_consecutive_outliers = 0; }, Status::InvalidMaxConsecutiveOutliers);
  EXPECT_STREQ(predstop::status_field(Status::InvalidBandwidth), "bandwidth");
}

}  // namespace

TEST(TrackingObserver, AccelerationNoiseGainIsTheNoiseOnAlphaOfWhiteAngleNoise) {
  // The 250 Hz identification observer (bw 100 rad/s, tf 10 ms) and the 1 kHz one: α̂'s σ over
  // 200 000 samples of white angle noise against the gain × σ_θ.
  for (const double ts : {4e-3, 1e-3}) {
    TrackingObserverParams<double> p;
    p.bandwidth = 100.0;
    p.sample_period = ts;
    p.acceleration_filter_time = 0.02;
    const double gain = predstop::acceleration_noise_gain(p);
    TrackingObserver<double> o;
    ASSERT_EQ(o.configure(p), Status::Ok);
    std::mt19937_64 rng(3);
    std::normal_distribution<double> noise(0.0, 1e-3);
    double sum = 0.0, sum2 = 0.0;
    const int n = 200000, settle = 2000;
    for (int k = 0; k < n; ++k) {
      o.update(k * ts, noise(rng));
      if (k < settle) continue;
      const double a = o.estimate().acceleration;
      sum += a;
      sum2 += a * a;
    }
    const double m = sum / (n - settle);
    const double sd = std::sqrt(sum2 / (n - settle) - m * m);
    EXPECT_NEAR(sd, gain * 1e-3, 0.03 * gain * 1e-3) << "Ts " << ts;
  }
  TrackingObserverParams<double> bad;
  bad.bandwidth = -1.0;
  EXPECT_EQ(predstop::acceleration_noise_gain(bad), 0.0);
}
