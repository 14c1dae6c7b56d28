// The drive model, the current-input observer and the drive-aware stop (core only).
#include <gtest/gtest.h>

#include <algorithm>
#include <array>
#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "predstop/current_observer.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/drive_model.hpp"
#include "drive_loop_params.hpp"

namespace {

using namespace predstop;

template <class Scalar>
DriveModelParams<Scalar> paper_drive() {
  DriveModelParams<Scalar> d;  // defaults are the paper drive
  d.cruise_speed = Scalar(5);
  return d;
}

// Euler with a tiny step on the continuous model, for the zero-order-hold transition.
template <class Scalar>
DriveState<Scalar> euler(const DriveModelParams<Scalar>& p, DriveState<Scalar> s, double v,
                         double duration) {
  const int n = 200000;
  const double h = duration / n;
  double th = s.angle, w = s.speed, i = s.current;
  for (int k = 0; k < n; ++k) {
    const double sg = w > 0 ? 1.0 : (w < 0 ? -1.0 : 0.0);
    const double dw = (p.torque_constant * i - p.viscous_coefficient * w - p.coulomb_torque * sg -
                       p.load_torque) / p.inertia + s.disturbance;
    const double di = (v - p.resistance * i - p.back_emf * w) / p.inductance;
    th += w * h;
    w += dw * h;
    i += di * h;
  }
  s.angle = static_cast<Scalar>(th);
  s.speed = static_cast<Scalar>(w);
  s.current = static_cast<Scalar>(i);
  return s;
}

TEST(DriveModel, SampleTransitionMatchesTheContinuousModel) {
  DriveModel<double> m;
  const DriveModelParams<double> p = paper_drive<double>();
  ASSERT_EQ(m.configure(p), Status::Ok);
  DriveState<double> s{0.3, 2.0, 0.4, 2.0, 0.1, 0.5};
  const DriveState<double> ref = euler(p, s, 1.2, p.sample_period);
  m.propagate_sample(s, 1.2);
  EXPECT_NEAR(s.angle, ref.angle, 1e-8);
  EXPECT_NEAR(s.speed, ref.speed, 1e-6);
  EXPECT_NEAR(s.current, ref.current, 1e-5);
}

TEST(DriveModel, SubstepsAndInterpolationAgreeWithTheSampleTransition) {
  DriveModel<double> m;
  ASSERT_EQ(m.configure(paper_drive<double>()), Status::Ok);
  const DriveState<double> s{0.0, 1.0, 0.7, 1.0, 0.2, 0.0};
  DriveState<double> whole = s;
  m.propagate_sample(whole, 1.5);
  const DriveState<double> end = m.state_after(s, 1.5, 1e-3);
  EXPECT_NEAR(end.angle, whole.angle, 1e-12);
  EXPECT_NEAR(end.speed, whole.speed, 1e-10);
  // An instant between sub-steps: cubic Hermite of θ from (θ, ω) is exact to ~h⁴.
  const DriveModelParams<double> p = paper_drive<double>();
  const DriveState<double> mid = m.state_after(s, 1.5, 0.37e-3);
  const DriveState<double> ref = euler(p, s, 1.5, 0.37e-3);
  EXPECT_NEAR(mid.angle, ref.angle, 1e-9);
  EXPECT_NEAR(mid.speed, ref.speed, 2e-5);
}

// A root search asks state_after() for several offsets after one state; the span it keeps
// (the sub-step's ends) must give the numbers of a fresh call, bit for bit, in any order.
template <class Scalar>
void expect_span_reuse_is_exact() {
  DriveModel<Scalar> m;
  ASSERT_EQ(m.configure(paper_drive<Scalar>()), Status::Ok);
  const Scalar ts = m.params().sample_period;
  const Scalar h = ts / Scalar(DriveModel<Scalar>::kSubsteps);
  const DriveState<Scalar> s{Scalar(0.3), Scalar(4.0), Scalar(0.6), Scalar(4.2), Scalar(0.3),
                             Scalar(0.1)};
  const Scalar v = Scalar(2.5);
  std::mt19937 rng(7);
  std::uniform_real_distribution<double> any(0.0, 1.0);
  typename DriveModel<Scalar>::SubstepSpan span;
  int reused = 0;
  for (int k = 0; k < 400; ++k) {
    Scalar offset;
    switch (k % 5) {
      case 0: offset = static_cast<Scalar>(any(rng)) * ts; break;            // anywhere
      case 1: offset = static_cast<Scalar>(k % 9) * h; break;                // a sub-step's end
      case 2: offset = ts; break;                                            // the whole sample
      default: offset = Scalar(3.3) * h + static_cast<Scalar>(any(rng)) * Scalar(0.1) * h;  // one sub-step
    }
    const int before = span.substeps;
    const DriveState<Scalar> kept = m.state_after(s, v, offset, span);
    const DriveState<Scalar> fresh = m.state_after(s, v, offset);
    reused += before == span.substeps;
    EXPECT_EQ(kept.angle, fresh.angle) << k;
    EXPECT_EQ(kept.speed, fresh.speed) << k;
    EXPECT_EQ(kept.current, fresh.current) << k;
    EXPECT_EQ(kept.reference, fresh.reference) << k;
    EXPECT_EQ(kept.integral, fresh.integral) << k;
  }
  EXPECT_GT(reused, 100);  // the same sub-step came back (the case the span is for)
}

TEST(DriveModel, StateAfterWithAKeptSpanIsBitIdentical) {
  expect_span_reuse_is_exact<double>();
  expect_span_reuse_is_exact<float>();
}

// The current observer skips the Stribeck curve's exp where e^{−r²} is 0 in the Scalar
// (r² > 1 − ln(smallest positive)): that must hold for the libm in use, on both sides of it.
template <class Scalar>
void expect_exp_is_zero_past_the_cutoff() {
  using L = std::numeric_limits<Scalar>;
  const Scalar smallest = L::has_denorm == std::denorm_present ? L::denorm_min() : L::min();
  const Scalar cutoff = Scalar(1) - std::log(smallest);
  for (Scalar r2 = cutoff; r2 < Scalar(4) * cutoff; r2 += cutoff / Scalar(97))
    EXPECT_EQ(std::exp(-r2), Scalar(0)) << r2;
  EXPECT_GT(std::exp(-(cutoff - Scalar(2))), Scalar(0));  // the cutoff is not far past it
}

TEST(CurrentObserver, StribeckExpIsZeroPastItsCutoff) {
  expect_exp_is_zero_past_the_cutoff<double>();
  expect_exp_is_zero_past_the_cutoff<float>();
}

TEST(DriveModel, DriveUpdateRampsAndSaturates) {
  DriveModel<double> m;
  DriveModelParams<double> p = paper_drive<double>();
  p.supply_voltage = 1.0;
  ASSERT_EQ(m.configure(p), Status::Ok);
  DriveState<double> s{};
  const double v = m.drive_update(s);
  EXPECT_DOUBLE_EQ(s.reference, p.start_acceleration * p.sample_period);  // one ramp step
  EXPECT_LE(v, 1.0);
  s.reference = 5.0;
  s.integral = 0.5;
  const double saturated = m.drive_update(s);  // error 5 rad/s * kp = 5 V > supply
  EXPECT_DOUBLE_EQ(saturated, 1.0);
  EXPECT_DOUBLE_EQ(s.integral, 0.5);  // no windup while pushing into saturation
}

TEST(DriveModel, ConfigureNamesTheBadField) {
  DriveModel<double> m;
  auto with = [](auto mutate) {
    DriveModelParams<double> p;
    mutate(p);
    return p;
  };
  EXPECT_EQ(m.configure(with([](auto& p) { p.resistance = 0; })), Status::InvalidResistance);
  EXPECT_EQ(m.configure(with([](auto& p) { p.inductance = NAN; })), Status::InvalidInductance);
  EXPECT_EQ(m.configure(with([](auto& p) { p.torque_constant = -1; })),
            Status::InvalidTorqueConstant);
  EXPECT_EQ(m.configure(with([](auto& p) { p.back_emf = 0; })), Status::InvalidBackEmf);
  EXPECT_EQ(m.configure(with([](auto& p) { p.supply_voltage = INFINITY; })),
            Status::InvalidSupplyVoltage);
  EXPECT_EQ(m.configure(with([](auto& p) { p.speed_ki = -1; })), Status::InvalidSpeedGains);
  EXPECT_EQ(m.configure(with([](auto& p) { p.cruise_speed = 0; })), Status::InvalidCruiseSpeed);
  EXPECT_EQ(m.configure(with([](auto& p) { p.start_acceleration = 0; })),
            Status::InvalidStartAcceleration);
  EXPECT_STREQ(status_field(Status::InvalidResistance), "resistance");
  DriveAwareStop<double> stop;
  DriveAwareStopParams<double> dp;
  dp.drive.inductance = 0;
  EXPECT_EQ(stop.configure(dp), Status::InvalidInductance);
  dp = DriveAwareStopParams<double>{};
  dp.horizon = -1;
  EXPECT_EQ(stop.configure(dp), Status::InvalidHorizon);
}

// A closed loop in which the truth *is* the drive model: the stop must land on the target to
// the model's own precision, at any sample period, also when the move is too short for cruise.
// start_bias [rad/s] is added to the speed estimate from the second sample (the first moving
// one) until start_time_s (an observer's start transient); average_delay as
// DriveAwareStopParams::average_delay.
template <class Scalar>
double closed_loop_miss(double target, double cruise, double ts, double filter,
                        double start_bias = 0.0, double average_delay = 0.0,
                        double start_time_s = 0.1) {
  DriveAwareStopParams<Scalar> p = loop_params<Scalar>(target, cruise, ts);
  p.average_delay = Scalar(average_delay);
  p.stop.fire_time_filter = Scalar(filter);
  DriveAwareStop<Scalar> stop;
  EXPECT_EQ(stop.configure(p), Status::Ok);
  DriveModel<Scalar> truth;
  EXPECT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
  DriveState<Scalar> s{};
  for (int k = 0; k < 200000; ++k) {
    const Scalar t = Scalar(k) * Scalar(ts);
    const Scalar bias = k > 0 && t < Scalar(start_time_s) ? Scalar(start_bias) : Scalar(0);
    const Estimate<Scalar> est{t, s.angle, s.speed + bias, truth.acceleration(s)};
    const Command<Scalar> c = stop.step(est, {s.reference, s.integral, s.current, Scalar(0)});
    const Scalar v = truth.drive_update(s);
    if (c.kind == CommandKind::Brake) {
      // The drive runs on through the dead time from the fire instant, then the brake model.
      const Scalar actuation = elapsed<Scalar>(c.fire_time, est.time) + p.stop.dead_time;  // after t
      Scalar now = Scalar(0);
      Scalar volts = v;
      while (now + Scalar(ts) <= actuation) {
        truth.propagate_sample(s, volts);
        now += Scalar(ts);
        volts = truth.drive_update(s);
      }
      const DriveState<Scalar> a = truth.state_after(s, volts, actuation - now);
      return static_cast<double>(stop.rest_angle(a)) - target;
    }
    truth.propagate_sample(s, v);
  }
  return NAN;
}

// The firing sample's root search (Illinois regula falsi, at most kMaxRootIterations): the miss
// of the rest angle at the instant it returns, the landing error it leaves with an exact model,
// over the moves above. Returns the worst [rad]; counts the searches and those that used every
// iteration.
template <class Scalar>
double worst_root_miss(int& searches, int& capped) {
  double worst = 0;
  for (double ts : {1e-3, 4e-3, 2.5e-4}) {
    for (double target : {0.1, 0.5, 2.0, 8.0}) {
      for (double cruise : {1.0, 4.0, 7.0}) {
        const DriveAwareStopParams<Scalar> p = loop_params<Scalar>(target, cruise, ts);
        DriveAwareStop<Scalar> stop;
        EXPECT_EQ(stop.configure(p), Status::Ok);
        DriveModel<Scalar> truth;
        EXPECT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
        DriveState<Scalar> s{};
        for (int k = 0; k < 200000; ++k) {
          const Estimate<Scalar> est{Scalar(k) * Scalar(ts), s.angle, s.speed,
                                     truth.acceleration(s)};
          const Command<Scalar> c = stop.step(est, {s.reference, s.integral, s.current, Scalar(0)});
          if (stop.root_iterations() > 0) {
            ++searches;
            capped += stop.root_iterations() == DriveAwareStop<Scalar>::kMaxRootIterations;
            EXPECT_GE(stop.root_miss(), Scalar(0));  // never early
            worst = std::max(worst, double(stop.root_miss()));
          }
          if (c.kind == CommandKind::Brake) break;
          truth.propagate_sample(s, truth.drive_update(s));
        }
      }
    }
  }
  return worst;
}

TEST(DriveAwareStop, TheFiringSamplesRootSearchCostsUnderATenThousandthOfADegree) {
  const double bound = 1e-4 * M_PI / 180;  // 1e-4° [rad]
  int searches_d = 0, capped_d = 0, searches_f = 0, capped_f = 0;
  const double d = worst_root_miss<double>(searches_d, capped_d);
  const double f = worst_root_miss<float>(searches_f, capped_f);
  std::printf("root search: double %d searches, %d at the cap, worst miss %.2e deg; "
              "float %d searches, %d at the cap, worst miss %.2e deg\n",
              searches_d, capped_d, d * 180 / M_PI, searches_f, capped_f, f * 180 / M_PI);
  EXPECT_GE(searches_d, 30);  // at most one firing sample per move (36), the rest brake at once
  EXPECT_GE(searches_f, 30);
  EXPECT_LT(d, bound);
  EXPECT_LT(f, bound);
}

// The look-ahead's response tables (detail/drive_response.hpp) against the model run sample by
// sample (use_closed_form(false)): two stops fed the same noisy estimates and drive signals of a
// closed loop, over sample periods, targets, cruise speeds and a disturbance d̂, give the same
// command on every sample (the instant to 1e-9 s in double: rounding, the tables' sums instead of
// the samples' steps), and the tables answer most driving samples.
template <class Scalar>
void compare_closed_form(double tolerance_s, int& compared, int& tabled) {
  std::mt19937 rng(7);
  std::normal_distribution<double> noise(0.0, 1.0);
  for (double ts : {1e-3, 4e-3}) {
    for (double target : {0.1, 0.5, 2.0, -3.0}) {
      for (double cruise : {1.0, 4.0, 7.0}) {
        for (double d : {0.0, -1.5}) {
          DriveAwareStopParams<Scalar> p =
              loop_params<Scalar>(target, target < 0 ? -cruise : cruise, ts);
          p.stop.dead_time = Scalar(0.0205);  // a phase inside the sample: the sub-steps too
          p.stop.fire_time_filter = Scalar(0.06);
          p.average_delay = Scalar(0.03);  // the average starts past the dither (below)
          DriveAwareStop<Scalar> fast, slow;
          ASSERT_EQ(fast.configure(p), Status::Ok);
          ASSERT_EQ(slow.configure(p), Status::Ok);
          slow.use_closed_form(false);
          EXPECT_TRUE(fast.closed_form_ready());
          DriveModel<Scalar> truth;
          ASSERT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
          DriveState<Scalar> s{};
          for (int k = 0; k < 200000; ++k) {
            const Estimate<Scalar> est{Scalar(k) * Scalar(ts), s.angle + Scalar(2e-4 * noise(rng)),
                                       s.speed + Scalar(5e-3 * noise(rng)), truth.acceleration(s)};
            const DriveSignals<Scalar> sig{s.reference, s.integral,
                                           s.current + Scalar(1e-3 * noise(rng)), Scalar(d)};
            const Command<Scalar> a = fast.step(est, sig);
            const Command<Scalar> b = slow.step(est, sig);
            EXPECT_EQ(a.kind, b.kind);
            if (a.kind != b.kind) return;
            // In the move's first milliseconds (ω < 0.2 rad/s here) the stepped model's ω dithers
            // through 0 with its Coulomb term while the tables keep the motion's sign: far from
            // the target, predictions past the horizon (not averaged), no command.
            const bool started = std::abs(double(s.speed)) >= 0.2;
            if (started && is_finite(b.fire_time)) {
              compared += fast.closed_form_ready();
              // per rad of the angle's magnitude, per rad/s (the rounding of θ, as an instant)
              EXPECT_NEAR(elapsed<Scalar>(a.fire_time, b.fire_time), 0.0,
                          tolerance_s * std::max(1.0, std::abs(target)) / cruise)
                  << ts << " " << target << " " << cruise << " " << d << " k " << k;
            }
            if (started) {
              EXPECT_NEAR(double(fast.onset_speed()), double(slow.onset_speed()), 1e3 * tolerance_s);
            }
            if (a.kind != CommandKind::Drive) {
              tabled += fast.closed_form_steps();
              EXPECT_EQ(slow.closed_form_steps(), 0);
              break;
            }
            truth.propagate_sample(s, truth.drive_update(s));
            s.disturbance = Scalar(d);
          }
        }
      }
    }
  }
}

TEST(DriveAwareStop, TheResponseTablesPredictAsTheModelSampleBySample) {
  int compared = 0, tabled = 0;
  compare_closed_form<double>(1e-9, compared, tabled);
  std::printf("double: %d commands compared, %d look-aheads from the tables\n", compared, tabled);
  EXPECT_GT(tabled, compared / 2);
  compared = tabled = 0;
  // float: the stepped model rounds θ on each of its ~120 samples (6e-8 rad each at 0.5 rad,
  // 1.2e-7 per rad), ~1.5e-5 s of instant per rad at 1 rad/s; the table rounds once.
  compare_closed_form<float>(2e-5, compared, tabled);
  std::printf("float: %d commands compared, %d look-aheads from the tables\n", compared, tabled);
  EXPECT_GT(tabled, compared / 2);
}

TEST(DriveAwareStop, LandsOnTheTargetAtCruiseDuringTheRampAndOnShortMoves) {
  for (double ts : {1e-3, 4e-3, 2.5e-4}) {
    for (double target : {0.1, 0.5, 2.0, 8.0}) {
      for (double cruise : {1.0, 4.0, 7.0}) {
        const double miss = closed_loop_miss<double>(target, cruise, ts, 0.0);
        EXPECT_LT(std::abs(miss), 1e-7) << ts << " " << target << " " << cruise;
      }
    }
  }
}

// The command instant's average starts average_delay after the move's first prediction: a
// speed estimate biased early in the move (the observer's start transient) no longer reaches
// a short move's stop, which it did through the average's first samples.
TEST(DriveAwareStop, TheAverageStartsAfterTheDelay) {
  // The estimate is biased for the move's first 0.1 s.
  const double ts = 4e-3, filter = 0.06, target = 0.6, cruise = 6.0, bias = 0.05;  // rad, rad/s
  const double clean = closed_loop_miss<double>(target, cruise, ts, filter);
  const double biased = closed_loop_miss<double>(target, cruise, ts, filter, bias);
  const double clean_delayed = closed_loop_miss<double>(target, cruise, ts, filter, 0.0, 0.1);
  const double biased_delayed = closed_loop_miss<double>(target, cruise, ts, filter, bias, 0.1);
  EXPECT_LT(std::abs(clean), 1e-4);  // rad
  EXPECT_LT(std::abs(clean_delayed), 1e-4);
  EXPECT_GT(std::abs(biased - clean), 1.5e-4) << biased;  // the early predictions are averaged in
  EXPECT_EQ(biased_delayed, clean_delayed);  // the delayed average never sees them
  DriveAwareStop<double> stop;
  DriveAwareStopParams<double> dp;
  dp.average_delay = -1.0;
  EXPECT_EQ(stop.configure(dp), Status::InvalidAverageDelay);
  dp.average_delay = NAN;
  EXPECT_EQ(stop.configure(dp), Status::InvalidAverageDelay);
  EXPECT_STREQ(status_field(Status::InvalidAverageDelay), "average_delay");
}

// The average of the command instant is the plain mean of the move's first predictions, then
// exponential: the first one no longer keeps a weight of several samples.
TEST(FireTimeAverage, IsThePlainMeanOfTheFirstPredictions) {
  predstop::detail::FireTimeAverage<double> a;
  const double w = 0.1;  // Ts/(T_f + Ts): the mean for the first 10 predictions
  EXPECT_EQ(a.update(1.0, w), 1.0);
  EXPECT_DOUBLE_EQ(a.update(2.0, w), 1.5);
  EXPECT_DOUBLE_EQ(a.update(6.0, w), 3.0);
  for (int n = 4; n <= 10; ++n) a.update(3.0, w);
  EXPECT_DOUBLE_EQ(a.origin + a.average, 3.0);  // kept relative to ⌊first prediction⌋
  a.update(14.0, w);  // 11th: 1/11 < w, the exponential weight
  EXPECT_DOUBLE_EQ(a.origin + a.average, 3.0 + w * 11.0);
  a.reset();
  EXPECT_EQ(a.update(-5.0, w), -5.0);  // a new move starts afresh
  EXPECT_DOUBLE_EQ(a.update(-3.0, w), -4.0);
}

TEST(DriveAwareStop, FloatAgreesWithDouble) {
  for (double target : {0.1, 2.0}) {
    const double d = closed_loop_miss<double>(target, 5.0, 1e-3, 0.06);
    const double f = closed_loop_miss<float>(target, 5.0, 1e-3, 0.06);
    EXPECT_LT(std::abs(d), 2e-4);  // the average of a stationary instant barely lags
    EXPECT_NEAR(f, d, 2e-4);
  }
}

// The learner across stops takes the drive's acceleration through the dead time from here: in
// the start ramp (accelerating, the PI still settling) the onset speed is the truth's one dead
// time later, not ω̂ + α̂·τ_d (the ramp ends inside the dead time).
TEST(DriveAwareStop, OnsetSpeedIsTheDrivesSpeedOneDeadTimeLater) {
  DriveAwareStopParams<double> p;
  p.stop.target = 50.0;  // far: no command during this test
  p.stop.coulomb_torque = 2e-3;
  p.drive.cruise_speed = 4.0;
  DriveAwareStop<double> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  EXPECT_TRUE(std::isnan(stop.onset_speed()));
  DriveModel<double> truth;
  ASSERT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
  const int dead_samples = static_cast<int>(std::lround(p.stop.dead_time / p.stop.sample_period));
  DriveState<double> s{};
  double worst_tangent = 0.0;
  for (int k = 0; k < 400; ++k) {
    const double t = k * p.stop.sample_period;
    const double alpha = truth.acceleration(s);
    ASSERT_EQ(stop.step({t, s.angle, s.speed, alpha}, {s.reference, s.integral, s.current, 0.0}).kind,
              CommandKind::Drive);
    DriveState<double> ahead = s;
    bool turns = false;  // the model's speed crosses zero (its Coulomb term flips) on the way
    for (int j = 0; j < dead_samples; ++j) {
      truth.propagate_sample(ahead, truth.drive_update(ahead));
      turns = turns || !(ahead.speed > 0.0);
    }
    // The stop's closed form keeps the friction's sign of the motion (drive_response.hpp): in
    // the move's first milliseconds, where the model's ω (< 0.05 rad/s) dithers through 0 with
    // its Coulomb term, the stepped truth is another model.
    if (s.speed > 0.0 && !turns) {
      EXPECT_NEAR(stop.onset_speed(), ahead.speed, 1e-9) << t;
      // ... and the kick of the current's decay there, K_t·i·L/(R·J) (rest_angle() adds it).
      const DriveModelParams<double>& d = stop.model().params();
      EXPECT_NEAR(stop.onset_kick(),
                  d.torque_constant * ahead.current * d.inductance / (d.resistance * d.inertia),
                  1e-9) << t;
      // the same to rounding (the table's sums, not the samples' steps)
      EXPECT_NEAR(stop.onset_kick(), stop.kick(ahead), 1e-12 * std::abs(stop.onset_kick()));
      worst_tangent = std::max(worst_tangent, std::abs(s.speed + alpha * p.stop.dead_time - ahead.speed));
    }
    truth.propagate_sample(s, truth.drive_update(s));
  }
  EXPECT_GT(worst_tangent, 0.05);  // the tangent misses it by > 0.05 rad/s somewhere in the ramp
  stop.reset();
  EXPECT_TRUE(std::isnan(stop.onset_speed()));
  EXPECT_TRUE(std::isnan(stop.onset_kick()));
}

TEST(DriveAwareStop, TooCloseBrakesAtOnceAndReportsTheOvershoot) {
  DriveAwareStopParams<double> p;
  p.stop.target = 0.05;
  DriveAwareStop<double> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  const Command<double> c = stop.step({0.0, 0.04, 2.4, 0.0}, {2.4, 0.0, 0.1, 0.0});
  EXPECT_EQ(c.kind, CommandKind::Brake);
  EXPECT_DOUBLE_EQ(c.fire_time, 0.0);
  EXPECT_GT(c.predicted_overshoot, 0.02);
  EXPECT_NEAR(c.predicted_stop_angle, 0.05 + c.predicted_overshoot, 1e-12);
}

TEST(DriveAwareStop, NonFiniteDriveSignalLatchesAFaultAndBrakes) {
  DriveAwareStop<double> stop;
  ASSERT_EQ(stop.configure(DriveAwareStopParams<double>{}), Status::Ok);
  const Command<double> c = stop.step({0.0, 0.0, 1.0, 0.0}, {1.0, 0.0, NAN, 0.0});
  EXPECT_EQ(c.kind, CommandKind::Brake);
  EXPECT_EQ(stop.phase(), StopPhase::Fault);
  EXPECT_EQ(stop.fault_reason(), Status::NonFiniteDriveSignal);
}

// A drive signal lost after the stop is scheduled, while it brakes or once it holds is latched
// as a lost estimate is (it was answered Ok Brake / Hold without a fault).
TEST(DriveAwareStop, NonFiniteDriveSignalAfterTheStopIsScheduledOrDoneLatchesAFault) {
  DriveAwareStopParams<double> p;
  p.stop.target = 2.0;  // [rad]
  p.drive.cruise_speed = 4.0;  // [rad/s]
  DriveModel<double> truth;
  ASSERT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
  DriveAwareStop<double> stop;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  DriveState<double> s{};
  const double ts = p.stop.sample_period;
  int k = 0;
  for (; k < 100000; ++k) {  // drive the model until the stop is scheduled
    const Estimate<double> est{k * ts, s.angle, s.speed, truth.acceleration(s)};
    if (stop.step(est, {s.reference, s.integral, s.current, 0.0}).kind == CommandKind::Brake)
      break;
    truth.propagate_sample(s, truth.drive_update(s));
  }
  ASSERT_EQ(stop.phase(), StopPhase::StopScheduled);
  const Estimate<double> next{(k + 1) * ts, s.angle, s.speed, 0.0};
  const Command<double> c = stop.step(next, {s.reference, NAN, s.current, 0.0});
  EXPECT_EQ(c.kind, CommandKind::Brake);
  EXPECT_EQ(c.status, Status::Fault);
  EXPECT_EQ(stop.phase(), StopPhase::Fault);
  EXPECT_EQ(stop.fault_reason(), Status::NonFiniteDriveSignal);
  EXPECT_DOUBLE_EQ(c.fire_time, next.time);  // brakes now, not at the scheduled instant

  DriveAwareStopParams<double> q;
  q.stop.target = 0.05;  // too close: brakes at once
  for (const bool rest : {false, true}) {
    ASSERT_EQ(stop.configure(q), Status::Ok);
    ASSERT_EQ(stop.step({0.0, 0.04, 2.4, 0.0}, {2.4, 0.0, 0.1, 0.0}).kind, CommandKind::Brake);
    ASSERT_EQ(stop.phase(), StopPhase::Braking);
    if (rest) {
      ASSERT_EQ(stop.step({0.1, 0.06, 0.0, 0.0}, {0.0, 0.0, 0.0, 0.0}).kind, CommandKind::Hold);
      ASSERT_EQ(stop.phase(), StopPhase::Stopped);
    }
    const Command<double> d = stop.step({0.2, 0.06, 0.0, 0.0}, {0.0, 0.0, INFINITY, 0.0});
    EXPECT_EQ(d.kind, CommandKind::Brake) << rest;
    EXPECT_EQ(stop.phase(), StopPhase::Fault) << rest;
    EXPECT_EQ(stop.fault_reason(), Status::NonFiniteDriveSignal) << rest;
  }
}

TEST(DriveAwareStop, AbsurdFiniteSignalsFaultInsteadOfANonFiniteCommand) {
  DriveAwareStop<float> stop;
  DriveAwareStopParams<float> p;
  p.stop.target = 100.0f;
  ASSERT_EQ(stop.configure(p), Status::Ok);
  const Command<float> c = stop.step({0.0f, 0.0f, 1.0f, 0.0f}, {1.0f, 0.0f, 1e30f, 0.0f});
  EXPECT_TRUE(is_finite(c.fire_time));
  EXPECT_TRUE(std::isfinite(c.predicted_stop_angle));
  EXPECT_EQ(c.kind, CommandKind::Brake);
  EXPECT_EQ(stop.phase(), StopPhase::Fault);
}

// The observer driven by the current tracks a known trajectory without the lag of a loop that
// must infer the acceleration, and its disturbance state finds an unmodeled load.
TEST(CurrentObserver, TracksAnAcceleratingShaftAndFindsTheLoad) {
  CurrentObserverParams<double> p;
  p.coulomb_torque = 2e-3;
  p.load_torque = 0.0;  // the true load below is unknown to the model
  CurrentObserver<double> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  const double load = 3e-3, J = p.inertia, kt = p.torque_constant;
  double th = 0, w = 0;
  for (int k = 0; k <= 3000; ++k) {
    const double t = k * 1e-3;
    const double i = t < 1.5 ? 0.5 : 0.2;  // accelerate, then cruise-ish
    o.update(t, th, i);
    const double a = (kt * i - 2e-3 - load) / J;
    th += w * 1e-3 + 0.5 * a * 1e-6;
    w += a * 1e-3;
    if (k == 1400) {
      EXPECT_NEAR(o.estimate().speed, w - a * 1e-3, 2e-3);
      EXPECT_NEAR(o.disturbance(), -load / J, 0.05);
    }
  }
  EXPECT_FALSE(o.faulted());
  EXPECT_EQ(o.update(4.0, NAN, 0.1), Status::Fault);
  EXPECT_TRUE(o.faulted());
}

// Every non-finite parameter is refused, also one whose feature is off (narrowing without a
// cruise bandwidth, the voltage model without a correction bandwidth): params() held NaN.
TEST(CurrentObserver, RefusesANonFiniteParameterWhoseFeatureIsOff) {
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  struct Case {
    double CurrentObserverParams<double>::*field;
    Status expected;
  };
  for (const Case& c : {Case{&CurrentObserverParams<double>::narrowing_time,
                             Status::InvalidCruiseBandwidth},
                        Case{&CurrentObserverParams<double>::resistance, Status::InvalidResistance},
                        Case{&CurrentObserverParams<double>::back_emf, Status::InvalidBackEmf}}) {
    for (const double bad : {nan, inf, -inf}) {
      CurrentObserverParams<double> p;
      ASSERT_EQ(p.cruise_bandwidth, 0.0);
      ASSERT_EQ(p.current_correction_bandwidth, 0.0);
      p.*c.field = bad;
      CurrentObserver<double> o;
      EXPECT_EQ(o.configure(p), c.expected) << bad;
      EXPECT_FALSE(std::isnan(o.params().*c.field)) << bad;
    }
  }
  CurrentObserverParams<double> p;  // finite values of an unused feature stay accepted
  p.narrowing_time = 0.0;
  p.resistance = 0.0;
  p.back_emf = -1.0;
  CurrentObserver<double> o;
  EXPECT_EQ(o.configure(p), Status::Ok);
  CurrentObserverParams<float> f;
  f.narrowing_time = std::numeric_limits<float>::quiet_NaN();
  CurrentObserver<float> of;
  EXPECT_EQ(of.configure(f), Status::InvalidCruiseBandwidth);
}

TEST(CurrentObserver, GainsPlaceTheErrorPolesAtTheBandwidth) {
  // The error of a constant-speed track decays as p³ = e^{−3·bw·Ts} per sample at worst; after
  // 10/bw it is below 1e-6 of the initial speed error.
  CurrentObserverParams<double> p;
  p.bandwidth = 50.0;
  p.coulomb_torque = 0.0;
  CurrentObserver<double> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  const double w = 3.0;
  for (int k = 0; k <= 400; ++k) o.update(k * 1e-3, w * k * 1e-3, 0.0);
  EXPECT_NEAR(o.estimate().speed, w, 1e-4);
  EXPECT_EQ(o.configure([] {
              CurrentObserverParams<double> q;
              q.bandwidth = 600.0;  // bw·Ts > 0.5
              return q;
            }()),
            Status::InvalidBandwidth);
}

TEST(CurrentObserver, ValidationNamesTheOutlierSettings) {
  CurrentObserver<double> o;
  CurrentObserverParams<double> p;
  p.outlier_gate = -1.0;
  EXPECT_EQ(o.configure(p), Status::InvalidOutlierGate);
  p = CurrentObserverParams<double>{};
  p.max_consecutive_outliers = 0;
  EXPECT_EQ(o.configure(p), Status::InvalidMaxConsecutiveOutliers);
  EXPECT_STREQ(predstop::status_field(Status::InvalidMaxConsecutiveOutliers),
               "max_consecutive_outliers");
  EXPECT_EQ(o.update(0.0, 0.0, 0.0), Status::Fault);  // a refused configuration leaves it unconfigured
}

// A frictionless current observer at bw = 30 rad/s (α_u = 0 with no current: the error dynamics
// are linear) with the disturbance pole bw_d (0: the triple pole) and the gate g.
CurrentObserverParams<double> frictionless_observer(double bw_d = 0.0, double gate = 0.0) {
  CurrentObserverParams<double> p;
  p.bandwidth = 30.0;
  p.coulomb_torque = 0.0;
  p.disturbance_bandwidth = bw_d;
  p.disturbance_gate = gate;
  return p;
}

// The angle arrives L late, so the state is that of t − L and the current that moved it is the
// one L earlier: at the end of a 25 rad/s² ramp (the end of a drop to a creep speed) ω̂ then stays
// on the shaft's speed. With the sample's own current the estimate ran L·25 rad/s² = 1.4 °/s
// ahead there, decaying over ~1/bw. Exact model (no friction, τ_e = 0), L = 1 ms and 0.4 ms.
TEST(CurrentObserver, TheCurrentIsDelayedByTheAnglesLatency) {
  for (const double latency : {1e-3, 4e-4}) {
    CurrentObserverParams<double> p = frictionless_observer();
    p.electrical_time_constant = 0.0;
    p.latency = latency;
    CurrentObserver<double> o;
    ASSERT_EQ(o.configure(p), Status::Ok);
    const double ts = p.sample_period, J = p.inertia, kt = p.torque_constant;
    const double ramp_end = 0.3, ramp = 25.0;  // [s], [rad/s²]
    // The shaft under i(t) = the current of the sample that ends after t (τ_e = 0).
    auto angle_at = [&](double t) {
      const double u = std::min(t, ramp_end);
      return 0.5 * ramp * u * u + ramp * ramp_end * std::max(0.0, t - ramp_end);
    };
    auto speed_at = [&](double t) { return ramp * std::min(t, ramp_end); };
    double worst = 0;  // largest |ω̂ − ω| over the hold after the ramp [rad/s]
    for (int k = 0; k <= 450; ++k) {
      const double t = k * ts;
      const double i = t <= ramp_end + 1e-12 && k > 0 ? ramp * J / kt : 0.0;
      ASSERT_EQ(o.update(t, angle_at(std::max(0.0, t - latency)), i), Status::Ok);
      if (t > ramp_end) worst = std::max(worst, std::abs(o.estimate().speed - speed_at(t)));
    }
    SCOPED_TRACE(latency);
    EXPECT_LT(worst * 180.0 / M_PI, 0.05);  // [°/s]
  }
}

// With a disturbance pole of its own the error still obeys the third-order recurrence of the
// placed poles p, p, p_d exactly: e_{k+3} = s1·e_{k+2} − s2·e_{k+1} + s3·e_k.
TEST(CurrentObserver, ADisturbancePoleOfItsOwnIsPlacedExactly) {
  const CurrentObserverParams<double> p = frictionless_observer(2.0);
  CurrentObserver<double> o;
  ASSERT_EQ(o.configure(p), Status::Ok);
  const double ts = p.sample_period, w = 3.0;
  const double q = std::exp(-30.0 * ts), qd = std::exp(-2.0 * ts);
  const double s1 = 2 * q + qd, s2 = q * q + 2 * q * qd, s3 = q * q * qd;
  std::vector<double> e;
  for (int k = 0; k <= 60; ++k) {
    o.update(k * ts, w * k * ts, 0.0);  // initialized at rest: a speed error of −w
    if (k >= 1) e.push_back(o.estimate().speed - w);
  }
  for (std::size_t k = 0; k + 3 < e.size(); ++k)
    EXPECT_NEAR(e[k + 3], s1 * e[k + 2] - s2 * e[k + 1] + s3 * e[k], 1e-12 * w) << k;
}

// A slow d pole passes less angle noise into ω̂ (the gain k3 feeds ω through d̂) and still finds
// a load the model does not know, at its own pace.
TEST(CurrentObserver, ASlowDisturbancePolePassesLessNoiseAndStillFindsTheLoad) {
  const CurrentObserverParams<double> triple = frictionless_observer();
  const CurrentObserverParams<double> slow = frictionless_observer(2.0);
  CurrentObserver<double> a, b;
  ASSERT_EQ(a.configure(triple), Status::Ok);
  ASSERT_EQ(b.configure(slow), Status::Ok);
  std::mt19937_64 rng(5);
  std::normal_distribution<double> noise(0.0, 1e-3);  // ≈ 0.057°: the paper's sensor
  double sum_a = 0, sum_b = 0;
  int n = 0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * 1e-3, w = 2.0, m = w * t + noise(rng);
    a.update(t, m, 0.0);
    b.update(t, m, 0.0);
    if (k >= 3000) {
      sum_a += std::pow(a.estimate().speed - w, 2);
      sum_b += std::pow(b.estimate().speed - w, 2);
      ++n;
    }
  }
  const double rms_a = std::sqrt(sum_a / n), rms_b = std::sqrt(sum_b / n);
  EXPECT_LT(rms_b, 0.6 * rms_a) << rms_a << " " << rms_b;  // ≈ 0.19/0.42 in the closed loop
  // A load of −2 rad/s² that the model lacks: after 3 s (6 time constants of 1/bw_d) d̂ has it.
  CurrentObserver<double> c;
  ASSERT_EQ(c.configure(slow), Status::Ok);
  double th = 0, w = 2.0;
  for (int k = 0; k <= 3000; ++k) {
    c.update(k * 1e-3, th, 0.0);
    th += w * 1e-3 - 0.5 * 2.0 * 1e-6;
    w -= 2.0 * 1e-3;
  }
  EXPECT_NEAR(c.disturbance(), -2.0, 0.02);
  EXPECT_NEAR(c.estimate().speed, w + 2.0 * 1e-3, 2e-3);
  CurrentObserverParams<double> bad = slow;
  bad.disturbance_bandwidth = 600.0;  // bw_d·Ts > 0.5
  EXPECT_EQ(c.configure(bad), Status::InvalidDisturbanceBandwidth);
  bad.disturbance_bandwidth = -1.0;
  EXPECT_EQ(c.configure(bad), Status::InvalidDisturbanceBandwidth);
  EXPECT_STREQ(predstop::status_field(Status::InvalidDisturbanceBandwidth), "disturbance_bandwidth");
}

