#pragma once
//! \file plant.hpp
//! The simulated drive: shaft, brushed DC motor, LuGre friction, brake and load — parameters, state
//! layout, right-hand side ẏ = f(y, u) and its analytic Jacobian ∂f/∂y (for CVODE's Newton solver).
//!
//!   θ̇ = ω                                                        (eq. 2)
//!   J ω̇ = K_t i − T_L − T_f − T_brake                            (eq. 1; T_f contains Bω)
//!   L di/dt = V − R i − K_e ω        (drive disabled: V = K_e ω, so L di/dt = −R i)
//!   ż = ω − |ω| z / g(ω),  g(ω) = S(ω)/σ0,  S(ω) = T_c + (T_s − T_c) e^{−(ω/ω_s)²}      (LuGre)
//!   T_f = σ0 z + σ1 ż + B ω
//!   Ṫ_b = (k_b T_cmd − T_b)/τ_b                                  (brake lag; k_b = 1 healthy)
//!   u̇_b = (ω − |ω| u_b)/z_b,  T_brake = T_b u_b                  (brake contact, see below)
//!   Ẇ_f = T_f ω,  Ẇ_b = T_brake ω                                 (work done by friction/brake)
//!
//! The 1995 paper writes the LuGre law as ż = ω − σ0|ω|z/g with g in torque units; with g = S/σ0 in rad,
//! as here, both are the same equation.
//!
//! Brake contact: the brake is a dry-friction contact whose sliding torque is the lagged level T_b
//! (the normal force of the pads). It is modelled like a LuGre bristle with a fixed presliding
//! deflection z_b and no Stribeck effect, written in the normalized state u_b = z/z_b ∈ [−1, 1]:
//! sliding drives u_b → sgn(ω) within z_b/|ω| (≈ 40 µs at cruise), so T_brake = T_b sgn(ω) as in
//! eq. 12; at rest the contact is a spring of stiffness T_b/z_b that holds any load below T_b
//! with a bounded deflection — true holding, no creep (unlike a smooth T_b·tanh(ω/ω_ε), which
//! creeps at ω_ε·atanh(T_L/T_b) forever). Released (T_b = 0) it transmits nothing, and the
//! normalized form stays regular as T_b → 0. Damping at rest comes from σ1 and B.
//!
//! With static_torque_nm = 0 the LuGre term is switched off (ż = 0, T_f = Bω): used by the analytic
//! tests (pure inertia + viscous damping).

#include <array>
#include <cstddef>
#include <cstdint>
#include <string>

#include "predstop/sim/paper.hpp"

