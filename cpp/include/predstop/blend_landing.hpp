#pragma once
//! \file blend_landing.hpp
//! Closed-loop landing (predictive mode "blend"): the brake fires at the predicted instant as in
//! brake mode (eq. 15–16); from the actuation on, the motor trims the deceleration so that the
//! shaft comes to rest on θ_ref whatever the brake and the inertia really are.
//!
//! Guidance, re-planned every sample from the remaining distance e = d·(θ_ref − θ̂) and the speed
//! towards the target v = d·ω̂ (d the direction of the move):
//!   a_req = (v + a_l)²/(2(e + a_l·τ_b))      (eq. 5 solved for the deceleration)
//!   T_m   = d·(T_b + T_c − J·(a_req + d·d̂))·min(1, v/v_taper), clamped to ±torque_limit
//! (d̂ low-passed over filter_time)
//! where d̂ is the acceleration along +θ the model does not explain (the drive's observer's
//! disturbance state, 0 if unknown) and a_l = r·τ_b·T_b/J the speed the brake's lag still lets
//! the shaft carry (r = e^{−(t − t_a)/τ_b}, the model's brake T_b(t) = T_b·(1 − r) since the
//! actuation t_a, eq. 12): on the model's own plant a_req is the model's deceleration and the
//! trim is zero. The disturbance term gives the
//! motor what the observer already sees of a brake or an inertia that differs from the model;
//! the guidance corrects the rest: a shaft faster than planned for its distance raises a_req,
//! a slower one lowers it. Within ±final_band of the target the last a_req is held (a constant
//! deceleration lands where it was planned; v²/e is noise there); further past it the motor
//! brakes at its limit. The torque is held over a sample, so against the motion the motor adds
//! at most what stops the shaft by the next sample with the brake, J·v/Ts − T_b(t) − T_c, or the
//! brake's own torque T_b(t), under which the brake holds a shaft at rest (the limit, held on,
//! turned the shaft back: at 250 Hz a landing read 0.05° past, 0.03° short in truth, came to
//! rest 0.32° short). Without d̂ the guidance alone cannot push harder than the model's brake, so a brake
//! far stronger than the model still stops short.
//! Below v_taper the trim fades out, so that at rest the motor never outweighs the brake's hold.
//! At rest (v <= rest_speed) the bridge turns off and the brake holds the shaft (Hold).
//!
//! The trim engages only where it is expected to land closer than the brake alone. Each sample
//! the brake alone is predicted to miss θ_ref by δ = e − D, D = (v + a_l)²/(2a) − a_l·τ_b the rest
//! travel under the deceleration the model and d̂ explain, a = (T_b + T_c)/J − d·d̂. That
//! prediction has noise σ_δ²(s) = σ_θ² + s²·σ_ω² + (s²/2)²·σ_d² at s = (v + a_l)/a before rest
//! (the estimate's σ of θ̂, ω̂, d̂; cross-covariances left out), and the stop predicted the
//! brake's landing error to be N(0, σ_p²) when it fired (landing_band.hpp; the start's
//! `brake_landing_std`). Given δ the brake alone misses by g·δ, g = σ_p²/(σ_p² + σ_δ²), with
//! variance g·σ_δ². The trim lands within its own last decision's noise, σ_t = σ_δ(N·Ts) (it
//! decides no later than N = kBlendDecisionSamples samples before rest: over fewer it could not
//! act, and the estimate is at its worst there). So the trim engages once
//!   g²·δ² + g·σ_δ² > σ_t²   (the brake's expected squared miss exceeds the trim's), or
//!   |δ| > engage_z·σ_δ      (the prediction itself is refuted: a brake the band never allowed),
//! and stays engaged for the rest of the landing. Until then the motor adds nothing and the
//! bridge stays off (Brake). On a plant the model describes the brake alone is the more exact
//! landing: near the end the trim would follow the estimate's noise, larger than the stop's own
//! prediction error. Under a scatter the band knows (σ_p ≫ σ_t) the trim engages at once. σ_θ,
//! σ_ω and σ_d all 0, or σ_p unknown (+∞): it engages at the first sample, as without the rule.

