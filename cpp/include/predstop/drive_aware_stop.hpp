#pragma once
//! \file drive_aware_stop.hpp
//! Drive-aware predictive stop (eq. 12–16 with the drive's own loop in the prediction). The
//! paper's stop (predictive_stop.hpp) assumes the speed stays what it is until the brake acts;
//! a real drive keeps ramping, overshooting and settling through the dead time. This stop
//! predicts the drive's closed loop (drive_model.hpp: ramp reference, PI with saturation, motor
//! electrics and mechanics) from what the drive knows — its reference, its integrator, the
//! measured current — up to the actuation instant t_a, and fires where
//!   θ(t_a) + reach_b(ω(t_a)) = θ_ref,   t_fire = t_a − τ_d   (eq. 13/16 generalized),
//! with reach_b the brake lag + Coulomb/viscous braking distance of the stop's model and ω(t_a)
//! including the motor current's decay after the bridge is switched off. The instant is found
//! inside the sample (regula falsi on the model's sub-sampled trajectory), so the accuracy does not
//! depend on Ts; a move too short to stop on the target brakes at once and reports the overshoot.
//!
//! Cost per sample, constant: the drive's loop is linear between its samples while the bridge
//! does not saturate and ω keeps its sign (DriveModel::closed_loop), so the state k samples
//! ahead is a response table (detail/drive_response.hpp: A^k, the step and ramp responses,
//! the start ramp's end by superposition) tabulated at configure. The state one dead time ahead
//! (eq. 16's t + τ_d) is one table row; the look-ahead of the averaged command instant finds
//! the first k with g_k = θ_k + reach_b(ω_k + kick_k) − θ_ref >= 0 (eq. 13/16) from the last
//! sample's k − 1 outwards, then by bisection: O(log horizon) rest-angle evaluations, typically
//! two, instead of horizon/Ts. Whether the regime holds over the dead time and the horizon is
//! bounded from the present state (|V| and |I| inside ±V_s on every sample); outside it, past
//! the tables' capacity (kMaxDeadTimeSamples, kMaxLookAheadSamples), when the model's speed has
//! turned at a sample the tables answer from, or with use_closed_form(false), the model runs
//! sample by sample as before: τ_d/Ts + 2 model samples plus up to horizon/Ts more. The tables
//! keep the Coulomb term's sign of the motion: in a move's first milliseconds, where the stepped
//! model's ω (a few 0.01 rad/s) dithers through 0, the two differ (far from any command).
//! validate() bounds τ_d/Ts and horizon/Ts to 1e6 samples each.

#include <cmath>
#include <limits>

#include "predstop/creep_approach.hpp"
#include "predstop/speed_loop_windup.hpp"
#include "predstop/detail/drive_response.hpp"
#include "predstop/detail/fire_time_average.hpp"
#include "predstop/detail/stop_lifecycle.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/drive_model.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! What the drive knows at a sample besides the shaft estimate.
template <class Scalar>
struct DriveSignals {
  Scalar speed_reference{0};  //!< ramped speed reference of the drive's last update [rad/s]
  Scalar integral{0};         //!< PI integrator of the speed loop [V]
  Scalar current{0};          //!< measured motor current at this sample [A]
  Scalar disturbance{0};      //!< unexplained acceleration, e.g. the observer's d̂ [rad/s²]
};

template <class Scalar>
struct DriveAwareStopParams {
  //! Braking belief and command rule: target, J, T_b, T_c, B, T_L, τ_d, τ_b, Ts, rest speed,
  //! fire_time_filter (use_acceleration is not used: the drive model supplies ε).
  PredictiveStopParams<Scalar> stop{};
  //! The drive's loop: motor, supply, PI gains, cruise speed and ramp. Its inertia, friction, load
  //! and sample period are taken from `stop` (one belief of the mechanics).
  DriveModelParams<Scalar> drive{};
  //! Look-ahead beyond the next sample for the averaged command instant [s]; past it the
  //! instant is extrapolated at the predicted speed.
  Scalar horizon{Scalar(0.1)};
  //! T_a [s]: the average of the command instant starts T_a after the move's first prediction
  //! (its first sample with ω̂ ≠ 0); before, each sample's own instant is used. Those early
  //! predictions come from the observer's start transient (at 250 Hz ω̂ −1.3 °/s 40 ms in, 0.7 °/s
  //! rms 50–100 ms in), the worst of the move, and a short move's average began with them.
  //! 0 = average from the first prediction.
  Scalar average_delay{0};
};

