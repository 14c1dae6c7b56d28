#pragma once
//! \file creep_approach.hpp
//! Creep approach: the classic landing of a drive that has only a brake. Before the brake fires,
//! the speed reference the stop gives the drive (CommandKind::SpeedReference, the interface of
//! the ramp mode) drops to a creep speed ω_c, so that the actuation's stop-to-stop scatter acts
//! on a small speed: its share of the landing, ≈ ω_c·σ_τd + (ω_c²/2a)·σ_a/a (eq. 5 and 16 at
//! ω_c), shrinks with ω_c while the creep costs its travel time. The brake then fires from the
//! settled creep by the stop's own rule (eq. 12–16).
//!
//! The plan (one per move): the reference leaves the approach speed |r₀| at the instant t* where
//! the distance left to the target equals
//!   D(r₀) = |r₀² − ω_c²|/(2a_c)      the drop at a_c (eq. 5)
//!         + ω_c·T_settle             the settle at ω_c before the command
//!         + reach(ω_c)               the stop's travel from a command at ω_c (eq. 12–16),
//! found inside the sample (t* = t + (e − D)/|ω|, e the distance left, ω the approach speed), so
//! the plan does not depend on Ts. From t* the reference moves to sgn·ω_c at a_c,
//!   r(t_k) = sgn·(|r₀| ∓ a_c·max(0, t_k − t*)),  clamped at ω_c,
//! with the inertia feed-forward T_ff = J·(r(t_k + T_s) − r(t_k))/T_s of the step to the next
//! sample (as the ramp mode's, ramp_stop.hpp): the held voltage takes the shaft from r(t_k) to
//! r(t_k + T_s) over the sample, so the speed loop sees no error at the samples and its
//! integrator does not wind up (with the backward step the shaft trails the reference by a
//! sample and the wound-up integrator dipped the creep by up to 60 % at 250 Hz). It holds sgn·ω_c from t_hold = t* + ||r₀| − ω_c|/a_c on. The stop's rule runs
//! on every sample throughout: it never fires later than the target allows. When it fires before
//! the reference has held ω_c for T_settle (a move too short for the plan, or a drive slower
//! than believed), settled() is false: the brake fired from the drop, not from the creep.
//! A stop with creep_speed 0 owns no approach (enabled() false) and commands what it always did.

#include <cmath>

#include "predstop/time.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
class CreepApproach {
 public:
  //! ω_c [rad/s] (0: none), a_c [rad/s²], T_settle [s], T_s [s], and the stop's travel from a
  //! command at ω_c for motion along −θ and +θ [rad] (>= 0). Validated by the stop. Not real-time.
  void configure(Scalar speed, Scalar deceleration, Scalar settle_time, Scalar sample_period,
                 Scalar reach_negative, Scalar reach_positive) noexcept {
    speed_ = speed;
    rate_ = deceleration;
    settle_time_ = settle_time;
    sample_period_ = sample_period;
    reach_[0] = reach_negative;
    reach_[1] = reach_positive;
    reset();
  }

  //! A new move: no drop yet.
  void reset() noexcept {
    started_ = false;
    direction_ = Scalar(0);
    start_speed_ = Scalar(0);
  }

  bool enabled() const noexcept { return speed_ > Scalar(0); }
  //! The drop has begun (this move's reference is the creep's).
  bool started() const noexcept { return started_; }
  Scalar speed() const noexcept { return speed_; }

  //! D(r₀) of the file comment for motion in `dir` (±1) at approach speed |r₀| [rad].
  Scalar distance(Scalar dir, Scalar approach_speed) const noexcept {
    const Scalar r0 = std::abs(approach_speed);
    return std::abs(r0 * r0 - speed_ * speed_) / (Scalar(2) * rate_) + speed_ * settle_time_ +
           reach_[dir > Scalar(0) ? 1 : 0];
  }

