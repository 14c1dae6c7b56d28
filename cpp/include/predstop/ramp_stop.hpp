#pragma once
//! \file ramp_stop.hpp
//! Ramp-to-target stop (paper Fig. 2–3): at the predicted instant the drive leaves its cruise
//! speed and follows a reference speed ramp of constant deceleration a_r that reaches zero
//! exactly at θ_ref. The ramp is re-planned every sample from the remaining distance e:
//! ω_ref = sgn·√(2·a_r·e) (eq. 5 solved for ω), linear (ω_ref = sgn·k·e) inside a final band so the
//! approach stays smooth, with inertia feed-forward T_ff = J·dω_ref/dt. At rest inside the hold band
//! the brake holds the shaft.

#include <cmath>

#include "predstop/detail/stop_lifecycle.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/event_time.hpp"
#include "predstop/kinematics.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct RampStopParams {
  Scalar target{0};                    //!< θ_ref [rad]
  Scalar deceleration{Scalar(40)};     //!< a_r, ramp deceleration [rad/s²]
  Scalar inertia{Scalar(5e-4)};        //!< J for the feed-forward [kg·m²]
  Scalar sample_period{Scalar(1e-3)};  //!< Ts [s]
  Scalar final_band{Scalar(0.01)};     //!< remaining distance of the linear final approach [rad]
  Scalar hold_band{Scalar(0.002)};     //!< |θ − θ_ref| within which the brake may hold [rad]
  Scalar rest_speed{Scalar(0.02)};     //!< |ω| at or below which the shaft counts as at rest [rad/s]
};

template <class Scalar>
inline Status validate(const RampStopParams<Scalar>& p) noexcept {
  if (!is_finite(p.target)) return Status::InvalidTarget;
  if (!detail::finite_positive(p.deceleration)) return Status::InvalidDeceleration;
  if (!detail::finite_positive(p.inertia)) return Status::InvalidInertia;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!detail::finite_positive(p.final_band) || !detail::finite_positive(p.hold_band))
    return Status::InvalidBand;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  return Status::Ok;
}

template <class Scalar>
class RampStop {
 public:
  Status configure(const RampStopParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  void reset() noexcept {
    life_.reset();
    direction_ = Scalar(0);
    ramp_start_speed_ = Scalar(0);
  }

  //! One sample. Driving → (ramp start) Braking → Stopped; Fault on bad input (brake), also on
  //! input so large that the reference would not be finite: never returns a NaN or Inf.
  Command<Scalar> step(const Estimate<Scalar>& est) noexcept { return life_.checked(plan(est)); }

  //! The decision of step() before its output guard.
  Command<Scalar> plan(const Estimate<Scalar>& est) noexcept {
    Command<Scalar> out;
    if (life_.check_input(est, configured_, out)) return out;
    const Scalar a = params_.deceleration;
    if (life_.phase == StopPhase::Driving) {
      out.kind = CommandKind::Drive;
      const Scalar move = life_.move_direction(params_.target, est.angle);
      const Scalar dir = sign(est.speed);
      // Not approaching (at rest, or moving away while starting): keep driving.
      if (dir == Scalar(0) || (move != Scalar(0) && dir != move)) return out;
      // The ramp starts where the remaining distance equals its length ω²/(2a_r) (eq. 5, 13).
      const Scalar start_angle =
          params_.target - dir * braking_distance_constant(est.speed, a);
      const EventTime<Scalar> ev =
          solve_event_time(est.angle, est.speed, est.acceleration, start_angle);
      if (ev.status == Status::NonFiniteMeasurement) return life_.numeric_fault();
      const bool due = ev.status == Status::AlreadyPassed ||
                       (ev.status == Status::Ok && ev.tau < params_.sample_period);
      if (!due) {
        if (ev.status == Status::Ok) out.fire_time = after<Scalar>(est.time, ev.tau);
        return out;
      }
      direction_ = dir;
      ramp_start_speed_ = std::abs(est.speed);
      life_.fire_time = after<Scalar>(est.time, ev.status == Status::Ok ? ev.tau : Scalar(0));
      life_.predicted_stop_angle = params_.target;
      life_.phase = StopPhase::Braking;
    }
    if (life_.phase == StopPhase::Braking) {
      const Scalar remaining = direction_ * (params_.target - est.angle);
      if (std::abs(remaining) <= params_.hold_band && std::abs(est.speed) <= params_.rest_speed)
        life_.phase = StopPhase::Stopped;
    }
    if (life_.phase == StopPhase::Stopped) {
      out = life_.brake_command(Status::Ok);
      out.kind = CommandKind::Hold;
      return out;
    }
    out = reference(est);
    return out;
  }

  StopPhase phase() const noexcept { return life_.phase; }
  Status fault_reason() const noexcept { return life_.fault_reason; }
  //! Speed at the ramp start ω_c [rad/s] (0 before the ramp).
  Scalar ramp_start_speed() const noexcept { return ramp_start_speed_; }
  const RampStopParams<Scalar>& params() const noexcept { return params_; }

 private:
  //! Re-planned reference from the remaining distance, with inertia feed-forward.
  Command<Scalar> reference(const Estimate<Scalar>& est) const noexcept {
    const Scalar a = params_.deceleration;
    const Scalar band = params_.final_band;
    const Scalar remaining = direction_ * (params_.target - est.angle);  // e ≥ 0 before θ_ref
    Scalar magnitude;  // s(e), signed with e
    Scalar slope;      // s'(e)
    if (remaining >= band) {
      magnitude = std::sqrt(Scalar(2) * a * remaining);
      slope = a / magnitude;
    } else {
      slope = std::sqrt(Scalar(2) * a / band);  // continuous with √(2ae) at e = band
      magnitude = slope * remaining;
    }
    Command<Scalar> c;
    c.kind = CommandKind::SpeedReference;
    c.fire_time = life_.fire_time;
    c.speed_reference = direction_ * magnitude;
    // dω_ref/dt = dir·s'(e)·de/dt with de/dt = −dir·ω → −s'(e)·ω; T_ff = J·dω_ref/dt. On the √
    // branch ω = ω_ref on the ramp, giving the constant −J·a_r·dir, free of ω̂'s noise and lag;
    // in the final band the term −J·k·ω̂ is kept: it damps the linear approach.
    const Scalar rate = (remaining >= band) ? c.speed_reference : est.speed;
    c.torque_reference = -params_.inertia * slope * rate;
    c.predicted_stop_angle = params_.target;
    return c;
  }

  RampStopParams<Scalar> params_{};
  detail::StopLifecycle<Scalar> life_{};
  Scalar direction_{0};
  Scalar ramp_start_speed_{0};
  bool configured_{false};
};

}  // namespace predstop
