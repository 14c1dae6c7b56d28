#pragma once
//! \file predictive_stop.hpp
//! Predictive stop (paper eq. 12–16, generalized): issue the brake command early enough that
//! the travel during the actuation dead time, the brake lag and the braking distance end exactly
//! on the target. The exact command instant is emitted even when it falls between two samples,
//! so a drive can arm a one-shot timer and accuracy does not depend on the sample period.

#include <cmath>
#include <limits>

#include "predstop/creep_approach.hpp"
#include "predstop/detail/fire_time_average.hpp"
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
  //! C [rad/(N·m)]: the shaft's spring-back once at rest per braking torque. While braking, the
  //! brake pads and the bearings' bristles are deflected by T_b + T_c ± T_L; at rest they relax
  //! to the load's share, so the shaft settles back by C·(T_b + T_c ± T_L) = C·J·a against the
  //! motion, and the stop aims that far past the target. 0 = a rigid contact (no spring-back).
  Scalar rest_compliance{0};
  //! ω_c [rad/s]: creep approach (creep_approach.hpp): the stop drops the speed reference it
  //! gives the drive to ω_c before it fires, and fires from the settled creep (eq. 12–16 at ω_c).
  //! 0 = none: the stop commands Drive until it brakes, as without it.
  Scalar creep_speed{0};
  //! a_c [rad/s²]: the rate of the creep reference's drop (a drive tracks its own start ramp's
  //! rate: paper's 25 rad/s²); with its inertia feed-forward J·a_c.
  Scalar creep_deceleration{Scalar(25)};
  //! T_settle [s]: the creep the plan keeps before the command. 50 ms: after the drop's corner the
  //! speed estimate's transient (the observers' ≈ 10 ms) and ε̂'s are over, so eq. 12–16 see the
  //! steady ω_c; at 10 °/s it costs 0.5° of travel.
  Scalar creep_settle_time{Scalar(0.05)};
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
  if (!detail::finite_non_negative(p.rest_compliance) ||
      !detail::spring_back_fits(p.rest_compliance, p.brake_torque + p.coulomb_torque))
    return Status::InvalidRestCompliance;
  // a creep at or below the rest speed would count as stopped
  if (!detail::finite_non_negative(p.creep_speed) ||
      (p.creep_speed > Scalar(0) && !(p.creep_speed > p.rest_speed)))
    return Status::InvalidCreepSpeed;
  if (!detail::finite_positive(p.creep_deceleration)) return Status::InvalidCreepDeceleration;
  if (!detail::finite_non_negative(p.creep_settle_time)) return Status::InvalidCreepSettleTime;
  return Status::Ok;
}

template <class Scalar>
class PredictiveStop {
 public:
  //! Validate and adopt parameters; resets the state machine. Not real-time.
  Status configure(const PredictiveStopParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    if (configured_) {
      precompute();
      const Scalar wc = params_.creep_speed;  // the travel from a command at ω_c (eq. 12–16)
      creep_.configure(wc, params_.creep_deceleration, params_.creep_settle_time,
                       params_.sample_period, std::abs(reach(-wc, Scalar(0))),
                       std::abs(reach(wc, Scalar(0))));
    }
    reset();
    return s;
  }

  //! Back to Driving with the same parameters (e.g. for the next move).
  void reset() noexcept {
    life_.reset();
    average_.reset();
    creep_.reset();
  }

