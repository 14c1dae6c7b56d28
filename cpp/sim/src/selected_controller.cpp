// The controller a configuration selects; see selected_controller.hpp.
#include "predstop/sim/selected_controller.hpp"

namespace predstop::sim {

void SelectedController::select(const ExperimentConfig& c) noexcept {
  const bool predictive = c.controller == ControllerKind::Predictive;
  switch (c.controller) {
    case ControllerKind::Predictive:
      active_ = c.predictor == PredictorKind::DriveModel ? Active::DriveAware : Active::ConstantSpeed;
      break;
    case ControllerKind::Reactive: active_ = Active::Reactive; break;
    case ControllerKind::Ramp: active_ = Active::Ramp; break;
    case ControllerKind::Pid: active_ = Active::Pid; break;
    case ControllerKind::Callback:
    default: active_ = Active::Callback; break;
  }
  ControllerTraits t;
  t.callback = active_ == Active::Callback;
  t.stop_based = predictive || active_ == Active::Reactive || active_ == Active::Ramp;
  t.ramp = active_ == Active::Ramp;
  t.drive_aware = active_ == Active::DriveAware;
  t.blends = predictive && c.blend.enabled;
  t.adapts = predictive && c.adaptation.kind != AdaptationKind::Off;
  t.learns_braking = predictive && c.adaptation.kind == AdaptationKind::Braking;
  t.corrects_terminal = predictive && c.adaptation.kind == AdaptationKind::Terminal;
  t.identifies_drive = t.learns_braking && c.adaptation.identify_drive;
  traits_ = t;
}

void SelectedController::configure(const ControllerSettings& s) noexcept {
  predictive_.configure(s.predictive);
  drive_aware_.configure(s.drive_aware);
  reactive_.configure(s.reactive);
  ramp_.configure(s.ramp);
  pid_.configure(s.pid);
}

Command<double> SelectedController::step(const Estimate<double>& est,
                                         const DriveSignals<double>& drive) {
  switch (active_) {
    case Active::ConstantSpeed: return predictive_.step(est);
    case Active::DriveAware: return drive_aware_.step(est, drive);
    case Active::Reactive: return reactive_.step(est);
    case Active::Ramp: return ramp_.step(est);
    case Active::Pid: return pid_.step(est);
    case Active::Callback:
    default: return (*callback_)(est);
  }
}

StopPhase SelectedController::phase(const Command<double>& command, bool latched,
                                    double t) const noexcept {
  switch (active_) {
    case Active::ConstantSpeed: return predictive_.phase();
    case Active::DriveAware: return drive_aware_.phase();
    case Active::Reactive: return reactive_.phase();
    case Active::Ramp: return ramp_.phase();
    case Active::Pid: return pid_.faulted() ? StopPhase::Fault : StopPhase::Driving;
    case Active::Callback:
    default:
      if (!latched) return StopPhase::Driving;
      if (command.kind == CommandKind::Hold) return StopPhase::Stopped;
      return t < command.fire_time ? StopPhase::StopScheduled : StopPhase::Braking;
  }
}

bool SelectedController::landing_sensitivity(const Estimate<double>& est,
                                             LandingSensitivity<double>& out) const noexcept {
  switch (active_) {
    case Active::ConstantSpeed: {
      const double acc = predictive_.params().use_acceleration ? est.acceleration : 0.0;
      out = predstop::landing_sensitivity(predictive_, est.speed, acc);
      return true;
    }
    case Active::DriveAware: out = predstop::landing_sensitivity(drive_aware_); return true;
    default: return false;
  }
}

double SelectedController::creep_speed() const noexcept {
  switch (active_) {
    case Active::ConstantSpeed:
      return predictive_.creep().started() ? predictive_.creep().speed() : 0.0;
    case Active::DriveAware:
      return drive_aware_.creep().started() ? drive_aware_.creep().speed() : 0.0;
    default: return 0.0;
  }
}

bool SelectedController::creep_settled() const noexcept {
  switch (active_) {
    case Active::ConstantSpeed: return predictive_.creep_settled();
    case Active::DriveAware: return drive_aware_.creep_settled();
    default: return false;
  }
}

Status SelectedController::fault_reason() const noexcept {
  switch (active_) {
    case Active::ConstantSpeed: return predictive_.fault_reason();
    case Active::DriveAware: return drive_aware_.fault_reason();
    case Active::Reactive: return reactive_.fault_reason();
    case Active::Ramp: return ramp_.fault_reason();
    case Active::Pid: return pid_.faulted() ? Status::Fault : Status::Ok;
    case Active::Callback:
    default: return Status::Ok;
  }
}

}  // namespace predstop::sim
