#pragma once
// One case of core fuzzing: a byte string chooses a component of the real-time core (every class
// and free function, float or double), its parameters and a sequence of inputs, mostly a
// plausible motion with hostile values mixed in (0, ±tiny, ±huge, ±max, subnormal, Inf, NaN, raw
// bit patterns). The invariants checked on every output:
//   - no undefined behaviour (the sanitized builds check that);
//   - after a configure() that returned Ok, no output is NaN or Inf;
//   - a non-finite input latches a fault and commands the brake (controllers) or reports
//     Status::Fault (observers) or a NonFinite flag (decoder); a fault stays latched;
//   - a filter never freezes silently: at most max_consecutive_outliers skipped samples of one
//     kind in a row;
//   - estimators (identification, adaptation): estimates and uncertainties finite and inside
//     their plausibility band, a non-finite input rejected with no change, no lock-out;
//   - free functions: no NaN on their domain; event times solve their equation.
// The drive-aware components are in drive_harness.hpp, the estimators in estimator_harness.hpp.
// Shared by the libFuzzer target (fuzz_core.cpp) and the seeded random driver (random_core.cpp).
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <cstdio>
#include <cstring>
#include <limits>

#include "predstop/predstop.hpp"

namespace predstop::fuzz {

//! Reads typed values from the case bytes; zeros once the bytes run out.
class Reader {
 public:
  Reader(const std::uint8_t* data, std::size_t size) : data_(data), size_(size) {}

  std::uint8_t byte() { return pos_ < size_ ? data_[pos_++] : 0; }
  std::uint32_t u16() { return std::uint32_t(byte()) | (std::uint32_t(byte()) << 8); }
  bool chance(unsigned in256) { return byte() < in256; }

  //! A scalar: special values, realistic magnitudes, any magnitude, or raw bits.
  template <class S>
  S scalar() {
    const std::uint8_t kind = byte();
    const double u = double(u16()) / 65535.0;
    const double sign = (kind & 1) ? -1.0 : 1.0;
    if (kind < 40) return special<S>(kind / 2);
    if (kind < 150) return S(sign * std::pow(10.0, -3.0 + 6.0 * u));  // 1e-3 .. 1e3
    if (kind < 230) {  // any normal or subnormal magnitude of S
      const double lo = std::log10(double(std::numeric_limits<S>::denorm_min()));
      const double hi = std::log10(double(std::numeric_limits<S>::max()));
      const double v = sign * std::pow(10.0, lo + (hi - lo) * u);
      return std::isfinite(S(v)) ? S(v) : std::numeric_limits<S>::max();
    }
    S v;
    unsigned char raw[sizeof(S)];
    for (auto& b : raw) b = byte();
    std::memcpy(&v, raw, sizeof(S));
    return v;
  }

  //! A value near `typical` most of the time (so configurations are often valid), else scalar().
  template <class S>
  S around(double typical) {
    const std::uint8_t k = byte();
    if (k < 140) return S(typical);
    if (k < 200) return S(typical * std::pow(10.0, (double(u16()) / 65535.0 - 0.5) * 4.0));
    return scalar<S>();
  }

 private:
  template <class S>
  static S special(int i) {
    using L = std::numeric_limits<S>;
    const S table[20] = {S(0),          -S(0),          S(1),          S(-1),
                         L::min(),      L::denorm_min(), -L::denorm_min(), L::max(),
                         -L::max(),     L::infinity(),  -L::infinity(), L::quiet_NaN(),
                         L::epsilon(),  S(1e-30),       S(1e30),       S(0.5),
                         L::max() / 4,  std::sqrt(L::max()), S(1e-7),   -L::min()};
    return table[i % 20];
  }

  const std::uint8_t* data_;
  std::size_t size_;
  std::size_t pos_{0};
};

//! Where a violated invariant is reported: counts and prints the first few.
struct Report {
  struct Kind {
    const char* component;
    const char* scalar;
    const char* what;
    long count;
    long first_case;
  };
  long violations{0};
  long checks{0};
  long case_index{0};
  const char* component{""};
  const char* scalar{""};
  Kind kinds[64]{};
  int kind_count{0};