  //! Change the target of a move that has not been stopped yet. Non-finite → fault.
  void set_target(Scalar target) noexcept {
    if (!life_.retarget(target)) return;
    params_.target = target;
    average_.reset();  // a new move: forget the previous move's command instant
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
    const Scalar dir = w > Scalar(0) ? Scalar(1) : (w < Scalar(0) ? Scalar(-1) : Scalar(0));
    // Not approaching (at rest, or moving away while starting): nothing to predict yet.
    if (creep_.enabled()) creep_step(est, move, dir, out);
    if (dir == Scalar(0) || (move != Scalar(0) && dir != move)) return out;
    const Time<Scalar> t = est.time;

    // Rest angle if braking now; at or past the target → too close to stop: brake now.
    const ReachTerms now = reach_terms(w, acc);
    const Scalar stop_now = est.angle + now.travel;
    if (!is_finite(stop_now)) return life_.numeric_fault();
    const Scalar late = dir * (stop_now - params_.target);
    const bool smoothing = params_.fire_time_filter > Scalar(0);
    if (late >= Scalar(0)) {
      // Every return hands back `out` itself, so it is built in place (no copy of a Command).
      if (!smoothing) {
        out = life_.schedule(t, t, stop_now, late);
        return out;
      }
      // The command angle was passed late/|ω| ago (exact at constant ω): average that instant.
      const Time<Scalar> passed = after<Scalar>(t, -late / std::abs(w));
      detail::decide_fire(out, life_, t, average_.update(passed, fire_weight_),
                          params_.sample_period, params_.target, stop_now, late);
      return out;
    }

    // Command angle θ_c = θ_ref − reach(ω) (eq. 13 generalized), reached at the event time of
    // eq. 8–10. Exact when ε = 0 (eq. 15); otherwise ω at the command depends on τ, and
    // g(τ) = θ(τ) + reach(ω(τ)) − θ_ref = 0 is solved from its quadratic model (exact without
    // viscous friction), refined by Newton when it is not exact.
    const Scalar remaining = -late;  // distance left before the command angle [rad], > 0
    if (!is_finite(remaining)) return out;
    const Scalar speed = dir * w;    // |ω| [rad/s]
    const Scalar along = dir * acc;  // ε along the motion [rad/s²]
    // eq. 8–10 for θ_c: with ε opposing the motion, θ_c is never reached when ω² < 2|ε|·remaining.
    if (along < Scalar(0) && speed * speed + Scalar(2) * along * remaining < Scalar(0)) return out;
    Scalar tau = remaining / speed;  // eq. 15 (ε = 0)
    bool exact = acc == Scalar(0);
    if (!exact && !initial_guess(speed, along, remaining, now, tau, exact)) {
      const EventTime<Scalar> first =
          solve_event_time(est.angle, w, acc, params_.target - now.travel);
      if (first.status == Status::NonFiniteMeasurement) return life_.numeric_fault();
      if (first.status == Status::AlreadyPassed) {
        out = life_.schedule(t, t, stop_now, late);
        return out;
      }
      if (first.status != Status::Ok) return out;  // keep driving: the target is not approached
      tau = first.tau;
    }
    if (exact) {
      if ((w + acc * tau) * dir <= Scalar(0)) return out;  // the approach stops before the command
    } else if (!newton(est.angle, w, acc, dir, tau)) {
      return out;  // the approach stops before the command
    }

    // eq. 16: t_cmd = t_c − τ_d (the delay is inside reach())
    const Time<Scalar> fire = after<Scalar>(t, tau);
    detail::decide_fire(out, life_, t, smoothing ? average_.update(fire, fire_weight_) : fire,
                        params_.sample_period, params_.target, stop_now, late);
    return out;
  }

  StopPhase phase() const noexcept { return life_.phase; }
  Status fault_reason() const noexcept { return life_.fault_reason; }
  const PredictiveStopParams<Scalar>& params() const noexcept { return params_; }
  //! This move's creep approach (creep_speed > 0): its plan and reference.
  const CreepApproach<Scalar>& creep() const noexcept { return creep_; }
  //! The brake command of this move came from the settled creep (false: no creep, not fired
  //! yet, or fired before the creep had settled: the move was too short for the plan).
  bool creep_settled() const noexcept {
    return creep_.started() && life_.phase != StopPhase::Driving && creep_.settled(life_.fire_time);
  }

  //! Full-brake deceleration magnitude for motion in direction dir: (T_b + T_c ± T_L)/J.
  Scalar brake_deceleration(Scalar dir) const noexcept {
    return (params_.brake_torque + params_.coulomb_torque + dir * params_.load_torque) /
           params_.inertia;
  }

