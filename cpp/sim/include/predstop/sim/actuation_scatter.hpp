#pragma once
//! \file actuation_scatter.hpp
//! A real brake does not repeat itself: per-stop scatter of the actuation (dead time τ_d, brake
//! lag τ_b, brake torque T_b), a direction asymmetry of the torque and a thermal model of the
//! lining. The engine draws one ActuationDraw per stop, at the instant the stop is latched (where
//! its actuation fire time + τ_d, eq. 16, is scheduled).
//!
//!   τ_d,k = max(0, τ_d + σ_d z_d,k)
//!   τ_b,k = max(τ_b/100, τ_b + σ_b z_b,k)
//!   T_b,k = T_b · max(0, 1 + s_T z_T,k) · (1 + d_k a/2) · max(0, 1 − κ ΔT_k)
//!
//! z are unit-variance normals truncated at ±3 (a bounded draw: no 5σ dead time), each source on
//! its own random stream keyed by the run's seed, so a source's draws do not depend on the other
//! sources' σ and the sensors' streams keep their bytes. d_k = ±1 is the stop's direction: a
//! brake stopping a motion along +θ gives (1 + a/2) T_b, along −θ (1 − a/2) T_b, so the two
//! directions differ by a·T_b and their mean is T_b.
//!
//! Lining temperature rise ΔT above ambient [K]: stop k's dissipated energy E_k = ∫T_b·|ω| dt
//! (the plant's brake work W_b between two stops) heats a heat capacity C, which cools towards
//! ambient with the time constant τ_th:
//!   ΔT_{k+1} = (ΔT_k + E_k/C) · exp(−(t_{k+1} − t_k)/τ_th)
//! with each stop's heat lumped at its command instant t_k (a stop lasts ≪ τ_th). The lining
//! starts each run at ambient (ΔT_0 = 0). C = 0 switches the heating off.
//!
//! With every σ, a and κ zero (the default) a draw returns the nominal values exactly, and the
//! engine applies nothing: the plant's bytes are those without scatter.

#include <cstdint>
#include <string>

#include "predstop/sim/integrator.hpp"
#include "predstop/sim/noise.hpp"

namespace predstop::sim {

struct ActuationScatterParams {
  double dead_time_std_s{0.0};    //!< σ_d of the per-stop dead time, <= τ_d [s]
  double brake_lag_std_s{0.0};    //!< σ_b of the per-stop brake lag, <= τ_b [s]
  double brake_torque_std{0.0};   //!< s_T, σ of the per-stop torque relative to T_b, <= 1 [1]
  double brake_asymmetry{0.0};    //!< a: T_b(1 ± a/2) stopping along ±θ, |a| <= 1 [1]
  double thermal_capacity_j_per_k{0.0};  //!< C of the lining; 0: no heating [J/K]
  double thermal_time_s{60.0};           //!< τ_th, cooling time constant [s]
  double torque_per_kelvin{0.0};         //!< κ, relative torque loss per kelvin, in [0, 1] [1/K]
};

//! True when any source scatters (a draw can differ from the nominal values).
bool scatters(const ActuationScatterParams& params) noexcept;

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …"; the σ of dead time and
//! lag may not exceed their means `dead_time_s` (drive.dead_time_s) and `brake_lag_s`
//! (plant.brake_lag_s).
void validate(const ActuationScatterParams& params, double dead_time_s, double brake_lag_s,
              const std::string& prefix = "actuation_scatter");

//! The actuation of one stop.
struct ActuationDraw {
  double dead_time_s{0.0};      //!< τ_d,k: fire time → bridge off + brake on [s]
  double brake_lag_s{0.0};      //!< τ_b,k [s]
  double brake_torque_nm{0.0};  //!< T_b,k commanded to the brake [N·m]
  double lining_temperature_rise_k{0.0};  //!< ΔT_k at the stop's command [K]
};

//! At the actuation instant: commands the stop's torque T_b,k to the plant's brake and, when it
//! differs from the plant's, sets its lag τ_b,k (until the engine sets the next move's plant,
//! whose release decays with the nominal lag). A draw without scatter changes nothing but the
//! brake command, to the nominal torque as before.
void apply(const ActuationDraw& draw, PlantIntegrator& plant);

class ActuationScatter {
 public:
  //! Validates (ConfigError, prefix "actuation_scatter"); the means τ_d [s] and τ_b [s].
  void configure(const ActuationScatterParams& params, double dead_time_s, double brake_lag_s);
  //! A new run: the streams from `seed`, the lining at ambient, no stop yet.
  void reset(std::uint64_t seed) noexcept;

  //! Stop k, commanded at t [s] (absolute, non-decreasing over a run) along `direction` (±1)
  //! with the brake's nominal torque `brake_torque_nm` (after any drift) [N·m]; `brake_work_j`
  //! is the plant's W_b = ∫T_brake ω dt since the run's start [J].
  ActuationDraw draw(double t, double direction, double brake_torque_nm,
                     double brake_work_j) noexcept;

  const ActuationScatterParams& params() const noexcept { return params_; }
  //! Stops drawn since reset().
  long stops() const noexcept { return stops_; }

 private:
  //! Unit-variance normal truncated at ±3 (ratio of ±3 to σ exact).
  static double bounded_normal(NormalSource& source) noexcept;

  ActuationScatterParams params_{};
  double dead_time_s_{0.0};
  double brake_lag_s_{0.0};
  NormalSource dead_time_source_{};
  NormalSource lag_source_{};
  NormalSource torque_source_{};
  long stops_{0};
  double last_time_s_{0.0};      // command instant of the last stop [s]
  double last_work_j_{0.0};      // W_b at that instant [J]
  double temperature_k_{0.0};    // ΔT at that instant, before its own heat [K]
};

}  // namespace predstop::sim
