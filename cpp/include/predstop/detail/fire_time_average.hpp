#pragma once
//! \file detail/fire_time_average.hpp
//! The command rule shared by the predictive stops (eq. 16): an optional exponential average of
//! the predicted command instant, and the decision brake now / schedule inside this sample /
//! keep driving.

#include "predstop/detail/stop_lifecycle.hpp"
#include "predstop/types.hpp"

namespace predstop::detail {

template <class Scalar>
struct FireTimeAverage {
  Scalar average{0};    // t̄, the averaged command instant [s]
  bool running{false};  // t̄ holds a prediction of the current move

  void reset() noexcept { running = false; }

  //! t̄ ← t̄ + Ts/(T_f + Ts)·(t_c − t̄), started on the move's first prediction (whose weight
  //! decays as e^(−Δt/T_f)).
  Scalar update(Scalar predicted, Scalar sample_period, Scalar filter_time) noexcept {
    if (!running) {
      average = predicted;
      running = true;
    } else {
      average += sample_period / (filter_time + sample_period) * (predicted - average);
    }
    return average;
  }
};

//! Brake now once the (averaged) command instant `fire` has passed, reporting the rest angle of
//! braking now; schedule it when due before the next sample; else keep driving.
template <class Scalar>
inline Command<Scalar> decide_fire(StopLifecycle<Scalar>& life, Scalar t, Scalar fire,
                                   Scalar sample_period, Scalar target, Scalar stop_now,
                                   Scalar late) noexcept {
  if (fire < t) return life.schedule(t, t, stop_now, late > Scalar(0) ? late : Scalar(0));
  if (fire < t + sample_period) return life.schedule(t, fire, target, 0);
  Command<Scalar> out;
  out.fire_time = fire;
  out.predicted_stop_angle = target;
  return out;  // the command instant lies beyond the next sample: keep driving
}

}  // namespace predstop::detail
