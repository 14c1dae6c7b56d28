#pragma once
//! \file experiment_config.hpp
//! What the experiment engine (experiment.hpp) and the replay (replay.hpp) are configured with:
//! the controller, predictor, observer and adaptation kinds, the per-section parameters with the
//! reference scenario `paper` as their defaults (paper.hpp), the configuration's validation and
//! the parameters of each component derived from it.
//! The experiment owns the move's target and the sample period: prepared() copies target_rad and
//! simulation.sample_period_s into the controller and observer parameters (their own
//! target/sample_period fields are ignored).

#include <cstdint>
#include <string>
#include <vector>

#include "predstop/adaptation.hpp"
#include "predstop/blend_landing.hpp"
#include "predstop/bridge_cutoff.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/drive_model.hpp"
#include "predstop/identification.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/observer.hpp"
#include "predstop/pid.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/ramp_stop.hpp"
#include "predstop/reactive_stop.hpp"
#include "predstop/sim/actuation_scatter.hpp"
#include "predstop/sim/brake_supervision.hpp"
#include "predstop/sim/controller_belief.hpp"
#include "predstop/sim/current_sensor.hpp"
#include "predstop/sim/drive.hpp"
#include "predstop/sim/paper.hpp"
#include "predstop/sim/plant.hpp"
#include "predstop/sim/selected_observer.hpp"
#include "predstop/sim/sensor.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

enum class ControllerKind : std::uint8_t {
  Predictive = 0,  //!< PredictiveStop (eq. 12–16)
  Reactive,        //!< ReactiveStop (Fig. 1)
  Pid,             //!< Pid → speed reference
  Callback,        //!< a user function Estimate → Command passed to Experiment::run
  Ramp,            //!< RampStop (Fig. 2–3): speed ramp to zero at θ_ref, then the brake holds
};

//! Name of a controller kind ("predictive", "reactive", "pid", "callback", "ramp").
const char* controller_name(ControllerKind kind) noexcept;

//! How the predictive stop predicts the motion until the brake acts.
enum class PredictorKind : std::uint8_t {
  ConstantSpeed = 0,  //!< PredictiveStop: the paper's eq. 15–16 (θ, ω and optionally ε)
  DriveModel,         //!< DriveAwareStop: the drive's own loop through the dead time
};

//! Name of a predictor kind ("constant_speed", "drive").
const char* predictor_name(PredictorKind kind) noexcept;

//! Name of an observer kind ("tracking", "kalman").
const char* observer_name(ObserverKind kind) noexcept;

struct SimulationParams {
  double duration_s{paper::duration_s};            //!< longest run [s]
  double sample_period_s{paper::sample_period_s};  //!< Ts of sensor, observer, control, drive [s]
  double rtol{paper::rtol};                        //!< CVODE relative tolerance [1]
  double atol{paper::atol};                        //!< CVODE absolute tolerance [SI units]
  long max_steps{paper::max_steps};                //!< CVODE internal steps per sample
  //! IntegratorOptions::voltage_response: the motor's response to each voltage step carried
  //! exactly instead of a CVODE restart at each sample
  bool voltage_response{true};
  std::uint64_t seed{1};                           //!< sensor noise seed
  double settle_time_s{paper::settle_time_s};      //!< end the run once at rest this long [s]
  double rest_speed_rad_s{paper::rest_speed_rad_s};  //!< |ω_true| <= this: at rest [rad/s]
};

//! The paper observer: bandwidth and latency compensation matched to the paper sensor.
inline TrackingObserverParams<double> paper_observer() {
  TrackingObserverParams<double> o;
  o.bandwidth = paper::observer_bandwidth_rad_s;
  o.sample_period = paper::sample_period_s;
  o.latency = paper::sensor_latency_s;
  o.acceleration_filter_time = paper::observer_acceleration_filter_s;
  return o;
}