// The gate widens the slow d pole while the innovations are biased: a load step the model does
// not know is found about as fast as by the triple pole, and the noise stays that of the slow one.
// Observers on a shaft at 2 rad/s (1 kHz, angle noise 1e-3 rad) whose −3 rad/s² load, unknown to
// them, starts at 3 s: for each the ω̂ error's rms over the cruise (1.5–3 s) and its worst from
// 3.3 s on (0.3 s after the step).
struct LoadStepScore {
  double cruise_rms{0};
  double worst_after{0};
};

template <std::size_t N>
std::array<LoadStepScore, N> load_step_scores(const std::array<CurrentObserverParams<double>, N>& params) {
  std::array<CurrentObserver<double>, N> o{};
  for (std::size_t j = 0; j < N; ++j) EXPECT_EQ(o[j].configure(params[j]), Status::Ok);
  std::mt19937_64 rng(7);
  std::normal_distribution<double> noise(0.0, 1e-3);
  std::array<double, N> sum{};
  std::array<LoadStepScore, N> score{};
  double th = 0, w = 2.0;
  int n = 0;
  for (int k = 0; k <= 5000; ++k) {
    const double t = k * 1e-3, a = t >= 3.0 ? -3.0 : 0.0;
    const double m = th + noise(rng);
    for (std::size_t j = 0; j < N; ++j) {
      o[j].update(t, m, 0.0);
      const double e = o[j].estimate().speed - w;
      if (k >= 1500 && k < 3000) sum[j] += e * e;
      if (k >= 3300) score[j].worst_after = std::max(score[j].worst_after, std::abs(e));
    }
    n += k >= 1500 && k < 3000;
    th += w * 1e-3 + 0.5 * a * 1e-6;
    w += a * 1e-3;
  }
  for (std::size_t j = 0; j < N; ++j) score[j].cruise_rms = std::sqrt(sum[j] / n);
  return score;
}