  void check(bool ok, const char* what, int step = -1) {
    ++checks;
    if (ok) return;
    if (violations < 5)
      std::fprintf(stderr, "VIOLATION case %ld %s<%s> step %d: %s\n", case_index, component,
                   scalar, step, what);
    ++violations;
    for (int i = 0; i < kind_count; ++i) {
      if (kinds[i].what == what && kinds[i].component == component && kinds[i].scalar == scalar) {
        ++kinds[i].count;
        return;
      }
    }
    if (kind_count < 64) kinds[kind_count++] = Kind{component, scalar, what, 1, case_index};
  }

  void print_kinds() const {
    for (int i = 0; i < kind_count; ++i)
      std::fprintf(stderr, "  %6ld x %s<%s>: %s (first in case %ld)\n", kinds[i].count,
                   kinds[i].component, kinds[i].scalar, kinds[i].what, kinds[i].first_case);
  }
};

template <class S>
bool finite(S x) {
  return std::isfinite(x);
}

template <class S>
bool finite(const SplitTime<S>& t) {  // an instant of the float build (time.hpp)
  return is_finite(t);
}

template <class S>
bool finite_command(const Command<S>& c) {
  return finite(c.fire_time) && finite(c.speed_reference) && finite(c.torque_reference) &&
         finite(c.predicted_stop_angle) && finite(c.predicted_overshoot);
}

template <class S>
bool finite_estimate(const Estimate<S>& e) {
  return finite(e.time) && finite(e.angle) && finite(e.speed) && finite(e.acceleration);
}

//! A sequence of estimates: a plausible motion (constant acceleration from a start speed), each
//! sample possibly replaced field by field with a hostile value or a time glitch.
template <class S>
struct Motion {
  double t0, ts, angle0, speed0, acceleration;
  explicit Motion(Reader& r)
      : t0(double(r.around<S>(0.0))), ts(double(r.around<S>(1e-3))),
        angle0(double(r.around<S>(0.0))), speed0(double(r.around<S>(2.5))),
        acceleration(double(r.around<S>(0.0))) {
    if (r.chance(128)) speed0 = -speed0;
    if (r.chance(128)) acceleration = -acceleration;
  }

  //! The plausible sample k (no hostile value).
  Estimate<S> clean(int k) const {
    const double t = double(k) * ts;
    return Estimate<S>{S(t0 + t), S(angle0 + speed0 * t + 0.5 * acceleration * t * t),
                       S(speed0 + acceleration * t), S(acceleration)};
  }

