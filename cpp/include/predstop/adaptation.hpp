#pragma once
//! \file adaptation.hpp
//! Learning across stops: between moves, the braking phase of the last stop (command instant
//! known, angle samples until rest) updates the belief of the braking deceleration
//! a = (T_b + T_c ± T_L)/J, the dead time τ_d and the brake lag τ_b (eq. 12–16 generalized) by a
//! robust maximum-a-posteriori Levenberg–Marquardt fit of the lagged-brake transient of kinematics.hpp,
//! so each stop counts by what it can tell (a slow stop says little about τ_d). The estimate
//! drifts as a random walk between stops (brake fade, load change), never leaves its plausibility
//! band, and can be reset, frozen and inspected. TerminalCorrection is the simple baseline: a
//! per-stop aim offset learned from the final error. Never used during a stop; allocation-free.

#include <Eigen/Core>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "predstop/detail/significance_gate.hpp"
#include "predstop/detail/small_spd.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/kinematics.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! What a braking phase identifies (the controller's braking model).
template <class Scalar>
struct BrakingModel {
  Scalar deceleration{Scalar(44)};  //!< a = (T_b + T_c ± T_L)/J once the brake has risen [rad/s²]
  Scalar dead_time{Scalar(0.02)};   //!< τ_d, command to brake action [s] (eq. 16)
  Scalar brake_lag{Scalar(0.005)};  //!< τ_b, first-order brake torque lag [s]
};

//! The braking model a predictive stop's parameters describe for motion in direction dir
//! (viscous friction left out: B·ω is < 0.2 % of a on `paper`).
template <class Scalar>
inline BrakingModel<Scalar> braking_model_of(const PredictiveStopParams<Scalar>& p,
                                             Scalar dir) noexcept {
  BrakingModel<Scalar> m;
  const Scalar d = dir < Scalar(0) ? Scalar(-1) : Scalar(1);
  m.deceleration = (p.brake_torque + p.coulomb_torque + d * p.load_torque) / p.inertia;
  m.dead_time = p.dead_time;
  m.brake_lag = p.brake_lag;
  return m;
}

//! Share of the deceleration that lags with the brake, a_b/a = T_b/(T_b + T_c ± T_L) [1].
template <class Scalar>
inline Scalar brake_share_of(const PredictiveStopParams<Scalar>& p, Scalar dir) noexcept {
  const Scalar d = dir < Scalar(0) ? Scalar(-1) : Scalar(1);
  const Scalar total = p.brake_torque + p.coulomb_torque + d * p.load_torque;
  const Scalar share = total > Scalar(0) ? p.brake_torque / total : Scalar(1);
  return share < Scalar(0) ? Scalar(0) : (share > Scalar(1) ? Scalar(1) : share);
}

//! A predictive stop's parameters carrying a learned braking model: J, T_c, B and T_L stay (the
//! controller's beliefs), T_b = J·a − T_c ∓ T_L so that braking_model_of() returns `m`, and τ_d, τ_b
//! are replaced. T_b is kept above what validate() needs to hold the load. A value the scalar
//! cannot carry (J·a under- or overflowing, a non-finite model) leaves that parameter as given, so
//! valid parameters stay valid.
template <class Scalar>
inline PredictiveStopParams<Scalar> with_braking_model(PredictiveStopParams<Scalar> p,
                                                       const BrakingModel<Scalar>& m,
                                                       Scalar dir) noexcept {
  const Scalar d = dir < Scalar(0) ? Scalar(-1) : Scalar(1);
  Scalar tb = p.inertia * m.deceleration - p.coulomb_torque - d * p.load_torque;
  const Scalar floor = Scalar(1.01) * std::abs(p.load_torque) - p.coulomb_torque;
  const Scalar tiny = Scalar(1e-3) * p.inertia * m.deceleration;
  if (tb < floor) tb = floor;
  if (tb < tiny) tb = tiny;
  if (detail::finite_positive(tb) && std::abs(p.load_torque) < tb + p.coulomb_torque &&
      detail::spring_back_fits(p.rest_compliance, tb + p.coulomb_torque))
    p.brake_torque = tb;
  if (detail::finite_non_negative(m.dead_time)) p.dead_time = m.dead_time;
  if (detail::finite_non_negative(m.brake_lag)) p.brake_lag = m.brake_lag;
  return p;
}

//! The brake's stop-to-stop spread for one direction of motion, as the learner has measured it.
//! Covers the actuation's repeatability from one stop to the next (what the belief's mean cannot
//! predict), not the uncertainty of the mean itself (BrakingLearner::std_dev).
template <class Scalar>
struct BrakingScatter {
  //! [s], 1σ stop-to-stop of the delay before the brake decelerates, τ_d + (a_b/a)·τ_b: the
  //! travel a landing sees from timing is ω·(τ_d + (a_b/a)·τ_b) (travel_during_brake_lag); one
  //! stop's angles separate τ_d from τ_b only with an observed dead time, their sum always.
  Scalar dead_time_std{0};
  //! [1], 1σ relative stop-to-stop spread of the braking deceleration a (a torque spread s_T
  //! of the brake alone shows as (a_b/a)·s_T).
  Scalar deceleration_rel_std{0};
  int stops{0};  //!< stops that entered the estimate (in the prior: the stops it counts as)
};

//! Settings of the braking learner. Units: a [rad/s²], τ [s], angles [rad], speeds [rad/s].
template <class Scalar>
struct BrakingLearnerParams {
  BrakingModel<Scalar> prior{};  //!< belief before the first stop (e.g. braking_model_of(model))
  //! σ of the prior; also the ceiling of the uncertainty (drift cannot widen it further).
  BrakingModel<Scalar> prior_std{Scalar(15), Scalar(0.008), Scalar(0.004)};
  BrakingModel<Scalar> lower{Scalar(5), Scalar(0), Scalar(0)};  //!< plausibility band min
  BrakingModel<Scalar> upper{Scalar(400), Scalar(0.1), Scalar(0.05)};  //!< plausibility band max
  //! Random-walk σ added before each stop (0: a constant plant). 0.1 rad/s² beside the trend
  //! below: wider lets a slow stop's noisy a undo what fast stops pinned.
  BrakingModel<Scalar> drift_std{Scalar(0.1), Scalar(2e-4), Scalar(2e-4)};
  //! A trend of a per stop (a brake that fades, a load that creeps): σ of the trend before the
  //! first stop (0: no trend, the random walk alone) and its own random walk per stop
  //! [rad/s² per stop]. The trend carries a forward between stops: a_next = a + ȧ.
  //! 0.1 (not wider): a trend still unsure after a few stops, carried forward, is noise on a
  //! constant plant.
  Scalar trend_prior_std{Scalar(0.1)};
  Scalar trend_drift_std{Scalar(0.02)};
  Scalar brake_share{Scalar(0.9)};         //!< a_b/a, the part that lags (brake_share_of) [1]
  //! b = B/J, the viscous deceleration per speed the stop's model adds to a (a + b·ω) [1/s]: the
  //! fit models it, or it learns its mean into a and the stop counts it twice; 0 = none
  Scalar viscous_rate{0};
  Scalar angle_noise_std{Scalar(1e-3)};    //!< σ of one angle sample [rad]
  //! σ of the angle and speed given at the command (the observer's θ̂, ω̂ the stop was predicted
  //! from) [rad], [rad/s]. About the observer's own error (a current observer: ω̂ ≈ 0.003 rad/s
  //! rms at 1 kHz): the fit then explains the stop from the state the predictor used, instead of
  //! trading a, τ_d, τ_b against a speed the predictor never saw.
  Scalar angle_prior_std{Scalar(1e-3)};
  Scalar speed_prior_std{Scalar(0.01)};
  //! σ of the spring-back once at rest [rad] (0: none fitted): brake pads and bearings hold the
  //! shaft on their presliding stiffness, so it settles back by a few 0.1 mrad whatever its speed
  //! was. Unmodeled, that deficit is learned into a as 2a²δ/ω² — large from a slow stop (+0.3
  //! rad/s² at 60 °/s on the mismatch plant, noise-free), which then overshoots a fast one.
  Scalar settle_prior_std{0};
  Scalar rest_angle_std{Scalar(5e-4)};     //!< σ of the final rest angle given (0: not used) [rad]
  Scalar robust_threshold{Scalar(3)};      //!< Huber threshold in σ: spikes are down-weighted [1]
  //! The brake's stop-to-stop spread (1σ) believed before the first stop, and how many stops
  //! that guess counts as (BrakingScatter). Datasheet scale by default: a spring-applied brake's
  //! engagement delay and torque are "mean values, subject to variation"; 0.5 ms of delay and
  //! 3 % of deceleration are the `field` scenario's assumptions. The learned spread replaces it
  //! as stops arrive (BrakingLearner::scatter).
  BrakingScatter<Scalar> scatter_prior{Scalar(5e-4), Scalar(0.03), 2};
  //! The spread's memory [stops]: the accumulated weight is capped there, so a spread that
  //! changes (a lining that wears) is followed over about that many stops.
  Scalar scatter_memory{Scalar(50)};
  int iterations{30};                      //!< Levenberg–Marquardt iterations per stop
  int min_samples{8};                      //!< fewer braking samples: the stop is not used
};