TEST(CurrentObserver, TheGateWidensTheDisturbancePoleForALoadStepOnly) {
  const CurrentObserverParams<double> triple = frictionless_observer();
  const CurrentObserverParams<double> slow = frictionless_observer(2.0);
  const CurrentObserverParams<double> gated = frictionless_observer(2.0, 4.5);
  const std::array<LoadStepScore, 3> score = load_step_scores<3>({triple, slow, gated});
  const double worst[3] = {score[0].worst_after, score[1].worst_after, score[2].worst_after};
  const double rms_triple = score[0].cruise_rms, rms_slow = score[1].cruise_rms,
               rms_gated = score[2].cruise_rms;
  EXPECT_LT(rms_gated, 1.1 * rms_slow) << rms_gated << " " << rms_slow;
  EXPECT_LT(rms_gated, 0.6 * rms_triple) << rms_gated << " " << rms_triple;
  // The slow pole alone still carries the step 0.3 s on; the gated one has let it go.
  EXPECT_GT(worst[1], 3.0 * worst[2]) << worst[1] << " " << worst[2];
  EXPECT_LT(worst[2], 2.0 * worst[0] + 0.01) << worst[2] << " " << worst[0];
  CurrentObserverParams<double> bad = gated;
  bad.disturbance_gate = -1.0;
  CurrentObserver<double> o;
  EXPECT_EQ(o.configure(bad), Status::InvalidDisturbanceBandwidth);
}

