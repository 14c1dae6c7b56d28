#pragma once
//! \file identification.hpp
//! In-move identification of a drive (plant eq. 1 with the drive's measured current): a recursive
//! least-squares estimator with exponential forgetting, bounded covariance, an outlier gate and a
//! plausibility box, and a wrapper that estimates the inertia J and the resisting torque
//! T_resist (load + friction) from K_t·i − T_resist = J·α during a move. Fixed-size Eigen,
//! noexcept, allocation-free; a faulted or non-finite sample never changes an estimate.

#include <Eigen/Dense>
#include <cmath>
#include <cstdint>
#include <limits>

#include "predstop/detail/significance_gate.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! Settings of a recursive least-squares estimator of N parameters x in y = φᵀx + noise.
template <class Scalar, int N>
struct RlsParams {
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  Vector prior{Vector::Zero()};      //!< initial estimate x₀ [units of x]
  Vector prior_std{Vector::Ones()};  //!< initial standard deviation of x₀ (P₀ = diag(σ²)) [units of x]
  Vector lower{Vector::Constant(-std::numeric_limits<Scalar>::max())};  //!< plausibility band min
  Vector upper{Vector::Constant(std::numeric_limits<Scalar>::max())};   //!< plausibility band max
  Scalar forgetting{1};              //!< λ in (0, 1]: weight λᵏ on a sample k updates old (1 = none)
  Scalar noise_std{1};               //!< standard deviation of the noise on y [units of y]
  //! Bound on trace(P) [units of x², summed]; forgetting without excitation cannot wind P up past
  //! it (P is scaled back). <= 0 or non-finite is invalid; use a large value for "no bound".
  Scalar max_covariance_trace{Scalar(1e12)};
  //! Samples whose innovation exceeds gate·√(φᵀPφ + σ²) are skipped (0 = off) [1].
  Scalar outlier_gate{0};
  //! After this many consecutive rejections the next sample is accepted: a gate cannot lock the
  //! estimator out of a real change (as the observers' outlier gate) [samples, >= 1].
  int max_consecutive_outliers{5};
};

//! Validate RLS settings; the Status names the first bad field.
template <class Scalar, int N>
inline Status validate(const RlsParams<Scalar, N>& p) noexcept {
  if (!(p.forgetting > Scalar(0) && p.forgetting <= Scalar(1))) return Status::InvalidForgetting;
  // σ² is the sample variance: one that underflows to 0 (1e-27 in float) makes the update 0/0
  // once P has collapsed, and every later sample is rejected; one that overflows, never learns.
  if (!detail::finite_positive(p.noise_std) || !is_finite(p.noise_std * p.noise_std) ||
      p.noise_std * p.noise_std < std::numeric_limits<Scalar>::min())
    return Status::InvalidMeasurementNoise;
  if (!detail::finite_positive(p.max_covariance_trace)) return Status::InvalidCovarianceBound;
  // An update divides P (entries up to the trace bound) by λ and adds λ·σ² to φᵀPφ: a λ so
  // small that the one overflows (1e-40 in float) or the other underflows to 0 (0/0 once P has
  // collapsed along φ) would reject every sample.
  if (!is_finite(Scalar(4) * p.max_covariance_trace / p.forgetting) ||
      p.forgetting * (p.noise_std * p.noise_std) < std::numeric_limits<Scalar>::min())
    return Status::InvalidForgetting;
  if (!detail::finite_non_negative(p.outlier_gate)) return Status::InvalidOutlierGate;
  if (p.max_consecutive_outliers < 1) return Status::InvalidMaxConsecutiveOutliers;
  Scalar trace = 0;
  for (int i = 0; i < N; ++i) {
    if (!detail::finite_positive(p.prior_std(i))) return Status::InvalidCovarianceBound;
    if (!is_finite(p.lower(i)) || !is_finite(p.upper(i)) || !(p.lower(i) < p.upper(i)) ||
        !is_finite(p.prior(i)) || p.prior(i) < p.lower(i) || p.prior(i) > p.upper(i))
      return Status::InvalidPlausibilityBand;
    trace += p.prior_std(i) * p.prior_std(i);
  }
  if (trace > p.max_covariance_trace) return Status::InvalidCovarianceBound;
  return Status::Ok;
}

