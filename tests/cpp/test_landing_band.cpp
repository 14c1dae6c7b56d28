// The per-stop confidence band (landing_band.hpp) and the estimate's covariance it propagates
// (estimate_covariance.hpp): sensitivities against finite differences of the stop's own reach(),
// each scatter term alone against its closed form, and a fixed-gain observer's steady-state
// covariance against a Monte Carlo run of the observer.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <type_traits>

#include "predstop/current_observer.hpp"
#include "predstop/estimate_covariance.hpp"
#include "predstop/landing_band.hpp"
#include "predstop/predictive_stop.hpp"

namespace {

using predstop::ActuationSpread;
using predstop::LandingSensitivity;
using predstop::LandingUncertainty;
using predstop::PredictiveStop;
using predstop::PredictiveStopParams;
using predstop::Status;

template <class Scalar>
class LandingBandTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(LandingBandTest, Scalars);

template <class Scalar>
PredictiveStopParams<Scalar> paper_like() {
  PredictiveStopParams<Scalar> p;
  p.target = Scalar(10);
  p.inertia = Scalar(5e-4);
  p.brake_torque = Scalar(0.02);
  p.coulomb_torque = Scalar(0.002);
  p.viscous_coefficient = Scalar(1e-5);
  p.dead_time = Scalar(0.02);
  p.brake_lag = Scalar(0.005);
  p.use_acceleration = false;
  return p;
}

// reach() of a stop with parameters p, along the motion of w.
double reach_of(const PredictiveStopParams<double>& p, double w) {
  PredictiveStop<double> s;
  EXPECT_EQ(s.configure(p), Status::Ok);
  return s.reach(w, 0.0);
}

TEST(LandingSensitivity, MatchesFiniteDifferencesOfReach) {
  const PredictiveStopParams<double> p = paper_like<double>();
  PredictiveStop<double> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  for (const double w : {0.5, 2.5, 7.0, -3.0}) {
    const double dir = w > 0 ? 1.0 : -1.0;
    const LandingSensitivity<double> s = predstop::landing_sensitivity(stop, w, 0.0);
    EXPECT_DOUBLE_EQ(s.angle, 1.0);
    const double hw = 1e-6;
    EXPECT_NEAR(s.speed, (stop.reach(w + hw, 0.0) - stop.reach(w - hw, 0.0)) / (2 * hw), 1e-6);
    const double ht = 1e-7;
    PredictiveStopParams<double> lo = p, hi = p;
    lo.dead_time -= ht;
    hi.dead_time += ht;
    EXPECT_NEAR(s.dead_time, dir * (reach_of(hi, w) - reach_of(lo, w)) / (2 * ht), 1e-5 * std::abs(w));
    lo = hi = p;
    lo.brake_lag -= ht;
    hi.brake_lag += ht;
    EXPECT_NEAR(s.brake_lag, dir * (reach_of(hi, w) - reach_of(lo, w)) / (2 * ht), 1e-5 * std::abs(w));
    // a ∝ T_b + T_c: scale both by 1 ± h (ln a ± h); the viscous term makes D ∝ 1/a inexact
    const double hr = 1e-6;
    lo = hi = p;
    lo.brake_torque *= 1 - hr;
    lo.coulomb_torque *= 1 - hr;
    hi.brake_torque *= 1 + hr;
    hi.coulomb_torque *= 1 + hr;
    const double numeric = dir * (reach_of(hi, w) - reach_of(lo, w)) / (2 * hr);
    // D ∝ 1/a is exact without viscous friction; B·ω/a is below 1 % of a here
    EXPECT_NEAR(s.relative_deceleration, numeric, 0.01 * std::abs(numeric) + 1e-7);
    EXPECT_LT(s.relative_deceleration, 0.0);
    EXPECT_NEAR(s.deceleration * stop.brake_deceleration(dir), s.relative_deceleration, 1e-12);
  }
}

TYPED_TEST(LandingBandTest, EachScatterTermAloneIsItsClosedForm) {
  using S = TypeParam;
  PredictiveStopParams<S> p = paper_like<S>();
  p.viscous_coefficient = S(0);
  p.brake_lag = S(0);
  PredictiveStop<S> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  const S w = S(5);
  const LandingSensitivity<S> s = predstop::landing_sensitivity(stop, w, S(0));
  const S a = stop.brake_deceleration(S(1));
  const double tol = sizeof(S) == 4 ? 1e-5 : 1e-12;
  LandingUncertainty<S> u;
  u.spread.dead_time_std = S(5e-4);
  EXPECT_NEAR(predstop::landing_error_std(s, u), 5.0 * 5e-4, tol);  // ω·σ_τd
  u.spread = ActuationSpread<S>{};
  u.spread.deceleration_rel_std = S(0.03);
  EXPECT_NEAR(predstop::landing_error_std(s, u), double(w * w / (2 * a)) * 0.03, tol);  // eq. 5
  u.spread = ActuationSpread<S>{};
  u.estimate.angle = S(1e-8);
  EXPECT_NEAR(predstop::landing_error_std(s, u), 1e-4, tol);
  u.estimate.angle = S(0);
  u.estimate.speed = S(1e-6);
  EXPECT_NEAR(predstop::landing_error_std(s, u), double(s.speed) * 1e-3, tol);
  // independent terms: variances add
  LandingUncertainty<S> both;
  both.spread.dead_time_std = S(5e-4);
  both.spread.deceleration_rel_std = S(0.03);
  const double expected = std::hypot(5.0 * 5e-4, double(w * w / (2 * a)) * 0.03);
  EXPECT_NEAR(predstop::landing_error_std(s, both), expected, 10 * tol);
  // the model's covariance of τ_d alone is the dead time's scatter again
  LandingUncertainty<S> model;
  model.model(1, 1) = S(25e-8);
  EXPECT_NEAR(predstop::landing_error_std(s, model), 5.0 * 5e-4, tol);
}

TYPED_TEST(LandingBandTest, NoBandFromNaNAndNoneAtRest) {
  using S = TypeParam;
  PredictiveStop<S> stop;
  ASSERT_EQ(stop.configure(paper_like<S>()), Status::Ok);
  LandingUncertainty<S> u;
  u.spread.dead_time_std = S(1e-3);
  const S nan = std::numeric_limits<S>::quiet_NaN();
  EXPECT_TRUE(std::isnan(predstop::landing_error_std(predstop::landing_sensitivity(stop, nan, S(0)), u)));
  u.estimate.angle = S(4e-8);
  EXPECT_NEAR(double(predstop::landing_error_std(predstop::landing_sensitivity(stop, S(0), S(0)), u)),
              2e-4, 1e-9);
}

// A current-input observer without friction, load or narrowing is the linear (θ, ω, d) observer
// of estimate_covariance(): its error's variance under white angle noise, measured over a long
// run at constant speed, matches the steady state. The tolerance is 6σ of a variance estimated
// from N/(2τ) independent samples, τ = 1/(bw·Ts) samples the error's correlation time.
TEST(EstimateCovariance, CurrentObserverSteadyStateMatchesMonteCarlo) {
  predstop::CurrentObserverParams<double> p;
  p.bandwidth = 60.0;
  p.sample_period = 1e-3;
  p.latency = 2e-4;
  p.stick_speed = 0.0;
  predstop::CurrentObserver<double> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  const double sigma = 1e-3, w = 1.0, ts = p.sample_period;
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, sigma);
  const long n = 400000, warm = 5000;
  double s_aa = 0, s_ww = 0, s_aw = 0;
  predstop::EstimateCovariance<double> predicted{};
  for (long k = 0; k < n + warm; ++k) {
    const double t = static_cast<double>(k) * ts;
    // the angle measured `latency` before t, the estimate carried to t
    const double measured = w * (t - p.latency) + noise(rng);
    o.update(predstop::Time<double>(t), measured, 0.0);
    if (k < warm) continue;
    const predstop::Estimate<double> e = o.estimate();
    const double ea = e.angle - w * t, ew = e.speed - w;
    s_aa += ea * ea;
    s_ww += ew * ew;
    s_aw += ea * ew;
    if (k == warm) predicted = predstop::estimate_covariance(o, sigma * sigma);
  }
  const double tau = 1.0 / (p.bandwidth * ts);
  const double tol = 6.0 * std::sqrt(2.0 / (static_cast<double>(n) / (2.0 * tau)));
  EXPECT_NEAR(s_aa / n / predicted.angle, 1.0, tol);
  EXPECT_NEAR(s_ww / n / predicted.speed, 1.0, tol);
  EXPECT_NEAR(s_aw / n / std::sqrt(predicted.angle * predicted.speed),
              predicted.angle_speed / std::sqrt(predicted.angle * predicted.speed), tol);
}