// With the breakaway torque T_s the observer keeps a shaft whose motor torque lies between T_c
// and T_s at rest, as the plant's static friction does; at speed the Stribeck curve is T_c.
TEST(CurrentObserver, TheStribeckCurveHoldsTheShaftUntilTheBreakaway) {
  CurrentObserverParams<double> coulomb;
  coulomb.coulomb_torque = 2e-3;
  CurrentObserverParams<double> stribeck = coulomb;
  stribeck.static_torque = 3e-3;
  stribeck.stribeck_speed = 0.1;
  const double current = 2.5e-3 / coulomb.torque_constant;  // T_c < K_t·i < T_s
  CurrentObserver<double> a, b;
  ASSERT_EQ(a.configure(coulomb), Status::Ok);
  ASSERT_EQ(b.configure(stribeck), Status::Ok);
  double drift_a = 0, drift_b = 0;
  for (int k = 0; k <= 100; ++k) {
    a.update(k * 1e-3, 0.0, current);
    b.update(k * 1e-3, 0.0, current);
    drift_a = std::max(drift_a, std::abs(a.estimate().speed));
    drift_b = std::max(drift_b, std::abs(b.estimate().speed));
  }
  EXPECT_GT(drift_a, 1e-4);  // Coulomb only: the model pushes a shaft that does not move
  EXPECT_EQ(drift_b, 0.0);
  // At 2 rad/s = 20 ω_s the curve is T_c: a current that balances T_c leaves nothing for d̂.
  CurrentObserver<double> c;
  ASSERT_EQ(c.configure(stribeck), Status::Ok);
  const double cruise = coulomb.coulomb_torque / coulomb.torque_constant;
  for (int k = 0; k <= 4000; ++k) c.update(k * 1e-3, 2.0 * k * 1e-3, k == 0 ? 0.0 : cruise);
  EXPECT_NEAR(c.disturbance(), 0.0, 1e-3);
  EXPECT_NEAR(c.estimate().speed, 2.0, 1e-5);
  CurrentObserverParams<double> bad = stribeck;
  bad.stribeck_speed = 0.0;
  EXPECT_EQ(a.configure(bad), Status::InvalidStaticFriction);
  bad = stribeck;
  bad.static_torque = -1e-3;
  EXPECT_EQ(a.configure(bad), Status::InvalidStaticFriction);
  bad.static_torque = 1e-3;  // below T_c: Coulomb only, valid
  EXPECT_EQ(a.configure(bad), Status::Ok);
  EXPECT_STREQ(predstop::status_field(Status::InvalidStaticFriction), "static_torque");
}

