#pragma once
//! \file paper.hpp
//! The reference scenario `paper` (docs/design.md §7): a small 12 V DC servo with a spring-applied
//! electromagnetic brake, a 12-bit magnetic angle sensor and a 1 kHz control loop, chosen so that
//! the purely reactive stop overshoots 6–8°, as the source paper reports (≈ 7.3° here: 2.8° during
//! the dead time, 0.6° during the brake lag, 3.8° braking distance, eq. 5). Every default of the
//! simulation's configuration structs comes from here; each number has its unit and source. How
//! the tuned ones were chosen: docs/notes/paper-constants.md.

namespace predstop::sim::paper {

inline constexpr double kPi = 3.14159265358979323846;
inline constexpr double kDegree = kPi / 180.0;  //!< [rad]

// --- mechanics (eq. 1–2) ------------------------------------------------------------------------
//! J [kg·m²]: rotor + hub + a small flywheel/load of a 22 mm class servo.
inline constexpr double inertia_kgm2 = 5e-4;
//! B [N·m·s/rad]: ball bearings + brush drag; small DC motor data sheets give 1e-6…1e-4.
inline constexpr double viscous_nm_s_per_rad = 1e-5;

// --- motor electrics: L di/dt = V − R i − K_e ω, T_m = K_t i -----------------------------------
//! R [Ω]: terminal resistance of a ~20 W, 12 V brushed DC motor (22 mm class).
inline constexpr double resistance_ohm = 2.0;
//! L [H]: terminal inductance of the same class; L/R = 0.25 ms ≪ Ts, so the plant is stiff.
inline constexpr double inductance_h = 5e-4;
//! K_t [N·m/A]: 20 mN·m/A, same class.
inline constexpr double torque_constant_nm_per_a = 0.02;
//! K_e [V·s/rad]: equals K_t in SI units (power balance).
inline constexpr double back_emf_v_s_per_rad = 0.02;
//! Bridge supply [V]: the motor's nominal voltage.
inline constexpr double supply_voltage_v = 12.0;

// --- LuGre friction (Canudas de Wit, Olsson, Åström, Lischinsky 1995) ---------------------------
//! T_c [N·m]: bearings + brushes, 10 % of the brake torque.
inline constexpr double coulomb_torque_nm = 2e-3;
//! T_s [N·m]: breakaway torque, 1.5 × T_c, a typical stiction ratio.
inline constexpr double static_torque_nm = 3e-3;
//! ω_s [rad/s]: Stribeck speed, a few % of the cruise speed.
inline constexpr double stribeck_speed_rad_s = 0.1;
//! σ0 [N·m/rad]: presliding deflection T_s/σ0 = 0.1 mrad (0.006°).
inline constexpr double bristle_stiffness_nm_per_rad = 30.0;
//! σ1 [N·m·s/rad] = √(σ0 J): damping ratio 0.5 of the presliding mode, as in the 1995 paper.
inline constexpr double bristle_damping_nm_s_per_rad = 0.12;

// --- brake: first-order lag after a dead time, friction-like contact ---------------------------
//! Full brake torque T_b [N·m]: a miniature spring-applied brake.
inline constexpr double brake_torque_nm = 0.02;
//! τ_b [s]: armature travel + coil decay of the brake.
inline constexpr double brake_lag_s = 5e-3;
//! z_b [rad]: pad deflection before sliding, like the LuGre bristle (0.006°).
inline constexpr double brake_presliding_rad = 1e-4;
//! τ_d [s]: command → bridge off and brake on: relay, driver and bus latency.
inline constexpr double dead_time_s = 0.02;

// --- load ---------------------------------------------------------------------------------------
//! T_L [N·m]: an unloaded shaft, as on the paper's bench.
inline constexpr double load_torque_nm = 0.0;

// --- drive: PI speed loop at the control rate ---------------------------------------------------
//! Ts [s]: 1 kHz sensor/observer/controller/drive loop.
inline constexpr double sample_period_s = 1e-3;
//! Approach speed [rad/s]: 23 rpm, a slow positioning move.
inline constexpr double cruise_speed_rad_s = 2.4;
//! Start ramp [rad/s²]: 0.1 s to cruise, needing J·25 = 12.5 mN·m.
inline constexpr double start_acceleration_rad_s2 = 25.0;
//! kp [V·s/rad] = ω_c J R / K_t for a speed-loop bandwidth ω_c = 20 rad/s.
inline constexpr double speed_kp_v_s_per_rad = 1.0;
//! ki [V/rad] = kp ω_c / 4: the PI zero at a quarter of ω_c.
inline constexpr double speed_ki_v_per_rad = 5.0;
//! Stop logic armed once under way [rad/s]: 10 % of cruise, > 10× the ω̂ noise at rest.
inline constexpr double stop_arm_speed_rad_s = 0.25;

// --- sensor: diametric magnet + Hall/MR angle sensor ------------------------------------------
//! Latency [s]: conversion + filter delay of an integrated angle sensor (5 µs–2 ms).
inline constexpr double sensor_latency_s = 1e-4;
//! White noise [rad]: 0.05° rms, an integrated Hall/MR angle sensor.
inline constexpr double sensor_white_noise_rms_rad = 0.05 * kDegree;
//! Colored noise [rad]: 0.01° rms slow drift (temperature, stray fields).
inline constexpr double sensor_colored_noise_rms_rad = 0.01 * kDegree;
//! Correlation time of that drift [s].
inline constexpr double sensor_colored_noise_time_s = 0.02;
//! Spike probability per sample: off in the reference run.
inline constexpr double sensor_spike_probability = 0.0;
//! Spike size when enabled [rad]: 1°, an EMI burst.
inline constexpr double sensor_spike_amplitude_rad = 1.0 * kDegree;
//! Resolution [bit]: 4096 counts/rev, 0.088° LSB.
inline constexpr int sensor_resolution_bits = 12;

// --- motor-current measurement (shunt + amplifier + ADC of the drive) --------------------------
//! White noise [A]: 5 mA rms, a 12-bit shunt front end with a little switching ripple (0.2 % of
//! the 2.5 A range); through K_t/J it is 0.2 rad/s² of acceleration noise.
inline constexpr double current_noise_rms_a = 5e-3;
//! Offset [A]: 0.5 mA left after the drive's zero-current calibration at power-up (amplifier drift).
inline constexpr double current_offset_a = 5e-4;
//! ADC resolution [bit]: 12 bits, the usual MCU ADC.
inline constexpr int current_adc_bits = 12;
//! ADC range ±[A]: 2.5 A, 3.4× the start-ramp current (0.73 A); LSB 1.2 mA.
inline constexpr double current_full_scale_a = 2.5;

// --- magnet path: diametric magnet, two-channel Hall/MR front end (eq. 11) ---------------------
//! B0 [T]: in-plane field of a 6 mm × 2.5 mm, 1.2 T diametric NdFeB disc 2 mm above its face
//! (magpylib, cli/predstop/magnet_field.py: 82 mT).
inline constexpr double magnet_amplitude_t = 0.082;
//! White noise per field channel [T]: 0.049° rms angle-equivalent at B0, like the angle sensor.
inline constexpr double magnet_field_noise_rms_t = 7e-5;
//! ADC resolution per channel [bit]: a 12-bit sensor front end.
inline constexpr int magnet_adc_bits = 12;
//! ADC full scale ±[T]: 2.4 × B0, so a field twice too strong (the decoder's upper band) is
//! still converted, not clipped. LSB 98 µT = 0.068° at B0.
inline constexpr double magnet_adc_full_scale_t = 0.2;
//! Single-channel mounting phase φ of eq. 11 [rad]: −45°, so the 90° move spans the middle of
//! the monotonic asin branch.
inline constexpr double magnet_single_channel_phase_rad = -45.0 * kDegree;
//! Readings of the calibration turn: one revolution, 0.5° apart (calibrate() wants the turn
//! closed within 1.5 steps; 720 readings average the noise to 0.004° per Fourier coefficient).
inline constexpr int magnet_calibration_samples = 720;

// --- observer, controllers and move -------------------------------------------------------------
//! Tracking-observer bandwidth [rad/s]: 5× the speed loop, bw·Ts = 0.1.
inline constexpr double observer_bandwidth_rad_s = 100.0;
//! Low-pass on dω̂/dt [s]: (tf + Ts)·bw = 10.1, well above the damping limit 2.
inline constexpr double observer_acceleration_filter_s = 0.1;
//! Kalman observer (observer kind Kalman): white-jerk spectral density q [rad²/s⁵], the best
//! predictive p99 of a sweep over 1e3…1e6 (docs/notes/paper-constants.md).
inline constexpr double kalman_jerk_psd_rad2_s5 = 1e4;
//! Kalman observer: measurement noise r [rad²] = (0.05°)², the sensor's white noise.
inline constexpr double kalman_measurement_noise_rad2 =
    sensor_white_noise_rms_rad * sensor_white_noise_rms_rad;
//! Kalman observer: prior σ of ω at lock [rad/s]: every move starts at rest; 4× below the stop
//! controllers' arming speed, so the first samples' noise does not arm them.
inline constexpr double kalman_initial_speed_std_rad_s = 0.1;
//! Kalman observer: prior σ of α at lock [rad/s²], the same reasoning (the start ramp is 25).
inline constexpr double kalman_initial_acceleration_std_rad_s2 = 1.0;
//! Current-input observer bandwidth [rad/s]: the current gives the acceleration, so the loop only
//! removes the model's residual (bw·Ts = 0.03; docs/notes/paper-constants.md).
inline constexpr double current_observer_bandwidth_rad_s = 30.0;
//! Narrowing of that pole while the shaft keeps moving [rad/s], [s]: 30 → 15 rad/s at 0.3 s
//! (docs/notes/paper-constants.md).
inline constexpr double current_observer_cruise_bandwidth_rad_s = 15.0;
inline constexpr double current_observer_narrowing_time_s = 0.3;
//! Current observer: the disturbance state's own pole [rad/s]; 0 = a triple pole at the bandwidth.
//! A known plant leaves d̂ little to do: halves the angle noise in ω̂ (docs/notes/paper-constants.md).
inline constexpr double current_observer_disturbance_bandwidth_rad_s = 2.0;
//! Current observer: innovations' mean (in its σ) beyond which the d pole widens [1].
inline constexpr double current_observer_disturbance_gate = 4.5;
//! Current observer: from the breakaway until |ω̂| reaches this, d̂ is held [rad/s]: 5 ω_s, past
//! the Stribeck region the observer's friction curve lacks (docs/notes/paper-constants.md).
inline constexpr double current_observer_disturbance_hold_speed_rad_s = 0.5;
//! Current observer: d̂ is also held for this long from the breakaway [s], while the start's lag of
//! ω̂ decays with the wide pole (docs/notes/paper-constants.md).
inline constexpr double current_observer_disturbance_hold_time_s = 0.2;
//! Current observer: the measured current corrects the voltage model's through a filter at this
//! [rad/s]: R's thermal drift and the offset are slow (docs/notes/paper-constants.md).
inline constexpr double current_observer_correction_bandwidth_rad_s = 0.5;
//! Braking learner: σ of the spring-back once at rest [rad]: the pads' and bearings' presliding,
//! ~0.2–0.3 mrad (docs/notes/paper-constants.md).
inline constexpr double learner_settle_prior_std_rad = 3e-4;
//! Braking learner: random-walk σ of a per stop [rad/s²] (the core's default: 0.1); a constant plant
//! needs little beside the trend (docs/notes/paper-constants.md).
inline constexpr double learner_deceleration_drift_std_rad_s2 = 0.03;
//! Drive-aware stop: look-ahead for the averaged command instant beyond the next sample [s].
inline constexpr double prediction_horizon_s = 0.1;
//! Drive-aware stop: the command instant's average starts this long after the move's first
//! prediction [s], past the observer's start transient (docs/notes/paper-constants.md).
inline constexpr double fire_time_average_delay_s = 0.1;
//! Predictive stop: time constant of the averaged command instant t + τ [s]: one sample's
//! prediction scatters by ≈ 0.8 ms (docs/notes/paper-constants.md).
inline constexpr double predictive_fire_time_filter_s = 0.06;
//! Predictive stop: spring-back at rest per braking torque C [rad/(N·m)]: the pads and bearings
//! relax by 0.0044–0.0046° from J·a = 0.022 N·m, measured noise-free (docs/notes/paper-constants.md).
inline constexpr double predictive_rest_compliance_rad_per_nm = 3.5e-3;
//! |ω̂| the stop controllers call "at rest" [rad/s]: > 3× the ω̂ noise.
inline constexpr double controller_rest_speed_rad_s = 0.05;
//! Ramp mode (Fig. 2–3): deceleration a_r of the reference ramp [rad/s²]: ≈ 2.5 % mean speed error,
//! the re-planning loop's gain ≤ 12 1/s below the 20 rad/s speed loop (docs/notes/paper-constants.md).
inline constexpr double ramp_deceleration_rad_s2 = 7.0;
//! Ramp mode: remaining distance of the linear final approach [rad] (5.7°), entered at
//! ω_ref = 1.2 rad/s; slope √(2a_r/band) = 12 1/s, time constant 85 ms.
inline constexpr double ramp_final_band_rad = 0.1;
//! Ramp mode: |θ̂ − θ_ref| within which the brake may hold [rad] (0.11°, > 2× the θ̂ noise).
inline constexpr double ramp_hold_band_rad = 0.002;
//! θ_ref [rad]: 90° from rest at 0.
inline constexpr double target_rad = 90.0 * kDegree;

// --- brake supervision: deceleration monitoring of the stop (IEC 61800-5-2 SS1) ----------------
//! The drive checks every brake stop (brake_supervision.hpp): on in the reference run.
inline constexpr bool brake_monitor_on = true;
//! Required share of the expected deceleration [1]: the threshold (30 rad/s²) midway between a
//! healthy brake's 44 and a 30 % brake's 16 rad/s² (docs/notes/paper-constants.md).
inline constexpr double brake_monitor_fraction = 0.68;
//! The monitor's first judgement (its suspicion) is at the last sample at or before the actuation
//! + τ_b + this [s]: 20 ms, the acceptance's time for a weak brake to be acted upon, whatever the
//! sample period; heavier or noisier drives need more.
inline constexpr double brake_monitor_window_s = 0.02;
//! How far before the actuation the monitor's fit of the angle reaches back [s]: 60 ms of the
//! approach pin down the speed the brake has to remove.
inline constexpr double brake_monitor_history_s = 0.06;
//! Bandwidth of the safety channel's own speed estimate [rad/s]: a tracking observer on the angle,
//! independent of the control observer (direction, rest, motor braking, outlier gate).
inline constexpr double brake_monitor_bandwidth_rad_s = 150.0;
//! Outlier gate of the safety channel's observer [rad]: 1°, 20× the sensor's noise and 7× a sample's
//! travel at cruise, so a spike does not read as a deceleration step.
inline constexpr double brake_monitor_outlier_gate_rad = 1.0 * kDegree;
//! Motor braking torque on a BrakeFault [N·m]: 0 = off in the reference run (the stop is the
//! brake's; motor braking is the drive's option, e.g. 0.02 = the brake's own torque).
inline constexpr double motor_braking_torque_nm = 0.0;
//! Share of its torque the true brake delivers [1]: a healthy brake (fault injection: < 1).
inline constexpr double brake_delivered_fraction = 1.0;

// --- simulation ---------------------------------------------------------------------------------
//! Longest run [s]; a run ends early once at rest.
inline constexpr double duration_s = 2.0;
//! CVODE relative tolerance [1]: with the voltage response (voltage_response.hpp) the landing
//! is converged to 1e-5° (max over 30 `paper` runs against rtol 1e-8: 1.1e-5°).
inline constexpr double rtol = 1e-7;
//! CVODE absolute tolerance, every state in SI units.
inline constexpr double atol = 1e-9;
//! CVODE internal steps allowed per sample (a sample takes ≈ 3 while driving).
inline constexpr long max_steps = 5000;
//! At rest this long [s] → the run ends.
inline constexpr double settle_time_s = 0.1;
//! |ω| at or below which the shaft is at rest [rad/s].
inline constexpr double rest_speed_rad_s = 1e-3;

}  // namespace predstop::sim::paper