//! Validate learner settings; the Status names the first bad field.
template <class Scalar>
inline Status validate(const BrakingLearnerParams<Scalar>& p) noexcept {
  const auto in_band = [](Scalar v, Scalar lo, Scalar hi) {
    return is_finite(v) && is_finite(lo) && is_finite(hi) && lo < hi && v >= lo && v <= hi;
  };
  if (!in_band(p.prior.deceleration, p.lower.deceleration, p.upper.deceleration) ||
      !(p.lower.deceleration > Scalar(0)) ||
      !in_band(p.prior.dead_time, p.lower.dead_time, p.upper.dead_time) ||
      p.lower.dead_time < Scalar(0) ||
      !in_band(p.prior.brake_lag, p.lower.brake_lag, p.upper.brake_lag) ||
      p.lower.brake_lag < Scalar(0))
    return Status::InvalidPlausibilityBand;
  // The σ enter as variances: one whose square overflows (1e20 in float) would give an infinite
  // covariance from the start (prior) or at every stop (drift, command priors).
  const auto variance_ok = [](Scalar s) { return is_finite(s * s); };
  if (!detail::finite_positive(p.prior_std.deceleration) ||
      !detail::finite_positive(p.prior_std.dead_time) ||
      !detail::finite_positive(p.prior_std.brake_lag) ||
      !detail::finite_positive(p.angle_prior_std) || !detail::finite_positive(p.speed_prior_std) ||
      !variance_ok(p.prior_std.deceleration) || !variance_ok(p.prior_std.dead_time) ||
      !variance_ok(p.prior_std.brake_lag) || !variance_ok(p.angle_prior_std) ||
      !variance_ok(p.speed_prior_std) || !detail::finite_non_negative(p.settle_prior_std) ||
      !variance_ok(p.settle_prior_std))
    return Status::InvalidCovarianceBound;
  if (!detail::finite_non_negative(p.drift_std.deceleration) ||
      !detail::finite_non_negative(p.drift_std.dead_time) ||
      !detail::finite_non_negative(p.drift_std.brake_lag) ||
      !variance_ok(p.drift_std.deceleration) || !variance_ok(p.drift_std.dead_time) ||
      !variance_ok(p.drift_std.brake_lag))
    return Status::InvalidProcessNoise;
  if (!detail::finite_non_negative(p.trend_prior_std) ||
      !detail::finite_non_negative(p.trend_drift_std) || !variance_ok(p.trend_prior_std) ||
      !variance_ok(p.trend_drift_std))
    return Status::InvalidProcessNoise;
  if (!detail::finite_positive(p.scatter_prior.dead_time_std) ||
      !detail::finite_positive(p.scatter_prior.deceleration_rel_std) ||
      !variance_ok(p.scatter_prior.dead_time_std) || p.scatter_prior.deceleration_rel_std >= Scalar(1) ||
      p.scatter_prior.stops < 1 || !is_finite(p.scatter_memory) ||
      !(p.scatter_memory >= Scalar(p.scatter_prior.stops)))
    return Status::InvalidCovarianceBound;
  if (!(p.brake_share >= Scalar(0) && p.brake_share <= Scalar(1))) return Status::InvalidBrakeShare;
  if (!detail::finite_non_negative(p.viscous_rate)) return Status::InvalidFriction;
  if (!detail::finite_positive(p.angle_noise_std) || !detail::finite_non_negative(p.rest_angle_std) ||
      !detail::finite_positive(p.robust_threshold))
    return Status::InvalidMeasurementNoise;
  if (p.iterations < 1 || p.iterations > 100) return Status::InvalidIterations;
  if (p.min_samples < 6) return Status::InvalidMinSamples;
  return Status::Ok;
}

//! The learned trend of a is carried forward only where it stands out of its own σ: none within
//! kTrendGate σ, all beyond 2·kTrendGate σ (BrakingLearner::carried_trend). At 1 or 2 σ the trend's
//! noise still reached a constant plant (nominal moves 6–10 p99 0.071° against 0.052° off);
//! at 3: 0.071° (0.070° against 0.055° on seeds 201–400), mismatch 0.079–0.096° on four seed
//! sets, a 2 %/move fade still followed (0.134°).
inline constexpr double kTrendGate = 3.0;

//! The same gate on the learned model's change from its prior (BrakingLearner::carried_model),
//! in Mahalanobis σ.
inline constexpr double kModelGate = 3.0;

//! What the last stop told the learner (inspection).
template <class Scalar>
struct BrakingFit {
  Status status{Status::NotConfigured};  //!< Ok: the stop updated the belief
  int samples{0};                 //!< braking samples used
  int dropped{0};                 //!< samples dropped (buffer full, before the command)
  int faults{0};                  //!< faulted or non-finite samples ignored
  int iterations{0};              //!< Levenberg–Marquardt iterations run
  Scalar residual_rms{0};         //!< rms of the angle residuals after the fit [rad]
  Scalar noise_ratio{1};          //!< √(χ²/dof): > 1 widens this stop's uncertainty [1]
  //! lag-1 autocorrelation ρ of the angle residuals (in [0, 0.9]): (1+ρ)/(1−ρ) widens it too [1]
  Scalar residual_correlation{0};
  BrakingModel<Scalar> fitted{};  //!< this stop's own model, the fit's posterior mean (in the band)
  BrakingModel<Scalar> alone_std{};  //!< σ this stop alone would give (no prior): what it tells
  Scalar command_angle{0};        //!< fitted angle at the command [rad]
  Scalar command_speed{0};        //!< fitted speed at the command (signed) [rad/s]
  Scalar predicted_rest{0};       //!< rest angle of the fitted model [rad]
  Scalar settle{0};               //!< spring-back once at rest, against the motion (settle_prior_std) [rad]
  //! This stop against the belief, in σ of what a stop of the learned spread would differ by:
  //! the delay τ_d + (a_b/a)·τ_b and the deceleration a (0: the stop told nothing about it) [1]
  Scalar delay_z{0};
  Scalar deceleration_z{0};
  //! Weight of this stop in the belief: 1, or robust_threshold/z for an outlier stop (Huber) [1]
  Scalar stop_weight{1};
};

//! Learns the braking model from whole stops, per direction of motion. Capacity = braking
//! samples kept per stop, the drive's choice: the learner's memory is 2·Capacity·sizeof(Scalar)
//! (the samples' times and angles: 8 B per sample in float, 16 B in double; 1 s at 1 kHz in float
//! = 8 KB) plus a fixed part of about 450 Scalars (1.8 KB in float: the fit's 6×6 work matrices,
//! both directions' beliefs, the last fit).
//! A stop longer than Capacity samples keeps its first Capacity (BrakingFit::dropped).
template <class Scalar, int Capacity = 512>
class BrakingLearner {
  static_assert(Capacity >= 1, "a learner keeps at least one sample per stop");

 public:
  static constexpr int kModel = 3;   // a, τ_d, τ_b
  static constexpr int kParams = 6;  // + angle and speed at the command, spring-back (nuisance)
  using ModelMatrix = Eigen::Matrix<Scalar, kModel, kModel>;
  using ModelVector = Eigen::Matrix<Scalar, kModel, 1>;

  //! Validate and adopt settings; starts from the prior (both directions). Not real-time.
  Status configure(const BrakingLearnerParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    priors_[0] = priors_[1] = params_.prior;
    reset();
    return s;
  }

  //! The prior of one direction of motion (+1: along +θ, −1: along −θ), e.g. a commissioned
  //! load that helps one direction and resists the other (braking_model_of(p, direction)); that
  //! direction's belief restarts from it. Outside the band → InvalidPlausibilityBand.
  Status set_prior(int direction, const BrakingModel<Scalar>& prior) noexcept {
    BrakingLearnerParams<Scalar> p = params_;
    p.prior = prior;
    if (const Status s = validate(p); s != Status::Ok) return s;
    priors_[index(direction)] = prior;
    reset_direction(index(direction));
    return Status::Ok;
  }

  //! Back to the prior (e.g. a brake was replaced); settings stay.
  void reset() noexcept {
    reset_direction(0);
    reset_direction(1);
    last_ = 0;
    recording_ = false;
    count_ = 0;
    fit_ = BrakingFit<Scalar>{};
  }

  //! Freeze: finish_stop() still fits and reports, but the belief stays unchanged.
  void set_frozen(bool frozen) noexcept { frozen_ = frozen; }
  bool frozen() const noexcept { return frozen_; }

  //! The lagging share a_b/a to assume from the next stop on (e.g. after the model changed).
  Status set_brake_share(Scalar share) noexcept {
    if (!(share >= Scalar(0) && share <= Scalar(1))) return Status::InvalidBrakeShare;
    params_.brake_share = share;
    return Status::Ok;
  }

  //! σ of the angle and speed given at the command (angle_prior_std, speed_prior_std) from the
  //! next finish_stop() on [rad], [rad/s]: e.g. wider for a stop whose observer ran on a model
  //! that its move's identification then corrected. <= 0 or non-finite → InvalidCovarianceBound.
  Status set_command_prior_std(Scalar angle_std, Scalar speed_std) noexcept {
    if (!detail::finite_positive(angle_std) || !detail::finite_positive(speed_std) ||
        !is_finite(angle_std * angle_std) || !is_finite(speed_std * speed_std))
      return Status::InvalidCovarianceBound;
    params_.angle_prior_std = angle_std;
    params_.speed_prior_std = speed_std;
    return Status::Ok;
  }

  //! The viscous rate b = B/J to assume from the next stop on (see viscous_rate) [1/s].
  Status set_viscous_rate(Scalar rate) noexcept {
    if (!detail::finite_non_negative(rate)) return Status::InvalidFriction;
    params_.viscous_rate = rate;
    return Status::Ok;
  }

  //! The noise of the next stops' samples: σ of one angle sample and of the rest angle [rad]
  //! (rest 0: not used), e.g. when the sensor or the number of rest samples changes.
  Status set_measurement_noise(Scalar angle_noise_std, Scalar rest_angle_std) noexcept {
    if (!detail::finite_positive(angle_noise_std) || !detail::finite_non_negative(rest_angle_std))
      return Status::InvalidMeasurementNoise;
    params_.angle_noise_std = angle_noise_std;
    params_.rest_angle_std = rest_angle_std;
    return Status::Ok;
  }

