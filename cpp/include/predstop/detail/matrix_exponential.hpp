#pragma once
//! \file detail/matrix_exponential.hpp
//! e^{M} of a small fixed-size matrix by scaling and squaring with a Taylor series. Used at
//! configure time only (zero-order-hold discretization of linear models), never in step().

#include <cmath>

#include <Eigen/Core>

namespace predstop::detail {

//! e^{M} [1]: M is scaled by 2^−s so that its ∞-norm is <= 1/2, the series is summed until a
//! term no longer changes the result (at most 24 terms), then squared s times.
template <class Scalar, int N>
inline Eigen::Matrix<Scalar, N, N> matrix_exponential(const Eigen::Matrix<Scalar, N, N>& m) noexcept {
  using Matrix = Eigen::Matrix<Scalar, N, N>;
  const Scalar norm = m.cwiseAbs().rowwise().sum().maxCoeff();
  int squarings = 0;
  Scalar scale = Scalar(1);
  while (norm * scale > Scalar(0.5) && squarings < 60) {
    scale *= Scalar(0.5);
    ++squarings;
  }
  const Matrix a = m * scale;
  Matrix result = Matrix::Identity();
  Matrix term = Matrix::Identity();
  for (int k = 1; k <= 24; ++k) {
    term = term * a / static_cast<Scalar>(k);
    result += term;
    if (term.cwiseAbs().maxCoeff() <= Eigen::NumTraits<Scalar>::epsilon() * Scalar(1e-2)) break;
  }
  for (int i = 0; i < squarings; ++i) result = result * result;
  return result;
}

}  // namespace predstop::detail
