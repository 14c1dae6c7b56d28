#pragma once
//! \file significance_gate.hpp
//! How much of a learned change to carry into a model: none while it stays within its own
//! uncertainty, all once it stands well out of it. Shared by the braking learner (its trend and
//! its model, adaptation.hpp) and the drive identification (identification.hpp): on a plant that
//! equals the commissioned model, an estimator's noise then stays out of the stop.

#include <Eigen/Core>
#include <cmath>

#include "predstop/detail/small_spd.hpp"
#include "predstop/types.hpp"

namespace predstop::detail {

//! Share of a change that stands z σ out of its uncertainty: 0 at z <= gate, 1 from z >= 2·gate,
//! linear between [1].
template <class Scalar>
inline Scalar gated_share(Scalar z, Scalar gate) noexcept {
  if (!(z > gate)) return Scalar(0);
  return z >= Scalar(2) * gate ? Scalar(1) : z / gate - Scalar(1);
}

//! gated_share of a change vector by its Mahalanobis distance √(Δᵀ C⁻¹ Δ) under covariance C.
//! A covariance that cannot be factored (or a non-finite distance) carries all of the change:
//! the gate never hides a change it cannot measure.
template <class Scalar, int N>
inline Scalar gated_share(const Eigen::Matrix<Scalar, N, 1>& change,
                          const Eigen::Matrix<Scalar, N, N>& covariance, Scalar gate) noexcept {
  Eigen::Matrix<Scalar, N, N> l;  // by hand (small_spd.hpp): no Eigen decomposition, no heap
  if (!cholesky<Scalar, N>(covariance, l)) return Scalar(1);
  Eigen::Matrix<Scalar, N, 1> w = change;
  solve_lower<Scalar, N>(l, w);  // z² = |L⁻¹Δ|²
  const Scalar z2 = w.squaredNorm();
  if (!is_finite(z2) || z2 < Scalar(0)) return Scalar(1);
  return gated_share(std::sqrt(z2), gate);
}

//! The model to carry: (1 − s)·prior + s·estimate, s = gated_share(estimate − prior, covariance,
//! gate), each component kept on its segment. A convex blend (not prior + s·change): positive ends
//! stay positive and s = 1 gives the estimate exactly, even where the change cancels in rounding
//! (a tiny estimate beside its prior).
template <class Scalar, int N>
inline Eigen::Matrix<Scalar, N, 1> gated_estimate(const Eigen::Matrix<Scalar, N, 1>& prior,
                                                  const Eigen::Matrix<Scalar, N, 1>& estimate,
                                                  const Eigen::Matrix<Scalar, N, N>& covariance,
                                                  Scalar gate) noexcept {
  const Scalar s = gated_share<Scalar, N>(estimate - prior, covariance, gate);
  if (s == Scalar(1)) return estimate;
  if (s == Scalar(0)) return prior;
  Eigen::Matrix<Scalar, N, 1> m = (Scalar(1) - s) * prior + s * estimate;
  for (int i = 0; i < N; ++i) {  // rounding cannot step off the segment
    const Scalar lo = prior(i) < estimate(i) ? prior(i) : estimate(i);
    const Scalar hi = prior(i) < estimate(i) ? estimate(i) : prior(i);
    m(i) = m(i) < lo ? lo : (m(i) > hi ? hi : m(i));
  }
  return m;
}

}  // namespace predstop::detail
