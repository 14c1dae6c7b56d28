// The closed-loop experiment engine; see experiment.hpp.
#include "predstop/sim/experiment.hpp"

#include <algorithm>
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

const char* adaptation_name(AdaptationKind kind) noexcept {
  switch (kind) {
    case AdaptationKind::Off: return "off";
    case AdaptationKind::Braking: return "braking";
    case AdaptationKind::Terminal: return "terminal";
  }
  return "unknown";
}

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
constexpr double kMaxSamples = 1e7;  // a run's buffers stay below ~1 GB

// "<prefix>.<field>: …" for a core configure status (the core message starts with the field);
// the error's field is "<prefix>.<field>".
[[noreturn]] void fail_core(const std::string& prefix, Status s) { throw ConfigError(prefix, s); }

// "<field>: <component>.<status message>": a core status of `component` caused by `field`.
[[noreturn]] void fail_core_from(const std::string& field, const std::string& component, Status s) {
  throw ConfigError(field, component + "." + status_message(s));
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

// Number of moves of a sequence.
int move_count(const MoveSequenceParams& q) noexcept {
  return q.targets_rad.empty() ? q.moves : static_cast<int>(q.targets_rad.size());
}

constexpr int kMaxMoves = 100000;
// The drive identification uses a sample once the filtered sign of the motion has reached this
// share of its final ±1: the filters have then mostly forgotten the stick phase [1].
constexpr double kIdentificationSettledSign = 0.3;
// The learner's command prior (θ̂, ω̂ σ) widens by 1 per this relative change of J that the move's
// identification made to the model the observer ran on (learn()): 30 % → 2.5× [1]. On the
// mismatch sequences, seeds 1–60 pooled (moves 6–10 p99, constant / random speeds): no widening
// 0.091 / 0.278°, 0.1: 0.100 / 0.238°, 0.2: 0.096 / 0.227° (spring-back fitted, 0.3 mrad).
constexpr double kCommandPriorInertiaStep = 0.2;

void validate_sequence(const MoveSequenceParams& q, const SimulationParams& sim) {
  const std::string p = "sequence";
  if (q.targets_rad.empty() && (q.moves < 1 || q.moves > kMaxMoves))
    check::fail(p, "moves", "must be in [1, 100000] [1]");
  if (q.targets_rad.size() > static_cast<std::size_t>(kMaxMoves))
    check::fail(p, "targets_rad", "at most 100000 targets");
  for (const double x : q.targets_rad) check::finite(x, p, "targets_rad", "rad");
  check::finite(q.step_rad, p, "step_rad", "rad");
  const int n = move_count(q);
  if (!q.cruise_speeds_rad_s.empty() &&
      q.cruise_speeds_rad_s.size() < static_cast<std::size_t>(n))
    check::fail(p, "cruise_speeds_rad_s", "needs one speed per move (or none) [rad/s]");
  for (const double v : q.cruise_speeds_rad_s) check::positive(std::abs(v), p, "cruise_speeds_rad_s", "rad/s");
  if (!(std::isfinite(q.brake_fade_per_move) && q.brake_fade_per_move > -1.0 &&
        q.brake_fade_per_move < 1.0))
    check::fail(p, "brake_fade_per_move", "must be in (-1, 1) [1]");
  check::finite(q.load_change_nm_per_move, p, "load_change_nm_per_move", "N*m");
  if (static_cast<double>(n) * sim.duration_s / sim.sample_period_s > kMaxSamples)
    check::fail(p, "moves", "moves * duration_s must be <= 1e7 * sample_period_s [s]");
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

//! The brake torque the model still holds the shaft with `since` the move's start [N·m]: every
//! move after the first starts on the applied brake, released then, so T_b·e^{−t/τ_b} (eq. 12's
//! lag; the release has no dead time). The first move starts released: 0.
double held_brake_torque(int move_index, const PredictiveStopParams<double>& m,
                         double since) noexcept {
  if (move_index == 0 || !(m.brake_lag > 0.0)) return 0.0;
  return m.brake_torque * std::exp(-since / m.brake_lag);
}

}  // namespace

//! One angle sample's σ [rad]: white and colored noise and the quantization step q (q²/12) of
//! the ideal sensor; the field noise over the field's amplitude on the magnet path.
double sample_angle_noise_rad(const SensorParams& s) noexcept {
  if (s.model != SensorModel::Ideal)
    return s.magnet.amplitude_t > 0.0 ? s.magnet.field_noise_rms_t / s.magnet.amplitude_t : 0.0;
  const int bits = s.resolution_bits;
  const double q = bits > 0 ? 6.283185307179586 / std::ldexp(1.0, bits) : 0.0;
  return std::sqrt(s.white_noise_rms_rad * s.white_noise_rms_rad +
                   s.colored_noise_rms_rad * s.colored_noise_rms_rad + q * q / 12.0);
}

BrakeExpectation brake_expectation(const ExperimentConfig& c) noexcept {
  const PredictiveStopParams<double>& b = c.predictive;
  const double direction = c.target_rad != 0.0 ? (c.target_rad > 0.0 ? 1.0 : -1.0)
                                               : (c.drive.cruise_speed_rad_s >= 0.0 ? 1.0 : -1.0);
  BrakeExpectation e;
  // T_L > 0 opposes motion along +θ: it helps the brake when moving that way.
  e.deceleration_rad_s2 =
      (b.brake_torque + b.coulomb_torque + direction * b.load_torque) / b.inertia;
  e.coast_deceleration_rad_s2 = (b.coulomb_torque + direction * b.load_torque) / b.inertia;
  e.brake_lag_s = b.brake_lag;
  e.sample_period_s = c.simulation.sample_period_s;
  e.latency_s = c.observer.latency;
  e.angle_noise_rad = sample_angle_noise_rad(c.sensor);
  return e;
}

//! The identification's tracking observer: the configured one at the identification's bandwidth
//! (at most 0.5/Ts).
TrackingObserverParams<double> identification_observer_params(const ExperimentConfig& c) noexcept {
  TrackingObserverParams<double> o = c.observer;
  o.bandwidth = std::min(c.adaptation.identifier_observer_bandwidth_rad_s,
                         0.5 / c.simulation.sample_period_s);
  return o;
}

//! The blend landing's observer: the controller's current-input observer (eq. 1) at the
//! landing's bandwidth (at most 0.5/Ts, no narrowing, d̂ never held: the landing ends at low
//! speed, where the trim needs it) on the move's belief of J and T_L, without the voltage
//! model. The engine gives it the measured current less the landing model's brake (T_b(t)/K_t
//! along the motion), so that the brake's torque is an input and not a lag, as it is for a
//! tracking loop.
CurrentObserverParams<double> landing_observer_params(const ExperimentConfig& c,
                                                      const PredictiveStopParams<double>& belief) noexcept {
  CurrentObserverParams<double> o = c.current_observer;
  o.sample_period = c.simulation.sample_period_s;
  o.bandwidth = std::min(c.blend.observer_bandwidth_rad_s, 0.5 / c.simulation.sample_period_s);
  o.cruise_bandwidth = 0.0;
  o.disturbance_bandwidth = 0.0;  // the trim needs d̂ at the landing's own pace
  o.disturbance_hold_speed = 0.0;
  o.disturbance_hold_time = 0.0;
  o.current_correction_bandwidth = 0.0;
  o.inertia = belief.inertia;
  o.load_torque = belief.load_torque;
  return o;
}

//! The blend landing's settings for a move: the configured limits, the move's belief (J, T_b,
//! T_c, τ_b; eq. 12) and its aim.
BlendLandingParams<double> blend_landing_params(const ExperimentConfig& c,
                                                const PredictiveStopParams<double>& belief,
                                                double aim) noexcept {
  BlendLandingParams<double> p = c.blend.landing;
  p.target = aim;
  p.inertia = belief.inertia;
  p.brake_torque = belief.brake_torque;
  p.coulomb_torque = belief.coulomb_torque;
  p.brake_lag = belief.brake_lag;
  return p;
}

//! σ of one measured current sample: white noise and quantization (q²/12), at least 0.1 mA [A].
double current_sample_noise_a(const CurrentSensorParams& cs) noexcept {
  const double q = cs.adc_bits > 0 ? 2.0 * cs.full_scale_a / std::ldexp(1.0, cs.adc_bits) : 0.0;
  return std::max(std::sqrt(cs.white_noise_rms_a * cs.white_noise_rms_a + q * q / 12.0), 1e-4);
}

BridgeCutoffParams<double> bridge_cutoff_params(const ExperimentConfig& c) noexcept {
  BridgeCutoffParams<double> p;
  p.electrical_time_constant = c.drive_model.inductance / c.drive_model.resistance;
  p.current_noise_std = current_sample_noise_a(c.current_sensor);
  p.current_offset = std::abs(c.current_sensor.offset_a);
  p.sample_period = c.simulation.sample_period_s;
  return p;
}

//! The drive identification's settings: the configured band and σ of J scaled to the
//! controller's J, its priors from the controller's model along the first move, K_t the current
//! observer's nameplate, the current's noise from the current sensor (white and q²/12), no filter
//! of its own (the engine passes K_t·i through the identification observer), λ from the memory.
DriveIdentifierParams<double> drive_identifier_params(const ExperimentConfig& c) noexcept {
  DriveIdentifierParams<double> p = c.adaptation.identifier;
  const PredictiveStopParams<double>& m = c.predictive;
  const double scale = p.inertia_prior > 0.0 ? m.inertia / p.inertia_prior : 1.0;
  p.inertia_prior = m.inertia;
  p.inertia_prior_std *= scale;
  p.inertia_min *= scale;
  p.inertia_max *= scale;
  const double direction = c.target_rad < 0.0 ? -1.0 : 1.0;
  const double resisting = m.coulomb_torque +
                           m.viscous_coefficient * std::abs(c.drive.cruise_speed_rad_s) +
                           direction * m.load_torque;
  p.resisting_prior = std::clamp(resisting, p.resisting_min, p.resisting_max);
  p.torque_constant = c.current_observer.torque_constant;
  p.current_noise_std = current_sample_noise_a(c.current_sensor);
  p.acceleration_noise_std =
      acceleration_noise_gain(identification_observer_params(c)) * sample_angle_noise_rad(c.sensor);
  p.current_filter_time = 0.0;  // the engine filters both sides itself (the same observer)
  p.sample_period = c.simulation.sample_period_s;
  p.forgetting = std::exp(-c.simulation.sample_period_s / c.adaptation.identifier_memory_s);
  return p;
}

void validate(const ExperimentConfig& config) {
  check::finite(config.target_rad, "config", "target_rad", "rad");
  validate(config.plant, "plant");
  validate(config.drive, "drive");
  validate(config.actuation_scatter, config.drive.dead_time_s, config.plant.brake_lag_s);
  validate(config.sensor, "sensor");
  validate(config.current_sensor, "current_sensor");
  validate_simulation(config.simulation);
  validate_sequence(config.sequence, config.simulation);
  const ExperimentConfig c = prepared(config);
  if (c.controller == ControllerKind::Callback && move_count(c.sequence) > 1)
    check::fail("sequence", "moves", "a callback controller runs one move");
  if (c.adaptation.kind != AdaptationKind::Off && c.adaptation.kind != AdaptationKind::Braking &&
      c.adaptation.kind != AdaptationKind::Terminal)
    throw ConfigError("adaptation.kind", "unknown adaptation kind");
  if (const Status s = predstop::validate(c.adaptation.terminal); s != Status::Ok)
    fail_core("adaptation.terminal", s);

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
      throw ConfigError("observer_kind", "unknown observer kind");
  }
  switch (c.controller) {
    case ControllerKind::Predictive:
      if (const Status s = predstop::validate(c.predictive); s != Status::Ok)
        fail_core("predictive", s);
      if (c.predictor == PredictorKind::DriveModel) {
        DriveAwareStopParams<double> d = drive_aware_params(c);
        if (const Status s = predstop::validate(d); s != Status::Ok) fail_core("drive_model", s);
        for (const double v : c.sequence.cruise_speeds_rad_s) {  // each move's drive loop
          d.drive.cruise_speed = std::abs(v);
          if (const Status s = predstop::validate(d); s != Status::Ok)
            fail_core_from("sequence.cruise_speeds_rad_s", "drive_model", s);
        }
      } else if (c.predictor != PredictorKind::ConstantSpeed) {
        throw ConfigError("predictor", "unknown predictor kind");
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
      throw ConfigError("controller", "unknown controller kind");
  }
  validate(c.brake_monitor, brake_expectation(c));
  if (c.controller == ControllerKind::Predictive && c.blend.enabled) {
    if (const Status s = predstop::validate(blend_landing_params(c, c.predictive, c.target_rad));
        s != Status::Ok)
      fail_core("blend", s);
    check::positive(c.blend.observer_bandwidth_rad_s, "blend", "observer_bandwidth_rad_s", "rad/s");
    if (const Status s = predstop::validate(landing_observer_params(c, c.predictive)); s != Status::Ok)
      fail_core("blend.observer", s);
  }
  if (c.controller == ControllerKind::Predictive && c.adaptation.kind == AdaptationKind::Braking) {
    for (const double dir : {1.0, -1.0}) {  // the prior (the belief) inside the learner's band
      BrakingLearnerParams<double> l = c.adaptation.learner;
      l.prior = braking_model_of(c.predictive, dir);
      if (const Status s = predstop::validate(l); s != Status::Ok) fail_core("adaptation.learner", s);
    }
    if (c.adaptation.identify_drive) {
      check::positive(c.adaptation.identifier_memory_s, "adaptation", "identifier_memory_s", "s");
      check::positive(c.adaptation.identifier_observer_bandwidth_rad_s, "adaptation",
                      "identifier_observer_bandwidth_rad_s", "rad/s");
      if (const Status s = predstop::validate(identification_observer_params(c)); s != Status::Ok)
        fail_core("adaptation.identifier_observer", s);
      if (const Status s = predstop::validate(drive_identifier_params(c)); s != Status::Ok)
        fail_core("adaptation.identifier", s);
    }
    if (c.adaptation.bridge_cutoff)
      if (const Status s = predstop::validate(bridge_cutoff_params(c)); s != Status::Ok)
        fail_core("adaptation.bridge_cutoff", s);
  }
}

Experiment::Experiment(const ExperimentConfig& config)
    : config_(validated(config)),
      plant_(config_.plant, integrator_options(config_.simulation)),
      sensor_(config_.sensor, config_.simulation.sample_period_s, config_.simulation.seed),
      current_sensor_(config_.current_sensor, config_.simulation.seed),
      drive_(config_.drive, config_.plant, config_.simulation.sample_period_s) {
  supervision_.configure(config_.brake_monitor, brake_expectation(config_));
  scatter_.configure(config_.actuation_scatter, config_.drive.dead_time_s, config_.plant.brake_lag_s);
  BrakingLearnerParams<double> learner = config_.adaptation.learner;
  learner.prior = braking_model_of(config_.predictive, config_.target_rad < 0.0 ? -1.0 : 1.0);
  if (config_.sensor.model == SensorModel::Ideal)
    learner.angle_noise_std = std::max(sample_angle_noise_rad(config_.sensor), 1e-6);
  learner_.configure(learner);  // validated above when adaptation uses it
  if (identifies_drive()) drive_id_.configure(drive_identifier_params(config_));  // validated too
  terminal_.configure(config_.adaptation.terminal);
  cutoff_.configure(bridge_cutoff_params(config_));  // validated with the adaptation settings
  set_adaptation_frozen(config_.adaptation.frozen);
  if (config_.sensor.model == SensorModel::Ideal) return;
  const double ts = config_.simulation.sample_period_s;
  calibration_ = magnet_calibration(config_.sensor, ts, config_.simulation.seed);
  decoder_params_ = magnet_decoder_params(config_.sensor, calibration_.calibration);
  if (const Status s = predstop::validate(decoder_params_); s != Status::Ok)
    throw ConfigError("sensor.magnet", s);
  magnet_.emplace(config_.sensor, ts, config_.simulation.seed);
}

void Experiment::reset_adaptation() noexcept {
  learner_.reset();
  drive_id_.reset();
  terminal_.reset();
}

void Experiment::set_adaptation_frozen(bool frozen) noexcept {
  learner_.set_frozen(frozen);
  drive_id_.set_frozen(frozen);
  terminal_.set_frozen(frozen);
}

bool Experiment::identifies_drive() const noexcept {
  return config_.controller == ControllerKind::Predictive &&
         config_.adaptation.kind == AdaptationKind::Braking && config_.adaptation.identify_drive;
}

Result Experiment::run() {
  if (config_.controller == ControllerKind::Callback)
    throw ConfigError("controller", "'callback' needs a controller function passed to run()");
  return run_loop(nullptr);
}

Result Experiment::run(const ControllerCallback& controller) {
  if (config_.controller != ControllerKind::Callback) {
    throw ConfigError("controller", std::string("a controller function was passed to run() but "
                                                "controller is '") +
                                        controller_name(config_.controller) +
                                        "'; set it to 'callback'");
  }
  if (!controller) throw ConfigError("controller", "the controller function is empty");
  return run_loop(&controller);
}

DriveAwareStopParams<double> drive_aware_params(const ExperimentConfig& c) noexcept {
  DriveAwareStopParams<double> d;
  d.stop = c.predictive;
  d.drive = c.drive_model;
  d.horizon = c.prediction_horizon_s;
  d.average_delay = c.fire_time_average_delay_s;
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
      drive.disturbance = observer_.disturbance();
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

void Experiment::configure_observer(const PredictiveStopParams<double>& belief) noexcept {
  // All validated at construction; only the selected one is updated.
  CurrentObserverParams<double> current = config_.current_observer;
  if (identifies_drive()) {  // the identified mechanics (the belief's J and T_L)
    current.inertia = belief.inertia;
    current.load_torque = belief.load_torque;
    if (predstop::validate(current) != Status::Ok) current = config_.current_observer;
  }
  observer_.configure(config_.observer_kind, config_.observer, config_.kalman, current);
  const TrackingObserverParams<double> id = identification_observer_params(config_);
  identification_observer_.configure(id);
  TrackingObserverParams<double> linear = id;  // no gate: a filter of exact signals
  linear.outlier_gate = 0.0;
  torque_filter_.configure(linear);
  sign_filter_.configure(linear);
  torque_integral_ = DoubleIntegral{};
  current_path_ = detail::CurrentPath<double>::of(
      config_.drive_model.inductance / config_.drive_model.resistance,
      config_.simulation.sample_period_s);
  sign_integral_ = DoubleIntegral{};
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
  const int moves = move_count(config_.sequence);

  // --- setup: the only allocations of a run --------------------------------------------------
  Result r;
  const std::size_t rows = samples * static_cast<std::size_t>(moves);
  for (std::vector<double>* v :
       {&r.t_s, &r.theta_rad, &r.omega_rad_s, &r.current_a, &r.brake_torque_nm, &r.voltage_v,
        &r.theta_meas_rad, &r.theta_est_rad, &r.omega_est_rad_s, &r.current_meas_a, &r.fire_time_s,
        &r.speed_reference_rad_s})
    v->reserve(rows);
  r.phase.reserve(rows);
  r.command_kind.reserve(rows);
  r.decoder_flags.reserve(rows);
  r.moves.reserve(static_cast<std::size_t>(moves));

  plant_.set_params(config_.plant);  // undo the drift of a previous run
  plant_.reset(PlantState{}, 0.0);
  sensor_.reset(sim.seed);
  current_sensor_.reset(sim.seed);
  scatter_.reset(sim.seed);
  if (magnet_) {
    magnet_->reset(sim.seed);
    decoder_.configure(decoder_params_);  // validated at construction; resets the unwrapping
  }

  double previous_target = 0.0;
  double previous_direction = 0.0;
  double t0 = 0.0;
  for (int m = 0; m < moves; ++m) {
    const MoveSetup move = move_setup(m, previous_target, previous_direction);
    begin_move(move);
    // The last move's scalars only: each move latches its own stop.
    r.brake_fire_time_s = r.actuation_time_s = r.stop_time_s = r.ramp_start_time_s = kNaN;
    r.final_error_rad = kNaN;
    r.settled = false;
    run_move(callback, move, t0, r);
    MoveResult& out = r.moves.back();
    learn(move, out);
    if (!std::isnan(out.fault_time_s) || out.fault_status != Status::Ok) break;
    previous_target = move.target;
    previous_direction = move.direction;
    t0 = r.t_s.back() + ts;
  }
  r.friction_work_j = plant_.y(kFrictionWork);
  r.brake_work_j = plant_.y(kBrakeWork);
  r.cvode = plant_.stats();
  return r;
}

Experiment::MoveSetup Experiment::move_setup(int index, double previous_target,
                                             double previous_direction) const {
  const MoveSequenceParams& q = config_.sequence;
  MoveSetup m;
  m.index = index;
  if (!q.targets_rad.empty()) {
    m.target = q.targets_rad[static_cast<std::size_t>(index)];
  } else {
    const double step = q.step_rad != 0.0 ? q.step_rad : config_.target_rad;
    m.target = config_.target_rad + static_cast<double>(index) * step;
  }
  const double cruise = config_.drive.cruise_speed_rad_s;
  if (index == 0) {
    // As a single move always was: the sign of the target, else of the cruise speed.
    m.direction = m.target != 0.0 ? (m.target > 0.0 ? 1.0 : -1.0) : (cruise >= 0.0 ? 1.0 : -1.0);
  } else {
    const double d = m.target - previous_target;
    m.direction = d != 0.0 ? (d > 0.0 ? 1.0 : -1.0) : previous_direction;
  }
  if (q.cruise_speeds_rad_s.empty())
    m.cruise = index == 0 ? cruise : m.direction * std::abs(cruise);
  else
    m.cruise = m.direction * std::abs(q.cruise_speeds_rad_s[static_cast<std::size_t>(index)]);
  const bool terminal = config_.adaptation.kind == AdaptationKind::Terminal &&
                        config_.controller == ControllerKind::Predictive;
  m.aim = terminal ? terminal_.aimed_target(m.target) : m.target;
  m.predictive = config_.predictive;
  // The identified J and T_L first: the learned braking model's T_b is J·a − T_c ∓ T_L.
  if (identifies_drive() && drive_id_.estimator().updates() > 0) {
    const PredictiveStopParams<double> identified = drive_id_.apply(m.predictive, m.direction);
    if (predstop::validate(identified) == Status::Ok) m.predictive = identified;
  }
  if (config_.adaptation.kind == AdaptationKind::Braking &&
      config_.controller == ControllerKind::Predictive && learner_.stops() > 0)
    m.predictive = learner_.apply(m.predictive, m.direction);
  m.predictive.target = m.aim;
  return m;
}

void Experiment::begin_move(const MoveSetup& move) {
  const double ts = config_.simulation.sample_period_s;
  if (move.index > 0) {
    // Drift, then release the brake and enable the drive at 0 V: the state carries over.
    const MoveSequenceParams& q = config_.sequence;
    PlantParams p = config_.plant;
    p.brake_torque_nm *= std::pow(1.0 - q.brake_fade_per_move, move.index);
    p.load.torque_nm += static_cast<double>(move.index) * q.load_change_nm_per_move;
    p.load.step_torque_nm += static_cast<double>(move.index) * q.load_change_nm_per_move;
    plant_.set_params(p);
    plant_.set_brake_command(0.0);
    plant_.set_voltage(0.0);
  }
  DriveParams drive = config_.drive;
  drive.cruise_speed_rad_s = move.cruise;
  drive_ = SpeedDrive(drive, config_.plant, ts);  // at rest: the ramp restarts from 0
  configure_observer(move.predictive);  // re-initialized from the move's first measurement
  supervision_.reset();  // the brake monitor watches each move's own stop
  DriveAwareStopParams<double> d = drive_aware_params(config_);
  d.stop = move.predictive;
  d.drive.cruise_speed = move.cruise;
  predictive_.configure(move.predictive);
  drive_aware_.configure(d);
  ReactiveStopParams<double> reactive = config_.reactive;
  reactive.target = move.aim;
  reactive_.configure(reactive);
  RampStopParams<double> ramp = config_.ramp;
  ramp.target = move.aim;
  ramp_.configure(ramp);
  blend_.configure(blend_landing_params(config_, move.predictive, move.aim));
  landing_observer_.configure(landing_observer_params(config_, move.predictive));
  PidParams<double> pid = config_.pid;
  pid.target = move.aim;
  pid_.configure(pid);
  learner_.set_brake_share(brake_share_of(move.predictive, move.direction));
  learner_.set_viscous_rate(move.predictive.viscous_coefficient / move.predictive.inertia);
  stop_recorded_ = false;
  stop_motion_saved_ = false;
  rest_angle_sum_ = 0.0;
  rest_angle_count_ = 0;
}

void Experiment::learn(const MoveSetup& move, MoveResult& out) {
  out.belief = braking_model_of(move.predictive, move.direction);
  out.model_inertia_kgm2 = move.predictive.inertia;
  out.model_load_torque_nm = move.predictive.load_torque;
  if (identifies_drive()) {
    out.identified_inertia_kgm2 = drive_id_.inertia();
    out.identified_resisting_torque_nm = drive_id_.resisting_torque();
    out.identified_inertia_std_kgm2 = drive_id_.inertia_std();
    out.identified_resisting_torque_std_nm = drive_id_.resisting_torque_std();
  }
  out.aim_offset_rad = move.aim - move.target;
  const auto report_belief = [&] {  // the learner as it stands after this move
    out.estimate = learner_.model();
    out.estimate_std = learner_.std_dev();
    out.estimate_trend = learner_.trend();
  };
  report_belief();
  if (config_.controller != ControllerKind::Predictive ||
      config_.adaptation.kind == AdaptationKind::Off)
    return;
  const bool usable = out.at_rest && std::isnan(out.fault_time_s) &&
                      out.fault_status == Status::Ok && rest_angle_count_ > 0;
  if (!usable) {
    out.adaptation_status = Status::Fault;  // a fault, or no rest: nothing is learned
    return;
  }
  const double rest = rest_angle_sum_ / static_cast<double>(rest_angle_count_);
  if (config_.adaptation.kind == AdaptationKind::Terminal) {
    out.adaptation_status = terminal_.update(rest, move.target);
    return;
  }
  if (!stop_recorded_) {
    out.adaptation_status = Status::TooFewSamples;
    return;
  }
  // The stop's model as identified by the end of this move (J, T_L): the lagging share of the
  // deceleration and b = B/J follow it, and the drive's motion through the dead time is predicted
  // again with it (a first stop fires on the commissioned model). The observer's θ̂, ω̂ at the
  // command ran on the move's model: by as much as the identification corrected J, they count
  // less (σ × (1 + |ΔJ/J|/kCommandPriorInertiaStep)). Without it a first stop 30 % off in J
  // learned τ_b at 4.8 σ off (rms z over 20 random-speed seeds), widened 2.5× 1.8 σ (4×: 1.2 σ).
  double widen = 1.0;
  if (identifies_drive() && drive_id_.estimator().updates() > 0) {
    const PredictiveStopParams<double> identified = drive_id_.apply(move.predictive, move.direction);
    if (predstop::validate(identified) == Status::Ok) {
      widen += std::abs(identified.inertia - move.predictive.inertia) / identified.inertia /
               kCommandPriorInertiaStep;
      learner_.set_brake_share(brake_share_of(identified, move.direction));
      learner_.set_viscous_rate(identified.viscous_coefficient / identified.inertia);
      double acceleration = 0.0, kick = 0.0;
      if (repredict_drive_motion(identified, move, acceleration, kick))
        (void)learner_.revise_drive_motion(acceleration, kick);
    }
  }
  const BrakingLearnerParams<double>& base = config_.adaptation.learner;
  (void)learner_.set_command_prior_std(base.angle_prior_std * widen, base.speed_prior_std * widen);
  // The rest angle's σ: one sample's over the samples averaged.
  const BrakingLearnerParams<double>& lp = learner_.params();
  learner_.set_measurement_noise(lp.angle_noise_std,
                                 lp.angle_noise_std / std::sqrt(static_cast<double>(rest_angle_count_)));
  out.adaptation_status = learner_.finish_stop(rest);
  report_belief();
}

bool Experiment::repredict_drive_motion(const PredictiveStopParams<double>& identified,
                                        const MoveSetup& move, double& acceleration,
                                        double& kick) const noexcept {
  if (!stop_motion_saved_) return false;
  DriveAwareStopParams<double> d = drive_aware_params(config_);
  d.stop = identified;
  // Far ahead along the move: the stop only predicts (Drive), whatever its braking belief.
  d.stop.target = stop_estimate_.angle + move.direction * 1e3;
  d.drive.cruise_speed = move.cruise;
  DriveAwareStop<double> again;
  if (again.configure(d) != Status::Ok) return false;
  // d̂ = 0: the identified J and load explain what d̂ made up for with the commissioned ones.
  DriveSignals<double> signals = stop_signals_;
  signals.disturbance = 0.0;
  if (again.step(stop_estimate_, signals).kind != CommandKind::Drive) return false;
  const double td = d.stop.dead_time;
  acceleration = (again.onset_speed() - stop_estimate_.speed) / td;
  kick = again.onset_kick();
  return std::isfinite(acceleration) && std::isfinite(kick) && td > 0.0;
}

void Experiment::run_move(const ControllerCallback* callback, const MoveSetup& move, double t0,
                          Result& r) {
  const SimulationParams& sim = config_.simulation;
  const double ts = sim.sample_period_s;
  const auto samples = static_cast<std::size_t>(std::floor(sim.duration_s / ts + 1e-9)) + 1;
  MoveResult mr;
  mr.move = move.index + 1;
  mr.first_sample = r.t_s.size();
  mr.start_time_s = t0;
  mr.start_angle_rad = plant_.y(kAngle);
  mr.target_rad = move.target;
  mr.cruise_speed_rad_s = move.cruise;
  mr.plant_brake_torque_nm = plant_.params().brake_torque_nm;
  mr.plant_load_torque_nm = plant_.params().load.torque_nm;
  const double fault_before = r.fault_time_s;
  r.fault_time_s = kNaN;
  bool brake_fault_first = false;  // the brake monitor's fault is the move's first
  const bool blending = config_.blend.enabled && config_.controller == ControllerKind::Predictive;
  // A blended stop's deceleration is the brake's and the motor's: the learner's model is the
  // brake alone, so it learns from brake-mode stops only.
  const bool learning = config_.adaptation.kind == AdaptationKind::Braking &&
                        config_.controller == ControllerKind::Predictive && !blending;
  const bool identifying = identifies_drive();
  // The drive identification's start (eq. 1): sliding once the motor's torque has reached what
  // holds the shaft (a load that helps the motion makes this late by its share of T̂_resist on a
  // first move, until the identification has seen it).
  bool identification_sliding = false;
  const double breakaway_excess =
      breakaway_torque(config_.current_observer) - config_.current_observer.coulomb_torque;

  const PlantParams& plant = plant_.params();
  const double target = move.target;
  const double direction = move.direction;
  const bool ramp_mode = config_.controller == ControllerKind::Ramp;
  const bool stop_based = config_.controller == ControllerKind::Predictive ||
                          config_.controller == ControllerKind::Reactive || ramp_mode;
  bool armed = !stop_based;
  bool stop_latched = false;
  bool actuated = false;
  bool moved = false;
  // The blend trim's own travel (its torque over the model's J, held over each sample): the
  // brake monitor judges the brake on the measured angle less it, i.e. on the motion the brake
  // alone would give, so that the motor's share never makes a healthy brake look weak.
  struct {
    double angle{0}, speed{0}, acceleration{0};
    void advance(double ts) noexcept {
      angle += speed * ts + 0.5 * acceleration * ts * ts;
      speed += acceleration * ts;
      acceleration = 0.0;
    }
  } trim_travel;
  double rest_since = kNaN;
  double overshoot = 0.0;

  // Eq. 16 on the plant side: the stop reaches bridge and brake τ_d after the fire time.
  auto actuate = [&]() {
    plant_.advance_to(r.actuation_time_s);
    plant_.disable_drive();
    apply(mr.actuation, plant_);  // this stop's τ_b and T_b
    actuated = true;
    supervision_.arm(r.actuation_time_s);
    if (blending) blend_.start(r.actuation_time_s, direction);
  };

  // --- the sampled loop ------------------------------------------------------------------------
  double applied_voltage = kNaN;  // the drive's voltage since the last sample; NaN: bridge off
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = t0 + static_cast<double>(k) * ts;
    if (stop_latched && !actuated && r.actuation_time_s <= t) actuate();
    // While the drive runs, its voltage changes at every sample; afterwards the inputs stay.
    const bool trimming = blending && blend_.landing();  // the motor's trim in effect
    if (trimming) trim_travel.advance(ts);
    plant_.advance_to(t, actuated && !supervision_.motor_braking() && !trimming
                             ? Landing::Interpolated
                             : Landing::Exact);
    const double theta = plant_.y(kAngle);
    const double omega = plant_.y(kSpeed);

    const Measurement meas = measure(t, theta, omega);
    const double current = current_sensor_.measure(plant_.y(kCurrent));
    // A flagged sample latches the observer's fault.
    observer_.update(t, meas.flags == 0 ? meas.angle : kNaN, current, applied_voltage);
    const Estimate<double> est = observer_.estimate();
    const bool fault = observer_.faulted();
    if (blending) {  // the landing's observer: the model's brake as an input (eq. 12)
      const double kt = config_.current_observer.torque_constant;
      landing_observer_.update(t, meas.flags == 0 ? meas.angle : kNaN,
                               current - direction * blend_.brake_torque_at(t) / kt);
    }
    if (identifying && !stop_latched) {  // eq. 1 while the drive drives
      identification_observer_.update(t, meas.flags == 0 ? meas.angle : kNaN);
      const Estimate<double> moving = identification_observer_.estimate();
      const double kt = drive_id_.params().torque_constant;
      // T_resist opposes the direction the drive drives the move in (its speed reference's
      // sign), known from the start: sgn ω̂ would switch on only once the noisy ω̂ clears
      // min_speed, some ms after the breakaway, and the friction of those ms would be learned as
      // inertia (J +4 % noise-free, ±20 % on a first move under sensor noise). Until the motor's
      // torque along the move first reaches what holds the shaft (T̂_resist, the breakaway's
      // excess over T_c, the brake still releasing) it cannot slide: brake and static friction
      // take whatever the motor applies (K_t i = F, α = 0), which K_t i = J α + T_resist says
      // nothing about. Both sides are 0 there, an exact sample of the model, so the filters carry
      // no stuck phase into the sliding one.
      const bool was_sliding = identification_sliding;
      if (!identification_sliding &&
          direction * kt * current >= drive_id_.resisting_torque() + breakaway_excess +
                                          held_brake_torque(move.index, move.predictive, t - t0))
        identification_sliding = true;
      const double sign = identification_sliding ? direction : 0.0;
      const double torque = identification_sliding ? kt * current : 0.0;
      // K_t·i along the current's path inside the sample, not the trapezoid's straight line: at
      // 250 Hz (Ts = 16 τ_e) the current settles at the start of each sample, and the trapezoid's
      // lag of Ts/2 made Ĵ −0.6 % and T̂_resist +1.3 % (the next stops 0.016° long on average).
      torque_filter_.update(t, torque_integral_.add_path(torque, ts, current_path_, !was_sliding));
      sign_filter_.update(t, sign_integral_.add(sign, ts));
      DriveSample<double> sample;
      sample.estimate = moving;
      sample.current = torque_filter_.estimate().acceleration / kt;
      sample.sign_regressor = sign_filter_.estimate().acceleration;
      sample.flags = identification_observer_.faulted() || meas.flags != 0 ? 1 : 0;
      // While stuck, the friction equals the applied torque, not T_resist: the filters carry that
      // into the next samples until the filtered sign has risen (a wide prior would otherwise fit
      // it and the outlier gate then lock the estimate out).
      if (std::abs(sample.sign_regressor) >= kIdentificationSettledSign) drive_id_.update(sample);
    }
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
      mr.actuation = scatter_.draw(r.brake_fire_time_s, direction, plant.brake_torque_nm,
                                   plant_.y(kBrakeWork));
      r.actuation_time_s = r.brake_fire_time_s + mr.actuation.dead_time_s;
      if (r.actuation_time_s <= t) actuate();
      // The learner's braking phase: from the command instant, on the measured angle.
      cutoff_.arm(r.brake_fire_time_s);
      if (learning) {
        // The drive's acceleration through the dead time as the stop predicted it: the drive-aware
        // stop's chord to its onset speed (its closed loop, so that the learner fits the model
        // the stop uses), else the observer's α̂ at the command.
        const double td = move.predictive.dead_time;
        const double chord = config_.predictor == PredictorKind::DriveModel && td > 0.0
                                 ? (drive_aware_.onset_speed() - est.speed) / td
                                 : kNaN;
        const double acceleration = std::isfinite(chord) ? chord
                                    : std::isfinite(est.acceleration) ? est.acceleration
                                                                      : 0.0;
        // ... and the kick of the current's decay it adds at the onset (the paper's stop: none).
        const double kick = std::isfinite(chord) && std::isfinite(drive_aware_.onset_kick())
                                ? drive_aware_.onset_kick()
                                : 0.0;
        stop_recorded_ = learner_.begin_stop(r.brake_fire_time_s,
                                             est.angle + est.speed * (r.brake_fire_time_s - t),
                                             est.speed, acceleration, kick) == Status::Ok;
        if (std::isfinite(chord)) {  // for repredict_drive_motion()
          stop_estimate_ = est;
          stop_signals_.speed_reference = drive_.reference();
          stop_signals_.integral = drive_.integral();
          stop_signals_.current = current;
          stop_motion_saved_ = true;
        }
      }
    }
    // The drive's brake monitor, on its own estimate of the flagged-as-NaN measurement.
    const BrakeCheck<double>& brake =
        supervision_.update(t, meas.flags == 0 ? meas.angle - trim_travel.angle : kNaN);
    if (brake.status == Status::BrakeFault && std::isnan(r.brake_fault_time_s)) {
      r.brake_fault_time_s = t;  // the detecting sample (the monitor dates it by the latency)
      if (std::isnan(r.fault_time_s)) {
        r.fault_time_s = t;
        r.fault_decoder_flags = meas.flags;
        brake_fault_first = true;
      }
    }
    if (stop_recorded_ && t >= r.brake_fire_time_s) {
      learner_.add_sample(t, meas.angle, meas.flags != 0 || fault ? 1 : 0);
      // The bridge's cut-off in the measured current dates the actuation (one dead time for
      // bridge and brake): the learner's τ_d from it, its angle samples for τ_b and a.
      if (config_.adaptation.bridge_cutoff && !cutoff_.detected()) {
        cutoff_.update(t, current);
        if (cutoff_.detected())
          learner_.observe_dead_time(cutoff_.dead_time(), cutoff_.cutoff_std());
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
    } else if (blending && blend_.landing()) {  // the motor trims the landing
      Estimate<double> landing = landing_observer_.estimate();
      if (landing_observer_.faulted() || meas.flags != 0)
        landing.angle = landing.speed = landing.acceleration = kNaN;
      // d̂: what the model (its brake an input) does not explain, e.g. a weaker brake, a larger J.
      const Command<double> trim = blend_.step(landing, landing_observer_.faulted()
                                                            ? kNaN
                                                            : landing_observer_.disturbance());
      if (trim.kind == CommandKind::TorqueReference) {
        const DriveOutput out = drive_.update(trim, landing.speed);
        plant_.set_voltage(out.voltage_v);
        voltage = out.voltage_v;
        trim_travel.acceleration = trim.torque_reference / blend_.params().inertia;
      } else {
        plant_.disable_drive();  // at rest (the brake holds) or a fault: the bridge off
      }
    } else if (plant_.inputs().drive_enabled) {
      plant_.disable_drive();  // motor braking or the landing ended: at rest
    }

    applied_voltage = plant_.inputs().drive_enabled ? voltage : kNaN;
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
      rest_angle_sum_ = 0.0;
      rest_angle_count_ = 0;
    } else if (moved && std::isnan(rest_since)) {
      rest_since = t;
    }
    if (!std::isnan(rest_since) && meas.flags == 0) {
      rest_angle_sum_ += meas.angle;  // what the drive sees of the rest angle
      ++rest_angle_count_;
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
  if (blending && blend_.faulted() && r.fault_status == Status::Ok)
    r.fault_status = blend_.fault_reason();
  if (brake_fault_first) r.fault_status = Status::BrakeFault;
  if (supervision_.check().required_deceleration > 0.0) {
    r.brake_measured_deceleration_rad_s2 = supervision_.check().measured_deceleration;
    r.brake_required_deceleration_rad_s2 = supervision_.check().required_deceleration;
  }
  mr.samples = r.t_s.size() - mr.first_sample;
  mr.command_time_s = r.brake_fire_time_s - t0;
  mr.stop_time_s = r.stop_time_s - t0;
  mr.overshoot_rad = overshoot;
  mr.final_error_rad = r.final_error_rad;
  mr.at_rest = !std::isnan(rest_since);
  mr.fault_time_s = r.fault_time_s;
  mr.fault_status = r.fault_status;
  if (!std::isnan(fault_before)) r.fault_time_s = fault_before;
  r.moves.push_back(mr);
}

}  // namespace predstop::sim
