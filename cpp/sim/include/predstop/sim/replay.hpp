#pragma once
//! \file replay.hpp
//! Replay of a recorded sensor log through the real-time pipeline of the core, sample by sample
//! and entirely in C++ (docs/design.md §3): the decoder (when raw field samples bx, by are
//! given, else the recorded angle), the configured observer, and the predictive stop with the
//! configuration's controller belief (constant-speed, eq. 12–16, or drive-aware). It runs the
//! experiment engine's per-sample stop loop (stop_loop.hpp) on the engine's selected controller
//! (selected_controller.hpp): the stop is armed once ω̂ points towards the target faster than
//! drive.stop_arm_speed_rad_s, a flagged or non-finite sample faults the observer and the
//! controller sees a non-finite estimate from then on, the first Brake command is latched.
//!
//! What the drive knows (for the drive-aware stop): the speed reference of its last update is
//! the log's reference one sample back (the engine's stop sees drive.reference() before the
//! drive's update of the sample); without a logged reference the drive's start ramp
//! (drive.cruise_speed_rad_s, drive.start_acceleration_rad_s2) is rebuilt. The PI integrator is
//! not logged: it is rebuilt by running the drive's own PI (sim::SpeedDrive) on that reference
//! and the replayed ω̂, until the stop is actuated (fire time + τ_d), as the engine does.

#include <cstddef>
#include <cstdint>
#include <limits>
#include <vector>

#include "predstop/magnet_decoder.hpp"
#include "predstop/sim/errors.hpp"
#include "predstop/sim/experiment_config.hpp"

namespace predstop::sim {

//! One recorded log as columns of equal length (pointers owned by the caller; optional ones
//! may be null). Times strictly increasing, evenly spaced by simulation.sample_period_s.
struct ReplayLog {
  std::size_t samples{0};
  const double* time_s{nullptr};                 //!< sample instants [s]
  const double* angle_rad{nullptr};              //!< measured angle [rad] (without bx, by)
  const double* bx{nullptr};                     //!< raw field channel x [any unit]
  const double* by{nullptr};                     //!< raw field channel y [same unit]
  const double* current_a{nullptr};              //!< measured motor current [A]
  const double* speed_reference_rad_s{nullptr};  //!< the drive's speed reference [rad/s]
};

//! Per sample what the pipeline saw and would have done, plus the latched stop.
struct ReplayResult {
  std::vector<double> theta_est_rad;       //!< θ̂ (extrapolated over the latency) [rad]
  std::vector<double> omega_est_rad_s;     //!< ω̂ [rad/s]
  std::vector<double> alpha_est_rad_s2;    //!< ε̂ [rad/s²]
  std::vector<double> event_time_s;        //!< t + τ_e, θ̂ + ω̂τ + ½ε̂τ² = θ_ref (eq. 8–10); NaN if none
  std::vector<double> fire_time_s;         //!< predicted command instant, NaN before arming [s]
  std::vector<double> rest_angle_rad;      //!< predicted rest angle, NaN before arming [rad]
  std::vector<double> angle_rad;           //!< the angle fed to the observer (decoded) [rad]
  std::vector<std::uint8_t> command_kind;  //!< CommandKind code
  std::vector<std::uint8_t> phase;         //!< StopPhase code
  std::vector<std::uint32_t> decoder_flags;  //!< DecoderFlag bits (NonFinite for a NaN angle)

  static constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  double command_time_s{kNaN};       //!< fire time of the latched stop, NaN without a stop
  double command_rest_angle_rad{kNaN};  //!< predicted rest angle of the latched stop [rad]
  std::ptrdiff_t command_sample{-1};    //!< sample that latched the stop, −1 without
  double fault_time_s{kNaN};            //!< first faulted sample [s], NaN without a fault
  Status fault_status{Status::Ok};      //!< the controller's latched fault reason
};

//! Replay `log` with the configuration's observer and predictive stop (config.controller must
//! be Predictive; ConfigError otherwise or for bad parameters). With bx and by, `decoder` decodes
//! them (ConfigError if it is null or invalid). Non-finite inputs are data, not errors: they fault
//! the pipeline as in the engine. Throws ConfigError for a log whose columns are missing.
ReplayResult replay(const ExperimentConfig& config, const ReplayLog& log,
                    const MagnetDecoderParams<double>* decoder = nullptr);

}  // namespace predstop::sim