//! The Kalman observer on `paper`: q = paper::kalman_jerk_psd_rad2_s5, r the sensor's white noise
//! variance, latency compensation matched to the sensor, priors for a start at rest, no gate.
inline KalmanObserverParams<double> paper_kalman() {
  KalmanObserverParams<double> o;
  o.process_noise = paper::kalman_jerk_psd_rad2_s5;
  o.measurement_noise = paper::kalman_measurement_noise_rad2;
  o.latency = paper::sensor_latency_s;
  o.initial_speed_std = paper::kalman_initial_speed_std_rad_s;
  o.initial_acceleration_std = paper::kalman_initial_acceleration_std_rad_s2;
  return o;
}

//! The observer kind on `paper`: the tracking observer. Over 200 seeds the Kalman filter (q = 1e4)
//! ties it on the predictive p99 on paper/paper-fast and helps the MPC baseline (paper-fast p99
//! 1.01° → 0.36°) and the ramp's speed tracking (2.4 % → 1.2 %), but is worse on the predictive
//! p99 on heavy (0.45° → 0.52°), noisy (0.51° → 0.63°), magnet (0.19° → 0.22°) and on the ramp's
//! final error (p50 0.02° → 0.12°).
inline constexpr ObserverKind paper_observer_kind = ObserverKind::Current;
//! The predictor on `paper`: the drive-aware stop.
inline constexpr PredictorKind paper_predictor = PredictorKind::DriveModel;

//! The current-input observer on `paper`: the default belief's motor constants and friction
//! (the true ones), bandwidth paper::current_observer_bandwidth_rad_s, latency compensation
//! matched to the sensor.
inline CurrentObserverParams<double> paper_current_observer() {
  CurrentObserverParams<double> o;
  o.bandwidth = paper::current_observer_bandwidth_rad_s;
  o.cruise_bandwidth = paper::current_observer_cruise_bandwidth_rad_s;
  o.narrowing_time = paper::current_observer_narrowing_time_s;
  o.disturbance_bandwidth = paper::current_observer_disturbance_bandwidth_rad_s;
  o.disturbance_gate = paper::current_observer_disturbance_gate;
  o.disturbance_hold_speed = paper::current_observer_disturbance_hold_speed_rad_s;
  o.disturbance_hold_time = paper::current_observer_disturbance_hold_time_s;
  o.current_correction_bandwidth = paper::current_observer_correction_bandwidth_rad_s;
  o.sample_period = paper::sample_period_s;
  o.latency = paper::sensor_latency_s;
  apply_belief(ControllerBelief{}, o);
  return o;
}

//! The drive-aware stop's motor model on `paper`: the default belief's nameplate R, L, K_t, K_e.
//! The drive's own settings (cruise speed, ramp, PI gains, supply, Ts) and the mechanics are
//! copied in by the experiment from DriveParams and the predictive parameters.
inline DriveModelParams<double> paper_drive_model() {
  DriveModelParams<double> d;
  apply_belief(ControllerBelief{}, d);
  return d;
}

//! The drive identification's band on `paper`: J within 0.4…2.5× and T_resist within
//! −0.01…0.02 N·m of a small drive; prior σ half the paper's J and 5 mN·m.
inline DriveIdentifierParams<double> paper_drive_identifier() {
  DriveIdentifierParams<double> p;
  p.inertia_prior = paper::inertia_kgm2;
  p.inertia_prior_std = 0.5 * paper::inertia_kgm2;
  p.inertia_min = 0.4 * paper::inertia_kgm2;
  p.inertia_max = 2.5 * paper::inertia_kgm2;
  p.resisting_prior = paper::coulomb_torque_nm;
  p.resisting_prior_std = 5e-3;
  p.resisting_min = -0.01;
  p.resisting_max = 0.02;
  return p;
}

//! The braking learner on `paper`: the core's defaults, and the shaft's spring-back once at rest
//! fitted per stop (paper::learner_settle_prior_std_rad).
inline BrakingLearnerParams<double> paper_learner() {
  BrakingLearnerParams<double> p;
  p.settle_prior_std = paper::learner_settle_prior_std_rad;
  p.drift_std.deceleration = paper::learner_deceleration_drift_std_rad_s2;
  return p;
}

