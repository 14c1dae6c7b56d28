#pragma once
//! \file small_spd.hpp
//! Small fixed-size symmetric positive definite algebra by hand: the Cholesky factor L Lᵀ = A,
//! triangular solves, A⁻¹ b and A⁻¹. Eigen's decompositions (LLT, LDLT, the LU behind
//! inverse()) run their blocked kernels on dynamic-size blocks, and those link malloc/free into a
//! bare-metal image even where they never allocate; these loops touch only the fixed-size
//! matrices they are given (N ≤ 6 here: O(N³/6) multiply-adds, no pivoting, no heap).

#include <Eigen/Core>
#include <cmath>

#include "predstop/types.hpp"

namespace predstop::detail {

template <class Scalar, int N>
using SquareMatrix = Eigen::Matrix<Scalar, N, N>;
template <class Scalar, int N>
using ColumnVector = Eigen::Matrix<Scalar, N, 1>;

//! Lower Cholesky factor L of a symmetric A (its lower triangle is read); false (and L
//! unusable) when a pivot is not finite and positive, i.e. A is not numerically positive
//! definite.
template <class Scalar, int N>
inline bool cholesky(const SquareMatrix<Scalar, N>& a, SquareMatrix<Scalar, N>& l) noexcept {
  l.setZero();
  for (int j = 0; j < N; ++j) {
    Scalar d = a(j, j);
    for (int k = 0; k < j; ++k) d -= l(j, k) * l(j, k);
    if (!(d > Scalar(0)) || !is_finite(d)) return false;
    const Scalar s = std::sqrt(d);
    l(j, j) = s;
    for (int i = j + 1; i < N; ++i) {
      Scalar v = a(i, j);
      for (int k = 0; k < j; ++k) v -= l(i, k) * l(j, k);
      l(i, j) = v / s;
    }
  }
  return true;
}

//! b ← L⁻¹ b for a lower-triangular L with a nonzero diagonal.
template <class Scalar, int N>
inline void solve_lower(const SquareMatrix<Scalar, N>& l, ColumnVector<Scalar, N>& b) noexcept {
  for (int i = 0; i < N; ++i) {
    Scalar v = b(i);
    for (int k = 0; k < i; ++k) v -= l(i, k) * b(k);
    b(i) = v / l(i, i);
  }
}

//! b ← L⁻ᵀ b for a lower-triangular L with a nonzero diagonal.
template <class Scalar, int N>
inline void solve_lower_transposed(const SquareMatrix<Scalar, N>& l,
                                   ColumnVector<Scalar, N>& b) noexcept {
  for (int i = N - 1; i >= 0; --i) {
    Scalar v = b(i);
    for (int k = i + 1; k < N; ++k) v -= l(k, i) * b(k);
    b(i) = v / l(i, i);
  }
}

//! b ← A⁻¹ b for a symmetric positive definite A; false (b unusable) when A is not. `l`
//! receives the Cholesky factor (storage the caller may keep off the stack).
template <class Scalar, int N>
inline bool spd_solve(const SquareMatrix<Scalar, N>& a, ColumnVector<Scalar, N>& b,
                      SquareMatrix<Scalar, N>& l) noexcept {
  if (!cholesky<Scalar, N>(a, l)) return false;
  solve_lower<Scalar, N>(l, b);
  solve_lower_transposed<Scalar, N>(l, b);
  return true;
}
template <class Scalar, int N>
inline bool spd_solve(const SquareMatrix<Scalar, N>& a, ColumnVector<Scalar, N>& b) noexcept {
  SquareMatrix<Scalar, N> l;
  return spd_solve<Scalar, N>(a, b, l);
}

//! inv ← A⁻¹ (symmetric) for a symmetric positive definite A (not aliased with inv); false
//! (inv unusable) when A is not. Solved on A's diagonal scaling D^{-1/2} A D^{-1/2} (unit
//! diagonal), so a matrix whose parameters differ in scale by many decades (a in rad/s² beside τ
//! in s) factors as well as its correlations allow. `l` is scratch for the factor.
template <class Scalar, int N>
inline bool spd_inverse(const SquareMatrix<Scalar, N>& a, SquareMatrix<Scalar, N>& inv,
                        SquareMatrix<Scalar, N>& l) noexcept {
  ColumnVector<Scalar, N> scale;
  for (int i = 0; i < N; ++i) {
    if (!(a(i, i) > Scalar(0)) || !is_finite(a(i, i))) return false;
    scale(i) = Scalar(1) / std::sqrt(a(i, i));
  }
  for (int i = 0; i < N; ++i)
    for (int j = 0; j < N; ++j) inv(i, j) = a(i, j) * scale(i) * scale(j);
  if (!cholesky<Scalar, N>(inv, l)) return false;
  for (int j = 0; j < N; ++j) {
    ColumnVector<Scalar, N> e = ColumnVector<Scalar, N>::Zero();
    e(j) = Scalar(1);
    solve_lower<Scalar, N>(l, e);
    solve_lower_transposed<Scalar, N>(l, e);
    for (int i = 0; i < N; ++i) inv(i, j) = e(i) * scale(i) * scale(j);
  }
  for (int i = 0; i < N; ++i)  // exactly symmetric
    for (int j = i + 1; j < N; ++j) inv(i, j) = inv(j, i) = Scalar(0.5) * (inv(i, j) + inv(j, i));
  return true;
}

}  // namespace predstop::detail
