#pragma once
//! \file detail/drive_response.hpp
//! The drive model's closed loop (drive_model.hpp) as a response table: any output of the
//! state k samples ahead in a few multiply-adds, instead of k model samples.
//!
//! While the bridge does not saturate and ω keeps its sign, one sample of the drive's loop is
//! linear (DriveModel::closed_loop): y⁺ = A y + b r' + c a_ext with y = (θ, ω, i, I). The
//! reference the drive's updates use is its start ramp, r'_j = r₀ + σ·Δ·min(j + 1, p) (Δ the
//! ramp step a·T_s, σ toward the cruise speed, p = |ω_cruise − r₀|/Δ samples to reach it), so by
//! superposition (n₀ = ⌊p⌋, f = p − n₀, [k > n₀] the ramp's end)
//!   y_k = A^k y₀ + S_k b r₀ + S_k c a_ext + σΔ·(R_k − [k > n₀]·(R_{k−n₀} − f·S_{k−n₀} b)),
//!   S_k = Σ_{m<k} A^m,  R_k = Σ_{m<k} A^m b (k − m)   (the responses to a step and a ramp),
//! tabulated at configure for k = 0 … samples (fixed capacity, no heap). The table holds the
//! outputs a caller chooses (rows of `outputs`·y); θ does not feed back, so A^k's θ column is
//! e_θ and θ₀ enters with the output's own θ weight.
//!
//! Whether the regime holds over the table's samples is bounded from the present state, with
//! the equilibrium y* of r₀ and a_ext (ω* = r₀, i* = (B r₀ − J a_ext)/K_t, I* = R i*, V* = R i*
//! + K_e r₀: the zero-order hold keeps it) and δ = y₀ − y*:
//!   |V_k| <= |V*| + Σ_j C^V_j |δ_j| + min(Δ·G^V, |ω_cruise − r₀|·U^V)
//! and the same for I_{k+1}, with C_j = max_k |ℓ A^k e_j| (ℓ the output V − (K_e + k_p) r' =
//! I − k_p ω, resp. I), G = Σ_n |ℓ's response to a unit reference step n samples ago| and U its
//! largest value: the reference moves by at most Δ per sample toward the cruise speed. When
//! both bounds are inside ±V_s, drive_update() neither saturates nor clamps its integrator on
//! any of those samples, and the table is exact (to rounding). The speed's sign is the caller's
//! to check at the samples it uses.

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "predstop/drive_model.hpp"
#include "predstop/types.hpp"

namespace predstop::detail {

//! The present state as the response table takes it.
template <class Scalar>
struct DriveResponseInput {
  Scalar angle{0};      //!< θ₀ [rad]
  Scalar speed{0};      //!< ω₀ [rad/s]
  Scalar current{0};    //!< i₀ [A]
  Scalar integral{0};   //!< I₀ [V]
  Scalar reference{0};  //!< r₀, before the next update [rad/s]
  Scalar external{0};   //!< a_ext = d − (T_c·sgn ω + T_L)/J [rad/s²]
  Scalar ramp{0};       //!< σΔ: the reference's step per update toward the cruise [rad/s]
  Scalar ramp_fraction{0};  //!< f = p − n₀
  int ramp_samples{0};      //!< n₀ = ⌊p⌋ (capped beyond the table)
  Scalar gap{0};            //!< |ω_cruise − r₀| [rad/s]
};

template <class Scalar, int Rows, int Capacity>
class DriveResponse {
 public:
  using Outputs = Eigen::Matrix<Scalar, Rows, 4>;

