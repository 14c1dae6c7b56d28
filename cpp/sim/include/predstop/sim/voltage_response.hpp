#pragma once
//! \file voltage_response.hpp
//! The exact response of the motor's linear part to the drive's voltage steps, so that CVODE
//! does not have to resolve them.
//!
//! While the bridge drives, the plant (plant.hpp) is linear in (θ, ω, i) but for the friction,
//! brake and load torques N:
//!   ẋ = A x + b V + N(y),   x = (θ, ω, i),
//!   A = [0 1 0; 0 0 K_t/J; 0 −K_e/L −R/L],   b = (0, 0, 1/L)          (eq. 1–2, the motor's L di/dt)
//! Every sample the speed loop holds a new V: a step ΔV that starts an electrical transient of
//! L/R = 0.25 ms in i and its kink in ω. Resolving that transient to CVODE's tolerance after a
//! restart at each sample costs ≈ 18 steps per sample. Write the state as x = x̃ + g(t), with
//! g the exact zero-order-hold response of the linear part to V(t) − V₀ from g(t₀) = 0:
//!   ġ = A g + b (V(t) − V₀)
//! so that x̃̇ = A x̃ + b V₀ + N(x̃ + g(t), …) no longer sees the steps (only through N, which
//! is smooth in ω while the shaft turns). Over a stretch of constant V = V_k from t_k,
//!   g(t_k + s) = e^{As} g(t_k) + ∫₀ˢ e^{Au} du · b (V_k − V₀),
//! evaluated exactly through A's spectral projectors, e^{As} = Σ_j e^{λ_j s} P_j with
//! P_j = Π_{m≠j} (A − λ_m I)/(λ_j − λ_m) and ∫₀ˢ e^{Au} du = Σ_j φ₁(λ_j, s) P_j,
//! φ₁(λ, s) = (e^{λs} − 1)/λ (s for λ = 0). A's eigenvalues are 0 and those of the (ω, i)
//! block, real and distinct when (R/L)² > 4 K_t K_e/(J L) (paper: −0.4 and −4000 s⁻¹). Where
//! they are not (a complex or nearly repeated pair), available() is false and the integrator
//! restarts at each voltage step instead.
#include <array>

#include "predstop/sim/plant.hpp"

namespace predstop::sim {

class VoltageResponse {
 public:
  //! The linear part of `params`; available() false when its eigenvalues are not real and
  //! well separated.
  void configure(const PlantParams& params) noexcept;
  bool available() const noexcept { return available_; }

  //! g = 0 from t0, the drive holding V₀ = `voltage_v` [V] there.
  void reset(double t0, double voltage_v) noexcept;
  //! From t on the drive holds `voltage_v` [V] (g continues from its value at t).
  void rebase(double t, double voltage_v) noexcept;

  //! g(t) and ġ(t) for the components (θ, ω, i) [rad, rad/s, A] and their rates.
  void at(double t, std::array<double, 3>& g, std::array<double, 3>& rate) const noexcept;

 private:
  using Matrix = std::array<std::array<double, 3>, 3>;
  bool available_{false};
  Matrix a_{};                      // A
  double b_{0.0};                   // 1/L, the input's entry in the current row
  std::array<double, 3> lambda_{};  // eigenvalues of A
  std::array<Matrix, 3> p_{};       // spectral projectors P_j
  double t_start_{0.0};             // t_k
  std::array<double, 3> g_start_{}; // g(t_k)
  double base_voltage_{0.0};        // V₀ [V]
  double input_{0.0};               // V_k − V₀ [V]
};

}  // namespace predstop::sim
