#pragma once
//! \file experiment.hpp
//! The closed-loop experiment engine (docs/design.md §3), entirely in C++. Every sample k, t_k = k·Ts:
//!   plant.advance_to(t_k)          CVODE; stops exactly at the actuation instant in between
//!   sensor.measure(t_k)            ideal model: θ_true(t_k − latency) + noise, quantized;
//!                                  magnet model: raw field (bx, by) of θ_true(t_k − latency)
//!                                  (magnet_sensor.hpp), decoder.decode(bx, by) → θ_meas, flags
//!   observer.update(θ_meas)        → θ̂, ω̂, ε̂ (type-II tracking observer, or the Kalman filter
//!                                  on (θ, ω, α) when observer_kind = Kalman)
//!   controller.step(estimate)      → Command {kind, fire_time, …}
//!   drive.update(command)          → motor voltage held over [t_k, t_k+1)
//!   log the row into preallocated buffers
//! A stop (the first Brake or Hold command) is latched: at fire_time + τ_d (eq. 16), generally
//! between two samples, the drive is disabled (V = K_e ω) and the brake is commanded to its full
//! torque; both stay so for the rest of the run (one run = one move). The predictive, reactive and
//! ramp stops are stepped only once ω̂ points towards the target faster than
//! drive.stop_arm_speed_rad_s (they take the direction of motion from the sign of ω̂, which at rest
//! is noise); until then the drive starts the move on its own (Drive commands). PID and callbacks
//! see every sample.
//!
//! Ramp mode (Fig. 2–3): the ramp stop answers SpeedReference commands from the ramp
//! start on — ω_ref re-planned every sample from the remaining distance, with the inertia
//! feed-forward J·dω_ref/dt that the drive adds to its speed loop — and Hold once at rest inside
//! its hold band; that Hold is the latched stop: through τ_d the drive keeps the last ramp
//! reference, then the bridge is off and the brake holds. A Brake from the ramp stop only comes
//! from its fault path.
//!
//! Brake supervision (brake_supervision.hpp): a safety channel of its own observes the angle
//! every sample; the brake monitor is armed at the actuation instant and, on a BrakeFault, the
//! run records it (fault_time_s, fault_status = BrakeFault when it came first) and, when
//! brake_monitor.motor_braking_nm > 0, the bridge is re-enabled in torque mode against the
//! motion until the safety estimate reads rest.
//!
//! Magnet path: the sensor is single-turn absolute — its first good decoded angle is taken in
//! [−π, π) (whole turns off), the decoder's unwrapping counts the turns from there.
//!
//! Magnet path faults: a sample the decoder flags (field out of band — e.g. the magnet lost —,
//! non-finite field, single channel out of range) reaches the observer as NaN. The observer
//! latches its fault and keeps its last estimate for the log and the drive, while the controller
//! is given a non-finite estimate (angle, speed and acceleration NaN) from that sample on, so its
//! fault path commands the brake at once (phase Fault; a stop controller not yet armed is armed
//! by the fault). The decoder holds its last good angle, which is what theta_meas_rad logs; no
//! NaN reaches the logged numbers. The decoder's flags are logged per sample.
//!
//! The controller is the predictive stop (eq. 12–16), the reactive stop (the paper's Fig. 1), the
//! ramp stop, the position PID baseline, or a callback (e.g. written in Python). The controller's
//! parameters are its *belief* of the drive and may differ from the true plant. The experiment
//! owns the move's target and the sample period: it copies target_rad and
//! simulation.sample_period_s into the controller and observer parameters (their own
//! target/sample_period fields are ignored).
//! A default-constructed ExperimentConfig is the reference scenario `paper` (paper.hpp).

#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "predstop/adaptation.hpp"
#include "predstop/blend_landing.hpp"
#include "predstop/bridge_cutoff.hpp"
#include "predstop/calibration.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/drive_model.hpp"
#include "predstop/identification.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/observer.hpp"
#include "predstop/pid.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/ramp_stop.hpp"
#include "predstop/reactive_stop.hpp"
#include "predstop/sim/selected_observer.hpp"
#include "predstop/sim/actuation_scatter.hpp"
#include "predstop/sim/brake_supervision.hpp"
#include "predstop/sim/current_sensor.hpp"
#include "predstop/sim/drive.hpp"
#include "predstop/sim/integrator.hpp"
#include "predstop/sim/magnet_sensor.hpp"
#include "predstop/sim/paper.hpp"
#include "predstop/sim/plant.hpp"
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