  Estimate<S> sample(Reader& r, int k) const {
    Estimate<S> e = clean(k);
    const std::uint8_t m = r.byte();
    if (m < 200) return e;
    switch (m % 6) {
      case 0: e.time = r.scalar<S>(); break;
      case 1: e.angle = r.scalar<S>(); break;
      case 2: e.speed = r.scalar<S>(); break;
      case 3: e.acceleration = r.scalar<S>(); break;
      case 4: e.time = S(double(e.time) - double(r.around<S>(1e-3))); break;  // backwards
      default:
        e = Estimate<S>{r.scalar<S>(), r.scalar<S>(), r.scalar<S>(), r.scalar<S>()};
        break;
    }
    return e;
  }
};

inline int steps(Reader& r) { return 1 + int(r.byte()) + (r.chance(32) ? int(r.byte()) * 8 : 0); }

//! Checks shared by the brake-based controllers (predictive, reactive, ramp) and the PID.
//! max_steps bounds the samples of a case for a controller whose step costs more.
template <class S, class Controller>
void check_controller(Report& rep, Reader& r, Controller& c, bool configured,
                      bool (*faulted)(const Controller&), int max_steps = 1 << 30) {
  Motion<S> motion(r);
  const int drawn = steps(r);
  const int n = drawn < max_steps ? drawn : max_steps;
  bool latched = false;
  for (int k = 0; k < n; ++k) {
    const Estimate<S> e = motion.sample(r, k);
    const Command<S> out = c.step(e);
    rep.check(finite_command(out), "non-finite command", k);
    rep.check(out.status == Status::Ok || out.status == Status::Fault, "status neither Ok nor Fault",
              k);
    const bool bad_input = !finite_estimate(e) || !configured;
    if (bad_input || latched) {
      rep.check(out.kind == CommandKind::Brake && out.status == Status::Fault,
                "non-finite input, unconfigured or latched fault without a brake + Fault", k);
    }
    if (out.status == Status::Fault) {
      rep.check(out.kind == CommandKind::Brake, "Fault without a brake command", k);
      rep.check(faulted(c), "Fault output but the controller is not faulted", k);
      latched = true;
    }
  }
}

template <class S>
void run_predictive(Report& rep, Reader& r) {
  PredictiveStopParams<S> p;
  p.target = r.around<S>(1.5);
  p.inertia = r.around<S>(5e-4);
  p.brake_torque = r.around<S>(0.02);
  p.coulomb_torque = r.around<S>(0.0);
  p.viscous_coefficient = r.around<S>(0.0);
  p.load_torque = r.around<S>(0.0);
  p.dead_time = r.around<S>(0.02);
  p.brake_lag = r.around<S>(0.0);
  p.sample_period = r.around<S>(1e-3);
  p.rest_speed = r.around<S>(1e-3);
  p.use_acceleration = r.chance(200);
  p.fire_time_filter = r.around<S>(0.0);
  p.rest_compliance = r.around<S>(3.5e-3);
  PredictiveStop<S> c;
  const Status s = c.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  if (r.chance(20)) c.set_target(r.scalar<S>());
  check_controller<S>(rep, r, c, s == Status::Ok,
                      +[](const PredictiveStop<S>& x) { return x.phase() == StopPhase::Fault; });
}

template <class S>
void run_reactive(Report& rep, Reader& r) {
  ReactiveStopParams<S> p;
  p.target = r.around<S>(1.5);
  p.rest_speed = r.around<S>(1e-3);
  ReactiveStop<S> c;
  const Status s = c.configure(p);
  check_controller<S>(rep, r, c, s == Status::Ok,
                      +[](const ReactiveStop<S>& x) { return x.phase() == StopPhase::Fault; });
}

template <class S>
void run_ramp(Report& rep, Reader& r) {
  RampStopParams<S> p;
  p.target = r.around<S>(1.5);
  p.deceleration = r.around<S>(40);
  p.inertia = r.around<S>(5e-4);
  p.sample_period = r.around<S>(1e-3);
  p.final_band = r.around<S>(0.01);
  p.hold_band = r.around<S>(0.002);
  p.rest_speed = r.around<S>(0.02);
  RampStop<S> c;
  const Status s = c.configure(p);
  check_controller<S>(rep, r, c, s == Status::Ok,
                      +[](const RampStop<S>& x) { return x.phase() == StopPhase::Fault; });
}

//! The blend landing: never a non-finite or over-limit torque; Brake + Fault, and no torque, on a
//! non-finite sample or disturbance, unconfigured, or once faulted; Hold stays Hold.
template <class S>
void run_blend(Report& rep, Reader& r) {
  BlendLandingParams<S> p;
  p.target = r.around<S>(0.07);
  p.inertia = r.around<S>(5e-4);
  p.brake_torque = r.around<S>(0.02);
  p.coulomb_torque = r.around<S>(2e-3);
  p.brake_lag = r.around<S>(5e-3);
  p.torque_limit = r.around<S>(0.1);
  p.final_band = r.around<S>(1e-3);
  p.taper_speed = r.around<S>(0.2);
  p.rest_speed = r.around<S>(0.02);
  p.filter_time = r.around<S>(6e-3);
  BlendLanding<S> c;
  const Status s = c.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  const bool configured = s == Status::Ok;
  if (r.chance(20)) c.set_target(r.scalar<S>());
  const S start = r.chance(20) ? r.scalar<S>() : S(0);
  const S direction = r.chance(20) ? r.scalar<S>() : (r.chance(128) ? S(-1) : S(1));
  c.start(start, direction);
  const bool started = c.landing();
  rep.check(!started || configured, "landing without a configuration");
  Motion<S> motion(r);
  const int n = steps(r);
  bool held = false;
  for (int k = 0; k < n; ++k) {
    const Estimate<S> e = motion.sample(r, k);
    const S disturbance = r.chance(16) ? r.scalar<S>() : r.around<S>(0.0);
    const bool was_faulted = c.faulted();
    const Command<S> out = c.step(e, disturbance);
    rep.check(finite_command(out), "non-finite command", k);
    rep.check(std::abs(double(out.torque_reference)) <= double(c.params().torque_limit) * (1 + 1e-6),
              "torque beyond the limit", k);
    const bool bad = !is_finite(e.time) || !is_finite(e.angle) || !is_finite(e.speed) ||
                     !is_finite(disturbance);
    if (was_faulted || (started && !held && bad)) {
      rep.check(out.kind == CommandKind::Brake && out.status == Status::Fault &&
                    out.torque_reference == S(0) && c.faulted(),
                "bad sample or latched fault without Brake + Fault and zero torque", k);
    }
    if (held) rep.check(out.kind == CommandKind::Hold || c.faulted(), "Hold did not stay", k);
    if (out.kind == CommandKind::Hold) held = true;
    if (out.kind != CommandKind::TorqueReference)
      rep.check(out.torque_reference == S(0), "torque without TorqueReference", k);
  }
}

template <class S>
void run_pid(Report& rep, Reader& r) {
  PidParams<S> p;
  p.target = r.around<S>(1.5);
  p.kp = r.around<S>(20);
  p.ki = r.around<S>(0);
  p.kd = r.around<S>(0.5);
  p.derivative_filter_time = r.around<S>(2e-3);
  p.output_limit = r.around<S>(2.5);
  p.sample_period = r.around<S>(1e-3);
  Pid<S> c;
  const Status s = c.configure(p);
  if (r.chance(20)) c.set_target(r.scalar<S>());
  check_controller<S>(rep, r, c, s == Status::Ok, +[](const Pid<S>& x) { return x.faulted(); });
  rep.check(finite(c.integral()) && finite(c.filtered_rate()), "PID state not finite");
}

//! Observers: finite estimate always, Fault on non-finite input (latched), no silent freeze.
template <class S, class Observer>
void check_observer(Report& rep, Reader& r, Observer& o, bool configured, int max_skipped) {
  Motion<S> motion(r);
  const int n = steps(r);
  bool latched = false;
  int stale_run = 0;
  int outlier_run = 0;
  if (r.chance(40)) o.reset(r.scalar<S>());
  for (int k = 0; k < n; ++k) {
    const Estimate<S> e = motion.sample(r, k);
    const Status s = o.update(e.time, e.angle);
    rep.check(finite_estimate(o.estimate()), "non-finite estimate", k);
    rep.check(s == Status::Ok || s == Status::OutlierRejected || s == Status::NonIncreasingTime ||
                  s == Status::Fault,
              "unexpected update status", k);
    if (!configured || !finite(e.time) || !finite(e.angle) || latched)
      rep.check(s == Status::Fault && o.faulted(), "bad input or latched without Fault", k);
    if (s == Status::Fault) {
      rep.check(o.faulted(), "Fault returned but not latched", k);
      latched = true;
    }
    stale_run = (s == Status::NonIncreasingTime) ? stale_run + 1 : 0;
    if (s == Status::OutlierRejected) ++outlier_run;
    else if (s != Status::NonIncreasingTime) outlier_run = 0;
    rep.check(stale_run <= max_skipped, "frozen: too many NonIncreasingTime in a row", k);
    rep.check(outlier_run <= max_skipped, "frozen: too many OutlierRejected in a row", k);
  }
}

template <class S>
void run_tracking(Report& rep, Reader& r) {
  TrackingObserverParams<S> p;
  p.bandwidth = r.around<S>(50);
  p.sample_period = r.around<S>(1e-3);
  p.latency = r.around<S>(0);
  p.acceleration_filter_time = r.around<S>(0.08);
  p.outlier_gate = r.around<S>(0);
  p.max_consecutive_outliers = 1 + int(r.byte() % 8);
  TrackingObserver<S> o;
  const Status s = o.configure(p);
  check_observer<S>(rep, r, o, s == Status::Ok, p.max_consecutive_outliers);
}

template <class S>
void run_kalman(Report& rep, Reader& r) {
  KalmanObserverParams<S> p;
  p.process_noise = r.around<S>(10);
  p.measurement_noise = r.around<S>(7.6e-7);
  p.latency = r.around<S>(0);
  p.outlier_gate = r.around<S>(0);
  p.max_consecutive_outliers = 1 + int(r.byte() % 8);
  p.initial_speed_std = r.around<S>(100);
  p.initial_acceleration_std = r.around<S>(1e4);
  KalmanObserver<S> o;
  const Status s = o.configure(p);
  check_observer<S>(rep, r, o, s == Status::Ok, p.max_consecutive_outliers);
  const auto& P = o.covariance();
  rep.check(P.allFinite(), "covariance not finite");
  for (int i = 0; i < 3; ++i) rep.check(P(i, i) >= S(0), "negative covariance diagonal");
}

template <class S>
MagnetCalibration<S> draw_calibration(Reader& r) {
  MagnetCalibration<S> c;
  c.offset_x = r.around<S>(0);
  c.offset_y = r.around<S>(0);
  c.amplitude = r.around<S>(1);
  c.gain_ratio = r.around<S>(1);
  c.phase = r.around<S>(0);
  c.angle_offset = r.around<S>(0);
  if (r.chance(80)) {
    for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
      c.harmonic_cos[k] = r.around<S>(0);
      c.harmonic_sin[k] = r.around<S>(0);
    }
  }
  return c;
}

