// Exact response of the motor's linear part to voltage steps; see voltage_response.hpp.
#include "predstop/sim/voltage_response.hpp"

#include <algorithm>
#include <cmath>
#include <cstddef>

namespace predstop::sim {
namespace {
// Eigenvalues closer than this share of the largest are treated as repeated (the projectors'
// 1/(λ_j − λ_m) would amplify rounding).
constexpr double kSeparation = 1e-6;

// φ₁(λ, s) = ∫₀ˢ e^{λu} du.
double phi1(double lambda, double s) noexcept {
  return lambda == 0.0 ? s : std::expm1(lambda * s) / lambda;
}
}  // namespace

void VoltageResponse::configure(const PlantParams& p) noexcept {
  const double k = p.torque_constant_nm_per_a / p.inertia_kgm2;
  const double e = p.back_emf_v_s_per_rad / p.inductance_h;
  const double r = p.resistance_ohm / p.inductance_h;
  a_ = Matrix{{{0.0, 1.0, 0.0}, {0.0, 0.0, k}, {0.0, -e, -r}}};
  b_ = 1.0 / p.inductance_h;
  // The (ω, i) block's characteristic polynomial λ² + rλ + k·e.
  const double disc = r * r - 4.0 * k * e;
  available_ = std::isfinite(disc) && disc > 0.0;
  if (available_) {
    const double root = std::sqrt(disc);
    // The small root without cancellation: λ₁ = −2ke/(r + √disc).
    lambda_ = {0.0, -2.0 * k * e / (r + root), -(r + root) / 2.0};
    const double scale = std::max({std::abs(lambda_[1]), std::abs(lambda_[2])});
    for (std::size_t j = 0; j < 3 && available_; ++j)
      for (std::size_t m = j + 1; m < 3; ++m)
        if (!(std::abs(lambda_[j] - lambda_[m]) > kSeparation * scale)) available_ = false;
  }
  if (available_) {
    for (std::size_t j = 0; j < 3; ++j) {
      Matrix pj{};
      for (std::size_t i = 0; i < 3; ++i) pj[i][i] = 1.0;
      for (std::size_t m = 0; m < 3; ++m) {
        if (m == j) continue;
        // pj ← pj · (A − λ_m I)/(λ_j − λ_m)
        Matrix next{};
        const double d = lambda_[j] - lambda_[m];
        for (std::size_t i = 0; i < 3; ++i)
          for (std::size_t c = 0; c < 3; ++c) {
            double sum = 0.0;
            for (std::size_t n = 0; n < 3; ++n) sum += pj[i][n] * (a_[n][c] - (n == c ? lambda_[m] : 0.0));
            next[i][c] = sum / d;
          }
        pj = next;
      }
      p_[j] = pj;
    }
  }
  reset(0.0, 0.0);
}

void VoltageResponse::reset(double t0, double voltage_v) noexcept {
  t_start_ = t0;
  g_start_ = {0.0, 0.0, 0.0};
  base_voltage_ = voltage_v;
  input_ = 0.0;
}

void VoltageResponse::rebase(double t, double voltage_v) noexcept {
  std::array<double, 3> g{}, rate{};
  at(t, g, rate);
  g_start_ = g;
  t_start_ = t;
  input_ = voltage_v - base_voltage_;
}

void VoltageResponse::at(double t, std::array<double, 3>& g,
                         std::array<double, 3>& rate) const noexcept {
  const double s = t - t_start_;
  g = {0.0, 0.0, 0.0};
  for (std::size_t j = 0; j < 3; ++j) {
    const double decay = std::exp(lambda_[j] * s);
    const double integral = phi1(lambda_[j], s) * b_ * input_;
    // P_j (e^{λ_j s} g(t_k) + φ₁(λ_j, s) b u): b has only the current's entry.
    for (std::size_t i = 0; i < 3; ++i) {
      double sum = integral * p_[j][i][2];
      for (std::size_t c = 0; c < 3; ++c) sum += decay * p_[j][i][c] * g_start_[c];
      g[i] += sum;
    }
  }
  // ġ = A g + b u
  for (std::size_t i = 0; i < 3; ++i) rate[i] = a_[i][0] * g[0] + a_[i][1] * g[1] + a_[i][2] * g[2];
  rate[2] += b_ * input_;
}

}  // namespace predstop::sim