  //! Signed travel from issuing the command at speed w until rest: dead time (ε kept),
  //! brake lag, then the Coulomb + viscous braking distance (eq. 5/12 as B → 0), less the
  //! spring-back once at rest (rest_compliance).
  Scalar reach(Scalar w, Scalar acc) const noexcept { return reach_terms(w, acc).travel; }

  //! d reach / dω at fixed ε: τ_d + τ_b·a_b/a + |ω_b|/(a + b|ω_b|) (the last term is dΔθ/dω0 of
  //! the Coulomb + viscous distance); −ω/ε when the shaft turns inside the dead time.
  Scalar reach_slope(Scalar w, Scalar acc) const noexcept { return reach_terms(w, acc).slope; }

 private:
  //! Newton refines the quadratic model's root, whose error is of order b·(ε·τ)³/a²: one
  //! iteration reaches float rounding there; the bound only matters for the fallback start.
  static constexpr int kMaxNewtonIterations = 8;
  static constexpr Scalar kNewtonTolerance = Scalar(8) * std::numeric_limits<Scalar>::epsilon();

  //! Constants of reach() for one direction of motion, fixed at configure() so that the hot path
  //! divides only where the speed enters a denominator.
  struct BrakeSide {
    Scalar inv_decel{1};       // 1/a, a = (T_b + T_c ± T_L)/J [s²/rad]
    Scalar half_inv_decel{0};  // 1/(2a) [s²/rad] (eq. 5)
    Scalar viscous_ratio{0};   // b/a [s/rad]: x = b·|ω_b|/a
    Scalar lag_slope{0};       // τ_b·a_b/a [s]
    Scalar lag_offset{0};      // a_b²τ_b²/(2a) − a_b·τ_b² [rad]
    Scalar settle{0};          // spring-back once at rest, C·J·a [rad]
  };

  //! reach(ω, ε) with its first two derivatives in ω at fixed ε (the curvature is that of the
  //! braking distance: the delay and lag terms are linear in ω).
  struct ReachTerms {
    Scalar travel{0};     // signed reach [rad]
    Scalar slope{0};      // d reach/dω [s]
    Scalar curvature{0};  // d² |reach|/dω² [s²/rad]
    Scalar z_rate{0};     // b/(a + b·u) [s/rad]: z = z_rate·Δω (viscous friction only)
    Scalar remainder_scale{0};  // a·b/(a + b·u)³ [s³/rad²] (viscous friction only)
    const BrakeSide* side{nullptr};  // constants of the direction of motion
    bool lag_active{false};
    bool turns{false};    // the shaft stops inside the dead time
  };

  void precompute() noexcept {
    const Scalar td = params_.dead_time;
    half_dead_time_sq_ = Scalar(0.5) * td * td;
    viscous_rate_ = params_.viscous_coefficient / params_.inertia;
    const Scalar a_brake = params_.brake_torque / params_.inertia;
    const Scalar lag = params_.brake_lag;
    for (int k = 0; k < 2; ++k) {
      const Scalar a = brake_deceleration(k == 0 ? Scalar(-1) : Scalar(1));
      const Scalar share = a_brake / a;
      BrakeSide& side = sides_[k];
      side.inv_decel = Scalar(1) / a;
      side.half_inv_decel = Scalar(1) / (Scalar(2) * a);
      side.viscous_ratio = viscous_rate_ / a;
      side.lag_slope = lag * share;
      side.lag_offset = Scalar(0.5) * a_brake * share * lag * lag - a_brake * lag * lag;
      const Scalar held = params_.brake_torque + params_.coulomb_torque +
                          (k == 0 ? -params_.load_torque : params_.load_torque);  // J·a [N·m]
      side.settle = params_.rest_compliance * held;  // <= 0.1 rad: detail::spring_back_fits
    }
    fire_weight_ = params_.sample_period / (params_.fire_time_filter + params_.sample_period);
  }