template <class S>
void run_decoder(Report& rep, Reader& r) {
  MagnetDecoderParams<S> p;
  p.calibration = draw_calibration<S>(r);
  p.mode = r.chance(60) ? DecoderMode::SingleChannel : DecoderMode::TwoChannel;
  p.field_low = r.around<S>(0.5);
  p.field_high = r.around<S>(2);
  p.single_channel_phase = r.around<S>(0);
  p.single_channel_range = r.around<S>(1.3);
  MagnetDecoder<S> d;
  const Status s = d.configure(p);
  const double amp = double(p.calibration.amplitude);
  const double turn = double(r.around<S>(0.05));  // angle step per sample [rad]
  const int n = steps(r);
  for (int k = 0; k < n; ++k) {
    const double th = turn * k;
    S bx = S(double(p.calibration.offset_x) + amp * std::cos(th));
    S by = S(double(p.calibration.offset_y) + amp * std::sin(th));
    if (r.chance(56)) bx = r.scalar<S>();
    if (r.chance(56)) by = r.scalar<S>();
    const MagnetReading<S> m = d.decode(bx, by);
    if (s != Status::Ok) {
      rep.check(m.has(DecoderFlag::NotConfigured), "unconfigured decode without its flag", k);
      continue;
    }
    rep.check(finite(m.angle), "non-finite angle", k);
    rep.check(finite(m.field), "non-finite field", k);
    const bool single = p.mode == DecoderMode::SingleChannel;
    if (!finite(bx) || (!single && !finite(by)))
      rep.check(m.has(DecoderFlag::NonFinite) && !m.ok(), "non-finite field sample not flagged",
                k);
  }
}

