#pragma once
//! \file predictive_stop.hpp
//! Predictive stop (paper eq. 12–16, generalized): issue the brake command early enough that
//! the travel during the actuation dead time, the brake lag and the braking distance end exactly
//! on the target. The exact command instant is emitted even when it falls between two samples,
//! so a drive can arm a one-shot timer and accuracy does not depend on the sample period.

#include <cmath>
#include <limits>

#include "predstop/detail/stop_lifecycle.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/event_time.hpp"
#include "predstop/kinematics.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! The controller's belief of the drive (may differ from the true plant).
template <class Scalar>
struct PredictiveStopParams {
  Scalar target{0};               //!< θ_ref [rad]
  Scalar inertia{Scalar(5e-4)};   //!< J [kg·m²]
  Scalar brake_torque{Scalar(0.02)};  //!< T_b, full brake torque [N·m]
  Scalar coulomb_torque{0};       //!< T_c, Coulomb friction while braking [N·m] (0: eq. 12)
  Scalar viscous_coefficient{0};  //!< B, viscous friction [N·m·s/rad]
  Scalar load_torque{0};          //!< T_L, constant load along +θ opposing motion [N·m]
  Scalar dead_time{Scalar(0.02)}; //!< τ_d, command-to-brake dead time [s] (eq. 16)
  Scalar brake_lag{0};            //!< τ_b, first-order brake torque lag [s]
  Scalar sample_period{Scalar(1e-3)};  //!< Ts [s]
  Scalar rest_speed{Scalar(1e-3)};     //!< |ω| at or below which the shaft counts as stopped [rad/s]
  bool use_acceleration{true};    //!< predict with the estimated ε (eq. 8) instead of ε = 0
  //! T_f [s]: time constant of an exponential average of the predicted command instant t + τ;
  //! 0 = off (each sample decides on its own prediction). At constant speed t + τ is constant, so
  //! the average removes estimate noise without lag; while the approach speed changes it lags by
  //! ≈ T_f·d(t + τ)/dt (a late command when accelerating, an early one when decelerating).
  Scalar fire_time_filter{0};
};

//! Validate predictive-stop parameters; the Status names the first bad field.
template <class Scalar>
inline Status validate(const PredictiveStopParams<Scalar>& p) noexcept {
  if (!is_finite(p.target)) return Status::InvalidTarget;
  if (!detail::finite_positive(p.inertia)) return Status::InvalidInertia;
  if (!detail::finite_positive(p.brake_torque)) return Status::InvalidBrakeTorque;
  if (!detail::finite_non_negative(p.coulomb_torque) ||
      !detail::finite_non_negative(p.viscous_coefficient))
    return Status::InvalidFriction;
  if (!is_finite(p.load_torque) ||
      std::abs(p.load_torque) >= p.brake_torque + p.coulomb_torque)
    return Status::InvalidLoadTorque;  // the brake could not hold against the load
  if (!detail::finite_non_negative(p.dead_time)) return Status::InvalidDeadTime;
  if (!detail::finite_non_negative(p.brake_lag)) return Status::InvalidBrakeLag;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  if (!detail::finite_non_negative(p.fire_time_filter)) return Status::InvalidFireTimeFilter;
  return Status::Ok;
}

