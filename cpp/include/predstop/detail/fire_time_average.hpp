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

  //! t̄ ← t̄ + w·(t_c − t̄) with w = Ts/(T_f + Ts) (fixed at configure), started on the move's
  //! first prediction (whose weight decays as e^(−Δt/T_f)).
  Scalar update(Scalar predicted, Scalar weight) noexcept {
    if (!running) {
      average = predicted;
      running = true;
    } else {
      average += weight * (predicted - average);
    }
    return average;
  }
};

//! Brake now once the (averaged) command instant `fire` has passed, reporting the rest angle of
//! braking now; schedule it when due before the next sample; else keep driving.
//! The answer is built in `out` (a Drive command on entry), so no Command is copied.
template <class Scalar>
inline void decide_fire(Command<Scalar>& out, StopLifecycle<Scalar>& life, Scalar t, Scalar fire,
                        Scalar sample_period, Scalar target, Scalar stop_now,
                        Scalar late) noexcept {
  if (fire < t) {
    out = life.schedule(t, t, stop_now, late > Scalar(0) ? late : Scalar(0));
  } else if (fire < t + sample_period) {
    out = life.schedule(t, fire, target, 0);
  } else {  // the command instant lies beyond the next sample: keep driving
    out.fire_time = fire;
    out.predicted_stop_angle = target;
  }
}

}  // namespace predstop::detail