  //! Start recording a stop: the instant the brake command was issued [s] and the estimated
  //! angle [rad], (signed) speed [rad/s] and (signed) acceleration [rad/s²] at that instant; the
  //! sign of the speed is the direction of the move (the belief it updates). The acceleration is
  //! what the drive keeps
  //! producing until the brake acts (a speed loop still settling): without it the extra travel
  //! and the higher speed at the brake's onset would be learned as dead time. `kick` is the speed
  //! the motor current's decay adds once the bridge is switched off at the brake's onset
  //! (K_t·i·L/(R·J), signed; DriveAwareStop::onset_kick()): the stop predicts it, so the fit must
  //! too, or it is learned as brake lag. Non-finite input → NonFiniteSample and nothing is recorded.
  Status begin_stop(Time<Scalar> command_time, Scalar angle, Scalar speed,
                    Scalar acceleration = Scalar(0), Scalar kick = Scalar(0)) noexcept {
    recording_ = false;
    count_ = 0;
    fit_ = BrakingFit<Scalar>{};
    if (!configured_) return fit_.status = Status::NotConfigured;
    if (!is_finite(command_time) || !is_finite(angle) || !is_finite(speed) || speed == Scalar(0) ||
        !is_finite(acceleration) || !is_finite(kick))
      return fit_.status = Status::NonFiniteSample;
    command_time_ = command_time;
    command_angle_ = angle;
    command_speed_ = speed;
    command_acceleration_ = speed < Scalar(0) ? -acceleration : acceleration;  // along the motion
    command_kick_ = speed < Scalar(0) ? -kick : kick;
    observed_dead_time_std_ = Scalar(0);
    last_ = speed < Scalar(0) ? 1 : 0;
    recording_ = true;
    return Status::Ok;
  }

  //! Replace the drive's acceleration through the dead time and the kick given at begin_stop()
  //! (signed, as there), e.g. re-predicted once the move has identified the drive: a first stop
  //! predicted with the commissioned inertia (30 % off) put its onset speed off by ~0.03 rad/s,
  //! and the fit learned that as brake lag (+4…+6 ms at 7–14 σ). Between begin_stop() and
  //! finish_stop(); non-finite → NonFiniteSample, the values of begin_stop() kept.
  Status revise_drive_motion(Scalar acceleration, Scalar kick) noexcept {
    if (!recording_) return Status::NotConfigured;
    if (!is_finite(acceleration) || !is_finite(kick)) return Status::NonFiniteSample;
    command_acceleration_ = command_speed_ < Scalar(0) ? -acceleration : acceleration;
    command_kick_ = command_speed_ < Scalar(0) ? -kick : kick;
    return Status::Ok;
  }

  //! A direct measurement of this stop's dead time [s] with its σ [s], e.g. the instant the
  //! drive's current collapsed when its bridge switched off (bridge and brake on one dead time):
  //! one more residual of the fit, so the angle samples are left to separate τ_b and a. Between
  //! begin_stop() and finish_stop(); non-finite, negative or σ <= 0 → InvalidMeasurementNoise.
  Status observe_dead_time(Scalar dead_time, Scalar std) noexcept {
    if (!recording_) return Status::NotConfigured;
    if (!detail::finite_non_negative(dead_time) || !detail::finite_positive(std))
      return Status::InvalidMeasurementNoise;
    observed_dead_time_ = dead_time;
    observed_dead_time_std_ = std;
    return Status::Ok;
  }

  //! One angle sample of the braking phase (from the command until rest). Prefer the measured
  //! angle: an observer's θ̂ lags while the deceleration changes and biases τ_d. A sample with
  //! flags != 0 or a non-finite value is not recorded (Fault / NonFiniteSample).
  Status add_sample(Time<Scalar> time, Scalar angle, std::uint8_t flags = 0) noexcept {
    if (!recording_) return Status::NotConfigured;
    if (flags != 0 || !is_finite(time) || !is_finite(angle)) {
      ++fit_.faults;
      return flags != 0 ? Status::Fault : Status::NonFiniteSample;
    }
    if (time < command_time_ || count_ >= Capacity) {
      ++fit_.dropped;
      return Status::Ok;
    }
    times_[static_cast<std::size_t>(count_)] = elapsed<Scalar>(time, command_time_);
    angles_[static_cast<std::size_t>(count_)] = angle - command_angle_;
    ++count_;
    return Status::Ok;
  }

  //! End of the stop: fit its braking phase and (unless frozen) update the belief of its
  //! direction, mean and spread. rest_angle is the final rest angle [rad] (NaN: not used).
  //! Returns the fit's status (TooFewSamples when the stop cannot tell anything: the belief
  //! stays). Not real-time, but bounded: at most `iterations` Levenberg–Marquardt steps of one
  //! pass over the samples each (analytic Jacobian, the transient's exponential by recurrence),
  //! no heap, < 1 KB of stack in float (bench/RESULTS.md: ≤ 0.62 M instructions on a Cortex-M4F
  //! for stops of up to 242 samples, 848 B of stack).
  Status finish_stop(Scalar rest_angle) noexcept {
    if (!recording_) return Status::NotConfigured;
    recording_ = false;
    fit_.samples = count_;
    if (count_ < params_.min_samples) return fit_.status = Status::TooFewSamples;
    const bool use_rest = is_finite(rest_angle) && params_.rest_angle_std > Scalar(0);
    rest_ = use_rest ? rest_angle - command_angle_ : Scalar(0);
    return fit(use_rest);
  }

  //! Current belief of a direction of motion (+1 / −1; inside the plausibility band); without a
  //! direction, that of the last stop begun (+1 before any).
  BrakingModel<Scalar> model(int direction) const noexcept {
    return model_of(belief_[index(direction)].mean);
  }
  BrakingModel<Scalar> model() const noexcept { return model_of(belief_[last_].mean); }
  //! Standard deviation of each estimate of the mean (√ of the covariance diagonal).
  BrakingModel<Scalar> std_dev(int direction) const noexcept {
    return std_of(belief_[index(direction)].cov);
  }
  BrakingModel<Scalar> std_dev() const noexcept { return std_of(belief_[last_].cov); }
  //! The brake's learned stop-to-stop spread for a direction (+1 / −1): what one stop differs
  //! from the mean by, beside the mean's own uncertainty std_dev().
  BrakingScatter<Scalar> scatter(int direction) const noexcept {
    const Belief& b = belief_[index(direction)];
    return BrakingScatter<Scalar>{std::sqrt(b.delay.var), std::sqrt(b.decel.var), b.scatter_stops};
  }
  //! The learned trend of a per stop [rad/s² per stop] and its σ (0 without a trend prior).
  Scalar trend(int direction) const noexcept { return belief_[index(direction)].trend; }
  Scalar trend() const noexcept { return belief_[last_].trend; }
  Scalar trend_std(int direction) const noexcept {
    return std::sqrt(belief_[index(direction)].trend_var);
  }
  Scalar trend_std() const noexcept { return std::sqrt(belief_[last_].trend_var); }
  //! Covariance of (a [rad/s²], τ_d [s], τ_b [s]).
  const ModelMatrix& covariance(int direction) const noexcept {
    return belief_[index(direction)].cov;
  }
  const ModelMatrix& covariance() const noexcept { return belief_[last_].cov; }
  //! Stops that updated the belief of a direction; without one, of both.
  int stops(int direction) const noexcept { return belief_[index(direction)].stops; }
  int stops() const noexcept { return belief_[0].stops + belief_[1].stops; }
  //! The prior of a direction (BrakingLearnerParams::prior unless set_prior() changed it).
  const BrakingModel<Scalar>& prior(int direction) const noexcept {
    return priors_[index(direction)];
  }
  const BrakingFit<Scalar>& last_fit() const noexcept { return fit_; }
  //! Samples recorded in this stop, and the i-th one's time since the command [s] (0 <= i <
  //! recorded(); kept relative, so a float build resolves them at any uptime).
  int recorded() const noexcept { return count_; }
  Scalar sample_time(int i) const noexcept { return times_[static_cast<std::size_t>(i)]; }
  const BrakingLearnerParams<Scalar>& params() const noexcept { return params_; }

  //! The belief for the next stop along `direction`: carried_model() with the carried trend,
  //! a + ȧ (in the band); without a direction, the last stop's.
  BrakingModel<Scalar> predicted_model(int direction) const noexcept {
    const int i = index(direction);
    BrakingModel<Scalar> m = carried_model(direction);
    if (!frozen_) {
      const Scalar a = m.deceleration + carried_trend(belief_[i]);
      const Scalar lo = params_.lower.deceleration, hi = params_.upper.deceleration;
      m.deceleration = a < lo ? lo : (a > hi ? hi : a);
    }
    return m;
  }
  BrakingModel<Scalar> predicted_model() const noexcept { return predicted_model(direction_of(last_)); }

  //! The controller's parameters with the belief for the next stop along dir (predicted_model(),
  //! see with_braking_model()).
  PredictiveStopParams<Scalar> apply(const PredictiveStopParams<Scalar>& p,
                                     Scalar dir) const noexcept {
    return with_braking_model(p, predicted_model(dir < Scalar(0) ? -1 : 1), dir);
  }

  //! Speed magnitude when the brake acts, after the dead time τ_d at the drive's acceleration
  //! along the motion (eq. 16 with the drive still accelerating), plus the kick of the motor
  //! current's decay at the bridge's cut-off (along the motion) [rad/s].
  static Scalar onset_speed(Scalar w0, Scalar td, Scalar drive_acceleration = Scalar(0),
                            Scalar kick = Scalar(0)) noexcept {
    const Scalar w = w0 + drive_acceleration * td + kick;
    return w > Scalar(0) ? w : Scalar(0);
  }