  //! At a driving sample at t, moving in `dir` towards the target: start the drop if it is due
  //! before the next sample, `remaining` [rad] the distance left to the target, `speed` the
  //! shaft's approach speed [rad/s] and `reference` the speed the drop starts from [rad/s]
  //! (both signed), `windup` [rad] how much further than its reference the speed loop carries
  //! the shaft by the plan's command (speed_loop_windup.hpp: its integral and its error now;
  //! >= 0, or < 0 without a drive model). true once started (this sample or before).
  bool plan(Time<Scalar> t, Scalar dir, Scalar remaining, Scalar speed, Scalar reference,
            Scalar windup = Scalar(-1)) noexcept {
    if (started_ || !enabled()) return started_;
    const Scalar w = std::abs(speed);
    // From the faster of shaft and reference: a shaft still ahead of its reference (a start
    // ramp's overshoot) keeps some of its lead through the drop. With the loop's windup, at
    // least the reference's plan plus the shaft's travel beyond it (a shaft behind a ramp it
    // followed late, whose integral carries it past the drop; the larger of the two, since the
    // windup's model may not know the plant's own friction and load).
    const Scalar r0 = std::abs(reference);
    const Scalar from = w > r0 ? w : r0;
    Scalar needed = distance(dir, from);
    if (windup >= Scalar(0)) {
      const Scalar planned = distance(dir, r0) + windup;
      if (planned > needed) needed = planned;
    }
    const Scalar ahead = remaining - needed;  // [rad] before t*
    const Scalar due = w > Scalar(0) ? ahead / w : (ahead > Scalar(0) ? sample_period_ : Scalar(0));
    if (!(due < sample_period_)) return false;  // later (a NaN never starts a drop)
    started_ = true;
    direction_ = dir;
    start_ = after<Scalar>(t, due > Scalar(0) ? due : Scalar(0));
    start_speed_ = std::abs(reference);
    hold_start_ = after<Scalar>(start_, std::abs(start_speed_ - speed_) / rate_);
    return true;
  }

  //! From `reference` [rad/s] to the plan's command: the drop, then T_settle [s].
  Scalar time_to_settle(Scalar reference) const noexcept {
    return std::abs(std::abs(reference) - speed_) / rate_ + settle_time_;
  }

  //! The reference r(t) of the plan at a sample at t [rad/s] (signed); after started().
  Scalar reference_at(Time<Scalar> t) const noexcept {
    const Scalar since = elapsed<Scalar>(t, start_);
    const Scalar moved = since > Scalar(0) ? rate_ * since : Scalar(0);
    Scalar magnitude;
    if (start_speed_ >= speed_) {
      magnitude = start_speed_ - moved;
      if (!(magnitude > speed_)) magnitude = speed_;
    } else {
      magnitude = start_speed_ + moved;
      if (!(magnitude < speed_)) magnitude = speed_;
    }
    return direction_ * magnitude;
  }

  //! The command of a driving sample at t once started(): SpeedReference r(t) with the inertia
  //! feed-forward J·(r(t + T_s) − r(t))/T_s [N·m] (J = `inertia` [kg·m²]). Fields set in `out`.
  void command(Time<Scalar> t, Scalar inertia, Command<Scalar>& out) const noexcept {
    const Scalar r = reference_at(t);
    out.kind = CommandKind::SpeedReference;
    out.speed_reference = r;
    out.torque_reference =
        inertia * (reference_at(after<Scalar>(t, sample_period_)) - r) / sample_period_;
  }

  //! The reference holds sgn·ω_c at t (the drop is over).
  bool holding(Time<Scalar> t) const noexcept {
    return started_ && elapsed<Scalar>(t, hold_start()) >= Scalar(0);
  }
  //! A command at `fire` comes from the settled creep: the reference held ω_c for at least
  //! T_settle/2 by then. Half: a drive follows the drop a little ahead of the plan (its current
  //! lags the feed-forward by L/R, and the integrator takes up what that leaves: on paper's drive
  //! the creep runs 2 % fast after the corner and the command comes ≈ 20 ms early at 10 °/s),
  //! while a move too short for the plan fires during the drop, before the hold.
  bool settled(Time<Scalar> fire) const noexcept {
    return started_ && elapsed<Scalar>(fire, hold_start()) >= Scalar(0.5) * settle_time_;
  }
  //! t_hold = t* + ||r₀| − ω_c|/a_c, the instant the reference reaches ω_c [s]; after started().
  Time<Scalar> hold_start() const noexcept { return hold_start_; }
  //! t*, the drop's start [s]; after started().
  Time<Scalar> start_time() const noexcept { return start_; }

 private:
  Scalar speed_{0};          // ω_c [rad/s]
  Scalar rate_{1};           // a_c [rad/s²]
  Scalar settle_time_{0};    // T_settle [s]
  Scalar sample_period_{1};  // T_s [s]
  Scalar reach_[2]{};        // travel from a command at ω_c, along −θ [0] and +θ [1] [rad]
  bool started_{false};
  Scalar direction_{0};      // ±1 of the move
  Time<Scalar> start_{};     // t* [s]
  Scalar start_speed_{0};    // |r₀| [rad/s]
  Time<Scalar> hold_start_{};  // t* + | |r₀| − ω_c |/a_c: the drop's end, kept by plan() [s]
};

}  // namespace predstop