// The pole narrows from bw to bw_c while the shaft keeps moving: the cruise estimate passes less
// of the angle noise; the start and a new start after sticking keep the wide pole.
TEST(CurrentObserver, ThePoleNarrowsWhileTheShaftMovesAndWidensAgainWhenItSticks) {
  CurrentObserverParams<double> wide;
  wide.bandwidth = 30.0;
  wide.coulomb_torque = 0.0;
  CurrentObserverParams<double> narrowing = wide;
  narrowing.cruise_bandwidth = 15.0;
  narrowing.narrowing_time = 0.3;
  CurrentObserver<double> a, b;
  ASSERT_EQ(a.configure(wide), Status::Ok);
  ASSERT_EQ(b.configure(narrowing), Status::Ok);
  std::mt19937_64 rng(3);
  std::normal_distribution<double> noise(0.0, 1e-3);
  double sum_a = 0, sum_b = 0, early = 0;
  int n = 0;
  double th = 0;
  for (int k = 0; k <= 6000; ++k) {
    const double t = k * 1e-3;
    const bool moving = k < 3000 || k >= 3500;  // stands still from 3.0 to 3.5 s
    const double w = moving ? 2.0 : 0.0;
    const double m = th + noise(rng);
    a.update(t, m, 0.0);
    b.update(t, m, 0.0);
    th += w * 1e-3;
    const double ea = a.estimate().speed - w, eb = b.estimate().speed - w;
    if (k >= 1500 && k < 3000) {
      sum_a += ea * ea;
      sum_b += eb * eb;
      ++n;
    }
    if ((k > 5 && k < 20) || (k > 3505 && k < 3520))
      early = std::max(early, std::abs(a.estimate().speed - b.estimate().speed));
  }
  const double rms_a = std::sqrt(sum_a / n), rms_b = std::sqrt(sum_b / n);
  EXPECT_LT(rms_b, 0.6 * rms_a) << rms_a << " " << rms_b;  // ≈ (15/30)^1.5 = 0.35
  EXPECT_LT(early, 0.01 * 2.0);  // the starts see (nearly) the wide pole: 1 % of the step
  CurrentObserver<double> c;
  CurrentObserverParams<double> bad = narrowing;
  bad.cruise_bandwidth = 40.0;  // wider than bw
  EXPECT_EQ(c.configure(bad), Status::InvalidCruiseBandwidth);
  bad.cruise_bandwidth = 15.0;
  bad.narrowing_time = 0.0;
  EXPECT_EQ(c.configure(bad), Status::InvalidCruiseBandwidth);
  EXPECT_STREQ(predstop::status_field(Status::InvalidCruiseBandwidth), "cruise_bandwidth");
}