  //! Tabulate `outputs`·y_k for k = 0 … samples and bound the regime over `bound_samples`
  //! (>= samples) updates. false (table unusable) when samples > Capacity. Not real-time.
  bool configure(const DriveModel<Scalar>& model, const Outputs& outputs, int samples,
                 int bound_samples) noexcept {
    ready_ = false;
    if (samples < 0 || samples > Capacity || bound_samples < samples) return false;
    samples_ = samples;
    const DriveModelParams<Scalar>& p = model.params();
    Eigen::Matrix<Scalar, 4, 4> a;
    Eigen::Matrix<Scalar, 4, 1> b, c;
    model.closed_loop(a, b, c);
    for (int r = 0; r < Rows; ++r) theta_weight_[r] = outputs(r, 0);
    // The bound's outputs: ℓ_V = (0, −k_p, 0, 1) (V less its direct reference term), ℓ_I = e_I.
    Eigen::Matrix<Scalar, 2, 4> bound_rows = Eigen::Matrix<Scalar, 2, 4>::Zero();
    bound_rows(0, 1) = -p.speed_kp;
    bound_rows(0, 3) = Scalar(1);
    bound_rows(1, 3) = Scalar(1);
    const Scalar direct[2] = {p.back_emf + p.speed_kp, Scalar(0)};  // ℓ's r' feed-through
    for (int q = 0; q < 2; ++q) {
      for (int j = 0; j < 3; ++j) bound_[q][j] = Scalar(0);
      step_sum_[q] = step_max_[q] = Scalar(0);
    }
    Eigen::Matrix<Scalar, 4, 4> power = Eigen::Matrix<Scalar, 4, 4>::Identity();  // A^k
    Eigen::Matrix<Scalar, 4, 1> step = Eigen::Matrix<Scalar, 4, 1>::Zero();       // S_k b
    Eigen::Matrix<Scalar, 4, 1> load = Eigen::Matrix<Scalar, 4, 1>::Zero();       // S_k c
    Eigen::Matrix<Scalar, 4, 1> ramp = Eigen::Matrix<Scalar, 4, 1>::Zero();       // R_k
    // One more sample than the updates bounded: I_{k+1} of the last one.
    for (int k = 0; k <= bound_samples + 1; ++k) {
      if (k <= samples) {
        for (int r = 0; r < Rows; ++r) {
          Scalar* e = coefficients_[k][r];
          const auto row = outputs.row(r);
          e[0] = row.dot(power.col(1));
          e[1] = row.dot(power.col(2));
          e[2] = row.dot(power.col(3));
          e[3] = row.dot(step);
          e[4] = row.dot(load);
          e[5] = row.dot(ramp);
        }
      }
      // The bounds: ℓ at update k (V) and after it (I, so from k = 1). The step response of ℓ
      // at update k to a unit reference step applied at update 0 is ℓ·S_k b + direct.
      for (int q = 0; q < 2; ++q) {
        const bool in_range = q == 0 ? k <= bound_samples : k >= 1;
        if (!in_range) continue;
        const auto row = bound_rows.row(q);
        for (int j = 0; j < 3; ++j)
          bound_[q][j] = std::fmax(bound_[q][j], std::abs(row.dot(power.col(j + 1))));
        const Scalar response = std::abs(row.dot(step) + (q == 0 ? direct[0] : direct[1]));
        step_sum_[q] += response;
        step_max_[q] = std::fmax(step_max_[q], response);
      }
      ramp = a * ramp + b * static_cast<Scalar>(k + 1);
      step = a * step + b;
      load = a * load + c;
      power = a * power;
    }
    const Scalar limit = std::numeric_limits<Scalar>::max();
    ready_ = power.allFinite() && step.allFinite() && load.allFinite() && ramp.allFinite() &&
             step_sum_[0] < limit && step_sum_[1] < limit;
    params_ = p;
    return ready_;
  }

  bool ready() const noexcept { return ready_; }
  int samples() const noexcept { return samples_; }

  //! The cruise speed and ramp rate the inputs head for (DriveModel::set_heading()); the tables
  //! do not depend on them. A ramp with a feed-forward is not in the tables: the caller uses them
  //! only once such a reference has reached its heading (input().gap = 0).
  void set_heading(Scalar cruise, Scalar acceleration) noexcept {
    params_.cruise_speed = cruise;
    params_.start_acceleration = acceleration;
  }

  //! The table's input from a state before the drive's update, moving in `dir` (±1).
  DriveResponseInput<Scalar> input(const DriveState<Scalar>& s, Scalar dir) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    DriveResponseInput<Scalar> in;
    in.angle = s.angle;
    in.speed = s.speed;
    in.current = s.current;
    in.integral = s.integral;
    in.reference = s.reference;
    in.external = s.disturbance - (p.coulomb_torque * dir + p.load_torque) / p.inertia;
    const Scalar step = p.start_acceleration * p.sample_period;
    const Scalar gap = p.cruise_speed - s.reference;
    in.gap = std::abs(gap);
    in.ramp = gap > Scalar(0) ? step : (gap < Scalar(0) ? -step : Scalar(0));
    const Scalar ramp_updates = in.gap / step;  // p
    if (in.gap == Scalar(0)) {
      in.ramp_samples = 0;  // at the cruise speed (in.ramp = 0)
    } else if (ramp_updates < static_cast<Scalar>(Capacity + 1)) {
      in.ramp_samples = static_cast<int>(ramp_updates);  // ⌊p⌋: p > 0 (no libm floor call)
      in.ramp_fraction = ramp_updates - static_cast<Scalar>(in.ramp_samples);
    } else {
      in.ramp_samples = Capacity + 1;  // the ramp outlasts the table (or p is not finite)
    }
    return in;
  }

