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
  return speed * speed / (Scalar(2) * std::abs(deceleration));
}

//! Time to stop under a constant deceleration: ω / |ε| [s].
template <class Scalar>
inline Scalar stop_time_constant(Scalar speed, Scalar deceleration) noexcept {
  return std::abs(speed) / std::abs(deceleration);
}

namespace detail {
//! x − ln(1 + x) without cancellation for small |x| (x > −1).
template <class Scalar>
inline Scalar x_minus_log1p(Scalar x) noexcept {
  if (std::abs(x) < Scalar(0.05)) {
    // Alternating series Σ_{n>=2} (−1)^n xⁿ/n, summed until a term no longer changes the sum
    // (at most 16 terms: < 1e-20 relative at |x| = 0.05); stopping early also keeps the powers
    // of x out of the subnormal range.
    const Scalar negligible = std::numeric_limits<Scalar>::epsilon() * Scalar(0.25);
    Scalar term = x * x;  // (−x)ⁿ up to sign, n = 2
    Scalar sum = term / Scalar(2);
    for (int n = 3; n < 18; ++n) {
      term *= -x;
      const Scalar add = term / Scalar(n);
      sum += add;
      if (std::abs(add) <= negligible * std::abs(sum)) break;
    }
    return sum;
  }
  return x - std::log1p(x);
}
//! (x − ln(1 + x)) / x² (x > −1), stable as x → 0: for |x| < 0.05 the series
//! Σ_{n>=2} (−x)^(n−2)/n by Horner with a fixed number of terms (6 in float, 13 in double: the
//! first omitted term is below a quarter ulp of the sum), so no division and no loop exit test.
template <class Scalar>
inline Scalar x_minus_log1p_over_x2(Scalar x) noexcept {
  if (std::abs(x) < Scalar(0.05)) {
    const Scalar y = -x;
    auto c = [](int n) constexpr { return Scalar(1) / Scalar(n); };
    Scalar sum = c(7);
    if constexpr (sizeof(Scalar) > 4) {
      sum = c(7) + y * (c(8) + y * (c(9) + y * (c(10) + y * (c(11) + y * (c(12) + y * (c(13) +
            y * c(14)))))));
    }
    sum = c(2) + y * (c(3) + y * (c(4) + y * (c(5) + y * (c(6) + y * sum))));
    return sum;
  }
  return (x - std::log1p(x)) / (x * x);
}
//! (ln(1 + z) − z + z²/2) / z³ (z > −1), stable as z → 0: for |z| < 0.05 the series
//! Σ_{n>=3} (−1)^(n+1) z^(n−3)/n by Horner with a fixed number of terms, as above.
template <class Scalar>
inline Scalar log1p_cubic_remainder(Scalar z) noexcept {
  if (std::abs(z) < Scalar(0.05)) {
    const Scalar y = -z;
    auto c = [](int n) constexpr { return Scalar(1) / Scalar(n); };
    Scalar sum = c(8);
    if constexpr (sizeof(Scalar) > 4) {
      sum = c(8) + y * (c(9) + y * (c(10) + y * (c(11) + y * (c(12) + y * (c(13) + y * (c(14) +
            y * c(15)))))));
    }
    sum = c(3) + y * (c(4) + y * (c(5) + y * (c(6) + y * (c(7) + y * sum))));
    return sum;
  }
  return (std::log1p(z) - z + Scalar(0.5) * z * z) / (z * z * z);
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
  const Scalar x = b * w / a;
  // Δθ = (a/b²)(x − ln(1+x)), rewritten as (w²/a)·(x − ln(1+x))/x² to stay finite as b → 0.
  return w * w / a * detail::x_minus_log1p(x) / (x * x);
}

//! Time to rest for ω̇ = −(a + b ω) from ω0 >= 0: (1/b)·ln(1 + b ω0 / a) [s] (→ ω0/a as b → 0).
template <class Scalar>
inline Scalar stop_time_coulomb_viscous(Scalar speed, Scalar a, Scalar b) noexcept {
  const Scalar w = std::abs(speed);
  if (b <= Scalar(0)) return w / a;
  return w / a * detail::log1p_over_x(b * w / a);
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