#include <cmath>
#include <limits>

#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct BlendLandingParams {
  Scalar target{0};                   //!< θ_ref [rad]
  Scalar inertia{Scalar(5e-4)};       //!< J of the model [kg·m²]
  Scalar brake_torque{Scalar(0.02)};  //!< T_b of the model [N·m]
  Scalar coulomb_torque{Scalar(2e-3)};  //!< T_c of the model [N·m]
  Scalar brake_lag{Scalar(5e-3)};     //!< τ_b of the model [s]
  Scalar torque_limit{Scalar(0.1)};   //!< |T_m| the motor may apply [N·m]
  Scalar final_band{Scalar(8.726646259971648e-4)};  //!< ±distance to θ_ref where a_req is held (0.05°) [rad]
  Scalar taper_speed{Scalar(0.2)};    //!< v_taper: the trim fades out below this speed [rad/s]
  //! T_f of a first-order low-pass on d̂ (its sample noise; a_req's correction stays
  //! unfiltered); 0 = none [s]
  Scalar filter_time{Scalar(0.006)};
  Scalar rest_speed{Scalar(0.02)};    //!< |ω̂| at or below which the landing ends [rad/s]
  Scalar sample_period{Scalar(1e-3)};  //!< Ts of the landing's samples [s]
  Scalar angle_std{0};        //!< σ_θ of θ̂ the landing reads [rad]; 0 = none known
  Scalar speed_std{0};        //!< σ_ω of ω̂ [rad/s]; 0 = none known
  Scalar disturbance_std{0};  //!< σ_d of the low-passed d̂ (a bound will do) [rad/s²]; 0 = none
  Scalar engage_z{Scalar(5)};  //!< |δ|/σ_δ that refutes the stop's band and engages the trim [1]
};

template <class Scalar>
inline Status validate(const BlendLandingParams<Scalar>& p) noexcept {
  if (!is_finite(p.target)) return Status::InvalidTarget;
  if (!detail::finite_positive(p.inertia)) return Status::InvalidInertia;
  if (!detail::finite_positive(p.brake_torque)) return Status::InvalidBrakeTorque;
  if (!detail::finite_non_negative(p.coulomb_torque)) return Status::InvalidFriction;
  if (!detail::finite_non_negative(p.brake_lag)) return Status::InvalidBrakeLag;
  if (!detail::finite_positive(p.torque_limit)) return Status::InvalidTorqueLimit;
  if (!detail::finite_positive(p.final_band)) return Status::InvalidBand;
  if (!detail::finite_positive(p.taper_speed)) return Status::InvalidTaperSpeed;
  if (!detail::finite_non_negative(p.filter_time)) return Status::InvalidLandingFilterTime;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!detail::finite_non_negative(p.angle_std) || !detail::finite_non_negative(p.speed_std) ||
      !detail::finite_non_negative(p.disturbance_std) || !detail::finite_positive(p.engage_z))
    return Status::InvalidLandingNoise;
  return Status::Ok;
}

//! The trim engages no later than this many samples before the shaft is predicted at rest.
inline constexpr int kBlendDecisionSamples = 4;

