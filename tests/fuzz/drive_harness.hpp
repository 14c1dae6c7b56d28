#pragma once
// Core fuzzing of the drive-aware components: the drive model, the drive-aware stop and the
// current-input observer. Part of core_harness.hpp (included there after its Reader, Report,
// Motion and check_* helpers; not a header of its own).

namespace predstop::fuzz {

//! A drive model around the paper drive (drive_model.hpp defaults); the cruise speed signed.
template <class S>
DriveModelParams<S> draw_drive_model(Reader& r) {
  DriveModelParams<S> d;
  d.inertia = r.around<S>(5e-4);
  d.viscous_coefficient = r.around<S>(1e-5);
  d.coulomb_torque = r.around<S>(2e-3);
  d.load_torque = r.around<S>(0);
  d.resistance = r.around<S>(2);
  d.inductance = r.around<S>(5e-4);
  d.torque_constant = r.around<S>(0.02);
  d.back_emf = r.around<S>(0.02);
  d.supply_voltage = r.around<S>(12);
  d.speed_kp = r.around<S>(1);
  d.speed_ki = r.around<S>(5);
  d.cruise_speed = r.around<S>(2.4);
  if (r.chance(64)) d.cruise_speed = -d.cruise_speed;
  d.start_acceleration = r.around<S>(25);
  d.sample_period = r.around<S>(1e-3);
  return d;
}

template <class S>
bool finite_state(const DriveState<S>& s) {
  return finite(s.angle) && finite(s.speed) && finite(s.current) && finite(s.reference) &&
         finite(s.integral) && finite(s.disturbance);
}

//! |x| within `decades` of `typical` (0 allowed when `zero`).
inline bool within_decades(double x, double typical, double decades, bool zero = false) {
  const double a = std::abs(x);
  if (zero && a == 0) return true;
  return a >= typical * std::pow(10.0, -decades) && a <= typical * std::pow(10.0, decades);
}

//! A drive within three decades of the paper drive (Ts within 1 µs .. 0.1 s). The drive model is
//! the drive-aware stop's belief: an absurd one (an inductance of 1e-55 H) may overflow in its
//! discretization or its states, and the stop then faults and brakes (run_drive_aware).
template <class S>
bool realistic_drive(const DriveModelParams<S>& p) {
  return within_decades(double(p.inertia), 5e-4, 3) &&
         within_decades(double(p.viscous_coefficient), 1e-5, 3, true) &&
         within_decades(double(p.coulomb_torque), 2e-3, 3, true) &&
         within_decades(double(p.load_torque), 2e-3, 3, true) &&
         within_decades(double(p.resistance), 2, 3) &&
         within_decades(double(p.inductance), 5e-4, 3) &&
         within_decades(double(p.torque_constant), 0.02, 3) &&
         within_decades(double(p.back_emf), 0.02, 3) &&
         within_decades(double(p.supply_voltage), 12, 3) &&
         within_decades(double(p.speed_kp), 1, 3, true) &&
         within_decades(double(p.speed_ki), 5, 3, true) &&
         within_decades(double(p.cruise_speed), 2.4, 3) &&
         within_decades(double(p.start_acceleration), 25, 3) &&
         double(p.sample_period) >= 1e-6 && double(p.sample_period) <= 0.1;
}

//! The drive model in its own closed loop from a plausible state: the voltage stays within the
//! supply, the reference ramps towards the cruise speed at the configured rate and the
//! integrator stays within the supply; for a realistic drive every state and acceleration is
//! finite.
template <class S>
void run_drive_model(Report& rep, Reader& r) {
  const DriveModelParams<S> p = draw_drive_model<S>(r);
  DriveModel<S> m;
  const Status status = m.configure(p);
  rep.check(std::strcmp(status_message(status), "unknown status") != 0, "configure status unknown");
  rep.check(m.configured() == (status == Status::Ok), "configured() disagrees with the status");
  if (status != Status::Ok) return;
  const bool realistic = realistic_drive(p);
  DriveState<S> s;
  s.speed = r.around<S>(0);
  s.reference = S(double(s.speed) * double(r.byte()) / 255.0);
  s.current = r.around<S>(0);
  s.disturbance = r.around<S>(0);
  if (!finite_state(s) || std::abs(double(s.speed)) > 1e3 || std::abs(double(s.current)) > 1e3 ||
      std::abs(double(s.disturbance)) > 1e4)
    s = DriveState<S>{};
  const double vs = double(p.supply_voltage);
  const double ramp = double(p.start_acceleration * p.sample_period);  // as the model has it
  const int n = steps(r);
  for (int k = 0; k < n && finite_state(s); ++k) {
    const DriveState<S> before = s;
    const S v = m.drive_update(s);
    rep.check(std::abs(double(v)) <= vs, "drive voltage outside the supply (or NaN)", k);
    const double moved = double(s.reference) - double(before.reference);
    const double gap = double(p.cruise_speed) - double(before.reference);
    rep.check(std::abs(moved) <= ramp * (1 + 1e-5) + 4 * double(std::numeric_limits<S>::epsilon()) *
                                                        std::abs(double(before.reference)),
              "reference stepped faster than the ramp", k);
    rep.check(moved * gap >= 0 && std::abs(moved) <= std::abs(gap) * (1 + 1e-5) + 1e-30,
              "reference moved away from or past the cruise speed", k);
    rep.check(std::abs(double(s.integral)) <= vs, "integrator outside the supply", k);
    if (r.chance(16)) {  // an instant inside the sample
      const S offset = S(double(p.sample_period) * double(r.byte()) / 255.0);
      const DriveState<S> inside = m.state_after(s, v, offset);
      if (realistic) rep.check(finite_state(inside), "state_after not finite", k);
      if (realistic && offset == S(0))  // (Ts/8 underflowing to 0 loops its sub-steps)
        rep.check(inside.angle == s.angle && inside.speed == s.speed &&
                      inside.current == s.current,
                  "state_after(0) is not the state", k);
    }
    if (r.chance(16)) m.propagate_substep(s, v);  // a sample split as the stop does
    else m.propagate_sample(s, v);
    if (!realistic) continue;
    rep.check(finite_state(s), "drive model state not finite", k);
    rep.check(finite(m.acceleration(s)), "drive model acceleration not finite", k);
  }
}

template <class S>
bool finite_signals(const DriveSignals<S>& d) {
  return finite(d.speed_reference) && finite(d.integral) && finite(d.current) &&
         finite(d.disturbance);
}

//! The drive-aware stop as check_controller sees it: each step draws the drive's signals (the
//! shaft speed as reference when plausible, a drawn integrator, current and disturbance, with
//! hostile values mixed in) and checks the drive-signal part of the contract.
template <class S>
struct DriveAwareUnderTest {
  Report& rep;
  Reader& r;
  DriveSignals<S> base;
  DriveAwareStop<S> stop{};