  //! The trend carried into the next stop: ȧ where it stands out of its σ, shrunk towards 0
  //! where it does not (z = |ȧ|/σ_ȧ: none at z <= kTrendGate, all from 2·kTrendGate on). A trend
  //! still within its noise, carried forward, is noise on a constant plant.
  Scalar carried_trend(int direction) const noexcept {
    return carried_trend(belief_[index(direction)]);
  }
  Scalar carried_trend() const noexcept { return carried_trend(belief_[last_]); }

  //! The learned model carried into the next stop: the prior plus the learned change, where that
  //! change stands out of the belief's own uncertainty (z = Mahalanobis distance of model() from
  //! the prior under covariance(); gated_share with kModelGate). On a plant that equals the
  //! commissioned model, the belief's noise then stays out of the stop.
  BrakingModel<Scalar> carried_model(int direction) const noexcept {
    const int i = index(direction);
    const ModelVector prior(priors_[i].deceleration, priors_[i].dead_time, priors_[i].brake_lag);
    const ModelVector m = detail::gated_estimate<Scalar, kModel>(prior, belief_[i].mean,
                                                                 belief_[i].cov, Scalar(kModelGate));
    return model_of(m);
  }
  BrakingModel<Scalar> carried_model() const noexcept { return carried_model(direction_of(last_)); }

  //! Travel since the command at time s after it for a model x = (a, τ_d, τ_b, ·, w0) [rad]:
  //! the drive's motion until the brake acts (speed w0, acceleration along the motion), then the
  //! lagged brake transient from onset_speed() (with the kick); stop_time is that transient's rest
  //! instant (brake_transient_stop_time of the onset speed).
  static Scalar travel(Scalar s, Scalar a, Scalar td, Scalar tb, Scalar w0, Scalar share,
                       Scalar stop_time, Scalar drive_acceleration = Scalar(0),
                       Scalar kick = Scalar(0), Scalar viscous_rate = Scalar(0)) noexcept {
    if (s <= td) return driven(w0, drive_acceleration, s);
    const Scalar w1 = onset_speed(w0, td, drive_acceleration, kick);
    return driven(w0, drive_acceleration, td) +
           brake_transient(w1, share * a, a, tb, s - td, stop_time).travel -
           brake_transient_viscous_loss(w1, share * a, a, tb, viscous_rate, s - td, stop_time);
  }

 private:
  using Vector = Eigen::Matrix<Scalar, kParams, 1>;
  using Matrix = Eigen::Matrix<Scalar, kParams, kParams>;
  static constexpr Scalar sq(Scalar x) noexcept { return x * x; }

  //! The spread's residuals are winsorized at kScatterClip σ (z² → min(z², c²)) and divided by
  //! kScatterClipMean = E[min(z², c²)] of a unit normal, (2Φ(c) − 1) − 2cφ(c) + 2c²(1 − Φ(c)),
  //! so the estimate stays unbiased on normal scatter. c = 2 bounds what one glitch stop adds:
  //! at most (c²/E − 1) = 3.3 stop-variances, +8 % on σ after 20 stops (c = 3: +18 %), for an
  //! efficiency of 88 % of the plain variance on normal scatter (σ's standard error at 20 stops
  //! 17 % instead of 16 %).
  static constexpr Scalar kScatterClip = Scalar(2);
  static constexpr Scalar kScatterClipMean = Scalar(0.920536);
  //! The fit's prior spread F = kFitSpread·S (predict()); update_belief() conditions the mean on
  //! what the stop alone tells, whatever F the fit used. A wider F (4) was meant to keep a spread
  //! still learned too small from shrinking each stop onto the mean; measured, it did not help
  //! (20 stops of 1 ms from the 0.5 ms prior: σ̂ 0.82 of the truth with 4, 0.85 with 1).
  static constexpr Scalar kFitSpread = Scalar(1);

  struct Point {
    Scalar a, td, tb, w0;  // model (w0 = speed magnitude at the command)
    Scalar theta0;         // angle offset at the command (relative to the given angle)
    Scalar settle;         // spring-back once at rest, against the motion [rad]
  };

  //! A model point ready to be evaluated at any sample: its brake transient's duration, the
  //! onset speed, and the travel through the dead time and once at rest (spring-back apart).
  struct Eval {
    Point q;
    Scalar us;         // stop_time(q)
    Scalar w1;         // onset speed
    Scalar driven_td;  // travel through the dead time
    Scalar rest;       // travel once the transient has ended, without the spring-back
    Scalar em1_us;     // lag_expm1(τ_b, u_s)
  };

  //! The transient's exponential along one pass over the samples: em1 = e^{−u/τ_b} − 1 at the
  //! last u, and at the next one u + Δ from the ratio over the step, em1' = em1 + r + em1·r with
  //! r = e^{−Δ/τ_b} − 1 (no cancellation: every term has one sign), so a pass evaluates one
  //! exponential per change of step instead of one per sample (its rounding grows by about an
  //! ulp per sample: 3e-5 relative after 250 float samples, far below the angle noise).
  struct ExpCache {
    Scalar u{-1}, lag{-1}, em1{0};
    Scalar step{-1}, ratio{0};
  };

  //! A learned stop-to-stop spread: its variance and accumulated weight (in stops, the
  //! prior's included).
  struct Spread {
    Scalar var{0};
    Scalar weight{0};
  };

  //! The belief of one direction of motion.
  struct Belief {
    ModelVector mean{ModelVector::Zero()};
    ModelMatrix cov{ModelMatrix::Identity()};
    Scalar trend{0};                             // ȧ per stop
    Scalar trend_var{0};
    ModelVector trend_cov{ModelVector::Zero()};  // cov(ȧ, model)
    Spread delay{};  // τ_d + share·τ_b [s]
    Spread decel{};  // a, relative [1]
    int stops{0};
    int scatter_stops{0};
  };

  //! What one stop says about one projection cᵀ(a, τ_d, τ_b) of the model.
  struct Projection {
    bool informative{false};
    Scalar spread{0};     // s = cᵀSc, the spread's variance the fit assumed
    Scalar deviation{0};  // the stop's own value less the predicted mean
    Scalar variance{0};   // variance of that deviation, V = p + s + r
    Scalar z{0};          // the deviation in σ of V (robust())
  };

  static int index(int direction) noexcept { return direction < 0 ? 1 : 0; }
  static int direction_of(int i) noexcept { return i == 1 ? -1 : 1; }
  static BrakingModel<Scalar> model_of(const ModelVector& m) noexcept {
    return BrakingModel<Scalar>{m(0), m(1), m(2)};
  }
  static BrakingModel<Scalar> std_of(const ModelMatrix& c) noexcept {
    return BrakingModel<Scalar>{std::sqrt(c(0, 0)), std::sqrt(c(1, 1)), std::sqrt(c(2, 2))};
  }

  void reset_direction(int i) noexcept {
    Belief& b = belief_[i];
    const BrakingModel<Scalar>& p = priors_[i];
    b.mean << p.deceleration, p.dead_time, p.brake_lag;
    b.cov.setZero();
    b.cov.diagonal() << sq(params_.prior_std.deceleration), sq(params_.prior_std.dead_time),
        sq(params_.prior_std.brake_lag);
    b.trend = Scalar(0);
    b.trend_var = sq(params_.trend_prior_std);
    b.trend_cov.setZero();
    b.delay = Spread{sq(params_.scatter_prior.dead_time_std), Scalar(params_.scatter_prior.stops)};
    b.decel = Spread{sq(params_.scatter_prior.deceleration_rel_std),
                     Scalar(params_.scatter_prior.stops)};
    b.stops = 0;
    b.scatter_stops = 0;
  }

  Scalar carried_trend(const Belief& b) const noexcept {
    const Scalar sd = std::sqrt(b.trend_var);
    if (!(sd > Scalar(0))) return b.trend;
    return detail::gated_share(std::abs(b.trend) / sd, Scalar(kTrendGate)) * b.trend;
  }

  //! The drive's travel through the dead time u <= τ_d (a decelerating drive comes to rest on
  //! its own) [rad].
  static Scalar driven(Scalar w0, Scalar drive_acceleration, Scalar u) noexcept {
    if (drive_acceleration < Scalar(0) && w0 + drive_acceleration * u < Scalar(0))
      return w0 * w0 / (Scalar(-2) * drive_acceleration);
    return travel_during_delay(w0, drive_acceleration, u);
  }

  Point point_of(const Vector& x) const noexcept {
    return Point{x(0), x(1), x(2), x(4), x(3), x(5)};
  }

  //! Clamp a parameter vector into the plausibility band (a model the fit may evaluate).
  void clamp(Vector& x) const noexcept {
    const auto c = [](Scalar v, Scalar lo, Scalar hi) { return v < lo ? lo : (v > hi ? hi : v); };
    x(0) = c(x(0), params_.lower.deceleration, params_.upper.deceleration);
    x(1) = c(x(1), params_.lower.dead_time, params_.upper.dead_time);
    x(2) = c(x(2), params_.lower.brake_lag, params_.upper.brake_lag);
    if (x(4) < Scalar(1e-6)) x(4) = Scalar(1e-6);
  }