template <class Scalar>
class PredictiveStop {
 public:
  //! Validate and adopt parameters; resets the state machine. Not real-time.
  Status configure(const PredictiveStopParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Back to Driving with the same parameters (e.g. for the next move).
  void reset() noexcept {
    life_.reset();
    averaging_ = false;
  }

  //! Change the target of a move that has not been stopped yet. Non-finite → fault.
  void set_target(Scalar target) noexcept {
    if (!is_finite(target)) {
      life_.enter_fault(Status::InvalidTarget);
      return;
    }
    params_.target = target;
    life_.direction = Scalar(0);  // a new move: re-latch its direction at the next sample
    averaging_ = false;           // and forget the previous move's command instant
  }

  //! Rest angle if the brake command were issued now, at the estimated state (signed) [rad].
  Scalar stop_angle_if_braking_now(const Estimate<Scalar>& est) const noexcept {
    return est.angle + reach(est.speed, acceleration_of(est));
  }

  //! One sample (eq. 12–16 generalized). noexcept, allocation-free. Never returns a NaN or Inf:
  //! an estimate so large that the prediction overflows latches the fault and brakes.
  Command<Scalar> step(const Estimate<Scalar>& est) noexcept { return life_.checked(plan(est)); }

  //! The decision of step() before its output guard.
  Command<Scalar> plan(const Estimate<Scalar>& est) noexcept {
    Command<Scalar> out;
    if (life_.pre_step(est, configured_, params_.rest_speed, out)) return out;

    const Scalar w = est.speed;
    const Scalar acc = acceleration_of(est);
    out.kind = CommandKind::Drive;
    const Scalar move = life_.move_direction(params_.target, est.angle);
    const Scalar dir = sign(w);
    // Not approaching (at rest, or moving away while starting): nothing to predict yet.
    if (dir == Scalar(0) || (move != Scalar(0) && dir != move)) return out;
    const Scalar t = est.time;

    // Rest angle if braking now; at or past the target → too close to stop: brake now.
    const Scalar stop_now = est.angle + reach(w, acc);
    if (!is_finite(stop_now)) return life_.numeric_fault();
    const Scalar late = dir * (stop_now - params_.target);
    const bool smoothing = params_.fire_time_filter > Scalar(0);
    if (late >= Scalar(0)) {
      if (!smoothing) return life_.schedule(t, t, stop_now, late);
      // The command angle was passed late/|ω| ago (exact at constant ω): average that instant.
      return decide(t, smoothed_fire_time(t - late / std::abs(w)), stop_now, late);
    }

    // Command angle θ_c = θ_ref − reach(ω) (eq. 13 generalized), reached at the event time of
    // eq. 8–10. Exact when ε = 0 (eq. 15); otherwise ω at the command depends on τ, so Newton
    // refines g(τ) = θ(τ) + reach(ω(τ)) − θ_ref = 0 from that first estimate.
    const EventTime<Scalar> first =
        solve_event_time(est.angle, w, acc, params_.target - reach(w, acc));
    if (first.status == Status::NonFiniteMeasurement) return life_.numeric_fault();
    if (first.status == Status::AlreadyPassed) return life_.schedule(t, t, stop_now, late);
    if (first.status != Status::Ok) return out;  // keep driving: the target is not approached
    Scalar tau = first.tau;
    if (acc != Scalar(0)) {
      for (int iter = 0; iter < kMaxNewtonIterations; ++iter) {
        const Scalar w_cmd = w + acc * tau;
        if (w_cmd * dir <= Scalar(0)) return out;  // the approach stops before the command
        const Scalar g = est.angle + w * tau + Scalar(0.5) * acc * tau * tau +
                         reach(w_cmd, acc) - params_.target;
        const Scalar slope = w_cmd + acc * reach_slope(w_cmd, acc);
        if (slope * dir <= Scalar(0)) break;  // not monotone here: keep the last estimate
        Scalar next = tau - g / slope;
        if (next < Scalar(0)) next = Scalar(0);
        const Scalar change = std::abs(next - tau);
        tau = next;
        if (change <= kNewtonTolerance * (Scalar(1) + tau)) break;
      }
    }

    // eq. 16: t_cmd = t_c − τ_d (the delay is inside reach())
    return decide(t, smoothing ? smoothed_fire_time(t + tau) : t + tau, stop_now, late);
  }

  StopPhase phase() const noexcept { return life_.phase; }
  Status fault_reason() const noexcept { return life_.fault_reason; }
  const PredictiveStopParams<Scalar>& params() const noexcept { return params_; }

  //! Full-brake deceleration magnitude for motion in direction dir: (T_b + T_c ± T_L)/J.
  Scalar brake_deceleration(Scalar dir) const noexcept {
    return (params_.brake_torque + params_.coulomb_torque + dir * params_.load_torque) /
           params_.inertia;
  }

  //! Signed travel from issuing the command at speed w until rest: dead time (ε kept),
  //! brake lag, then the Coulomb + viscous braking distance (eq. 5/12 as B → 0).
  Scalar reach(Scalar w, Scalar acc) const noexcept {
    const Scalar dir = sign(w);
    if (dir == Scalar(0)) return Scalar(0);
    const Scalar td = params_.dead_time;
    Scalar travel = travel_during_delay(w, acc, td);
    Scalar w_brake = w + acc * td;  // speed when the brake starts to act
    if (w_brake * dir <= Scalar(0)) {
      // The shaft would stop (and turn) inside the dead time: travel to the turning point.
      const Scalar t0 = -w / acc;
      return travel_during_delay(w, acc, t0);
    }
    const Scalar a = brake_deceleration(dir);
    const Scalar b = params_.viscous_coefficient / params_.inertia;
    const Scalar a_brake = params_.brake_torque / params_.inertia;
    travel += dir * travel_during_brake_lag(w_brake, a_brake, a, params_.brake_lag);
    travel += dir * braking_distance_coulomb_viscous(w_brake, a, b);
    return travel;
  }

  //! d reach / dω at fixed ε: τ_d + τ_b·a_b/a + |ω_b|/(a + b|ω_b|) (the last term is dΔθ/dω0 of
  //! the Coulomb + viscous distance); −ω/ε when the shaft turns inside the dead time.
  Scalar reach_slope(Scalar w, Scalar acc) const noexcept {
    const Scalar dir = sign(w);
    const Scalar td = params_.dead_time;
    const Scalar w_brake = w + acc * td;
    if (w_brake * dir <= Scalar(0)) return -w / acc;
    const Scalar a = brake_deceleration(dir);
    const Scalar b = params_.viscous_coefficient / params_.inertia;
    const Scalar wb = std::abs(w_brake);
    const Scalar a_brake = params_.brake_torque / params_.inertia;
    const Scalar lag = travel_during_brake_lag(wb, a_brake, a, params_.brake_lag) > Scalar(0)
                           ? params_.brake_lag * a_brake / a
                           : Scalar(0);
    return td + lag + wb / (a + b * wb);
  }

 private:
  static constexpr int kMaxNewtonIterations = 30;
  static constexpr Scalar kNewtonTolerance = Scalar(8) * std::numeric_limits<Scalar>::epsilon();

  Scalar acceleration_of(const Estimate<Scalar>& est) const noexcept {
    return params_.use_acceleration ? est.acceleration : Scalar(0);
  }

  //! Exponential average of the predicted command instant, t̄ ← t̄ + Ts/(T_f + Ts)·(t_c − t̄),
  //! started on the move's first prediction (whose weight decays as e^(−Δt/T_f)).
  Scalar smoothed_fire_time(Scalar predicted) noexcept {
    if (!averaging_) {
      average_fire_ = predicted;
      averaging_ = true;
    } else {
      const Scalar ts = params_.sample_period;
      average_fire_ += ts / (params_.fire_time_filter + ts) * (predicted - average_fire_);
    }
    return average_fire_;
  }

  //! Brake now once the (averaged) command instant has passed, reporting the rest angle of
  //! braking now; schedule it when due before the next sample; else keep driving.
  Command<Scalar> decide(Scalar t, Scalar fire, Scalar stop_now, Scalar late) noexcept {
    if (fire < t) return life_.schedule(t, t, stop_now, late > Scalar(0) ? late : Scalar(0));
    if (fire < t + params_.sample_period) return life_.schedule(t, fire, params_.target, 0);
    Command<Scalar> out;
    out.fire_time = fire;
    out.predicted_stop_angle = params_.target;
    return out;  // the command instant lies beyond the next sample: keep driving
  }

  PredictiveStopParams<Scalar> params_{};
  detail::StopLifecycle<Scalar> life_{};
  Scalar average_fire_{0};  // t̄, the averaged command instant [s]
  bool averaging_{false};   // t̄ holds a prediction of the current move
  bool configured_{false};
};

}  // namespace predstop