//! The drive model with the mechanics of the stop's belief.
template <class Scalar>
inline DriveModelParams<Scalar> drive_model_of(const DriveAwareStopParams<Scalar>& p) noexcept {
  DriveModelParams<Scalar> d = p.drive;
  d.inertia = p.stop.inertia;
  d.viscous_coefficient = p.stop.viscous_coefficient;
  d.coulomb_torque = p.stop.coulomb_torque;
  d.load_torque = p.stop.load_torque;
  d.sample_period = p.stop.sample_period;
  return d;
}

template <class Scalar>
inline Status validate(const DriveAwareStopParams<Scalar>& p) noexcept {
  if (const Status s = validate(p.stop); s != Status::Ok) return s;
  if (const Status s = validate(drive_model_of(p)); s != Status::Ok) return s;
  if (!detail::finite_non_negative(p.horizon)) return Status::InvalidHorizon;
  if (!detail::finite_non_negative(p.average_delay)) return Status::InvalidAverageDelay;
  // τ_d/Ts and horizon/Ts become sample counts (int) and the model samples of a step: a count
  // past INT_MAX was undefined behaviour, a large one an unbounded step. At most 1e6 each.
  const Scalar max_samples = Scalar(1e6);
  if (!(p.stop.dead_time / p.stop.sample_period <= max_samples)) return Status::InvalidDeadTime;
  if (!(p.horizon / p.stop.sample_period <= max_samples)) return Status::InvalidHorizon;
  return Status::Ok;
}

template <class Scalar>
class DriveAwareStop {
 public:
  //! Validate and adopt parameters, discretize the drive model; resets. Not real-time.
  Status configure(const DriveAwareStopParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    if (configured_) {
      model_.configure(drive_model_of(params_));
      const DriveModelParams<Scalar>& d = model_.params();
      kick_per_ampere_ = d.torque_constant * d.inductance / (d.resistance * d.inertia);
      PredictiveStopParams<Scalar> brake = params_.stop;  // the part after the actuation
      brake.dead_time = Scalar(0);
      brake.fire_time_filter = Scalar(0);
      brake.use_acceleration = false;
      brake_.configure(brake);
      const Scalar ts = params_.stop.sample_period;
      whole_samples_ = static_cast<int>(std::floor(params_.stop.dead_time / ts));
      dead_time_phase_ = params_.stop.dead_time - static_cast<Scalar>(whole_samples_) * ts;
      // A phase within rounding of a whole sample is one (τ_d = 20 Ts in float gives
      // ⌊τ_d/Ts⌋ = 19 and a phase of Ts − 1 ulp: the sub-steps of a whole sample per miss()).
      const Scalar snap = Scalar(16) * std::numeric_limits<Scalar>::epsilon() * params_.stop.dead_time;
      if (dead_time_phase_ >= ts - snap) {
        dead_time_phase_ -= ts;
        ++whole_samples_;
      }
      if (dead_time_phase_ <= snap) dead_time_phase_ = Scalar(0);
      horizon_samples_ = static_cast<int>(std::ceil(params_.horizon / ts));
      fire_weight_ = ts / (params_.stop.fire_time_filter + ts);
      configure_tables();
      // The travel from a command at ω_c: the dead time at ω_c, then the braking (eq. 12–16).
      const Scalar wc = params_.stop.creep_speed;
      const Scalar delay = wc * params_.stop.dead_time;
      windup_.configure(model_.params());
      creep_.configure(wc, params_.stop.creep_deceleration, params_.stop.creep_settle_time, ts,
                       delay + std::abs(brake_.reach(-wc, Scalar(0))),
                       delay + std::abs(brake_.reach(wc, Scalar(0))));
    }
    reset();
    return s;
  }

  //! Back to Driving with the same parameters (e.g. for the next move).
  void reset() noexcept {
    life_.reset();
    predicting_ = false;
    average_.reset();
    onset_speed_ = onset_kick_ = std::numeric_limits<Scalar>::quiet_NaN();
    hint_ = 0;
    closed_form_steps_ = 0;
    drop_table_samples_ = 0;
    if (creep_.enabled() && creep_.started()) head_for(params_.drive.cruise_speed,
                                                       params_.drive.start_acceleration, Scalar(0));
    creep_.reset();
  }

  //! Change the target of a move that has not been stopped yet. Non-finite → fault.
  void set_target(Scalar target) noexcept {
    if (!life_.retarget(target)) return;
    params_.stop.target = target;
    brake_.set_target(target);
    average_.reset();
    hint_ = 0;
  }