  //! The transient's travel v after the onset, before its rest instant, less the viscous loss
  //! (travel()'s terms, with the exponential from or into the cache) [rad].
  Scalar transient(const Eval& e, Scalar v, ExpCache& cache) const noexcept {
    if (!(e.w1 > Scalar(0))) return Scalar(0);
    const Scalar lag = e.q.tb;
    if (!(v == cache.u && lag == cache.lag)) {
      const Scalar step = v - cache.u;
      if (lag == cache.lag && lag > Scalar(0) && step > Scalar(0)) {
        // Steps equal within 1e-4 share the ratio: float sample times differ by their rounding
        // (7e-6 of a 1 ms step at 0.1 s); the ratio's error, ≤ 1e-4·Δ/τ_b per step, stays
        // below 1e-8 rad of travel over a stop.
        if (!(std::abs(step - cache.step) <= Scalar(1e-4) * step)) {
          cache.step = step;
          cache.ratio = detail::lag_expm1(lag, step);
        }
        cache.em1 = cache.em1 + cache.ratio + cache.em1 * cache.ratio;
      } else {
        cache.em1 = detail::lag_expm1(lag, v);
        cache.step = Scalar(-1);
      }
      cache.u = v;
      cache.lag = lag;
    }
    const Scalar ab = params_.brake_share * e.q.a;
    const Scalar b = params_.viscous_rate;
    const Scalar loss = b > Scalar(0)
                            ? detail::lagged_viscous_loss(e.w1, ab, e.q.a, lag, b, v, cache.em1)
                            : Scalar(0);
    return detail::lagged_travel(e.w1, ab, e.q.a, lag, v, cache.em1) - loss;
  }

  Eval prepare(const Vector& x) const noexcept {
    Eval e;
    e.q = point_of(x);
    e.w1 = onset_speed(e.q.w0, e.q.td, command_acceleration_, command_kick_);
    e.us = brake_transient_stop_time(e.w1, params_.brake_share * e.q.a, e.q.a, e.q.tb);
    e.driven_td = driven(e.q.w0, command_acceleration_, e.q.td);
    ExpCache none;
    e.rest = e.driven_td + transient(e, e.us, none);
    e.em1_us = none.em1;
    return e;
  }

  //! The model's travel from the command at time s later, spring-back included, along the
  //! motion (travel() less the spring-back once at rest) [rad].
  Scalar model_travel(const Eval& e, Scalar s, ExpCache& cache) const noexcept {
    const Scalar back = s >= e.q.td + e.us ? e.q.settle : Scalar(0);
    if (s <= e.q.td) return driven(e.q.w0, command_acceleration_, s) - back;
    const Scalar u = s - e.q.td;
    if (u >= e.us) return e.rest - back;
    return e.driven_td + transient(e, u, cache) - back;
  }

  //! Rows of the fit: the samples, the rest angle, the observed dead time.
  int rows(bool use_rest) const noexcept {
    return count_ + (use_rest ? 1 : 0) + (observed_dead_time_std_ > Scalar(0) ? 1 : 0);
  }

  //! Normalized residual of row k at model point e.
  Scalar residual(const Eval& e, int k, bool use_rest, ExpCache& cache) const noexcept {
    const Scalar dir = command_speed_ < Scalar(0) ? Scalar(-1) : Scalar(1);
    if (k < count_) {
      const auto i = static_cast<std::size_t>(k);
      return (angles_[i] - (e.q.theta0 + dir * model_travel(e, times_[i], cache))) /
             params_.angle_noise_std;
    }
    if (use_rest && k == count_)
      return (rest_ - (e.q.theta0 + dir * (e.rest - e.q.settle))) / params_.rest_angle_std;
    return (observed_dead_time_ - e.q.td) / observed_dead_time_std_;
  }

  //! Robust (Huber) weight of a normalized residual.
  Scalar huber(Scalar r) const noexcept {
    const Scalar c = params_.robust_threshold;
    const Scalar m = std::abs(r);
    return m <= c ? Scalar(1) : c / m;
  }

  //! ∂M/∂(a, τ_d, τ_b, w0) of the model's travel M at time s after the command, for point e
  //! whose transient's exponential at s (if s falls within it) is in `cache`. Analytic: with
  //! v = s − τ_d within the transient, T(v) = w1 v − ½a v² + a_b τ_b (v + τ_b(e^{−v/τ_b} − 1)),
  //! ∂T/∂v = ω(v); once at rest v = u_s, where ω(u_s) = 0 (its own shift drops out), and the
  //! viscous loss L (∂L/∂v = b·T) follows u_s through u_s' = −(∂ω/∂x)/(∂ω/∂v). The drive's
  //! travel through τ_d, D = w0 τ_d + ½α τ_d², and w1 = w0 + α τ_d + kick complete it.
  void travel_gradient(const Eval& e, Scalar s, const ExpCache& cache, Scalar out[4]) const noexcept {
    const Scalar acc = command_acceleration_;
    const Scalar w0 = e.q.w0, td = e.q.td;
    out[0] = out[1] = out[2] = out[3] = Scalar(0);  // a, τ_d, τ_b, w0
    const bool drive_stops = acc < Scalar(0) && w0 + acc * (s <= td ? s : td) < Scalar(0);
    if (s <= td) {
      out[3] = drive_stops ? w0 / -acc : s;
      return;
    }
    out[1] = drive_stops ? Scalar(0) : w0 + acc * td;  // ∂D/∂τ_d
    out[3] = drive_stops ? w0 / -acc : td;               // ∂D/∂w0
    if (!(e.w1 > Scalar(0))) return;
    const Scalar u = s - td;
    const bool resting = u >= e.us;
    const Scalar v = resting ? e.us : u;
    const Scalar tau = e.q.tb, a = e.q.a, share = params_.brake_share, ab = share * a;
    Scalar em1 = Scalar(0);
    if (tau > Scalar(0))
      em1 = resting ? e.em1_us
                    : (cache.u == v && cache.lag == tau ? cache.em1 : detail::lag_expm1(tau, v));
    const Scalar ex = tau > Scalar(0) ? em1 + Scalar(1) : Scalar(0);  // e^{−v/τ_b}
    const Scalar b = params_.viscous_rate;
    // T's and L's partial derivatives at fixed v.
    Scalar t_a = -Scalar(0.5) * v * v + share * tau * (v + tau * em1);
    Scalar t_tau = ab * (v + Scalar(2) * tau * em1 + v * ex);
    Scalar t_w1 = v;
    if (b > Scalar(0)) {
      t_a -= b * (-v * v * v / Scalar(6) + share * tau * (Scalar(0.5) * v * v - tau * v - tau * tau * em1));
      t_tau -= b * ab * (Scalar(0.5) * v * v - Scalar(2) * tau * v - Scalar(3) * tau * tau * em1 - tau * v * ex);
      t_w1 -= b * Scalar(0.5) * v * v;
    }
    Scalar dv_a = 0, dv_tau = 0, dv_w1 = 0, dv_td = -1;  // ∂v/∂x
    Scalar m_v = Scalar(0);                                // ∂(T − L)/∂v
    if (resting) {
      // u_s(a, τ_b, w1) from ω(u_s) = 0.
      const Scalar dw_dv = -a + ab * ex;
      if (dw_dv < Scalar(0)) {
        dv_a = -(-v + share * tau * (Scalar(1) - ex)) / dw_dv;
        dv_tau = -(ab * ((Scalar(1) - ex) - (tau > Scalar(0) ? v / tau : Scalar(0)) * ex)) / dw_dv;
        dv_w1 = Scalar(-1) / dw_dv;
      }
      dv_td = 0;
      // ω(u_s) = 0: only the viscous loss moves with v.
      if (b > Scalar(0)) m_v = -b * (e.w1 * v - Scalar(0.5) * a * v * v + ab * tau * (v + tau * em1));
    } else {
      m_v = e.w1 - a * v - ab * tau * em1;  // ω(v)
      if (b > Scalar(0)) m_v -= b * (e.w1 * v - Scalar(0.5) * a * v * v + ab * tau * (v + tau * em1));
    }
    const Scalar dw1_td = acc;  // ∂w1/∂τ_d, ∂w1/∂w0 = 1
    const Scalar m_w1 = t_w1 + m_v * dv_w1;
    out[0] += t_a + m_v * dv_a;
    out[2] += t_tau + m_v * dv_tau;
    out[1] += m_w1 * dw1_td + m_v * dv_td;
    out[3] += m_w1;
  }

  //! One pass over the rows at (z, x): returns the robust cost |z|² + Σ Huber loss (×2), and
  //! gives the Huber-weighted information Σ w·j jᵀ and gradient Σ w·r·j in x, j = ∂r/∂x
  //! (travel_gradient; the angle offset and the spring-back enter linearly), and the largest
  //! |r| of all rows and of the angle samples (peaks).
  Scalar information(const Vector& z, const Vector& x, bool use_rest, int n, Matrix& info,
                     Vector& grad, Scalar peaks[2]) const noexcept {
    const Eval e = prepare(x);
    const Scalar dir = command_speed_ < Scalar(0) ? Scalar(-1) : Scalar(1);
    const Scalar t = params_.robust_threshold;
    Scalar cost = z.squaredNorm();
    peaks[0] = peaks[1] = Scalar(0);
    info.setZero();
    grad.setZero();
    ExpCache cache;  // one pass: the exponential follows the samples
    for (int k = 0; k < n; ++k) {
      const Scalar r = residual(e, k, use_rest, cache);
      const Scalar m = std::abs(r);
      cost += m <= t ? m * m : Scalar(2) * t * m - t * t;  // Huber loss (×2)
      if (m > peaks[0]) peaks[0] = m;
      if (k < count_ && m > peaks[1]) peaks[1] = m;
      Vector j = Vector::Zero();
      if (k <= count_ && (k < count_ || use_rest)) {
        const bool sample = k < count_;
        const Scalar inv = Scalar(1) / (sample ? params_.angle_noise_std : params_.rest_angle_std);
        const Scalar s = sample ? times_[static_cast<std::size_t>(k)] : e.q.td + e.us + Scalar(1);
        Scalar g[4];
        travel_gradient(e, s, cache, g);
        j(0) = -dir * inv * g[0];
        j(1) = -dir * inv * g[1];
        j(2) = -dir * inv * g[2];
        j(4) = -dir * inv * g[3];
        j(3) = -inv;
        if (!sample || s >= e.q.td + e.us) j(5) = dir * inv;
      } else {
        j(1) = Scalar(-1) / observed_dead_time_std_;
      }
      const Scalar w = huber(r);
      for (int a = 0; a < kParams; ++a) {
        const Scalar wa = w * j(a);
        grad(a) += wa * r;
        for (int b = 0; b <= a; ++b) info(a, b) += wa * j(b);
      }
    }
    for (int a = 0; a < kParams; ++a)
      for (int b = a + 1; b < kParams; ++b) info(a, b) = info(b, a);
    return cost;
  }