//! The predictive controller on `paper`: the default belief (the true inertia, brake torque,
//! dead time, lag, Coulomb and viscous friction, the spring-back at rest), the averaged command instant
//! (paper::predictive_fire_time_filter_s). The acceleration term of eq. 8 stays off: after the
//! start ramp the observer's ε̂ decays with its slow mode (≈ acceleration_filter_time), and on
//! shorter or heavier moves (paper-fast, heavy) that stale ε̂ would bias the stop by degrees.
inline PredictiveStopParams<double> paper_predictive() {
  PredictiveStopParams<double> p;
  p.target = paper::target_rad;
  apply_belief(ControllerBelief{}, p);
  p.sample_period = paper::sample_period_s;
  p.rest_speed = paper::controller_rest_speed_rad_s;
  p.use_acceleration = false;
  p.fire_time_filter = paper::predictive_fire_time_filter_s;
  return p;
}

//! The reactive stop on `paper`: only its rest detection is tuned to the estimate's noise.
inline ReactiveStopParams<double> paper_reactive() {
  ReactiveStopParams<double> p;
  p.target = paper::target_rad;
  p.rest_speed = paper::controller_rest_speed_rad_s;
  return p;
}

//! The position PID baseline on `paper`: proportional on the angle (the derivative off), its speed
//! reference bounded to the cruise speed.
inline PidParams<double> paper_pid() {
  PidParams<double> p;
  p.target = paper::target_rad;
  p.kd = 0.0;
  p.output_limit = paper::cruise_speed_rad_s;
  return p;
}

//! The ramp stop on `paper`: a ramp as steep as the brake (paper::ramp_deceleration_rad_s2), the
//! true inertia for the feed-forward, rest detection tuned to the estimate's noise.
inline RampStopParams<double> paper_ramp() {
  RampStopParams<double> p;
  p.target = paper::target_rad;
  p.deceleration = paper::ramp_deceleration_rad_s2;
  apply_belief(ControllerBelief{}, p);
  p.sample_period = paper::sample_period_s;
  p.final_band = paper::ramp_final_band_rad;
  p.hold_band = paper::ramp_hold_band_rad;
  p.rest_speed = paper::controller_rest_speed_rad_s;
  return p;
}

//! The blend landing's limits on `paper`: the core's defaults (0.1 N·m of the motor's 0.12, a_req
//! held within ±0.05°, trim fading out below 0.2 rad/s), rest as for the other controllers.
inline BlendLandingParams<double> paper_blend_landing() {
  BlendLandingParams<double> p;
  p.target = paper::target_rad;
  p.rest_speed = paper::controller_rest_speed_rad_s;
  // d̂ low-passed over 15 ms and the observer below at 120 rad/s: on `field` the trim's p99 is
  // 0.087–0.091° (0.111–0.120° at 6 ms and 150 rad/s); the mismatch plant's first stop 0.167°
  // (0.131°), its envelope 0.187° (the same) — a slower d̂ answers a grossly wrong brake later.
  p.filter_time = 0.015;
  return p;
}

//! Predictive mode "blend" (blend_landing.hpp): the brake fires at the predicted instant as in
//! brake mode; from the actuation (fire time + the drive's dead time: the drive knows when it
//! executed the stop) the bridge stays on in torque mode and the motor trims the landing onto the
//! target. The landing's model (J, T_b, T_c, τ_b) and target are the move's predictive belief;
//! it reads an observer of its own: a current-input observer that also takes the model's brake
//! torque as an input (the controller's observer does not know the brake). Blended stops are not learned from (the learner's
//! model is the brake alone).
struct BlendParams {
  bool enabled{false};  //!< controller = Predictive only
  //! torque_limit, final_band, taper_speed, rest_speed; the rest is set by the engine per move
  BlendLandingParams<double> landing{paper_blend_landing()};
  //! bw of the landing's current-input observer, at most 0.5/Ts [rad/s]
  double observer_bandwidth_rad_s{120.0};
};