// The same observer fed a noisy current as well: the current's white noise enters as an input
// acceleration K_t·i/J, and the (θ, ω, d) steady state with that input's variance q matches a
// long run (d̂'s too, the (2, 2) of current_observer_error_covariance); without q the prediction falls short of the run.
TEST(EstimateCovariance, CurrentNoiseEntersAsAnInputAcceleration) {
  predstop::CurrentObserverParams<double> p;
  p.bandwidth = 150.0;
  p.sample_period = 1e-3;
  p.latency = 0.0;
  p.stick_speed = 0.0;
  predstop::CurrentObserver<double> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  const double sigma = 2e-4, sigma_i = 0.2, w = 1.0, ts = p.sample_period;
  const double accel = p.torque_constant * sigma_i / p.inertia;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 1.0);
  const long n = 400000, warm = 5000;
  double s_aa = 0, s_ww = 0, s_dd = 0;
  for (long k = 0; k < n + warm; ++k) {
    const double t = static_cast<double>(k) * ts;
    o.update(predstop::Time<double>(t), w * t + sigma * noise(rng), sigma_i * noise(rng));
    if (k < warm) continue;
    const predstop::Estimate<double> e = o.estimate();
    const double ea = e.angle - w * t, ew = e.speed - w, ed = o.disturbance();
    s_aa += ea * ea;
    s_ww += ew * ew;
    s_dd += ed * ed;
  }
  const predstop::EstimateCovariance<double> predicted =
      predstop::estimate_covariance(o, sigma * sigma, accel * accel);
  const double d_var =
      predstop::current_observer_error_covariance(o, sigma * sigma, accel * accel)(2, 2);
  const double tau = 1.0 / (p.bandwidth * ts);
  const double tol = 6.0 * std::sqrt(2.0 / (static_cast<double>(n) / (2.0 * tau)));
  EXPECT_NEAR(s_aa / n / predicted.angle, 1.0, tol);
  EXPECT_NEAR(s_ww / n / predicted.speed, 1.0, tol);
  EXPECT_NEAR(s_dd / n / d_var, 1.0, tol);
  EXPECT_GT(s_ww / n / predstop::estimate_covariance(o, sigma * sigma).speed, 1.0 + 2.0 * tol);
}

