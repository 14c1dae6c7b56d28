#pragma once
//! \file drive_model.hpp
//! The controller's model of the drive's own speed loop: the start ramp of the speed
//! reference, the PI speed loop with back-EMF feed-forward, saturation at the supply and
//! conditional-integration anti-windup, the motor electrics L di/dt = V − R i − K_e ω and the
//! mechanics J ω̇ = K_t i − B ω − T_c sgn ω − T_L (eq. 1–2) with a constant disturbance
//! acceleration d. Between two samples the voltage is held, so the plant part is linear: its
//! zero-order-hold transition over Ts and over Ts/kSubsteps is precomputed at configure, and one
//! sample of prediction costs a few dozen flops. This is the drive's *belief*; the simulator's
//! sim::SpeedDrive is the true drive and runs the same algorithm.

#include <cmath>

#include <Eigen/Core>

#include "predstop/detail/matrix_exponential.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct DriveModelParams {
  Scalar inertia{Scalar(5e-4)};              //!< J [kg·m²]
  Scalar viscous_coefficient{Scalar(1e-5)};  //!< B [N·m·s/rad]
  Scalar coulomb_torque{Scalar(2e-3)};       //!< T_c while moving [N·m]
  Scalar load_torque{0};                     //!< T_L, along +θ opposing motion [N·m]
  Scalar resistance{Scalar(2)};              //!< R [Ω]
  Scalar inductance{Scalar(5e-4)};           //!< L [H]
  Scalar torque_constant{Scalar(0.02)};      //!< K_t [N·m/A]
  Scalar back_emf{Scalar(0.02)};             //!< K_e [V·s/rad]
  Scalar supply_voltage{Scalar(12)};         //!< the bridge saturates at ±V_s [V]
  Scalar speed_kp{Scalar(1)};                //!< PI proportional gain [V·s/rad]
  Scalar speed_ki{Scalar(5)};                //!< PI integral gain [V/rad]
  Scalar cruise_speed{Scalar(2.4)};          //!< signed cruise speed the ramp heads for [rad/s]
  Scalar start_acceleration{Scalar(25)};     //!< ramp limit of the speed reference [rad/s²]
  Scalar sample_period{Scalar(1e-3)};        //!< Ts of the drive's loop [s]
};

//! Validate a drive model; the Status names the first bad field.
template <class Scalar>
inline Status validate(const DriveModelParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.inertia)) return Status::InvalidInertia;
  if (!detail::finite_non_negative(p.coulomb_torque) ||
      !detail::finite_non_negative(p.viscous_coefficient))
    return Status::InvalidFriction;
  if (!is_finite(p.load_torque)) return Status::InvalidLoadTorque;
  if (!detail::finite_positive(p.resistance)) return Status::InvalidResistance;
  if (!detail::finite_positive(p.inductance)) return Status::InvalidInductance;
  if (!detail::finite_positive(p.torque_constant)) return Status::InvalidTorqueConstant;
  if (!detail::finite_positive(p.back_emf)) return Status::InvalidBackEmf;
  if (!detail::finite_positive(p.supply_voltage)) return Status::InvalidSupplyVoltage;
  if (!detail::finite_non_negative(p.speed_kp) || !detail::finite_non_negative(p.speed_ki))
    return Status::InvalidSpeedGains;
  if (!is_finite(p.cruise_speed) || p.cruise_speed == Scalar(0)) return Status::InvalidCruiseSpeed;
  if (!detail::finite_positive(p.start_acceleration)) return Status::InvalidStartAcceleration;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  return Status::Ok;
}

//! What the drive knows at a sample instant, before its update of that sample.
template <class Scalar>
struct DriveState {
  Scalar angle{0};        //!< θ [rad]
  Scalar speed{0};        //!< ω [rad/s]
  Scalar current{0};      //!< i [A]
  Scalar reference{0};    //!< ramped speed reference of the last update [rad/s]
  Scalar integral{0};     //!< PI integrator [V]
  Scalar disturbance{0};  //!< constant unexplained acceleration d [rad/s²]
};

template <class Scalar>
class DriveModel {
 public:
  //! Sub-steps per sample of the finer transition (to place an instant inside a sample).
  static constexpr int kSubsteps = 8;