//! The current-input observer on `paper`: the true motor constants and friction, bandwidth
//! paper::current_observer_bandwidth_rad_s, latency compensation matched to the sensor.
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
  o.inertia = paper::inertia_kgm2;
  o.torque_constant = paper::torque_constant_nm_per_a;
  o.coulomb_torque = paper::coulomb_torque_nm;
  o.viscous_coefficient = paper::viscous_nm_s_per_rad;
  o.static_torque = paper::static_torque_nm;
  o.stribeck_speed = paper::stribeck_speed_rad_s;
  o.load_torque = paper::load_torque_nm;
  o.electrical_time_constant = paper::inductance_h / paper::resistance_ohm;
  o.resistance = paper::resistance_ohm;
  o.back_emf = paper::back_emf_v_s_per_rad;
  return o;
}

//! The drive-aware stop's belief of the motor on `paper` (nameplate R, L, K_t, K_e). The
//! drive's own settings (cruise speed, ramp, PI gains, supply, Ts) and the mechanics are copied
//! in by the experiment from DriveParams and the predictive parameters.
inline DriveModelParams<double> paper_drive_model() {
  DriveModelParams<double> d;
  d.resistance = paper::resistance_ohm;
  d.inductance = paper::inductance_h;
  d.torque_constant = paper::torque_constant_nm_per_a;
  d.back_emf = paper::back_emf_v_s_per_rad;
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

//! The predictive controller's belief on `paper`: the true inertia, brake torque, dead time, lag,
//! Coulomb and viscous friction, the spring-back at rest, and the averaged command instant
//! (paper::predictive_fire_time_filter_s). The acceleration term of eq. 8 stays off: after the
//! start ramp the observer's ε̂ decays with its slow mode (≈ acceleration_filter_time), and on
//! shorter or heavier moves (paper-fast, heavy) that stale ε̂ would bias the stop by degrees.
inline PredictiveStopParams<double> paper_predictive() {
  PredictiveStopParams<double> p;
  p.target = paper::target_rad;
  p.inertia = paper::inertia_kgm2;
  p.brake_torque = paper::brake_torque_nm;
  p.coulomb_torque = paper::coulomb_torque_nm;
  p.viscous_coefficient = paper::viscous_nm_s_per_rad;
  p.load_torque = paper::load_torque_nm;
  p.dead_time = paper::dead_time_s;
  p.brake_lag = paper::brake_lag_s;
  p.sample_period = paper::sample_period_s;
  p.rest_speed = paper::controller_rest_speed_rad_s;
  p.use_acceleration = false;
  p.fire_time_filter = paper::predictive_fire_time_filter_s;
  p.rest_compliance = paper::predictive_rest_compliance_rad_per_nm;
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
  p.inertia = paper::inertia_kgm2;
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
  double observer_bandwidth_rad_s{150.0};
};

//! Braking samples the engine's learner keeps per stop (as the Python binding's BrakingLearner).
inline constexpr int kLearnerCapacity = 4096;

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
  BrakingLearnerParams<double> learner{paper_learner()};  //!< band, prior σ, drift σ; prior set by the engine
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
  //! expectation is the `predictive` belief (brake_expectation())
  BrakeSupervisionParams brake_monitor{};
  MoveSequenceParams sequence{};  //!< one move by default
  AdaptationParams adaptation{};  //!< off by default
  BlendParams blend{};            //!< off by default (brake mode)
  //! per-stop scatter of the true dead time, brake lag and torque, asymmetry, lining heat
  ActuationScatterParams actuation_scatter{};  //!< none by default
};

//! What the drive's brake monitor expects of a stop (brake_supervision.hpp): a_e = (T_b + T_c +
//! d·T_L)/J and τ_b of the controller's belief (`predictive`, also for the other controllers),
//! d the direction of the move; Ts, and the measurement latency of `observer`.
BrakeExpectation brake_expectation(const ExperimentConfig& config) noexcept;

//! The bridge cut-off detector's settings the engine's learner uses: τ_e = L/R of the drive
//! model, the current sensor's noise (white and quantization) and offset, Ts.
BridgeCutoffParams<double> bridge_cutoff_params(const ExperimentConfig& config) noexcept;

//! Throws ConfigError naming the first bad field, e.g. "plant.inertia_kgm2: must be finite and > 0
//! [kg*m^2]". Only the selected controller's and observer's parameters are checked.
void validate(const ExperimentConfig& config);