//! The landing a move is asked for (docs/predictors.md, "Tolerance and the automatic landing"):
//! a tolerance ±tolerance_rad on the final angle, and with `automatic` (mode "auto") the choice,
//! at each stop's command, of the fastest landing whose predicted 99 % band
//! (kToleranceBandZ·predicted_error_std, landing_band.hpp) fits it: the brake alone; else, when
//! the drive may trim (its bridge stays on while the brake acts), brake + the motor's trim
//! (blend); on a drive that cannot, at move start, a creep approach at the highest creep speed
//! whose band fits (creep_speed_for, landing_band.hpp). The choice is reported per move
//! (MoveResult::landing).
struct LandingParams {
  double tolerance_rad{0.0};  //!< ± on the final angle [rad]; 0 = none (no choice, no verdict)
  bool automatic{false};      //!< mode "auto": choose the landing per move (needs tolerance_rad > 0)
  bool can_trim{true};        //!< the drive's bridge may stay on with the brake (mode blend, auto)
};

//! The landing a move's stop made: none (no stop of the predictive kind, or no stop at all), the
//! brake alone, brake + the motor's trim, or the brake from a creep approach (creep_approach.hpp).
enum class LandingKind : std::uint8_t { None, Brake, Blend, Creep };

//! The 99 % two-sided normal quantile: a landing "fits" a tolerance when 2.576·σ <= tolerance.
inline constexpr double kToleranceBandZ = 2.5758293035489004;

//! A run as N consecutive moves (one run = one move by default). Move m (0-based) starts from rest
//! where move m − 1 ended — the plant's state carries over, the brake is released, the drive's
//! ramp restarts from rest, observer and controller are configured afresh — towards target_m:
//! targets_rad[m] when targets_rad is given, else target_rad + m·step_rad (step_rad = 0: the step
//! is target_rad, i.e. target_m = (m + 1)·target_rad). Drift per move: the true brake torque is
//! T_b·(1 − brake_fade_per_move)^m and the true constant load T_L + m·load_change_nm_per_move.
//! A faulted move ends the sequence (a drive does not start the next move after a fault).
struct MoveSequenceParams {
  int moves{1};                     //!< number of moves when targets_rad is empty [1]
  double step_rad{0.0};             //!< signed step between targets; 0: target_rad [rad]
  std::vector<double> targets_rad;  //!< absolute targets, one per move (overrides moves, step)
  //! |cruise speed| of each move (empty: the drive's); at least one per move [rad/s]. Move 0
  //! keeps the configured sign when empty; otherwise the sign is the move's direction.
  std::vector<double> cruise_speeds_rad_s;
  double brake_fade_per_move{0.0};      //!< relative loss of brake torque per move, in (−1, 1) [1]
  double load_change_nm_per_move{0.0};  //!< change of the constant load per move [N·m]
};

//! Learning across stops (adaptation.hpp), between moves, never during a stop.
enum class AdaptationKind : std::uint8_t {
  Off = 0,  //!< the controller's model stays as configured
  Braking,  //!< BrakingLearner: a, τ_d, τ_b from each stop's measured braking phase (eq. 12–16)
  Terminal, //!< TerminalCorrection: an aim offset from each final error (the baseline)
};

//! Name of an adaptation kind ("off", "braking", "terminal").
const char* adaptation_name(AdaptationKind kind) noexcept;

