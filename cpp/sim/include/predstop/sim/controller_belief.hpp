#pragma once
//! \file controller_belief.hpp
//! What the controller believes about the plant: the mechanics (J, friction, load), the brake
//! (T_b, τ_d, τ_b, the spring-back at rest) and the motor's nameplate (R, L, K_t, K_e). It may
//! differ from the true plant (PlantParams); every component that models the plant takes its
//! model from here: the predictive stop (eq. 12–16), the current-input observer (eq. 1), the
//! drive-aware stop's motor model and the ramp's feed-forward. The engine derives them once,
//! in prepared() (experiment_config.hpp), with apply_belief() below; the same fields of those
//! components in ExperimentConfig are overwritten there.

#include <string>

#include "predstop/current_observer.hpp"
#include "predstop/drive_model.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/ramp_stop.hpp"
#include "predstop/sim/paper.hpp"

namespace predstop::sim {

//! The controller's model of the plant, in SI units; `paper`'s belief is the true plant.
struct ControllerBelief {
  double inertia_kgm2{paper::inertia_kgm2};                  //!< J [kg·m²]
  double brake_torque_nm{paper::brake_torque_nm};            //!< T_b at full torque [N·m]
  double dead_time_s{paper::dead_time_s};                    //!< τ_d, command → brake [s]
  double brake_lag_s{paper::brake_lag_s};                    //!< τ_b, first-order torque rise [s]
  double coulomb_torque_nm{paper::coulomb_torque_nm};        //!< T_c [N·m]
  double viscous_nm_s_per_rad{paper::viscous_nm_s_per_rad};  //!< B [N·m·s/rad]
  //! T_s, breakaway torque of the Stribeck curve (current observer; <= T_c: Coulomb only) [N·m]
  double static_torque_nm{paper::static_torque_nm};
  double stribeck_speed_rad_s{paper::stribeck_speed_rad_s};  //!< ω_s [rad/s]
  //! T_L, constant load; > 0 opposes motion along +θ [N·m]
  double load_torque_nm{paper::load_torque_nm};
  //! C, spring-back at rest per braking torque: the stop aims C·J·a past the target [rad/(N·m)]
  double rest_compliance_rad_per_nm{paper::predictive_rest_compliance_rad_per_nm};
  double resistance_ohm{paper::resistance_ohm};                      //!< R [Ω]
  double inductance_h{paper::inductance_h};                          //!< L [H]
  double torque_constant_nm_per_a{paper::torque_constant_nm_per_a};  //!< K_t [N·m/A]
  double back_emf_v_s_per_rad{paper::back_emf_v_s_per_rad};          //!< K_e [V·s/rad]
  //! The stop-to-stop scatter of the actuation believed (commissioned), for the predicted
  //! landing band (landing_band.hpp); 0 = a brake that repeats itself (`paper`). Not the plant's
  //! scatter (ActuationScatterParams): on `field` the two are set equal.
  double dead_time_std_s{0.0};   //!< σ of τ_d, <= dead_time_s [s]
  double brake_torque_std{0.0};  //!< σ of T_b relative to it, <= 1 [1]
  double brake_lag_std_s{0.0};   //!< σ of τ_b, <= brake_lag_s [s]
};

//! The predictive stop's model: J, T_b, T_c, B, T_L, τ_d, τ_b, C (eq. 12–16).
inline void apply_belief(const ControllerBelief& b, PredictiveStopParams<double>& p) noexcept {
  p.inertia = b.inertia_kgm2;
  p.brake_torque = b.brake_torque_nm;
  p.coulomb_torque = b.coulomb_torque_nm;
  p.viscous_coefficient = b.viscous_nm_s_per_rad;
  p.load_torque = b.load_torque_nm;
  p.dead_time = b.dead_time_s;
  p.brake_lag = b.brake_lag_s;
  p.rest_compliance = b.rest_compliance_rad_per_nm;
}

//! The current-input observer's model (eq. 1): J, K_t, the friction curve, T_L, L/R, R, K_e.
inline void apply_belief(const ControllerBelief& b, CurrentObserverParams<double>& o) noexcept {
  o.inertia = b.inertia_kgm2;
  o.torque_constant = b.torque_constant_nm_per_a;
  o.coulomb_torque = b.coulomb_torque_nm;
  o.viscous_coefficient = b.viscous_nm_s_per_rad;
  o.static_torque = b.static_torque_nm;
  o.stribeck_speed = b.stribeck_speed_rad_s;
  o.load_torque = b.load_torque_nm;
  o.electrical_time_constant = b.inductance_h / b.resistance_ohm;
  o.resistance = b.resistance_ohm;
  o.back_emf = b.back_emf_v_s_per_rad;
}

//! The drive-aware stop's motor model: R, L, K_t, K_e (its mechanics are the predictive stop's).
inline void apply_belief(const ControllerBelief& b, DriveModelParams<double>& d) noexcept {
  d.resistance = b.resistance_ohm;
  d.inductance = b.inductance_h;
  d.torque_constant = b.torque_constant_nm_per_a;
  d.back_emf = b.back_emf_v_s_per_rad;
}

//! The ramp's feed-forward inertia.
inline void apply_belief(const ControllerBelief& b, RampStopParams<double>& r) noexcept {
  r.inertia = b.inertia_kgm2;
}

//! Throws ConfigError naming the first bad field, e.g. "belief.inertia_kgm2: must be finite and
//! > 0 [kg*m^2]". Rules that join several fields (a load the brake cannot hold, a spring-back
//! too large for the brake) are the components' own, reported through belief_field().
void validate(const ControllerBelief& belief);

//! The belief field ("belief.<name>") from which a component's model field comes, given the
//! field a core status names ("inertia", "load_torque", "electrical_time_constant", …); empty
//! when the belief does not set it.
std::string belief_field(const std::string& component_field);

}  // namespace predstop::sim
