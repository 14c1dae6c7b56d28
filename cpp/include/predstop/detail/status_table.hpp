#pragma once
//! \file status_table.hpp
//! The one list of status codes. types.hpp generates from it `enum class Status`, status_message(),
//! status_name(), status_field(), status_reason() and kStatusCount; the Python bindings generate
//! `_core.Status`.
//!
//! Adding a status is one row, X(...) ending in a backslash, inserted at the END of the list
//! (above its last line), and nothing else: enum, texts, count and the Python enum follow.
//! Never insert or reorder rows above: a row's position is its numeric value. Two branches that
//! each append a row conflict only in text; keep both rows, in merge order.
//!
//! Each row is X(Enumerator, snake_name, "field", "message"):
//! - Enumerator: the C++ name; its position in the list is its value (Ok = 0).
//! - snake_name: status_name() (a fault reason such as "non_finite_measurement"); the Python
//!   member is its upper case (NON_FINITE_MEASUREMENT).
//! - "field": the parameter the status refers to (the first one when the message names several,
//!   e.g. "coulomb_torque" for "coulomb_torque/viscous_coefficient: …"); "" for a status that is
//!   not about a parameter (a fault, an event-time result, a skipped sample).
//! - "message": status_message(); a parameter status starts with its field(s) and ": ".