  //! Rest angle when the bridge is switched off and the brake commanded at state `a` [rad]: the
  //! motor current decays with L/R (an impulse K_t·i·L/R), then brake lag and braking distance,
  //! less the spring-back at rest (PredictiveStop::reach).
  Scalar rest_angle(const DriveState<Scalar>& a) const noexcept {
    return a.angle + braking_reach(a.speed + kick(a));
  }

  //! Speed the motor current's decay adds after the bridge is switched off at state `a`,
  //! K_t·i·L/(R·J) (signed) [rad/s].
  Scalar kick(const DriveState<Scalar>& a) const noexcept { return kick_per_ampere_ * a.current; }

  //! One sample: the shaft estimate and the drive's signals. noexcept, allocation-free. With a
  //! creep approach (creep_speed > 0) a driving sample commands the creep's SpeedReference once
  //! its drop has begun (creep_approach.hpp), and the drive model predicts that reference.
  Command<Scalar> step(const Estimate<Scalar>& est, const DriveSignals<Scalar>& drive) noexcept {
    if (!creep_.enabled()) return plan(est, drive);
    Command<Scalar> out = plan(est, drive);
    if (out.kind == CommandKind::Drive && creep_.started()) {
      creep_.command(est.time, params_.stop.inertia, out);
      out = life_.checked(out);
    }
    return out;
  }

  //! This move's creep approach (creep_speed > 0): its plan and reference.
  const CreepApproach<Scalar>& creep() const noexcept { return creep_; }
  //! The brake command of this move came from the settled creep (false: no creep, not fired
  //! yet, or fired before the creep had settled: the move was too short for the plan).
  bool creep_settled() const noexcept {
    return creep_.started() && life_.phase != StopPhase::Driving && creep_.settled(life_.fire_time);
  }