//! Settings of the learning across stops (used by controller = Predictive; other controllers
//! ignore them). The learner's prior is the predictive belief (braking_model_of); its angle noise
//! is the sensor's (white, colored and quantization) unless the sensor is a magnet path, where
//! the learner's own angle_noise_std is kept.
struct AdaptationParams {
  //! Braking by default: learning across stops is never worse than none on a plant that equals
  //! the model (docs/adaptation.md), and a single move is the same either way.
  AdaptationKind kind{AdaptationKind::Braking};
  //! band, prior σ, drift σ; the prior and the spread prior set by the engine (learner_params())
  BrakingLearnerParams<double> learner{paper_learner()};
  TerminalCorrectionParams<double> terminal{};    //!< kind = Terminal
  bool frozen{false};  //!< fit and report, but never change the belief
  //! kind = Braking: also identify J and the resisting torque while the drive drives (eq. 1,
  //! DriveIdentifier on a tracking observer's α̂ and the measured current) and give the next
  //! moves' predictor and current observer the identified inertia and load.
  bool identify_drive{true};
  //! Band, prior σ and memory of that identification; priors, K_t, Ts, the current's noise and
  //! filter time are set by the engine from the controller's model and the sensors.
  DriveIdentifierParams<double> identifier{paper_drive_identifier()};
  //! Memory of the identification: forgetting λ = exp(−Ts/memory) per sample [s].
  double identifier_memory_s{10.0};
  //! Bandwidth of the identification's tracking observers (the current and sgn ω pass through
  //! the same filter, so it sets the noise, not a lag), at most 0.5/Ts; their acceleration filter
  //! is the tracking observer's [rad/s]. On the mismatch plant, 300 rad/s: J −4…+11 % (the noise
  //! in α̂); 100 rad/s: within 1 %.
  double identifier_observer_bandwidth_rad_s{100.0};
  //! Date each stop's actuation by the bridge's cut-off in the measured current (bridge and
  //! brake share the dead time) and give it to the learner as a measurement of τ_d.
  bool bridge_cutoff{true};
};

struct ExperimentConfig {
  double target_rad{paper::target_rad};  //!< θ_ref of the move, from rest at θ = 0 [rad]
  PlantParams plant{};                   //!< the true plant
  //! what the controller believes about the plant: prepared() derives the model fields of
  //! `predictive`, `current_observer`, `drive_model` and `ramp` from it (their own are ignored)
  ControllerBelief belief{};
  DriveParams drive{};
  SensorParams sensor{};
  CurrentSensorParams current_sensor{};  //!< the drive's motor-current measurement
  ObserverKind observer_kind{paper_observer_kind};  //!< which observer feeds the controller
  TrackingObserverParams<double> observer{paper_observer()};  //!< for observer_kind = Tracking
  KalmanObserverParams<double> kalman{paper_kalman()};         //!< for observer_kind = Kalman
  //! for observer_kind = Current (its sample period is the simulation's)
  CurrentObserverParams<double> current_observer{paper_current_observer()};
  ControllerKind controller{ControllerKind::Predictive};
  PredictiveStopParams<double> predictive{paper_predictive()};  //!< for controller = Predictive
  PredictorKind predictor{paper_predictor};  //!< constant-speed (eq. 15–16) or drive-aware
  //! predictor = DriveModel: the motor belief; cruise speed, ramp, PI gains, supply come from
  //! `drive`, the mechanics and Ts from `predictive`
  DriveModelParams<double> drive_model{paper_drive_model()};
  double prediction_horizon_s{paper::prediction_horizon_s};  //!< DriveAwareStopParams::horizon
  //! DriveAwareStopParams::average_delay [s]
  double fire_time_average_delay_s{paper::fire_time_average_delay_s};
  ReactiveStopParams<double> reactive{paper_reactive()};        //!< for controller = Reactive
  RampStopParams<double> ramp{paper_ramp()};                    //!< for controller = Ramp
  PidParams<double> pid{paper_pid()};                           //!< for controller = Pid
  SimulationParams simulation{};
  //! Deceleration monitoring of the latched stop (SS1) and motor braking on a BrakeFault; its
  //! expectation is the controller's belief (brake_expectation())
  BrakeSupervisionParams brake_monitor{};
  MoveSequenceParams sequence{};  //!< one move by default
  AdaptationParams adaptation{};  //!< off by default
  BlendParams blend{};            //!< off by default (brake mode)
  LandingParams landing{};        //!< no tolerance by default
  //! per-stop scatter of the true dead time, brake lag and torque, asymmetry, lining heat
  ActuationScatterParams actuation_scatter{};  //!< none by default
};

