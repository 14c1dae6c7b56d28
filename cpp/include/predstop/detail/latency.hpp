#pragma once
//! \file detail/latency.hpp
//! The observers' estimate carried over the measurement latency L at constant acceleration:
//! θ + ωL + ½αL², ω + αL, α.

#include "predstop/types.hpp"

namespace predstop::detail {

template <class Scalar>
constexpr Estimate<Scalar> extrapolated_over_latency(Time<Scalar> time, Scalar angle,
                                                     Scalar speed, Scalar acceleration,
                                                     Scalar latency) noexcept {
  Estimate<Scalar> e;
  e.time = time;
  e.angle = angle + speed * latency + Scalar(0.5) * acceleration * latency * latency;
  e.speed = speed + acceleration * latency;
  e.acceleration = acceleration;
  return e;
}

}  // namespace predstop::detail