template <class S>
void run_calibration(Report& rep, Reader& r) {
  constexpr int kMax = 160;
  S bx[kMax];
  S by[kMax];
  S angle[kMax];
  S time[kMax];
  const int n = int(r.byte()) % kMax + 1;
  const MagnetCalibration<S> truth = draw_calibration<S>(r);
  const double turns = double(r.around<S>(1.0));
  for (int i = 0; i < n; ++i) {
    const double th = 2 * 3.141592653589793 * turns * i / n;
    angle[i] = S(th);
    time[i] = S(i * 1e-3);
    bx[i] = S(double(truth.offset_x) + double(truth.amplitude) * std::cos(th));
    by[i] = S(double(truth.offset_y) +
              double(truth.gain_ratio) * double(truth.amplitude) * std::sin(th + double(truth.phase)));
    if (r.chance(8)) bx[i] = r.scalar<S>();
    if (r.chance(8)) by[i] = r.scalar<S>();
  }
  CalibrationSamples<S> samples;
  samples.bx = bx;
  samples.by = by;
  samples.angle = r.chance(128) ? angle : nullptr;
  samples.time = r.chance(128) ? time : nullptr;
  samples.count = std::size_t(n);
  const CalibrationFit<S> fit = calibrate(samples);
  if (fit.status == Status::Ok) {
    rep.check(validate(fit.calibration) == Status::Ok, "calibrate Ok but invalid calibration");
    rep.check(finite(fit.residual_rms) && finite(fit.residual_peak), "non-finite residual");
  } else {
    rep.check(std::strcmp(status_message(fit.status), "unknown status") != 0,
              "calibration status unknown");
  }
}