  //! `in` for a drive that holds its reference (DriveModel::drive_update(s, true)) with the
  //! constant feed-forward voltage u: V = K_e r + k_p (r − ω) + (I + u) and (I + u)⁺ = (I + u) +
  //! k_i T_s (r − ω), the table's loop with I + u for I and no ramp. The caller passes u to
  //! linear() and subtracts it from the integral's value(); the reference stays in.reference.
  static DriveResponseInput<Scalar> held(DriveResponseInput<Scalar> in, Scalar u) noexcept {
    in.integral += u;
    in.ramp = Scalar(0);
    in.ramp_fraction = Scalar(0);
    in.ramp_samples = 0;
    in.gap = Scalar(0);
    return in;
  }

  //! The regime's bound (file comment) from `in`: true when the bridge cannot saturate over the
  //! bounded samples, so that value() is the drive model's own prediction. `integral_shift`: a
  //! constant voltage u the caller folded into in.integral (held(), I + u obeys I's update), so
  //! that the integrator's own clamp needs |I + u| + |u| inside ±V_s [V].
  bool linear(const DriveResponseInput<Scalar>& in, Scalar integral_shift = Scalar(0)) const noexcept {
    const DriveModelParams<Scalar>& p = params_;
    const Scalar current = (p.viscous_coefficient * in.reference - p.inertia * in.external) /
                           p.torque_constant;  // i*
    const Scalar integral = p.resistance * current;  // I*
    const Scalar deviation[3] = {std::abs(in.speed - in.reference),
                                 std::abs(in.current - current),
                                 std::abs(in.integral - integral)};
    const Scalar at_rest[2] = {std::abs(integral + p.back_emf * in.reference),
                               std::abs(integral)};  // |V*|, |I*|
    for (int q = 0; q < 2; ++q) {
      // the smaller, without libm's fminf (a call and two fpclassify); a NaN gap: not linear
      const Scalar by_step = std::abs(in.ramp) * step_sum_[q], by_gap = in.gap * step_max_[q];
      const Scalar ramp = by_step < by_gap ? by_step : by_gap;
      const Scalar shift = q == 1 ? std::abs(integral_shift) : Scalar(0);
      const Scalar bound = at_rest[q] + bound_[q][0] * deviation[0] + bound_[q][1] * deviation[1] +
                           bound_[q][2] * deviation[2] + ramp + shift;
      if (!(bound <= p.supply_voltage)) return false;  // also NaN
    }
    return true;
  }

  //! Output `row` of y_k, k in [0, samples()].
  Scalar value(int k, int row, const DriveResponseInput<Scalar>& in) const noexcept {
    const Scalar* e = coefficients_[k][row];
    Scalar y = theta_weight_[row] * in.angle + e[0] * in.speed + e[1] * in.current +
               e[2] * in.integral + e[3] * in.reference + e[4] * in.external + e[5] * in.ramp;
    if (k > in.ramp_samples) {  // the ramp has ended: less the ramp from n₀ on
      const Scalar* d = coefficients_[k - in.ramp_samples][row];
      y -= in.ramp * (d[5] - in.ramp_fraction * d[3]);
    }
    return y;
  }

  //! The reference after k updates from `in` [rad/s] (the drive's ramp, drive_update()).
  Scalar reference_after(int k, const DriveResponseInput<Scalar>& in) const noexcept {
    if (k > in.ramp_samples) return params_.cruise_speed;
    return in.reference + static_cast<Scalar>(k) * in.ramp;
  }

 private:
  Scalar coefficients_[Capacity + 1][Rows][6]{};  // per k and output: ω, i, I, r₀, a_ext, ramp
  Scalar theta_weight_[Rows]{};
  Scalar bound_[2][3]{};   // C^V, C^I over (δω, δi, δI)
  Scalar step_sum_[2]{};   // G^V, G^I [V per rad/s]
  Scalar step_max_[2]{};   // U^V, U^I [V per rad/s]
  DriveModelParams<Scalar> params_{};
  int samples_{0};
  bool ready_{false};
};

}  // namespace predstop::detail
