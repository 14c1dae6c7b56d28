#pragma once
//! \file reactive_stop.hpp
//! Reactive stop, the paper's Fig. 1 baseline: issue the brake command at the first sample whose
//! measured angle has reached or passed the target. It ignores the dead time and the braking
//! distance, so it overshoots by about ω·τ_d + ω²/(2ε) (eq. 5) plus the detection lag.

#include <cmath>

#include "predstop/detail/stop_lifecycle.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct ReactiveStopParams {
  Scalar target{0};                 //!< θ_ref [rad]
  Scalar rest_speed{Scalar(1e-3)};  //!< |ω| at or below which the shaft counts as stopped [rad/s]
};

template <class Scalar>
inline Status validate(const ReactiveStopParams<Scalar>& p) noexcept {
  if (!is_finite(p.target)) return Status::InvalidTarget;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  return Status::Ok;
}

template <class Scalar>
class ReactiveStop {
 public:
  Status configure(const ReactiveStopParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    life_.reset();
    return s;
  }

  void reset() noexcept { life_.reset(); }

  //! One sample: brake as soon as the target is reached in the direction of the move. Never
  //! returns a NaN or Inf (an overshoot that overflows latches the fault and brakes).
  Command<Scalar> step(const Estimate<Scalar>& est) noexcept { return life_.checked(plan(est)); }

  //! The decision of step() before its output guard.
  Command<Scalar> plan(const Estimate<Scalar>& est) noexcept {
    Command<Scalar> out;
    if (life_.pre_step(est, configured_, params_.rest_speed, out)) return out;
    out.kind = CommandKind::Drive;
    Scalar dir = life_.move_direction(params_.target, est.angle);
    if (dir == Scalar(0)) dir = sign(est.speed);
    if (dir == Scalar(0)) return out;
    const Scalar passed = dir * (est.angle - params_.target);  // e(t) of eq. 6, sign-flipped
    if (passed >= Scalar(0)) return life_.schedule(est.time, est.time, est.angle, passed);
    return out;
  }

  StopPhase phase() const noexcept { return life_.phase; }
  Status fault_reason() const noexcept { return life_.fault_reason; }
  const ReactiveStopParams<Scalar>& params() const noexcept { return params_; }

 private:
  ReactiveStopParams<Scalar> params_{};
  detail::StopLifecycle<Scalar> life_{};
  bool configured_{false};
};

}  // namespace predstop
