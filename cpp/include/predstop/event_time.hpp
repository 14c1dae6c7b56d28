#pragma once
//! \file event_time.hpp
//! Event-time estimation (paper eq. 6–10): with a locally constant acceleration ε,
//! θ(t+τ) = θ + ωτ + ½ετ² (eq. 8); the target is reached at the smallest τ >= 0 solving
//! θ(t+τ) = θ_ref (eq. 9), and t_e = t + τ_e (eq. 10).

#include <cmath>
#include <limits>

#include "predstop/types.hpp"

namespace predstop {

//! Outcome of an event-time solve.
template <class Scalar>
struct EventTime {
  Status status{Status::NotReached};  //!< Ok, NotReached or AlreadyPassed
  Scalar tau{std::numeric_limits<Scalar>::infinity()};  //!< τ_e [s], +inf unless Ok
};

//! Smallest τ >= 0 with angle + speed·τ + ½·acceleration·τ² = target (eq. 8–9).
//! Numerically stable (no cancellation as ε → 0 or ω → 0), either direction of motion.
//! Status::NotReached when there is no such τ and the target lies ahead (the motion stops or
//! turns back first); Status::AlreadyPassed when there is none and the target lies behind.
template <class Scalar>
inline EventTime<Scalar> solve_event_time(Scalar angle, Scalar speed, Scalar acceleration,
                                          Scalar target) noexcept {
  EventTime<Scalar> out;
  const Scalar e = target - angle;  // eq. 6: e(t) = θ_ref − θ(t)
  if (!is_finite(e) || !is_finite(speed) || !is_finite(acceleration)) {
    out.status = Status::NonFiniteMeasurement;
    return out;
  }
  if (e == Scalar(0)) {
    out.status = Status::Ok;
    out.tau = Scalar(0);
    return out;
  }
  // Roots of ½ε τ² + ω τ − e = 0. Stable pair: q = −½(ω + sgn(ω)√D), τ1 = q/(ε/2), τ2 = −e/q,
  // D = ω² + 2εe. For ε = 0 only τ2 = e/ω exists.
  Scalar best = std::numeric_limits<Scalar>::infinity();
  auto consider = [&best](Scalar r) {
    if (is_finite(r) && r >= Scalar(0) && r < best) best = r;
  };
  if (acceleration == Scalar(0)) {
    if (speed != Scalar(0)) consider(e / speed);
  } else {
    // D and q in units of m = max(|ω|, √|ε|·√|e|), so that ω² and ε·e cannot overflow (ω beyond
    // 1.3e154 in double used to give D = Inf and τ = 0): D/m² <= 3, q = m·q_m.
    const Scalar cross = std::sqrt(std::abs(acceleration)) * std::sqrt(std::abs(e));
    const Scalar m = std::abs(speed) > cross ? std::abs(speed) : cross;
    const Scalar ws = speed / m;
    const Scalar cs = cross / m;
    const Scalar disc = ws * ws + Scalar(2) * sign(acceleration * sign(e)) * cs * cs;
    if (disc >= Scalar(0)) {
      const Scalar root = std::sqrt(disc);
      const Scalar qm = Scalar(-0.5) * (ws + (speed >= Scalar(0) ? root : -root));
      if (qm != Scalar(0)) {
        consider(Scalar(2) * qm / acceleration * m);  // τ1 = q/(ε/2)
        consider(-(e / m) / qm);                       // τ2 = −e/q
      } else {
        // ω = 0 and D = 0 would need e = 0, handled above; here ω = 0, D > 0 cannot give q = 0.
        consider(std::sqrt(Scalar(2) * e / acceleration));
      }
    }
  }
  if (is_finite(best)) {
    out.status = Status::Ok;
    out.tau = best;
    return out;
  }
  // No non-negative root: classify by where the target lies relative to the motion.
  const Scalar heading = speed != Scalar(0) ? speed : acceleration;
  out.status = (heading * e < Scalar(0)) ? Status::AlreadyPassed : Status::NotReached;
  return out;
}

}  // namespace predstop
