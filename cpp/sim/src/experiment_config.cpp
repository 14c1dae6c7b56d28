// The experiment configuration: validation and the parameters derived from it; see
// experiment_config.hpp.
#include "predstop/sim/experiment_config.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "check.hpp"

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

constexpr double kMaxSamples = 1e7;  // a run's buffers stay below ~1 GB

// "<prefix>.<field>: …" for a core configure status (the core message starts with the field).
[[noreturn]] void fail_core(const std::string& prefix, Status s) { throw ConfigError(prefix, s); }

// The same for a component whose model comes from the belief: a model field's rule (one that
// joins several fields, e.g. a load the brake cannot hold) names the belief field behind it.
[[noreturn]] void fail_model(const std::string& prefix, Status s) {
  if (const std::string field = belief_field(status_field(s)); !field.empty())
    throw ConfigError(field, status_reason(s));
  fail_core(prefix, s);
}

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



constexpr int kMaxMoves = 100000;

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


}  // namespace

int move_count(const MoveSequenceParams& q) noexcept {
  return q.targets_rad.empty() ? q.moves : static_cast<int>(q.targets_rad.size());
}

ExperimentConfig prepared(const ExperimentConfig& c) {
  ExperimentConfig out = c;
  apply_belief(c.belief, out.predictive);
  apply_belief(c.belief, out.current_observer);
  apply_belief(c.belief, out.drive_model);
  apply_belief(c.belief, out.ramp);
  const double ts = c.simulation.sample_period_s;
  out.observer.sample_period = ts;
  out.current_observer.sample_period = ts;
  out.predictive.target = c.target_rad;
  out.predictive.sample_period = ts;
  // The drive knows its own settings: the drive-aware stop's loop model takes them from it.
  out.drive_model.cruise_speed = c.drive.cruise_speed_rad_s;
  out.drive_model.start_acceleration = c.drive.start_acceleration_rad_s2;
  // A creep's drop at the rate of the drive's own start ramp, which it is tuned to follow.
  out.predictive.creep_deceleration = c.drive.start_acceleration_rad_s2;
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

BrakeExpectation brake_expectation(const ExperimentConfig& c, const PredictiveStopParams<double>& b,
                                   double direction) noexcept {
  BrakeExpectation e;
  // T_L > 0 opposes motion along +θ: it helps the brake when moving that way.
  e.deceleration_rad_s2 =
      (b.brake_torque + b.coulomb_torque + direction * b.load_torque) / b.inertia;
  e.coast_deceleration_rad_s2 = (b.coulomb_torque + direction * b.load_torque) / b.inertia;
  e.brake_lag_s = b.brake_lag;
  e.sample_period_s = c.simulation.sample_period_s;
  e.latency_s = c.observer.latency;
  e.angle_noise_rad = sample_angle_noise_rad(c.sensor);
  // The healthy brake's stop-to-stop spread the controller believes (its asymmetry included).
  e.deceleration_std_rad_s2 = b.brake_torque / b.inertia * c.belief.brake_torque_std;
  e.brake_lag_std_s = c.belief.brake_lag_std_s;
  e.inertia_kgm2 = b.inertia;
  e.torque_constant_nm_per_a = c.belief.torque_constant_nm_per_a;
  e.current_time_constant_s = c.belief.inductance_h / c.belief.resistance_ohm;
  return e;
}

BrakeExpectation brake_expectation(const ExperimentConfig& c) noexcept {
  const double direction = c.target_rad != 0.0 ? (c.target_rad > 0.0 ? 1.0 : -1.0)
                                               : (c.drive.cruise_speed_rad_s >= 0.0 ? 1.0 : -1.0);
  PredictiveStopParams<double> belief = c.predictive;
  apply_belief(c.belief, belief);
  return brake_expectation(c, belief, direction);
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
  p.sample_period = c.simulation.sample_period_s;
  return p;
}

//! σ of one measured current sample: white noise and quantization (q²/12), at least 0.1 mA [A].
double current_sample_noise_a(const CurrentSensorParams& cs) noexcept {
  const double q = cs.adc_bits > 0 ? 2.0 * cs.full_scale_a / std::ldexp(1.0, cs.adc_bits) : 0.0;
  return std::max(std::sqrt(cs.white_noise_rms_a * cs.white_noise_rms_a + q * q / 12.0), 1e-4);
}

BridgeCutoffParams<double> bridge_cutoff_params(const ExperimentConfig& c) noexcept {
  BridgeCutoffParams<double> p;
  p.electrical_time_constant = c.belief.inductance_h / c.belief.resistance_ohm;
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
  const ControllerBelief& m = c.belief;
  const double scale = p.inertia_prior > 0.0 ? m.inertia_kgm2 / p.inertia_prior : 1.0;
  p.inertia_prior = m.inertia_kgm2;
  p.inertia_prior_std *= scale;
  p.inertia_min *= scale;
  p.inertia_max *= scale;
  const double direction = c.target_rad < 0.0 ? -1.0 : 1.0;
  const double resisting = m.coulomb_torque_nm +
                           m.viscous_nm_s_per_rad * std::abs(c.drive.cruise_speed_rad_s) +
                           direction * m.load_torque_nm;
  p.resisting_prior = std::clamp(resisting, p.resisting_min, p.resisting_max);
  p.torque_constant = m.torque_constant_nm_per_a;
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
  validate(config.belief);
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
        fail_model("current_observer", s);
      break;
    default:
      throw ConfigError("observer_kind", "unknown observer kind");
  }
  switch (c.controller) {
    case ControllerKind::Predictive:
      if (const Status s = predstop::validate(c.predictive); s != Status::Ok)
        fail_model("predictive", s);
      if (c.predictor == PredictorKind::DriveModel) {
        DriveAwareStopParams<double> d = drive_aware_params(c);
        if (const Status s = predstop::validate(d); s != Status::Ok) fail_model("drive_model", s);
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
      if (const Status s = predstop::validate(c.ramp); s != Status::Ok) fail_model("ramp", s);
      break;
    case ControllerKind::Callback:
      break;
    default:
      throw ConfigError("controller", "unknown controller kind");
  }
  validate(c.brake_monitor, brake_expectation(c));
  check::non_negative(c.landing.tolerance_rad, "landing", "tolerance_rad", "rad");
  if (c.landing.automatic && !(c.landing.tolerance_rad > 0.0))
    check::fail("landing", "tolerance_rad", "must be > 0 in mode auto (the landing it chooses must fit it)");
  if (c.controller == ControllerKind::Predictive && c.blend.enabled && !c.landing.can_trim)
    check::fail("landing", "can_trim",
                "must be true for mode blend (the motor trims the landing while the brake acts)");
  if (c.controller == ControllerKind::Predictive && c.blend.enabled) {
    if (const Status s = predstop::validate(blend_landing_params(c, c.predictive, c.target_rad));
        s != Status::Ok)
      fail_core("blend", s);
    check::positive(c.blend.observer_bandwidth_rad_s, "blend", "observer_bandwidth_rad_s", "rad/s");
    if (const Status s = predstop::validate(landing_observer_params(c, c.predictive)); s != Status::Ok)
      fail_core("blend.observer", s);
  }
  if (c.controller == ControllerKind::Predictive && c.adaptation.kind == AdaptationKind::Braking) {
    for (const double dir : {1.0, -1.0})  // the prior (the belief) inside the learner's band
      if (const Status s = predstop::validate(learner_params(c, dir)); s != Status::Ok)
        fail_core("adaptation.learner", s);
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

BrakingLearnerParams<double> learner_params(const ExperimentConfig& c, double direction) noexcept {
  // A spread prior of a brake that repeats itself stays this small, so that the spread is what
  // the stops show (a fade is then followed, not taken for scatter) [s], [1].
  constexpr double kDelaySpreadFloor = 1e-6;
  constexpr double kDecelerationSpreadFloor = 1e-4;
  BrakingLearnerParams<double> l = c.adaptation.learner;
  l.prior = braking_model_of(c.predictive, direction);
  const double share = brake_share_of(c.predictive, direction);
  const ControllerBelief& b = c.belief;
  l.scatter_prior.dead_time_std =
      std::max(std::hypot(b.dead_time_std_s, share * b.brake_lag_std_s), kDelaySpreadFloor);
  l.scatter_prior.deceleration_rel_std = std::max(share * b.brake_torque_std, kDecelerationSpreadFloor);
  return l;
}

DriveAwareStopParams<double> drive_aware_params(const ExperimentConfig& c) noexcept {
  DriveAwareStopParams<double> d;
  d.stop = c.predictive;
  d.drive = c.drive_model;
  d.horizon = c.prediction_horizon_s;
  d.average_delay = c.fire_time_average_delay_s;
  return d;
}

}  // namespace predstop::sim
