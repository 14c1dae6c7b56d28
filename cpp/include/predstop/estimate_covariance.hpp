#pragma once
//! \file estimate_covariance.hpp
//! Covariance of the estimate (θ̂, ω̂) an observer hands to the stop, as the stop's confidence band
//! (landing_band.hpp) propagates it to the rest angle. The estimate is the observer's state
//! carried over the measurement latency L (detail/latency.hpp): θ + ωL + ½αL², ω + αL, so its
//! covariance is E·P·Eᵀ with E = [[1, L, L²/2], [0, 1, L]] on (θ, ω, α) — or on (θ, ω) alone.
//! - Kalman observer: P is its own (θ, ω, α) covariance.
//! - Fixed-gain observers (tracking, current-input): P is the steady state of the error
//!   e⁺ = (I − K·H)·F·e⁺ − K·v driven by white angle noise v of variance r (H = [1 0 …]), i.e.
//!   P = A·P·Aᵀ + r·K·Kᵀ, A = (I − K·H)·F, summed by doubling (Smith's method). It covers the
//!   angle noise only: not the inputs' errors (the current observer's current noise and offset),
//!   not a model error of the observer, not colored or systematic angle errors beyond r.
//! Allocation-free (fixed-size Eigen), float-safe; not meant for every sample of a small MCU
//! (a fixed-gain observer's covariance is 24 doublings of an N×N product), but once per stop.

#include <Eigen/Core>

#include "predstop/current_observer.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/observer.hpp"