// A DC motor at quasi-static electrics (τ_e = 0) started by a constant voltage, exactly:
// ω' = (K_t (V − K_e ω)/R − T_c)/J, i = (V − K_e ω)/R; the current observer's own defaults.
struct VoltageDrivenShaft {
  double kt = 0.02, ke = 0.02, r = 2.0, j = 5e-4, tc = 2e-3, v = 0.3;
  double theta = 0, omega = 0.0;  // from rest; V = T_c R/K_t + K_e ω settles at 5 rad/s
  double current() const { return (v - ke * omega) / r; }
  void advance(double dt) {
    const double a = (kt * v / r - tc) / j, b = kt * ke / (r * j), w_inf = a / b;
    const double e = std::exp(-b * dt);
    theta += w_inf * dt + (omega - w_inf) * (1.0 - e) / b;
    omega = w_inf + (omega - w_inf) * e;
  }
};

CurrentObserverParams<double> voltage_observer(double correction_bandwidth) {
  CurrentObserverParams<double> p;
  p.bandwidth = 30.0;
  p.disturbance_bandwidth = 2.0;
  p.sample_period = 4e-3;  // 250 Hz, where the measured current's noise counts most
  p.coulomb_torque = 2e-3;
  p.current_correction_bandwidth = correction_bandwidth;
  return p;
}

