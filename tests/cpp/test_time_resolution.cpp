// Time that does not decay: every class that takes an instant, driven on a clock that has been
// running for t0 = 0, 10³ and 10⁶ s (11.6 days), in float and in double. A float clock's step is
// 62.5 ms at 10⁶ s; Time<float> (time.hpp) keeps whole seconds apart from the fraction, so the
// float build's answers at any t0 are those it gives at t0 = 0, and within 0.005° of double.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>

#include "predstop/predstop.hpp"

namespace {

using namespace predstop;

constexpr double kTs = 1e-3;                         // sample period [s]
constexpr double kLandingBound = 0.005 * M_PI / 180;  // 0.005° [rad]
const double kUptimes[] = {0.0, 1e3, 1e6};           // t0 [s]

template <class Scalar>
Time<Scalar> instant(double t0, int k) {  // the drive's clock at sample k, built in double
  return Time<Scalar>(t0 + k * kTs);
}

// --- Observers: a start at 20 rad/s², then a cruise at 4 rad/s, measured without noise.
double shaft_angle(double u) {  // [rad] at u s into the move
  const double a = 20.0, tr = 0.2;
  return u < tr ? 0.5 * a * u * u : 0.5 * a * tr * tr + a * tr * (u - tr);
}
double shaft_current(double u) { return u < 0.2 ? 0.55 : 0.05; }  // [A]

struct ObserverRun {
  double angle = 0, speed = 0;  // at the last sample [rad, rad/s]
  double time_error = 0;        // largest |estimate().time − the sample's instant| [s]
  int not_ok = 0;               // updates that did not return Ok
};

template <class Scalar, class Observer, class Update>
ObserverRun observe(Observer& o, double t0, Update update) {
  ObserverRun r;
  for (int k = 0; k < 600; ++k) {
    const double u = k * kTs;
    const Status s = update(o, instant<Scalar>(t0, k), Scalar(shaft_angle(u)),
                            Scalar(shaft_current(u)));
    r.not_ok += s != Status::Ok;
    const Estimate<Scalar> e = o.estimate();
    r.time_error = std::fmax(r.time_error, std::abs(seconds_of(e.time) - (t0 + u)));
    r.angle = double(e.angle);
    r.speed = double(e.speed);
  }
  return r;
}

template <class Scalar>
ObserverRun current_observer(double t0) {
  CurrentObserverParams<Scalar> p;
  p.bandwidth = Scalar(60);
  p.cruise_bandwidth = Scalar(20);  // narrows with the time since the shaft moved
  p.narrowing_time = Scalar(0.1);
  p.disturbance_bandwidth = Scalar(5);
  p.disturbance_hold_time = Scalar(0.03);  // held for a time since the breakaway
  p.torque_constant = Scalar(0.02);
  p.inertia = Scalar(5e-4);
  CurrentObserver<Scalar> o;
  EXPECT_EQ(o.configure(p), Status::Ok);
  return observe<Scalar>(o, t0, [](auto& obs, Time<Scalar> t, Scalar a, Scalar i) {
    return obs.update(t, a, i);
  });
}

template <class Scalar>
ObserverRun tracking_observer(double t0) {
  TrackingObserver<Scalar> o;
  EXPECT_EQ(o.configure(TrackingObserverParams<Scalar>{}), Status::Ok);
  return observe<Scalar>(o, t0, [](auto& obs, Time<Scalar> t, Scalar a, Scalar) {
    return obs.update(t, a);
  });
}

template <class Scalar>
ObserverRun kalman_observer(double t0) {
  KalmanObserver<Scalar> o;
  EXPECT_EQ(o.configure(KalmanObserverParams<Scalar>{}), Status::Ok);
  return observe<Scalar>(o, t0, [](auto& obs, Time<Scalar> t, Scalar a, Scalar) {
    return obs.update(t, a);
  });
}

template <class Run>
void expect_observer_keeps_time(const char* name, Run run_float, Run run_double) {
  const ObserverRun f0 = run_float(0.0);
  for (double t0 : kUptimes) {
    const ObserverRun f = run_float(t0);
    const ObserverRun d = run_double(t0);
    std::printf("%-17s t0 = %7.0e s: float − double: angle %.2e rad, speed %.2e rad/s\n", name,
                t0, f.angle - d.angle, f.speed - d.speed);
    EXPECT_EQ(f.not_ok, 0) << name << " t0 = " << t0;
    EXPECT_EQ(d.not_ok, 0) << name << " t0 = " << t0;
    EXPECT_LT(f.time_error, 1e-6) << name << " t0 = " << t0;  // the instant passes through
    EXPECT_NEAR(f.angle, d.angle, 1e-5) << name << " t0 = " << t0;
    EXPECT_NEAR(f.speed, d.speed, 2e-3) << name << " t0 = " << t0;
    EXPECT_NEAR(f.speed, f0.speed, 2e-3) << name << " t0 = " << t0;  // as on a young clock
  }
}

TEST(TimeResolution, ObserversAtAnyUptime) {
  expect_observer_keeps_time("CurrentObserver", current_observer<float>,
                             current_observer<double>);
  expect_observer_keeps_time("TrackingObserver", tracking_observer<float>,
                             tracking_observer<double>);
  expect_observer_keeps_time("KalmanObserver", kalman_observer<float>, kalman_observer<double>);
}

// --- PredictiveStop at 3 rad/s, its command instant averaged (fire_time_filter): the landing
// difference is ω·Δt_fire.
template <class Scalar>
double predictive_fire_offset(double t0) {  // fire instant − t0 [s]
  PredictiveStopParams<Scalar> p;
  p.target = Scalar(1.2);
  p.fire_time_filter = Scalar(0.03);
  p.brake_lag = Scalar(5e-3);
  PredictiveStop<Scalar> stop;
  EXPECT_EQ(stop.configure(p), Status::Ok);
  const double w = 3.0;
  for (int k = 0; k < 1000; ++k) {
    const Estimate<Scalar> est{instant<Scalar>(t0, k), Scalar(w * k * kTs), Scalar(w), Scalar(0)};
    const Command<Scalar> c = stop.step(est);
    EXPECT_EQ(c.status, Status::Ok);
    if (c.kind == CommandKind::Brake) return seconds_of(c.fire_time) - t0;
  }
  return NAN;
}

TEST(TimeResolution, PredictiveStopLandsAtAnyUptime) {
  const double f0 = predictive_fire_offset<float>(0.0);
  ASSERT_TRUE(std::isfinite(f0));
  for (double t0 : kUptimes) {
    const double f = predictive_fire_offset<float>(t0);
    const double d = predictive_fire_offset<double>(t0);
    const double landing = 3.0 * (f - d);  // [rad]
    std::printf("PredictiveStop    t0 = %7.0e s: float − double landing %.2e°\n", t0,
                landing * 180 / M_PI);
    EXPECT_LT(std::abs(landing), kLandingBound) << "t0 = " << t0;
    EXPECT_LT(3.0 * std::abs(f - f0), kLandingBound) << "t0 = " << t0;
  }
}

// --- DriveAwareStop in closed loop with its own drive model as the plant (its landing is exact
// in double at t0 = 0), the command instant averaged, the average delayed: the miss of the rest
// angle.
template <class Scalar>
double drive_aware_miss(double t0) {
  DriveAwareStopParams<Scalar> p;
  p.stop.target = Scalar(2.0);
  p.stop.coulomb_torque = Scalar(2e-3);
  p.stop.viscous_coefficient = Scalar(1e-5);
  p.stop.brake_lag = Scalar(5e-3);
  p.stop.fire_time_filter = Scalar(0.06);
  p.average_delay = Scalar(0.05);
  p.drive.cruise_speed = Scalar(5);
  DriveAwareStop<Scalar> stop;
  EXPECT_EQ(stop.configure(p), Status::Ok);
  DriveModel<Scalar> truth;
  EXPECT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
  DriveState<Scalar> s{};
  const Scalar ts = Scalar(kTs);
  for (int k = 0; k < 5000; ++k) {
    const Time<Scalar> t = instant<Scalar>(t0, k);
    const Estimate<Scalar> est{t, s.angle, s.speed, truth.acceleration(s)};
    const Command<Scalar> c = stop.step(est, {s.reference, s.integral, s.current, Scalar(0)});
    EXPECT_EQ(c.status, Status::Ok);
    const Scalar v = truth.drive_update(s);
    if (c.kind == CommandKind::Brake) {
      // The drive runs on through the dead time from the fire instant, then the brake model.
      const Scalar actuation = elapsed<Scalar>(c.fire_time, t) + p.stop.dead_time;  // after t
      Scalar now = Scalar(0);
      Scalar volts = v;
      while (now + ts <= actuation) {
        truth.propagate_sample(s, volts);
        now += ts;
        volts = truth.drive_update(s);
      }
      const DriveState<Scalar> a = truth.state_after(s, volts, actuation - now);
      return double(stop.rest_angle(a)) - double(p.stop.target);
    }
    truth.propagate_sample(s, v);
  }
  return NAN;
}

TEST(TimeResolution, DriveAwareStopLandsAtAnyUptime) {
  const double f0 = drive_aware_miss<float>(0.0);
  ASSERT_TRUE(std::isfinite(f0));
  for (double t0 : kUptimes) {
    const double f = drive_aware_miss<float>(t0);
    const double d = drive_aware_miss<double>(t0);
    std::printf("DriveAwareStop    t0 = %7.0e s: float − double landing %.2e°\n", t0,
                (f - d) * 180 / M_PI);
    EXPECT_LT(std::abs(f - d), kLandingBound) << "t0 = " << t0;
    EXPECT_LT(std::abs(f - f0), kLandingBound) << "t0 = " << t0;
  }
}

// --- BrakeMonitor: a healthy brake (40 rad/s² after 20 ms dead time and a 5 ms lag) armed
// between samples; the fitted deceleration and no fault.
template <class Scalar>
BrakeCheck<Scalar> monitor_healthy(double t0) {
  const double command = 0.1003, dead = 0.02, lag = 0.005, decel = 40.0, w0 = 2.5;
  BrakeMonitorParams<Scalar> p;
  p.expected_deceleration = Scalar(decel);
  p.dead_time = Scalar(dead);
  p.brake_lag = Scalar(lag);
  p.fraction = Scalar(0.68);
  p.window = Scalar(0.0185);
  p.history = Scalar(0.04);
  p.rest_speed = Scalar(1e-3);
  BrakeMonitor<Scalar> m;
  EXPECT_EQ(m.configure(p), Status::Ok);
  BrakeCheck<Scalar> last;
  bool armed = false;
  for (int k = 0; k <= 200; ++k) {
    const double u = k * kTs - command;  // since the command [s]
    if (!armed && u >= 0) {
      m.arm(Time<Scalar>(t0 + command));
      armed = true;
    }
    double angle = w0 * (u < dead ? u : dead), speed = w0;
    if (u > dead) {  // ω̇ = −a(1 − e^{−s/τ_b})
      const double s = u - dead;
      angle += w0 * s - decel * (0.5 * s * s - lag * s + lag * lag * (1 - std::exp(-s / lag)));
      speed = w0 - decel * (s - lag * (1 - std::exp(-s / lag)));
    }
    if (speed <= 0) break;
    last = m.update(Estimate<Scalar>{instant<Scalar>(t0, k), Scalar(1.0 + angle), Scalar(speed),
                                     Scalar(0)});
    EXPECT_EQ(last.status, Status::Ok) << "t0 = " << t0 << " k = " << k;
    if (last.status != Status::Ok) break;
  }
  return last;
}

TEST(TimeResolution, BrakeMonitorAtAnyUptime) {
  for (double t0 : kUptimes) {
    const BrakeCheck<float> f = monitor_healthy<float>(t0);
    const BrakeCheck<double> d = monitor_healthy<double>(t0);
    std::printf("BrakeMonitor      t0 = %7.0e s: deceleration float %.4f double %.4f rad/s²\n",
                t0, double(f.measured_deceleration), d.measured_deceleration);
    EXPECT_EQ(f.status, Status::Ok) << "t0 = " << t0;
    EXPECT_NE(f.phase, BrakeMonitorPhase::Fault) << "t0 = " << t0;
    EXPECT_NEAR(f.measured_deceleration, d.measured_deceleration, 0.05) << "t0 = " << t0;
    EXPECT_NEAR(d.measured_deceleration, 40.0, 0.05) << "t0 = " << t0;
  }
}

// --- BrakingLearner: the braking samples of one stop are kept as times since its command.
template <class Scalar>
double learner_first_time(double t0, Scalar& last) {
  BrakingLearner<Scalar, 64> learner;
  EXPECT_EQ(learner.configure(BrakingLearnerParams<Scalar>{}), Status::Ok);
  const double command = 0.5003;
  EXPECT_EQ(learner.begin_stop(Time<Scalar>(t0 + command), Scalar(1), Scalar(2.5)), Status::Ok);
  for (int k = 501; k < 560; ++k)
    EXPECT_EQ(learner.add_sample(instant<Scalar>(t0, k), Scalar(1)), Status::Ok);
  last = learner.sample_time(58);
  return double(learner.sample_time(0));
}

TEST(TimeResolution, BrakingLearnerRecordsTimesSinceTheCommand) {
  for (double t0 : kUptimes) {
    float last_f = 0;
    double last_d = 0;
    const double f = learner_first_time<float>(t0, last_f);
    const double d = learner_first_time<double>(t0, last_d);
    EXPECT_NEAR(d, 0.0007, 1e-9) << "t0 = " << t0;
    EXPECT_NEAR(f, d, 1e-6) << "t0 = " << t0;
    EXPECT_NEAR(double(last_f), last_d, 1e-6) << "t0 = " << t0;
  }
}

// --- SplitTime itself: exact seconds, a fraction in [0, 1), ticks, order, non-finite.
TEST(TimeResolution, SplitTimeKeepsTheSamplePeriodAtAnyUptime) {
  using T = SplitTime<float>;
  for (double t0 : {0.0, 1e3, 1e6, 1e8, -12.25}) {
    const T a(t0 + 0.0125), b(t0 + 0.0135);
    EXPECT_NEAR(double(b.since(a)), 1e-3, 1e-7) << t0;
    EXPECT_NEAR(double(elapsed<float>(b, a)), 1e-3, 1e-7) << t0;
    EXPECT_LT(a, b);
    EXPECT_GE(a.fraction(), 0.0f);
    EXPECT_LT(a.fraction(), 1.0f);
    const T c = after<float>(a, 0.9995f);  // carries into the next second
    EXPECT_NEAR(c.seconds(), t0 + 0.0125 + 0.9995, 1e-6) << t0;
    EXPECT_NEAR(double(after<float>(c, -0.9995f).since(a)), 0.0, 1e-7) << t0;
  }
  const T ticks = T::from_ticks(1000000000123LL, 1000000);  // a 1 MHz counter after 11.6 days
  EXPECT_EQ(ticks.whole(), 1000000);
  EXPECT_NEAR(double(ticks.fraction()), 0.000123, 1e-9);
  EXPECT_EQ(T::from_ticks(-1, 1000).whole(), -1);  // ⌊−1 ms⌋
  EXPECT_FALSE(is_finite(T(NAN)));
  EXPECT_FALSE(is_finite(T(1e300)));
  EXPECT_FALSE(is_finite(T::from_ticks(5, 0)));
  EXPECT_FALSE(is_finite(after<float>(T(1.0), INFINITY)));
  const T far = after<float>(T(1.0), 1e30f);  // a prediction later than any clock: saturated
  EXPECT_TRUE(is_finite(far));
  EXPECT_GT(far, T(1e9));
  EXPECT_LT(after<float>(T(1.0), -1e30f), T(-1e9));
  EXPECT_LT(T(1e6), T(INFINITY));
  EXPECT_FALSE(T(NAN) < T(1.0));
  EXPECT_FALSE(T(1.0) < T(NAN));
}

}  // namespace
