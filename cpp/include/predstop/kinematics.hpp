#pragma once
//! \file kinematics.hpp
//! Braking kinematics of a rotating shaft (paper eq. 4, 5, 12 and the friction-aware extension).
//! All functions take speed magnitudes and return magnitudes (distances >= 0); callers apply the
//! direction of motion.

#include <cmath>
#include <limits>

namespace predstop {

//! Kinetic energy ½ J ω² [J] (eq. 4).
template <class Scalar>
constexpr Scalar kinetic_energy(Scalar inertia, Scalar speed) noexcept {
  return Scalar(0.5) * inertia * speed * speed;
}

//! Braking distance under a constant deceleration: Δθ = ω² / (2|ε|) [rad] (eq. 5, 12).
template <class Scalar>
inline Scalar braking_distance_constant(Scalar speed, Scalar deceleration) noexcept {
  // As q² with q = ω/√(2|ε|): q over- or underflows only when q² does (ω² alone overflows
  // above 1.3e154 in double; ω²/(2|ε|) may still be a normal number).
  const Scalar q = std::abs(speed) /
                   (std::sqrt(Scalar(2)) * std::sqrt(std::abs(deceleration)));
  return q * q;
}

//! Time to stop under a constant deceleration: ω / |ε| [s].
template <class Scalar>
inline Scalar stop_time_constant(Scalar speed, Scalar deceleration) noexcept {
  return std::abs(speed) / std::abs(deceleration);
}

namespace detail {
//! (x − ln(1 + x)) / x² = Σ_{n>=2} (−x)^(n−2)/n for small |x|, finite down to x = 0 (x > −1):
//! computing x − ln(1 + x) first and dividing by x² is 0/0 once x² underflows (x < ~1e-154 in
//! double, ~1e-19 in float). At most 16 terms (< 1e-20 relative at |x| = 0.05).
template <class Scalar>
inline Scalar x_minus_log1p_over_x2(Scalar x) noexcept {
  if (std::abs(x) < Scalar(0.05)) {
    const Scalar negligible = std::numeric_limits<Scalar>::epsilon() * Scalar(0.25);
    Scalar term = Scalar(1);  // (−x)^(n−2), n = 2
    Scalar sum = Scalar(0.5);
    for (int n = 3; n < 18; ++n) {
      term *= -x;
      const Scalar add = term / Scalar(n);
      sum += add;
      if (std::abs(add) <= negligible * sum) break;
    }
    return sum;
  }
  return (x - std::log1p(x)) / (x * x);
}
//! b·ω/a (a > 0) without a spurious overflow or underflow of an intermediate product.
template <class Scalar>
inline Scalar ratio_product(Scalar b, Scalar w, Scalar a) noexcept {
  const Scalar r = w / a;
  if (std::isnormal(r) || w == Scalar(0)) return b * r;
  const Scalar p = b * w;
  if (std::isnormal(p)) return p / a;
  return (b / a) * w;
}
//! ln(1 + x) / x, stable as x → 0.
template <class Scalar>
inline Scalar log1p_over_x(Scalar x) noexcept {
  if (std::abs(x) < Scalar(1e-4)) return Scalar(1) - x / Scalar(2) + x * x / Scalar(3);
  return std::log1p(x) / x;
}
}  // namespace detail

//! Exact braking distance for ω̇ = −(a + b ω) from speed ω0 >= 0 to rest [rad]:
//! Δθ = ω0/b − (a/b²)·ln(1 + b ω0 / a), with a = (T_b + T_c)/J [rad/s²], b = B/J [1/s].
//! Tends to ω0²/(2a) as b → 0 (eq. 5); evaluated without cancellation for small b ω0 / a.
template <class Scalar>
inline Scalar braking_distance_coulomb_viscous(Scalar speed, Scalar a, Scalar b) noexcept {
  const Scalar w = std::abs(speed);
  if (b <= Scalar(0)) return braking_distance_constant(w, a);
  const Scalar x = detail::ratio_product(b, w, a);
  // Δθ = (a/b²)(x − ln(1+x)), rewritten as (w²/a)·(x − ln(1+x))/x² to stay finite as b → 0
  // and as ω → 0 (the quotient is evaluated as one series, never as 0/0).
  // For x > 1 the form (ω/b)·(1 − ln(1+x)/x) has no cancellation and no ω² to overflow.
  if (x > Scalar(1))
    return w / b * (Scalar(1) - (std::isfinite(x) ? std::log1p(x) / x : Scalar(0)));
  return braking_distance_constant(w, a) * Scalar(2) * detail::x_minus_log1p_over_x2(x);
}

//! Time to rest for ω̇ = −(a + b ω) from ω0 >= 0: (1/b)·ln(1 + b ω0 / a) [s] (→ ω0/a as b → 0).
template <class Scalar>
inline Scalar stop_time_coulomb_viscous(Scalar speed, Scalar a, Scalar b) noexcept {
  const Scalar w = std::abs(speed);
  if (b <= Scalar(0)) return w / a;
  const Scalar x = detail::ratio_product(b, w, a);
  if (!(x > Scalar(1))) return w / a * detail::log1p_over_x(x);
  // ln(1 + x)/b; when b·ω/a overflows (x > 1.8e308), ln(1 + x) = ln b + ln ω − ln a.
  const Scalar l = std::isfinite(x) ? std::log1p(x) : std::log(b) + std::log(w) - std::log(a);
  return l / b;
}

//! Travel during a dead time τ_d at speed ω and acceleration α: ω τ_d + ½ α τ_d² [rad] (signed).
template <class Scalar>
constexpr Scalar travel_during_delay(Scalar speed, Scalar acceleration, Scalar delay) noexcept {
  return speed * delay + Scalar(0.5) * acceleration * delay * delay;
}

//! Extra travel caused by a first-order brake lag τ_b compared with an instantaneous brake, from
//! speed magnitude ω, when the deceleration is a = a_c + a_b(1 − e^{−t/τ_b}): the brake's part a_b
//! lags, the rest a_c (friction, load) acts at once. Stopping at t_s ≈ (ω + a_b τ_b)/a gives
//! Δθ_lag = ω τ_b a_b/a + a_b² τ_b²/(2a) − a_b τ_b²   (→ ω τ_b − ½ a τ_b² when a_c = 0) [rad].
//! Exact once the stop lasts several τ_b (the residual is of order a_b τ_b² e^{−t_s/τ_b}).
template <class Scalar>
inline Scalar travel_during_brake_lag(Scalar speed, Scalar a_brake, Scalar a_total,
                                      Scalar lag) noexcept {
  const Scalar w = std::abs(speed);
  const Scalar share = a_brake / a_total;
  const Scalar extra =
      w * lag * share + Scalar(0.5) * a_brake * share * lag * lag - a_brake * lag * lag;
  return extra > Scalar(0) ? extra : Scalar(0);
}

}  // namespace predstop