// With the drive's voltage the current is the motor's model, which the measured current only
// corrects through ω_c: its white noise (5 mA, 0.2 rad/s² a sample) no longer drives ω̂, and its
// offset ends up in b̂. A NaN voltage (bridge off) is the measured current's path, bit for bit.
TEST(CurrentObserver, TheVoltageModelsCurrentPassesLittleOfTheMeasuredCurrentsNoise) {
  CurrentObserver<double> measured, modeled;
  ASSERT_EQ(measured.configure(voltage_observer(0.0)), Status::Ok);
  ASSERT_EQ(modeled.configure(voltage_observer(0.5)), Status::Ok);
  VoltageDrivenShaft shaft;
  std::mt19937_64 rng(11);
  std::normal_distribution<double> noise(0.0, 5e-3);
  double sum_measured = 0, sum_modeled = 0;
  int n = 0;
  for (int k = 0; k <= 2500; ++k) {  // 10 s
    const double t = k * 4e-3, i = shaft.current() + noise(rng);
    measured.update(t, shaft.theta, i, shaft.v);  // ω_c = 0: the voltage is not used
    modeled.update(t, shaft.theta, i, shaft.v);
    if (k >= 500) {
      sum_measured += std::pow(measured.estimate().speed - shaft.omega, 2);
      sum_modeled += std::pow(modeled.estimate().speed - shaft.omega, 2);
      ++n;
    }
    shaft.advance(4e-3);
  }
  const double rms_measured = std::sqrt(sum_measured / n), rms_modeled = std::sqrt(sum_modeled / n);
  EXPECT_LT(rms_modeled, 0.25 * rms_measured) << rms_measured << " " << rms_modeled;
  EXPECT_EQ(measured.current_bias(), 0.0);
  // An offset of the measurement ends up in b̂ (time constant 1/ω_c = 2 s; after 10 s e^{−5}
  // of it is left, and b̂'s own noise is 5 mA·√(g/2) = 0.16 mA).
  CurrentObserver<double> offset_seen;
  ASSERT_EQ(offset_seen.configure(voltage_observer(0.5)), Status::Ok);
  VoltageDrivenShaft offset_shaft;
  const double offset = 2e-3;
  for (int k = 0; k <= 2500; ++k) {
    offset_seen.update(k * 4e-3, offset_shaft.theta, offset_shaft.current() + offset + noise(rng),
                       offset_shaft.v);
    offset_shaft.advance(4e-3);
  }
  EXPECT_NEAR(offset_seen.current_bias(), offset, 5e-4);
  EXPECT_NEAR(offset_seen.current(), offset_shaft.current() + offset, 6e-4);

  // NaN: no voltage known, the measured current as it is (same as the three-argument update).
  CurrentObserver<double> none, plain;
  ASSERT_EQ(none.configure(voltage_observer(0.5)), Status::Ok);
  ASSERT_EQ(plain.configure(voltage_observer(0.0)), Status::Ok);
  VoltageDrivenShaft again;
  for (int k = 0; k <= 500; ++k) {
    const double i = again.current() + noise(rng);
    none.update(k * 4e-3, again.theta, i, std::numeric_limits<double>::quiet_NaN());
    plain.update(k * 4e-3, again.theta, i);
    ASSERT_EQ(none.estimate().speed, plain.estimate().speed) << k;
    again.advance(4e-3);
  }
  EXPECT_EQ(none.update(2.1, again.theta, 0.1, std::numeric_limits<double>::infinity()),
            Status::Fault);
  EXPECT_TRUE(none.faulted());

  CurrentObserverParams<double> bad = voltage_observer(-1.0);
  EXPECT_EQ(none.configure(bad), Status::InvalidCurrentCorrection);
  bad = voltage_observer(200.0);  // ω_c·Ts = 0.8 > 0.5
  EXPECT_EQ(none.configure(bad), Status::InvalidCurrentCorrection);
  bad = voltage_observer(0.5);
  bad.resistance = 0.0;
  EXPECT_EQ(none.configure(bad), Status::InvalidResistance);
  bad = voltage_observer(0.5);
  bad.back_emf = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(none.configure(bad), Status::InvalidBackEmf);
  bad = voltage_observer(0.0);
  bad.resistance = 0.0;  // unused without ω_c
  EXPECT_EQ(none.configure(bad), Status::Ok);
  EXPECT_STREQ(predstop::status_field(Status::InvalidCurrentCorrection),
               "current_correction_bandwidth");
}

