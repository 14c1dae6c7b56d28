// Numeric robustness of the core under hostile but finite input (issue 13, findings 6, 7, 9, 10,
// 11): after a configure() that returned Ok no output is NaN or Inf; input that would make one
// latches a fault and commands the brake; a filter never freezes without saying so.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>

#include "predstop/adaptation.hpp"
#include "predstop/calibration.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/event_time.hpp"
#include "predstop/identification.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/kinematics.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/observer.hpp"
#include "predstop/pid.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/ramp_stop.hpp"

namespace {

using predstop::CommandKind;
using predstop::Estimate;
using predstop::Status;

template <class Scalar>
class NumericRobustness : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(NumericRobustness, Scalars);

template <class Scalar>
bool finite_command(const predstop::Command<Scalar>& c) {
  return predstop::is_finite(c.fire_time) && std::isfinite(c.speed_reference) &&
         std::isfinite(c.torque_reference) && std::isfinite(c.predicted_stop_angle) &&
         std::isfinite(c.predicted_overshoot);
}

template <class Scalar>
bool finite_estimate(const Estimate<Scalar>& e) {
  return predstop::is_finite(e.time) && std::isfinite(e.angle) && std::isfinite(e.speed) &&
         std::isfinite(e.acceleration);
}

// Finding 6: field_low = 0 is accepted, and a (0, 0) sample has no direction: atan2(0, 0) = 0
// but the unit vector x/m, y/m of the harmonic table is 0/0.
TYPED_TEST(NumericRobustness, DecoderFlagsAZeroFieldWhenTheBandStartsAtZero) {
  using S = TypeParam;
  predstop::MagnetDecoderParams<S> p;
  p.field_low = S(0);
  p.calibration.harmonic_cos[1] = S(0.01);  // any error table: it is evaluated at x/m, y/m
  predstop::MagnetDecoder<S> d;
  ASSERT_EQ(d.configure(p), Status::Ok);
  ASSERT_TRUE(d.decode(S(0.8), S(0.6)).ok());
  const S good = d.decode(S(0.8), S(0.6)).angle;
  const auto r = d.decode(S(0), S(0));
  EXPECT_TRUE(std::isfinite(r.angle));
  EXPECT_TRUE(r.has(predstop::DecoderFlag::FieldLow));
  EXPECT_EQ(r.angle, good);  // the last good angle is held
  const auto next = d.decode(S(0.8), S(0.6));
  EXPECT_TRUE(next.ok());
  EXPECT_EQ(next.angle, good);  // and the NaN did not become the last good angle
}

// Finding 6, float: with an amplitude of 1e-45 the squares of in-band samples underflow.
TEST(NumericRobustnessFloat, DecoderWithATinyAmplitudeNeverReturnsNaN) {
  predstop::MagnetDecoderParams<float> p;
  p.calibration.amplitude = 1e-45f;
  p.field_low = 0.0f;
  predstop::MagnetDecoder<float> d;
  ASSERT_EQ(d.configure(p), Status::Ok);
  for (float bx : {0.0f, 1e-45f, -1e-45f, 3e-45f}) {
    for (float by : {0.0f, 1e-45f, -2e-45f}) {
      const auto r = d.decode(bx, by);
      EXPECT_TRUE(std::isfinite(r.angle)) << bx << " " << by;
      EXPECT_TRUE(std::isfinite(r.field)) << bx << " " << by;
    }
  }
}

// Finding 6 (outputs): a sample whose corrected field overflows reports a finite field.
TYPED_TEST(NumericRobustness, DecoderFieldIsFiniteWhenTheCorrectionOverflows) {
  using S = TypeParam;
  predstop::MagnetDecoderParams<S> p;
  p.calibration.offset_x = -std::numeric_limits<S>::max();
  predstop::MagnetDecoder<S> d;
  ASSERT_EQ(d.configure(p), Status::Ok);
  const auto r = d.decode(std::numeric_limits<S>::max(), S(0));
  EXPECT_FALSE(r.ok());
  EXPECT_TRUE(std::isfinite(r.field));
  EXPECT_TRUE(std::isfinite(r.angle));
}

// Finding 7: float Kalman with the default priors, q = 14, r = 1.6e-8, dt ≈ 10 ms gave
// P22 = −2 at samples 3–5 (the prior 1e8 rad²/s⁴ falls to ~10 in float's 24 bits).
TEST(NumericRobustnessFloat, KalmanCovarianceStaysPositiveWithWidePriors) {
  predstop::KalmanObserverParams<float> p;
  p.process_noise = 14.0f;
  p.measurement_noise = 1.6e-8f;
  predstop::KalmanObserver<float> f;
  predstop::KalmanObserver<double> ref;
  ASSERT_EQ(f.configure(p), Status::Ok);
  predstop::KalmanObserverParams<double> pd;
  pd.process_noise = 14.0;
  pd.measurement_noise = 1.6e-8;
  ASSERT_EQ(ref.configure(pd), Status::Ok);
  const double dt = 0.0101;
  for (int k = 0; k < 300; ++k) {
    const double t = k * dt;
    const double angle = 3.0 * t + 0.5 * 20.0 * t * t + 1e-4 * std::sin(7.0 * k);
    ASSERT_EQ(f.update(float(t), float(angle)), Status::Ok) << k;
    ASSERT_EQ(ref.update(t, angle), Status::Ok);
    const auto& P = f.covariance();
    for (int i = 0; i < 3; ++i) {
      ASSERT_GT(P(i, i), 0.0f) << "sample " << k << " P" << i << i;
      for (int j = 0; j < 3; ++j)
        ASSERT_LE(P(i, j) * P(i, j), 1.0001f * P(i, i) * P(j, j)) << k << " " << i << j;
    }
    // The float estimate follows the double one to within its own uncertainty.
    const auto e = f.estimate();
    const auto r = ref.estimate();
    ASSERT_NEAR(e.speed, r.speed, 3.0 * std::sqrt(ref.covariance()(1, 1)) + 1e-3) << k;
    ASSERT_NEAR(e.acceleration, r.acceleration, 3.0 * std::sqrt(ref.covariance()(2, 2)) + 1e-2)
        << k;
  }
}

// Finding 9: one forward timestamp glitch (t = 1000 s) made every later sample
// NonIncreasingTime, with no fault and a frozen estimate.
TYPED_TEST(NumericRobustness, KalmanResynchronizesAfterAForwardTimeGlitch) {
  using S = TypeParam;
  predstop::KalmanObserverParams<S> p;
  p.process_noise = S(10);
  p.measurement_noise = S(1e-6);
  predstop::KalmanObserver<S> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  const double ts = 1e-3;
  int k = 0;
  for (; k < 500; ++k) ASSERT_EQ(o.update(S(k * ts), S(2.0 * k * ts)), Status::Ok);
  o.update(S(1000), S(2.0 * k * ts));  // the glitch
  ++k;
  int skipped = 0;
  for (; k < 3000; ++k) {
    const Status s = o.update(S(k * ts), S(2.0 * k * ts));
    if (s == Status::NonIncreasingTime) ++skipped;
    ASSERT_TRUE(s == Status::Ok || s == Status::NonIncreasingTime) << int(s);
  }
  EXPECT_LE(skipped, p.max_consecutive_outliers);
  EXPECT_FALSE(o.faulted());
  const auto e = o.estimate();
  EXPECT_NEAR(double(e.time), (k - 1) * ts, 1e-3);
  EXPECT_NEAR(double(e.speed), 2.0, 0.05);
}

// Finding 11 (observers): a measurement so large that the update overflows latches a fault and
// keeps the last finite estimate.
TYPED_TEST(NumericRobustness, ObserversFaultInsteadOfReturningInf) {
  using S = TypeParam;
  const S huge = std::numeric_limits<S>::max();
  {
    predstop::KalmanObserver<S> o;
    ASSERT_EQ(o.configure({}), Status::Ok);
    ASSERT_EQ(o.update(S(0), S(0)), Status::Ok);
    ASSERT_EQ(o.update(S(0.001), S(0.001)), Status::Ok);
    const Status s = o.update(S(0.002), huge);
    EXPECT_TRUE(finite_estimate(o.estimate()));
    EXPECT_TRUE(o.covariance().allFinite());
    EXPECT_EQ(s, Status::Fault);
    EXPECT_TRUE(o.faulted());
  }
  {
    predstop::TrackingObserver<S> o;
    ASSERT_EQ(o.configure({}), Status::Ok);
    ASSERT_EQ(o.update(S(0), -huge), Status::Ok);
    const Status s = o.update(S(0.001), huge);
    EXPECT_TRUE(finite_estimate(o.estimate()));
    EXPECT_EQ(s, Status::Fault);
    EXPECT_TRUE(o.faulted());
  }
}

// Finding 10: ω = 0 with b > 0 was 0/0; so was b·ω/a < ~1e-154 (double), ~1e-22 (float).
TYPED_TEST(NumericRobustness, CoulombViscousDistanceAtTinySpeed) {
  using S = TypeParam;
  EXPECT_EQ(predstop::braking_distance_coulomb_viscous(S(0), S(40), S(2)), S(0));
  for (double w : {1e-30, 1e-25, 1e-20, 1e-12}) {
    const S got = predstop::braking_distance_coulomb_viscous(S(w), S(40), S(2));
    const double expected = w * w / 80.0;
    EXPECT_TRUE(std::isfinite(got)) << w;
    EXPECT_NEAR(double(got), expected, 1e-5 * expected + 1e-44) << w;
  }
  if (sizeof(S) == sizeof(double)) {
    const S got = predstop::braking_distance_coulomb_viscous(S(1e-160), S(1), S(1));
    EXPECT_NEAR(double(got), 0.5e-320, 1e-322);  // subnormal, but not NaN
  }
}

// Finding 10 at the controller: a speed whose braking distance was NaN kept it driving, Ok.
TYPED_TEST(NumericRobustness, PredictiveStopIsNeverDrivingOnANaNPrediction) {
  using S = TypeParam;
  predstop::PredictiveStopParams<S> p;
  p.target = S(1);
  p.viscous_coefficient = S(1e-3);
  p.dead_time = S(0);
  p.rest_speed = S(0);
  predstop::PredictiveStop<S> c;
  ASSERT_EQ(c.configure(p), Status::Ok);
  const S w = sizeof(S) == sizeof(double) ? S(1e-170) : S(1e-30);  // (b·ω/a)² underflows
  const Estimate<S> est{S(0), S(0), w, S(0)};
  EXPECT_TRUE(std::isfinite(c.stop_angle_if_braking_now(est)));
  const auto out = c.step(est);
  EXPECT_TRUE(finite_command(out));
  EXPECT_EQ(out.status, Status::Ok);
  EXPECT_EQ(out.kind, CommandKind::Drive);
  // The command instant lies >= 1e30 s ahead (float's Time saturates at 2^30 s, 34 years).
  EXPECT_GT(double(out.fire_time), sizeof(S) == sizeof(double) ? 1e20 : 1e9);
}

// Finding 11: PredictiveStop with acceleration = −max gave non-finite outputs with Ok.
TYPED_TEST(NumericRobustness, PredictiveStopFaultsOnAnAbsurdAcceleration) {
  using S = TypeParam;
  const S huge = std::numeric_limits<S>::max();
  for (S acc : {-huge, huge}) {
    for (S w : {S(2.5), S(1e-3), huge / S(4), huge}) {
     for (S b : {S(0), S(1e-4)}) {
      predstop::PredictiveStopParams<S> p;
      p.target = S(10);
      p.brake_lag = S(0.005);
      p.viscous_coefficient = b;
      predstop::PredictiveStop<S> c;
      ASSERT_EQ(c.configure(p), Status::Ok);
      const auto out = c.step({S(0.5), S(0), w, acc});
      EXPECT_TRUE(finite_command(out)) << double(acc) << " " << double(w);
      if (out.status != Status::Ok) {
        EXPECT_EQ(out.kind, CommandKind::Brake);
        EXPECT_EQ(out.status, Status::Fault);
        EXPECT_EQ(c.phase(), predstop::StopPhase::Fault);
      }
     }
    }
  }
}

// Finding 11: RampStop whose reference speed would be Inf.
TYPED_TEST(NumericRobustness, RampStopFaultsInsteadOfAnInfiniteReference) {
  using S = TypeParam;
  const S huge = std::numeric_limits<S>::max();
  predstop::RampStopParams<S> p;
  p.target = huge;
  p.deceleration = huge;
  predstop::RampStop<S> c;
  ASSERT_EQ(c.configure(p), Status::Ok);
  for (int k = 0; k < 3; ++k) {
    const auto out = c.step({S(k) * S(1e-3), -huge, huge, S(0)});
    EXPECT_TRUE(finite_command(out)) << k;
    if (out.status != Status::Ok) {
      EXPECT_EQ(out.kind, CommandKind::Brake);
      EXPECT_EQ(c.phase(), predstop::StopPhase::Fault);
    }
  }
  // And a driving controller never keeps driving on a start angle that is not finite.
  predstop::RampStopParams<S> q;
  q.target = S(1);
  q.deceleration = S(1e-30);
  predstop::RampStop<S> r;
  ASSERT_EQ(r.configure(q), Status::Ok);
  const auto out = r.step({S(0), S(0), huge, S(0)});
  EXPECT_TRUE(finite_command(out));
  EXPECT_EQ(out.kind, CommandKind::Brake);
}

// Finding 11: after ±1e305 glitches the PID's filtered derivative became Inf − Inf = NaN and the
// clamp let the NaN through.
TEST(NumericRobustnessDouble, PidFaultsOnGlitchesInsteadOfReturningNaN) {
  predstop::PidParams<double> p;
  predstop::Pid<double> pid;
  ASSERT_EQ(pid.configure(p), Status::Ok);
  const double glitches[] = {0.0, 1e305, -1e305, 1e305, 0.0};
  for (int k = 0; k < 5; ++k) {
    const auto out = pid.step({k * 1e-3, glitches[k], 0.0, 0.0});
    EXPECT_TRUE(finite_command(out)) << k;
    if (out.status != Status::Ok) {
      EXPECT_EQ(out.kind, CommandKind::Brake);
    }
  }
  EXPECT_TRUE(pid.faulted());
  EXPECT_TRUE(std::isfinite(pid.filtered_rate()));
  EXPECT_TRUE(std::isfinite(pid.integral()));
}

// Finding 11: ω² overflowed for |ω| > 1.3e154 and the solve returned τ = 0 (wrong) with Ok.
TYPED_TEST(NumericRobustness, EventTimeWithAHugeSpeed) {
  using S = TypeParam;
  const S w = std::sqrt(std::numeric_limits<S>::max()) * S(4);
  const S e = w * S(2);  // reached after 2 s at constant speed
  for (S acc : {S(0), S(1), S(-1), w / S(100)}) {
    const auto ev = predstop::solve_event_time(S(0), w, acc, e);
    ASSERT_EQ(ev.status, Status::Ok) << double(acc);
    const double tau = ev.tau;
    const double residual = double(w) * tau + 0.5 * double(acc) * tau * tau - double(e);
    EXPECT_LT(std::abs(residual), 1e-5 * double(e)) << double(acc) << " tau=" << tau;
  }
  // Decelerating from a huge speed towards a target it does not reach.
  const auto nr = predstop::solve_event_time(S(0), w, -w, S(w));
  EXPECT_EQ(nr.status, Status::NotReached);
}

// Found by tests/fuzz (random_core): a prior σ whose square overflows (2.6e23 in float) was
// accepted, and every update then faulted on an infinite covariance.
TEST(NumericRobustnessFloat, KalmanRejectsPriorsWhoseVarianceOverflows) {
  predstop::KalmanObserverParams<float> p;
  p.initial_speed_std = 2.6e23f;
  predstop::KalmanObserver<float> o;
  EXPECT_EQ(o.configure(p), Status::InvalidInitialUncertainty);
  p.initial_speed_std = 100.0f;
  p.initial_acceleration_std = 1e20f;
  EXPECT_EQ(o.configure(p), Status::InvalidInitialUncertainty);
}

// Found by tests/fuzz: reset(speed) with a speed whose extrapolation over the latency overflows
// gave an infinite estimate before the first update.
TYPED_TEST(NumericRobustness, ObserversIgnoreAResetSpeedThatWouldOverflow) {
  using S = TypeParam;
  const S huge = std::numeric_limits<S>::max();
  predstop::KalmanObserverParams<S> kp;
  kp.latency = S(19);
  predstop::KalmanObserver<S> k;
  ASSERT_EQ(k.configure(kp), Status::Ok);
  k.reset(huge / S(2));
  EXPECT_TRUE(finite_estimate(k.estimate()));
  EXPECT_EQ(k.update(S(0), S(0)), Status::Ok);
  predstop::TrackingObserverParams<S> tp;
  tp.latency = S(2);
  predstop::TrackingObserver<S> t;
  ASSERT_EQ(t.configure(tp), Status::Ok);
  t.reset(-huge);
  EXPECT_TRUE(finite_estimate(t.estimate()));
  EXPECT_EQ(t.update(S(0), S(0)), Status::Ok);
}

// Found by tests/fuzz: b·ω/a and ω² overflowed or underflowed in an intermediate although the
// result is a normal number (references: the same formulas in long double).
TEST(NumericRobustnessFloat, KinematicsWithoutSpuriousOverflowOrUnderflow) {
  const float a = std::numeric_limits<float>::max();
  const float d = predstop::braking_distance_coulomb_viscous(516876.938f, a, 2.65866019e34f);
  EXPECT_NEAR(d, 1.76490218e-29f, 1e-4f * 1.76490218e-29f);  // b·ω overflowed: x = Inf
  const float t =
      predstop::stop_time_coulomb_viscous(-1.40129846e-45f, 8.5759466e-43f, 0.841339707f);
  EXPECT_NEAR(t, 0.0016328648f, 1e-4f * 0.0016328648f);  // b·ω was a subnormal
}

TEST(NumericRobustnessDouble, KinematicsWithoutSpuriousOverflowOrUnderflow) {
  const double m = std::numeric_limits<double>::max();
  EXPECT_NEAR(predstop::stop_time_coulomb_viscous(m, m, 1913.65122), 0.00394914741,
              1e-9 * 0.00394914741);
  EXPECT_NEAR(predstop::braking_distance_coulomb_viscous(m, m, 1913.65122), 9.35694948e304,
              1e-8 * 9.35694948e304);
  EXPECT_NEAR(predstop::braking_distance_constant(1e-200, 1e-300), 5e-101, 1e-10 * 5e-101);
  EXPECT_NEAR(predstop::braking_distance_constant(1e200, 1e100), 5e299, 1e-10 * 5e299);
}

// Found by tests/fuzz (the current observer had no overflow guard): a finite but huge current
// made the estimate infinite with Status::Ok.
TYPED_TEST(NumericRobustness, CurrentObserverFaultsInsteadOfReturningInf) {
  using S = TypeParam;
  predstop::CurrentObserver<S> o;
  ASSERT_EQ(o.configure({}), Status::Ok);
  ASSERT_EQ(o.update(S(0), S(0), S(0.1)), Status::Ok);
  ASSERT_EQ(o.update(S(0.001), S(0.001), S(0.1)), Status::Ok);
  const Status s = o.update(S(0.002), S(0.002), std::numeric_limits<S>::max());
  EXPECT_EQ(s, Status::Fault);
  EXPECT_TRUE(o.faulted());
  EXPECT_TRUE(finite_estimate(o.estimate()));
  EXPECT_TRUE(std::isfinite(o.disturbance()));
}

// Found by tests/fuzz: after one forward time glitch every later sample was NonIncreasingTime,
// for good (the Kalman observer re-initializes after max_consecutive_outliers of them).
TYPED_TEST(NumericRobustness, CurrentObserverReacquiresAfterAForwardTimeGlitch) {
  using S = TypeParam;
  predstop::CurrentObserverParams<S> p;  // max_consecutive_outliers = 3
  predstop::CurrentObserver<S> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  for (int k = 0; k < 10; ++k) ASSERT_EQ(o.update(S(k * 1e-3), S(k * 2.4e-3), S(0)), Status::Ok);
  ASSERT_EQ(o.update(S(1e6), S(0.0264), S(0)), Status::Ok);  // the glitch
  for (int k = 11; k < 11 + p.max_consecutive_outliers; ++k)
    EXPECT_EQ(o.update(S(k * 1e-3), S(k * 2.4e-3), S(0)), Status::NonIncreasingTime) << k;
  const int k = 11 + p.max_consecutive_outliers;
  EXPECT_EQ(o.update(S(k * 1e-3), S(k * 2.4e-3), S(0)), Status::Ok);  // acquired afresh
  EXPECT_EQ(o.estimate().time, S(k * 1e-3));
  EXPECT_EQ(o.update(S((k + 1) * 1e-3), S((k + 1) * 2.4e-3), S(0)), Status::Ok);
  EXPECT_TRUE(finite_estimate(o.estimate()));
}

// Found by tests/fuzz: a load whose acceleration T_L/J overflows, or its extrapolation over the
// latency, was accepted and made the estimate infinite at rest already.
TEST(NumericRobustnessFloat, CurrentObserverRejectsALoadOrLatencyThatOverflowsAtRest) {
  predstop::CurrentObserverParams<float> p;
  p.load_torque = -std::numeric_limits<float>::max();
  predstop::CurrentObserver<float> o;
  EXPECT_EQ(o.configure(p), Status::InvalidLoadTorque);
  p.load_torque = 1e-3f;  // 2 rad/s² at rest
  p.latency = 1e20f;
  EXPECT_EQ(o.configure(p), Status::InvalidLatency);
  p.latency = 1e-3f;
  ASSERT_EQ(o.configure(p), Status::Ok);
  EXPECT_TRUE(finite_estimate(o.estimate()));
}

// Found by tests/fuzz: the drive-aware stop had no output guard; two finite times far apart
// (−0.9·max, then +0.9·max) made the averaged command instant Inf in a Drive command.
TYPED_TEST(NumericRobustness, DriveAwareStopFaultsInsteadOfAnInfiniteCommandInstant) {
  using S = TypeParam;
  predstop::DriveAwareStopParams<S> p;
  p.stop.target = S(0.3);
  p.stop.fire_time_filter = S(0.06);
  predstop::DriveAwareStop<S> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  const S m = std::numeric_limits<S>::max();
  const predstop::DriveSignals<S> drive{S(2.4), S(0.05), S(0.1), S(0)};
  const predstop::Command<S> first = stop.step({-m * S(0.9), S(0), S(2.4), S(0)}, drive);
  ASSERT_TRUE(finite_command(first));
  const predstop::Command<S> c = stop.step({m * S(0.9), S(0.0024), S(2.4), S(0)}, drive);
  EXPECT_TRUE(finite_command(c));
  EXPECT_EQ(c.kind, CommandKind::Brake);
  EXPECT_EQ(c.status, Status::Fault);
  EXPECT_EQ(stop.phase(), predstop::StopPhase::Fault);
}

// Found by tests/fuzz (UBSan): τ_d/Ts and horizon/Ts past INT_MAX were cast to int at
// configure (undefined behaviour), and a step costs that many model samples.
TYPED_TEST(NumericRobustness, DriveAwareStopBoundsItsSampleCounts) {
  using S = TypeParam;
  predstop::DriveAwareStopParams<S> p;
  predstop::DriveAwareStop<S> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  p.stop.sample_period = S(1e-12);  // τ_d = 20 ms: 2e10 samples
  EXPECT_EQ(stop.configure(p), Status::InvalidDeadTime);
  p = predstop::DriveAwareStopParams<S>{};
  p.horizon = S(1e4);  // 1e7 samples
  EXPECT_EQ(stop.configure(p), Status::InvalidHorizon);
  p.horizon = S(100);
  EXPECT_EQ(stop.configure(p), Status::Ok);
}

// Found by tests/fuzz: a finite current whose K_t·i overflows left the identifier's current
// filter Inf (NaN with current_filter_time = 0): every later sample was NonFiniteSample.
TYPED_TEST(NumericRobustness, DriveIdentifierSurvivesACurrentWhoseTorqueOverflows) {
  using S = TypeParam;
  for (const S filter : {S(0), S(0.02)}) {
    predstop::DriveIdentifierParams<S> p;
    p.torque_constant = S(4);
    p.current_filter_time = filter;
    predstop::DriveIdentifier<S> id;
    ASSERT_EQ(id.configure(p), Status::Ok);
    predstop::DriveSample<S> d;
    d.estimate = Estimate<S>{S(0), S(0), S(2.4), S(10)};
    d.current = S((6e-4 * 10 + 3e-3) / 4);
    for (int k = 0; k < 20; ++k) ASSERT_EQ(id.update(d), Status::Ok) << k;
    predstop::DriveSample<S> spike = d;
    spike.current = std::numeric_limits<S>::max() / S(2);
    const S inertia = id.inertia();
    EXPECT_EQ(id.update(spike), Status::NonFiniteSample);
    EXPECT_EQ(id.inertia(), inertia);
    EXPECT_EQ(id.update(d), Status::Ok) << double(filter);
    EXPECT_TRUE(std::isfinite(id.inertia()) && std::isfinite(id.inertia_std()));
  }
}

// Found by tests/fuzz: a strongly exciting regressor (α = 27768 rad/s² beside sgn ω ≈ 1, float)
// cancelled a variance to ~0 beside a large covariance. That P is no covariance (P01² > P00·P11);
// the trace bound does not see it, forgetting grew it until it overflowed, and every later
// sample was NonFiniteSample.
TEST(NumericRobustnessFloat, RlsCovarianceStaysACovarianceUnderStrongExcitation) {
  for (const float lambda : {0.999f, 0.011f}) {
    predstop::RlsParams<float, 2> p;
    p.prior << 5e-4f, 2e-3f;
    p.prior_std << 2.5e-4f, 5e-3f;
    p.forgetting = lambda;
    p.noise_std = 2e-4f;
    p.max_covariance_trace = 1e22f;
    predstop::RecursiveLeastSquares<float, 2> rls;
    ASSERT_EQ(rls.configure(p), Status::Ok);
    float sign = 0.0f;  // sgn ω through the identifier's low-pass, as the identifier has it
    for (int k = 0; k < 300; ++k) {
      sign = (0.02f * sign + 0.001f) / 0.021f;
      const Eigen::Vector2f phi(27768.6f, sign);
      ASSERT_EQ(rls.update(phi, 6.5e-4f * 27768.6f + 3e-3f * sign), Status::Ok)
          << lambda << " " << k;
      const auto& P = rls.covariance();
      ASSERT_LE(std::abs(P(0, 1)), std::sqrt(P(0, 0)) * std::sqrt(P(1, 1)) * 1.0001f)
          << lambda << " " << k;
    }
  }
}

// Found by tests/fuzz: settings that make the update overflow or divide 0/0 were accepted: a
// forgetting factor so small that P/λ overflows, a noise σ whose square underflows to 0 (the
// update is 0/0 once P has collapsed) or overflows. Each locked the estimator out.
TEST(NumericRobustnessFloat, RlsRejectsSettingsThatOverflowTheUpdate) {
  predstop::RlsParams<float, 2> p;
  predstop::RecursiveLeastSquares<float, 2> rls;
  ASSERT_EQ(rls.configure(p), Status::Ok);
  p.forgetting = 1e-40f;
  EXPECT_EQ(rls.configure(p), Status::InvalidForgetting);
  p.forgetting = 1.0f;
  p.noise_std = 1e-27f;
  EXPECT_EQ(rls.configure(p), Status::InvalidMeasurementNoise);
  p.noise_std = 1e20f;
  EXPECT_EQ(rls.configure(p), Status::InvalidMeasurementNoise);
  predstop::DriveIdentifierParams<float> d;
  d.current_noise_std = 7.5e-27f;  // K_t·σ squared underflows
  predstop::DriveIdentifier<float> id;
  EXPECT_EQ(id.configure(d), Status::InvalidMeasurementNoise);
}

// Found by tests/fuzz: with an extreme forgetting factor λ·σ² underflowed to 0 (the update was
// 0/0 once P had collapsed along φ: every sample rejected), and the trace bound's rescale
// underflowed a variance to 0 (that parameter frozen for good).
TEST(NumericRobustnessFloat, RlsKeepsItsVariancesPositiveWithAnExtremeForgetting) {
  predstop::RlsParams<float, 2> p;
  p.prior_std << 2.5e-4f, 5e-3f;
  p.noise_std = 2e-4f;
  p.max_covariance_trace = 1e-3f;
  p.forgetting = std::numeric_limits<float>::min();  // λ·σ² = 4.7e-46: 0
  predstop::RecursiveLeastSquares<float, 2> rls;
  EXPECT_EQ(rls.configure(p), Status::InvalidForgetting);
  p.forgetting = 1e-30f;
  p.noise_std = 1.0f;
  ASSERT_EQ(rls.configure(p), Status::Ok);
  for (int k = 0; k < 4; ++k) {
    ASSERT_EQ(rls.update(Eigen::Vector2f(1.0f, 0.0f), 0.5f), Status::Ok);
    EXPECT_GT(rls.covariance()(0, 0), 0.0f) << k;  // P(1,1)/λ is rescaled to the bound
    EXPECT_GT(rls.covariance()(1, 1), 0.0f) << k;
  }
}

// Found by tests/fuzz (as for the Kalman priors): a σ whose square overflows was accepted, and
// the learner's covariance was infinite from the start (prior) or at every stop (drift, command).
TEST(NumericRobustnessFloat, BrakingLearnerRejectsSigmasWhoseVarianceOverflows) {
  predstop::BrakingLearner<float, 64> l;
  predstop::BrakingLearnerParams<float> p;
  p.prior_std.brake_lag = 7.6e32f;
  EXPECT_EQ(l.configure(p), Status::InvalidCovarianceBound);
  p = predstop::BrakingLearnerParams<float>{};
  p.speed_prior_std = 1e20f;
  EXPECT_EQ(l.configure(p), Status::InvalidCovarianceBound);
  p = predstop::BrakingLearnerParams<float>{};
  p.drift_std.dead_time = 1e20f;
  EXPECT_EQ(l.configure(p), Status::InvalidProcessNoise);
  p = predstop::BrakingLearnerParams<float>{};
  ASSERT_EQ(l.configure(p), Status::Ok);
  EXPECT_TRUE(std::isfinite(l.std_dev().brake_lag));
}

// One stop of the default plant (44 rad/s², 20 ms, 5 ms) from 2.5 rad/s, sampled every 1 ms.
template <class S, int C>
Status learner_stop(predstop::BrakingLearner<S, C>& l, int samples, S spike) {
  using L = predstop::BrakingLearner<double>;
  const double a = 44, td = 0.02, tb = 0.005, w = 2.5, share = 0.9;
  const double us = predstop::brake_transient_stop_time(w, share * a, a, tb);
  EXPECT_EQ(l.begin_stop(S(0.5), S(1.0), S(w)), Status::Ok);
  for (int k = 0; k < samples; ++k) {
    const double s = (k + 0.3) * 1e-3;
    const S angle = S(1.0 + L::travel(s, a, td, tb, w, share, us));
    EXPECT_EQ(l.add_sample(S(0.5 + s), spike != S(0) && k % 10 == 5 ? spike : angle), Status::Ok);
  }
  return l.finish_stop(S(1.0 + L::travel(td + us + 1, a, td, tb, w, share, us)));
}

// Found by tests/fuzz: spikes of max/1e4 rad (finite) overflowed Σ r², and the Ok fit reported
// an Inf residual_rms and noise_ratio.
TYPED_TEST(NumericRobustness, BrakingLearnerFitIsFiniteWithHugeSpikes) {
  using S = TypeParam;
  predstop::BrakingLearner<S, 64> l;
  ASSERT_EQ(l.configure({}), Status::Ok);
  ASSERT_EQ(learner_stop(l, 60, std::numeric_limits<S>::max() / S(1e4)), Status::Ok);
  EXPECT_TRUE(std::isfinite(l.last_fit().residual_rms));
  EXPECT_TRUE(std::isfinite(l.last_fit().noise_ratio));
  EXPECT_GT(l.last_fit().noise_ratio, S(1e10));  // such a stop tells nothing
}

// Found by tests/fuzz: a stop whose samples end inside the dead time says nothing about a and
// τ_b; in float the 1e-12 regularization of that direction is below the resolution and the
// "alone" σ were NaN. They are finite and far above the prior's: the rest angle from the given
// command state is one equation in a, τ_d, τ_b, which float resolves no better than that.
TEST(NumericRobustnessFloat, BrakingLearnerAloneStdOfAStopThatEndsInTheDeadTime) {
  predstop::BrakingLearner<float, 64> l;
  ASSERT_EQ(l.configure({}), Status::Ok);
  ASSERT_EQ(learner_stop(l, 10, 0.0f), Status::Ok);
  const predstop::BrakingModel<float> s = l.last_fit().alone_std;
  EXPECT_TRUE(std::isfinite(s.deceleration) && std::isfinite(s.dead_time) &&
              std::isfinite(s.brake_lag));
  // This stop alone does not pin a: σ beyond 10 prior σ (15 rad/s²).
  EXPECT_GT(s.deceleration, 10.0f * l.params().prior_std.deceleration);
}

// Found by tests/fuzz: rest_angle − target of two finite angles overflowed, last_error() Inf.
TYPED_TEST(NumericRobustness, TerminalCorrectionIgnoresAnErrorThatOverflows) {
  using S = TypeParam;
  predstop::TerminalCorrection<S> c;
  ASSERT_EQ(c.configure({}), Status::Ok);
  const S m = std::numeric_limits<S>::max();
  EXPECT_EQ(c.update(m, -m), Status::NonFiniteSample);
  EXPECT_EQ(c.last_error(), S(0));
  EXPECT_EQ(c.offset(), S(0));
  EXPECT_EQ(c.stops(), 0);
  EXPECT_EQ(c.update(S(1.51), S(1.5)), Status::Ok);
  EXPECT_TRUE(std::isfinite(c.offset()));
}

// Found by tests/fuzz (random_core seed 3): reference angles of ~1e183 rad (finite) and zero
// field samples gave an Ok calibration whose residual Σ r² overflowed: residual_rms Inf.
TEST(NumericRobustnessDouble, CalibrationResidualIsFiniteWithHugeReferenceAngles) {
  constexpr int n = 120;
  double bx[n], by[n], angle[n], time[n];
  const double amplitude = 0x1.1b0078a4dc8d8p-4, gain = 0x1.cfbc337d002aep+0;
  const double turns = 0x1.3718292dd28fcp+607;
  for (int i = 0; i < n; ++i) {
    const double th = 2 * 3.141592653589793 * turns * i / n;
    bx[i] = i < 23 ? amplitude * std::cos(th) : 0.0;
    by[i] = i < 22 ? gain * amplitude * std::sin(th) : 0.0;
    angle[i] = th;
    time[i] = i * 1e-3;
  }
  predstop::CalibrationSamples<double> samples;
  samples.bx = bx;
  samples.by = by;
  samples.angle = angle;
  samples.time = time;
  samples.count = n;
  const predstop::CalibrationFit<double> fit = predstop::calibrate(samples);
  ASSERT_EQ(fit.status, Status::Ok);  // (a fit that rejects this reference would do too)
  EXPECT_TRUE(std::isfinite(fit.residual_rms));
  EXPECT_TRUE(std::isfinite(fit.residual_peak));
  EXPECT_LE(fit.residual_rms, fit.residual_peak);
}

}  // namespace