template <class S>
void run_brake_monitor(Report& rep, Reader& r) {
  BrakeMonitorParams<S> p;
  p.expected_deceleration = r.around<S>(40);
  p.dead_time = r.around<S>(0.02);
  p.brake_lag = r.around<S>(0.005);
  p.coast_deceleration = r.chance(128) ? r.around<S>(4) : S(0);
  p.fraction = r.around<S>(0.68);
  p.window = r.around<S>(0.0185);
  p.history = r.around<S>(0.04);
  p.angle_noise = r.chance(128) ? r.around<S>(1e-3) : S(0);
  p.rest_speed = r.around<S>(1e-3);
  p.motor_braking = r.chance(128);
  BrakeMonitor<S> m;
  const Status s = m.configure(p);
  Motion<S> motion(r);
  const int n = steps(r);
  const int arm_at = int(r.byte()) % (n + 1);
  bool latched = false;
  for (int k = 0; k < n; ++k) {
    const Estimate<S> e = motion.sample(r, k);
    if (k == arm_at) m.arm(r.chance(230) ? e.time : r.scalar<S>());
    const BrakeCheck<S> c = m.update(e);
    rep.check(finite(c.measured_deceleration) && finite(c.required_deceleration) &&
                  finite(c.deceleration_std) && finite(c.fitted_speed) &&
                  finite(c.fault_time) && finite(c.direction),
              "non-finite brake check", k);
    rep.check(c.status == Status::Ok || c.status == Status::BrakeFault ||
                  c.status == Status::NonFiniteMeasurement ||
                  c.status == Status::NonIncreasingTime || c.status == Status::NotConfigured,
              "unexpected monitor status", k);
    rep.check((c.status != Status::Ok) == (c.phase == BrakeMonitorPhase::Fault),
              "status and phase disagree", k);
    // Motor braking acts on a suspicion (a fault is one too) and only where configured.
    rep.check(!c.motor_braking || (p.motor_braking && (c.suspected || c.status == Status::BrakeFault)),
              "motor braking without a suspicion or a BrakeFault", k);
    rep.check(c.status != Status::BrakeFault || c.suspected, "a BrakeFault not suspected", k);
    if (latched) rep.check(c.status != Status::Ok, "monitor fault not latched", k);
    if (c.status != Status::Ok) latched = true;
    if (s != Status::Ok && k >= arm_at) rep.check(c.status != Status::Ok, "unconfigured Ok", k);
  }
}

