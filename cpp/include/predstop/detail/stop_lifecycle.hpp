#pragma once
//! \file detail/stop_lifecycle.hpp
//! The state machine Driving → StopScheduled → Braking → Stopped (+ Fault) shared by every
//! brake-based stopping controller; the controllers only decide *when* to leave Driving.

#include <cmath>

#include "predstop/types.hpp"

namespace predstop::detail {

template <class Scalar>
struct StopLifecycle {
  StopPhase phase{StopPhase::Driving};
  Status fault_reason{Status::Ok};
  Time<Scalar> fire_time{};        // instant the brake command was (or will be) issued [s]
  Time<Scalar> last_time{};        // last finite sample instant [s]
  Scalar last_angle{0};            // angle of the last finite sample [rad]
  Scalar predicted_stop_angle{0};  // [rad]
  Scalar predicted_overshoot{0};   // [rad]
  Scalar direction{0};             // direction of the move, latched at its first sample (±1)

  void reset() noexcept { *this = StopLifecycle{}; }

  //! Direction of the move: sgn(θ_ref − θ) at its first sample, latched, so that speed noise at
  //! rest never decides where the target lies. 0 only while starting exactly on the target.
  Scalar move_direction(Scalar target, Scalar angle) noexcept {
    if (direction == Scalar(0)) direction = sign(target - angle);
    return direction;
  }

  Command<Scalar> brake_command(Status status) const noexcept {
    Command<Scalar> c;
    c.kind = CommandKind::Brake;
    c.fire_time = fire_time;
    c.predicted_stop_angle = predicted_stop_angle;
    c.predicted_overshoot = predicted_overshoot;
    c.status = status;
    return c;
  }

  //! A new target for a move not stopped yet: false (fault latched) when it is not finite,
  //! else the move's direction is re-latched at the next sample.
  bool retarget(Scalar target) noexcept {
    if (!is_finite(target)) {
      enter_fault(Status::InvalidTarget);
      return false;
    }
    direction = Scalar(0);
    return true;
  }

  //! Latch the fault state and command an immediate brake. Out of line, as numeric_fault():
  //! a fault path is taken once, and inlined at each of its call sites it was code on every one.
  __attribute__((noinline)) Command<Scalar> enter_fault(Status reason) noexcept {
    if (phase != StopPhase::Fault) {
      phase = StopPhase::Fault;
      fault_reason = reason;
      fire_time = last_time;
    }
    return brake_command(Status::Fault);
  }

  //! Schedule the brake command at `when` (>= now). The controller reports the prediction.
  //! Out of line: once per move, from several call sites.
  __attribute__((noinline)) Command<Scalar> schedule(Time<Scalar> now, Time<Scalar> when,
                                                     Scalar stop_angle, Scalar overshoot) noexcept {
    fire_time = when > now ? when : now;
    predicted_stop_angle = stop_angle;
    predicted_overshoot = overshoot;
    phase = (fire_time > now) ? StopPhase::StopScheduled : StopPhase::Braking;
    return brake_command(Status::Ok);
  }

  //! Output guard shared by every stopping controller: a command with a NaN or Inf field (input
  //! finite but so large that the prediction overflows) latches the fault and brakes instead.
  Command<Scalar> checked(const Command<Scalar>& c) noexcept {
    if (is_finite(c.fire_time) && is_finite(c.speed_reference) && is_finite(c.torque_reference) &&
        is_finite(c.predicted_stop_angle) && is_finite(c.predicted_overshoot))
      return c;
    return numeric_fault();
  }

  //! Latch the fault for a prediction that is not finite; the brake command reports the last
  //! finite sample's angle as the rest angle (no prediction is possible) and no overshoot.
  __attribute__((noinline)) Command<Scalar> numeric_fault() noexcept {
    if (!is_finite(predicted_stop_angle) || !is_finite(predicted_overshoot)) {
      predicted_stop_angle = last_angle;
      predicted_overshoot = Scalar(0);
    }
    if (!is_finite(fire_time)) fire_time = last_time;
    return enter_fault(Status::NonFiniteMeasurement);
  }

  //! Input and fault checks shared by every stopping controller. Returns true (with a brake
  //! command in `out`) when the controller is or becomes faulted.
  bool check_input(const Estimate<Scalar>& est, bool configured, Command<Scalar>& out) noexcept {
    if (!configured) {
      out = enter_fault(Status::NotConfigured);
      return true;
    }
    if (!is_finite(est.time) || !is_finite(est.angle) || !is_finite(est.speed) ||
        !is_finite(est.acceleration)) {
      out = enter_fault(Status::NonFiniteMeasurement);
      return true;
    }
    if (phase == StopPhase::Fault) {
      out = brake_command(Status::Fault);
      return true;
    }
    last_time = est.time;
    last_angle = est.angle;
    return false;
  }

  //! Handles validation and every phase except Driving for brake-based stops. Returns true when
  //! `out` is the answer; false means the caller is Driving and must decide.
  bool pre_step(const Estimate<Scalar>& est, bool configured, Scalar rest_speed,
                Command<Scalar>& out) noexcept {
    if (check_input(est, configured, out)) return true;
    if (phase == StopPhase::StopScheduled && est.time >= fire_time) phase = StopPhase::Braking;
    if (phase == StopPhase::Braking && std::abs(est.speed) <= rest_speed) {
      phase = StopPhase::Stopped;
    }
    switch (phase) {
      case StopPhase::StopScheduled:
      case StopPhase::Braking:
        out = brake_command(Status::Ok);
        return true;
      case StopPhase::Stopped:
        out = brake_command(Status::Ok);
        out.kind = CommandKind::Hold;
        return true;
      default:
        return false;
    }
  }
};

}  // namespace predstop::detail
