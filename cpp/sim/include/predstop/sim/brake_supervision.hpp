#pragma once
//! \file brake_supervision.hpp
//! The drive's supervision of a brake stop in the engine: deceleration monitoring as for a safe
//! stop 1 (IEC 61800-5-2 SS1) and, on a fault, motor braking.
//!
//! Safety channel: predstop::BrakeMonitor (brake_monitor.hpp) fits the stop to the measured
//! angles (from history_s before the actuation on, dated by the sensor's latency); a tracking
//! observer of its own on the same measurement (bandwidth bandwidth_rad_s, acceleration
//! low-pass 4/bw), independent of the observer that feeds the controller, gives it the direction
//! and the rest of the shaft, and keeps the samples its outlier gate rejects out of the fit. The
//! monitor is armed at the actuation (fire time + the drive's dead time: the drive knows when it
//! disabled the bridge and commanded the brake), so its own dead time is 0; its expectation is
//! the controller's belief of the brake: lag τ_b, a_e = (T_b + T_c + d·T_L)/J and
//! a_c = (T_c + d·T_L)/J along the direction of motion d, and the healthy brake's spread from
//! stop to stop (σ of its deceleration and of its lag), per move (set_expectation(): the move's
//! belief, learned where adaptation is on).
//!
//! The monitor acts before it declares: its suspicion (brake_monitor.hpp) comes within
//! τ_d + τ_b + window_s of the fire time and starts the safe reaction; its BrakeFault, latched
//! once the fit is sure, is what the run reports. Motor braking: while the monitor suspects the
//! brake, and after a BrakeFault, with motor_braking_nm > 0, the bridge is re-enabled in torque
//! mode against the motion (V = R·T/K_t + K_e·ω̂, saturated at the supply: the motor's limit)
//! from that sample on, until the safety estimate reads rest: while suspected, T makes up what
//! the measured deceleration lacks of a healthy brake's, after a BrakeFault T = motor_braking_nm;
//! never more than motor_braking_nm, nor than stops the shaft by the next sample on top of the
//! brake (motor_torque_nm())
//! (|ω̂| <= rest speed) or has reversed; then the bridge is off again for good. A suspicion the
//! fit clears (a healthy brake after all) ends the motor braking, and the brake stops alone. The
//! motor's own travel is taken off the angle the monitor fits, so that the motor's share never
//! makes a weak brake look healthy: from the measured current (K_t·i/J of the belief, the
//! current between samples its exponential rise over τ_e = L/R) since the first motor-braking
//! sample, since the torque the drive commands is
//! not the one the motor makes (the current's rise over L/R, the voltage's limit, ω̂'s error in
//! the back-EMF term): the commanded torque, held over each sample, over-counted it by enough at
//! 250 Hz to confirm a healthy brake as faulty (3 of 60 `paper` stops with 0.05 N·m). A
//! sample the decoder flags reaches the channel as NaN: the monitor latches NonFiniteMeasurement
//! (not a BrakeFault) and any motor braking ends, since the drive no longer knows the speed.

#include <string>

#include "predstop/brake_monitor.hpp"
#include "predstop/observer.hpp"
#include "predstop/sim/paper.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

struct BrakeSupervisionParams {
  bool monitor{paper::brake_monitor_on};            //!< deceleration monitoring on or off
  double fraction{paper::brake_monitor_fraction};   //!< required share of a_e, in (0, 1] [1]
  //! T_w: how long the brake acts at full torque before the first judgement [s]
  double window_s{paper::brake_monitor_window_s};
  //! bw of the safety channel's speed estimate [rad/s]; limited to 0.5/Ts (observer stability)
  double bandwidth_rad_s{paper::brake_monitor_bandwidth_rad_s};
  //! How far before the fire time the monitor's fit of the angle reaches back [s]
  double history_s{paper::brake_monitor_history_s};
  //! |innovation| above which the safety observer skips a sample [rad]; 0 = off
  double outlier_gate_rad{paper::brake_monitor_outlier_gate_rad};
  //! |ω̂| at or below which the stop is complete [rad/s]
  double rest_speed_rad_s{paper::controller_rest_speed_rad_s};
  //! motor braking torque on a BrakeFault [N·m]; 0 = no motor braking
  double motor_braking_nm{paper::motor_braking_torque_nm};
};