//! |a − b| within rel·|b| + abs, in long double.
inline bool close(long double a, long double b, long double rel, long double abs) {
  return std::fabs(a - b) <= rel * std::fabs(b) + abs;
}

template <class S>
struct Wider {
  using type = long double;
};
template <>
struct Wider<float> {
  using type = double;
};

template <class S>
void run_free_functions(Report& rep, Reader& r) {
  using W = typename Wider<S>::type;
  using L = std::numeric_limits<S>;
  const S angle = r.scalar<S>();
  const S speed = r.scalar<S>();
  const S acc = r.scalar<S>();
  const S target = r.scalar<S>();
  const EventTime<S> ev = solve_event_time(angle, speed, acc, target);
  rep.check(ev.status == Status::Ok || ev.status == Status::NotReached ||
                ev.status == Status::AlreadyPassed || ev.status == Status::NonFiniteMeasurement,
            "event time: unexpected status");
  if (!finite(angle) || !finite(speed) || !finite(acc) || !finite(target))
    rep.check(ev.status == Status::NonFiniteMeasurement, "event time: non-finite input accepted");
  if (ev.status == Status::Ok) {
    rep.check(finite(ev.tau) && ev.tau >= S(0), "event time: Ok with a bad tau");
    const long double tau = ev.tau;
    const long double terms[4] = {(long double)target - angle, (long double)speed * tau,
                                  0.5L * acc * tau * tau, 0};
    const long double residual = terms[1] + terms[2] - terms[0];
    const long double scale = std::fabs(terms[0]) + std::fabs(terms[1]) + std::fabs(terms[2]);
    // Relative to the terms, plus the absolute resolution of tau near 0, and the resolution of
    // the subnormal range (there an input or intermediate has fewer significant digits).
    const long double tol = 64.0L * L::epsilon() * scale +
                            4.0L * (std::fabs((long double)speed) + std::fabs((long double)acc)) *
                                L::denorm_min() +
                            64.0L * L::min();
    rep.check(std::fabs(residual) <= tol, "event time: tau does not solve eq. 9");
  } else {
    rep.check(std::isinf(ev.tau) && ev.tau > 0, "event time: not Ok but tau is not +inf");
  }

  // Kinematics on their domain (finite speed, a > 0, b >= 0, delays >= 0): never NaN, >= 0, and
  // equal to the same formula in a wider type wherever that is a normal number of S.
  const S w = speed;
  const S a = std::abs(r.scalar<S>());
  const S b = std::abs(r.scalar<S>());
  const S lag = std::abs(r.scalar<S>());
  if (finite(w) && finite(a) && a > S(0) && finite(b)) {
    const S d = braking_distance_coulomb_viscous(w, a, b);
    const S t = stop_time_coulomb_viscous(w, a, b);
    const S c = braking_distance_constant(w, a);
    rep.check(!std::isnan(d) && d >= S(0), "braking_distance_coulomb_viscous NaN or < 0");
    rep.check(!std::isnan(t) && t >= S(0), "stop_time_coulomb_viscous NaN or < 0");
    rep.check(!std::isnan(c) && c >= S(0), "braking_distance_constant NaN or < 0");
    rep.check(!std::isnan(stop_time_constant(w, a)), "stop_time_constant NaN");
    const W dw = braking_distance_coulomb_viscous(W(w), W(a), W(b));
    const W cw = braking_distance_constant(W(w), W(a));
    const W tw = stop_time_coulomb_viscous(W(w), W(a), W(b));
    const W lo = W(L::min()) * 1e6;
    const W hi = W(L::max()) / 1e6;
    const long double rel = sizeof(S) == sizeof(float) ? 1e-4L : 1e-10L;
    if (dw > lo && dw < hi) rep.check(close(d, dw, rel, 0), "braking_distance_coulomb_viscous");
    if (cw > lo && cw < hi) rep.check(close(c, cw, rel, 0), "braking_distance_constant");
    if (tw > lo && tw < hi) rep.check(close(t, tw, rel, 0), "stop_time_coulomb_viscous");
    if (finite(lag)) {
      const S a_total = a + b;
      const S e = travel_during_brake_lag(w, a, a_total, lag);
      rep.check(!std::isnan(e) && e >= S(0), "travel_during_brake_lag NaN or < 0");
    }
  }
  const S j = std::abs(r.scalar<S>());
  if (finite(j) && finite(w)) rep.check(!std::isnan(kinetic_energy(j, w)), "kinetic_energy NaN");
  if (finite(angle)) rep.check(finite(detail::wrap_angle(angle)), "wrap_angle not finite");
  // Every status has a message, a name and a field string.
  const auto st = static_cast<Status>(r.byte() % kStatusCount);
  rep.check(status_message(st) != nullptr && status_field(st) != nullptr &&
                std::strcmp(status_message(st), "unknown status") != 0 &&
                std::strcmp(status_name(st), "unknown") != 0,
            "status without a message");
}

}  // namespace predstop::fuzz