//! One move of a sequence. Times from the move's start [s], angles absolute [rad].
struct MoveResult {
  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  int move{0};                   //!< 1-based index
  std::size_t first_sample{0};   //!< index of the move's first row in the trajectory
  std::size_t samples{0};        //!< rows of the move
  double start_time_s{0.0};      //!< absolute time of the move's first sample [s]
  double start_angle_rad{0.0};   //!< true θ at the move's start [rad]
  double target_rad{0.0};        //!< θ_ref of the move [rad]
  double cruise_speed_rad_s{0.0};      //!< signed cruise speed of the move [rad/s]
  double plant_brake_torque_nm{0.0};   //!< true T_b in this move (after fade) [N·m]
  double plant_load_torque_nm{0.0};    //!< true constant T_L in this move [N·m]
  //! the true actuation of this move's stop (actuation_scatter.hpp): τ_d [s], τ_b [s], T_b
  //! commanded to the brake [N·m], lining ΔT [K]; NaN without a stop
  ActuationDraw actuation{kNaN, kNaN, kNaN, kNaN};
  double command_time_s{kNaN};   //!< fire time of the stop, from the move's start; NaN without
  double stop_time_s{kNaN};      //!< start of the final rest, from the move's start; NaN if moving
  double overshoot_rad{0.0};     //!< largest excursion past θ_ref along the move, >= 0 [rad]
  double final_error_rad{kNaN};  //!< θ_end − θ_ref once at rest, else NaN [rad]
  bool at_rest{false};           //!< at rest at the move's end
  double fault_time_s{kNaN};     //!< first faulted sample (absolute) [s], NaN without
  Status fault_status{Status::Ok};  //!< the controller's latched fault reason
  BrakingModel<double> belief{};    //!< the braking model the stop used in this move
  double aim_offset_rad{0.0};       //!< terminal correction: aim offset used in this move [rad]
  //! learner's status for this stop (Ok: it updated the belief; NotConfigured: adaptation off or
  //! not a predictive stop; Fault: the move faulted or did not rest, nothing learned)
  Status adaptation_status{Status::NotConfigured};
  BrakingModel<double> estimate{};      //!< learner's belief after the move
  BrakingModel<double> estimate_std{};  //!< its standard deviation after the move
  //! learner's trend of a after the move [rad/s² per stop]: the next belief is estimate + trend
  double estimate_trend{0.0};
  double model_inertia_kgm2{kNaN};      //!< J the stop and the current observer used [kg·m²]
  double model_load_torque_nm{kNaN};    //!< T_L they used (along +θ, opposing) [N·m]
  //! Drive identification after the move (identify_drive): Ĵ [kg·m²] and T̂_resist opposing the
  //! motion [N·m]; NaN without
  double identified_inertia_kgm2{kNaN};
  double identified_resisting_torque_nm{kNaN};
  double identified_inertia_std_kgm2{kNaN};          //!< σ(Ĵ) the identification claims [kg·m²]
  double identified_resisting_torque_std_nm{kNaN};   //!< σ(T̂_resist) it claims [N·m]
};

//! One run, one row per sample (arrays of equal length), plus scalars. Times in s, angles in rad.
//! For a sequence the rows of all moves follow each other (time continues) and the scalars are
//! those of the last move run (absolute times); `moves` holds every move's results.
struct Result {
  std::vector<double> t_s;                    //!< sample instants
  std::vector<double> theta_rad;              //!< true θ
  std::vector<double> omega_rad_s;            //!< true ω
  std::vector<double> current_a;              //!< motor current i
  std::vector<double> brake_torque_nm;        //!< brake torque on the shaft, T_b·u_b
  std::vector<double> voltage_v;              //!< motor voltage held from t_k (K_e ω when disabled)
  std::vector<double> theta_meas_rad;         //!< sensor output (magnet: decoded, unwrapped)
  std::vector<double> theta_est_rad;          //!< observer θ̂ (extrapolated over the latency)
  std::vector<double> omega_est_rad_s;        //!< observer ω̂
  std::vector<double> current_meas_a;         //!< measured motor current (current sensor)
  std::vector<double> fire_time_s;            //!< command's fire time (Brake/Hold), else NaN
  std::vector<double> speed_reference_rad_s;  //!< speed-loop reference, NaN when not in use
  std::vector<std::uint8_t> phase;            //!< StopPhase code
  std::vector<std::uint8_t> command_kind;     //!< CommandKind code
  std::vector<std::uint32_t> decoder_flags;   //!< DecoderFlag bits of the sample, 0 = good

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double brake_fire_time_s{kNaN};  //!< fire time of the latched stop command, NaN without
  double actuation_time_s{kNaN};   //!< fire time + τ_d: bridge off, brake on
  double stop_time_s{kNaN};        //!< start of the final rest; NaN if moving at the end
  double overshoot_rad{0.0};       //!< largest excursion past θ_ref along the motion, >= 0
  double final_error_rad{kNaN};    //!< θ_end − θ_ref once at rest, else NaN
  //! controller = Ramp: first sample with a SpeedReference command (the ramp start), else NaN
  double ramp_start_time_s{kNaN};
  double friction_work_j{0.0};  //!< ∫T_f ω dt over the run
  double brake_work_j{0.0};     //!< ∫T_brake ω dt over the run
  bool settled{false};          //!< the run ended early, at rest for settle_time_s
  IntegratorStats cvode{};      //!< CVODE statistics
  //! First sample at which the observer or the controller was faulted [s], NaN without a fault
  double fault_time_s{kNaN};
  //! Decoder flags (DecoderFlag bits) of that sample; 0 when the decoder saw nothing wrong
  std::uint32_t fault_decoder_flags{0};
  //! The controller's latched fault reason (e.g. NonFiniteMeasurement; Fault when the controller
  //! keeps no reason), BrakeFault when the brake monitor's fault came first, Ok without a fault
  Status fault_status{Status::Ok};
  //! Brake monitor: sample at which it reported BrakeFault [s], NaN without
  double brake_fault_time_s{kNaN};
  //! Brake monitor: −Δω̂/Δt along the motion over its last judged window [rad/s²], NaN without
  double brake_measured_deceleration_rad_s2{kNaN};
  //! Brake monitor: fraction × the expected mean deceleration over that window [rad/s²]
  double brake_required_deceleration_rad_s2{kNaN};
  //! First sample of motor braking after a BrakeFault [s], NaN without
  double motor_braking_time_s{kNaN};
  std::vector<MoveResult> moves;  //!< one per move run (a fault ends the sequence)
};