  //! hz ← Lᵀ hx L + I, the information in the whitened z (scratch: storage for hx L).
  static void whitened_information(const Matrix& hx, const Matrix& l, Matrix& scratch,
                                   Matrix& hz) noexcept {
    scratch.noalias() = hx.lazyProduct(l);
    hz.noalias() = l.transpose().lazyProduct(scratch);
    hz.diagonal().array() += Scalar(1);
  }

  //! The learned spread as a covariance of the stop's own (a, τ_d, τ_b) about the mean: the
  //! delay's on τ_d (the angles see τ_d + share·τ_b), the deceleration's relative to a.
  static ModelMatrix spread_matrix(const Belief& b, Scalar a) noexcept {
    ModelMatrix s = ModelMatrix::Zero();
    s(0, 0) = b.decel.var * a * a;
    s(1, 1) = b.delay.var;
    return s;
  }

  //! One stop against the belief along c: innovation ν = cᵀ(x − m) of variance
  //! cᵀ(P + S − Q)c (P the predicted mean's covariance, S the spread, Q the stop's posterior).
  //! The stop's own value then lies ν·(p + s)/(p + s − q) from the predicted mean, with the
  //! variance V = (p + s)²/(p + s − q) = p + s + r (r: what the stop alone resolves).
  //! One stop against the belief along c: innovation ν = cᵀ(x − m) of variance
  //! cᵀ(P + F − Q)c (P the predicted mean's covariance, F the fit's prior spread, Q the stop's
  //! posterior). The stop's own value then lies ν·(p + f)/(p + f − q) from the predicted mean,
  //! resolved to r = (p + f)q/(p + f − q), and about it V = p + s + r (s the believed spread).
  static Projection project(const ModelVector& c, const ModelMatrix& p, const ModelMatrix& f,
                            const ModelMatrix& s, const ModelMatrix& q,
                            const ModelVector& innovation) noexcept {
    Projection out;
    const Scalar pc = c.dot(p * c), fc = c.dot(f * c), sc = c.dot(s * c), qc = c.dot(q * c);
    const Scalar den = pc + fc - qc;
    // A stop whose posterior is its prior along c (q ≈ p + f) says nothing about it.
    if (!(den > Scalar(1e-3) * (pc + fc)) || !is_finite(den)) return out;
    out.informative = true;
    out.spread = sc;
    out.deviation = c.dot(innovation) * (pc + fc) / den;
    out.variance = pc + sc + (pc + fc) * qc / den;
    out.z = out.deviation / std::sqrt(out.variance);
    return out;
  }

  //! Update a spread by one stop. What the stop alone says the spread's variance is:
  //! s + V·(min(z², c²)/E − 1) (winsorized at kScatterClip); it counts as min(1, (s_ref/V)²)
  //! stops (s_ref the larger of the current and the prior spread: a stop whose own noise or the
  //! mean's uncertainty swamps the spread tells little about it), the accumulated weight capped
  //! at scatter_memory. `scale` converts to the spread's units (a for the relative one).
  void update_spread(Spread& sp, Scalar prior_var, const Projection& pr, Scalar scale) const noexcept {
    if (!pr.informative || !is_finite(pr.z)) return;
    const Scalar ref = sp.var > prior_var ? sp.var : prior_var;
    const Scalar v = pr.variance / sq(scale);
    const Scalar u = v <= ref ? Scalar(1) : sq(ref / v);
    const Scalar z2 = pr.z * pr.z < sq(kScatterClip) ? pr.z * pr.z : sq(kScatterClip);
    const Scalar sample = (pr.spread + pr.variance * (z2 / kScatterClipMean - Scalar(1))) / sq(scale);
    Scalar next = (sp.weight * sp.var + u * sample) / (sp.weight + u);
    if (!(next > Scalar(0))) next = Scalar(0);
    if (!is_finite(next)) return;
    sp.var = next;
    sp.weight = sp.weight + u < params_.scatter_memory ? sp.weight + u : params_.scatter_memory;
  }

  //! The stop's fit: predict the belief, solve the stop (Levenberg–Marquardt), then update the
  //! belief. Three functions kept apart (noinline), so that their locals never share one frame:
  //! < 1 KB of stack in float.
  Status fit(bool use_rest) noexcept {
    predict();
    if (!detail::cholesky<Scalar, kParams>(work_.p0, work_.l))
      return fit_.status = Status::InvalidCovarianceBound;
    const Status s = solve(use_rest);
    if (s != Status::Ok) return fit_.status = s;
    return fit_.status = update_belief();
  }

  //! The belief predicted to this stop (drift, trend) and the fit's prior P₀ (work_).
  __attribute__((noinline)) void predict() noexcept {
    const Belief& b = belief_[last_];
    // Predict: the plant may have drifted since the last stop (random walk), bounded by the prior.
    ModelMatrix& prior_cov = work_.prior_cov;
    ModelVector& prior_mean = work_.prior_mean;
    ModelVector& trend_cov = work_.trend_cov;  // cov(ȧ, model) after the prediction
    Scalar& trend_var = work_.trend_var;
    prior_cov = b.cov;
    prior_mean = b.mean;
    trend_cov = b.trend_cov;
    trend_var = b.trend_var;
    if (!frozen_) {
      // The trend: a ← a + ȧ (F = [I e₀; 0 1]), then its own random walk.
      prior_mean(0) += carried_trend(b);
      prior_cov.col(0) += b.trend_cov;
      prior_cov.row(0) += b.trend_cov.transpose();
      prior_cov(0, 0) += b.trend_var;
      trend_cov(0) += b.trend_var;
      trend_var += sq(params_.trend_drift_std);
      const Scalar lo = params_.lower.deceleration, hi = params_.upper.deceleration;
      prior_mean(0) = prior_mean(0) < lo ? lo : (prior_mean(0) > hi ? hi : prior_mean(0));
      prior_cov(0, 0) += sq(params_.drift_std.deceleration);
      prior_cov(1, 1) += sq(params_.drift_std.dead_time);
      prior_cov(2, 2) += sq(params_.drift_std.brake_lag);
      bound(prior_cov);
    }
    // This stop's own (a, τ_d, τ_b) scatter about the mean by the learned spread S, and the mean
    // learns from it as from a stop that scatters so (update_belief()): a learner fed scattered
    // stops does not chase each one. The fit takes the prior N(m, P + F), F = kFitSpread·S.
    work_.spread = spread_matrix(b, prior_mean(0));
    const ModelMatrix spread = kFitSpread * work_.spread;
    work_.fit_spread = spread;
    // The fit's 6×6 matrices live in the learner (work_), not on the stack: < 1 KB of stack in
    // float (a drive's stack is small; its .bss holds the learner anyway).
    Matrix& p0 = work_.p0;
    p0.setZero();
    p0.template topLeftCorner<kModel, kModel>() = prior_cov + spread;
    p0(3, 3) = sq(params_.angle_prior_std);
    p0(4, 4) = sq(params_.speed_prior_std);
    // No spring-back fitted: a σ far below any travel keeps it at 0 (and P₀ positive definite).
    p0(5, 5) = params_.settle_prior_std > Scalar(0) ? sq(params_.settle_prior_std)
                                                      : sq(Scalar(1e-9) * params_.angle_prior_std);
  }