//! Recursive least squares with exponential forgetting (min Σ λ^{n−k}(y_k − φ_kᵀx)²/σ² plus the
//! prior weighted λⁿ), a bounded covariance and an estimate reported inside the plausibility band.
//! The recursion itself runs on an estimate bounded only by the band widened by its width on each
//! side: projecting the recursion's own state onto the band would leave it inconsistent with P (a
//! collinear early ramp that swings Ĵ to the band's edge then biases it for good: +35 % on a ramp
//! + cruise the batch solution gets within 3 %).
template <class Scalar, int N>
class RecursiveLeastSquares {
 public:
  using Vector = Eigen::Matrix<Scalar, N, 1>;
  using Matrix = Eigen::Matrix<Scalar, N, N>;

  //! Validate and adopt settings; starts from the prior. Not real-time.
  Status configure(const RlsParams<Scalar, N>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Back to the prior (x₀, P₀ = diag(σ₀²)); the settings stay.
  void reset() noexcept {
    x_ = params_.prior;
    state_ = params_.prior;
    p_ = params_.prior_std.cwiseAbs2().asDiagonal();
    updates_ = 0;
    rejected_ = 0;
    last_innovation_ = Scalar(0);
  }

  //! Freeze: update() leaves the estimate unchanged while frozen (Status::Ok is still returned).
  void set_frozen(bool frozen) noexcept { frozen_ = frozen; }
  bool frozen() const noexcept { return frozen_; }

  //! One sample y = φᵀx (weight w scales 1/σ²). Non-finite φ, y or w → NonFiniteSample, and an
  //! innovation past the gate → OutlierRejected: in both cases nothing changes. noexcept,
  //! allocation-free.
  Status update(const Vector& phi, Scalar y, Scalar weight = Scalar(1)) noexcept {
    if (!configured_) return Status::NotConfigured;
    if (!phi.allFinite() || !is_finite(y) || !is_finite(weight) || weight < Scalar(0))
      return Status::NonFiniteSample;
    if (frozen_ || weight == Scalar(0)) return Status::Ok;
    const Scalar r = params_.noise_std * params_.noise_std / weight;  // sample variance
    const Vector pphi = p_ * phi;
    const Scalar s = phi.dot(pphi);  // φᵀPφ: variance of the prediction
    const Scalar e = y - phi.dot(state_);
    if (!is_finite(s) || !is_finite(e)) return Status::NonFiniteSample;
    const Scalar gate = params_.outlier_gate;
    if (gate > Scalar(0) && e * e > gate * gate * (s + r) &&
        rejected_ < params_.max_consecutive_outliers) {
      last_innovation_ = e;
      ++rejected_;
      return Status::OutlierRejected;
    }
    const Scalar lambda = params_.forgetting;
    const Vector k = pphi / (lambda * r + s);
    Vector x = state_ + k * e;
    Matrix p = (p_ - k * pphi.transpose()) / lambda;
    p = Scalar(0.5) * (p + p.transpose()).eval();  // keep P symmetric in finite precision
    for (int i = 0; i < N; ++i)
      if (!(p(i, i) > Scalar(0))) p(i, i) = std::numeric_limits<Scalar>::min();
    // Rounding can leave P indefinite (a variance cancelled to ~0 beside a large covariance, e.g.
    // after a strongly exciting sample in float): the trace bound does not see that covariance,
    // forgetting grows it as λ⁻ᵏ until it overflows, and every later sample is rejected. A
    // covariance has |P_ij| <= √(P_ii·P_jj): clamp to that.
    for (int i = 0; i < N; ++i) {
      for (int j = i + 1; j < N; ++j) {
        const Scalar c = std::sqrt(p(i, i)) * std::sqrt(p(j, j));
        if (p(i, j) > c || p(i, j) < -c) p(i, j) = p(j, i) = p(i, j) > Scalar(0) ? c : -c;
      }
    }
    const Scalar trace = p.trace();
    if (!x.allFinite() || !p.allFinite() || !is_finite(trace)) return Status::NonFiniteSample;
    if (trace > params_.max_covariance_trace) {
      p *= params_.max_covariance_trace / trace;
      for (int i = 0; i < N; ++i)  // the scale can underflow a variance to 0: frozen for good
        if (!(p(i, i) > Scalar(0))) p(i, i) = std::numeric_limits<Scalar>::min();
    }
    // The recursion's state within the widened band (absurd data cannot run it away); the
    // estimate never leaves the plausibility band.
    const Vector width = params_.upper - params_.lower;
    state_ = x.cwiseMax(params_.lower - width).cwiseMin(params_.upper + width);
    x_ = state_.cwiseMax(params_.lower).cwiseMin(params_.upper);
    p_ = p;
    last_innovation_ = e;
    rejected_ = 0;
    ++updates_;
    return Status::Ok;
  }

  const Vector& estimate() const noexcept { return x_; }
  //! P: the covariance of the estimate for the noise_std given [units of x²].
  const Matrix& covariance() const noexcept { return p_; }
  //! √P_ii: standard deviation of parameter i [units of x_i].
  Scalar std_dev(int i) const noexcept { return std::sqrt(p_(i, i)); }
  //! Innovation y − φᵀx of the last sample seen (accepted or rejected) [units of y].
  Scalar last_innovation() const noexcept { return last_innovation_; }
  std::uint32_t updates() const noexcept { return updates_; }
  bool configured() const noexcept { return configured_; }
  const RlsParams<Scalar, N>& params() const noexcept { return params_; }

 private:
  RlsParams<Scalar, N> params_{};
  Vector x_{Vector::Zero()};      // the estimate, inside the band
  Vector state_{Vector::Zero()};  // the recursion's own, inside the widened band
  Matrix p_{Matrix::Identity()};
  Scalar last_innovation_{0};
  std::uint32_t updates_{0};
  int rejected_{0};
  bool configured_{false};
  bool frozen_{false};
};

//! What a drive has at one sample: the observer's estimate and the measured motor current.
template <class Scalar>
struct DriveSample {
  Estimate<Scalar> estimate;  //!< θ̂ [rad], ω̂ [rad/s], α̂ [rad/s²] at estimate.time [s]
  Scalar current{0};          //!< measured motor current i [A]
  std::uint8_t flags{0};      //!< != 0: a sensor/decoder/current fault; the sample is ignored
  //! The resisting torque's regressor sgn ω through the same filter as α̂ and the current, when
  //! the caller filters both sides itself (current_filter_time = 0); NaN: the identifier filters
  //! sgn ω̂ with current_filter_time [1].
  Scalar sign_regressor{std::numeric_limits<Scalar>::quiet_NaN()};
};

//! Settings of the in-move drive identification (eq. 1: K_t·i − T_resist = J·α while driving).
template <class Scalar>
struct DriveIdentifierParams {
  Scalar torque_constant{Scalar(0.02)};     //!< K_t, known [N·m/A]
  Scalar inertia_prior{Scalar(5e-4)};       //!< J₀ [kg·m²]
  Scalar inertia_prior_std{Scalar(2.5e-4)}; //!< σ of J₀ [kg·m²]
  Scalar inertia_min{Scalar(2.5e-4)};       //!< plausibility band of J [kg·m²]
  Scalar inertia_max{Scalar(1e-3)};
  Scalar resisting_prior{Scalar(2e-3)};     //!< T_resist₀ opposing the motion [N·m]
  Scalar resisting_prior_std{Scalar(5e-3)}; //!< σ of T_resist₀ [N·m]
  Scalar resisting_min{Scalar(-0.01)};      //!< plausibility band of T_resist [N·m]
  Scalar resisting_max{Scalar(0.02)};
  Scalar current_noise_std{Scalar(0.01)};   //!< noise on the (filtered) current [A]
  //! σ of the noise on α̂ [rad/s²] (e.g. acceleration_noise_gain × σ of the angle samples): the
  //! regressor's own error, J₀·σ_α on the torque beside K_t·σ_i (0: α̂ exact). Without it the
  //! estimator trusts each sample as if only the current were noisy: a few noisy α̂ of the early
  //! ramp (250 Hz) throw Ĵ to the band's edge and the outlier gate holds it there.
  Scalar acceleration_noise_std{0};
  Scalar forgetting{Scalar(0.999)};         //!< λ per sample (0.999 at 1 kHz: ~1 s memory)
  //! Low-pass time constant applied to K_t·i before the regression [s]: set it to the observer's
  //! acceleration filter time so both sides of eq. 1 see the same delay (0 = unfiltered). Like
  //! the observer's α̂, the filter starts at 0 (a move starts at rest) and holds through faults.
  Scalar current_filter_time{0};
  Scalar sample_period{Scalar(1e-3)};       //!< Ts [s]
  Scalar min_speed{Scalar(0.05)};           //!< |ω̂| below this (stiction, presliding) is skipped [rad/s]
  Scalar outlier_gate{Scalar(5)};           //!< innovation gate in σ (0 = off) [1]
  //! A raw current that jumps from the last accepted one by more than this is a spike: skipped
  //! before the filter (which would spread it), at most 3 in a row (0 = off) [A].
  Scalar current_spike_gate{0};
};

//! Validate drive-identification settings; the Status names the first bad field.
template <class Scalar>
inline Status validate(const DriveIdentifierParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.torque_constant)) return Status::InvalidTorqueConstant;
  if (!detail::finite_positive(p.inertia_prior) || !detail::finite_positive(p.inertia_min) ||
      !is_finite(p.inertia_max) || !(p.inertia_min < p.inertia_max) ||
      p.inertia_prior < p.inertia_min || p.inertia_prior > p.inertia_max)
    return Status::InvalidPlausibilityBand;
  if (!is_finite(p.resisting_prior) || !is_finite(p.resisting_min) ||
      !is_finite(p.resisting_max) || !(p.resisting_min < p.resisting_max) ||
      p.resisting_prior < p.resisting_min || p.resisting_prior > p.resisting_max)
    return Status::InvalidPlausibilityBand;
  if (!detail::finite_positive(p.inertia_prior_std) ||
      !detail::finite_positive(p.resisting_prior_std))
    return Status::InvalidCovarianceBound;
  if (!detail::finite_positive(p.current_noise_std) ||
      !detail::finite_non_negative(p.acceleration_noise_std))
    return Status::InvalidMeasurementNoise;
  if (!(p.forgetting > Scalar(0) && p.forgetting <= Scalar(1))) return Status::InvalidForgetting;
  if (!detail::finite_non_negative(p.current_filter_time)) return Status::InvalidFilterTime;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!detail::finite_non_negative(p.min_speed)) return Status::InvalidRestSpeed;
  if (!detail::finite_non_negative(p.outlier_gate)) return Status::InvalidOutlierGate;
  if (!detail::finite_non_negative(p.current_spike_gate)) return Status::InvalidCurrentSpikeGate;
  return Status::Ok;
}

