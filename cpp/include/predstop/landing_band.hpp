#pragma once
//! \file landing_band.hpp
//! The per-stop confidence band: at the command, the σ of the stop's own landing error, by first-
//! order propagation of what the stop is unsure of through its prediction of the rest angle
//! θ_rest = θ + reach(ω) (eq. 12–16 generalized, predictive_stop.hpp; the drive-aware stop's
//! θ_a + reach_b(ω_a), drive_aware_stop.hpp):
//!   σ² = sᵀ·P_est·s                      the estimate (θ̂, ω̂), s = (∂θ_rest/∂θ, ∂θ_rest/∂ω)
//!      + gᵀ·Σ_model·g                   the braking model (a, τ_d, τ_b), g its ∂θ_rest
//!      + (s_d·σ_d)²                     an acceleration the prediction does not explain,
//!                                       carried through the dead time
//!      + (s_τd·σ_τd)² + (s_a·a·σ_a/a)² + (s_τb·σ_τb)²   the stop-to-stop actuation scatter
//! with s_τd = ∂θ_rest/∂τ_d ≈ |ω_b| (the speed when the brake acts), s_a·a = −D (eq. 5: the
//! braking distance D ∝ 1/a; with viscous friction B·ω ≪ a, nearly so) and s_τb = ∂Δθ_lag/∂τ_b (travel_during_brake_lag). The terms are
//! independent: their variances add. First order: a spread that changes the slope within itself
//! (σ_a/a of tens of %) is not covered; nor anything the inputs do not state (a systematic angle
//! error, a wrong model the learner has not seen). Allocation-free, float-safe, noexcept; NaN
//! when an input is NaN (no band), never a crash.

#include <Eigen/Core>
#include <cmath>
#include <limits>

#include "predstop/drive_aware_stop.hpp"
#include "predstop/estimate_covariance.hpp"
#include "predstop/kinematics.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! What the stop believes of its actuation's stop-to-stop scatter (1σ).
template <class Scalar>
struct ActuationSpread {
  Scalar dead_time_std{0};         //!< σ_τd of the dead time [s]
  Scalar deceleration_rel_std{0};  //!< σ_a/a of the braking deceleration [1]
  Scalar brake_lag_std{0};         //!< σ_τb of the brake lag [s]
};

//! ∂θ_rest of the predicted rest angle at the command, along the motion (+: further along).
template <class Scalar>
struct LandingSensitivity {
  Scalar angle{1};         //!< ∂θ_rest/∂θ̂ [1]
  Scalar speed{0};         //!< ∂θ_rest/∂ω̂ [s]
  Scalar disturbance{0};   //!< ∂θ_rest/∂ε through the dead time, ½τ_d² + τ_d·∂reach_b/∂ω [s²]
  Scalar deceleration{0};  //!< ∂θ_rest/∂a, −D/a [rad/(rad/s²)]
  //! ∂θ_rest/∂ln a = a·∂θ_rest/∂a: −D and the brake lag's share [rad]
  Scalar relative_deceleration{0};
  Scalar dead_time{0};     //!< ∂θ_rest/∂τ_d [rad/s]
  Scalar brake_lag{0};     //!< ∂θ_rest/∂τ_b [rad/s]
};

//! What the stop is unsure of at the command.
template <class Scalar>
struct LandingUncertainty {
  EstimateCovariance<Scalar> estimate{};  //!< of (θ̂, ω̂) (estimate_covariance.hpp)
  //! of the braking model (a [rad/s²], τ_d [s], τ_b [s]), e.g. BrakingLearner::covariance()
  Eigen::Matrix<Scalar, 3, 3> model{Eigen::Matrix<Scalar, 3, 3>::Zero()};
  Scalar disturbance_std{0};  //!< σ of an unexplained acceleration through the dead time [rad/s²]
  ActuationSpread<Scalar> spread{};
};

//! The sensitivities of a constant-speed predictive stop commanded at speed w and acceleration
//! acc (as its reach() takes them: acc = 0 unless use_acceleration). At rest (w = 0): only
//! ∂θ_rest/∂θ̂ = 1. A shaft that would turn inside the dead time has no brake sensitivities.
template <class Scalar>
inline LandingSensitivity<Scalar> landing_sensitivity(const PredictiveStop<Scalar>& stop, Scalar w,
                                                      Scalar acc) noexcept {
  LandingSensitivity<Scalar> s;
  if (std::isnan(w) || std::isnan(acc)) {
    s.angle = s.speed = w + acc;  // NaN: no band
    return s;
  }
  if (!(w > Scalar(0)) && !(w < Scalar(0))) return s;
  const PredictiveStopParams<Scalar>& p = stop.params();
  const Scalar dir = w > Scalar(0) ? Scalar(1) : Scalar(-1);
  const Scalar td = p.dead_time;
  s.speed = stop.reach_slope(w, acc);
  const Scalar u = dir * (w + acc * td);  // |ω_b| when the brake acts
  const Scalar after = s.speed - td;      // ∂(lag + braking distance)/∂|ω_b| [s]
  s.disturbance = Scalar(0.5) * td * td;
  if (!(u > Scalar(0))) return s;  // turns inside the dead time: rest at the turning point
  s.disturbance += td * after;
  s.dead_time = u + dir * acc * after;
  const Scalar a = stop.brake_deceleration(dir);
  const Scalar b = p.viscous_coefficient / p.inertia;
  s.relative_deceleration = -braking_distance_coulomb_viscous(u, a, b);  // eq. 5: D ∝ 1/a
  const Scalar a_brake = p.brake_torque / p.inertia;
  const Scalar lag = p.brake_lag;
  if (travel_during_brake_lag(u, a_brake, a, lag) > Scalar(0)) {
    const Scalar share = a_brake / a;
    // ∂/∂τ_b of Δθ_lag = u·τ_b·a_b/a + a_b²τ_b²/(2a) − a_b·τ_b², and its ∂/∂ln a at a fixed
    // share a_b/a: a_b·τ_b²·(a_b/(2a) − 1)
    s.brake_lag = u * share + a_brake * lag * (share - Scalar(2));
    s.relative_deceleration += a_brake * lag * lag * (Scalar(0.5) * share - Scalar(1));
  }
  s.deceleration = s.relative_deceleration / a;
  return s;
}

