#pragma once
//! \file selected_controller.hpp
//! The controller a configuration selects — the predictive stop (eq. 12–16) with the
//! constant-speed (eq. 15–16) or the drive-aware predictor, the reactive stop (Fig. 1), the ramp
//! stop (Fig. 2–3), the position PID or a callback — behind one step / phase / fault_reason,
//! dispatched on its kind without a virtual call (as SelectedObserver does for the observers):
//! the engine's (experiment.cpp) and the replay's (replay.cpp). select() is the one place where
//! the configuration's controller, predictor, mode and adaptation kinds are read; the rest of the
//! engine asks ControllerTraits.

#include <cstdint>
#include <functional>

#include "predstop/drive_aware_stop.hpp"
#include "predstop/landing_band.hpp"
#include "predstop/pid.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/ramp_stop.hpp"
#include "predstop/reactive_stop.hpp"
#include "predstop/sim/experiment_config.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

//! A controller written outside the core (e.g. in Python): one call per sample.
using ControllerCallback = std::function<Command<double>(const Estimate<double>&)>;

//! What the engine needs to know of the selected controller and its mode.
struct ControllerTraits {
  bool callback{false};     //!< a callback (Experiment::run(callback))
  bool stop_based{false};   //!< armed once ω̂ points towards the target (predictive, reactive, ramp)
  bool ramp{false};         //!< its first SpeedReference command is the ramp start
  bool drive_aware{false};  //!< predicts the drive's loop through τ_d (onset_speed, onset_kick)
  //! the predictive stop in mode "blend" (or "auto" on a drive that can trim): the motor may
  //! trim the landing (Experiment::choose_landing decides per move)
  bool blends{false};
  bool adapts{false};       //!< the predictive stop with an adaptation (braking or terminal)
  bool learns_braking{false};     //!< adaptation = Braking: the learner's belief is applied
  bool corrects_terminal{false};  //!< adaptation = Terminal: the aim offset is applied
  bool identifies_drive{false};   //!< adaptation = Braking with identify_drive (eq. 1)
};

//! Every controller's parameters for one move (validated by the caller).
struct ControllerSettings {
  PredictiveStopParams<double> predictive{};
  DriveAwareStopParams<double> drive_aware{};
  ReactiveStopParams<double> reactive{};
  RampStopParams<double> ramp{};
  PidParams<double> pid{};
};

class SelectedController {
 public:
  //! The one selection: the active controller and the traits of `config` (its kinds).
  void select(const ExperimentConfig& config) noexcept;
  const ControllerTraits& traits() const noexcept { return traits_; }
  //! The callback of a run (traits().callback); owned by the caller, valid while it runs.
  void set_callback(const ControllerCallback* callback) noexcept { callback_ = callback; }
  //! Configures every controller (only the active one is stepped).
  void configure(const ControllerSettings& settings) noexcept;
  //! One sample. `drive`: what the drive knows (the drive-aware stop's input). Exceptions
  //! thrown by a callback propagate.
  Command<double> step(const Estimate<double>& est, const DriveSignals<double>& drive);
  //! The phase after the sample's step; a callback's from its `command`, whether a stop was
  //! `latched` and the time `t` [s].
  StopPhase phase(const Command<double>& command, bool latched, double t) const noexcept;
  //! The predictive stop's creep approach this move (creep_approach.hpp): ω_c once its drop has
  //! begun, else 0 [rad/s]; and whether its brake command came from the settled creep.
  double creep_speed() const noexcept;
  bool creep_settled() const noexcept;
  //! The latched fault reason (Fault for the PID, Ok for a callback).
  Status fault_reason() const noexcept;
  //! The drive-aware stop's predicted speed at the stop's onset and its current's kick (NaN
  //! unless traits().drive_aware).
  double onset_speed() const noexcept { return drive_aware_.onset_speed(); }
  double onset_kick() const noexcept { return drive_aware_.onset_kick(); }
  //! The sensitivities of the landing the predictive stop predicted at its last step from `est`
  //! (landing_band.hpp) into `out`: the brake alone's landing (in mode "blend" too, whose trim
  //! then closes the loop after the actuation); false for a controller whose landing is not its
  //! prediction (reactive, PID, ramp, callback).
  bool landing_sensitivity(const Estimate<double>& est,
                           LandingSensitivity<double>& out) const noexcept;

 private:
  enum class Active : std::uint8_t { ConstantSpeed, DriveAware, Reactive, Ramp, Pid, Callback };
  Active active_{Active::DriveAware};
  ControllerTraits traits_{};
  const ControllerCallback* callback_{nullptr};
  PredictiveStop<double> predictive_{};
  DriveAwareStop<double> drive_aware_{};
  ReactiveStop<double> reactive_{};
  RampStop<double> ramp_{};
  Pid<double> pid_{};
};

}  // namespace predstop::sim