  //! The stop's MAP fit from the prior work_.p0 (factor work_.l): the posterior mean work_.x
  //! and covariance work_.post, and what fit_ reports of it.
  __attribute__((noinline)) Status solve(bool use_rest) noexcept {
    const ModelVector& prior_mean = work_.prior_mean;
    const Matrix& p0 = work_.p0;
    Matrix& l = work_.l;
    Matrix& hx = work_.hx;  // data information in x (Huber-weighted Σ jjᵀ)
    Matrix& hz = work_.hz;
    Matrix& scratch = work_.scratch;
    Matrix& factor = work_.factor;
    Vector m0;
    m0 << prior_mean(0), prior_mean(1), prior_mean(2), Scalar(0), std::abs(command_speed_), Scalar(0);
    // Whitening x = m0 + L z with L Lᵀ = P₀: the prior term is |z|² and the steps well scaled.
    const int n = rows(use_rest);
    Vector z = Vector::Zero();
    Vector& x = work_.x;
    x = m0;
    Vector gx;
    Scalar peaks[2];
    // Each pass gives the cost and, for the next step, the information at its point.
    Scalar cost = information(z, x, use_rest, n, hx, gx, peaks);
    Scalar lm_damping = Scalar(1e-3);
    // Converged when the robust cost falls by less than this share of it (1e-7; in float a few
    // ulp, not a decrease the precision cannot show).
    const Scalar tolerance = Scalar(1e-7) > Scalar(16) * std::numeric_limits<Scalar>::epsilon()
                                 ? Scalar(1e-7)
                                 : Scalar(16) * std::numeric_limits<Scalar>::epsilon();
    int iter = 0;
    for (; iter < params_.iterations; ++iter) {
      // In z: g = z + Lᵀ gx (the gradient of ½(|W r|² + |z|²)), H = I + Lᵀ Hx L.
      const Vector g = z + l.transpose() * gx;
      whitened_information(hx, l, scratch, hz);
      // Levenberg–Marquardt: damp towards gradient descent until the robust cost drops.
      bool improved = false;
      bool moved = false;
      for (int attempt = 0; attempt < 12; ++attempt) {
        Vector diagonal = hz.diagonal();
        hz.diagonal() *= Scalar(1) + lm_damping;
        Vector delta = -g;
        const bool solved = detail::spd_solve<Scalar, kParams>(hz, delta, factor);
        hz.diagonal() = diagonal;
        if (!solved || !delta.allFinite()) break;
        // The decrease the quadratic model predicts, 2·(−gᵀδ − ½δᵀHδ) in the cost's units: below
        // the tolerance the fit has converged (in float, a step that small fails only by
        // rounding, and each retry would cost a pass over the samples).
        const Scalar predicted = Scalar(-2) * g.dot(delta) - delta.dot(hz * delta);
        if (!(predicted > tolerance * (Scalar(1) + cost))) break;
        Vector xc = m0 + l * (z + delta);
        // A step past the band goes 90 % of the way to its edge, so the next one starts inside
        // (clamped onto an edge, the fit crawled along it: τ_b stuck at 0 for 30 iterations on
        // the noise-free transient); from within 1e-6 of the band's width of an edge, it ends
        // on it (a plant outside the band is learned as its edge).
        Scalar alpha = Scalar(1);
        for (int i = 0; i < kModel; ++i) {
          const Scalar lo = i == 0 ? params_.lower.deceleration
                                   : (i == 1 ? params_.lower.dead_time : params_.lower.brake_lag);
          const Scalar hi = i == 0 ? params_.upper.deceleration
                                   : (i == 1 ? params_.upper.dead_time : params_.upper.brake_lag);
          const Scalar room = Scalar(1e-6) * (hi - lo);
          if (xc(i) < lo && x(i) - lo > room) alpha = std::min(alpha, Scalar(0.9) * (x(i) - lo) / (x(i) - xc(i)));
          if (xc(i) > hi && hi - x(i) > room) alpha = std::min(alpha, Scalar(0.9) * (hi - x(i)) / (xc(i) - x(i)));
        }
        if (alpha < Scalar(1)) xc = m0 + l * (z + alpha * delta);
        clamp(xc);  // an edge reached ends there; z follows the clamped model
        Vector zc = xc - m0;
        detail::solve_lower<Scalar, kParams>(l, zc);
        Vector gc;
        Scalar cpeaks[2];
        const Scalar c = information(zc, xc, use_rest, n, work_.candidate, gc, cpeaks);
        if (c < cost) {
          improved = (cost - c) > tolerance * (Scalar(1) + cost);
          z = zc;
          x = xc;
          cost = c;
          hx = work_.candidate;
          gx = gc;
          peaks[0] = cpeaks[0];
          peaks[1] = cpeaks[1];
          moved = true;
          lm_damping = lm_damping * Scalar(0.25) > Scalar(1e-6) ? lm_damping * Scalar(0.25) : Scalar(1e-6);
          break;
        }
        lm_damping *= Scalar(8);
      }
      if (!moved || !improved) break;
    }
    // Final information at the solution, and the goodness of fit: χ²/dof > 1 widens the stop.
    // Sums relative to the largest residual: a spike of 1e30 rad would overflow Σ r² (an Inf
    // residual_rms or noise_ratio from finite samples).
    const Eval at = prepare(x);
    const Scalar peak = peaks[0];
    const Scalar angle_peak = peaks[1];
    ExpCache cache;  // one pass: the exponential follows the samples
    Scalar chi2 = 0;      // Σ w·r²/peak
    Scalar angle_ss = 0;  // Σ (r/angle_peak)²
    Scalar lag1 = 0;      // Σ r_k r_{k+1}/angle_peak² over the angle samples
    Scalar previous = 0;
    Scalar observed_info = 0;  // the observed dead time's row in hx(1, 1): w/σ²
    for (int k = 0; k < n; ++k) {
      const Scalar r = residual(at, k, use_rest, cache);
      if (peak > Scalar(0)) chi2 += huber(r) * r * (r / peak);
      if (k == n - 1 && observed_dead_time_std_ > Scalar(0))
        observed_info = huber(r) / sq(observed_dead_time_std_);
      if (k < count_ && angle_peak > Scalar(0)) {
        angle_ss += sq(r / angle_peak);
        if (k > 0) lag1 += (previous / angle_peak) * (r / angle_peak);
        previous = r;
      }
    }
    const int dof = n > kParams ? n - kParams : 1;
    Scalar ratio = std::sqrt(chi2 / Scalar(dof)) * std::sqrt(peak);
    if (!(ratio > Scalar(1))) ratio = Scalar(1);
    // hx is the information at x (its pass): serially correlated residuals (coloured sensor noise, quantization along a smooth path)
    // carry fewer independent samples than they count: the AR(1) variance factor (1+ρ)/(1−ρ)
    // of the lag-1 autocorrelation ρ of the angle residuals widens the stop too.
    // The observed dead time (observe_dead_time(), its own σ) is not an angle residual: neither
    // widening is its. Widened with them (ρ up to 0.9: ×19 in variance), a cut-off dated to
    // ±0.05 ms counted as ±0.19 ms on a coloured stop (test_adaptation.cpp).
    const Scalar rho = residual_correlation(angle_peak, angle_ss, lag1);
    fit_.residual_correlation = rho;
    hx(1, 1) -= observed_info;
    hx /= ratio * ratio * ((Scalar(1) + rho) / (Scalar(1) - rho));
    hx(1, 1) += observed_info;
    Matrix& post = work_.post;
    {
      whitened_information(hx, l, scratch, hz);
      if (!detail::spd_inverse<Scalar, kParams>(hz, post, factor))  // post_z = (Lᵀ Hx L + I)⁻¹
        return Status::NonFiniteSample;
      scratch.noalias() = l.lazyProduct(post);  // L post_z Lᵀ
      post.noalias() = scratch.lazyProduct(l.transpose());
      for (int i = 0; i < kParams; ++i)
        for (int j = i + 1; j < kParams; ++j) post(i, j) = post(j, i) = Scalar(0.5) * (post(i, j) + post(j, i));
    }
    // What this stop alone tells: the data information with only the nuisance priors.
    {
      Matrix& alone = hz;
      alone = hx;
      alone(3, 3) += Scalar(1) / p0(3, 3);
      alone(4, 4) += Scalar(1) / p0(4, 4);
      alone(5, 5) += Scalar(1) / p0(5, 5);
      for (int a = 0; a < kModel; ++a) alone(a, a) += Scalar(1e-12) / p0(a, a);
      Matrix& alone_cov = scratch;
      const bool ok = detail::spd_inverse<Scalar, kParams>(alone, alone_cov, factor);
      // A stop that says nothing about a direction (one that ends before the brake acts) leaves
      // `alone` singular where the 1e-12 is below the resolution (float): report the σ that
      // regularization stands for, 1e6 prior σ.
      const auto alone_std = [&](int a) {
        const Scalar v = ok ? std::sqrt(std::abs(alone_cov(a, a)))
                               : std::numeric_limits<Scalar>::quiet_NaN();
        return is_finite(v) ? v : Scalar(1e6) * std::sqrt(p0(a, a));
      };
      fit_.alone_std = BrakingModel<Scalar>{alone_std(0), alone_std(1), alone_std(2)};
    }
    fit_.iterations = iter;
    fit_.residual_rms = params_.angle_noise_std * angle_peak *
                        std::sqrt(angle_ss / Scalar(count_ > 0 ? count_ : 1));
    fit_.noise_ratio = ratio;
    fit_.fitted = BrakingModel<Scalar>{x(0), x(1), x(2)};
    fit_.command_angle = command_angle_ + x(3);
    const Scalar dir = command_speed_ < Scalar(0) ? Scalar(-1) : Scalar(1);
    fit_.command_speed = dir * x(4);
    fit_.settle = at.q.settle;
    fit_.predicted_rest = fit_.command_angle + dir * (at.rest - at.q.settle);
    // An absurd but finite stop (a speed of 1e154 rad/s travels past the largest double) fits
    // to a non-finite rest: it says nothing and the belief stays.
    const bool finite_fit = is_finite(fit_.predicted_rest) && is_finite(fit_.command_angle) &&
                            is_finite(fit_.residual_rms) && is_finite(fit_.noise_ratio);
    if (!x.allFinite() || !post.allFinite() || !finite_fit)
      return Status::NonFiniteSample;
    return Status::Ok;
  }