namespace predstop {

//! Covariance of the estimate (θ̂, ω̂) at the sample instant.
template <class Scalar>
struct EstimateCovariance {
  Scalar angle{0};        //!< var θ̂ [rad²]
  Scalar speed{0};        //!< var ω̂ [rad²/s²]
  Scalar angle_speed{0};  //!< cov(θ̂, ω̂) [rad²/s]
};

//! E·P·Eᵀ: the covariance of a state (θ, ω[, α]) with covariance P carried over the latency L [s].
template <class Scalar, int N>
inline EstimateCovariance<Scalar> extrapolated_covariance(const Eigen::Matrix<Scalar, N, N>& P,
                                                          Scalar latency) noexcept {
  static_assert(N == 2 || N == 3, "a state (θ, ω) or (θ, ω, α)");
  Eigen::Matrix<Scalar, 2, N> e = Eigen::Matrix<Scalar, 2, N>::Zero();
  e(0, 0) = e(1, 1) = Scalar(1);
  e(0, 1) = latency;
  if constexpr (N == 3) {
    e(0, 2) = Scalar(0.5) * latency * latency;
    e(1, 2) = latency;
  }
  const Eigen::Matrix<Scalar, 2, 2> out = e * P * e.transpose();
  return EstimateCovariance<Scalar>{out(0, 0), out(1, 1), Scalar(0.5) * (out(0, 1) + out(1, 0))};
}

//! Σ_k A^k·Q·(A^k)ᵀ, the stationary covariance of x ← A·x + (white noise of covariance Q), over
//! 2^24 steps by doubling (a pole at 1 − 1e-6 per step is still summed over 16 of its time
//! constants).
template <class Scalar, int N>
inline Eigen::Matrix<Scalar, N, N> stationary_covariance(Eigen::Matrix<Scalar, N, N> a,
                                                         Eigen::Matrix<Scalar, N, N> q) noexcept {
  for (int i = 0; i < 24; ++i) {
    q += a * q * a.transpose();
    a = a * a;
  }
  return q;
}

//! Steady-state error covariance (after the correction) of a fixed-gain observer x ← F·x + G·w,
//! then x += K·(θ_m − x₀), driven by white angle noise of variance r [rad²] and, optionally, a
//! white input w of variance q (e.g. an acceleration input's noise; G its column):
//! P = A·P·Aᵀ + r·K·Kᵀ + q·B·Bᵀ with A = (I − K·[1 0 …])·F and B = (I − K·[1 0 …])·G
//! (stationary_covariance).
template <class Scalar, int N>
inline Eigen::Matrix<Scalar, N, N> fixed_gain_error_covariance(
    const Eigen::Matrix<Scalar, N, N>& F, const Eigen::Matrix<Scalar, N, 1>& K, Scalar r,
    const Eigen::Matrix<Scalar, N, 1>& G = Eigen::Matrix<Scalar, N, 1>::Zero(),
    Scalar q = Scalar(0)) noexcept {
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  Matrix kh = Matrix::Zero();
  kh.col(0) = K;
  const Matrix corrected = Matrix::Identity() - kh;
  const Eigen::Matrix<Scalar, N, 1> b = corrected * G;
  return stationary_covariance<Scalar, N>(corrected * F,
                                          r * K * K.transpose() + q * b * b.transpose());
}

//! The Kalman observer's own covariance carried over its latency.
template <class Scalar>
inline EstimateCovariance<Scalar> estimate_covariance(const KalmanObserver<Scalar>& o) noexcept {
  return extrapolated_covariance<Scalar, 3>(o.covariance(), o.params().latency);
}

//! The tracking observer (type-II loop, observer.hpp): (θ, ω) with kp·Ts = 2·bw·Ts and
//! ki·Ts = bw²·Ts, driven by white angle noise of variance r [rad²]; its acceleration
//! feed-forward (a low-pass of Δω̂) is left out, so this is the loop without it.
template <class Scalar>
inline EstimateCovariance<Scalar> estimate_covariance(const TrackingObserver<Scalar>& o,
                                                      Scalar r) noexcept {
  const Scalar ts = o.params().sample_period;
  const Scalar bw = o.params().bandwidth;
  Eigen::Matrix<Scalar, 2, 2> f;
  f << Scalar(1), ts, Scalar(0), Scalar(1);
  const Eigen::Matrix<Scalar, 2, 1> k(Scalar(2) * bw * ts, bw * bw * ts);
  return extrapolated_covariance<Scalar, 2>(fixed_gain_error_covariance<Scalar, 2>(f, k, r),
                                            o.params().latency);
}

//! The current-input observer's steady-state error covariance of (θ, ω, d) at the sample
//! instant (current_observer.hpp; d is held over the latency, so its variance is (2, 2) here), with the gains it uses now (its pole narrows while the shaft
//! keeps moving), driven by white angle noise of variance r [rad²] and white noise of variance q
//! on its input acceleration, K_t·i/J (the measured current's noise, (K_t·σ_i/J)²) [rad²/s⁴]; the
//! current's offset and a model error are not in it.
template <class Scalar>
inline Eigen::Matrix<Scalar, 3, 3> current_observer_error_covariance(
    const CurrentObserver<Scalar>& o, Scalar r, Scalar q = Scalar(0)) noexcept {
  const Scalar ts = o.params().sample_period;
  Eigen::Matrix<Scalar, 3, 3> f;
  f << Scalar(1), ts, Scalar(0.5) * ts * ts, Scalar(0), Scalar(1), ts, Scalar(0), Scalar(0),
      Scalar(1);
  const CurrentObserverGains<Scalar> g = o.correction_gains();
  const Eigen::Matrix<Scalar, 3, 1> k(g.angle, g.speed, g.disturbance);
  const Eigen::Matrix<Scalar, 3, 1> input(Scalar(0.5) * ts * ts, ts, Scalar(0));
  return fixed_gain_error_covariance<Scalar, 3>(f, k, r, input, q);
}

//! The current-input observer's (θ̂, ω̂) carried over its latency (the covariance above).
template <class Scalar>
inline EstimateCovariance<Scalar> estimate_covariance(const CurrentObserver<Scalar>& o, Scalar r,
                                                      Scalar q = Scalar(0)) noexcept {
  return extrapolated_covariance<Scalar, 3>(current_observer_error_covariance(o, r, q),
                                            o.params().latency);
}

}  // namespace predstop