  Command<S> step(const Estimate<S>& e) {
    DriveSignals<S> d = base;
    if (finite(e.speed) && std::abs(e.speed) < S(1e3)) d.speed_reference = e.speed;
    if (r.chance(24)) {
      switch (r.byte() % 4) {
        case 0: d.speed_reference = r.scalar<S>(); break;
        case 1: d.integral = r.scalar<S>(); break;
        case 2: d.current = r.scalar<S>(); break;
        default: d.disturbance = r.scalar<S>(); break;
      }
    }
    const bool driving = stop.phase() == StopPhase::Driving;
    const Command<S> out = stop.step(e, d);
    if (!finite_signals(d)) {
      // After the command the signals are not used: the brake is applied (Brake or Hold).
      rep.check(out.kind == CommandKind::Brake || out.kind == CommandKind::Hold,
                "non-finite drive signal without the brake");
      if (driving && finite_estimate(e))
        rep.check(out.status == Status::Fault && stop.phase() == StopPhase::Fault &&
                      (stop.fault_reason() == Status::NonFiniteDriveSignal ||
                       stop.fault_reason() == Status::NotConfigured),
                  "non-finite drive signal while driving without a NonFiniteDriveSignal fault");
    }
    return out;
  }
};

template <class S>
void run_drive_aware(Report& rep, Reader& r) {
  DriveAwareStopParams<S> p;
  p.stop.target = r.around<S>(1.5);
  p.stop.inertia = r.around<S>(5e-4);
  p.stop.brake_torque = r.around<S>(0.02);
  p.stop.coulomb_torque = r.around<S>(2e-3);
  p.stop.viscous_coefficient = r.around<S>(1e-5);
  p.stop.load_torque = r.around<S>(0.0);
  p.stop.dead_time = r.around<S>(0.02);
  p.stop.brake_lag = r.around<S>(5e-3);
  p.stop.sample_period = r.around<S>(1e-3);
  p.stop.rest_speed = r.around<S>(1e-3);
  p.stop.fire_time_filter = r.chance(128) ? r.around<S>(0.06) : S(0);
  p.stop.rest_compliance = r.around<S>(3.5e-3);
  const DriveModelParams<S> drive = draw_drive_model<S>(r);
  p.drive = drive;
  p.horizon = r.around<S>(0.1);
  if (r.chance(128)) p.average_delay = r.around<S>(0.1);
  DriveAwareUnderTest<S> c{rep, r, DriveSignals<S>{drive.cruise_speed, r.around<S>(0.05),
                                                   r.around<S>(0.1), r.around<S>(0)}};
  const Status s = c.stop.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  if (r.chance(20)) c.stop.set_target(r.scalar<S>());
  // A step costs τ_d/Ts + 2 model samples (+ horizon/Ts when averaging), up to 1e6 each:
  // bound a case's work.
  int max_steps = 1 << 30;
  if (s == Status::Ok) {
    const double ts = double(p.stop.sample_period);
    const double work = 200.0 + double(p.stop.dead_time) / ts +
                        (p.stop.fire_time_filter > S(0) ? double(p.horizon) / ts : 0.0);
    max_steps = int(1 + 2e5 / work);
  }
  check_controller<S>(rep, r, c, s == Status::Ok,
                      +[](const DriveAwareUnderTest<S>& x) {
                        return x.stop.phase() == StopPhase::Fault;
                      },
                      max_steps);
}

//! The current observer as check_observer sees it: update(time, angle) with a drawn current
//! (plausible, with hostile values mixed in); a non-finite current must latch the fault too.
template <class S>
struct CurrentObserverUnderTest {
  Report& rep;
  Reader& r;
  S current;
  S voltage;  // NaN: the measured current alone (the bridge off)
  CurrentObserver<S> o{};