//! What the drive's brake monitor expects of a stop (brake_supervision.hpp): a_e = (T_b + T_c +
//! d·T_L)/J, τ_b and J of the belief `belief` (a move's: the configured `predictive`, or what
//! the learner and the identification made of it), d the direction of the move; Ts, the
//! measurement latency of `observer`; the healthy brake's stop-to-stop spread the controller
//! believes (ControllerBelief: σ_a = T_b/J·brake_torque_std, σ_τ = brake_lag_std_s).
BrakeExpectation brake_expectation(const ExperimentConfig& config,
                                   const PredictiveStopParams<double>& belief,
                                   double direction) noexcept;
//! brake_expectation() of the configured belief and the first move's direction.
BrakeExpectation brake_expectation(const ExperimentConfig& config) noexcept;

//! The bridge cut-off detector's settings the engine's learner uses: τ_e = L/R of the belief,
//! the current sensor's noise (white and quantization) and offset, Ts.
BridgeCutoffParams<double> bridge_cutoff_params(const ExperimentConfig& config) noexcept;

//! Throws ConfigError naming the first bad field, e.g. "plant.inertia_kgm2: must be finite and > 0
//! [kg*m^2]". Only the selected controller's and observer's parameters are checked.
void validate(const ExperimentConfig& config);

//! Number of moves of a sequence: targets_rad's size when given, else `moves`.
int move_count(const MoveSequenceParams& sequence) noexcept;

//! The configuration with the experiment-owned fields copied into the core parameters: the
//! controller's belief into every model (apply_belief, controller_belief.hpp), the target and
//! Ts into the controllers and observers, the drive's own settings into the drive-aware stop's
//! loop model.
ExperimentConfig prepared(const ExperimentConfig& config);

//! The braking learner's settings for a direction (±1): the configured band, σ and memory; the
//! prior braking_model_of the controller's model, the spread prior from the scatter it believes
//! (belief.dead_time_std_s with the lag's share, belief.brake_torque_std through the brake's share
//! of a), floored for a brake that repeats itself (`paper`).
BrakingLearnerParams<double> learner_params(const ExperimentConfig& c, double direction) noexcept;

//! The drive-aware stop's parameters of a configuration (before the move's target and belief).
DriveAwareStopParams<double> drive_aware_params(const ExperimentConfig& c) noexcept;

//! One angle sample's σ [rad]: white and colored noise and the quantization step q (q²/12) of
//! the ideal sensor; the field noise over the field's amplitude on the magnet path.
double sample_angle_noise_rad(const SensorParams& sensor) noexcept;

//! σ of one measured current sample: white noise and quantization (q²/12), at least 0.1 mA [A].
double current_sample_noise_a(const CurrentSensorParams& sensor) noexcept;

//! The drive identification's tracking observer: the configured one at the identification's
//! bandwidth (at most 0.5/Ts).
TrackingObserverParams<double> identification_observer_params(const ExperimentConfig& c) noexcept;

//! The drive identification's settings (DriveIdentifier), derived from the controller's model.
DriveIdentifierParams<double> drive_identifier_params(const ExperimentConfig& c) noexcept;

//! The blend landing's observer on the move's belief of J and T_L.
CurrentObserverParams<double> landing_observer_params(const ExperimentConfig& c,
                                                      const PredictiveStopParams<double>& belief) noexcept;

//! The blend landing's settings for a move: the configured limits, the move's belief (J, T_b,
//! T_c, τ_b; eq. 12) and its aim.
BlendLandingParams<double> blend_landing_params(const ExperimentConfig& c,
                                                const PredictiveStopParams<double>& belief,
                                                double aim) noexcept;

}  // namespace predstop::sim