//! The drive-aware stop's parameters of a configuration (before the move's target and belief).
DriveAwareStopParams<double> drive_aware_params(const ExperimentConfig& c) noexcept;

//! A controller written outside the core (e.g. in Python): one call per sample.
using ControllerCallback = std::function<Command<double>(const Estimate<double>&)>;

//! One experiment engine; run() may be called repeatedly (each run starts afresh, except the
//! braking learner's belief, which carries over as a drive's would: reset_adaptation()). Not
//! thread-safe: use one Experiment per thread.
class Experiment {
 public:
  //! Validates (ConfigError) and allocates plant, sensor and controllers.
  explicit Experiment(const ExperimentConfig& config);
  Experiment(const Experiment&) = delete;
  Experiment& operator=(const Experiment&) = delete;

  //! Run with the configured built-in controller (ConfigError if controller = Callback).
  //! Throws SimulationError if CVODE fails.
  Result run();
  //! Run with `controller` (ConfigError unless controller = Callback). Exceptions thrown by the
  //! callback propagate.
  Result run(const ControllerCallback& controller);

  //! The configuration as used (target and sample period copied into the controllers).
  const ExperimentConfig& config() const noexcept { return config_; }
  //! The magnet decoder's calibration in use, with the fit's residual over the calibration turn
  //! (calibration_source = Fit; residuals 0 otherwise); the default calibration for the ideal
  //! sensor.
  const CalibrationFit<double>& calibration() const noexcept { return calibration_; }
  //! The braking learner (adaptation kind = Braking): model(), std_dev(), last_fit(), stops().
  const BrakingLearner<double, kLearnerCapacity>& learner() const noexcept { return learner_; }
  //! The terminal correction (adaptation kind = Terminal): offset(), stops().
  const TerminalCorrection<double>& terminal_correction() const noexcept { return terminal_; }
  //! The drive identification (adaptation kind = Braking with identify_drive): inertia(),
  //! resisting_torque() and their σ.
  const DriveIdentifier<double>& drive_identifier() const noexcept { return drive_id_; }
  //! Back to the prior belief (learner, drive identification and terminal correction).
  void reset_adaptation() noexcept;
  //! Freeze (fit and report, never change the belief) or release the adaptation.
  void set_adaptation_frozen(bool frozen) noexcept;

 private:
  //! Sensor output at sample t: θ_meas and the decoder's flags (0 for the ideal sensor).
  struct Measurement {
    double angle;
    std::uint32_t flags;
  };

  //! What one move of a sequence is given (move_setup()).
  struct MoveSetup {
    int index;         // 0-based
    double target;     // θ_ref of the move [rad]
    double aim;        // the target the controller is given (terminal correction) [rad]
    double direction;  // ±1
    double cruise;     // signed cruise speed [rad/s]
    PredictiveStopParams<double> predictive;  // the belief used in this move
  };