 private:
  //! step() before the creep's command.
  Command<Scalar> plan(const Estimate<Scalar>& est, const DriveSignals<Scalar>& drive) noexcept {
    Command<Scalar> out;
    root_iterations_ = 0;
    const bool drive_finite = is_finite(drive.speed_reference) && is_finite(drive.integral) &&
                              is_finite(drive.current) && is_finite(drive.disturbance);
    if (life_.pre_step(est, configured_, params_.stop.rest_speed, out)) {
      // Scheduled, braking or done: a lost drive signal is latched as a lost estimate is.
      if (!drive_finite && life_.phase != StopPhase::Fault)
        return life_.enter_fault(Status::NonFiniteDriveSignal);
      return out;
    }
    if (!drive_finite) return life_.enter_fault(Status::NonFiniteDriveSignal);
    out.kind = CommandKind::Drive;
    const Scalar target = params_.stop.target;
    const Scalar move = life_.move_direction(target, est.angle);
    const Scalar dir = sign(est.speed);
    // The creep's drop: a feed-forward ramp that the response tables do not hold.
    const bool dropping = creep_.enabled() && creep_plan(est, drive, move, dir);
    if (dir == Scalar(0) || (move != Scalar(0) && dir != move)) return out;
    const Time<Scalar> t = est.time;
    if (!predicting_) {
      predicting_ = true;
      first_prediction_ = t;
    }
    const Scalar ts = params_.stop.sample_period;

    // The drive's loop through the dead time: whole samples, then the two sample intervals
    // that hold the actuation instants of firing now (t + τ_d) and at the next sample.
    DriveState<Scalar> s{est.angle, est.speed, drive.current, drive.speed_reference,
                         drive.integral, drive.disturbance};
    // In the linear regime (detail/drive_response.hpp: the bridge cannot saturate over the
    // dead time and the look-ahead), the state one dead time ahead from the window's table;
    // else (or when the model's speed has turned by then) sample by sample.
    // On the creep's drop a command leaves the drive holding its last reference with that
    // step's feed-forward u (below): the table's loop with the integral shifted by u.
    bool closed_form = false;
    if (closed_form_enabled_ && tables_ready_) {
      const Scalar u = dropping ? model_.feed_forward_voltage(s) : Scalar(0);
      detail::DriveResponseInput<Scalar> in = window_.input(s, dir);
      if (dropping) in = decltype(window_)::held(in, u);
      if (window_.linear(in, u)) {
        const int w = whole_samples_;
        DriveState<Scalar> a = s;
        a.angle = window_.value(w, 0, in);
        a.speed = window_.value(w, 1, in);
        a.current = window_.value(w, 2, in);
        a.integral = window_.value(w, 3, in) - u;
        a.reference = dropping ? s.reference : window_.reference_after(w, in);
        closed_form = dir * a.speed > Scalar(0);
        if (closed_form) s = a;
        drop_table_samples_ += closed_form && dropping;
      }
    }
    // On the creep's drop a command now leaves the drive repeating the reference it was given
    // last (with its feed-forward) through the dead time: the drop does not go on (DriveModel's
    // `held`; sim::SpeedDrive keeps executing the last SpeedReference until the actuation).
    const bool held = dropping;
    if (!closed_form) drive_through(s, whole_samples_, held);
    DriveState<Scalar> first = s;
    const Scalar v_first = model_.drive_update(first, held);
    DriveState<Scalar> second = first;
    model_.propagate_sample(second, v_first);
    const DriveState<Scalar> second_before_update = second;
    const Scalar v_second = model_.drive_update(second, held);

    // Signed miss of the rest angle past the target when firing at t + delta, delta ∈ [0, Ts]
    // (the offsets of the root search below mostly share a sub-step: its ends are kept).
    near_.forget();
    far_.forget();
    auto miss = [&](Scalar delta) noexcept {
      const Scalar offset = dead_time_phase_ + delta;
      const DriveState<Scalar> a = offset < ts
                                       ? model_.state_after(first, v_first, offset, near_)
                                       : model_.state_after(second, v_second, offset - ts, far_);
      return dir * (rest_angle(a) - target);
    };

    // The actuation state of firing now (dead_time_phase_ < Ts: inside the first interval).
    const DriveState<Scalar> onset = model_.state_after(first, v_first, dead_time_phase_, near_);
    const Scalar late = dir * (rest_angle(onset) - target);  // miss(0)
    onset_speed_ = onset.speed;
    onset_kick_ = kick(onset);
    // Finite but absurd signals (e.g. a current of 1e30 A) can overflow the model: fault, brake.
    if (!is_finite(late)) return life_.numeric_fault();
    const Scalar stop_now = target + dir * late;
    const bool smoothing = params_.stop.fire_time_filter > Scalar(0);
    if (late >= Scalar(0)) {
      if (!smoothing) return life_.checked(life_.schedule(t, t, stop_now, late));  // brake now
      // The command instant was passed about late/|ω| ago: average that instant.
      const Scalar w = std::abs(onset_speed_);
      const Scalar passed = w > Scalar(0) ? late / w : Scalar(0);
      return decide(t, after<Scalar>(t, -passed), stop_now, late);
    }
    const Scalar at_next = miss(ts);
    if (!is_finite(at_next)) return life_.numeric_fault();
    if (at_next >= Scalar(0))
      return decide(t, after<Scalar>(t, root_in_sample(miss, late, at_next, ts)), stop_now,
                    late);
    // Only the averaged instant needs it far ahead; otherwise extrapolate from the window.
    Time<Scalar> fire = t;
    int found = kFallBack;
    if (closed_form && smoothing && !dropping && horizon_samples_ > 0)
      found = look_ahead_closed_form(second_before_update, at_next, t, ts, dir, target, fire);
    closed_form_steps_ += found != kFallBack;
    // On the creep's drop the command instant is not averaged (creep_plan() resets the average
    // until the creep holds): only a fire within this sample counts, which the root search above
    // finds; the instant further ahead is extrapolated, not stepped through the horizon (on the
    // M4F that stepping cost ≈ 29,000 instructions per sample of the drop).
    const bool within = found != kFallBack
                            ? found == kWithin
                            : look_ahead(second, v_second, at_next, t, ts, dir, target,
                                         smoothing && !dropping ? horizon_samples_ : 0, fire);
    if (dropping) hint_ = 0;  // the cruise's crossing tells nothing of the creep's (cold start)
    if (!is_finite(fire)) return life_.numeric_fault();
    if (!within) {
      // An extrapolation past the horizon (at the speed the model reaches there) is no
      // prediction worth averaging: a move still accelerating would bias the average late.
      average_.reset();
      Command<Scalar> ahead;
      ahead.fire_time = fire;
      ahead.predicted_stop_angle = target;
      return ahead;
    }
    return decide(t, fire, stop_now, late);
  }

