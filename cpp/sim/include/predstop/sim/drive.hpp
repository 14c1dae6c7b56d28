#pragma once
//! \file drive.hpp
//! The drive at the control rate: turns a controller Command into the motor voltage held over the
//! next sample (zero-order hold).
//!   Drive           → speed loop on the cruise speed, reached by an acceleration-limited ramp
//!   SpeedReference  → speed loop on Command::speed_reference, plus the torque feed-forward
//!                     Command::torque_reference as the voltage R·T_ff/K_t (the ramp stop sends
//!                     T_ff = J·dω_ref/dt, inertia feed-forward; PID and most callbacks send 0)
//!   TorqueReference → V = R·T/K_t + K_e ω̂ (steady-state motor equation), saturated
//!   Brake, Hold     → the power stage has not seen the stop yet (dead time): the drive keeps
//!                     executing the last non-stop command (in ramp mode the last ramp reference,
//!                     |ω_ref| <= √(2a_r/band)·hold_band at the Hold); the engine disables it at
//!                     the actuation instant (fire time + dead time).
//! Speed loop: PI with back-EMF and torque feed-forward,
//! V = K_e ω_ref + R·T_ff/K_t + kp e + ∫ki e dt, e = ω_ref − ω̂ (T_ff = 0 but in SpeedReference
//! mode), saturated to ±V_supply, anti-windup by conditional integration (no integration while
//! the output is saturated and the error pushes further into saturation). The drive feeds back
//! the observer's speed estimate ω̂ and uses the motor's nameplate R, K_t, K_e.

#include <string>

#include "predstop/sim/paper.hpp"
#include "predstop/sim/plant.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

struct DriveParams {
  double cruise_speed_rad_s{paper::cruise_speed_rad_s};  //!< signed cruise speed of Drive [rad/s]
  double start_acceleration_rad_s2{paper::start_acceleration_rad_s2};  //!< ramp limit [rad/s²]
  double speed_kp_v_s_per_rad{paper::speed_kp_v_s_per_rad};  //!< PI proportional gain [V·s/rad]
  double speed_ki_v_per_rad{paper::speed_ki_v_per_rad};      //!< PI integral gain [V/rad]
  double supply_voltage_v{paper::supply_voltage_v};          //!< saturation ±V_supply [V]
  double dead_time_s{paper::dead_time_s};  //!< τ_d: stop command → bridge off + brake on [s]
  //! The brake-based stop controllers (predictive, reactive) are armed once the estimated speed
  //! towards the target exceeds this; until then the drive just starts the move [rad/s].
  double stop_arm_speed_rad_s{paper::stop_arm_speed_rad_s};
};

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …".
void validate(const DriveParams& params, const std::string& prefix = "drive");

//! The voltage to hold over the next sample and the speed reference behind it.
struct DriveOutput {
  double voltage_v{0.0};              //!< [V]
  double speed_reference_rad_s{0.0};  //!< [rad/s]; NaN in torque mode
};

class SpeedDrive {
 public:
  //! Validates params (prefix "drive"); motor constants from `motor`, sample period Ts [s].
  SpeedDrive(const DriveParams& params, const PlantParams& motor, double sample_period_s);

  //! At rest: ramp at 0, integrator empty, last command Drive.
  void reset() noexcept;
  //! One sample with the controller's command and the estimated speed ω̂ [rad/s].
  DriveOutput update(const Command<double>& command, double speed_estimate) noexcept;

  const DriveParams& params() const noexcept { return params_; }
  //! The ramped speed reference of the last update (what the drive-aware stop is told) [rad/s].
  double reference() const noexcept { return ramp_; }
  //! The PI integrator of the speed loop [V].
  double integral() const noexcept { return integral_; }

 private:
  double speed_loop(double reference, double speed_estimate, double feed_forward_v) noexcept;
  double saturate(double v) const noexcept;

  DriveParams params_;
  double resistance_ohm_;
  double torque_constant_;
  double back_emf_;
  double ts_;
  double ramp_{0.0};      // ramped speed reference [rad/s]
  double integral_{0.0};  // PI integral term [V]
  Command<double> last_{};
};

}  // namespace predstop::sim
