// The closed-loop experiment engine; see experiment.hpp.
#include "predstop/sim/experiment.hpp"

#include <cmath>
#include <string>

#include "check.hpp"
#include "predstop/sim/magnet_decoding.hpp"

namespace predstop::sim {

const char* controller_name(ControllerKind kind) noexcept {
  switch (kind) {
    case ControllerKind::Predictive: return "predictive";
    case ControllerKind::Reactive: return "reactive";
    case ControllerKind::Pid: return "pid";
    case ControllerKind::Callback: return "callback";
    case ControllerKind::Ramp: return "ramp";
  }
  return "unknown";
}

const char* observer_name(ObserverKind kind) noexcept {
  switch (kind) {
    case ObserverKind::Tracking: return "tracking";
    case ObserverKind::Kalman: return "kalman";
    case ObserverKind::Current: return "current";
  }
  return "unknown";
}

const char* predictor_name(PredictorKind kind) noexcept {
  switch (kind) {
    case PredictorKind::ConstantSpeed: return "constant_speed";
    case PredictorKind::DriveModel: return "drive";
  }
  return "unknown";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxSamples = 1e7;  // a run's buffers stay below ~1 GB

// "<prefix>.<field>: …" for a core configure status (the core message starts with the field).
[[noreturn]] void fail_core(const std::string& prefix, Status s) {
  throw ConfigError(prefix + "." + status_message(s));
}

void validate_simulation(const SimulationParams& s) {
  const std::string p = "simulation";
  check::positive(s.duration_s, p, "duration_s", "s");
  check::positive(s.sample_period_s, p, "sample_period_s", "s");
  if (s.duration_s / s.sample_period_s > kMaxSamples)
    check::fail(p, "duration_s", "must be <= 1e7 * sample_period_s [s]");
  check::positive(s.rtol, p, "rtol", "1");
  if (s.rtol >= 1.0) check::fail(p, "rtol", "must be < 1 [1]");
  check::positive(s.atol, p, "atol", "SI units of each state");
  if (s.max_steps < 1) check::fail(p, "max_steps", "must be >= 1 [steps per sample]");
  check::non_negative(s.settle_time_s, p, "settle_time_s", "s");
  check::non_negative(s.rest_speed_rad_s, p, "rest_speed_rad_s", "rad/s");
}

// The configuration with the experiment-owned fields copied into the core parameters.
ExperimentConfig prepared(const ExperimentConfig& c) {
  ExperimentConfig out = c;
  const double ts = c.simulation.sample_period_s;
  out.observer.sample_period = ts;
  out.current_observer.sample_period = ts;
  out.predictive.target = c.target_rad;
  out.predictive.sample_period = ts;
  // The drive knows its own settings: the drive-aware stop's loop model takes them from it.
  out.drive_model.cruise_speed = c.drive.cruise_speed_rad_s;
  out.drive_model.start_acceleration = c.drive.start_acceleration_rad_s2;
  out.drive_model.speed_kp = c.drive.speed_kp_v_s_per_rad;
  out.drive_model.speed_ki = c.drive.speed_ki_v_per_rad;
  out.drive_model.supply_voltage = c.drive.supply_voltage_v;
  out.reactive.target = c.target_rad;
  out.ramp.target = c.target_rad;
  out.ramp.sample_period = ts;
  out.pid.target = c.target_rad;
  out.pid.sample_period = ts;
  return out;
}

ExperimentConfig validated(const ExperimentConfig& config) {
  validate(config);
  return prepared(config);
}

IntegratorOptions integrator_options(const SimulationParams& s) {
  IntegratorOptions o;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_steps = s.max_steps;
  return o;
}

}  // namespace

BrakeExpectation brake_expectation(const ExperimentConfig& c) noexcept {
  const PredictiveStopParams<double>& b = c.predictive;
  const double direction = c.target_rad != 0.0 ? (c.target_rad > 0.0 ? 1.0 : -1.0)
                                               : (c.drive.cruise_speed_rad_s >= 0.0 ? 1.0 : -1.0);
  BrakeExpectation e;
  // T_L > 0 opposes motion along +θ: it helps the brake when moving that way.
  e.deceleration_rad_s2 =
      (b.brake_torque + b.coulomb_torque + direction * b.load_torque) / b.inertia;
  e.brake_lag_s = b.brake_lag;
  e.sample_period_s = c.simulation.sample_period_s;
  e.latency_s = c.observer.latency;
  return e;
}

void validate(const ExperimentConfig& config) {
  check::finite(config.target_rad, "config", "target_rad", "rad");
  validate(config.plant, "plant");
  validate(config.drive, "drive");
  validate(config.sensor, "sensor");
  validate(config.current_sensor, "current_sensor");
  validate_simulation(config.simulation);
  const ExperimentConfig c = prepared(config);
  switch (c.observer_kind) {
    case ObserverKind::Tracking:
      if (const Status s = predstop::validate(c.observer); s != Status::Ok)
        fail_core("observer", s);
      break;
    case ObserverKind::Kalman:
      if (const Status s = predstop::validate(c.kalman); s != Status::Ok) fail_core("kalman", s);
      break;
    case ObserverKind::Current:
      if (const Status s = predstop::validate(c.current_observer); s != Status::Ok)
        fail_core("current_observer", s);
      break;
    default:
      throw ConfigError("observer_kind: unknown observer kind");
  }
  switch (c.controller) {
    case ControllerKind::Predictive:
      if (const Status s = predstop::validate(c.predictive); s != Status::Ok)
        fail_core("predictive", s);
      if (c.predictor == PredictorKind::DriveModel) {
        DriveAwareStopParams<double> d;
        d.stop = c.predictive;
        d.drive = c.drive_model;
        d.horizon = c.prediction_horizon_s;
        if (const Status s = predstop::validate(d); s != Status::Ok) fail_core("drive_model", s);
      } else if (c.predictor != PredictorKind::ConstantSpeed) {
        throw ConfigError("predictor: unknown predictor kind");
      }
      break;
    case ControllerKind::Reactive:
      if (const Status s = predstop::validate(c.reactive); s != Status::Ok)
        fail_core("reactive", s);
      break;
    case ControllerKind::Pid:
      if (const Status s = predstop::validate(c.pid); s != Status::Ok) fail_core("pid", s);
      break;
    case ControllerKind::Ramp:
      if (const Status s = predstop::validate(c.ramp); s != Status::Ok) fail_core("ramp", s);
      break;
    case ControllerKind::Callback:
      break;
    default:
      throw ConfigError("controller: unknown controller kind");
  }
  validate(c.brake_monitor, brake_expectation(c));
}

Experiment::Experiment(const ExperimentConfig& config)
    : config_(validated(config)),
      plant_(config_.plant, integrator_options(config_.simulation)),
      sensor_(config_.sensor, config_.simulation.sample_period_s, config_.simulation.seed),
      current_sensor_(config_.current_sensor, config_.simulation.seed),
      drive_(config_.drive, config_.plant, config_.simulation.sample_period_s) {
  supervision_.configure(config_.brake_monitor, brake_expectation(config_));
  if (config_.sensor.model == SensorModel::Ideal) return;
  const double ts = config_.simulation.sample_period_s;
  calibration_ = magnet_calibration(config_.sensor, ts, config_.simulation.seed);
  decoder_params_ = magnet_decoder_params(config_.sensor, calibration_.calibration);
  if (const Status s = predstop::validate(decoder_params_); s != Status::Ok)
    throw ConfigError(std::string("sensor.magnet.") + status_message(s));
  magnet_.emplace(config_.sensor, ts, config_.simulation.seed);
}

Result Experiment::run() {
  if (config_.controller == ControllerKind::Callback)
    throw ConfigError("controller: 'callback' needs a controller function passed to run()");
  return run_loop(nullptr);
}

Result Experiment::run(const ControllerCallback& controller) {
  if (config_.controller != ControllerKind::Callback) {
    throw ConfigError(std::string("controller: a controller function was passed to run() but "
                                  "controller is '") +
                      controller_name(config_.controller) + "'; set it to 'callback'");
  }
  if (!controller) throw ConfigError("controller: the controller function is empty");
  return run_loop(&controller);
}

DriveAwareStopParams<double> Experiment::drive_aware_params() const noexcept {
  DriveAwareStopParams<double> d;
  d.stop = config_.predictive;
  d.drive = config_.drive_model;
  d.horizon = config_.prediction_horizon_s;
  return d;
}

Command<double> Experiment::step_controller(const ControllerCallback* callback,
                                            const Estimate<double>& est,
                                            double measured_current) {
  switch (config_.controller) {
    case ControllerKind::Predictive: {
      if (config_.predictor == PredictorKind::ConstantSpeed) return predictive_.step(est);
      DriveSignals<double> drive;
      drive.speed_reference = drive_.reference();
      drive.integral = drive_.integral();
      drive.current = measured_current;
      // The current observer's d̂ is the acceleration its motor model misses; others know none.
      drive.disturbance =
          config_.observer_kind == ObserverKind::Current ? current_observer_.disturbance() : 0.0;
      return drive_aware_.step(est, drive);
    }
    case ControllerKind::Reactive: return reactive_.step(est);
    case ControllerKind::Pid: return pid_.step(est);
    case ControllerKind::Ramp: return ramp_.step(est);
    case ControllerKind::Callback:
    default: return (*callback)(est);
  }
}

Experiment::Measurement Experiment::measure(double t, double theta, double omega) noexcept {
  if (!magnet_) {
    sensor_.record(t, theta, omega);
    return {sensor_.measure(t), 0};
  }
  magnet_->record(t, theta, omega);
  const FieldPair field = magnet_->measure(t);
  // A single-turn absolute sensor: the decoder starts in [−π, π) and counts the turns.
  const MagnetReading<double> reading = decoder_.decode(field.bx, field.by);
  return {reading.angle, reading.flags};  // the last good angle when flagged
}

void Experiment::configure_observer() noexcept {
  // Both validated at construction; only the selected one is updated.
  observer_.configure(config_.observer);
  kalman_.configure(config_.kalman);
  current_observer_.configure(config_.current_observer);
}

void Experiment::update_observer(double t, double angle, double current) noexcept {
  switch (config_.observer_kind) {
    case ObserverKind::Kalman: kalman_.update(t, angle); break;
    case ObserverKind::Current: current_observer_.update(t, angle, current); break;
    case ObserverKind::Tracking:
    default: observer_.update(t, angle); break;
  }
}

Estimate<double> Experiment::observer_estimate() const noexcept {
  switch (config_.observer_kind) {
    case ObserverKind::Kalman: return kalman_.estimate();
    case ObserverKind::Current: return current_observer_.estimate();
    case ObserverKind::Tracking:
    default: return observer_.estimate();
  }
}

bool Experiment::observer_faulted() const noexcept {
  switch (config_.observer_kind) {
    case ObserverKind::Kalman: return kalman_.faulted();
    case ObserverKind::Current: return current_observer_.faulted();
    case ObserverKind::Tracking:
    default: return observer_.faulted();
  }
}

StopPhase Experiment::phase_of(const Command<double>& command, bool stop_latched,
                               double t) const noexcept {
  switch (config_.controller) {
    case ControllerKind::Predictive:
      return config_.predictor == PredictorKind::DriveModel ? drive_aware_.phase()
                                                            : predictive_.phase();
    case ControllerKind::Reactive: return reactive_.phase();
    case ControllerKind::Pid: return pid_.faulted() ? StopPhase::Fault : StopPhase::Driving;
    case ControllerKind::Ramp: return ramp_.phase();
    case ControllerKind::Callback:
    default:
      if (!stop_latched) return StopPhase::Driving;
      if (command.kind == CommandKind::Hold) return StopPhase::Stopped;
      return t < command.fire_time ? StopPhase::StopScheduled : StopPhase::Braking;
  }
}

Result Experiment::run_loop(const ControllerCallback* callback) {
  const SimulationParams& sim = config_.simulation;
  const double ts = sim.sample_period_s;
  const auto samples = static_cast<std::size_t>(std::floor(sim.duration_s / ts + 1e-9)) + 1;

  // --- setup: the only allocations of a run --------------------------------------------------
  Result r;
  for (std::vector<double>* v :
       {&r.t_s, &r.theta_rad, &r.omega_rad_s, &r.current_a, &r.brake_torque_nm, &r.voltage_v,
        &r.theta_meas_rad, &r.theta_est_rad, &r.omega_est_rad_s, &r.current_meas_a, &r.fire_time_s,
        &r.speed_reference_rad_s})
    v->reserve(samples);
  r.phase.reserve(samples);
  r.command_kind.reserve(samples);
  r.decoder_flags.reserve(samples);

  plant_.reset(PlantState{}, 0.0);
  sensor_.reset(sim.seed);
  current_sensor_.reset(sim.seed);
  if (magnet_) {
    magnet_->reset(sim.seed);
    decoder_.configure(decoder_params_);  // validated at construction; resets the unwrapping
  }
  drive_.reset();
  configure_observer();
  predictive_.configure(config_.predictive);
  drive_aware_.configure(drive_aware_params());
  reactive_.configure(config_.reactive);
  ramp_.configure(config_.ramp);
  pid_.configure(config_.pid);
  supervision_.reset();
  bool brake_fault_first = false;  // the brake monitor's fault is the run's first

  const PlantParams& plant = config_.plant;
  const double target = config_.target_rad;
  const double direction = target != 0.0 ? (target > 0.0 ? 1.0 : -1.0)
                                         : (config_.drive.cruise_speed_rad_s >= 0.0 ? 1.0 : -1.0);
  const bool ramp_mode = config_.controller == ControllerKind::Ramp;
  const bool stop_based = config_.controller == ControllerKind::Predictive ||
                          config_.controller == ControllerKind::Reactive || ramp_mode;
  bool armed = !stop_based;
  bool stop_latched = false;
  bool actuated = false;
  bool moved = false;
  double rest_since = kNaN;
  double overshoot = 0.0;

  // Eq. 16 on the plant side: the stop reaches bridge and brake τ_d after the fire time.
  auto actuate = [&]() {
    plant_.advance_to(r.actuation_time_s);
    plant_.disable_drive();
    plant_.set_brake_command(plant.brake_torque_nm);
    actuated = true;
    supervision_.arm(r.actuation_time_s);
  };

  // --- the sampled loop ------------------------------------------------------------------------
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = static_cast<double>(k) * ts;
    if (stop_latched && !actuated && r.actuation_time_s <= t) actuate();
    // While the drive runs, its voltage changes at every sample; afterwards the inputs stay.
    plant_.advance_to(t, actuated && !supervision_.motor_braking() ? Landing::Interpolated
                                                                   : Landing::Exact);
    const double theta = plant_.y(kAngle);
    const double omega = plant_.y(kSpeed);

    const Measurement meas = measure(t, theta, omega);
    const double current = current_sensor_.measure(plant_.y(kCurrent));
    // A flagged sample latches the observer's fault.
    update_observer(t, meas.flags == 0 ? meas.angle : kNaN, current);
    const Estimate<double> est = observer_estimate();
    const bool fault = observer_faulted();
    // The stop controllers decide from the sign of ω̂; at rest that sign is noise, so they are
    // armed only once the move is under way towards the target — or by a sensor fault.
    if (!armed && (fault || direction * est.speed > config_.drive.stop_arm_speed_rad_s))
      armed = true;
    Estimate<double> seen = est;  // what the controller sees: nothing finite after a fault
    if (fault) seen.angle = seen.speed = seen.acceleration = kNaN;
    const Command<double> cmd = armed ? step_controller(callback, seen, current) : Command<double>{};
    const bool is_stop = cmd.kind == CommandKind::Brake || cmd.kind == CommandKind::Hold;
    if (ramp_mode && cmd.kind == CommandKind::SpeedReference && std::isnan(r.ramp_start_time_s))
      r.ramp_start_time_s = t;

    if (!stop_latched && is_stop) {
      stop_latched = true;
      r.brake_fire_time_s = (std::isfinite(cmd.fire_time) && cmd.fire_time > t) ? cmd.fire_time : t;
      r.actuation_time_s = r.brake_fire_time_s + config_.drive.dead_time_s;
      if (r.actuation_time_s <= t) actuate();
    }
    // The drive's brake monitor, on its own estimate of the flagged-as-NaN measurement.
    const BrakeCheck<double>& brake = supervision_.update(t, meas.flags == 0 ? meas.angle : kNaN);
    if (brake.status == Status::BrakeFault && std::isnan(r.brake_fault_time_s)) {
      r.brake_fault_time_s = brake.fault_time;
      if (std::isnan(r.fault_time_s)) {
        r.fault_time_s = t;
        r.fault_decoder_flags = meas.flags;
        brake_fault_first = true;
      }
    }
    double voltage = plant.back_emf_v_s_per_rad * omega;  // disabled bridge
    double reference = kNaN;
    if (!actuated) {
      const DriveOutput out = drive_.update(cmd, est.speed);
      plant_.set_voltage(out.voltage_v);
      voltage = out.voltage_v;
      reference = out.speed_reference_rad_s;
    } else if (supervision_.motor_braking()) {  // the bridge back on, torque against the motion
      Command<double> torque;
      torque.kind = CommandKind::TorqueReference;
      torque.torque_reference = supervision_.motor_torque_nm();
      const DriveOutput out = drive_.update(torque, supervision_.speed());
      plant_.set_voltage(out.voltage_v);
      voltage = out.voltage_v;
      if (std::isnan(r.motor_braking_time_s)) r.motor_braking_time_s = t;
    } else if (plant_.inputs().drive_enabled) {
      plant_.disable_drive();  // motor braking ended: at rest
    }

    r.t_s.push_back(t);
    r.theta_rad.push_back(theta);
    r.omega_rad_s.push_back(omega);
    r.current_a.push_back(plant_.y(kCurrent));
    r.brake_torque_nm.push_back(plant_.y(kBrakeLevel) * plant_.y(kBrakeBristle));
    r.voltage_v.push_back(voltage);
    r.theta_meas_rad.push_back(meas.angle);
    r.theta_est_rad.push_back(est.angle);
    r.omega_est_rad_s.push_back(est.speed);
    r.current_meas_a.push_back(current);
    r.fire_time_s.push_back(is_stop ? cmd.fire_time : kNaN);
    r.speed_reference_rad_s.push_back(reference);
    const StopPhase phase = phase_of(cmd, stop_latched, t);
    if (std::isnan(r.fault_time_s) && (fault || phase == StopPhase::Fault)) {
      r.fault_time_s = t;
      r.fault_decoder_flags = meas.flags;
    }
    r.phase.push_back(static_cast<std::uint8_t>(phase));
    r.command_kind.push_back(static_cast<std::uint8_t>(cmd.kind));
    r.decoder_flags.push_back(meas.flags);

    const double past = direction * (theta - target);
    if (past > overshoot) overshoot = past;
    if (std::abs(omega) > sim.rest_speed_rad_s) {
      moved = true;
      rest_since = kNaN;
    } else if (moved && std::isnan(rest_since)) {
      rest_since = t;
    }
    if (moved && !std::isnan(rest_since) && t - rest_since >= sim.settle_time_s) {
      r.settled = true;
      break;
    }
  }

