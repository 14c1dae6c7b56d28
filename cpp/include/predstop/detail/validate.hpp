#pragma once
//! \file detail/validate.hpp
//! Configure-time parameter checks (never called in the hot path).

#include "predstop/types.hpp"

namespace predstop::detail {

template <class Scalar>
constexpr bool finite_positive(Scalar x) noexcept {
  return is_finite(x) && x > Scalar(0);
}

template <class Scalar>
constexpr bool finite_non_negative(Scalar x) noexcept {
  return is_finite(x) && x >= Scalar(0);
}

//! Largest spring-back at rest a stop accepts [rad]: a contact's presliding compliance settles the
//! shaft by fractions of a mrad; 0.1 rad (5.7°) is a torsion spring, not a compliance, and would
//! move the command by as much.
inline constexpr double kMaxRestSpringBack = 0.1;

//! A stop's spring-back at rest C·(T_b + T_c ± T_L) stays below kMaxRestSpringBack for every load
//! the brake holds (|T_L| < T_b + T_c): C·2(T_b + T_c) <= 0.1 rad. `hold` = T_b + T_c [N·m].
template <class Scalar>
constexpr bool spring_back_fits(Scalar compliance, Scalar hold) noexcept {
  return !(compliance > Scalar(0)) ||
         compliance * (Scalar(2) * hold) <= Scalar(kMaxRestSpringBack);  // false for NaN or ∞
}

//! The configure() step every component shares: validate `in` (found by argument-dependent
//! lookup next to its parameter struct) and adopt it into `params` only when it is valid.
template <class Params>
inline Status adopt_params(const Params& in, Params& params, bool& configured) noexcept {
  const Status s = validate(in);
  configured = (s == Status::Ok);
  if (configured) params = in;
  return s;
}

}  // namespace predstop::detail