  //! The creep approach at a driving sample: start its drop when due (from the drive's
  //! reference), the drive model then heading for sgn·ω_c with the drop's feed-forward; the
  //! command instant is averaged from the held creep on. true while the drive's reference has
  //! not reached ω_c (the stepped model predicts the drop).
  bool creep_plan(const Estimate<Scalar>& est, const DriveSignals<Scalar>& drive, Scalar move,
                  Scalar dir) noexcept {
    if (!creep_.started()) {
      if (dir == Scalar(0) || (move != Scalar(0) && dir != move)) return false;
      if (!creep_.plan(est.time, dir, dir * (params_.stop.target - est.angle), est.speed,
                       drive.speed_reference, creep_windup(est, drive, dir)))
        return false;
      head_for(dir * creep_.speed(), params_.stop.creep_deceleration,
               model_.inertia_feed_forward());
    }
    if (!creep_.holding(est.time)) average_.reset();
    return creep_.started() && drive.speed_reference != model_.params().cruise_speed;
  }

  //! How much further than its reference the drive's loop carries the shaft along `dir` by
  //! the creep plan's command [rad] (>= 0): its integral settles at I_c = R·(d·(T_c + B·ω_c) +
  //! T_L)/K_t on the creep (e = 0: i = I/R carries friction and load), and its excess and the
  //! speed error now unwind as speed_loop_windup.hpp says. Kept out of step()'s code.
  __attribute__((noinline)) Scalar creep_windup(const Estimate<Scalar>& est,
                                                const DriveSignals<Scalar>& drive,
                                                Scalar dir) const noexcept {
    const DriveModelParams<Scalar>& d = model_.params();
    const Scalar settled_integral =
        d.resistance *
        (dir * (d.coulomb_torque + d.viscous_coefficient * creep_.speed()) + d.load_torque) /
        d.torque_constant;
    const Scalar until = creep_.time_to_settle(drive.speed_reference) / d.sample_period;
    const int samples =
        until < Scalar(kMaxWindupSamples) ? static_cast<int>(until) : kMaxWindupSamples;
    const Scalar windup = dir * windup_.travel(drive.speed_reference - est.speed,
                                               drive.integral - settled_integral, samples);
    return windup > Scalar(0) ? windup : Scalar(0);
  }

  //! `s` carried over `samples` whole samples of the drive's loop (`held`: DriveModel's). Out of
  //! line: outside the tables' regime only, once per sample.
  __attribute__((noinline)) void drive_through(DriveState<Scalar>& s, int samples,
                                               bool held) const noexcept {
    for (int j = 0; j < samples; ++j) model_.propagate_sample(s, model_.drive_update(s, held));
  }

  //! The drive model's and the tables' heading (DriveModel::set_heading()).
  void head_for(Scalar cruise, Scalar acceleration, Scalar feed_forward) noexcept {
    model_.set_heading(cruise, acceleration, feed_forward);
    window_.set_heading(cruise, acceleration);
    look_.set_heading(cruise, acceleration);
  }

 public:
  StopPhase phase() const noexcept { return life_.phase; }
  Status fault_reason() const noexcept { return life_.fault_reason; }
  //! Speed the drive's loop reaches one dead time after the last driving sample, the brake fired
  //! then (signed) [rad/s]: (onset_speed() − ω̂)/τ_d is the acceleration the stop predicts through
  //! the dead time. NaN before the first prediction.
  Scalar onset_speed() const noexcept { return onset_speed_; }
  //! kick() at that onset: the speed the current's decay adds once the bridge is off (signed)
  //! [rad/s]; NaN before the first prediction.
  Scalar onset_kick() const noexcept { return onset_kick_; }
  const DriveAwareStopParams<Scalar>& params() const noexcept { return params_; }
  const DriveModel<Scalar>& model() const noexcept { return model_; }
  //! The braking part of the prediction, from the actuation on (the stop's belief with zero dead
  //! time): its reach() from onset_speed() + onset_kick() is the travel after the actuation.
  const PredictiveStop<Scalar>& braking() const noexcept { return brake_; }
  //! Iterations the last step()'s in-sample root search took (0: none ran; at most
  //! kMaxRootIterations) and the miss of the rest angle past the target at the instant it
  //! returned [rad], >= 0: the landing error the search leaves (the model being exact).
  int root_iterations() const noexcept { return root_iterations_; }
  Scalar root_miss() const noexcept { return root_miss_; }
  static constexpr int kMaxRootIterations = 16;

