#pragma once
//! \file kalman_observer.hpp
//! Kalman filter on x = (θ, ω, α) with a white-jerk process model (continuous jerk spectral
//! density q) and an angle measurement of variance r:
//!   x ← F(dt)·x, F = [1 dt dt²/2; 0 1 dt; 0 0 1],
//!   Q(dt) = q·[dt⁵/20 dt⁴/8 dt³/6; dt⁴/8 dt³/3 dt²/2; dt³/6 dt²/2 dt],
//! dt taken from the update time stamps. The normalized innovation y/√S gates outliers; after
//! max_consecutive_outliers rejections in a row the filter re-locks on the measurement. The
//! estimate is extrapolated over the measurement latency (age) to the sample instant.
//! The covariance is carried as a square root P = S·Sᵀ (predict by a QR triangularization,
//! correct by Potter's update), so it stays symmetric positive in float even when the priors are
//! 1e8 times the settled variance; a time base that moved (samples whose time does not increase,
//! max_consecutive_outliers of them in a row) re-initializes the filter on the next one; an
//! update whose result would not be finite latches the fault and keeps the last estimate.

#include <Eigen/Core>

#include "predstop/detail/validate.hpp"
#include "predstop/detail/latency.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct KalmanObserverParams {
  Scalar process_noise{Scalar(1e3)};  //!< q, white-jerk spectral density [rad²/s⁵]
  Scalar measurement_noise{Scalar(7.6e-7)};  //!< r, angle variance [rad²] (0.05° rms)
  Scalar latency{0};                  //!< measurement age compensated by extrapolation [s]
  Scalar outlier_gate{0};             //!< |y|/√S above which a sample is skipped [σ]; 0 = off
  int max_consecutive_outliers{3};    //!< after this many skipped samples, re-lock on the data
  Scalar initial_speed_std{Scalar(100)};          //!< prior σ of ω at (re-)lock [rad/s]
  Scalar initial_acceleration_std{Scalar(1e4)};   //!< prior σ of α at (re-)lock [rad/s²]
};

template <class Scalar>
inline Status validate(const KalmanObserverParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.process_noise)) return Status::InvalidProcessNoise;
  if (!detail::finite_positive(p.measurement_noise)) return Status::InvalidMeasurementNoise;
  if (!detail::finite_non_negative(p.latency)) return Status::InvalidLatency;
  if (!detail::finite_non_negative(p.outlier_gate)) return Status::InvalidOutlierGate;
  if (p.max_consecutive_outliers < 1) return Status::InvalidMaxConsecutiveOutliers;
  if (!detail::finite_positive(p.initial_speed_std) ||
      !detail::finite_positive(p.initial_acceleration_std) ||
      !is_finite(p.initial_speed_std * p.initial_speed_std) ||
      !is_finite(p.initial_acceleration_std * p.initial_acceleration_std))
    return Status::InvalidInitialUncertainty;  // the prior variances must be finite too
  return Status::Ok;
}

template <class Scalar>
class KalmanObserver {
 public:
  using Vector3 = Eigen::Matrix<Scalar, 3, 1>;
  using Matrix3 = Eigen::Matrix<Scalar, 3, 3>;