  //! Validate, adopt and discretize (zero-order hold over Ts and Ts/kSubsteps). Not real-time.
  Status configure(const DriveModelParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    if (s != Status::Ok) return s;
    feed_forward_ = Scalar(0);
    discretize(params_.sample_period, phi_, gamma_);
    discretize(params_.sample_period / Scalar(kSubsteps), phi_sub_, gamma_sub_);
    // The transitions over j sub-steps (j = 1 … kSubsteps − 1): state_after() jumps there.
    for (int j = 1; j < kSubsteps; ++j)
      discretize(params_.sample_period * Scalar(j) / Scalar(kSubsteps), phi_subs_[j - 1],
                 gamma_subs_[j - 1]);
    return s;
  }

  //! The reference the drive heads for from now on: `cruise` [rad/s] (signed, non-zero) at the
  //! ramp rate `acceleration` [rad/s²], each update with the inertia feed-forward voltage
  //! `feed_forward`·Δr of the reference's step to the next update [V per rad/s] (R·J/(K_t·T_s)
  //! for T_ff = J·Δr/T_s; 0: none, the start ramp's). The creep approach's drop (creep_approach.hpp) is such a ramp. Real-time: the
  //! discretization does not depend on it.
  void set_heading(Scalar cruise, Scalar acceleration, Scalar feed_forward) noexcept {
    params_.cruise_speed = cruise;
    params_.start_acceleration = acceleration;
    feed_forward_ = feed_forward;
  }
  //! The feed-forward of set_heading() [V per rad/s].
  Scalar feed_forward() const noexcept { return feed_forward_; }
  //! The inertia feed-forward of a reference ramp, T_ff = J·Δr/T_s through V = R·T_ff/K_t:
  //! R·J/(K_t·T_s) [V per rad/s] (the creep's drop, creep_approach.hpp).
  Scalar inertia_feed_forward() const noexcept {
    return params_.resistance * params_.inertia / (params_.torque_constant * params_.sample_period);
  }
  //! The feed-forward voltage of an update whose reference is `s.reference` (after its ramp
  //! step): feed_forward()·Δr of the step to the next update [V]. Held (drive_update(s, true)),
  //! the reference stays, so this voltage stays too: a constant input beside the integral.
  Scalar feed_forward_voltage(const DriveState<Scalar>& s) const noexcept {
    if (feed_forward_ == Scalar(0)) return Scalar(0);
    const DriveModelParams<Scalar>& p = params_;
    const Scalar step = p.start_acceleration * p.sample_period;
    const Scalar next = p.cruise_speed - s.reference;
    return feed_forward_ * (next > step ? step : (next < -step ? -step : next));
  }

