#pragma once
//! \file types.hpp
//! Plain data shared by every core component: status codes, the state estimate a controller
//! consumes and the command it emits. Units are SI throughout (rad, rad/s, rad/s², s, N·m, kg·m²).

#include <cmath>
#include <cstdint>

#include "predstop/time.hpp"

// The core detects NaN and Inf inputs (a lost sensor, a broken estimate) and latches a fault
// that brakes. -ffast-math and -ffinite-math-only let the compiler assume there are none and
// delete those checks (a NaN measurement then no longer brakes): refuse to build under them.
// -fno-math-errno alone is fine (and recommended: std::sqrt becomes one instruction).
#if defined(__FAST_MATH__) || (defined(__FINITE_MATH_ONLY__) && __FINITE_MATH_ONLY__)
#error "predstop: built with -ffast-math or -ffinite-math-only, which remove the NaN/Inf checks of the safety contract; use -fno-math-errno instead"
#endif

namespace predstop {

//! Result of a configure() or step() call. Parameter errors name the offending field.
enum class Status : std::uint8_t {
  Ok = 0,
  InvalidInertia,          //!< inertia must be finite and > 0
  InvalidBrakeTorque,      //!< brake_torque must be finite and > 0
  InvalidDeadTime,         //!< dead_time must be finite and >= 0
  InvalidBrakeLag,         //!< brake_lag must be finite and >= 0
  InvalidSamplePeriod,     //!< sample_period must be finite and > 0
  InvalidTarget,           //!< target must be finite
  InvalidFriction,         //!< coulomb_torque / viscous_coefficient must be finite and >= 0
  InvalidGains,            //!< PID gains must be finite and >= 0
  InvalidOutputLimit,      //!< output_limit must be finite and > 0
  InvalidFilterTime,       //!< derivative_filter_time must be finite and >= 0
  InvalidRestSpeed,        //!< rest_speed must be finite and >= 0
  InvalidLoadTorque,       //!< load_torque finite with |load_torque| < brake_torque + coulomb_torque
  InvalidDeceleration,     //!< ramp deceleration must be finite and > 0
  InvalidBand,             //!< ramp final_band / hold_band must be finite and > 0
  NotConfigured,           //!< step() called before a successful configure()
  NonFiniteMeasurement,    //!< NaN or Inf in the measurement, or a measurement so large that a
                           //!< result would be: the controller commands a brake
  NotReached,              //!< event time: the target is never reached (no real positive root)
  AlreadyPassed,           //!< event time: the target lies behind the direction of motion
  Fault,                   //!< the controller is latched in its fault state
  OutlierRejected,         //!< observer: the sample was skipped by the outlier gate
  InvalidBandwidth,        //!< observer bandwidth must be finite, > 0 and bw·Ts <= 0.5
  InvalidLatency,          //!< observer latency must be finite and >= 0
  InvalidAccelerationFilterTime,  //!< acceleration_filter_time: finite, (tf + Ts)·bw >= 2
  InvalidOutlierGate,      //!< outlier_gate finite and >= 0, max_consecutive_outliers >= 1
  InvalidProcessNoise,     //!< Kalman process_noise (jerk spectral density) finite and > 0
  InvalidMeasurementNoise, //!< Kalman measurement_noise (angle variance) finite and > 0
  InvalidInitialUncertainty,  //!< Kalman initial speed/acceleration std finite and > 0
  NonIncreasingTime,       //!< observer: update() time did not increase; sample skipped
  InvalidCalibration,      //!< magnet calibration out of range (see validate(MagnetCalibration))
  InvalidFieldBand,        //!< decoder field band: need 0 <= field_low < 1 < field_high
  InvalidSingleChannelRange,  //!< single-channel range in (0, π/2], phase finite
  TooFewSamples,           //!< calibration: fewer samples than unknowns
  NonFiniteSample,         //!< calibration: NaN or Inf in the samples
  DegenerateEllipse,       //!< calibration: the (bx, by) samples do not determine an ellipse
  IncompleteTurn,          //!< calibration: the samples do not cover one full turn
  InvalidFireTimeFilter,   //!< predictive fire_time_filter must be finite and >= 0
  InvalidResistance,       //!< drive model resistance must be finite and > 0
  InvalidInductance,       //!< drive model inductance must be finite and > 0
  InvalidTorqueConstant,   //!< torque_constant must be finite and > 0
  InvalidBackEmf,          //!< drive model back_emf must be finite and > 0
  InvalidSupplyVoltage,    //!< drive model supply_voltage must be finite and > 0
  InvalidSpeedGains,       //!< drive model speed_kp / speed_ki must be finite and >= 0
  InvalidCruiseSpeed,      //!< drive model cruise_speed must be finite and non-zero
  InvalidStartAcceleration,  //!< drive model start_acceleration must be finite and > 0
  InvalidHorizon,          //!< drive-aware stop horizon must be finite and >= 0
  NonFiniteDriveSignal,    //!< NaN or Inf in the drive's signals: the controller brakes
  InvalidElectricalTimeConstant,  //!< current observer electrical_time_constant finite, >= 0
  InvalidForgetting,       //!< estimator forgetting factor must be in (0, 1]
  InvalidCovarianceBound,  //!< estimator prior std / covariance bound: finite and > 0
  InvalidPlausibilityBand, //!< estimator band: finite with min < max, prior inside
  BrakeFault,              //!< brake monitor: measured deceleration below the required share
  InvalidBrakeFraction,    //!< brake monitor fraction must be finite and in (0, 1]
  InvalidMonitorWindow,    //!< brake monitor window must be finite and > 0
  InvalidCoastDeceleration,  //!< brake monitor coast_deceleration finite, < the expected one
  InvalidMonitorHistory,   //!< brake monitor history must be finite and >= 0
  InvalidAngleNoise,       //!< brake monitor angle_noise must be finite and >= 0
  InvalidCruiseBandwidth,  //!< current observer cruise_bandwidth in [0, bandwidth], T_n > 0
  InvalidTorqueLimit,      //!< blend landing torque_limit must be finite and > 0
  InvalidTaperSpeed,       //!< blend landing taper_speed must be finite and > 0
  InvalidLandingFilterTime,  //!< blend landing filter_time must be finite and >= 0
  InvalidDisturbanceBandwidth,  //!< current observer bw_d >= 0, bw_d·Ts <= 0.5, gate >= 0
  InvalidStaticFriction,   //!< current observer static_torque >= 0, stribeck_speed > 0
  InvalidCurrentCorrection,  //!< current observer current_correction_bandwidth >= 0, ω_c·Ts <= 0.5
  InvalidDisturbanceHold,  //!< current observer disturbance_hold_speed finite and >= 0
  InvalidDisturbanceHoldTime,  //!< current observer disturbance_hold_time finite and >= 0
  InvalidAverageDelay,     //!< drive-aware stop average_delay finite and >= 0
  InvalidRestCompliance,   //!< predictive rest_compliance finite, >= 0, spring-back <= 0.1 rad
};

//! Human-readable message for a status (static storage, safe in the hot path).
constexpr const char* status_message(Status s) noexcept {
  switch (s) {
    case Status::Ok: return "ok";
    case Status::InvalidInertia: return "inertia: must be finite and > 0 [kg*m^2]";
    case Status::InvalidBrakeTorque: return "brake_torque: must be finite and > 0 [N*m]";
    case Status::InvalidDeadTime: return "dead_time: must be finite and >= 0 [s]";
    case Status::InvalidBrakeLag: return "brake_lag: must be finite and >= 0 [s]";
    case Status::InvalidSamplePeriod: return "sample_period: must be finite and > 0 [s]";
    case Status::InvalidTarget: return "target: must be finite [rad]";
    case Status::InvalidFriction:
      return "coulomb_torque/viscous_coefficient: must be finite and >= 0";
    case Status::InvalidGains: return "kp/ki/kd: must be finite and >= 0";
    case Status::InvalidOutputLimit: return "output_limit: must be finite and > 0";
    case Status::InvalidFilterTime: return "derivative_filter_time: must be finite and >= 0 [s]";
    case Status::InvalidRestSpeed: return "rest_speed: must be finite and >= 0 [rad/s]";
    case Status::InvalidLoadTorque:
      return "load_torque: must be finite with |load_torque| < brake_torque + coulomb_torque "
             "(the brake must hold the load) [N*m]";
    case Status::InvalidDeceleration: return "deceleration: must be finite and > 0 [rad/s^2]";
    case Status::InvalidBand: return "final_band/hold_band: must be finite and > 0 [rad]";
    case Status::NotConfigured: return "not configured: call configure() first";
    case Status::NonFiniteMeasurement:
      return "measurement is NaN or Inf, or so large that a result would be: braking";
    case Status::NotReached: return "target is not reached";
    case Status::AlreadyPassed: return "target already passed";
    case Status::Fault: return "controller is in its fault state";
    case Status::OutlierRejected: return "sample rejected by the outlier gate";
    case Status::InvalidBandwidth:
      return "bandwidth: must be finite and > 0 with bandwidth*sample_period <= 0.5 [rad/s]";
    case Status::InvalidLatency: return "latency: must be finite and >= 0 [s]";
    case Status::InvalidAccelerationFilterTime:
      return "acceleration_filter_time: must be finite with "
             "(acceleration_filter_time + sample_period)*bandwidth >= 2 [s]";
    case Status::InvalidOutlierGate:
      return "outlier_gate: must be finite and >= 0, max_consecutive_outliers >= 1";
    case Status::InvalidProcessNoise:
      return "process_noise: jerk spectral density must be finite and > 0 [rad^2/s^5]";
    case Status::InvalidMeasurementNoise:
      return "measurement_noise: angle variance must be finite and > 0 [rad^2]";
    case Status::InvalidInitialUncertainty:
      return "initial_speed_std/initial_acceleration_std: must be finite and > 0";
    case Status::NonIncreasingTime: return "time did not increase: sample skipped";
    case Status::InvalidCalibration:
      return "calibration: offsets/harmonics finite, amplitude and gain_ratio > 0, "
             "|phase| < pi/2, sum of k*(|a_k| + |b_k|) < 1";
    case Status::InvalidFieldBand:
      return "field_low/field_high: need 0 <= field_low < 1 < field_high (x amplitude)";
    case Status::InvalidSingleChannelRange:
      return "single_channel_range: must be in (0, pi/2] [rad], single_channel_phase finite";
    case Status::TooFewSamples: return "samples: fewer samples than unknowns of the fit";
    case Status::NonFiniteSample: return "samples: NaN or Inf in the calibration data";
    case Status::DegenerateEllipse:
      return "samples: the (bx, by) points do not determine an ellipse";
    case Status::IncompleteTurn:
      return "samples: must cover at least one full turn, evenly enough for 8 harmonics";
    case Status::InvalidFireTimeFilter: return "fire_time_filter: must be finite and >= 0 [s]";
    case Status::InvalidResistance: return "resistance: must be finite and > 0 [ohm]";
    case Status::InvalidInductance: return "inductance: must be finite and > 0 [H]";
    case Status::InvalidTorqueConstant: return "torque_constant: must be finite and > 0 [N*m/A]";
    case Status::InvalidBackEmf: return "back_emf: must be finite and > 0 [V*s/rad]";
    case Status::InvalidSupplyVoltage: return "supply_voltage: must be finite and > 0 [V]";
    case Status::InvalidSpeedGains: return "speed_kp/speed_ki: must be finite and >= 0";
    case Status::InvalidCruiseSpeed: return "cruise_speed: must be finite and non-zero [rad/s]";
    case Status::InvalidStartAcceleration:
      return "start_acceleration: must be finite and > 0 [rad/s^2]";
    case Status::InvalidHorizon: return "horizon: must be finite and >= 0 [s]";
    case Status::NonFiniteDriveSignal:
      return "drive signal (reference, integral, current or disturbance) is NaN or Inf: braking";
    case Status::InvalidElectricalTimeConstant:
      return "electrical_time_constant: must be finite and >= 0 [s]";
    case Status::InvalidForgetting: return "forgetting: must be in (0, 1]";
    case Status::InvalidCovarianceBound:
      return "prior_std/max_covariance_trace: must be finite and > 0";
    case Status::InvalidPlausibilityBand:
      return "band: bounds finite with min < max and the prior inside";
    case Status::BrakeFault:
      return "brake fault: measured deceleration below the required share of the expected one";
    case Status::InvalidBrakeFraction: return "fraction: must be finite and in (0, 1]";
    case Status::InvalidMonitorWindow: return "window: must be finite and > 0 [s]";
    case Status::InvalidCoastDeceleration:
      return "coast_deceleration: must be finite and < expected_deceleration [rad/s^2]";
    case Status::InvalidMonitorHistory: return "history: must be finite and >= 0 [s]";
    case Status::InvalidAngleNoise: return "angle_noise: must be finite and >= 0 [rad]";
    case Status::InvalidCruiseBandwidth:
      return "cruise_bandwidth: must be finite, >= 0 and <= bandwidth, with narrowing_time "
             "finite and > 0 when it is > 0 [rad/s]";
    case Status::InvalidTorqueLimit: return "torque_limit: must be finite and > 0 [N*m]";
    case Status::InvalidTaperSpeed: return "taper_speed: must be finite and > 0 [rad/s]";
    case Status::InvalidLandingFilterTime: return "filter_time: must be finite and >= 0 [s]";
    case Status::InvalidDisturbanceBandwidth:
      return "disturbance_bandwidth: must be finite and >= 0 with "
             "disturbance_bandwidth*sample_period <= 0.5 [rad/s], disturbance_gate finite and >= 0";
    case Status::InvalidStaticFriction:
      return "static_torque/stribeck_speed: static_torque finite and >= 0 [N*m], "
             "stribeck_speed finite and > 0 [rad/s]";
    case Status::InvalidCurrentCorrection:
      return "current_correction_bandwidth: must be finite and >= 0 with "
             "current_correction_bandwidth*sample_period <= 0.5 [rad/s]";
    case Status::InvalidDisturbanceHold:
      return "disturbance_hold_speed: must be finite and >= 0 [rad/s]";
    case Status::InvalidDisturbanceHoldTime:
      return "disturbance_hold_time: must be finite and >= 0 [s]";
    case Status::InvalidAverageDelay:
      return "average_delay: must be finite and >= 0 [s]";
    case Status::InvalidRestCompliance:
      return "rest_compliance: must be finite and >= 0, its spring-back C·2(T_b + T_c) <= 0.1 rad "
             "[rad/(N·m)]";
  }
  return "unknown status";
}

//! The parameter field a configure-time error refers to ("" for non-parameter statuses).
constexpr const char* status_field(Status s) noexcept {
  switch (s) {
    case Status::InvalidInertia: return "inertia";
    case Status::InvalidBrakeTorque: return "brake_torque";
    case Status::InvalidDeadTime: return "dead_time";
    case Status::InvalidBrakeLag: return "brake_lag";
    case Status::InvalidSamplePeriod: return "sample_period";
    case Status::InvalidTarget: return "target";
    case Status::InvalidFriction: return "coulomb_torque";
    case Status::InvalidGains: return "kp";
    case Status::InvalidOutputLimit: return "output_limit";
    case Status::InvalidFilterTime: return "derivative_filter_time";
    case Status::InvalidRestSpeed: return "rest_speed";
    case Status::InvalidLoadTorque: return "load_torque";
    case Status::InvalidDeceleration: return "deceleration";
    case Status::InvalidBand: return "final_band";
    case Status::InvalidBandwidth: return "bandwidth";
    case Status::InvalidLatency: return "latency";
    case Status::InvalidAccelerationFilterTime: return "acceleration_filter_time";
    case Status::InvalidOutlierGate: return "outlier_gate";
    case Status::InvalidProcessNoise: return "process_noise";
    case Status::InvalidMeasurementNoise: return "measurement_noise";
    case Status::InvalidInitialUncertainty: return "initial_speed_std";
    case Status::InvalidCalibration: return "calibration";
    case Status::InvalidFieldBand: return "field_low";
    case Status::InvalidSingleChannelRange: return "single_channel_range";
    case Status::InvalidFireTimeFilter: return "fire_time_filter";
    case Status::InvalidResistance: return "resistance";
    case Status::InvalidInductance: return "inductance";
    case Status::InvalidTorqueConstant: return "torque_constant";
    case Status::InvalidBackEmf: return "back_emf";
    case Status::InvalidSupplyVoltage: return "supply_voltage";
    case Status::InvalidSpeedGains: return "speed_kp";
    case Status::InvalidCruiseSpeed: return "cruise_speed";
    case Status::InvalidStartAcceleration: return "start_acceleration";
    case Status::InvalidHorizon: return "horizon";
    case Status::InvalidElectricalTimeConstant: return "electrical_time_constant";
    case Status::InvalidForgetting: return "forgetting";
    case Status::InvalidCovarianceBound: return "prior_std";
    case Status::InvalidPlausibilityBand: return "band";
    case Status::InvalidBrakeFraction: return "fraction";
    case Status::InvalidMonitorWindow: return "window";
    case Status::InvalidCoastDeceleration: return "coast_deceleration";
    case Status::InvalidMonitorHistory: return "history";
    case Status::InvalidAngleNoise: return "angle_noise";
    case Status::InvalidCruiseBandwidth: return "cruise_bandwidth";
    case Status::InvalidCurrentCorrection: return "current_correction_bandwidth";
    case Status::InvalidDisturbanceHold: return "disturbance_hold_speed";
    case Status::InvalidDisturbanceHoldTime: return "disturbance_hold_time";
    case Status::InvalidAverageDelay: return "average_delay";
    case Status::InvalidRestCompliance: return "rest_compliance";
    case Status::InvalidTorqueLimit: return "torque_limit";
    case Status::InvalidTaperSpeed: return "taper_speed";
    case Status::InvalidLandingFilterTime: return "filter_time";
    case Status::InvalidDisturbanceBandwidth: return "disturbance_bandwidth";
    case Status::InvalidStaticFriction: return "static_torque";
    case Status::TooFewSamples:
    case Status::NonFiniteSample:
    case Status::DegenerateEllipse:
    case Status::IncompleteTurn: return "samples";
    default: return "";
  }
}

//! Shaft state estimate at one sample, as delivered by the decoder + observer.
template <class Scalar>
struct Estimate {
  Time<Scalar> time{};     //!< sample instant t [s] (time.hpp: whole seconds + fraction in float)
  Scalar angle{0};         //!< θ, unwrapped [rad]
  Scalar speed{0};         //!< ω [rad/s]
  Scalar acceleration{0};  //!< ε (α) [rad/s²]; 0 if unknown
};

//! What a stopping controller asks of the drive.
enum class CommandKind : std::uint8_t {
  Drive = 0,       //!< keep driving at the cruise reference (no stop yet)
  Brake,           //!< issue the stop/brake command at Command::fire_time (or keep it applied)
  SpeedReference,  //!< drive the speed loop with Command::speed_reference (PID, ramp mode)
  TorqueReference, //!< drive the motor torque with Command::torque_reference (MPC)
  Hold,            //!< at rest: keep the brake applied
};

//! Phase of a stopping controller's state machine.
enum class StopPhase : std::uint8_t {
  Driving = 0,    //!< approaching the target, no command issued yet
  StopScheduled,  //!< brake command emitted with a fire time before the next sample
  Braking,        //!< brake command in effect, shaft still moving
  Stopped,        //!< shaft at rest after braking
  Fault,          //!< latched: non-finite input or misuse; the brake is commanded
};

//! Name of a phase (static storage).
constexpr const char* phase_name(StopPhase p) noexcept {
  switch (p) {
    case StopPhase::Driving: return "driving";
    case StopPhase::StopScheduled: return "stop_scheduled";
    case StopPhase::Braking: return "braking";
    case StopPhase::Stopped: return "stopped";
    case StopPhase::Fault: return "fault";
  }
  return "unknown";
}

//! A controller's output for one sample.
template <class Scalar>
struct Command {
  CommandKind kind{CommandKind::Drive};
  Time<Scalar> fire_time{};       //!< absolute instant to issue the brake command [s] (Brake)
  Scalar speed_reference{0};      //!< speed reference [rad/s] (SpeedReference)
  Scalar torque_reference{0};     //!< torque reference (TorqueReference) or feed-forward
                                  //!< added to the speed loop (SpeedReference) [N·m]
  Scalar predicted_stop_angle{0}; //!< where the shaft is predicted to come to rest [rad]
  Scalar predicted_overshoot{0};  //!< predicted travel past the target, >= 0 [rad]
  Status status{Status::Ok};
};

//! True when x is neither NaN nor ±Inf.
template <class Scalar>
constexpr bool is_finite(Scalar x) noexcept {
  return std::isfinite(x);
}

//! Sign of x as -1, 0 or +1.
template <class Scalar>
constexpr Scalar sign(Scalar x) noexcept {
  return static_cast<Scalar>((Scalar(0) < x) - (x < Scalar(0)));
}

}  // namespace predstop