  //! The belief of the stop's direction from its fit (work_), unless frozen.
  __attribute__((noinline)) Status update_belief() noexcept {
    Belief& b = belief_[last_];
    const ModelMatrix& prior_cov = work_.prior_cov;
    const ModelVector& prior_mean = work_.prior_mean;
    const ModelVector& trend_cov = work_.trend_cov;
    const Scalar trend_var = work_.trend_var;
    const ModelMatrix& spread = work_.spread;
    const ModelMatrix& fit_spread = work_.fit_spread;
    const Vector& x = work_.x;
    const Matrix& post = work_.post;
    // The stop against the belief: its delay τ_d + share·τ_b and its deceleration, each in σ of
    // what a stop differs from the predicted mean by (P + S − Q).
    const ModelVector xm = x.template head<kModel>();
    const ModelMatrix q = post.template topLeftCorner<kModel, kModel>();
    const ModelVector innovation = xm - prior_mean;
    // What the stop alone tells: its information on the model J = Q⁻¹ − A⁻¹ (A = P + F the
    // fit's prior) and J(y − m) = Q⁻¹(x − m), y its own model.
    ModelMatrix qinv, ainv, binv, factor;
    if (!detail::spd_inverse<Scalar, kModel>(q, qinv, factor) ||
        !detail::spd_inverse<Scalar, kModel>(ModelMatrix(prior_cov + fit_spread), ainv, factor) ||
        !detail::spd_inverse<Scalar, kModel>(ModelMatrix(prior_cov + spread), binv, factor))
      return Status::InvalidCovarianceBound;
    ModelMatrix j = qinv - ainv;
    j = Scalar(0.5) * (j + j.transpose()).eval();
    const ModelVector h = qinv * innovation;
    const Projection delay = project(ModelVector(Scalar(0), Scalar(1), params_.brake_share),
                                     prior_cov, fit_spread, spread, q, innovation);
    const Projection decel = project(ModelVector(Scalar(1), Scalar(0), Scalar(0)), prior_cov,
                                     fit_spread, spread, q, innovation);
    fit_.delay_z = delay.z;
    fit_.deceleration_z = decel.z;
    // Robust to a glitch stop (Huber on the stop, as on each sample): beyond robust_threshold σ
    // its weight falls as c/z, so whatever its size it moves the mean by at most c σ of a stop
    // times the gain, and its spread sample is winsorized at kScatterClip σ. A gate that
    // rejected it outright would also reject a brake that really changed; this one follows that
    // at c σ per stop.
    const Scalar zmax = std::abs(delay.z) > std::abs(decel.z) ? std::abs(delay.z) : std::abs(decel.z);
    const Scalar weight = huber(zmax);
    fit_.stop_weight = weight;
    if (!frozen_) {
      // The mean conditioned on what the stop alone tells (J, h above), for a stop whose own
      // model scatters by S about the mean (B = P + S): with M = B⁻¹ + J,
      //   m' = m + w·P B⁻¹ M⁻¹ Q⁻¹(x − m),   P' = P − w·P B⁻¹ M⁻¹ J P
      // (the Kalman update with the innovation covariance B + J⁻¹, J⁻¹ never formed; F = S
      // gives m + P B⁻¹(x − m) and P − P B⁻¹ (B − Q) B⁻¹ P).
      const ModelMatrix m = binv + j;
      ModelVector u = h;
      if (!detail::spd_solve<Scalar, kModel>(m, u, factor)) return Status::InvalidCovarianceBound;
      ModelMatrix jp = j * prior_cov;  // → M⁻¹ J P, column by column
      for (int c = 0; c < kModel; ++c) {
        ModelVector col = jp.col(c);
        if (!detail::spd_solve<Scalar, kModel>(m, col, factor)) return Status::InvalidCovarianceBound;
        jp.col(c) = col;
      }
      const ModelMatrix pb = prior_cov * binv;
      ModelVector mean = prior_mean + weight * (pb * u);
      ModelMatrix cov = prior_cov - weight * (pb * jp).eval();
      cov = Scalar(0.5) * (cov + cov.transpose()).eval();
      const auto c = [](Scalar v, Scalar lo, Scalar hi) { return v < lo ? lo : (v > hi ? hi : v); };
      mean(0) = c(mean(0), params_.lower.deceleration, params_.upper.deceleration);
      mean(1) = c(mean(1), params_.lower.dead_time, params_.upper.dead_time);
      mean(2) = c(mean(2), params_.lower.brake_lag, params_.upper.brake_lag);
      if (!mean.allFinite() || !cov.allFinite()) return Status::NonFiniteSample;
      b.mean = mean;
      b.cov = cov;
      bound(b.cov);
      if (trend_var > Scalar(0)) {  // the trend from the model's change (Gaussian conditioning)
        ModelVector tgain = trend_cov;  // Kᵀ = P_mm⁻¹ c
        const bool solved = detail::spd_solve<Scalar, kModel>(prior_cov, tgain);
        const ModelVector change = b.mean - prior_mean;
        const Scalar t = b.trend + tgain.dot(change);
        Scalar v = trend_var - tgain.dot((prior_cov - b.cov) * tgain);
        const Scalar ceiling = sq(params_.trend_prior_std) + sq(params_.trend_drift_std);
        if (!(v > Scalar(0))) v = std::numeric_limits<Scalar>::min();
        if (v > ceiling) v = ceiling;
        if (solved && is_finite(t) && tgain.allFinite()) {
          b.trend = t;
          b.trend_var = v;
          b.trend_cov = b.cov * tgain;
        }
      }
      // The spread, from what this stop alone says about it (project()).
      update_spread(b.delay, sq(params_.scatter_prior.dead_time_std), delay, Scalar(1));
      update_spread(b.decel, sq(params_.scatter_prior.deceleration_rel_std), decel, prior_mean(0));
      if (delay.informative || decel.informative) ++b.scatter_stops;
      ++b.stops;
    }
    return Status::Ok;
  }

  //! Lag-1 autocorrelation of the angle residuals, clamped to [0, 0.9], from their Σ
  //! (r/angle_peak)² and Σ r_k r_{k+1}/angle_peak².
  static Scalar residual_correlation(Scalar angle_peak, Scalar angle_ss, Scalar lag1) noexcept {
    if (!(angle_peak > Scalar(0)) || !(angle_ss > Scalar(0))) return Scalar(0);
    const Scalar rho = lag1 / angle_ss;
    if (!(rho > Scalar(0))) return Scalar(0);
    return rho > Scalar(0.9) ? Scalar(0.9) : rho;
  }

  //! Keep the covariance symmetric, positive and never wider than the prior.
  void bound(ModelMatrix& c) const noexcept {
    const Scalar ceiling[kModel] = {sq(params_.prior_std.deceleration),
                                    sq(params_.prior_std.dead_time),
                                    sq(params_.prior_std.brake_lag)};
    for (int i = 0; i < kModel; ++i) {
      if (!(c(i, i) > Scalar(0))) c(i, i) = std::numeric_limits<Scalar>::min();
      if (c(i, i) > ceiling[i]) {
        const Scalar s = std::sqrt(ceiling[i] / c(i, i));
        c.row(i) *= s;
        c.col(i) *= s;
      }
    }
  }

  BrakingLearnerParams<Scalar> params_{};
  BrakingModel<Scalar> priors_[2]{};  // per direction: [0] along +θ, [1] along −θ
  Belief belief_[2]{};
  int last_{0};                       // direction index of the last stop begun
  std::array<Scalar, Capacity> times_{};
  std::array<Scalar, Capacity> angles_{};
  BrakingFit<Scalar> fit_{};
  struct Work {  // the fit's matrices (fit())
    Matrix p0, l, hx, candidate, hz, post, scratch, factor;
    Vector x;
    ModelMatrix prior_cov, spread, fit_spread;
    ModelVector prior_mean, trend_cov;
    Scalar trend_var;
  } work_{};
  Time<Scalar> command_time_{};
  Scalar command_angle_{0};
  Scalar command_speed_{0};
  Scalar command_acceleration_{0};  // the drive's, along the motion, until the brake acts
  Scalar command_kick_{0};          // the current decay's speed at the onset, along the motion
  Scalar observed_dead_time_{0};
  Scalar observed_dead_time_std_{0};  // 0: no observation this stop
  Scalar rest_{0};
  int count_{0};
  bool recording_{false};
  bool configured_{false};
  bool frozen_{false};
};

//! Settings of the terminal-error correction (the baseline to beat).
template <class Scalar>
struct TerminalCorrectionParams {
  Scalar gain{Scalar(0.5)};           //!< share of each final error removed at the next stop [1]
  Scalar max_offset{Scalar(0.035)};   //!< plausibility band of the aim offset, ± [rad] (2°)
};

//! Validate terminal-correction settings.
template <class Scalar>
inline Status validate(const TerminalCorrectionParams<Scalar>& p) noexcept {
  if (!(p.gain > Scalar(0) && p.gain <= Scalar(1))) return Status::InvalidGains;
  if (!detail::finite_positive(p.max_offset)) return Status::InvalidPlausibilityBand;
  return Status::Ok;
}

//! Per-stop aim-offset learning: after a stop that ended at θ_rest for the target θ_ref, the
//! offset o ← o − g·(θ_rest − θ_ref) (bounded to ±max_offset); the next move aims at θ_ref + o.
//! Corrects any constant bias but does not know why, so it re-learns at every change of speed.
template <class Scalar>
class TerminalCorrection {
 public:
  Status configure(const TerminalCorrectionParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }
  void reset() noexcept {
    offset_ = Scalar(0);
    last_error_ = Scalar(0);
    stops_ = 0;
  }
  void set_frozen(bool frozen) noexcept { frozen_ = frozen; }
  bool frozen() const noexcept { return frozen_; }

  //! One finished stop: rest angle and its target [rad]. Non-finite input (or an error that
  //! overflows, e.g. +max − −max) changes nothing.
  Status update(Scalar rest_angle, Scalar target) noexcept {
    if (!configured_) return Status::NotConfigured;
    if (!is_finite(rest_angle) || !is_finite(target)) return Status::NonFiniteSample;
    const Scalar error = rest_angle - target;
    if (!is_finite(error)) return Status::NonFiniteSample;  // last_error() would be Inf
    last_error_ = error;
    if (frozen_) return Status::Ok;
    Scalar o = offset_ - params_.gain * last_error_;
    const Scalar m = params_.max_offset;
    offset_ = o > m ? m : (o < -m ? -m : o);
    ++stops_;
    return Status::Ok;
  }

  Scalar offset() const noexcept { return offset_; }           //!< aim offset o [rad]
  Scalar aimed_target(Scalar target) const noexcept { return target + offset_; }  //!< [rad]
  Scalar last_error() const noexcept { return last_error_; }   //!< θ_rest − θ_ref [rad]
  int stops() const noexcept { return stops_; }

 private:
  TerminalCorrectionParams<Scalar> params_{};
  Scalar offset_{0};
  Scalar last_error_{0};
  int stops_{0};
  bool configured_{false};
  bool frozen_{false};
};

}  // namespace predstop
