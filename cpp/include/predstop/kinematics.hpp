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
//! b·ω/a (a > 0) without a spurious overflow or underflow of an intermediate product.
template <class Scalar>
inline Scalar ratio_product(Scalar b, Scalar w, Scalar a) noexcept {
  const Scalar r = w / a;
  if (std::isnormal(r) || w == Scalar(0)) return b * r;
  const Scalar p = b * w;
  if (std::isnormal(p)) return p / a;
  return (b / a) * w;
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

namespace detail {

//! e^{−v/τ_b} − 1 of the lagged brake transient's travel terms (0 without a lag) [1].
template <class Scalar>
inline Scalar lag_expm1(Scalar lag, Scalar v) noexcept {
  return lag > Scalar(0) ? std::expm1(-v / lag) : Scalar(0);
}

//! The lagged brake transient's travel at v <= its rest instant, from speed magnitude w, with
//! em1 = lag_expm1(τ_b, v) given (one exponential shared by travel and viscous loss, and by
//! models that differ only in a or ω0): ω0 v − ½ a_total v² + a_b τ_b (v + τ_b·em1), >= 0 [rad].
template <class Scalar>
inline Scalar lagged_travel(Scalar w, Scalar a_brake, Scalar a_total, Scalar lag, Scalar v,
                            Scalar em1) noexcept {
  Scalar travel = w * v - Scalar(0.5) * a_total * v * v;
  if (lag > Scalar(0)) travel += a_brake * lag * (v + lag * em1);
  return travel > Scalar(0) ? travel : Scalar(0);
}

//! brake_transient_viscous_loss at v <= the rest instant with em1 = lag_expm1(τ_b, v) given:
//! b·[ω0 v²/2 − a_total v³/6 + a_b τ_b (v²/2 − τ_b v − τ_b² em1)], >= 0 [rad].
template <class Scalar>
inline Scalar lagged_viscous_loss(Scalar w, Scalar a_brake, Scalar a_total, Scalar lag,
                                  Scalar viscous_rate, Scalar v, Scalar em1) noexcept {
  Scalar sum = Scalar(0.5) * w * v * v - a_total * v * v * v / Scalar(6);
  if (lag > Scalar(0)) sum += a_brake * lag * (Scalar(0.5) * v * v - lag * v - lag * lag * em1);
  return sum > Scalar(0) ? viscous_rate * sum : Scalar(0);
}

}  // namespace detail

//! Travel and speed of a lagged brake transient: the brake starts to act at u = 0 from speed
//! magnitude ω0 > 0 with the deceleration a(u) = a_c + a_b(1 − e^{−u/τ_b}), a_c = a_total − a_b
//! acting at once (friction, load) and the brake's part a_b lagging (the model of
//! travel_during_brake_lag, integrated exactly); the shaft holds once at rest.
template <class Scalar>
struct BrakeTransientPoint {
  Scalar travel{0};  //!< distance travelled since u = 0, >= 0 [rad]
  Scalar speed{0};   //!< speed magnitude, >= 0 (0 once at rest) [rad/s]
};

//! Speed magnitude of the lagged brake transient at u >= 0 before rest:
//! ω(u) = ω0 − a_total·u + a_b τ_b (1 − e^{−u/τ_b}) [rad/s] (may be < 0 past the rest instant).
template <class Scalar>
inline Scalar brake_transient_speed(Scalar speed, Scalar a_brake, Scalar a_total, Scalar lag,
                                    Scalar u) noexcept {
  const Scalar w = std::abs(speed);
  if (lag <= Scalar(0)) return w - a_total * u;
  return w - a_total * u - a_brake * lag * std::expm1(-u / lag);
}

//! Rest instant u_s of the lagged brake transient, ω(u_s) = 0 [s]: safeguarded Newton between 0
//! and the bound (ω0 + a_b τ_b)/a_total used by travel_during_brake_lag (where ω <= 0).
template <class Scalar>
inline Scalar brake_transient_stop_time(Scalar speed, Scalar a_brake, Scalar a_total,
                                        Scalar lag) noexcept {
  const Scalar w = std::abs(speed);
  if (lag <= Scalar(0) || a_brake <= Scalar(0)) return w / a_total;
  Scalar lo = Scalar(0);
  Scalar hi = (w + a_brake * lag) / a_total;
  Scalar u = hi;
  for (int iter = 0; iter < 60; ++iter) {
    const Scalar f = brake_transient_speed(w, a_brake, a_total, lag, u);
    if (f > Scalar(0)) lo = u; else hi = u;
    const Scalar slope = -a_total + a_brake * std::exp(-u / lag);  // dω/du < 0 for u > 0
    Scalar next = slope < Scalar(0) ? u - f / slope : Scalar(0.5) * (lo + hi);
    if (!(next > lo && next < hi)) next = Scalar(0.5) * (lo + hi);
    if (std::abs(next - u) <= Scalar(4) * std::numeric_limits<Scalar>::epsilon() * (Scalar(1) + u) ||
        hi - lo <= std::numeric_limits<Scalar>::epsilon() * hi)
      return next;
    u = next;
  }
  return u;
}

//! Point of the lagged brake transient at u [s] after the brake starts to act, given its rest
//! instant u_s (brake_transient_stop_time): travel = ω0 v − ½ a_total v² + a_b τ_b (v − τ_b(1 −
//! e^{−v/τ_b})) with v = min(u, u_s), held after rest. Its rest travel is
//! braking_distance_constant(ω0, a_total) + travel_during_brake_lag(ω0, a_b, a_total, τ_b) once
//! the stop lasts several τ_b.
template <class Scalar>
inline BrakeTransientPoint<Scalar> brake_transient(Scalar speed, Scalar a_brake, Scalar a_total,
                                                   Scalar lag, Scalar u,
                                                   Scalar stop_time) noexcept {
  BrakeTransientPoint<Scalar> out;
  const Scalar w = std::abs(speed);
  if (u <= Scalar(0) || w <= Scalar(0)) {
    out.speed = u <= Scalar(0) ? w : Scalar(0);
    return out;
  }
  const Scalar v = u < stop_time ? u : stop_time;
  out.travel = detail::lagged_travel(w, a_brake, a_total, lag, v, detail::lag_expm1(lag, v));
  out.speed = u < stop_time ? brake_transient_speed(w, a_brake, a_total, lag, u) : Scalar(0);
  if (out.speed < Scalar(0)) out.speed = Scalar(0);
  return out;
}

//! Travel a viscous deceleration b·ω [rad/s², b in 1/s] takes off the lagged brake transient by
//! u [s] after the brake starts to act, to first order in b·u_s: the speed lost by u' is
//! b·travel(u'), so the travel lost is b·∫₀^v travel du' with v = min(u, u_s) (at rest, nothing
//! more is lost) [rad]:
//!   b·[ω0 v²/2 − a_total v³/6 + a_b τ_b (v²/2 − τ_b v + τ_b²(1 − e^{−v/τ_b}))].
template <class Scalar>
inline Scalar brake_transient_viscous_loss(Scalar speed, Scalar a_brake, Scalar a_total,
                                           Scalar lag, Scalar viscous_rate, Scalar u,
                                           Scalar stop_time) noexcept {
  const Scalar w = std::abs(speed);
  if (u <= Scalar(0) || w <= Scalar(0) || !(viscous_rate > Scalar(0))) return Scalar(0);
  const Scalar v = u < stop_time ? u : stop_time;
  return detail::lagged_viscous_loss(w, a_brake, a_total, lag, viscous_rate, v,
                                     detail::lag_expm1(lag, v));
}

//! Point of the lagged brake transient at u [s] (the rest instant computed here).
template <class Scalar>
inline BrakeTransientPoint<Scalar> brake_transient(Scalar speed, Scalar a_brake, Scalar a_total,
                                                   Scalar lag, Scalar u) noexcept {
  return brake_transient(speed, a_brake, a_total, lag, u,
                         brake_transient_stop_time(speed, a_brake, a_total, lag));
}

}  // namespace predstop
