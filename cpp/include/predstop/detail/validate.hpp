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

//! A stop's spring-back at rest C·(T_b + T_c ± T_L) stays a finite angle for every load the brake
//! holds (|T_L| < T_b + T_c): C·2(T_b + T_c) is finite. `hold` = T_b + T_c [N·m].
template <class Scalar>
constexpr bool spring_back_fits(Scalar compliance, Scalar hold) noexcept {
  return !(compliance > Scalar(0)) || is_finite(compliance * (Scalar(2) * hold));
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