  Result run_loop(const ControllerCallback* callback);
  MoveSetup move_setup(int index, double previous_target, double previous_direction) const;
  void begin_move(const MoveSetup& move);
  //! One move's sampled loop: appends its rows to r and its results to r.moves.
  void run_move(const ControllerCallback* callback, const MoveSetup& move, double t0, Result& r);
  //! Between moves: the learner or the correction takes the last move's stop.
  void learn(const MoveSetup& move, MoveResult& out);
  Measurement measure(double t, double theta, double omega) noexcept;
  //! Adaptation identifies J and T_resist (predictive controller, kind Braking, identify_drive).
  bool identifies_drive() const noexcept;
  Command<double> step_controller(const ControllerCallback* callback, const Estimate<double>& est,
                                  double measured_current);
  StopPhase phase_of(const Command<double>& command, bool stop_latched, double t) const noexcept;
  //! The selected observer, its motor model (current observer) from the move's belief.
  void configure_observer(const PredictiveStopParams<double>& belief) noexcept;

  ExperimentConfig config_;
  PlantIntegrator plant_;
  AngleSensor sensor_;
  CurrentSensor current_sensor_;
  std::optional<MagnetSensor> magnet_{};  // the magnet path, when the sensor model is not Ideal
  CalibrationFit<double> calibration_{};
  MagnetDecoderParams<double> decoder_params_{};
  MagnetDecoder<double> decoder_{};
  SpeedDrive drive_;
  SelectedObserver observer_{};
  // Eq. 1 for drive_id_ with both sides through the same linear filter: one tracking observer
  // on the measured angle (α̂ free of the motor model) and two more on the double integrals of
  // K_t·i and of sgn ω, whose "accelerations" are K_t·i and sgn ω filtered exactly as α̂ is.
  TrackingObserver<double> identification_observer_{};
  TrackingObserver<double> torque_filter_{};
  TrackingObserver<double> sign_filter_{};
  struct DoubleIntegral {  // ∫∫ x dt of a sampled signal, from rest (trapezoidal, or a current's path)
    double last{0}, first{0}, second{0};
    double add(double x, double ts) noexcept {
      const double before = first;
      first += 0.5 * ts * (x + last);
      second += 0.5 * ts * (first + before);
      last = x;
      return second;
    }
    // A current (or K_t·i) measured at the end of the sample over which the drive held its
    // voltage: its path from the last sample's value (detail/current_path.hpp) integrated
    // exactly; `from_hold`: no last value (the first sample that counts), held over the sample.
    double add_path(double x, double ts, const detail::CurrentPath<double>& path,
                    bool from_hold) noexcept {
      const double from = from_hold ? x : last;
      const double settled = path.settled(from, x);
      const double start = from - settled;
      second += ts * first + 0.5 * ts * ts * (settled + path.angle * start);
      first += ts * (settled + path.speed * start);
      last = x;
      return second;
    }
  };
  DoubleIntegral torque_integral_{};
  detail::CurrentPath<double> current_path_{};  // the drive's current over a sample (L/R, Ts)
  DoubleIntegral sign_integral_{};
  DriveIdentifier<double> drive_id_{};
  PredictiveStop<double> predictive_{};
  DriveAwareStop<double> drive_aware_{};
  ReactiveStop<double> reactive_{};
  RampStop<double> ramp_{};
  BlendLanding<double> blend_{};
  CurrentObserver<double> landing_observer_{};  // the blend landing's θ̂, ω̂ during braking
  Pid<double> pid_{};
  BrakeSupervision supervision_{};  // deceleration monitoring + motor braking (SS1)
  ActuationScatter scatter_{};      // each stop's true τ_d, τ_b, T_b
  BrakingLearner<double, kLearnerCapacity> learner_{};
  BridgeCutoff<double> cutoff_{};  // the actuation instant in the measured current
  TerminalCorrection<double> terminal_{};
  // The last move's braking phase as a drive sees it (measured angle), for learn().
  bool stop_recorded_{false};
  // What the drive-aware stop predicted the dead time from at the command (θ̂, ω̂, its signals;
  // valid when stop_motion_saved_): learn() re-predicts it with the drive identified by the end
  // of the move.
  Estimate<double> stop_estimate_{};
  DriveSignals<double> stop_signals_{};
  bool stop_motion_saved_{false};
  //! The drive's acceleration through the dead time and the onset kick of the stop recorded
  //! last, predicted again with the model `identified` in its move (drive_id_.apply()); false
  //! when there is nothing to re-predict (no drive-aware stop) or the model does not configure.
  bool repredict_drive_motion(const PredictiveStopParams<double>& identified,
                              const MoveSetup& move, double& acceleration,
                              double& kick) const noexcept;
  double rest_angle_sum_{0.0};
  long rest_angle_count_{0};
};

}  // namespace predstop::sim
