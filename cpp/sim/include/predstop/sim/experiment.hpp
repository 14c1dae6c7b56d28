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
//! every sample; the brake monitor is armed at the actuation instant, expecting the move's
//! belief. Its suspicion is recorded (brake_suspect_time_s) and, when
//! brake_monitor.motor_braking_nm > 0, re-enables the bridge in torque mode against the motion
//! until the safety estimate reads rest or the suspicion clears; on a (confirmed) BrakeFault the
//! run records it (brake_fault_time_s, fault_time_s, fault_status = BrakeFault when it came
//! first).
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
//!
//! Parts: the configuration and its validation (experiment_config.hpp); the controller the
//! configuration selects (selected_controller.hpp) and the per-sample stop loop arm → step →
//! latch (stop_loop.hpp), both shared with the replay (replay.hpp); the per-sample components
//! the move's loop calls in a fixed order — the drive identification (drive_identification.hpp),
//! the blend landing (blend_trim.hpp), the brake supervision (brake_supervision.hpp) and the
//! braking learner's recording.


#include <cstdint>
#include <functional>
#include <limits>
#include <optional>
#include <vector>

#include "predstop/adaptation.hpp"
#include "predstop/calibration.hpp"
#include "predstop/current_offset.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/sim/brake_supervision.hpp"
#include "predstop/sim/current_sensor.hpp"
#include "predstop/sim/drive.hpp"
#include "predstop/sim/experiment_config.hpp"
#include "predstop/sim/integrator.hpp"
#include "predstop/sim/magnet_sensor.hpp"
#include "predstop/sim/blend_trim.hpp"
#include "predstop/sim/drive_identification.hpp"
#include "predstop/sim/selected_controller.hpp"
#include "predstop/sim/stop_loop.hpp"
#include "predstop/sim/plant.hpp"
#include "predstop/sim/selected_observer.hpp"
#include "predstop/sim/sensor.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

