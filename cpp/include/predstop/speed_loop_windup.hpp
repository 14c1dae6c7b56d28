#pragma once
//! \file speed_loop_windup.hpp
//! How far a PI speed loop carries the shaft beyond its reference while its integral unwinds:
//! the creep approach's drop (creep_approach.hpp) starts that much earlier.
//!
//! With the reference's inertia feed-forward exact, the drive of drive_model.hpp,
//! V = K_e·r + K_p·e + I (+ R·J·ṙ/K_t), e = r − ω, and i = (V − K_e·ω)/R (L/R ≪ the loop),
//! leaves for e and the integral's excess ΔI = I − I_c over the value I_c that carries the
//! friction and load on its own (eq. 1):
//!   ė = −a·e − b·ΔI,   Δİ = K_i·e,   a = K_t(K_e + K_p)/(J R),   b = K_t/(J R).
//! So K_i·∫₀ᵀ e dt = ΔI(T) − ΔI(0): the shaft travels (ΔI(0) − ΔI(T))/K_i beyond its
//! reference by T. A start ramp followed without feed-forward leaves I wound up by about
//! R·J·a_ramp/K_t, and the shaft trails the drop that follows by as much the other way. Over
//! N samples z = (e, ΔI) ↦ Φᴺ z, Φ = e^{M·T_s} (M the matrix above; a Taylor series at
//! configure, ‖M·T_s‖ ≪ 1 at the loop's rates), Φᴺ by repeated squaring: no libm, allocation-
//! free, O(log N) 2×2 products per call.

#include <array>
#include <cstddef>

#include "predstop/drive_model.hpp"

namespace predstop {

template <class Scalar>
class SpeedLoopWindup {
 public:
  //! The loop of `p` (gains, motor, Ts). Not real-time. A loop without an integral (K_i = 0)
  //! holds no windup: travel() is 0.
  void configure(const DriveModelParams<Scalar>& p) noexcept {
    ki_ = p.speed_ki;
    power_samples_ = -1;
    const Scalar jr = p.inertia * p.resistance;
    const Scalar a = p.torque_constant * (p.back_emf + p.speed_kp) / jr;
    const Scalar b = p.torque_constant / jr;
    const Matrix m{{{-a * p.sample_period, -b * p.sample_period},
                    {p.speed_ki * p.sample_period, Scalar(0)}}};
    // e^{M·Ts} = Σ (M·Ts)^k/k!: 12 terms leave < 1e-16 at ‖M·Ts‖ ≤ 0.1 (paper: 0.02).
    Matrix term = identity();
    phi_ = identity();
    for (int k = 1; k <= 12; ++k) {
      term = product(term, m);
      for (auto& row : term)
        for (auto& x : row) x /= Scalar(k);
      for (std::size_t i = 0; i < 2; ++i)
        for (std::size_t j = 0; j < 2; ++j) phi_[i][j] += term[i][j];
    }
  }

  //! ∫(ω − r) dt over the next `samples` samples [rad] (signed), from the speed error
  //! e = r − ω [rad/s] and the integral's excess ΔI = I − I_c [V] now.
  Scalar travel(Scalar error, Scalar excess_integral, int samples) const noexcept {
    if (!(ki_ > Scalar(0)) || samples <= 0) return Scalar(0);
    if (samples != power_samples_) {  // Φᴺ by squaring; the same N (a cruise) reuses it
      Matrix power = identity();
      Matrix base = phi_;
      for (unsigned n = static_cast<unsigned>(samples); n != 0U; n >>= 1U) {
        if ((n & 1U) != 0U) power = product(power, base);
        base = product(base, base);
      }
      power_ = power;
      power_samples_ = samples;
    }
    const Scalar later = power_[1][0] * error + power_[1][1] * excess_integral;  // ΔI(N·Ts)
    return (excess_integral - later) / ki_;
  }

 private:
  using Matrix = std::array<std::array<Scalar, 2>, 2>;
  static Matrix identity() noexcept { return Matrix{{{Scalar(1), Scalar(0)}, {Scalar(0), Scalar(1)}}}; }
  static Matrix product(const Matrix& x, const Matrix& y) noexcept {
    Matrix out{};
    for (std::size_t i = 0; i < 2; ++i)
      for (std::size_t j = 0; j < 2; ++j) out[i][j] = x[i][0] * y[0][j] + x[i][1] * y[1][j];
    return out;
  }

  Scalar ki_{0};
  Matrix phi_{identity()};
  // Φᴺ of the last travel() and its N (−1: none): a cache, so travel() stays a const query
  mutable Matrix power_{identity()};
  mutable int power_samples_{-1};
};

}  // namespace predstop