//! What the drive believes of the brake stop it supervises (SI units).
struct BrakeExpectation {
  double deceleration_rad_s2{0.0};  //!< a_e = (T_b + T_c + d·T_L)/J [rad/s²]
  double coast_deceleration_rad_s2{0.0};  //!< a_c = (T_c + d·T_L)/J, the bridge off [rad/s²]
  double brake_lag_s{0.0};          //!< τ_b [s]
  double sample_period_s{paper::sample_period_s};  //!< Ts [s]
  double latency_s{0.0};            //!< age of the angle measurement [s]
  double angle_noise_rad{0.0};      //!< σ of one angle sample; 0 = judge without it [rad]
  //! σ of a healthy brake's deceleration from stop to stop (torque scatter, asymmetry) [rad/s²]
  double deceleration_std_rad_s2{0.0};
  double brake_lag_std_s{0.0};      //!< σ of the brake lag from stop to stop [s]
  double inertia_kgm2{paper::inertia_kgm2};  //!< J of the belief: the motor braking's travel [kg·m²]
  //! K_t of the belief: the motor braking's torque from the measured current [N·m/A]
  double torque_constant_nm_per_a{paper::torque_constant_nm_per_a};
  //! τ_e = L/R of the belief: the current's rise within a sample of motor braking [s]
  double current_time_constant_s{paper::inductance_h / paper::resistance_ohm};
};


//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …" (only when monitor).
void validate(const BrakeSupervisionParams& params, const BrakeExpectation& expectation,
              const std::string& prefix = "brake_monitor");

class BrakeSupervision {
 public:
  //! Validates (ConfigError) and configures the safety observer and the monitor.
  void configure(const BrakeSupervisionParams& params, const BrakeExpectation& expectation);
  //! The next move's expectation (its belief and direction); kept as it was when it does not
  //! validate (Status of the monitor's parameters). Call before reset(). Not real-time.
  Status set_expectation(const BrakeExpectation& expectation) noexcept;
  //! Back to Idle: the observer unlocked, the monitor not armed, no motor braking.
  void reset() noexcept;
  //! The drive disabled the bridge and commanded the brake at `actuation_time` [s] (fire time
  //! + the drive's dead time). Ignored when the monitor is off.
  void arm(double actuation_time) noexcept;
  //! One sample: the measured angle at `time` (NaN for a flagged sample) and the measured motor
  //! current [A] (the motor braking's torque). noexcept.
  const BrakeCheck<double>& update(double time, double angle, double current) noexcept;

  bool enabled() const noexcept { return params_.monitor; }
  const BrakeCheck<double>& check() const noexcept { return monitor_.last(); }
  //! The monitor reported BrakeFault (latched).
  bool brake_fault() const noexcept { return monitor_.last().status == Status::BrakeFault; }
  //! The monitor suspects the brake (no fault; the drive's safe reaction).
  bool suspected() const noexcept { return monitor_.last().suspected; }
  //! The drive is to apply motor_torque_nm() over the next sample.
  bool motor_braking() const noexcept { return motor_braking_; }
  //! Motor braking torque against the motion [N·m] (0 when not braking).
  double motor_torque_nm() const noexcept;
  //! The safety channel's speed estimate ω̂ [rad/s].
  double speed() const noexcept { return observer_.estimate().speed; }
  const BrakeMonitorParams<double>& monitor_params() const noexcept { return monitor_.params(); }

 private:
  BrakeSupervisionParams params_{};
  TrackingObserver<double> observer_{};
  BrakeMonitor<double> monitor_{};
  double latency_s_{0.0};  // age of the angle measurement [s]
  double inertia_kgm2_{paper::inertia_kgm2};  // J of the belief [kg·m²]
  double torque_constant_{paper::torque_constant_nm_per_a};  // K_t of the belief [N·m/A]
  double expected_deceleration_{0.0};  // a_e of a healthy brake [rad/s²]
  double current_time_constant_{0.0};  // τ_e = L/R of the belief [s]
  double sample_period_{paper::sample_period_s};  // T_s [s]
  // The motor braking's travel along θ since its first sample: K_t·i/J of the measured current,
  // trapezoidal between samples (counting: from the first motor-braking sample to the reset).
  struct {
    double angle{0}, speed{0}, current{0}, time{0};
    bool counting{false};
  } travel_;
  bool motor_braking_{false};
  bool motor_braking_done_{false};
};

}  // namespace predstop::sim