  __attribute__((always_inline)) ReachTerms reach_terms(Scalar w, Scalar acc) const noexcept {
    ReachTerms r;
    if (!(w > Scalar(0)) && !(w < Scalar(0))) return r;  // at rest (or NaN): no travel
    const bool positive = w > Scalar(0);
    const Scalar dir = positive ? Scalar(1) : Scalar(-1);
    const Scalar td = params_.dead_time;
    const Scalar w_brake = w + acc * td;  // speed when the brake starts to act
    if (w_brake * dir <= Scalar(0)) {
      // The shaft would stop (and turn) inside the dead time: travel to the turning point.
      const Scalar t0 = -w / acc;
      r.travel = travel_during_delay(w, acc, t0);
      r.slope = t0;
      r.turns = true;
      return r;
    }
    const BrakeSide& side = sides_[positive ? 1 : 0];
    r.side = &side;
    const Scalar u = dir * w_brake;  // |ω_b|
    Scalar lag = u * side.lag_slope + side.lag_offset;  // eq. of travel_during_brake_lag
    r.lag_active = lag > Scalar(0);
    if (!r.lag_active) lag = Scalar(0);
    Scalar distance;  // Coulomb + viscous braking distance from u (eq. 5/12 as b → 0)
    if (viscous_rate_ <= Scalar(0)) {
      distance = u * u * side.half_inv_decel;
      r.slope = u * side.inv_decel;
      r.curvature = side.inv_decel;
    } else {
      const Scalar x = u * side.viscous_ratio;
      distance = u * u * side.inv_decel * detail::x_minus_log1p_over_x2(x);
      const Scalar q = Scalar(1) / (Scalar(1) + x);
      r.slope = u * side.inv_decel * q;      // u/(a + b·u)
      r.curvature = side.inv_decel * q * q;  // a/(a + b·u)²
      r.z_rate = side.viscous_ratio * q;
      r.remainder_scale = r.z_rate * r.curvature;
    }
    r.slope += td + (r.lag_active ? side.lag_slope : Scalar(0));
    r.travel = w * td + acc * half_dead_time_sq_ + dir * (lag + distance - side.settle);
    return r;
  }

  //! Root of g(τ) = θ(τ) + reach(ω(τ)) − θ_ref in the frame of the motion (speed > 0,
  //! remaining > 0), with reach expanded around the present speed: with Δ = ε·τ,
  //! g = quad·τ² + lin·τ − remaining + R(Δ), where R is the braking distance's Taylor remainder
  //! beyond second order, −(a/b²)·(ln(1 + z) − z + z²/2), z = b·Δ/(a + b·u) (0 without viscous
  //! friction: then the root is closed-form, eq. 8–10 with the reach of eq. 12). Newton on g in
  //! this form needs no reach() evaluation. exact: the lag and dead-time branches at the
  //! command are those of the present speed, so this g is the step's g.
  __attribute__((always_inline)) bool initial_guess(Scalar speed, Scalar along, Scalar remaining,
                                                    const ReachTerms& now, Scalar& tau,
                                                    bool& exact) const noexcept {
    if (now.turns) return false;
    const Scalar quad = Scalar(0.5) * along * (Scalar(1) + along * now.curvature);
    const Scalar lin = speed + along * now.slope;
    if (!(lin > Scalar(0))) return false;
    const Scalar disc = lin * lin + Scalar(4) * quad * remaining;
    if (!(disc >= Scalar(0))) return false;
    const Scalar root_slope = std::sqrt(disc);  // dg/dτ at the root of the quadratic [rad/s]
    tau = Scalar(2) * remaining / (lin + root_slope);
    if (!is_finite(tau)) return false;
    // R ≈ −(a·b/(a + b·u)³)·Δ³/3: Newton only when that moves the root by more than a rounding.
    const Scalar d0 = along * tau;
    if (std::abs(now.remainder_scale * d0 * d0 * d0) >
        Scalar(3) * std::numeric_limits<Scalar>::epsilon() * (Scalar(1) + tau) * root_slope) {
      for (int iter = 0; iter < kMaxNewtonIterations; ++iter) {
        const Scalar d = along * tau;  // |ω| at the command − |ω| now [rad/s]
        const Scalar z = now.z_rate * d;
        if (!(z > Scalar(-1))) return false;
        const Scalar g = (quad * tau + lin) * tau - remaining -
                         now.remainder_scale * d * d * d * detail::log1p_cubic_remainder(z);
        const Scalar slope =
            Scalar(2) * quad * tau + lin - along * now.remainder_scale * d * d / (Scalar(1) + z);
        if (!(slope > Scalar(0))) return false;
        Scalar next = tau - g / slope;
        if (next < Scalar(0)) next = Scalar(0);
        const Scalar change = std::abs(next - tau);
        tau = next;
        if (change <= kNewtonTolerance * (Scalar(1) + tau)) break;
      }
    }
    const Scalar u_cmd = speed + along * (tau + params_.dead_time);  // |ω_b| at the command
    exact = u_cmd > Scalar(0) &&
            (u_cmd * now.side->lag_slope + now.side->lag_offset > Scalar(0)) == now.lag_active;
    return true;
  }

