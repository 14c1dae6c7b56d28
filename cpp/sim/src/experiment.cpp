// The closed-loop experiment engine; see experiment.hpp.
#include "predstop/sim/experiment.hpp"

#include <algorithm>
#include <cmath>
#include <string>

#include "check.hpp"
#include "predstop/sim/magnet_decoding.hpp"

namespace predstop::sim {

namespace {

constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
// The learner's command prior (θ̂, ω̂ σ) widens by 1 per this relative change of J that the move's
// identification made to the model the observer ran on (learn()): 30 % → 2.5× [1]. On the
// mismatch sequences, seeds 1–60 pooled (moves 6–10 p99, constant / random speeds): no widening
// 0.091 / 0.278°, 0.1: 0.100 / 0.238°, 0.2: 0.096 / 0.227° (spring-back fitted, 0.3 mrad).
constexpr double kCommandPriorInertiaStep = 0.2;
// The landing band takes the learned spread of a direction once it rests on this many stops
// (the learner's scatter prior counts as 2): fewer leave it mostly the prior's [stops].
constexpr int kLearnedScatterStops = 5;

ExperimentConfig validated(const ExperimentConfig& config) {
  validate(config);
  return prepared(config);
}

IntegratorOptions integrator_options(const SimulationParams& s) {
  IntegratorOptions o;
  o.rtol = s.rtol;
  o.atol = s.atol;
  o.max_steps = s.max_steps;
  o.voltage_response = s.voltage_response;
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

Experiment::Experiment(const ExperimentConfig& config)
    : config_(validated(config)),
      plant_(config_.plant, integrator_options(config_.simulation)),
      sensor_(config_.sensor, config_.simulation.sample_period_s, config_.simulation.seed),
      current_sensor_(config_.current_sensor, config_.simulation.seed),
      drive_(config_.drive, config_.plant, config_.simulation.sample_period_s) {
  controller_.select(config_);
  supervision_.configure(config_.brake_monitor, brake_expectation(config_));
  scatter_.configure(config_.actuation_scatter, config_.drive.dead_time_s, config_.plant.brake_lag_s);
  // A belief per direction of motion, each from the commissioned model for that direction (a
  // load helps one and resists the other).
  BrakingLearnerParams<double> learner = learner_params(config_, 1.0);
  if (config_.sensor.model == SensorModel::Ideal)
    learner.angle_noise_std = std::max(sample_angle_noise_rad(config_.sensor), 1e-6);
  learner_.configure(learner);  // validated above (both directions) when adaptation uses it
  learner_.set_prior(-1, braking_model_of(config_.predictive, -1.0));
  if (controller_.traits().identifies_drive)
    identification_.configure(drive_identifier_params(config_));  // validated too
  terminal_.configure(config_.adaptation.terminal);
  cutoff_.configure(bridge_cutoff_params(config_));  // validated with the adaptation settings
  current_offset_.configure(CurrentOffsetParams<double>{});  // the defaults: valid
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
  identification_.identifier().reset();
  terminal_.reset();
}

void Experiment::set_adaptation_frozen(bool frozen) noexcept {
  learner_.set_frozen(frozen);
  identification_.identifier().set_frozen(frozen);
  terminal_.set_frozen(frozen);
}

Result Experiment::run() {
  if (controller_.traits().callback)
    throw ConfigError("controller", "'callback' needs a controller function passed to run()");
  return run_loop(nullptr);
}

Result Experiment::run(const ControllerCallback& controller) {
  if (!controller_.traits().callback) {
    throw ConfigError("controller", std::string("a controller function was passed to run() but "
                                                "controller is '") +
                                        controller_name(config_.controller) +
                                        "'; set it to 'callback'");
  }
  if (!controller) throw ConfigError("controller", "the controller function is empty");
  return run_loop(&controller);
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
  if (controller_.traits().identifies_drive) {  // the identified mechanics (the belief's J and T_L)
    current.inertia = belief.inertia;
    current.load_torque = belief.load_torque;
    if (predstop::validate(current) != Status::Ok) current = config_.current_observer;
  }
  observer_.configure(config_.observer_kind, config_.observer, config_.kalman, current);
  // The identification's start (eq. 1): sliding once the motor's torque has reached what holds
  // the shaft (a load that helps the motion makes this late by its share of T̂_resist on a first
  // move, until the identification has seen it).
  identification_.begin_move(
      identification_observer_params(config_),
      config_.drive_model.inductance / config_.drive_model.resistance,
      config_.simulation.sample_period_s,
      breakaway_torque(config_.current_observer) - config_.current_observer.coulomb_torque);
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
  calibrate_current_offset();
  scatter_.reset(sim.seed);
  if (magnet_) {
    magnet_->reset(sim.seed);
    decoder_.configure(decoder_params_);  // validated at construction; resets the unwrapping
  }

  controller_.set_callback(callback);
  double previous_target = 0.0;
  double previous_direction = 0.0;
  double t0 = 0.0;
  for (int m = 0; m < moves; ++m) {
    const MoveSetup move = move_setup(m, previous_target, previous_direction);
    begin_move(move);
    // The last move's scalars only: each move latches its own stop.
    r.brake_fire_time_s = r.actuation_time_s = r.stop_time_s = r.ramp_start_time_s = kNaN;
    r.final_error_rad = r.predicted_error_std_rad = kNaN;
    r.settled = false;
    run_move(move, t0, r);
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
  const ControllerTraits& traits = controller_.traits();
  m.aim = traits.corrects_terminal ? terminal_.aimed_target(m.target) : m.target;
  m.predictive = config_.predictive;
  // The identified J and T_L first: the learned braking model's T_b is J·a − T_c ∓ T_L.
  const DriveIdentifier<double>& id = identification_.identifier();
  if (traits.identifies_drive && id.estimator().updates() > 0) {
    const PredictiveStopParams<double> identified = id.apply(m.predictive, m.direction);
    if (predstop::validate(identified) == Status::Ok) m.predictive = identified;
  }
  if (traits.learns_braking && learner_.stops(m.direction < 0.0 ? -1 : 1) > 0)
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
  // The brake monitor watches each move's own stop, expecting the move's belief.
  supervision_.set_expectation(brake_expectation(config_, move.predictive, move.direction));
  supervision_.reset();
  ControllerSettings s;
  s.predictive = move.predictive;
  blend_.configure(blend_landing_params(config_, move.predictive, move.aim),
                   landing_observer_params(config_, move.predictive),
                   config_.current_observer.torque_constant,
                   std::pow(sample_angle_noise_rad(config_.sensor), 2),
                   current_sample_noise_a(config_.current_sensor));
  creep_speed_ = automatic_creep_speed(move);
  trim_move_ = controller_.traits().blends && !(creep_speed_ > 0.0);
  if (creep_speed_ > 0.0) s.predictive.creep_speed = creep_speed_;
  else creep_speed_ = move.predictive.creep_speed;
  s.drive_aware = drive_aware_params(config_);
  s.drive_aware.stop = s.predictive;
  s.drive_aware.drive.cruise_speed = move.cruise;
  s.reactive = config_.reactive;
  s.reactive.target = move.aim;
  s.ramp = config_.ramp;
  s.ramp.target = move.aim;
  s.pid = config_.pid;
  s.pid.target = move.aim;
  controller_.configure(s);
  loop_.begin(controller_.traits().stop_based, move.direction, config_.drive.stop_arm_speed_rad_s,
              config_.drive.dead_time_s);
  learner_.set_brake_share(brake_share_of(move.predictive, move.direction));
  learner_.set_viscous_rate(move.predictive.viscous_coefficient / move.predictive.inertia);
  stop_recorded_ = false;
  stop_motion_saved_ = false;
  predicted_error_std_ = kNaN;
  landing_ = LandingKind::None;
  brake_landing_std_ = kNaN;
  landing_fits_ = false;
  rest_angle_sum_ = 0.0;
  rest_angle_count_ = 0;
}

void Experiment::learn(const MoveSetup& move, MoveResult& out) {
  out.belief = braking_model_of(move.predictive, move.direction);
  out.model_inertia_kgm2 = move.predictive.inertia;
  out.model_load_torque_nm = move.predictive.load_torque;
  const ControllerTraits& traits = controller_.traits();
  const DriveIdentifier<double>& id = identification_.identifier();
  if (traits.identifies_drive) {
    out.identified_inertia_kgm2 = id.inertia();
    out.identified_resisting_torque_nm = id.resisting_torque();
    out.identified_inertia_std_kgm2 = id.inertia_std();
    out.identified_resisting_torque_std_nm = id.resisting_torque_std();
  }
  out.aim_offset_rad = move.aim - move.target;
  const int direction = move.direction < 0.0 ? -1 : 1;
  const auto report_belief = [&] {  // the learner as it stands after this move, its direction
    out.estimate = learner_.model(direction);
    out.estimate_std = learner_.std_dev(direction);
    out.estimate_trend = learner_.trend(direction);
  };
  report_belief();
  if (!traits.adapts) return;
  const bool usable = out.at_rest && std::isnan(out.fault_time_s) &&
                      out.fault_status == Status::Ok && rest_angle_count_ > 0;
  if (!usable) {
    out.adaptation_status = Status::Fault;  // a fault, or no rest: nothing is learned
    return;
  }
  const double rest = rest_angle_sum_ / static_cast<double>(rest_angle_count_);
  if (traits.corrects_terminal) {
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
  if (traits.identifies_drive && id.estimator().updates() > 0) {
    const PredictiveStopParams<double> identified = id.apply(move.predictive, move.direction);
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
  // A creep's drop is not the cruise this re-prediction starts from: the stop's own chord stays.
  if (!stop_motion_saved_ || creep_speed_ > 0.0) return false;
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

MoveResult Experiment::move_result(const MoveSetup& move, double t0, const Result& r) const {
  MoveResult mr;
  mr.move = move.index + 1;
  mr.first_sample = r.t_s.size();
  mr.start_time_s = t0;
  mr.start_angle_rad = plant_.y(kAngle);
  mr.target_rad = move.target;
  mr.cruise_speed_rad_s = move.cruise;
  mr.plant_brake_torque_nm = plant_.params().brake_torque_nm;
  mr.plant_load_torque_nm = plant_.params().load.torque_nm;
  return mr;
}

void Experiment::actuate(const MoveSetup& move, double actuation_time) {
  plant_.advance_to(actuation_time);
  plant_.disable_drive();
  apply(actuation_, plant_);  // this stop's τ_b and T_b
  loop_.set_actuated();
  supervision_.arm(actuation_time);
  if (trims()) blend_.start(actuation_time, move.direction, brake_landing_std_);
}

double Experiment::predicted_error_std(const MoveSetup& move,
                                       const Estimate<double>& est) const noexcept {
  LandingSensitivity<double> s;
  if (observer_.faulted() || controller_.fault_reason() != Status::Ok ||
      !controller_.landing_sensitivity(est, s))
    return kNaN;
  LandingUncertainty<double> u;
  // (a) the estimate (θ̂, ω̂): the Kalman filter's covariance, or the fixed-gain observer's under
  // the sensor's white angle noise (one sample's σ: noise and quantization)
  u.estimate = estimate_covariance();
  // (b) the braking model: once the learner has set it, its posterior; the commissioned model
  // before (its own uncertainty is what the commissioned scatter states, below). The drive-aware
  // stop carries the current observer's d̂ through the dead time: an acceleration the model does
  // not explain, taken as uncertain by its own size.
  const ControllerTraits& traits = controller_.traits();
  const int direction = move.direction < 0.0 ? -1 : 1;
  const bool learned = traits.learns_braking && learner_.stops(direction) > 0;
  if (learned) u.model = learner_.covariance(direction);
  if (traits.drive_aware) u.disturbance_std = std::abs(observer_.disturbance());
  // (c) the stop-to-stop scatter of the actuation: once this direction's spread rests on more
  // stops than its prior counts as, the learned one (its delay τ_d + (a_b/a)·τ_b includes the
  // lag's share); before, the one the controller believes, σ_a/a from the torque's through the
  // brake's share of the deceleration, T_b/(T_b + T_c ± T_L).
  u.spread = actuation_spread(move);
  return landing_error_std(s, u);
}

EstimateCovariance<double> Experiment::estimate_covariance() const noexcept {
  const double noise = sample_angle_noise_rad(config_.sensor);
  return observer_.covariance(noise * noise);
}

ActuationSpread<double> Experiment::actuation_spread(const MoveSetup& move) const noexcept {
  const int direction = move.direction < 0.0 ? -1 : 1;
  const bool learned = controller_.traits().learns_braking && learner_.stops(direction) > 0;
  const BrakingScatter<double> spread = learner_.scatter(direction);
  ActuationSpread<double> out;
  if (learned && spread.stops >= kLearnedScatterStops) {
    out.dead_time_std = spread.dead_time_std;
    out.deceleration_rel_std = spread.deceleration_rel_std;
    out.brake_lag_std = 0.0;
  } else {
    const ControllerBelief& b = config_.belief;
    out.dead_time_std = b.dead_time_std_s;
    out.deceleration_rel_std = b.brake_torque_std * brake_share_of(move.predictive, move.direction);
    out.brake_lag_std = b.brake_lag_std_s;
  }
  return out;
}

double Experiment::automatic_creep_speed(const MoveSetup& move) const noexcept {
  const LandingParams& want = config_.landing;
  if (!want.automatic || config_.controller != ControllerKind::Predictive)
    return 0.0;  // no choice to make
  // A drive that can trim: the trim, where its own band σ_t (its last decision's noise,
  // blend_landing.hpp) fits; else a creep, if one fits (on `field` at 250 Hz 2.576·σ_t is 0.25°).
  const bool can_trim = controller_.traits().blends;
  if (can_trim && kToleranceBandZ * blend_.landing_std() <= want.tolerance_rad) return 0.0;
  // The band at a settled creep ω (landing_band.hpp): the estimate's share at the sensitivities
  // (1, τ_d) of a slow stop, the scatter's at ω; the highest ω that fits, if it is below the
  // move's cruise (else the brake alone fits: no creep). Nothing fits: the slowest creep the stop
  // takes, twice its rest speed (best effort; the command's band says it does not fit).
  const EstimateCovariance<double> p = estimate_covariance();
  const double td = move.predictive.dead_time;
  const double floor2 = p.angle + 2.0 * td * p.angle_speed + td * td * p.speed;
  const double floor = std::sqrt(std::max(floor2, 0.0));
  const double deceleration = braking_model_of(move.predictive, move.direction).deceleration;
  const double cruise = std::abs(move.cruise);
  const double fit =
      creep_speed_for(want.tolerance_rad, kToleranceBandZ, floor, actuation_spread(move),
                      deceleration, brake_share_of(move.predictive, move.direction), cruise);
  if (!(fit < cruise)) return 0.0;
  const double slowest = 2.0 * move.predictive.rest_speed;
  if (can_trim && !(fit > slowest)) return 0.0;  // no creep fits either: the trim, as it can
  return fit > slowest ? fit : std::min(slowest, cruise);
}

void Experiment::choose_landing() noexcept {
  if (config_.controller != ControllerKind::Predictive) return;  // no landing of the stop's own
  const LandingParams& want = config_.landing;
  // The brake alone fits when its 99 % band does (NaN, e.g. after a fault: it does not).
  const bool brake_fits = kToleranceBandZ * brake_landing_std_ <= want.tolerance_rad;
  if (!trim_move_)  // the brake, from the cruise or from a creep it dropped to
    landing_ = controller_.creep_speed() > 0.0 ? LandingKind::Creep : LandingKind::Brake;
  else if (!want.automatic)
    landing_ = LandingKind::Blend;
  else
    landing_ = brake_fits ? LandingKind::Brake : LandingKind::Blend;
  if (!(want.tolerance_rad > 0.0)) return;
  if (landing_ != LandingKind::Blend) {  // the brake, from the cruise or from the creep
    landing_fits_ = brake_fits;
  } else {  // the trim closes the loop on the shaft's angle: what is left is its own σ_t
    landing_fits_ = kToleranceBandZ * blend_.landing_std() <= want.tolerance_rad;
  }
}

void Experiment::record_stop(const MoveSetup& move, const Estimate<double>& est, double t,
                             double current, Result& r) {
  brake_landing_std_ = predicted_error_std(move, est);
  choose_landing();
  predicted_error_std_ = trims() ? kNaN : brake_landing_std_;  // the trim's landing: no band
  r.predicted_error_std_rad = predicted_error_std_;
  r.brake_fire_time_s = loop_.fire_time();
  actuation_ = scatter_.draw(r.brake_fire_time_s, move.direction, plant_.params().brake_torque_nm,
                             plant_.y(kBrakeWork));
  loop_.set_dead_time(actuation_.dead_time_s);  // this stop's τ_d
  r.actuation_time_s = loop_.actuation_time();
  if (loop_.due(t)) actuate(move, r.actuation_time_s);
  // The learner's braking phase: from the command instant, on the measured angle.
  cutoff_.arm(r.brake_fire_time_s);
  // A blended stop's deceleration is the brake's and the motor's: the learner's model is the
  // brake alone, so it learns from brake-mode stops only.
  const ControllerTraits& traits = controller_.traits();
  if (!traits.learns_braking || trims()) return;
  // The drive's acceleration through the dead time as the stop predicted it: the drive-aware
  // stop's chord to its onset speed (its closed loop, so that the learner fits the model the
  // stop uses), else the observer's α̂ at the command.
  const double td = move.predictive.dead_time;
  const double chord = traits.drive_aware && td > 0.0
                           ? (controller_.onset_speed() - est.speed) / td
                           : kNaN;
  const double acceleration = std::isfinite(chord) ? chord
                              : std::isfinite(est.acceleration) ? est.acceleration
                                                                : 0.0;
  // ... and the kick of the current's decay it adds at the onset (the paper's stop: none).
  const double kick = std::isfinite(chord) && std::isfinite(controller_.onset_kick())
                          ? controller_.onset_kick()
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

void Experiment::calibrate_current_offset() {
  current_offset_.reset();
  const double seconds = config_.current_sensor.calibration_s;
  if (!(seconds > 0.0)) return;
  const auto samples =
      static_cast<std::size_t>(std::floor(seconds / config_.simulation.sample_period_s + 1e-9));
  for (std::size_t k = 0; k < samples; ++k)
    current_offset_.update(current_sensor_.measure(plant_.y(kCurrent)), false);
}

double Experiment::drive_current(double measured, bool bridge_on) noexcept {
  if (!(config_.current_sensor.calibration_s > 0.0)) return measured;
  const double current = current_offset_.corrected(measured);
  current_offset_.update(measured, bridge_on);
  return current;
}

void Experiment::record_braking(double t, const Measurement& meas, bool fault, double current,
                                Result& r) {
  if (!stop_recorded_ || t < r.brake_fire_time_s) return;
  learner_.add_sample(t, meas.angle, meas.flags != 0 || fault ? 1 : 0);
  // The bridge's cut-off in the measured current dates the actuation (one dead time for bridge
  // and brake): the learner's τ_d from it, its angle samples for τ_b and a.
  if (config_.adaptation.bridge_cutoff && !cutoff_.detected()) {
    cutoff_.update(t, current);
    if (cutoff_.detected()) learner_.observe_dead_time(cutoff_.dead_time(), cutoff_.cutoff_std());
  }
}

Experiment::Applied Experiment::drive_sample(const Command<double>& cmd,
                                             const Estimate<double>& est, double omega,
                                             const Measurement& meas, double t, Result& r) {
  Applied a{plant_.params().back_emf_v_s_per_rad * omega, kNaN};  // disabled bridge
  if (!loop_.actuated()) {
    const DriveOutput out = drive_.update(cmd, est.speed);
    plant_.set_voltage(out.voltage_v);
    a = {out.voltage_v, out.speed_reference_rad_s};
  } else if (supervision_.motor_braking()) {  // the bridge back on, torque against the motion
    Command<double> torque;
    torque.kind = CommandKind::TorqueReference;
    torque.torque_reference = supervision_.motor_torque_nm();
    const DriveOutput out = drive_.update(torque, supervision_.speed());
    plant_.set_voltage(out.voltage_v);
    a.voltage = out.voltage_v;
    if (std::isnan(r.motor_braking_time_s)) r.motor_braking_time_s = t;
  } else if (trims() && blend_.landing()) {  // the motor trims the landing
    const BlendTrim::Trim trim = blend_.step(meas.flags != 0);
    if (trim.command.kind == CommandKind::TorqueReference) {
      const DriveOutput out = drive_.update(trim.command, trim.speed);
      plant_.set_voltage(out.voltage_v);
      a.voltage = out.voltage_v;
    } else {
      plant_.disable_drive();  // at rest (the brake holds) or a fault: the bridge off
    }
  } else if (plant_.inputs().drive_enabled) {
    plant_.disable_drive();  // motor braking or the landing ended: at rest
  }
  return a;
}

void Experiment::append_row(Result& r, double t, double theta, double omega,
                            const Measurement& meas, const Estimate<double>& est, double current,
                            const StopStep& step, const Applied& applied) {
  r.t_s.push_back(t);
  r.theta_rad.push_back(theta);
  r.omega_rad_s.push_back(omega);
  r.current_a.push_back(plant_.y(kCurrent));
  r.brake_torque_nm.push_back(plant_.y(kBrakeLevel) * plant_.y(kBrakeBristle));
  r.voltage_v.push_back(applied.voltage);
  r.theta_meas_rad.push_back(meas.angle);
  r.theta_est_rad.push_back(est.angle);
  r.omega_est_rad_s.push_back(est.speed);
  r.current_meas_a.push_back(current);
  r.fire_time_s.push_back(step.stop ? step.command.fire_time : kNaN);
  r.speed_reference_rad_s.push_back(applied.reference);
  r.phase.push_back(static_cast<std::uint8_t>(step.phase));
  r.command_kind.push_back(static_cast<std::uint8_t>(step.command.kind));
  r.decoder_flags.push_back(meas.flags);
}

bool Experiment::watch_rest(MoveState& state, double t, double theta, double omega, double target,
                            double direction, const Measurement& meas) noexcept {
  const double past = direction * (theta - target);
  if (past > state.overshoot) state.overshoot = past;
  if (std::abs(omega) > config_.simulation.rest_speed_rad_s) {
    state.moved = true;
    state.rest_since = kNaN;
    rest_angle_sum_ = 0.0;
    rest_angle_count_ = 0;
  } else if (state.moved && std::isnan(state.rest_since)) {
    state.rest_since = t;
  }
  if (!std::isnan(state.rest_since) && meas.flags == 0) {
    rest_angle_sum_ += meas.angle;  // what the drive sees of the rest angle
    ++rest_angle_count_;
  }
  return state.moved && !std::isnan(state.rest_since) &&
         t - state.rest_since >= config_.simulation.settle_time_s;
}

void Experiment::finish_move(const MoveSetup& move, const MoveState& state, double t0,
                             double fault_before, MoveResult mr, Result& r) {
  r.overshoot_rad = state.overshoot;
  if (!std::isnan(state.rest_since)) {
    r.stop_time_s = state.rest_since;
    r.final_error_rad = plant_.y(kAngle) - move.target;
  }
  r.fault_status = controller_.fault_reason();
  if (trims() && blend_.faulted() && r.fault_status == Status::Ok)
    r.fault_status = blend_.fault_reason();
  if (state.brake_fault_first) r.fault_status = Status::BrakeFault;
  if (supervision_.check().required_deceleration > 0.0) {
    r.brake_measured_deceleration_rad_s2 = supervision_.check().measured_deceleration;
    r.brake_required_deceleration_rad_s2 = supervision_.check().required_deceleration;
  }
  mr.samples = r.t_s.size() - mr.first_sample;
  mr.command_time_s = r.brake_fire_time_s - t0;
  mr.predicted_error_std_rad = predicted_error_std_;
  mr.landing = landing_;
  mr.brake_landing_std_rad = brake_landing_std_;
  mr.trim_landing_std_rad = controller_.traits().blends ? blend_.landing_std() : kNaN;
  mr.landing_fits = landing_fits_;
  mr.stop_time_s = r.stop_time_s - t0;
  mr.creep_speed_rad_s = controller_.creep_speed();
  mr.creep_settled = controller_.creep_settled();
  mr.overshoot_rad = state.overshoot;
  mr.final_error_rad = r.final_error_rad;
  mr.at_rest = !std::isnan(state.rest_since);
  mr.fault_time_s = r.fault_time_s;
  mr.fault_status = r.fault_status;
  mr.brake_suspect_time_s = state.brake_suspect_time;
  if (state.brake_fault_first || supervision_.brake_fault()) mr.brake_fault_time_s = r.brake_fault_time_s;
  if (loop_.latched()) mr.actuation = actuation_;
  if (!std::isnan(fault_before)) r.fault_time_s = fault_before;
  r.moves.push_back(mr);
}

void Experiment::run_move(const MoveSetup& move, double t0, Result& r) {
  const double ts = config_.simulation.sample_period_s;
  const auto samples =
      static_cast<std::size_t>(std::floor(config_.simulation.duration_s / ts + 1e-9)) + 1;
  const MoveResult mr = move_result(move, t0, r);
  const double fault_before = r.fault_time_s;
  r.fault_time_s = kNaN;
  const ControllerTraits& traits = controller_.traits();
  MoveState state{kNaN, 0.0, false, false, kNaN};
  double applied_voltage = kNaN;  // the drive's voltage since the last sample; NaN: bridge off
  // Per sample, in this order: actuate a due stop, plant, sensors, observers, identification,
  // the stop loop (arm → step → latch), brake monitor, learner, drive, log, rest.
  for (std::size_t k = 0; k < samples; ++k) {
    const double t = t0 + static_cast<double>(k) * ts;
    if (loop_.due(t)) actuate(move, r.actuation_time_s);
    // While the drive runs, its voltage changes at every sample; afterwards the inputs stay.
    const bool trimming = trims() && blend_.landing();  // the motor's trim in effect
    if (trimming) blend_.advance(ts);
    plant_.advance_to(t, loop_.actuated() && !supervision_.motor_braking() && !trimming
                             ? Landing::Interpolated
                             : Landing::Exact);
    const double theta = plant_.y(kAngle);
    const double omega = plant_.y(kSpeed);

    const Measurement meas = measure(t, theta, omega);
    const double angle = meas.flags == 0 ? meas.angle : kNaN;  // a flagged sample: NaN
    const double current = drive_current(current_sensor_.measure(plant_.y(kCurrent)),
                                         !std::isnan(applied_voltage));
    // A flagged sample latches the observer's fault.
    observer_.update(t, angle, current, applied_voltage);
    const Estimate<double> est = observer_.estimate();
    const bool fault = observer_.faulted();
    if (traits.blends) blend_.observe(t, angle, current, move.direction);
    if (traits.identifies_drive && !loop_.latched())  // eq. 1 while the drive drives
      identification_.update(t, angle, meas.flags != 0, current, move.direction,
                             held_brake_torque(move.index, move.predictive, t - t0));
    const StopStep step =
        loop_.step(controller_, t, est, fault, drive_signals(drive_, current, observer_));
    if (traits.ramp && step.command.kind == CommandKind::SpeedReference &&
        std::isnan(r.ramp_start_time_s))
      r.ramp_start_time_s = t;
    if (step.latched_now) record_stop(move, est, t, current, r);
    // The drive's brake monitor, on its own estimate of the flagged-as-NaN measurement.
    const BrakeCheck<double>& brake =
        supervision_.update(t, meas.flags == 0 ? meas.angle - blend_.travel() : kNaN, current);
    if (brake.suspected && std::isnan(state.brake_suspect_time)) {
      state.brake_suspect_time = t;  // the suspecting sample: no fault
      if (std::isnan(r.brake_suspect_time_s)) r.brake_suspect_time_s = t;
    }
    if (brake.status == Status::BrakeFault && std::isnan(r.brake_fault_time_s)) {
      r.brake_fault_time_s = t;  // the detecting sample (the monitor dates it by the latency)
      if (std::isnan(r.fault_time_s)) {
        r.fault_time_s = t;
        r.fault_decoder_flags = meas.flags;
        state.brake_fault_first = true;
      }
    }
    record_braking(t, meas, fault, current, r);
    const Applied applied = drive_sample(step.command, est, omega, meas, t, r);
    applied_voltage = plant_.inputs().drive_enabled ? applied.voltage : kNaN;
    append_row(r, t, theta, omega, meas, est, current, step, applied);
    if (std::isnan(r.fault_time_s) && (fault || step.phase == StopPhase::Fault)) {
      r.fault_time_s = t;
      r.fault_decoder_flags = meas.flags;
    }
    if (watch_rest(state, t, theta, omega, move.target, move.direction, meas)) {
      r.settled = true;
      break;
    }
  }
  finish_move(move, state, t0, fault_before, mr, r);
}

}  // namespace predstop::sim
