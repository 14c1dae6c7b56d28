#pragma once
//! \file stop_loop.hpp
//! The per-sample stop rules of the engine (experiment.cpp) and the replay (replay.cpp), in the
//! order arm → step → latch; the caller actuates the latched stop once due() (the plant: bridge
//! off, brake on; the replay: the drive's PI stops) and tells the loop so (set_actuated()).
//! - arm: a stop controller (traits().stop_based) decides from the sign of ω̂, which at rest is
//!   noise; it is armed once ω̂ points towards the target faster than the arming speed — or by a
//!   fault. Other controllers see every sample.
//! - step: after a fault the controller is given a non-finite estimate (angle, speed and
//!   acceleration NaN), so that its fault path commands the brake at once.
//! - latch: the first Brake or Hold command is the stop; it acts at its fire time (the sample's
//!   instant when the fire time is not ahead) + τ_d (eq. 16).

#include "predstop/drive_model.hpp"
#include "predstop/sim/drive.hpp"
#include "predstop/sim/selected_controller.hpp"
#include "predstop/sim/selected_observer.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

//! One sample of the loop.
struct StopStep {
  Estimate<double> seen{};     //!< the estimate the controller saw (NaN after a fault)
  Command<double> command{};   //!< its command (Drive before arming)
  bool stop{false};            //!< a Brake or Hold command
  bool latched_now{false};     //!< this sample latched the stop
  StopPhase phase{StopPhase::Driving};  //!< the controller's phase after the step
};

//! What the drive knows at a sample, before its update (the drive-aware stop's input): its last
//! speed reference and PI integral, the measured current, the observer's d̂.
DriveSignals<double> drive_signals(const SpeedDrive& drive, double measured_current,
                                   const SelectedObserver& observer) noexcept;

class StopLoop {
 public:
  //! A move's start: `direction` ±1 towards the target, arming speed [rad/s], τ_d [s].
  void begin(bool stop_based, double direction, double arm_speed_rad_s,
             double dead_time_s) noexcept;
  //! One sample at t [s]: arm, step `controller`, latch.
  StopStep step(SelectedController& controller, double t, const Estimate<double>& est, bool fault,
                const DriveSignals<double>& drive);
  //! The latched stop is to act by t and has not yet.
  bool due(double t) const noexcept { return latched_ && !actuated_ && actuation_time_ <= t; }
  void set_actuated() noexcept { actuated_ = true; }
  //! The latched stop's own dead time (a drawn one, actuation_scatter.hpp): it acts at fire time
  //! + `dead_time_s` instead of the nominal τ_d.
  void set_dead_time(double dead_time_s) noexcept { actuation_time_ = fire_time_ + dead_time_s; }
  bool armed() const noexcept { return armed_; }
  bool latched() const noexcept { return latched_; }
  bool actuated() const noexcept { return actuated_; }
  //! The latched stop's fire time and fire time + τ_d [s]; NaN before.
  double fire_time() const noexcept { return fire_time_; }
  double actuation_time() const noexcept { return actuation_time_; }

 private:
  double direction_{1.0};
  double arm_speed_{0.0};
  double dead_time_{0.0};
  bool armed_{false};
  bool latched_{false};
  bool actuated_{false};
  double fire_time_{0.0};
  double actuation_time_{0.0};
};

}  // namespace predstop::sim