//! Braking samples the engine's learner keeps per stop (as the Python binding's BrakingLearner).
inline constexpr int kLearnerCapacity = 4096;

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
  //! σ of the landing the stop predicted at its command (landing_band.hpp) [rad]; NaN when the
  //! landing is no prediction of the controller's (reactive, PID, ramp, blend, callback), without
  //! a stop, or after a fault
  double predicted_error_std_rad{kNaN};
  //! The landing of the move's stop (brake mode: Brake, blend: Blend, auto: the one chosen at
  //! the command), None without a predictive stop
  LandingKind landing{LandingKind::None};
  //! σ of the brake alone's landing the stop predicted at its command [rad] (the automatic
  //! choice's input; also when the landing trims), NaN as predicted_error_std_rad
  double brake_landing_std_rad{kNaN};
  //! σ_t of the trim's own landing (BlendLanding::trim_landing_std), where the drive may trim
  //! (mode blend, or auto on a drive that can) [rad]; NaN otherwise
  double trim_landing_std_rad{kNaN};
  //! With a tolerance (LandingParams): the made landing's predicted 99 % band fits it (the brake:
  //! kToleranceBandZ·brake_landing_std_rad; the trim: kToleranceBandZ·trim_landing_std_rad),
  //! false without a stop
  bool landing_fits{false};
  double stop_time_s{kNaN};      //!< start of the final rest, from the move's start; NaN if moving
  //! The creep approach of the move's stop (controller.creep_speed): ω_c once its drop to the
  //! creep began, 0 without one [rad/s]; creep_settled: its brake command came from the settled
  //! creep (false: none, or the move was too short for the plan and it fired from the drop)
  double creep_speed_rad_s{0.0};
  bool creep_settled{false};
  double overshoot_rad{0.0};     //!< largest excursion past θ_ref along the move, >= 0 [rad]
  double final_error_rad{kNaN};  //!< θ_end − θ_ref once at rest, else NaN [rad]
  bool at_rest{false};           //!< at rest at the move's end
  double fault_time_s{kNaN};     //!< first faulted sample (absolute) [s], NaN without
  Status fault_status{Status::Ok};  //!< the controller's latched fault reason
  //! Brake monitor: first sample of the move's stop it suspected the brake (absolute) [s], NaN
  //! without; a suspicion is no fault
  double brake_suspect_time_s{kNaN};
  //! Brake monitor: sample of the move's stop it reported (confirmed) BrakeFault (absolute) [s]
  double brake_fault_time_s{kNaN};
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
  //! σ of the last move's landing its stop predicted at the command [rad] (MoveResult), else NaN
  double predicted_error_std_rad{kNaN};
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
  //! Brake monitor: first sample at which it suspected the brake [s], NaN without (no fault:
  //! the drive's safe reaction starts, the run's status is not changed)
  double brake_suspect_time_s{kNaN};
  //! Brake monitor: sample at which it reported (confirmed) BrakeFault [s], NaN without
  double brake_fault_time_s{kNaN};
  //! Brake monitor: −Δω̂/Δt along the motion over its last judged window [rad/s²], NaN without
  double brake_measured_deceleration_rad_s2{kNaN};
  //! Brake monitor: fraction × the expected mean deceleration over that window [rad/s²]
  double brake_required_deceleration_rad_s2{kNaN};
  //! First sample of motor braking after a BrakeFault [s], NaN without
  double motor_braking_time_s{kNaN};
  std::vector<MoveResult> moves;  //!< one per move run (a fault ends the sequence)
};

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
  const DriveIdentifier<double>& drive_identifier() const noexcept {
    return identification_.identifier();
  }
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

  //! One move's state beyond the stop loop's: the rest watch and the results so far.
  struct MoveState {
    double rest_since;   // start of the current rest [s], NaN while moving
    double overshoot;    // largest excursion past θ_ref [rad]
    bool moved;          // |ω| has exceeded the rest speed
    bool brake_fault_first;  // the brake monitor's fault is the move's first
    double brake_suspect_time;  // the brake monitor's first suspicion in the move [s], NaN without
  };

  //! What the drive applied over a sample: its voltage [V] and speed reference (NaN unused).
  struct Applied {
    double voltage;
    double reference;
  };

  Result run_loop(const ControllerCallback* callback);
  MoveSetup move_setup(int index, double previous_target, double previous_direction) const;
  void begin_move(const MoveSetup& move);
  //! One move's sampled loop: appends its rows to r and its results to r.moves.
  void run_move(const MoveSetup& move, double t0, Result& r);
  //! The move's first results (before its loop).
  MoveResult move_result(const MoveSetup& move, double t0, const Result& r) const;
  //! Eq. 16 on the plant side: the stop reaches bridge and brake τ_d after the fire time.
  void actuate(const MoveSetup& move, double actuation_time);
  //! The sample's stop was latched: the learner's braking phase starts (on the measured angle).
  void record_stop(const MoveSetup& move, const Estimate<double>& est, double t, double current,
                   Result& r);
  //! σ of the landing the stop predicts at the command from `est` (landing_band.hpp) [rad]; NaN
  //! when the controller's landing is no prediction of its own, or after a fault.
  double predicted_error_std(const MoveSetup& move, const Estimate<double>& est) const noexcept;
  //! The move's landing (landing_, landing_fits_) from the brake alone's band at the command
  //! (brake_landing_std_) and the configured LandingParams.
  void choose_landing() noexcept;
  //! The observer's covariance of (θ̂, ω̂) under the sensor's white angle noise (one sample's σ:
  //! noise and quantization; the Kalman filter's own P).
  EstimateCovariance<double> estimate_covariance() const noexcept;
  //! The stop-to-stop scatter of the actuation the move's stop believes (landing_band.hpp's
  //! ActuationSpread): the learned one once this direction's spread rests on enough stops, else
  //! the ControllerBelief's.
  ActuationSpread<double> actuation_spread(const MoveSetup& move) const noexcept;
  //! Mode auto on a drive that cannot trim: the creep speed whose band fits the tolerance
  //! (creep_speed_for), 0 when the brake alone fits at the cruise or there is no choice [rad/s].
  double automatic_creep_speed(const MoveSetup& move) const noexcept;
  //! The learner's braking samples, and the bridge's cut-off dating the actuation.
  void record_braking(double t, const Measurement& meas, bool fault, double current, Result& r);
  //! The drive's power-on offset calibration (current_sensor.calibration_s > 0): the shaft at
  //! rest, the bridge off (i = 0) for that long before the first move; no rows (before t = 0).
  void calibrate_current_offset();
  //! The current the drive uses: the reading less its calibrated offset (the reading itself when
  //! uncalibrated), refining the offset when the bridge was off over the sample before [A].
  double drive_current(double measured, bool bridge_on) noexcept;
  //! The drive's voltage over the sample: its speed loop before the actuation, then motor
  //! braking or the blend's trim, else the bridge off.
  Applied drive_sample(const Command<double>& cmd, const Estimate<double>& est, double omega,
                       const Measurement& meas, double t, Result& r);
  //! One trajectory row.
  void append_row(Result& r, double t, double theta, double omega, const Measurement& meas,
                  const Estimate<double>& est, double current, const StopStep& step,
                  const Applied& applied);
  //! The rest watch of the sample; true once at rest for settle_time_s.
  bool watch_rest(MoveState& state, double t, double theta, double omega, double target,
                  double direction, const Measurement& meas) noexcept;
  //! The move's scalars and its MoveResult, once its loop has ended.
  void finish_move(const MoveSetup& move, const MoveState& state, double t0, double fault_before,
                   MoveResult mr, Result& r);
  //! Between moves: the learner or the correction takes the last move's stop.
  void learn(const MoveSetup& move, MoveResult& out);
  Measurement measure(double t, double theta, double omega) noexcept;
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
  SelectedController controller_{};  // the one selection of controller, predictor, mode
  StopLoop loop_{};                  // arm → step → latch, shared with the replay
  DriveIdentification identification_{};  // eq. 1 while the drive drives
  BlendTrim blend_{};                     // mode "blend": the motor's trim of the landing
  BrakeSupervision supervision_{};  // deceleration monitoring + motor braking (SS1)
  ActuationScatter scatter_{};      // each stop's true τ_d, τ_b, T_b
  ActuationDraw actuation_{};       // the latched stop's draw
  double predicted_error_std_{0.0};  // the latched stop's band [rad] (NaN: none)
  // The move's landing: Blend in mode blend; in mode auto chosen at the command (record_stop)
  LandingKind landing_{LandingKind::None};
  double brake_landing_std_{0.0};  // the brake alone's band at the command [rad]
  bool landing_fits_{false};
  bool trims() const noexcept { return landing_ == LandingKind::Blend; }
  bool trim_move_{false};  // the move may trim (mode blend, or auto where the trim's band fits)
  double creep_speed_{0.0};  // the move's creep speed, configured or chosen (mode auto) [rad/s]
  BrakingLearner<double, kLearnerCapacity> learner_{};
  BridgeCutoff<double> cutoff_{};  // the actuation instant in the measured current
  CurrentOffset<double> current_offset_{};  // the current reading's offset, bridge off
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
  //! last, predicted again with the model `identified` in its move (DriveIdentifier::apply());
  //! false when there is nothing to re-predict (no drive-aware stop) or the model does not
  //! configure.
  bool repredict_drive_motion(const PredictiveStopParams<double>& identified,
                              const MoveSetup& move, double& acceleration,
                              double& kick) const noexcept;
  double rest_angle_sum_{0.0};
  long rest_angle_count_{0};
};

}  // namespace predstop::sim