//! A change of the identified J and T_resist from their priors reaches the model only where it
//! stands out of the estimate's covariance: none within 3 σ (Mahalanobis), all beyond 6 σ.
inline constexpr double kIdentificationGate = 3.0;

//! In-move identification of J and T_resist: RLS on y = K_t·ī, φ = [α̂, sgn̄ ω̂] (eq. 1 with
//! T_m = K_t·i, T_resist = T_L + T_f opposing the motion), ī and sgn̄ ω̂ through the same low-pass
//! as the observer's α̂. The start ramp (α ≠ 0) identifies J, the cruise (α ≈ 0) T_resist.
template <class Scalar>
class DriveIdentifier {
 public:
  using Rls = RecursiveLeastSquares<Scalar, 2>;

  //! Validate and adopt settings; starts from the priors. Not real-time.
  Status configure(const DriveIdentifierParams<Scalar>& params) noexcept {
    Status s = detail::adopt_params(params, params_, configured_);
    if (s != Status::Ok) return s;
    RlsParams<Scalar, 2> rp;
    rp.prior << params.inertia_prior, params.resisting_prior;
    rp.prior_std << params.inertia_prior_std, params.resisting_prior_std;
    rp.lower << params.inertia_min, params.resisting_min;
    rp.upper << params.inertia_max, params.resisting_max;
    rp.forgetting = params.forgetting;
    rp.noise_std = std::hypot(params.torque_constant * params.current_noise_std,
                              params.inertia_prior * params.acceleration_noise_std);
    const Scalar w = params.inertia_max - params.inertia_min;
    const Scalar r = params.resisting_max - params.resisting_min;
    rp.max_covariance_trace = w * w + r * r;  // never wider than the band itself
    const Scalar prior_trace = rp.prior_std.squaredNorm();
    if (prior_trace > rp.max_covariance_trace) rp.max_covariance_trace = prior_trace;
    rp.outlier_gate = params.outlier_gate;
    s = rls_.configure(rp);
    configured_ = (s == Status::Ok);
    reset();
    return s;
  }