  // --- scalars ----------------------------------------------------------------------------------
  r.overshoot_rad = overshoot;
  if (!std::isnan(rest_since)) {
    r.stop_time_s = rest_since;
    r.final_error_rad = plant_.y(kAngle) - target;
  }
  switch (config_.controller) {
    case ControllerKind::Predictive:
      r.fault_status = config_.predictor == PredictorKind::DriveModel ? drive_aware_.fault_reason()
                                                                       : predictive_.fault_reason();
      break;
    case ControllerKind::Reactive: r.fault_status = reactive_.fault_reason(); break;
    case ControllerKind::Ramp: r.fault_status = ramp_.fault_reason(); break;
    case ControllerKind::Pid: r.fault_status = pid_.faulted() ? Status::Fault : Status::Ok; break;
    case ControllerKind::Callback:
    default: break;
  }
  if (brake_fault_first) r.fault_status = Status::BrakeFault;
  if (supervision_.check().required_deceleration > 0.0) {
    r.brake_measured_deceleration_rad_s2 = supervision_.check().measured_deceleration;
    r.brake_required_deceleration_rad_s2 = supervision_.check().required_deceleration;
  }
  r.friction_work_j = plant_.y(kFrictionWork);
  r.brake_work_j = plant_.y(kBrakeWork);
  r.cvode = plant_.stats();
  return r;
}

}  // namespace predstop::sim