  //! Capacity of the response tables (detail/drive_response.hpp) [samples]: a dead time of more
  //! than kMaxDeadTimeSamples·Ts or a horizon of more than kMaxLookAheadSamples·Ts is predicted
  //! sample by sample, as is any state outside the linear regime.
  static constexpr int kMaxDeadTimeSamples = 64;
  static constexpr int kMaxLookAheadSamples = 128;
  //! The windup's look-ahead is capped at this many samples (4 s at 1 kHz).
  static constexpr int kMaxWindupSamples = 4096;
  //! false: always predict sample by sample (the reference the tables are tested against).
  void use_closed_form(bool on) noexcept { closed_form_enabled_ = on; }
  //! The tables were built at configure (the sizes fit and the model is finite).
  bool closed_form_ready() const noexcept { return tables_ready_; }
  //! Driving samples of this move whose look-ahead came from the table (not sample by sample).
  int closed_form_steps() const noexcept { return closed_form_steps_; }
  //! Samples of the creep's drop whose dead time came from the window's table (held()).
  int drop_table_samples() const noexcept { return drop_table_samples_; }

 private:
  Command<Scalar> decide(Time<Scalar> t, Time<Scalar> fire, Scalar stop_now, Scalar late) noexcept {
    // not yet averaged
    if (elapsed<Scalar>(t, first_prediction_) < params_.average_delay) average_.reset();
    const Time<Scalar> when = params_.stop.fire_time_filter > Scalar(0)
                                  ? average_.update(fire, fire_weight_)
                                  : fire;
    Command<Scalar> out;
    out.kind = CommandKind::Drive;
    detail::decide_fire(out, life_, t, when, params_.stop.sample_period, params_.stop.target,
                        stop_now, late);
    // The output guard of the other stops: finite input whose instant overflows (a time near
    // the largest number, or the average of two far apart) faults instead of an Inf command.
    return life_.checked(out);
  }

  static constexpr int kFallBack = 0;   // look_ahead_closed_form(): not in the regime
  static constexpr int kWithin = 1;     // the instant lies within the horizon
  static constexpr int kBeyond = 2;     // extrapolated past the horizon

  //! The response tables of the window (θ, ω, i, I one dead time ahead) and of the look-ahead
  //! (θ, ω and ω + kick k samples beyond the next sample), and the regime's bound over both.
  void configure_tables() noexcept {
    Eigen::Matrix<Scalar, 4, 4> all = Eigen::Matrix<Scalar, 4, 4>::Identity();
    Eigen::Matrix<Scalar, 3, 4> look = Eigen::Matrix<Scalar, 3, 4>::Zero();
    look(0, 0) = look(1, 1) = look(2, 1) = Scalar(1);
    look(2, 2) = kick_per_ampere_;
    const int h = horizon_samples_;
    tables_ready_ = whole_samples_ <= kMaxDeadTimeSamples && h <= kMaxLookAheadSamples &&
                    window_.configure(model_, all, whole_samples_, whole_samples_ + h + 1) &&
                    look_.configure(model_, look, h, h);
  }

  //! The look-ahead's search outwards from the last crossing steps 1, 1, 2, 4 … samples: the
  //! step after `taken` steps. A crossing that moved by two samples (the estimate's noise on a
  //! slow creep) takes three evaluations, not four.
  static constexpr int next_search_step(int step, int taken) noexcept {
    return taken < 2 ? 1 : 2 * step;
  }

  //! The travel from the actuation at speed w (the current's kick included) to rest [rad]:
  //! brake_.reach(w, 0), one copy for every rest angle of a sample.
  __attribute__((noinline)) Scalar braking_reach(Scalar w) const noexcept {
    return brake_.reach(w, Scalar(0));
  }