  //! Back to the priors (e.g. a new load); settings stay.
  void reset() noexcept {
    rls_.reset();
    filtered_torque_ = Scalar(0);
    filtered_sign_ = Scalar(0);
    last_current_ = Scalar(0);
    spikes_ = 0;
    last_speed_ = Scalar(0);
  }

  //! Freeze/unfreeze the estimates (update() still filters the current but changes nothing).
  void set_frozen(bool frozen) noexcept { rls_.set_frozen(frozen); }
  bool frozen() const noexcept { return rls_.frozen(); }

  //! One sample while the drive drives (not while braking). Faulted or non-finite samples (or a
  //! current so large that K_t·i overflows) and samples near rest change nothing. noexcept,
  //! allocation-free.
  Status update(const DriveSample<Scalar>& s) noexcept {
    if (!configured_) return Status::NotConfigured;
    const Estimate<Scalar>& e = s.estimate;
    if (s.flags != 0 || !is_finite(e.speed) || !is_finite(e.acceleration) ||
        !is_finite(s.current) || !is_finite(e.time))
      return s.flags != 0 ? Status::Fault : Status::NonFiniteSample;
    const Scalar gate = params_.current_spike_gate;
    if (gate > Scalar(0) && std::abs(s.current - last_current_) > gate && spikes_ < 3) {
      ++spikes_;
      return Status::OutlierRejected;
    }
    const Scalar torque = params_.torque_constant * s.current;
    const Scalar ts = params_.sample_period;
    const Scalar tf = params_.current_filter_time;
    // Both sides of eq. 1 through the same filter: LPF(K_t·i) = J·α̂ + T_resist·LPF(sign ω̂).
    const Scalar filtered_torque = (tf * filtered_torque_ + ts * torque) / (tf + ts);
    // A finite current so large that K_t·i overflows would leave the filter Inf (NaN once
    // multiplied by tf = 0) for good, and every later sample rejected: changes nothing instead.
    if (!is_finite(filtered_torque)) return Status::NonFiniteSample;
    spikes_ = 0;
    last_current_ = s.current;
    filtered_torque_ = filtered_torque;
    filtered_sign_ = is_finite(s.sign_regressor)
                         ? s.sign_regressor
                         : (tf * filtered_sign_ + ts * sign(e.speed)) / (tf + ts);
    if (std::abs(e.speed) < params_.min_speed) return Status::Ok;
    typename Rls::Vector phi;
    phi << e.acceleration, filtered_sign_;
    const Status st = rls_.update(phi, filtered_torque_);
    if (st == Status::Ok) last_speed_ = std::abs(e.speed);
    return st;
  }

