#pragma once
//! \file pid.hpp
//! Position PID baseline: u = kp·e + ki∫e dt − kd·dθ_f/dt, with the derivative taken on the
//! filtered measurement (no derivative kick on a setpoint step), output saturation and
//! conditional-integration anti-windup. The output is a speed reference [rad/s] for the drive's
//! speed loop (cascade position → speed), clamped to ±output_limit. A dead band δ shrinks the
//! error the P and I terms see, e_δ = sgn(e)·max(|e| − δ, 0) (continuous at ±δ), so that the
//! angle noise at rest does not make the loop hunt.

#include <cmath>

#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct PidParams {
  Scalar target{0};                     //!< θ_ref [rad]
  Scalar kp{Scalar(20)};                //!< proportional gain [1/s]
  Scalar ki{Scalar(0)};                 //!< integral gain [1/s²]
  Scalar kd{Scalar(0.5)};               //!< derivative gain [1]
  Scalar derivative_filter_time{Scalar(2e-3)};  //!< first-order filter on dθ/dt [s]
  Scalar output_limit{Scalar(2.5)};     //!< |u| limit (max speed reference) [rad/s]
  Scalar sample_period{Scalar(1e-3)};   //!< Ts [s]
  Scalar deadband{0};                   //!< δ, position error the P and I terms ignore [rad]
};

template <class Scalar>
inline Status validate(const PidParams<Scalar>& p) noexcept {
  if (!is_finite(p.target)) return Status::InvalidTarget;
  if (!detail::finite_non_negative(p.kp) || !detail::finite_non_negative(p.ki) ||
      !detail::finite_non_negative(p.kd))
    return Status::InvalidGains;
  if (!detail::finite_non_negative(p.derivative_filter_time)) return Status::InvalidFilterTime;
  if (!detail::finite_positive(p.output_limit)) return Status::InvalidOutputLimit;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!detail::finite_non_negative(p.deadband)) return Status::InvalidDeadband;
  return Status::Ok;
}

template <class Scalar>
class Pid {
 public:
  Status configure(const PidParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  void reset() noexcept {
    integral_ = Scalar(0);
    derivative_ = Scalar(0);
    previous_angle_ = Scalar(0);
    has_previous_ = false;
    faulted_ = false;
  }

  //! A setpoint step: no derivative kick because the derivative acts on the measurement only.
  void set_target(Scalar target) noexcept {
    if (is_finite(target)) params_.target = target; else faulted_ = true;
  }

  //! One sample; returns a SpeedReference command, or Brake with Status::Fault (latched) on
  //! non-finite input or input so large that the output would not be finite.
  Command<Scalar> step(const Estimate<Scalar>& est) noexcept {
    Command<Scalar> out;
    if (!configured_ || faulted_ || !is_finite(est.angle) || !is_finite(est.time) ||
        !is_finite(est.speed) || !is_finite(est.acceleration)) {
      faulted_ = true;
      out.kind = CommandKind::Brake;
      out.fire_time = is_finite(est.time) ? est.time : Time<Scalar>{};
      out.status = Status::Fault;
      return out;
    }
    const Scalar ts = params_.sample_period;
    const Scalar raw_error = params_.target - est.angle;
    const Scalar outside = std::abs(raw_error) - params_.deadband;
    const Scalar error = outside > Scalar(0) ? std::copysign(outside, raw_error)
                                             : (is_finite(raw_error) ? Scalar(0) : raw_error);
    // Derivative on measurement, backward-Euler first-order filter: Tf·ḋ + d = dθ/dt.
    Scalar derivative = derivative_;
    if (has_previous_) {
      const Scalar tf = params_.derivative_filter_time;
      const Scalar raw_rate = (est.angle - previous_angle_) / ts;
      derivative = (tf * derivative_ + ts * raw_rate) / (tf + ts);
    }

    const Scalar limit = params_.output_limit;
    const Scalar unsaturated = params_.kp * error + integral_ - params_.kd * derivative;
    // Input so large that the error, the rate or the sum overflows (Inf, or Inf − Inf = NaN,
    // which no clamp stops) is a fault: brake, keep the last finite state.
    if (!is_finite(error) || !is_finite(derivative) || !is_finite(unsaturated) ||
        !is_finite(params_.ki * error * ts)) {
      faulted_ = true;
      out.kind = CommandKind::Brake;
      out.fire_time = est.time;
      out.status = Status::Fault;
      return out;
    }
    derivative_ = derivative;
    previous_angle_ = est.angle;
    has_previous_ = true;
    const Scalar u = clamp(unsaturated, limit);
    // Anti-windup by conditional integration: integrate only when not pushing further into
    // saturation; the integral itself never exceeds the output range.
    const bool pushing_out = (unsaturated > limit && error > Scalar(0)) ||
                            (unsaturated < -limit && error < Scalar(0));
    if (!pushing_out) integral_ = clamp(integral_ + params_.ki * error * ts, limit);

    out.kind = CommandKind::SpeedReference;
    out.speed_reference = u;
    return out;
  }

  Scalar integral() const noexcept { return integral_; }
  Scalar filtered_rate() const noexcept { return derivative_; }
  bool faulted() const noexcept { return faulted_; }
  const PidParams<Scalar>& params() const noexcept { return params_; }

 private:
  static Scalar clamp(Scalar x, Scalar limit) noexcept {
    return x > limit ? limit : (x < -limit ? -limit : x);
  }

  PidParams<Scalar> params_{};
  Scalar integral_{0};
  Scalar derivative_{0};
  Scalar previous_angle_{0};
  bool has_previous_{false};
  bool faulted_{false};
  bool configured_{false};
};

}  // namespace predstop