  //! Newton on g(τ) with reach() itself, for the branches the quadratic model does not cover
  //! (lag or dead-time branch changing before the command). Out of line: rarely taken.
  //! false: the approach stops before the command.
  __attribute__((noinline)) bool newton(Scalar angle, Scalar w, Scalar acc, Scalar dir,
                                        Scalar& tau) const noexcept {
    for (int iter = 0; iter < kMaxNewtonIterations; ++iter) {
      const Scalar w_cmd = w + acc * tau;
      if (w_cmd * dir <= Scalar(0)) return false;
      const ReachTerms cmd = reach_terms(w_cmd, acc);
      const Scalar g =
          angle + w * tau + Scalar(0.5) * acc * tau * tau + cmd.travel - params_.target;
      const Scalar slope = w_cmd + acc * cmd.slope;
      if (slope * dir <= Scalar(0)) break;  // not monotone here: keep the last estimate
      Scalar next = tau - g / slope;
      if (next < Scalar(0)) next = Scalar(0);
      const Scalar change = std::abs(next - tau);
      tau = next;
      if (change <= kNewtonTolerance * (Scalar(1) + tau)) break;
    }
    return true;
  }

  //! The creep approach at a driving sample: start its drop when due (creep_approach.hpp, from
  //! the estimated speed), then command its reference; the command instant is averaged from the
  //! held creep on (a drop's instants are those of a speed that is leaving).
  void creep_step(const Estimate<Scalar>& est, Scalar move, Scalar dir,
                  Command<Scalar>& out) noexcept {
    if (!creep_.started()) {
      if (dir == Scalar(0) || (move != Scalar(0) && dir != move)) return;
      if (!creep_.plan(est.time, dir, dir * (params_.target - est.angle), est.speed, est.speed))
        return;
    }
    creep_.command(est.time, params_.inertia, out);
    if (!creep_.holding(est.time)) average_.reset();
  }

  Scalar acceleration_of(const Estimate<Scalar>& est) const noexcept {
    return params_.use_acceleration ? est.acceleration : Scalar(0);
  }

  PredictiveStopParams<Scalar> params_{};
  detail::StopLifecycle<Scalar> life_{};
  BrakeSide sides_[2]{};           // reach() constants for motion along −θ [0] and +θ [1]
  Scalar half_dead_time_sq_{0};    // ½τ_d² [s²]
  Scalar viscous_rate_{0};         // b = B/J [1/s]
  Scalar fire_weight_{1};          // Ts/(T_f + Ts), weight of the command-instant average
  detail::FireTimeAverage<Scalar> average_{};  // t̄, the averaged command instant
  CreepApproach<Scalar> creep_{};  // creep_speed > 0: the drop to ω_c before the command
  bool configured_{false};
};

}  // namespace predstop