#include "drive_harness.hpp"      // DriveModel, DriveAwareStop, CurrentObserver
#include "estimator_harness.hpp"  // RecursiveLeastSquares, DriveIdentifier, BrakingLearner, ...

namespace predstop::fuzz {

//! Number of components a case can choose (x2 for float/double). The free functions come last,
//! twice (random_core.cpp counts the last two entries as one).
inline constexpr int kComponents = 19;
inline const char* const kComponentNames[kComponents] = {
    "PredictiveStop", "ReactiveStop", "RampStop", "Pid", "TrackingObserver", "KalmanObserver",
    "MagnetDecoder", "calibrate", "BrakeMonitor", "DriveAwareStop", "DriveModel",
    "CurrentObserver", "RLS", "DriveIdentifier", "BrakingLearner", "TerminalCorrection",
    "BlendLanding", "free functions", "free functions"};

template <class S>
void run_component(int which, Report& rep, Reader& r) {
  switch (which) {
    case 0: run_predictive<S>(rep, r); break;
    case 1: run_reactive<S>(rep, r); break;
    case 2: run_ramp<S>(rep, r); break;
    case 3: run_pid<S>(rep, r); break;
    case 4: run_tracking<S>(rep, r); break;
    case 5: run_kalman<S>(rep, r); break;
    case 6: run_decoder<S>(rep, r); break;
    case 7: run_calibration<S>(rep, r); break;
    case 8: run_brake_monitor<S>(rep, r); break;
    case 9: run_drive_aware<S>(rep, r); break;
    case 10: run_drive_model<S>(rep, r); break;
    case 11: run_current_observer<S>(rep, r); break;
    case 12: run_rls<S>(rep, r); break;
    case 13: run_identifier<S>(rep, r); break;
    case 14: run_learner<S>(rep, r); break;
    case 15: run_terminal<S>(rep, r); break;
    case 16: run_blend<S>(rep, r); break;
    default: run_free_functions<S>(rep, r); break;
  }
}

//! Run one case; the first byte picks the component and the scalar type.
inline void run_case(const std::uint8_t* data, std::size_t size, Report& rep) {
  Reader r(data, size);
  const std::uint8_t pick = r.byte();
  const int which = (pick >> 1) % kComponents;
  rep.component = kComponentNames[which];
  if (pick & 1) {
    rep.scalar = "double";
    run_component<double>(which, rep, r);
  } else {
    rep.scalar = "float";
    run_component<float>(which, rep, r);
  }
}

}  // namespace predstop::fuzz