// clang-format off
#define PREDSTOP_STATUS_LIST(X) \
  X(Ok, ok, "",                                                                                    \
    "ok")                                                                                          \
  X(InvalidInertia, invalid_inertia, "inertia",                                                    \
    "inertia: must be finite and > 0 [kg*m^2]")                                                    \
  X(InvalidBrakeTorque, invalid_brake_torque, "brake_torque",                                      \
    "brake_torque: must be finite and > 0 [N*m]")                                                  \
  X(InvalidDeadTime, invalid_dead_time, "dead_time",                                               \
    "dead_time: must be finite and >= 0 [s]")                                                      \
  X(InvalidBrakeLag, invalid_brake_lag, "brake_lag",                                               \
    "brake_lag: must be finite and >= 0 [s]")                                                      \
  X(InvalidSamplePeriod, invalid_sample_period, "sample_period",                                   \
    "sample_period: must be finite and > 0 [s]")                                                   \
  X(InvalidTarget, invalid_target, "target",                                                       \
    "target: must be finite [rad]")                                                                \
  X(InvalidFriction, invalid_friction, "coulomb_torque",                                           \
    "coulomb_torque/viscous_coefficient: must be finite and >= 0")                                 \
  X(InvalidGains, invalid_gains, "kp",                                                             \
    "kp/ki/kd: must be finite and >= 0")                                                           \
  X(InvalidOutputLimit, invalid_output_limit, "output_limit",                                      \
    "output_limit: must be finite and > 0")                                                        \
  X(InvalidFilterTime, invalid_filter_time, "derivative_filter_time",                              \
    "derivative_filter_time: must be finite and >= 0 [s]")                                         \
  X(InvalidRestSpeed, invalid_rest_speed, "rest_speed",                                            \
    "rest_speed: must be finite and >= 0 [rad/s]")                                                 \
  X(InvalidLoadTorque, invalid_load_torque, "load_torque",                                         \
    "load_torque: must be finite with |load_torque| < brake_torque + coulomb_torque "              \
    "(the brake must hold the load) [N*m]")                                                        \
  X(InvalidDeceleration, invalid_deceleration, "deceleration",                                     \
    "deceleration: must be finite and > 0 [rad/s^2]")                                              \
  X(InvalidBand, invalid_band, "final_band",                                                       \
    "final_band/hold_band: must be finite and > 0 [rad]")                                          \
  X(NotConfigured, not_configured, "",                                                             \
    "not configured: call configure() first")                                                      \
  X(NonFiniteMeasurement, non_finite_measurement, "",                                              \
    "measurement is NaN or Inf, or so large that a result would be: braking")                      \
  X(NotReached, not_reached, "",                                                                   \
    "target is not reached")                                                                       \
  X(AlreadyPassed, already_passed, "",                                                             \
    "target already passed")                                                                       \
  X(Fault, fault, "",                                                                              \
    "controller is in its fault state")                                                            \
  X(OutlierRejected, outlier_rejected, "",                                                         \
    "sample rejected by the outlier gate")                                                         \
  X(InvalidBandwidth, invalid_bandwidth, "bandwidth",                                              \
    "bandwidth: must be finite and > 0 with bandwidth*sample_period <= 0.5 [rad/s]")               \
  X(InvalidLatency, invalid_latency, "latency",                                                    \
    "latency: must be finite and >= 0 [s]")                                                        \
  X(InvalidAccelerationFilterTime, invalid_acceleration_filter_time, "acceleration_filter_time",   \
    "acceleration_filter_time: must be finite with "                                               \
    "(acceleration_filter_time + sample_period)*bandwidth >= 2 [s]")                               \
  X(InvalidOutlierGate, invalid_outlier_gate, "outlier_gate",                                      \
    "outlier_gate: must be finite and >= 0 (0 = off)")                                            \
  X(InvalidProcessNoise, invalid_process_noise, "process_noise",                                   \
    "process_noise: jerk spectral density must be finite and > 0 [rad^2/s^5]")                     \
  X(InvalidMeasurementNoise, invalid_measurement_noise, "measurement_noise",                       \
    "measurement_noise: angle variance must be finite and > 0 [rad^2]")                            \
  X(InvalidInitialUncertainty, invalid_initial_uncertainty, "initial_speed_std",                   \
    "initial_speed_std/initial_acceleration_std: must be finite and > 0")                          \
  X(NonIncreasingTime, non_increasing_time, "",                                                    \
    "time did not increase: sample skipped")                                                       \
  X(InvalidCalibration, invalid_calibration, "calibration",                                        \
    "calibration: offsets/harmonics finite, amplitude and gain_ratio > 0, "                        \
    "|phase| < pi/2, sum of k*(|a_k| + |b_k|) < 1")                                                \
  X(InvalidFieldBand, invalid_field_band, "field_low",                                             \
    "field_low/field_high: need 0 <= field_low < 1 < field_high (x amplitude)")                    \
  X(InvalidSingleChannelRange, invalid_single_channel_range, "single_channel_range",               \
    "single_channel_range: must be in (0, pi/2] [rad], single_channel_phase finite")               \
  X(TooFewSamples, too_few_samples, "samples",                                                     \
    "samples: fewer samples than unknowns of the fit")                                             \
  X(NonFiniteSample, non_finite_sample, "samples",                                                 \
    "samples: NaN or Inf in the calibration data")                                                 \
  X(DegenerateEllipse, degenerate_ellipse, "samples",                                              \
    "samples: the (bx, by) points do not determine an ellipse")                                    \
  X(IncompleteTurn, incomplete_turn, "samples",                                                    \
    "samples: must cover at least one full turn, evenly enough for 8 harmonics")                   \
  X(InvalidFireTimeFilter, invalid_fire_time_filter, "fire_time_filter",                           \
    "fire_time_filter: must be finite and >= 0 [s]")                                               \
  X(InvalidResistance, invalid_resistance, "resistance",                                           \
    "resistance: must be finite and > 0 [ohm]")                                                    \
  X(InvalidInductance, invalid_inductance, "inductance",                                           \
    "inductance: must be finite and > 0 [H]")                                                      \
  X(InvalidTorqueConstant, invalid_torque_constant, "torque_constant",                             \
    "torque_constant: must be finite and > 0 [N*m/A]")                                             \
  X(InvalidBackEmf, invalid_back_emf, "back_emf",                                                  \
    "back_emf: must be finite and > 0 [V*s/rad]")                                                  \
  X(InvalidSupplyVoltage, invalid_supply_voltage, "supply_voltage",                                \
    "supply_voltage: must be finite and > 0 [V]")                                                  \
  X(InvalidSpeedGains, invalid_speed_gains, "speed_kp",                                            \
    "speed_kp/speed_ki: must be finite and >= 0")                                                  \
  X(InvalidCruiseSpeed, invalid_cruise_speed, "cruise_speed",                                      \
    "cruise_speed: must be finite and non-zero [rad/s]")                                           \
  X(InvalidStartAcceleration, invalid_start_acceleration, "start_acceleration",                    \
    "start_acceleration: must be finite and > 0 [rad/s^2]")                                        \
  X(InvalidHorizon, invalid_horizon, "horizon",                                                    \
    "horizon: must be finite and >= 0 [s]")                                                        \
  X(NonFiniteDriveSignal, non_finite_drive_signal, "",                                             \
    "drive signal (reference, integral, current or disturbance) is NaN or Inf: braking")           \
  X(InvalidElectricalTimeConstant, invalid_electrical_time_constant, "electrical_time_constant",   \
    "electrical_time_constant: must be finite and >= 0 [s]")                                       \
  X(InvalidForgetting, invalid_forgetting, "forgetting",                                           \
    "forgetting: must be in (0, 1]")                                                               \
  X(InvalidCovarianceBound, invalid_covariance_bound, "prior_std",                                 \
    "prior_std/max_covariance_trace: must be finite and > 0")                                      \
  X(InvalidPlausibilityBand, invalid_plausibility_band, "band",                                    \
    "band: bounds finite with min < max and the prior inside")                                     \
  X(BrakeFault, brake_fault, "",                                                                   \
    "brake fault: measured deceleration below the required share of the expected one")             \
  X(InvalidBrakeFraction, invalid_brake_fraction, "fraction",                                      \
    "fraction: must be finite and in (0, 1]")                                                      \
  X(InvalidMonitorWindow, invalid_monitor_window, "window",                                        \
    "window: must be finite and > 0 [s]")                                                          \
  X(InvalidCoastDeceleration, invalid_coast_deceleration, "coast_deceleration",                    \
    "coast_deceleration: must be finite and < expected_deceleration [rad/s^2]")                    \
  X(InvalidMonitorHistory, invalid_monitor_history, "history",                                     \
    "history: must be finite and >= 0 [s]")                                                        \
  X(InvalidAngleNoise, invalid_angle_noise, "angle_noise",                                         \
    "angle_noise: must be finite and >= 0 [rad]")                                                  \
  X(InvalidCruiseBandwidth, invalid_cruise_bandwidth, "cruise_bandwidth",                          \
    "cruise_bandwidth: must be finite, >= 0 and <= bandwidth, with narrowing_time "                \
    "finite and > 0 when it is > 0 [rad/s]")                                                       \
  X(InvalidTorqueLimit, invalid_torque_limit, "torque_limit",                                      \
    "torque_limit: must be finite and > 0 [N*m]")                                                  \
  X(InvalidTaperSpeed, invalid_taper_speed, "taper_speed",                                         \
    "taper_speed: must be finite and > 0 [rad/s]")                                                 \
  X(InvalidLandingFilterTime, invalid_landing_filter_time, "filter_time",                          \
    "filter_time: must be finite and >= 0 [s]")                                                    \
  X(InvalidDisturbanceBandwidth, invalid_disturbance_bandwidth, "disturbance_bandwidth",           \
    "disturbance_bandwidth: must be finite and >= 0 with "                                         \
    "disturbance_bandwidth*sample_period <= 0.5 [rad/s], disturbance_gate finite and >= 0")        \
  X(InvalidStaticFriction, invalid_static_friction, "static_torque",                               \
    "static_torque/stribeck_speed: static_torque finite and >= 0 [N*m], "                          \
    "stribeck_speed finite and > 0 [rad/s]")                                                       \
  X(InvalidCurrentCorrection, invalid_current_correction, "current_correction_bandwidth",          \
    "current_correction_bandwidth: must be finite and >= 0 with "                                  \
    "current_correction_bandwidth*sample_period <= 0.5 [rad/s]")                                   \
  X(InvalidDisturbanceHold, invalid_disturbance_hold, "disturbance_hold_speed",                    \
    "disturbance_hold_speed: must be finite and >= 0 [rad/s]")                                     \
  X(InvalidDisturbanceHoldTime, invalid_disturbance_hold_time, "disturbance_hold_time",            \
    "disturbance_hold_time: must be finite and >= 0 [s]")                                          \
  X(InvalidAverageDelay, invalid_average_delay, "average_delay",                                   \
    "average_delay: must be finite and >= 0 [s]")                                                  \
  X(InvalidRestCompliance, invalid_rest_compliance, "rest_compliance",                             \
    "rest_compliance: must be finite and >= 0, its spring-back C·2(T_b + T_c) <= 0.1 rad "         \
    "[rad/(N·m)]")                                                                                 \
  X(InvalidIterations, invalid_iterations, "iterations",                                           \
    "iterations: must be in [1, 100]")                                                             \
  X(InvalidMinSamples, invalid_min_samples, "min_samples",                                         \
    "min_samples: must be >= 6")                                                                   \
  X(InvalidBrakeShare, invalid_brake_share, "brake_share",                                         \
    "brake_share: must be in [0, 1]")                                                              \
  X(InvalidMonitorSpread, invalid_monitor_spread, "deceleration_std",                              \
    "deceleration_std/brake_lag_std: must be finite and >= 0")                                     \
  X(InvalidDeadband, invalid_deadband, "deadband",                                                 \
    "deadband: must be finite and >= 0 [rad]")                                                     \
  X(InvalidCreepSpeed, invalid_creep_speed, "creep_speed",                                        \
    "creep_speed: must be finite, 0 (none) or > rest_speed [rad/s]")                                \
  X(InvalidCreepDeceleration, invalid_creep_deceleration, "creep_deceleration",                    \
    "creep_deceleration: must be finite and > 0 [rad/s^2]")                                        \
  X(InvalidCreepSettleTime, invalid_creep_settle_time, "creep_settle_time",                        \
    "creep_settle_time: must be finite and >= 0 [s]")                                              \
  X(InvalidLandingNoise, invalid_landing_noise, "angle_std",                                       \
    "angle_std/speed_std/disturbance_std/engage_z: must be finite and >= 0")                      \
  X(InvalidCurrentOffsetMemory, invalid_current_offset_memory, "memory_samples",                 \
    "memory_samples/settle_samples/max_offset: must be in [1, 1e6] / [0, 1000] / finite and > 0") \
  X(InvalidCutoffGate, invalid_cutoff_gate, "on_sigmas",                                          \
    "on_sigmas/decay_sigmas/on_samples/confirm_samples: must be > 3 / in [2, on_sigmas) / in [1, 1000] / in [1, 1000]") \
  X(InvalidCurrentSpikeGate, invalid_current_spike_gate, "current_spike_gate",                    \
    "current_spike_gate: must be finite and >= 0 (0 = off) [A]")                                   \
  X(InvalidMaxConsecutiveOutliers, invalid_max_consecutive_outliers, "max_consecutive_outliers",   \
    "max_consecutive_outliers: must be >= 1 [samples]")                                           \
  /* new rows go above this line */
// clang-format on