  //! The drive's update at a sample instant (sim::SpeedDrive::update in Drive mode, or in
  //! SpeedReference mode on a creep's drop): ramp the reference, run the PI on e = ω_ref − ω;
  //! returns the voltage held until the next sample. `held`: the drive repeats the reference it
  //! was given last, with that step's feed-forward (a stop command's dead time: the power stage
  //! keeps executing the last speed reference, sim::SpeedDrive), so the reference does not move.
  //! Out of line: one copy for the stop's two updates a sample, its stepped paths and a speed PI.
  __attribute__((noinline)) Scalar drive_update(DriveState<Scalar>& s,
                                                bool held = false) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    const Scalar step = p.start_acceleration * p.sample_period;
    const Scalar gap = p.cruise_speed - s.reference;
    if (!held) s.reference += gap > step ? step : (gap < -step ? -step : gap);
    const Scalar error = s.reference - s.speed;
    const Scalar unsaturated =
        p.back_emf * s.reference + p.speed_kp * error + s.integral + feed_forward_voltage(s);
    const Scalar vs = p.supply_voltage;
    const bool pushing_out =
        (unsaturated > vs && error > Scalar(0)) || (unsaturated < -vs && error < Scalar(0));
    if (!pushing_out) s.integral = saturate(s.integral + p.speed_ki * error * p.sample_period);
    return saturate(unsaturated);
  }

  //! The plant over one whole sample with the voltage v held [V].
  void propagate_sample(DriveState<Scalar>& s, Scalar v) const noexcept {
    propagate(s, v, phi_, gamma_);
  }
  //! The plant over Ts/kSubsteps with the voltage v held [V].
  void propagate_substep(DriveState<Scalar>& s, Scalar v) const noexcept {
    propagate(s, v, phi_sub_, gamma_sub_);
  }

  //! The ends of the sub-step an offset falls in (state_after()), kept by a caller that asks
  //! for several offsets after the same state and voltage (a root search inside a sample), so
  //! that offsets in the same sub-step propagate once. Valid for that one state and voltage
  //! (forget() before the next).
  struct SubstepSpan {
    int substeps{-1};    // n whole sub-steps to `start` (< 0: none yet)
    bool ended{false};   // `end` and the accelerations hold
    Scalar start[3]{}, end[3]{};  // (θ, ω, i) after n and n + 1 sub-steps
    Scalar start_acceleration{0}, end_acceleration{0};  // ω̇ there [rad/s²]
    void forget() noexcept { substeps = -1; }
  };

  //! The state `offset` (in [0, Ts]) after `s` with v held: whole sub-steps, then cubic Hermite
  //! interpolation of θ (from θ, ω) and ω (from ω, ω̇) inside the last sub-step.
  DriveState<Scalar> state_after(const DriveState<Scalar>& s, Scalar v, Scalar offset) const noexcept {
    SubstepSpan span;
    return state_after(s, v, offset, span);
  }

  //! The same, the sub-step's ends taken from `span` when the offset falls in the sub-step of
  //! its last call (with the same `s` and `v`), and kept there otherwise: the same numbers.
  DriveState<Scalar> state_after(const DriveState<Scalar>& s, Scalar v, Scalar offset,
                                 SubstepSpan& span) const noexcept {
    // Nothing to propagate (also when Ts/8 underflows to 0 for a subnormal Ts, where the loop
    // below would take substeps for a zero offset).
    if (!(offset > Scalar(0))) return s;
    const Scalar h = params_.sample_period / Scalar(kSubsteps);
    // Whole sub-steps in one jump (the transition over j·Ts/kSubsteps, precomputed), at most
    // kSubsteps of them (a whole sample). offset/h > 0: the truncation is ⌊offset/h⌋ (no
    // libm floor call on the hot path).
    const Scalar whole = offset / h;
    int n = whole < Scalar(kSubsteps) ? static_cast<int>(whole) : kSubsteps;
    Scalar rest = offset - static_cast<Scalar>(n) * h;
    if (rest < Scalar(0) && n > 0) {  // offset/h rounded up to a whole number
      --n;
      rest += h;
    }
    DriveState<Scalar> from = s;
    if (span.substeps != n) {  // n >= 0: a forgotten span (-1) never matches
      if (n == kSubsteps) {
        propagate_sample(from, v);
      } else if (n > 0) {
        propagate(from, v, phi_subs_[n - 1], gamma_subs_[n - 1]);
      }
      span.substeps = n;
      span.ended = false;
      span.start[0] = from.angle;
      span.start[1] = from.speed;
      span.start[2] = from.current;
    } else {
      from.angle = span.start[0];
      from.speed = span.start[1];
      from.current = span.start[2];
    }
    if (rest <= Scalar(0)) return from;
    DriveState<Scalar> next = from;
    if (!span.ended) {
      propagate_substep(next, v);
      span.ended = true;
      span.end[0] = next.angle;
      span.end[1] = next.speed;
      span.end[2] = next.current;
      span.start_acceleration = acceleration(from);
      span.end_acceleration = acceleration(next);
    } else {
      next.angle = span.end[0];
      next.speed = span.end[1];
      next.current = span.end[2];
    }
    const Scalar u = rest / h;
    const Scalar h00 = (Scalar(1) + Scalar(2) * u) * (Scalar(1) - u) * (Scalar(1) - u);
    const Scalar h10 = u * (Scalar(1) - u) * (Scalar(1) - u);
    const Scalar h01 = u * u * (Scalar(3) - Scalar(2) * u);
    const Scalar h11 = u * u * (u - Scalar(1));
    DriveState<Scalar> out = from;
    out.angle = h00 * from.angle + h10 * h * from.speed + h01 * next.angle + h11 * h * next.speed;
    out.speed = h00 * from.speed + h10 * h * span.start_acceleration + h01 * next.speed +
                h11 * h * span.end_acceleration;
    out.current = from.current + u * (next.current - from.current);
    return out;
  }

  //! ω̇ of the model at a state [rad/s²] (eq. 1 with the motor torque K_t i).
  Scalar acceleration(const DriveState<Scalar>& s) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    return (p.torque_constant * s.current - p.viscous_coefficient * s.speed -
            p.coulomb_torque * sign(s.speed) - p.load_torque) /
               p.inertia +
           s.disturbance;
  }

  //! The closed loop over one sample while the bridge does not saturate (|V| <= V_s, the PI's
  //! integrator inside ±V_s) and ω keeps its sign: with y = (θ, ω, i, I) before the drive's
  //! update, r' the reference of that update and a_ext = d − (T_c sgn ω + T_L)/J,
  //!   y⁺ = A y + b r' + c a_ext,
  //! V = (K_e + k_p) r' − k_p ω + I and I⁺ = I + k_i T_s (r' − ω) (drive_update()), then the
  //! zero-order-hold transition of (θ, ω, i) (propagate_sample()). Exactly drive_update() then
  //! propagate_sample() in that regime (up to rounding).
  void closed_loop(Eigen::Matrix<Scalar, 4, 4>& a, Eigen::Matrix<Scalar, 4, 1>& b,
                   Eigen::Matrix<Scalar, 4, 1>& c) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    const Scalar kts = p.speed_ki * p.sample_period;
    a.setZero();
    a.template block<3, 3>(0, 0) = phi_;
    a.template block<3, 1>(0, 1) -= p.speed_kp * gamma_.col(0);  // V's −k_p ω
    a.template block<3, 1>(0, 3) = gamma_.col(0);                // V's I
    a(3, 1) = -kts;
    a(3, 3) = Scalar(1);
    b.template head<3>() = (p.back_emf + p.speed_kp) * gamma_.col(0);
    b(3) = kts;
    c.template head<3>() = gamma_.col(1);
    c(3) = Scalar(0);
  }

  const DriveModelParams<Scalar>& params() const noexcept { return params_; }
  bool configured() const noexcept { return configured_; }

 private:
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;
  using Matrix32 = Eigen::Matrix<Scalar, 3, 2>;

  Scalar saturate(Scalar v) const noexcept {
    const Scalar vs = params_.supply_voltage;
    return v > vs ? vs : (v < -vs ? -vs : v);
  }

  //! x = (θ, ω, i), u = (V, a_ext): ẋ = A x + B u with a_ext = d − (T_c sgn ω + T_L)/J, held.
  void discretize(Scalar h, Matrix3& phi, Matrix32& gamma) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    Eigen::Matrix<Scalar, 5, 5> m = Eigen::Matrix<Scalar, 5, 5>::Zero();
    m(0, 1) = Scalar(1);
    m(1, 1) = -p.viscous_coefficient / p.inertia;
    m(1, 2) = p.torque_constant / p.inertia;
    m(2, 1) = -p.back_emf / p.inductance;
    m(2, 2) = -p.resistance / p.inductance;
    m(1, 4) = Scalar(1);
    m(2, 3) = Scalar(1) / p.inductance;
    const Eigen::Matrix<Scalar, 5, 5> e = detail::matrix_exponential<Scalar, 5>(m * h);
    phi = e.template block<3, 3>(0, 0);
    gamma = e.template block<3, 2>(0, 3);
  }

  void propagate(DriveState<Scalar>& s, Scalar v, const Matrix3& phi,
                 const Matrix32& gamma) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    const Scalar external =
        s.disturbance - (p.coulomb_torque * sign(s.speed) + p.load_torque) / p.inertia;
    const Eigen::Matrix<Scalar, 3, 1> x(s.angle, s.speed, s.current);
    const Eigen::Matrix<Scalar, 2, 1> u(v, external);
    const Eigen::Matrix<Scalar, 3, 1> next = phi * x + gamma * u;
    s.angle = next(0);
    s.speed = next(1);
    s.current = next(2);
  }

  DriveModelParams<Scalar> params_{};
  Scalar feed_forward_{0};  // set_heading() [V per rad/s]
  Matrix3 phi_{Matrix3::Identity()};
  Matrix32 gamma_{Matrix32::Zero()};
  Matrix3 phi_sub_{Matrix3::Identity()};
  Matrix32 gamma_sub_{Matrix32::Zero()};
  Matrix3 phi_subs_[kSubsteps - 1]{};   // over j·Ts/kSubsteps, j = 1 … kSubsteps − 1
  Matrix32 gamma_subs_[kSubsteps - 1]{};
  bool configured_{false};
};

}  // namespace predstop
