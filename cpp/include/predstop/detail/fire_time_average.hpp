#pragma once
//! \file detail/fire_time_average.hpp
//! The command rule shared by the predictive stops (eq. 16): an optional exponential average of
//! the predicted command instant, and the decision brake now / schedule inside this sample /
//! keep driving.

#include <cmath>
#include <type_traits>

#include "predstop/detail/stop_lifecycle.hpp"
#include "predstop/time.hpp"
#include "predstop/types.hpp"

namespace predstop::detail {

template <class Scalar>
struct FireTimeAverage {
  Time<Scalar> origin{};  // float: whole second at or before the move's first prediction [s]
  Scalar average{0};    // t̄ − origin, the averaged command instant [s]
  bool running{false};  // t̄ holds a prediction of the current move
  int count{0};         // predictions averaged in this move (saturates)

  void reset() noexcept { running = false; }

  //! t̄ ← t̄ + w·(t_c − t̄) with w = max(1/n, Ts/(T_f + Ts)) for the move's n-th prediction: the
  //! plain mean of the first ones, then the exponential average (Ts/(T_f + Ts) is fixed at
  //! configure). Started at w = Ts/(T_f + Ts) instead, the first prediction kept the weight
  //! e^(−Δt/T_f) (0.19 after a 0.1 s horizon, ~3 samples' worth) for a single noisy sample.
  //! In float the average is kept relative to a whole second of the move, so that it averages
  //! instants of the move's size, not the clock's.
  Time<Scalar> update(Time<Scalar> predicted, Scalar weight) noexcept {
    if (!running) {
      // A double resolves any instant: its origin stays 0 and its arithmetic that of a plain
      // clock. A float keeps its average relative to the move's whole second.
      if constexpr (std::is_same_v<Time<Scalar>, Scalar>) {
        origin = Time<Scalar>{};
      } else {
        origin = whole_second<Scalar>(predicted);
      }
      average = elapsed<Scalar>(predicted, origin);
      running = true;
      count = 1;
      return after<Scalar>(origin, average);
    }
    if (count < kMeanSamples) ++count;
    const Scalar mean_weight = Scalar(1) / Scalar(count);
    average += (mean_weight > weight ? mean_weight : weight) *
               (elapsed<Scalar>(predicted, origin) - average);
    return after<Scalar>(origin, average);
  }

  static constexpr int kMeanSamples = 1 << 20;  // n stops counting here (1/n ≈ 1e-6, so w = Ts/(T_f + Ts) unless T_f > 1e6 Ts)
};

//! Brake now once the (averaged) command instant `fire` has passed, reporting the rest angle of
//! braking now; schedule it when due before the next sample; else keep driving.
//! The answer is built in `out` (a Drive command on entry), so no Command is copied.
template <class Scalar>
inline void decide_fire(Command<Scalar>& out, StopLifecycle<Scalar>& life, Time<Scalar> t,
                        Time<Scalar> fire,
                        Scalar sample_period, Scalar target, Scalar stop_now,
                        Scalar late) noexcept {
  if (fire < t) {
    out = life.schedule(t, t, stop_now, late > Scalar(0) ? late : Scalar(0));
  } else if (fire < after<Scalar>(t, sample_period)) {
    out = life.schedule(t, fire, target, 0);
  } else {  // the command instant lies beyond the next sample: keep driving
    out.fire_time = fire;
    out.predicted_stop_angle = target;
  }
}

}  // namespace predstop::detail
