// Replay of a recorded sensor log through the core's pipeline; see replay.hpp.
#include "predstop/sim/replay.hpp"

#include <cmath>
#include <limits>
#include <string>

#include "predstop/event_time.hpp"
#include "predstop/sim/drive.hpp"
#include "predstop/sim/errors.hpp"
#include "predstop/sim/selected_controller.hpp"
#include "predstop/sim/selected_observer.hpp"
#include "predstop/sim/stop_loop.hpp"

namespace predstop::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();

}  // namespace

ReplayResult replay(const ExperimentConfig& config, const ReplayLog& log,
                    const MagnetDecoderParams<double>* decoder_params) {
  if (config.controller != ControllerKind::Predictive)
    throw ConfigError("controller", "replay runs the predictive stop (brake mode) only");
  if (log.samples == 0 || log.time_s == nullptr) throw ConfigError("log.time_s", "no samples");
  const bool field = log.bx != nullptr || log.by != nullptr;
  if (field && (log.bx == nullptr || log.by == nullptr))
    throw ConfigError("log.bx", "bx and by are given together");
  if (!field && log.angle_rad == nullptr)
    throw ConfigError("log.angle_rad", "no angle and no field");
  // The engine's validation and preparation (experiment-owned fields copied in).
  validate(config);
  const ExperimentConfig c = prepared(config);

  MagnetDecoder<double> decoder;
  if (field) {
    if (decoder_params == nullptr) throw ConfigError("decoder", "field samples need a calibration");
    if (const Status s = decoder.configure(*decoder_params); s != Status::Ok)
      throw ConfigError("decoder", s);
  }
  SelectedObserver observer;  // the engine's choice
  observer.configure(c.observer_kind, c.observer, c.kalman, c.current_observer);
  SelectedController controller;  // the engine's selection: the predictive stop's predictor
  controller.select(c);
  ControllerSettings settings;
  settings.predictive = c.predictive;
  settings.drive_aware = drive_aware_params(c);
  controller.configure(settings);
  // The drive's own PI rebuilds the integrator (and, without a logged reference, the ramp).
  SpeedDrive drive(c.drive, c.plant, c.simulation.sample_period_s);
  drive.reset();

  const std::size_t n = log.samples;
  ReplayResult r;
  for (std::vector<double>* v : {&r.theta_est_rad, &r.omega_est_rad_s, &r.alpha_est_rad_s2,
                                 &r.event_time_s, &r.fire_time_s, &r.rest_angle_rad, &r.angle_rad})
    v->reserve(n);
  r.command_kind.reserve(n);
  r.phase.reserve(n);
  r.decoder_flags.reserve(n);

  const double target = c.target_rad;
  const double direction = target != 0.0 ? (target > 0.0 ? 1.0 : -1.0)
                                          : (c.drive.cruise_speed_rad_s >= 0.0 ? 1.0 : -1.0);
  StopLoop loop;
  loop.begin(controller.traits().stop_based, direction, c.drive.stop_arm_speed_rad_s,
             c.drive.dead_time_s);
  // The voltage the replayed drive applied since the last sample (the engine's, as its PI sees
  // the same estimates); NaN before its first update and once the bridge is off.
  double applied_voltage = kNaN;

  for (std::size_t k = 0; k < n; ++k) {
    const double t = log.time_s[k];
    if (loop.due(t)) loop.set_actuated();
    double angle = kNaN;
    std::uint32_t flags = 0;
    if (field) {
      const MagnetReading<double> reading = decoder.decode(log.bx[k], log.by[k]);
      angle = reading.angle;
      flags = reading.flags;
    } else {
      angle = log.angle_rad[k];
      if (!std::isfinite(angle)) flags = flag_bit(DecoderFlag::NonFinite);
    }
    const double current = log.current_a != nullptr ? log.current_a[k] : 0.0;
    observer.update(t, flags == 0 ? angle : kNaN, current, applied_voltage);
    const Estimate<double> est = observer.estimate();
    const bool fault = observer.faulted();
    const StopStep step = loop.step(controller, t, est, fault, drive_signals(drive, current, observer));
    const Command<double>& cmd = step.command;
    if (step.latched_now) {
      r.command_time_s = loop.fire_time();
      r.command_rest_angle_rad = cmd.predicted_stop_angle;
      r.command_sample = static_cast<std::ptrdiff_t>(k);
      if (loop.due(t)) loop.set_actuated();
    }
    applied_voltage = kNaN;
    if (!loop.actuated()) {
      if (log.speed_reference_rad_s != nullptr) {
        const double reference = log.speed_reference_rad_s[k];
        if (std::isfinite(reference)) {
          Command<double> follow;
          follow.kind = CommandKind::SpeedReference;
          follow.speed_reference = reference;
          applied_voltage = drive.update(follow, est.speed).voltage_v;
        }
      } else {
        applied_voltage = drive.update(cmd, est.speed).voltage_v;
      }
    }

    // A prediction is shown once armed: a Brake, or a Drive whose command instant lies ahead.
    const bool predicted =
        loop.armed() && (step.stop || (cmd.kind == CommandKind::Drive && cmd.fire_time > t));
    const EventTime<double> event =
        solve_event_time(step.seen.angle, step.seen.speed, step.seen.acceleration, target);
    r.theta_est_rad.push_back(est.angle);
    r.omega_est_rad_s.push_back(est.speed);
    r.alpha_est_rad_s2.push_back(est.acceleration);
    r.event_time_s.push_back(event.status == Status::Ok ? t + event.tau : kNaN);
    r.fire_time_s.push_back(predicted ? cmd.fire_time : kNaN);
    r.rest_angle_rad.push_back(predicted ? cmd.predicted_stop_angle : kNaN);
    r.angle_rad.push_back(angle);
    r.command_kind.push_back(static_cast<std::uint8_t>(cmd.kind));
    r.phase.push_back(static_cast<std::uint8_t>(step.phase));
    r.decoder_flags.push_back(flags);
    if (std::isnan(r.fault_time_s) && (fault || step.phase == StopPhase::Fault)) r.fault_time_s = t;
  }
  r.fault_status = controller.fault_reason();
  return r;
}

}  // namespace predstop::sim