  //! look_ahead() from the table: with g_k = dir·(θ_k + reach(ω_k + kick_k) − θ_ref) of the
  //! state k samples after `from` (the state of the next sample, before its update) and
  //! g_0 = miss_next, the first k with g_k >= 0: from the previous sample's k − 1 (or the
  //! horizon's end) outwards to a bracket, then bisection: g rises with k while the shaft advances faster than
  //! its reach shrinks, i.e. unless the drive decelerates at more than the brake does. Checks
  //! the model's speed at the samples it answers from (kFallBack when it has turned).
  int look_ahead_closed_form(const DriveState<Scalar>& from, Scalar miss_next, Time<Scalar> t,
                             Scalar ts, Scalar dir, Scalar target, Time<Scalar>& fire) noexcept {
    const int n = horizon_samples_;
    const detail::DriveResponseInput<Scalar> in = look_.input(from, dir);
    auto miss_at = [&](int k) noexcept {
      return dir * (look_.value(k, 0, in) + braking_reach(look_.value(k, 2, in)) - target);
    };
    auto moving_at = [&](int k) noexcept { return dir * look_.value(k, 1, in) > Scalar(0); };
    const Scalar td = params_.stop.dead_time;
    const Scalar from_time = static_cast<Scalar>(whole_samples_ + 1) * ts;  // `from` after t
    int lo = 0, hi = -1;  // g_lo < 0 <= g_hi
    Scalar g_lo = miss_next, g_hi = Scalar(0);
    // The crossing of the last sample, one sample nearer now (past the horizon: at its end);
    // from there outwards in steps 1, 1, 2, 4 … to a bracket, then bisection.
    int guess = hint_ - 1;
    hint_ = 0;
    if (guess < 1) {  // no hint (the first prediction, the first sample of a held creep): g rises
      // by about |ω|·Ts per sample (the shaft advances, its reach changes slowly), so from g_0
      const Scalar per_sample = std::abs(in.speed) * ts;
      const Scalar k = per_sample > Scalar(0) ? -miss_next / per_sample : static_cast<Scalar>(n);
      guess = !(k < static_cast<Scalar>(n)) ? n : (k < Scalar(1) ? 1 : static_cast<int>(k) + 1);
    }
    if (guess >= 1 && guess <= n) {
      const Scalar g = miss_at(guess);
      if (g >= Scalar(0)) {
        hi = guess;
        g_hi = g;
        for (int step = 1, taken = 0; hi - step >= 1; step = next_search_step(step, ++taken)) {
          const Scalar before = miss_at(hi - step);
          if (before < Scalar(0)) {
            lo = hi - step;
            g_lo = before;
            break;
          }
          hi -= step;
          g_hi = before;
        }
      } else {
        lo = guess;
        g_lo = g;
        for (int step = 1, taken = 0; lo + step < n; step = next_search_step(step, ++taken)) {
          const Scalar later = miss_at(lo + step);
          if (later >= Scalar(0)) {
            hi = lo + step;
            g_hi = later;
            break;
          }
          lo += step;
          g_lo = later;
        }
      }
    }
    if (hi < 0) {
      const Scalar g = lo == n ? g_lo : miss_at(n);
      if (!(g >= Scalar(0))) {  // beyond the horizon: extrapolated at the speed there
        if (!moving_at(n)) return kFallBack;
        const Scalar w = std::abs(look_.value(n, 1, in));
        fire = after<Scalar>(t, from_time + static_cast<Scalar>(n) * ts - g / w - td);
        hint_ = n + 1;  // the next sample looks at the horizon's end first
        return kBeyond;
      }
      hi = n;
      g_hi = g;
    }
    while (hi - lo > 1) {
      const int mid = lo + (hi - lo) / 2;
      const Scalar g = miss_at(mid);
      if (g >= Scalar(0)) {
        hi = mid;
        g_hi = g;
      } else {
        lo = mid;
        g_lo = g;
      }
    }
    if (lo >= 1 && !moving_at(lo)) return kFallBack;
    hint_ = hi;
    const Scalar previous = lo == 0 ? ts + td : from_time + static_cast<Scalar>(lo) * ts;
    fire = crossing_instant(t, previous, from_time + static_cast<Scalar>(hi) * ts, g_lo, g_hi);
    return kWithin;
  }

  //! Illinois regula falsi for miss(δ) = 0 on [0, Ts], miss(0) = g0 < 0 <= g1 = miss(Ts).
  template <class Miss>
  Scalar root_in_sample(const Miss& miss, Scalar g0, Scalar g1, Scalar ts) noexcept {
    Scalar lo = Scalar(0), hi = ts, glo = g0, ghi = g1;
    root_miss_ = g1;  // the true miss at hi (ghi is halved by the Illinois step)
    int side = 0;
    const Scalar eps = std::numeric_limits<Scalar>::epsilon();
    const Scalar tolerance = Scalar(64) * eps * ts;
    // Done once the miss at hi is within the rounding of the rest angle (an ulp of the target):
    // the bracket cannot shrink further on a function evaluated to that precision.
    const Scalar target = std::abs(params_.stop.target);
    const Scalar resolution = eps * (target > Scalar(1) ? target : Scalar(1));
    int iter = 0;
    for (; iter < kMaxRootIterations && hi - lo > tolerance && root_miss_ > resolution; ++iter) {
      const Scalar span = ghi - glo;
      Scalar mid = span > Scalar(0) ? lo - glo * (hi - lo) / span : Scalar(0.5) * (lo + hi);
      if (!(mid > lo && mid < hi)) mid = Scalar(0.5) * (lo + hi);
      const Scalar g = miss(mid);
      if (g < Scalar(0)) {
        lo = mid;
        glo = g;
        if (side == -1) ghi *= Scalar(0.5);
        side = -1;
      } else {
        hi = mid;
        ghi = g;
        root_miss_ = g;
        if (side == 1) glo *= Scalar(0.5);
        side = 1;
      }
    }
    root_iterations_ = iter > 0 ? iter : 1;
    return hi;  // the earliest instant known not to be early
  }

