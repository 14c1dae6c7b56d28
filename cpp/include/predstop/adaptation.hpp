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

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstdint>
#include <limits>

#include "predstop/detail/significance_gate.hpp"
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
  BrakingModel<Scalar> fitted{};  //!< the posterior mean after this stop (before band clamp)
  BrakingModel<Scalar> alone_std{};  //!< σ this stop alone would give (no prior): what it tells
  Scalar command_angle{0};        //!< fitted angle at the command [rad]
  Scalar command_speed{0};        //!< fitted speed at the command (signed) [rad/s]
  Scalar predicted_rest{0};       //!< rest angle of the fitted model [rad]
  Scalar settle{0};               //!< spring-back once at rest, against the motion (settle_prior_std) [rad]
};

//! Learns the braking model from whole stops. Capacity = braking samples kept per stop.
template <class Scalar, int Capacity = 512>
class BrakingLearner {
 public:
  static constexpr int kModel = 3;   // a, τ_d, τ_b
  static constexpr int kParams = 6;  // + angle and speed at the command, spring-back (nuisance)
  using ModelMatrix = Eigen::Matrix<Scalar, kModel, kModel>;
  using ModelVector = Eigen::Matrix<Scalar, kModel, 1>;

  //! Validate and adopt settings; starts from the prior. Not real-time.
  Status configure(const BrakingLearnerParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Back to the prior (e.g. a brake was replaced); settings stay.
  void reset() noexcept {
    mean_ << params_.prior.deceleration, params_.prior.dead_time, params_.prior.brake_lag;
    cov_.setZero();
    cov_.diagonal() << sq(params_.prior_std.deceleration), sq(params_.prior_std.dead_time),
        sq(params_.prior_std.brake_lag);
    trend_ = Scalar(0);
    trend_var_ = sq(params_.trend_prior_std);
    trend_cov_.setZero();
    stops_ = 0;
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
  //! sign of the speed is the direction of the move. The acceleration is what the drive keeps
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

  //! End of the stop: fit its braking phase and (unless frozen) update the belief. rest_angle is
  //! the final rest angle [rad] (NaN: not used). Returns the fit's status (TooFewSamples when the
  //! stop cannot tell anything: the belief stays). Not real-time (≈ iterations·6·samples model
  //! evaluations), allocation-free.
  Status finish_stop(Scalar rest_angle) noexcept {
    if (!recording_) return Status::NotConfigured;
    recording_ = false;
    fit_.samples = count_;
    if (count_ < params_.min_samples) return fit_.status = Status::TooFewSamples;
    const bool use_rest = is_finite(rest_angle) && params_.rest_angle_std > Scalar(0);
    rest_ = use_rest ? rest_angle - command_angle_ : Scalar(0);
    return fit(use_rest);
  }

  //! Current belief (inside the plausibility band).
  BrakingModel<Scalar> model() const noexcept {
    return BrakingModel<Scalar>{mean_(0), mean_(1), mean_(2)};
  }
  //! Standard deviation of each estimate (√ of the covariance diagonal).
  BrakingModel<Scalar> std_dev() const noexcept {
    return BrakingModel<Scalar>{std::sqrt(cov_(0, 0)), std::sqrt(cov_(1, 1)),
                                std::sqrt(cov_(2, 2))};
  }
  //! The learned trend of a per stop [rad/s² per stop] and its σ (0 without a trend prior).
  Scalar trend() const noexcept { return trend_; }
  Scalar trend_std() const noexcept { return std::sqrt(trend_var_); }
  //! Covariance of (a [rad/s²], τ_d [s], τ_b [s]).
  const ModelMatrix& covariance() const noexcept { return cov_; }
  //! Stops that updated the belief.
  int stops() const noexcept { return stops_; }
  const BrakingFit<Scalar>& last_fit() const noexcept { return fit_; }
  //! Samples recorded in this stop, and the i-th one's time since the command [s] (0 <= i <
  //! recorded(); kept relative, so a float build resolves them at any uptime).
  int recorded() const noexcept { return count_; }
  Scalar sample_time(int i) const noexcept { return times_[static_cast<std::size_t>(i)]; }
  const BrakingLearnerParams<Scalar>& params() const noexcept { return params_; }

  //! The belief for the next stop: carried_model() with the carried trend, a + ȧ (in the band).
  BrakingModel<Scalar> predicted_model() const noexcept {
    BrakingModel<Scalar> m = carried_model();
    if (!frozen_) {
      const Scalar a = m.deceleration + carried_trend();
      const Scalar lo = params_.lower.deceleration, hi = params_.upper.deceleration;
      m.deceleration = a < lo ? lo : (a > hi ? hi : a);
    }
    return m;
  }

  //! The controller's parameters with the belief for the next stop (predicted_model(), see
  //! with_braking_model()).
  PredictiveStopParams<Scalar> apply(const PredictiveStopParams<Scalar>& p,
                                     Scalar dir) const noexcept {
    return with_braking_model(p, predicted_model(), dir);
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
  Scalar carried_trend() const noexcept {
    const Scalar sd = std::sqrt(trend_var_);
    if (!(sd > Scalar(0))) return trend_;
    return detail::gated_share(std::abs(trend_) / sd, Scalar(kTrendGate)) * trend_;
  }

  //! The learned model carried into the next stop: the prior plus the learned change, where that
  //! change stands out of the belief's own uncertainty (z = Mahalanobis distance of model() from
  //! the prior under covariance(); gated_share with kModelGate). On a plant that equals the
  //! commissioned model, the belief's noise then stays out of the stop.
  BrakingModel<Scalar> carried_model() const noexcept {
    const ModelVector prior(params_.prior.deceleration, params_.prior.dead_time,
                            params_.prior.brake_lag);
    const ModelVector m =
        detail::gated_estimate<Scalar, kModel>(prior, mean_, cov_, Scalar(kModelGate));
    return BrakingModel<Scalar>{m(0), m(1), m(2)};
  }

  //! Travel since the command at time s after it for a model x = (a, τ_d, τ_b, ·, w0) [rad]:
  //! the drive's motion until the brake acts (speed w0, acceleration along the motion), then the
  //! lagged brake transient from onset_speed() (with the kick); stop_time is that transient's rest
  //! instant (brake_transient_stop_time of the onset speed).
  static Scalar travel(Scalar s, Scalar a, Scalar td, Scalar tb, Scalar w0, Scalar share,
                       Scalar stop_time, Scalar drive_acceleration = Scalar(0),
                       Scalar kick = Scalar(0), Scalar viscous_rate = Scalar(0)) noexcept {
    const auto driven = [&](Scalar u) {  // a decelerating drive comes to rest on its own
      if (drive_acceleration < Scalar(0) && w0 + drive_acceleration * u < Scalar(0))
        return w0 * w0 / (Scalar(-2) * drive_acceleration);
      return travel_during_delay(w0, drive_acceleration, u);
    };
    if (s <= td) return driven(s);
    const Scalar w1 = onset_speed(w0, td, drive_acceleration, kick);
    return driven(td) + brake_transient(w1, share * a, a, tb, s - td, stop_time).travel -
           brake_transient_viscous_loss(w1, share * a, a, tb, viscous_rate, s - td, stop_time);
  }

 private:
  using Vector = Eigen::Matrix<Scalar, kParams, 1>;
  using Matrix = Eigen::Matrix<Scalar, kParams, kParams>;
  static constexpr Scalar sq(Scalar x) noexcept { return x * x; }

  struct Point {
    Scalar a, td, tb, w0;  // model (w0 = speed magnitude at the command)
    Scalar theta0;         // angle offset at the command (relative to the given angle)
    Scalar settle;         // spring-back once at rest, against the motion [rad]
  };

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

  //! The model's travel from the command `time` later, spring-back included, along the motion;
  //! us = stop_time(q) [rad].
  Scalar model_travel(const Point& q, Scalar us, Scalar time) const noexcept {
    const Scalar back = time >= q.td + us ? q.settle : Scalar(0);
    return travel(time, q.a, q.td, q.tb, q.w0, params_.brake_share, us, command_acceleration_,
                  command_kick_, params_.viscous_rate) -
           back;
  }

  //! The model's brake transient duration from the onset to rest (the onset one τ_d after the
  //! command, with the drive's acceleration and kick through the dead time) [s].
  Scalar stop_time(const Point& q) const noexcept {
    return brake_transient_stop_time(onset_speed(q.w0, q.td, command_acceleration_, command_kick_),
                                     params_.brake_share * q.a, q.a, q.tb);
  }

  //! The model's travel from the command to rest, spring-back included [rad].
  Scalar rest_travel(const Point& q, Scalar us) const noexcept {
    return model_travel(q, us, q.td + us + Scalar(1));
  }

  //! Travel of the model at every sample, plus the rest travel: residuals into r.
  template <class Out>
  void residuals(const Point& q, bool use_rest, Out& r) const noexcept {
    const Scalar us = stop_time(q);
    const Scalar dir = command_speed_ < Scalar(0) ? Scalar(-1) : Scalar(1);
    const Scalar inv = Scalar(1) / params_.angle_noise_std;
    for (int k = 0; k < count_; ++k) {
      const auto i = static_cast<std::size_t>(k);
      r[i] = (angles_[i] - (q.theta0 + dir * model_travel(q, us, times_[i]))) * inv;
    }
    if (use_rest)
      r[static_cast<std::size_t>(count_)] =
          (rest_ - (q.theta0 + dir * rest_travel(q, us))) / params_.rest_angle_std;
    if (observed_dead_time_std_ > Scalar(0))
      r[static_cast<std::size_t>(count_ + (use_rest ? 1 : 0))] =
          (observed_dead_time_ - q.td) / observed_dead_time_std_;
  }

  //! Robust (Huber) weight of a normalized residual.
  Scalar huber(Scalar r) const noexcept {
    const Scalar c = params_.robust_threshold;
    const Scalar m = std::abs(r);
    return m <= c ? Scalar(1) : c / m;
  }

  Status fit(bool use_rest) noexcept {
    // Predict: the plant may have drifted since the last stop (random walk), bounded by the prior.
    ModelMatrix prior_cov = cov_;
    ModelVector prior_mean = mean_;
    ModelVector trend_cov = trend_cov_;  // cov(ȧ, model) after the prediction
    Scalar trend_var = trend_var_;
    if (!frozen_) {
      // The trend: a ← a + ȧ (F = [I e₀; 0 1]), then its own random walk.
      prior_mean(0) += carried_trend();
      prior_cov.col(0) += trend_cov_;
      prior_cov.row(0) += trend_cov_.transpose();
      prior_cov(0, 0) += trend_var_;
      trend_cov(0) += trend_var_;
      trend_var += sq(params_.trend_drift_std);
      const Scalar lo = params_.lower.deceleration, hi = params_.upper.deceleration;
      prior_mean(0) = prior_mean(0) < lo ? lo : (prior_mean(0) > hi ? hi : prior_mean(0));
      prior_cov(0, 0) += sq(params_.drift_std.deceleration);
      prior_cov(1, 1) += sq(params_.drift_std.dead_time);
      prior_cov(2, 2) += sq(params_.drift_std.brake_lag);
      bound(prior_cov);
    }
    Matrix p0 = Matrix::Zero();
    p0.template topLeftCorner<kModel, kModel>() = prior_cov;
    p0(3, 3) = sq(params_.angle_prior_std);
    p0(4, 4) = sq(params_.speed_prior_std);
    // No spring-back fitted: a σ far below any travel keeps it at 0 (and P₀ positive definite).
    p0(5, 5) = params_.settle_prior_std > Scalar(0) ? sq(params_.settle_prior_std)
                                                      : sq(Scalar(1e-9) * params_.angle_prior_std);
    Vector m0;
    m0 << prior_mean(0), prior_mean(1), prior_mean(2), Scalar(0), std::abs(command_speed_), Scalar(0);
    // Whitening x = m0 + L z with L Lᵀ = P₀: the prior term is |z|² and the steps well scaled.
    const Eigen::LLT<Matrix> llt(p0);
    if (llt.info() != Eigen::Success) return fit_.status = Status::InvalidCovarianceBound;
    const Matrix l = llt.matrixL();
    const int n = count_ + (use_rest ? 1 : 0) + (observed_dead_time_std_ > Scalar(0) ? 1 : 0);
    Vector z = Vector::Zero();
    Vector x = m0;
    Scalar cost = objective(z, x, use_rest, n);
    Matrix h = Matrix::Identity();
    Scalar lm_damping = Scalar(1e-3);
    int iter = 0;
    for (; iter < params_.iterations; ++iter) {
      // Jacobian of the residuals in z by central differences (the model has a kink at τ_d).
      Vector g = z;  // gradient of ½(|W r|² + |z|²)
      h.setIdentity();
      eval(x, use_rest, r0_);
      for (int j = 0; j < kParams; ++j) {
        const Scalar step = Scalar(1e-3);
        Vector xp = x + l.col(j) * step;
        Vector xm = x - l.col(j) * step;
        clamp(xp);
        clamp(xm);
        eval(xp, use_rest, rp_);
        eval(xm, use_rest, rm_);
        for (int k = 0; k < n; ++k) {
          const auto i = static_cast<std::size_t>(k);
          jac_[i][static_cast<std::size_t>(j)] = (rp_[i] - rm_[i]) / (Scalar(2) * step);
        }
      }
      for (int k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        const Scalar w = huber(r0_[i]);
        for (int a = 0; a < kParams; ++a) {
          const Scalar ja = jac_[i][static_cast<std::size_t>(a)];
          g(a) += w * ja * r0_[i];
          for (int b = 0; b <= a; ++b) h(a, b) += w * ja * jac_[i][static_cast<std::size_t>(b)];
        }
      }
      for (int a = 0; a < kParams; ++a)
        for (int b = a + 1; b < kParams; ++b) h(a, b) = h(b, a);
      // Levenberg–Marquardt: damp towards gradient descent until the robust cost drops.
      bool improved = false;
      bool moved = false;
      for (int attempt = 0; attempt < 12; ++attempt) {
        Matrix damped = h;
        damped.diagonal() *= Scalar(1) + lm_damping;
        const Vector delta = -damped.ldlt().solve(g);
        if (!delta.allFinite()) break;
        Vector xc = m0 + l * (z + delta);
        clamp(xc);  // a step past the band ends on its edge; z follows the clamped model
        const Vector zc = l.template triangularView<Eigen::Lower>().solve(xc - m0);
        const Scalar c = objective(zc, xc, use_rest, n);
        if (c < cost) {
          improved = (cost - c) > Scalar(1e-7) * (Scalar(1) + cost);
          z = zc;
          x = xc;
          cost = c;
          moved = true;
          lm_damping = lm_damping * Scalar(0.25) > Scalar(1e-6) ? lm_damping * Scalar(0.25) : Scalar(1e-6);
          break;
        }
        lm_damping *= Scalar(8);
      }
      if (!moved || !improved) break;
    }
    // Final information at the solution, and the goodness of fit: χ²/dof > 1 widens the stop.
    eval(x, use_rest, r0_);
    // Sums relative to the largest residual: a spike of 1e30 rad would overflow Σ r² (an Inf
    // residual_rms or noise_ratio from finite samples).
    Scalar peak = 0;
    Scalar angle_peak = 0;
    for (int k = 0; k < n; ++k) {
      const Scalar m = std::abs(r0_[static_cast<std::size_t>(k)]);
      if (m > peak) peak = m;
      if (k < count_ && m > angle_peak) angle_peak = m;
    }
    Scalar chi2 = 0;      // Σ w·r²/peak
    Scalar angle_ss = 0;  // Σ (r/angle_peak)²
    for (int k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      if (peak > Scalar(0)) chi2 += huber(r0_[i]) * r0_[i] * (r0_[i] / peak);
      if (k < count_ && angle_peak > Scalar(0)) angle_ss += sq(r0_[i] / angle_peak);
    }
    const int dof = n > kParams ? n - kParams : 1;
    Scalar ratio = std::sqrt(chi2 / Scalar(dof)) * std::sqrt(peak);
    if (!(ratio > Scalar(1))) ratio = Scalar(1);
    Matrix info = Matrix::Zero();  // data information in z (without the prior's identity)
    for (int j = 0; j < kParams; ++j) {
      Vector xp = x + l.col(j) * Scalar(1e-3);
      Vector xm = x - l.col(j) * Scalar(1e-3);
      clamp(xp);
      clamp(xm);
      eval(xp, use_rest, rp_);
      eval(xm, use_rest, rm_);
      for (int k = 0; k < n; ++k) {
        const auto i = static_cast<std::size_t>(k);
        jac_[i][static_cast<std::size_t>(j)] = (rp_[i] - rm_[i]) / Scalar(2e-3);
      }
    }
    for (int k = 0; k < n; ++k) {
      const auto i = static_cast<std::size_t>(k);
      const Scalar w = huber(r0_[i]);
      for (int a = 0; a < kParams; ++a)
        for (int b = 0; b < kParams; ++b)
          info(a, b) += w * jac_[i][static_cast<std::size_t>(a)] * jac_[i][static_cast<std::size_t>(b)];
    }
    // Serially correlated residuals (coloured sensor noise, quantization along a smooth path)
    // carry fewer independent samples than they count: the AR(1) variance factor (1+ρ)/(1−ρ)
    // of the lag-1 autocorrelation ρ of the angle residuals widens the stop too.
    const Scalar rho = residual_correlation(angle_peak, angle_ss);
    fit_.residual_correlation = rho;
    info /= ratio * ratio * ((Scalar(1) + rho) / (Scalar(1) - rho));
    const Matrix post_z = (info + Matrix::Identity()).inverse();
    Matrix post = l * post_z * l.transpose();
    post = Scalar(0.5) * (post + post.transpose()).eval();
    // What this stop alone tells: the data information with only the nuisance priors.
    {
      const Matrix info_x = l.transpose().inverse() * info * l.inverse();
      Matrix alone = info_x;
      alone(3, 3) += Scalar(1) / p0(3, 3);
      alone(4, 4) += Scalar(1) / p0(4, 4);
      alone(5, 5) += Scalar(1) / p0(5, 5);
      for (int a = 0; a < kModel; ++a) alone(a, a) += Scalar(1e-12) / p0(a, a);
      const Matrix alone_cov = alone.inverse();
      // A stop that says nothing about a direction (one that ends before the brake acts) leaves
      // `alone` singular where the 1e-12 is below the resolution (float), and the inverse NaN:
      // report the σ that regularization stands for, 1e6 prior σ.
      const auto alone_std = [&](int a) {
        const Scalar v = std::sqrt(std::abs(alone_cov(a, a)));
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
    {
      const Point q = point_of(x);
      fit_.settle = q.settle;
      fit_.predicted_rest = fit_.command_angle + dir * rest_travel(q, stop_time(q));
    }
    // An absurd but finite stop (a speed of 1e154 rad/s travels past the largest double) fits
    // to a non-finite rest: it says nothing and the belief stays.
    const bool finite_fit = is_finite(fit_.predicted_rest) && is_finite(fit_.command_angle) &&
                            is_finite(fit_.residual_rms) && is_finite(fit_.noise_ratio);
    if (!x.allFinite() || !post.allFinite() || !finite_fit)
      return fit_.status = Status::NonFiniteSample;
    if (!frozen_) {
      mean_ = x.template head<kModel>();
      cov_ = post.template topLeftCorner<kModel, kModel>();
      bound(cov_);
      if (trend_var > Scalar(0)) {  // the trend from the model's change (Gaussian conditioning)
        const Eigen::LDLT<ModelMatrix> prior_ldlt(prior_cov);
        const ModelVector gain = prior_ldlt.solve(trend_cov);  // Kᵀ = P_mm⁻¹ c
        const ModelVector innovation = mean_ - prior_mean;
        const Scalar t = trend_ + gain.dot(innovation);
        Scalar v = trend_var - gain.dot((prior_cov - cov_) * gain);
        const Scalar ceiling = sq(params_.trend_prior_std) + sq(params_.trend_drift_std);
        if (!(v > Scalar(0))) v = std::numeric_limits<Scalar>::min();
        if (v > ceiling) v = ceiling;
        if (is_finite(t) && gain.allFinite()) {
          trend_ = t;
          trend_var_ = v;
          trend_cov_ = cov_ * gain;
        }
      }
      ++stops_;
    }
    return fit_.status = Status::Ok;
  }

  //! Lag-1 autocorrelation of the angle residuals in r0_, clamped to [0, 0.9]; angle_ss is
  //! their Σ (r/angle_peak)², as fit() already summed it.
  Scalar residual_correlation(Scalar angle_peak, Scalar angle_ss) const noexcept {
    if (!(angle_peak > Scalar(0)) || !(angle_ss > Scalar(0))) return Scalar(0);
    Scalar lag1 = 0;
    for (int k = 0; k + 1 < count_; ++k)
      lag1 += (r0_[static_cast<std::size_t>(k)] / angle_peak) *
              (r0_[static_cast<std::size_t>(k + 1)] / angle_peak);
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

  template <class Buffer>
  void eval(const Vector& x, bool use_rest, Buffer& r) const noexcept {
    residuals(point_of(x), use_rest, r);
  }

  Scalar objective(const Vector& z, const Vector& x, bool use_rest, int n) noexcept {
    eval(x, use_rest, r0_);
    Scalar c = z.squaredNorm();
    const Scalar t = params_.robust_threshold;
    for (int k = 0; k < n; ++k) {
      const Scalar m = std::abs(r0_[static_cast<std::size_t>(k)]);
      c += m <= t ? m * m : Scalar(2) * t * m - t * t;  // Huber loss (×2)
    }
    return c;
  }

  BrakingLearnerParams<Scalar> params_{};
  ModelVector mean_{ModelVector::Zero()};
  ModelMatrix cov_{ModelMatrix::Identity()};
  Scalar trend_{0};                                 // ȧ per stop
  Scalar trend_var_{0};
  ModelVector trend_cov_{ModelVector::Zero()};      // cov(ȧ, model)
  std::array<Scalar, Capacity> times_{};
  std::array<Scalar, Capacity> angles_{};
  // Residuals: the samples, the rest angle, the observed dead time.
  std::array<Scalar, Capacity + 2> r0_{};
  std::array<Scalar, Capacity + 2> rp_{};
  std::array<Scalar, Capacity + 2> rm_{};
  std::array<std::array<Scalar, kParams>, Capacity + 2> jac_{};
  BrakingFit<Scalar> fit_{};
  Time<Scalar> command_time_{};
  Scalar command_angle_{0};
  Scalar command_speed_{0};
  Scalar command_acceleration_{0};  // the drive's, along the motion, until the brake acts
  Scalar command_kick_{0};          // the current decay's speed at the onset, along the motion
  Scalar observed_dead_time_{0};
  Scalar observed_dead_time_std_{0};  // 0: no observation this stop
  Scalar rest_{0};
  int count_{0};
  int stops_{0};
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