  Status configure(const KalmanObserverParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Forget the state; the next update() initializes on its measurement with speed `speed`
  //! (0 when it is not finite or so large that the extrapolation over the latency overflows).
  void reset(Scalar speed = Scalar(0)) noexcept {
    initialized_ = false;
    const bool usable = is_finite(speed) && is_finite(speed * params_.latency);
    x_ = Vector3(Scalar(0), usable ? speed : Scalar(0), Scalar(0));
    S_ = prior_sqrt();
    P_ = S_ * S_.transpose();
    outliers_ = 0;
    stale_ = 0;
    faulted_ = false;
  }

  //! One measurement (unwrapped angle taken `latency` before `time`). Non-finite input, or an
  //! input so large that the estimate would not be finite, latches a fault and returns
  //! Status::Fault with the last finite estimate; a time that does not increase skips the sample
  //! (Status::NonIncreasingTime), and after max_consecutive_outliers such samples in a row the
  //! filter re-initializes on the next one (a forward time glitch or a clock reset: the estimate
  //! never freezes). noexcept, allocation-free.
  Status update(Time<Scalar> time, Scalar measured_angle) noexcept {
    if (!configured_ || faulted_ || !is_finite(time) || !is_finite(measured_angle)) {
      faulted_ = true;
      return Status::Fault;
    }
    if (!initialized_) return start(time, measured_angle, x_(1));
    const Scalar dt = elapsed<Scalar>(time, time_);
    if (!(dt > Scalar(0))) {
      if (stale_ < params_.max_consecutive_outliers) {
        ++stale_;
        return Status::NonIncreasingTime;
      }
      return start(time, measured_angle, Scalar(0));  // the time base moved: acquire afresh
    }
    stale_ = 0;
    Vector3 x = x_;
    Matrix3 sq = S_;
    predict(dt, x, sq);

    const Scalar innovation = measured_angle - x(0);
    const Vector3 phi = sq.row(0).transpose();  // Sᵀ·Hᵀ, H = [1 0 0]
    const Scalar s = phi.squaredNorm() + params_.measurement_noise;  // S = H·P·Hᵀ + r
    const Scalar gate = params_.outlier_gate;
    if (gate > Scalar(0) && innovation * innovation > gate * gate * s) {
      if (outliers_ < params_.max_consecutive_outliers) {
        ++outliers_;
        return commit(time, x, sq, Status::OutlierRejected);
      }
      outliers_ = 0;  // re-lock: the jump persisted, it is real
      x(0) = measured_angle;
      return commit(time, x, prior_sqrt(), Status::Ok);
    }
    outliers_ = 0;
    // Potter's square-root update: K = S·φ/s, S ← S − γ·K·φᵀ with γ = 1/(1 + √(r/s)), which
    // gives S·Sᵀ = P − K·H·P exactly, without subtracting covariances.
    const Vector3 k = sq * phi / s;
    const Scalar gamma = Scalar(1) / (Scalar(1) + std::sqrt(params_.measurement_noise / s));
    x += k * innovation;
    sq -= (gamma * k) * phi.transpose();
    return commit(time, x, sq, Status::Ok);
  }

  //! Estimate extrapolated over the latency to the sample instant (θ + ωL + ½αL², ω + αL).
  Estimate<Scalar> estimate() const noexcept { return extrapolate(time_, x_); }

  bool faulted() const noexcept { return faulted_; }
  bool initialized() const noexcept { return initialized_; }
  int consecutive_outliers() const noexcept { return outliers_; }
  //! Covariance of (θ, ω, α) at the last measurement instant (S·Sᵀ).
  const Matrix3& covariance() const noexcept { return P_; }
  const KalmanObserverParams<Scalar>& params() const noexcept { return params_; }

 private:
  //! Square root of the covariance at (re-)lock: √r on θ, the configured priors on ω and α.
  Matrix3 prior_sqrt() const noexcept {
    return Vector3(std::sqrt(params_.measurement_noise), params_.initial_speed_std,
                   params_.initial_acceleration_std)
        .asDiagonal();
  }

  Estimate<Scalar> extrapolate(Time<Scalar> time, const Vector3& x) const noexcept {
    return detail::extrapolated_over_latency(time, x(0), x(1), x(2), params_.latency);
  }

  //! (Re-)initialize on a measurement: θ = measured, ω = speed, α = 0, the prior covariance.
  Status start(Time<Scalar> time, Scalar measured_angle, Scalar speed) noexcept {
    outliers_ = 0;
    stale_ = 0;
    const Status s = commit(time, Vector3(measured_angle, speed, Scalar(0)), prior_sqrt(),
                            Status::Ok);
    if (s == Status::Ok) initialized_ = true;
    return s;
  }

  //! Adopt a new state only when it, its covariance and its extrapolation are finite; otherwise
  //! latch the fault and keep the last finite estimate.
  Status commit(Time<Scalar> time, const Vector3& x, const Matrix3& sq, Status status) noexcept {
    const Matrix3 p = sq * sq.transpose();
    const Estimate<Scalar> e = extrapolate(time, x);
    if (!x.allFinite() || !p.allFinite() || !is_finite(e.angle) || !is_finite(e.speed)) {
      faulted_ = true;
      return Status::Fault;
    }
    x_ = x;
    S_ = sq;
    P_ = p;
    time_ = time;
    return status;
  }

  //! x ← F·x, P ← F·P·Fᵀ + Q with the white-jerk Q(dt) = q·L_Q·L_Qᵀ (L_Q in closed form), as
  //! S ← triangular factor of [ (F·S)ᵀ ; √q·L_Qᵀ ] (a Householder QR of a 6×3 matrix).
  static void predict_state(Scalar dt, Vector3& x) noexcept {
    x(0) += (x(1) + Scalar(0.5) * x(2) * dt) * dt;
    x(1) += x(2) * dt;
  }

  void predict(Scalar dt, Vector3& x, Matrix3& sq) const noexcept {
    predict_state(dt, x);
    Matrix3 f = Matrix3::Identity();
    f(0, 1) = dt;
    f(0, 2) = Scalar(0.5) * dt * dt;
    f(1, 2) = dt;
    const Scalar r = std::sqrt(dt);
    const Scalar s20 = std::sqrt(Scalar(20));
    const Scalar s48 = std::sqrt(Scalar(48));
    Matrix3 lq = Matrix3::Zero();  // Cholesky factor of Q/q: L_Q·L_Qᵀ = Q(dt)/q
    lq(0, 0) = dt * dt * r / s20;
    lq(1, 0) = dt * r * s20 / Scalar(8);
    lq(1, 1) = dt * r / s48;
    lq(2, 0) = r * s20 / Scalar(6);
    lq(2, 1) = r * s48 / Scalar(12);
    lq(2, 2) = r / Scalar(3);
    Eigen::Matrix<Scalar, 6, 3> a;
    a.template topRows<3>() = (f * sq).transpose();
    a.template bottomRows<3>() = std::sqrt(params_.process_noise) * lq.transpose();
    triangularize(a);
    sq = a.template topRows<3>().transpose().template triangularView<Eigen::Lower>();
  }

  //! In-place Householder QR: A ← R (upper triangular in the top 3 rows, AᵀA unchanged).
  static void triangularize(Eigen::Matrix<Scalar, 6, 3>& a) noexcept {
    for (int j = 0; j < 3; ++j) {
      Scalar norm2 = Scalar(0);
      for (int i = j; i < 6; ++i) norm2 += a(i, j) * a(i, j);
      if (!(norm2 > Scalar(0))) continue;
      const Scalar norm = std::sqrt(norm2);
      const Scalar alpha = a(j, j) > Scalar(0) ? -norm : norm;
      Eigen::Matrix<Scalar, 6, 1> v = Eigen::Matrix<Scalar, 6, 1>::Zero();
      for (int i = j; i < 6; ++i) v(i) = a(i, j);
      v(j) -= alpha;
      const Scalar v2 = v.squaredNorm();
      if (!(v2 > Scalar(0))) continue;
      for (int c = j; c < 3; ++c) {
        Scalar dot = Scalar(0);
        for (int i = j; i < 6; ++i) dot += v(i) * a(i, c);
        const Scalar scale = Scalar(2) * dot / v2;
        for (int i = j; i < 6; ++i) a(i, c) -= scale * v(i);
      }
      a(j, j) = alpha;
      for (int i = j + 1; i < 6; ++i) a(i, j) = Scalar(0);
    }
  }

  KalmanObserverParams<Scalar> params_{};
  Vector3 x_{Vector3::Zero()};
  Matrix3 S_{Matrix3::Identity()};  // square root of the covariance, P = S·Sᵀ
  Matrix3 P_{Matrix3::Identity()};
  Time<Scalar> time_{};
  int outliers_{0};
  int stale_{0};  // samples in a row whose time did not increase
  bool initialized_{false};
  bool faulted_{false};
  bool configured_{false};
};

}  // namespace predstop