  Scalar inertia() const noexcept { return rls_.estimate()(0); }            //!< Ĵ [kg·m²]
  Scalar resisting_torque() const noexcept { return rls_.estimate()(1); }   //!< T̂_resist [N·m]
  Scalar inertia_std() const noexcept { return rls_.std_dev(0); }           //!< σ(Ĵ) [kg·m²]
  Scalar resisting_torque_std() const noexcept { return rls_.std_dev(1); }  //!< σ(T̂) [N·m]
  //! |ω̂| of the last accepted sample (the speed T̂_resist was seen at) [rad/s].
  Scalar last_speed() const noexcept { return last_speed_; }
  const Rls& estimator() const noexcept { return rls_; }
  const DriveIdentifierParams<Scalar>& params() const noexcept { return params_; }

  //! The estimate carried into the controller's model: the priors plus the identified change,
  //! where that change stands out of the estimate's own covariance (Mahalanobis distance,
  //! detail::gated_share with kIdentificationGate); within it, the priors. On a drive that equals
  //! its commissioned model, the regression's noise then stays out of the stop.
  typename Rls::Vector carried_estimate() const noexcept {
    return detail::gated_estimate<Scalar, 2>(rls_.params().prior, rls_.estimate(),
                                             rls_.covariance(), Scalar(kIdentificationGate));
  }

  //! The controller's model with the identified J and T_resist as carried_estimate() gives them:
  //! inertia ← Ĵ, and the part of T̂_resist its friction belief (T_c + B·|ω|) does not explain
  //! becomes load_torque along the direction `dir` of the move. Brake torque, dead time and lag
  //! stay (adaptation.hpp learns them).
  PredictiveStopParams<Scalar> apply(PredictiveStopParams<Scalar> model,
                                     Scalar dir) const noexcept {
    const typename Rls::Vector carried = carried_estimate();
    model.inertia = carried(0);
    const Scalar friction = model.coulomb_torque + model.viscous_coefficient * last_speed_;
    Scalar load = carried(1) - friction;
    const Scalar hold = Scalar(0.95) * (model.brake_torque + model.coulomb_torque);
    if (load > hold) load = hold;   // validate(): the brake must hold the load
    if (load < -hold) load = -hold;
    model.load_torque = (dir < Scalar(0) ? -load : load);
    return model;
  }

 private:
  DriveIdentifierParams<Scalar> params_{};
  Rls rls_{};
  Scalar filtered_torque_{0};
  Scalar filtered_sign_{0};
  Scalar last_current_{0};
  Scalar last_speed_{0};
  int spikes_{0};
  bool configured_{false};
};

}  // namespace predstop