  //! The command instant beyond the next sample (into `fire`): the model runs on sample by
  //! sample (actuation at whole samples) until the rest angle reaches the target or `samples`
  //! end; linear in between (true), extrapolated at the predicted speed past them (false).
  bool look_ahead(DriveState<Scalar> s, Scalar v, Scalar miss_next, Time<Scalar> t, Scalar ts,
                  Scalar dir, Scalar target, int samples, Time<Scalar>& fire) const noexcept {
    const Scalar td = params_.stop.dead_time;
    const Scalar from_time = static_cast<Scalar>(whole_samples_ + 1) * ts;  // `s` after t
    Scalar previous = ts + td;  // actuation of firing at the next sample, after t [s]
    Scalar g_prev = miss_next;
    for (int k = 1; k <= samples; ++k) {
      model_.propagate_sample(s, v);
      const Scalar actuation = from_time + static_cast<Scalar>(k) * ts;
      const Scalar g = dir * (rest_angle(s) - target);
      if (g >= Scalar(0)) {
        fire = crossing_instant(t, previous, actuation, g_prev, g);
        return true;
      }
      if (dir * s.speed <= Scalar(0)) break;  // the model stops before the target
      previous = actuation;
      g_prev = g;
      v = model_.drive_update(s);
    }
    const Scalar w = std::abs(s.speed);
    const Scalar ahead = w > Scalar(0) ? -g_prev / w : Scalar(0);
    fire = after<Scalar>(t, previous + ahead - td);
    return false;
  }

  //! The command instant (eq. 16: t_a − τ_d) of the crossing g = 0 between the actuation
  //! instants `previous` and `actuation` after t [s], where g is g_prev < 0 and g >= 0: linear
  //! in between. Both look-aheads, the table's and the stepped one.
  Time<Scalar> crossing_instant(Time<Scalar> t, Scalar previous, Scalar actuation, Scalar g_prev,
                                Scalar g) const noexcept {
    const Scalar span = g - g_prev;
    const Scalar frac = span > Scalar(0) ? -g_prev / span : Scalar(1);
    return after<Scalar>(t, previous + frac * (actuation - previous) - params_.stop.dead_time);
  }

  DriveAwareStopParams<Scalar> params_{};
  DriveModel<Scalar> model_{};
  PredictiveStop<Scalar> brake_{};  // zero dead time: reach() is the part after the actuation
  detail::StopLifecycle<Scalar> life_{};
  detail::FireTimeAverage<Scalar> average_{};
  bool predicting_{false};      // this move has made its first prediction
  Time<Scalar> first_prediction_{};  // instant of that prediction [s]
  int whole_samples_{0};           // ⌊τ_d/Ts⌋
  Scalar dead_time_phase_{0};      // τ_d − ⌊τ_d/Ts⌋·Ts [s]
  int horizon_samples_{0};
  Scalar fire_weight_{1};          // Ts/(T_f + Ts), weight of the command-instant average
  Scalar kick_per_ampere_{0};      // K_t·L/(R·J): kick() per ampere [rad/s/A]
  Scalar onset_speed_{std::numeric_limits<Scalar>::quiet_NaN()};  // see onset_speed()
  Scalar onset_kick_{std::numeric_limits<Scalar>::quiet_NaN()};   // see onset_kick()
  int root_iterations_{0};   // see root_iterations()
  Scalar root_miss_{0};      // see root_miss() [rad]
  detail::DriveResponse<Scalar, 4, kMaxDeadTimeSamples> window_{};  // (θ, ω, i, I) at τ_d
  detail::DriveResponse<Scalar, 3, kMaxLookAheadSamples> look_{};  // (θ, ω, ω + kick) ahead
  int hint_{0};               // the last sample's crossing in look_ (0: none)
  //! the sub-steps of this sample's in-sample offsets after `first` and `second` (plan())
  typename DriveModel<Scalar>::SubstepSpan near_{}, far_{};
  int closed_form_steps_{0};  // see closed_form_steps()
  int drop_table_samples_{0};  // see drop_table_samples()
  CreepApproach<Scalar> creep_{};  // creep_speed > 0: the drop to ω_c before the command
  SpeedLoopWindup<Scalar> windup_{};  // the drive's loop unwinding its integral on the drop
  bool tables_ready_{false};
  bool closed_form_enabled_{true};
  bool configured_{false};
};

}  // namespace predstop