// Two observers fed the same start at 1 kHz for 0.8 s: a constant current, and a shaft that
// accelerates at alpha [rad/s²] plus lead for its first lead_time [s] (it runs ahead of the
// model, as a presliding start does). visit(k, t, ω) follows both updates of sample k.
template <class Visit>
void start_that_runs_ahead(CurrentObserver<double>& a, CurrentObserver<double>& b, double current,
                           double alpha, double lead, double lead_time, Visit visit) {
  double th = 0, w = 0;
  for (int k = 0; k <= 800; ++k) {
    const double t = k * 1e-3;
    a.update(t, th, current);
    b.update(t, th, current);
    visit(k, t, w);
    const double acceleration = alpha + (t < lead_time ? lead : 0.0);
    th += w * 1e-3 + 0.5 * acceleration * 1e-6;
    w += acceleration * 1e-3;
  }
}

// From the breakaway until |ω̂| reaches ω_h, d̂ is held: a start that runs ahead of the model
// (the plant's presliding and dynamic friction) is taken up by the (θ, ω) pair alone, instead of
// being learned by the slow d̂, which then kept ω̂ biased for its ~0.5 s time constant.
TEST(CurrentObserver, TheDisturbanceIsHeldThroughTheBreakaway) {
  CurrentObserverParams<double> free_d = frictionless_observer(2.0);
  CurrentObserverParams<double> held = free_d;
  held.disturbance_hold_speed = 0.5;
  CurrentObserver<double> a, b;
  ASSERT_EQ(a.configure(free_d), Status::Ok);
  ASSERT_EQ(b.configure(held), Status::Ok);
  double worst_held_d = 0, worst_free_d = 0, late_a = 0, late_b = 0;
  // α_u = K_t i/J = 10 rad/s² at 0.25 A; the shaft runs 0.1 rad/s ahead in its first 20 ms
  start_that_runs_ahead(a, b, 0.25, 10.0, 5.0, 0.02, [&](int k, double, double w) {
    if (std::abs(b.estimate().speed) < 0.5) {
      worst_held_d = std::max(worst_held_d, std::abs(b.disturbance()));
      worst_free_d = std::max(worst_free_d, std::abs(a.disturbance()));
    }
    if (k == 600) {
      late_a = std::abs(a.estimate().speed - w);
      late_b = std::abs(b.estimate().speed - w);
    }
  });
  EXPECT_EQ(worst_held_d, 0.0);
  EXPECT_GT(worst_free_d, 0.02);  // rad/s²: the free d̂ learns the start
  EXPECT_LT(late_b, 0.8 * late_a) << late_a << " " << late_b;
  EXPECT_GT(late_a, 1e-3);  // the free d̂ still carries the start 0.6 s on
  CurrentObserverParams<double> bad = held;
  bad.disturbance_hold_speed = -1.0;
  EXPECT_EQ(a.configure(bad), Status::InvalidDisturbanceHold);
  EXPECT_STREQ(predstop::status_field(Status::InvalidDisturbanceHold), "disturbance_hold_speed");
}

// d̂ is also held for T_h from the breakaway: a fast ramp passes ω_h within a few samples, while
// the start's error in (θ̂, ω̂) decays only with the pair's pole; a d̂ freed at ω_h learned it.
TEST(CurrentObserver, TheDisturbanceIsHeldForTheHoldTimeFromTheBreakaway) {
  CurrentObserverParams<double> by_speed = frictionless_observer(2.0);
  by_speed.disturbance_hold_speed = 0.5;
  CurrentObserverParams<double> by_time = by_speed;
  by_time.disturbance_hold_time = 0.15;
  CurrentObserver<double> a, b;
  ASSERT_EQ(a.configure(by_speed), Status::Ok);
  ASSERT_EQ(b.configure(by_time), Status::Ok);
  double early_a = 0, early_b = 0, after_b = 0, late_a = 0, late_b = 0;
  // α_u = 40 rad/s² at 1 A (ω_h within ~15 ms); the shaft runs 0.3 rad/s ahead in 30 ms
  start_that_runs_ahead(a, b, 1.0, 40.0, 10.0, 0.03, [&](int k, double t, double w) {
    if (t < 0.149) {
      early_a = std::max(early_a, std::abs(a.disturbance()));
      early_b = std::max(early_b, std::abs(b.disturbance()));
    }
    if (k == 300) after_b = std::abs(b.disturbance());
    if (k == 600) {
      late_a = std::abs(a.estimate().speed - w);
      late_b = std::abs(b.estimate().speed - w);
    }
  });
  EXPECT_EQ(early_b, 0.0);  // held from the breakaway (the first sample) for 0.15 s
  EXPECT_GT(early_a, 0.05);  // rad/s²: freed at ω_h, d̂ learns the start
  EXPECT_GT(after_b, 0.0);  // and free again after T_h
  EXPECT_LT(late_b, 0.5 * late_a) << late_a << " " << late_b;
  CurrentObserverParams<double> bad = by_time;
  bad.disturbance_hold_time = -1.0;
  EXPECT_EQ(a.configure(bad), Status::InvalidDisturbanceHoldTime);
  bad.disturbance_hold_time = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(a.configure(bad), Status::InvalidDisturbanceHoldTime);
  EXPECT_STREQ(predstop::status_field(Status::InvalidDisturbanceHoldTime), "disturbance_hold_time");
}

// A narrowed pair widens back with the d gate: a load step the model misses is let go about as
// fast as with the wide pole, while the cruise keeps the narrow pole's lower noise.
TEST(CurrentObserver, ANarrowedPoleWidensBackWithTheGate) {
  const CurrentObserverParams<double> wide = frictionless_observer(2.0, 4.5);
  CurrentObserverParams<double> narrow = wide;
  narrow.cruise_bandwidth = 15.0;
  narrow.narrowing_time = 0.3;
  const std::array<LoadStepScore, 2> score = load_step_scores<2>({wide, narrow});
  EXPECT_LT(score[1].cruise_rms, 0.8 * score[0].cruise_rms);
  EXPECT_LT(score[1].worst_after, 1.5 * score[0].worst_after)
      << score[0].worst_after << " " << score[1].worst_after;
}

}  // namespace