// The creep speed for a tolerance: at it the band's scatter terms (landing_error_std's, at a
// settled creep) sum to exactly (tolerance/z)²; it falls as the scatter grows; the edge cases.
TYPED_TEST(LandingBandTest, CreepSpeedFitsTheToleranceAndFallsAsTheScatterGrows) {
  using S = TypeParam;
  const S z = S(2.5758293035489004), tol = S(0.1 * 3.14159265358979 / 180), floor = S(1e-4);
  const S a = S(44), share = S(0.9), top = S(7);
  const S rel = std::is_same_v<S, float> ? S(1e-4) : S(1e-10);
  ActuationSpread<S> spread{S(5e-4), S(0.04), S(5e-4)};
  const S w = predstop::creep_speed_for(tol, z, floor, spread, a, share, top);
  ASSERT_GT(w, S(0));
  ASSERT_LT(w, top);
  const S lag = share * spread.brake_lag_std;
  const S d = w * w / (S(2) * a);
  const S sigma2 = floor * floor + w * w * (spread.dead_time_std * spread.dead_time_std + lag * lag) +
                   d * d * spread.deceleration_rel_std * spread.deceleration_rel_std;
  EXPECT_NEAR(z * std::sqrt(sigma2) / tol, S(1), rel);
  S last = w;
  for (const S grow : {S(1.5), S(2), S(4)}) {  // more learned scatter: a lower creep
    ActuationSpread<S> more{spread.dead_time_std * grow, spread.deceleration_rel_std * grow,
                            spread.brake_lag_std * grow};
    const S slower = predstop::creep_speed_for(tol, z, floor, more, a, share, top);
    EXPECT_LT(slower, last) << grow;
    last = slower;
  }
  // nil scatter: any speed; a floor above the tolerance: none; a high cap: the cap holds
  EXPECT_EQ(predstop::creep_speed_for(tol, z, floor, ActuationSpread<S>{}, a, share, top), top);
  EXPECT_EQ(predstop::creep_speed_for(tol, z, tol, spread, a, share, top), S(0));
  EXPECT_EQ(predstop::creep_speed_for(tol, z, floor, spread, a, share, w / S(2)), w / S(2));
  const S nan = std::numeric_limits<S>::quiet_NaN();
  EXPECT_TRUE(std::isnan(predstop::creep_speed_for(nan, z, floor, spread, a, share, top)));
  EXPECT_TRUE(std::isnan(predstop::creep_speed_for(tol, z, floor, spread, S(0), share, top)));
  spread.dead_time_std = -spread.dead_time_std;
  EXPECT_TRUE(std::isnan(predstop::creep_speed_for(tol, z, floor, spread, a, share, top)));
}

}  // namespace