namespace predstop::sim {

//! How the load torque T_L depends on time and angle. T_L > 0 opposes motion along +θ.
enum class LoadKind : std::uint8_t {
  Constant = 0,  //!< T_L = torque_nm
  StepAtTime,    //!< torque_nm, then step_torque_nm from step_time_s on
  StepAtAngle,   //!< torque_nm, then step_torque_nm once θ crosses step_angle_rad (root-finding)
  Spring,        //!< T_L = torque_nm + spring_nm_per_rad·(θ − spring_rest_angle_rad)
};

struct LoadParams {
  LoadKind kind{LoadKind::Constant};                //!< dependence on time/angle
  double torque_nm{paper::load_torque_nm};          //!< T_L before a step / spring offset [N·m]
  double step_torque_nm{0.0};                       //!< T_L after the step [N·m]
  double step_time_s{0.0};                          //!< instant of a StepAtTime step [s]
  double step_angle_rad{0.0};                       //!< angle of a StepAtAngle step [rad]
  double spring_nm_per_rad{0.0};                    //!< k of a Spring load [N·m/rad]
  double spring_rest_angle_rad{0.0};                //!< θ0 of a Spring load [rad]
};

//! True plant parameters (SI units; the controllers have their own, possibly wrong, belief).
struct PlantParams {
  double inertia_kgm2{paper::inertia_kgm2};                  //!< J [kg·m²]
  double viscous_nm_s_per_rad{paper::viscous_nm_s_per_rad};  //!< B [N·m·s/rad]
  double resistance_ohm{paper::resistance_ohm};              //!< R [Ω]
  double inductance_h{paper::inductance_h};                  //!< L [H]
  double torque_constant_nm_per_a{paper::torque_constant_nm_per_a};  //!< K_t [N·m/A]
  double back_emf_v_s_per_rad{paper::back_emf_v_s_per_rad};  //!< K_e [V·s/rad]
  double coulomb_torque_nm{paper::coulomb_torque_nm};        //!< T_c [N·m]
  double static_torque_nm{paper::static_torque_nm};          //!< T_s >= T_c [N·m]; 0 = LuGre off
  double stribeck_speed_rad_s{paper::stribeck_speed_rad_s};  //!< ω_s [rad/s]
  double bristle_stiffness_nm_per_rad{paper::bristle_stiffness_nm_per_rad};  //!< σ0 [N·m/rad]
  double bristle_damping_nm_s_per_rad{paper::bristle_damping_nm_s_per_rad};  //!< σ1 [N·m·s/rad]
  double brake_torque_nm{paper::brake_torque_nm};            //!< full brake torque [N·m]
  double brake_lag_s{paper::brake_lag_s};                    //!< τ_b [s]
  double brake_presliding_rad{paper::brake_presliding_rad};  //!< z_b [rad]
  LoadParams load{};                                         //!< T_L
  //! k_b, share of the commanded level the true brake delivers [1]: 1 healthy, < 1 a worn or
  //! failing brake (fault injection for the brake monitor), 0 a brake that does not engage
  double brake_delivered_fraction{paper::brake_delivered_fraction};
};

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …".
void validate(const PlantParams& params, const std::string& prefix = "plant");

//! Positions in the state vector y.
enum StateIndex : std::size_t {
  kAngle = 0,     //!< θ [rad]
  kSpeed,         //!< ω [rad/s]
  kCurrent,       //!< i [A]
  kBristle,       //!< LuGre z [rad]
  kBrakeLevel,    //!< lagged brake level T_b [N·m]
  kBrakeBristle,  //!< normalized brake contact deflection u_b [1]
  kFrictionWork,  //!< W_f = ∫T_f ω dt [J]
  kBrakeWork,     //!< W_b = ∫T_brake ω dt [J]
  kStateSize
};
using StateVector = std::array<double, kStateSize>;

//! Named view of the state (for the API; the integrator works on StateVector).
struct PlantState {
  double angle_rad{0.0};         //!< θ [rad]
  double speed_rad_s{0.0};       //!< ω [rad/s]
  double current_a{0.0};         //!< i [A]
  double bristle_rad{0.0};       //!< z [rad]
  double brake_level_nm{0.0};    //!< T_b [N·m]
  double brake_bristle{0.0};     //!< u_b [1], in [−1, 1]
  double friction_work_j{0.0};   //!< W_f [J]
  double brake_work_j{0.0};      //!< W_b [J]
};
StateVector to_vector(const PlantState& s) noexcept;
PlantState to_state(const StateVector& y) noexcept;

//! Piecewise-constant inputs between two discontinuities.
struct PlantInputs {
  bool drive_enabled{true};      //!< false: bridge follows the back-EMF, i decays with L/R
  double voltage_v{0.0};         //!< terminal voltage while enabled [V]
  double brake_command_nm{0.0};  //!< commanded brake level T_cmd [N·m]
  bool load_stepped{false};      //!< the load's step has happened
};

//! The torques acting on the shaft and the bristle rates at one state [N·m], [rad/s], [1/s].
struct PlantTorques {
  double motor{0.0};               //!< K_t i
  double load{0.0};                //!< T_L
  double friction{0.0};            //!< T_f = σ0 z + σ1 ż + B ω
  double brake{0.0};               //!< T_b u_b
  double bristle_rate{0.0};        //!< ż
  double brake_bristle_rate{0.0};  //!< u̇_b
};

//! Stribeck curve S(ω) = T_c + (T_s − T_c) e^{−(ω/ω_s)²} [N·m]: LuGre's steady sliding friction
//! is S(ω) sgn(ω) + B ω.
double stribeck_torque(const PlantParams& p, double speed) noexcept;

//! T_L at angle θ for the given inputs [N·m].
double load_torque(const PlantParams& p, const PlantInputs& u, double angle) noexcept;

PlantTorques plant_torques(const PlantParams& p, const PlantInputs& u, const double* y) noexcept;

//! ẏ = f(y, u); y and ydot hold kStateSize values.
void plant_rhs(const PlantParams& p, const PlantInputs& u, const double* y, double* ydot) noexcept;

//! ∂f/∂y, column-major kStateSize × kStateSize (jac[j·n + i] = ∂f_i/∂y_j), every entry written.
void plant_jacobian(const PlantParams& p, const PlantInputs& u, const double* y,
                    double* jac) noexcept;

}  // namespace predstop::sim