  void reset(S) { o.reset(); }
  Estimate<S> estimate() const { return o.estimate(); }
  bool faulted() const { return o.faulted(); }

  Status update(Time<S> time, S angle) {
    const S i = r.chance(24) ? r.scalar<S>() : current;
    const S v = r.chance(24) ? r.scalar<S>() : voltage;
    const Status s = o.update(time, angle, i, v);
    if (!finite(i) || std::isinf(v))
      rep.check(s == Status::Fault && o.faulted(), "non-finite current or voltage without Fault");
    rep.check(finite(o.acceleration()) && finite(o.disturbance()) && finite(o.current()) &&
                  finite(o.current_bias()),
              "non-finite acceleration, disturbance or current");
    return s;
  }
};

template <class S>
void run_current_observer(Report& rep, Reader& r) {
  CurrentObserverParams<S> p;
  p.bandwidth = r.around<S>(60);
  p.sample_period = r.around<S>(1e-3);
  p.latency = r.around<S>(0);
  p.inertia = r.around<S>(5e-4);
  p.torque_constant = r.around<S>(0.02);
  p.coulomb_torque = r.around<S>(2e-3);
  p.viscous_coefficient = r.around<S>(1e-5);
  p.load_torque = r.around<S>(0);
  p.stick_speed = r.around<S>(0.02);
  p.electrical_time_constant = r.chance(128) ? r.around<S>(2.5e-4) : S(0);
  if (r.chance(128)) {  // the pole narrowing while the shaft moves
    p.cruise_bandwidth = r.around<S>(15);
    p.narrowing_time = r.around<S>(0.3);
  }
  if (r.chance(128)) {  // a slower disturbance pole, widened by biased innovations
    p.disturbance_bandwidth = r.around<S>(5);
    p.disturbance_gate = r.chance(128) ? r.around<S>(4.5) : S(0);
  }
  if (r.chance(128)) {  // the breakaway of the Stribeck curve
    p.static_torque = r.around<S>(3e-3);
    p.stribeck_speed = r.around<S>(0.1);
  }
  if (r.chance(128)) p.disturbance_hold_speed = r.around<S>(0.5);
  if (r.chance(128)) p.disturbance_hold_time = r.around<S>(0.15);
  if (r.chance(128)) {  // the current from the voltage model, corrected by the measured one
    p.current_correction_bandwidth = r.around<S>(0.5);
    p.resistance = r.around<S>(2);
    p.back_emf = r.around<S>(0.02);
  }
  p.outlier_gate = r.around<S>(0);
  p.max_consecutive_outliers = 1 + int(r.byte() % 8);
  const S current = r.around<S>(0.1);
  const S voltage = r.chance(64) ? std::numeric_limits<S>::quiet_NaN() : r.around<S>(0.3);
  CurrentObserverUnderTest<S> o{rep, r, current, voltage};
  const Status s = o.o.configure(p);
  rep.check(std::strcmp(status_message(s), "unknown status") != 0, "configure status unknown");
  check_observer<S>(rep, r, o, s == Status::Ok, p.max_consecutive_outliers);
}

}  // namespace predstop::fuzz