template <class Scalar>
class BlendLanding {
 public:
  Status configure(const BlendLandingParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Idle: no landing started.
  void reset() noexcept {
    phase_ = Phase::Idle;
    fault_reason_ = configured_ ? Status::Ok : Status::NotConfigured;
    direction_ = Scalar(0);
    actuation_time_ = Time<Scalar>{};
    required_deceleration_ = Scalar(0);
    trim_ = Scalar(0);
    last_time_ = Time<Scalar>{};
    filtering_ = false;
    engaged_ = false;
    prior_var_ = Scalar(0);
    torque_ = Scalar(0);
  }

  //! A new target (between moves): the landing goes back to Idle. NaN or Inf: faulted.
  void set_target(Scalar target) noexcept {
    reset();
    if (!is_finite(target)) {
      phase_ = Phase::Fault;
      fault_reason_ = Status::InvalidTarget;
      return;
    }
    params_.target = target;
  }

  //! The brake acts from `actuation_time` [s]; the move goes in `direction` (±1);
  //! `brake_landing_std` is σ_p, the σ of the brake alone's landing error the stop predicted at
  //! its command [rad] (+∞ or NaN: unknown, the trim engages at once). A direction that is not
  //! ±1, a time that is not finite or a negative σ_p latches the fault.
  void start(Time<Scalar> actuation_time, Scalar direction,
             Scalar brake_landing_std = std::numeric_limits<Scalar>::infinity()) noexcept {
    if (phase_ == Phase::Fault) return;
    if (!configured_ || !is_finite(actuation_time) ||
        (direction != Scalar(1) && direction != Scalar(-1)) || brake_landing_std < Scalar(0)) {
      fault(configured_ ? Status::NonFiniteMeasurement : Status::NotConfigured);
      return;
    }
    phase_ = Phase::Landing;
    direction_ = direction;
    actuation_time_ = actuation_time;
    required_deceleration_ = Scalar(0);
    trim_ = Scalar(0);
    last_time_ = actuation_time;
    filtering_ = false;
    engaged_ = false;
    prior_var_ = is_finite(brake_landing_std) ? brake_landing_std * brake_landing_std
                                              : std::numeric_limits<Scalar>::infinity();
  }

  //! One sample of the landing: TorqueReference (the motor's trim) while it lands, Hold once
  //! at rest; Brake (no motor torque, the bridge off) until the trim engages (the file comment),
  //! when idle or faulted (status Fault). Never NaN or Inf.
  //! `disturbance`: the acceleration along +θ that the model does not explain, d̂ (e.g.
  //! CurrentObserver::disturbance() of an observer given the model's brake as an input); 0 when
  //! none is known [rad/s²]. Not finite: the landing faults.
  Command<Scalar> step(const Estimate<Scalar>& est, Scalar disturbance = Scalar(0)) noexcept {
    Command<Scalar> out;
    out.kind = CommandKind::Brake;
    if (phase_ == Phase::Idle || phase_ == Phase::Fault) {
      out.status = phase_ == Phase::Fault ? Status::Fault : Status::Ok;
      return out;
    }
    if (!is_finite(est.time) || !is_finite(est.angle) || !is_finite(est.speed) ||
        !is_finite(disturbance)) {
      fault(Status::NonFiniteMeasurement);
      out.status = Status::Fault;
      return out;
    }
    out.predicted_stop_angle = params_.target;
    if (phase_ == Phase::Rest) {
      out.kind = CommandKind::Hold;
      return out;
    }
    const Scalar d = direction_;
    const Scalar e = d * (params_.target - est.angle);  // remaining distance [rad]
    const Scalar v = d * est.speed;                      // speed towards the target [rad/s]
    if (v <= params_.rest_speed) {
      phase_ = Phase::Rest;
      torque_ = Scalar(0);
      out.kind = CommandKind::Hold;
      return out;
    }
    const Scalar J = params_.inertia;
    const Scalar a_max = (params_.torque_limit + params_.brake_torque + params_.coulomb_torque) / J;
    // The brake's torque still missing (eq. 12: a share r of its lag ahead) lets the shaft
    // carry a_l = r·τ_b·T_b/J more speed: a constant deceleration a over the rest of the stop
    // travels (v + a_l)²/(2a) − a_l·τ_b, so the one that rests on θ_ref is
    // a_req = (v + a_l)²/(2(e + a_l·τ_b)), the model's own deceleration on the model's own plant
    // (the rest travel of travel_during_brake_lag in kinematics.hpp, solved for a).
    const Scalar brake = params_.brake_torque;
    const Scalar resist = brake + params_.coulomb_torque;
    const Scalar brake_now = brake_torque_at(est.time);                   // T_b(t), eq. 12
    const Scalar missing = Scalar(1) - brake_now / brake;                  // r
    const Scalar carried = missing * params_.brake_lag * brake / J;         // a_l [rad/s]
    const Scalar ahead = e + carried * params_.brake_lag;  // the distance it has [rad]
    const Scalar reach = v + carried;                       // the speed it sheds [rad/s]
    const Scalar taper = v < params_.taper_speed ? v / params_.taper_speed : Scalar(1);
    // What the model does not explain already decelerates by −d·d̂: the motor supplies the rest.
    Scalar extra = -d * disturbance;
    extra = extra > a_max ? a_max : (extra < -a_max ? -a_max : extra);
    // d̂ low-passed over T_f (the first sample passes as it is): its sample noise, not a_req's
    // correction, is what the trim should not follow.
    const Scalar dt = est.time > last_time_ ? elapsed<Scalar>(est.time, last_time_) : Scalar(0);
    const Scalar k = filtering_ && params_.filter_time > Scalar(0)
                         ? dt / (params_.filter_time + dt)
                         : Scalar(1);
    trim_ += k * (extra - trim_);
    filtering_ = true;
    last_time_ = est.time;
    if (!engaged_) engaged_ = trim_helps(e, reach, carried, resist / J, trim_);
    if (!engaged_) {  // the brake alone is expected to land closer: no trim, the bridge off
      required_deceleration_ = resist / J + trim_;
      torque_ = Scalar(0);
      return out;
    }
    if (e < -params_.final_band) {
      required_deceleration_ = a_max;  // past the target: brake as hard as the motor can
    } else if (e > params_.final_band) {
      const Scalar a = reach * reach / (Scalar(2) * ahead);  // eq. 5 with the lag's carry
      required_deceleration_ = a < a_max ? a : a_max;
    }  // within ±final_band of the target the last a_req holds (v²/e is noise there)
    Scalar t = d * (resist - J * (required_deceleration_ - trim_)) * taper;
    // The torque is held over the sample. Against the motion the motor adds at most what, with
    // the brake, brings the shaft to rest by the next sample (J·v/Ts − T_b(t) − T_c), or the
    // brake's own torque T_b(t), which cannot turn a shaft at rest back: beyond both, a shaft
    // at rest within the sample is turned back for the rest of it.
    const Scalar stopping = J * v / params_.sample_period - brake_now - params_.coulomb_torque;
    const Scalar most = stopping > brake_now ? stopping : brake_now;
    if (d * t < -most) t = -d * most;
    const Scalar lim = params_.torque_limit;
    t = t > lim ? lim : (t < -lim ? -lim : t);
    if (!is_finite(t)) {
      fault(Status::NonFiniteMeasurement);
      out.kind = CommandKind::Brake;
      out.status = Status::Fault;
      return out;
    }
    torque_ = t;
    out.kind = CommandKind::TorqueReference;
    out.torque_reference = t;
    return out;
  }

  //! The model's brake torque at `time` while landing, T_b·(1 − e^{−(t − t_a)/τ_b}) (eq. 12),
  //! against the motion; 0 before the actuation and when not landing [N·m].
  Scalar brake_torque_at(Time<Scalar> time) const noexcept {
    if (phase_ != Phase::Landing || !is_finite(time)) return Scalar(0);
    const Scalar since = elapsed<Scalar>(time, actuation_time_);
    if (since <= Scalar(0)) return Scalar(0);
    if (params_.brake_lag <= Scalar(0) || since >= Scalar(50) * params_.brake_lag)
      return params_.brake_torque;
    return params_.brake_torque * (Scalar(1) - std::exp(-since / params_.brake_lag));
  }

  const BlendLandingParams<Scalar>& params() const noexcept { return params_; }
  //! σ_t, the trim's own landing band: the noise of its last decision, σ_δ at N·Ts before rest
  //! (N = kBlendDecisionSamples; the file comment) [rad]. 0 when no σ of the estimate is known.
  Scalar trim_landing_std() const noexcept {
    return std::sqrt(miss_variance(Scalar(kBlendDecisionSamples) * params_.sample_period));
  }
  bool configured() const noexcept { return configured_; }
  bool landing() const noexcept { return phase_ == Phase::Landing; }
  bool at_rest() const noexcept { return phase_ == Phase::Rest; }
  bool faulted() const noexcept { return phase_ == Phase::Fault; }
  //! The trim has engaged in this landing (the file comment).
  bool engaged() const noexcept { return engaged_; }
  Status fault_reason() const noexcept { return fault_reason_; }
  //! a_req of the last landing sample [rad/s²]
  Scalar required_deceleration() const noexcept { return required_deceleration_; }
  //! T_m of the last landing sample [N·m]
  Scalar torque() const noexcept { return torque_; }

 private:
  enum class Phase : unsigned char { Idle, Landing, Rest, Fault };

  //! The engagement rule of the file comment: the brake alone, under the model's deceleration
  //! `modeled` and the low-passed `unexplained` one (−d·d̂), `e` ahead of θ_ref at the speed
  //! v + a_l = `reach` (a_l = `carried`).
  bool trim_helps(Scalar e, Scalar reach, Scalar carried, Scalar modeled,
                  Scalar unexplained) const noexcept {
    // Without σ_p or without the estimate's σ there is nothing to weigh: trim at once.
    if (!is_finite(prior_var_) || (params_.angle_std == Scalar(0) &&
                                   params_.speed_std == Scalar(0) &&
                                   params_.disturbance_std == Scalar(0)))
      return true;
    // The last samples before the model's rest decide nothing: the trim would act over fewer
    // samples than it needs, on the estimate's worst (the friction near rest, d̂'s noise there).
    const Scalar last = Scalar(kBlendDecisionSamples) * params_.sample_period;
    if (reach < last * modeled) return false;
    const Scalar a = modeled + unexplained;
    if (!(a > Scalar(0))) return true;  // nothing explains a stop: the trim must act
    const Scalar reach_time = reach / a;  // ∂D/∂v [s]
    const Scalar miss = e - (Scalar(0.5) * reach * reach_time - carried * params_.brake_lag);
    const Scalar noise = miss_variance(reach_time);
    if (miss * miss > params_.engage_z * params_.engage_z * noise) return true;  // band refuted
    const Scalar total = prior_var_ + noise;
    if (!(total > Scalar(0))) return false;  // a certain prediction of no miss
    const Scalar g = prior_var_ / total;
    // E[δ_true² | δ] against the trim's own σ_t², its miss's noise where it last decides
    return g * g * miss * miss + g * noise > miss_variance(last);
  }

  //! σ_δ² of the predicted miss at `reach_time` = (v + a_l)/a before rest (the file comment).
  Scalar miss_variance(Scalar reach_time) const noexcept {
    const Scalar sensitivity = Scalar(0.5) * reach_time * reach_time;  // −∂D/∂a [s²]
    return params_.angle_std * params_.angle_std +
           reach_time * reach_time * params_.speed_std * params_.speed_std +
           sensitivity * sensitivity * params_.disturbance_std * params_.disturbance_std;
  }

  void fault(Status reason) noexcept {
    phase_ = Phase::Fault;
    fault_reason_ = reason;
    torque_ = Scalar(0);
  }

  BlendLandingParams<Scalar> params_{};
  bool configured_{false};
  Phase phase_{Phase::Idle};
  Status fault_reason_{Status::NotConfigured};
  Scalar direction_{0};
  Time<Scalar> actuation_time_{};
  Scalar required_deceleration_{0};
  Scalar trim_{0};       // low-passed deceleration the motor adds [rad/s²]
  Time<Scalar> last_time_{};  // instant of the last landing sample [s]
  bool filtering_{false};
  bool engaged_{false};  // the trim acts (latched for the landing)
  Scalar prior_var_{0};  // σ_p² of the brake's landing error [rad²]; +∞ unknown
  Scalar torque_{0};
};

}  // namespace predstop