//! The sensitivities of the drive-aware stop at its last prediction: the braking part from the
//! onset speed ω_a + kick (DriveAwareStop::braking()), the estimate's speed error carried through
//! the dead time as the stop's open loop would (∂ω_a/∂ω̂ = 1), the travel during an extra dead
//! time at the onset speed. NaN before the stop's first prediction.
template <class Scalar>
inline LandingSensitivity<Scalar> landing_sensitivity(const DriveAwareStop<Scalar>& stop) noexcept {
  const Scalar onset = stop.onset_speed();
  LandingSensitivity<Scalar> s = landing_sensitivity(stop.braking(), onset + stop.onset_kick(),
                                                     Scalar(0));
  const Scalar td = stop.params().stop.dead_time;
  const Scalar after = s.speed;  // ∂reach_b/∂ω_a [s]
  s.speed = td + after;
  s.disturbance = Scalar(0.5) * td * td + td * after;
  if (s.dead_time > Scalar(0)) s.dead_time = std::abs(onset);  // the kick comes after the cut-off
  return s;
}

//! σ of the landing [rad] (the file comment's sum), >= 0; NaN when an input is NaN.
template <class Scalar>
inline Scalar landing_error_std(const LandingSensitivity<Scalar>& s,
                                const LandingUncertainty<Scalar>& u) noexcept {
  const EstimateCovariance<Scalar>& e = u.estimate;
  Scalar var = s.angle * s.angle * e.angle + Scalar(2) * s.angle * s.speed * e.angle_speed +
               s.speed * s.speed * e.speed;
  const Eigen::Matrix<Scalar, 3, 1> g(s.deceleration, s.dead_time, s.brake_lag);
  var += g.dot(u.model * g);
  const Scalar d = s.disturbance * u.disturbance_std;
  const Scalar dead = s.dead_time * u.spread.dead_time_std;
  const Scalar decel = s.relative_deceleration * u.spread.deceleration_rel_std;
  const Scalar lag = s.brake_lag * u.spread.brake_lag_std;
  var += d * d + dead * dead + decel * decel + lag * lag;
  if (var < Scalar(0)) var = Scalar(0);  // rounding of a nearly singular P
  return std::sqrt(var);
}

//! The highest creep speed ω_c <= max_speed [rad/s] at which a brake stop fired from a settled
//! creep lands within ±tolerance at z·σ (z = 2.576: 99 %), with the band's scatter terms at that
//! speed (landing_error_std, eq. 5's D = ω²/2a at a settled creep, no drive transient):
//!   σ²(ω) = σ_0² + ω²·(σ_τd² + (s·σ_τb)²) + (ω²/(2a))²·(σ_a/a)²,
//! σ_0 the speed-independent share (the estimate's), s = a_b/a the brake's share of the braking
//! deceleration a [rad/s²]. Solved for ω² in the cancellation-free form 2R/(A + √(A² + 4BR)),
//! R = (tolerance/z)² − σ_0². 0 when even ω → 0 does not fit (R <= 0); max_speed when the scatter
//! is nil; NaN when an input is NaN or not positive where it must be.
template <class Scalar>
inline Scalar creep_speed_for(Scalar tolerance, Scalar z, Scalar floor_std,
                              const ActuationSpread<Scalar>& spread, Scalar deceleration,
                              Scalar brake_share, Scalar max_speed) noexcept {
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  if (!(tolerance >= Scalar(0)) || !(z > Scalar(0)) || !(floor_std >= Scalar(0)) ||
      !(deceleration > Scalar(0)) || !(brake_share >= Scalar(0)) || !(max_speed >= Scalar(0)) ||
      !(spread.dead_time_std >= Scalar(0)) || !(spread.deceleration_rel_std >= Scalar(0)) ||
      !(spread.brake_lag_std >= Scalar(0)))
    return nan;
  const Scalar allowed = tolerance / z;
  const Scalar r = allowed * allowed - floor_std * floor_std;
  if (!(r > Scalar(0))) return Scalar(0);
  const Scalar lag = brake_share * spread.brake_lag_std;
  const Scalar a = spread.dead_time_std * spread.dead_time_std + lag * lag;
  const Scalar q = spread.deceleration_rel_std / (Scalar(2) * deceleration);
  const Scalar b = q * q;
  const Scalar denominator = a + std::sqrt(a * a + Scalar(4) * b * r);
  if (!(denominator > Scalar(0))) return max_speed;  // no scatter: any speed fits
  const Scalar speed = std::sqrt(Scalar(2) * r / denominator);
  return speed < max_speed ? speed : max_speed;
}

}  // namespace predstop
