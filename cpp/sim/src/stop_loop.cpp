// The per-sample stop rules; see stop_loop.hpp.
#include "predstop/sim/stop_loop.hpp"

#include <cmath>
#include <limits>

namespace predstop::sim {

DriveSignals<double> drive_signals(const SpeedDrive& drive, double measured_current,
                                   const SelectedObserver& observer) noexcept {
  DriveSignals<double> s;
  s.speed_reference = drive.reference();
  s.integral = drive.integral();
  s.current = measured_current;
  // The current observer's d̂ is the acceleration its motor model misses; others know none.
  s.disturbance = observer.disturbance();
  return s;
}

void StopLoop::begin(bool stop_based, double direction, double arm_speed_rad_s,
                     double dead_time_s) noexcept {
  direction_ = direction;
  arm_speed_ = arm_speed_rad_s;
  dead_time_ = dead_time_s;
  armed_ = !stop_based;
  latched_ = false;
  actuated_ = false;
  fire_time_ = actuation_time_ = std::numeric_limits<double>::quiet_NaN();
}

StopStep StopLoop::step(SelectedController& controller, double t, const Estimate<double>& est,
                        bool fault, const DriveSignals<double>& drive) {
  StopStep s;
  if (!armed_ && (fault || direction_ * est.speed > arm_speed_)) armed_ = true;
  s.seen = est;
  if (fault) s.seen.angle = s.seen.speed = s.seen.acceleration = std::numeric_limits<double>::quiet_NaN();
  if (armed_) s.command = controller.step(s.seen, drive);
  s.stop = s.command.kind == CommandKind::Brake || s.command.kind == CommandKind::Hold;
  if (!latched_ && s.stop) {
    latched_ = true;
    s.latched_now = true;
    fire_time_ = (std::isfinite(s.command.fire_time) && s.command.fire_time > t) ? s.command.fire_time : t;
    actuation_time_ = fire_time_ + dead_time_;
  }
  s.phase = controller.phase(s.command, latched_, t);
  return s;
}

}  // namespace predstop::sim
