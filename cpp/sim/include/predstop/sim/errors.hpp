#pragma once
//! \file errors.hpp
//! Exceptions of the simulation library. The simulator is not real-time code: it validates its
//! configuration once and reports problems by throwing, with a message that names the field.

#include <stdexcept>
#include <string>
#include <utility>

#include "predstop/types.hpp"

namespace predstop::sim {

//! A configuration field is out of range. field() is its dotted path in the engine's config
//! (e.g. "current_observer.disturbance_hold_time"), reason() the rule it breaks, and what() is
//! "field: reason", e.g. "plant.inertia_kgm2: must be finite and > 0 [kg*m^2]".
class ConfigError : public std::invalid_argument {
 public:
  //! `field` breaks `reason`: what() is "field: reason".
  ConfigError(const std::string& field, const std::string& reason)
      : ConfigError(field, reason, field + ": " + reason) {}
  //! A core configure status of the component at `prefix` (e.g. "current_observer"): what() is
  //! "prefix." + status_message(s), field() "prefix." + status_field(s) (the first field when
  //! the message names several, e.g. "predictive.coulomb_torque" for
  //! "predictive.coulomb_torque/viscous_coefficient: …"), reason() the message after its ": ".
  ConfigError(const std::string& prefix, Status s)
      : ConfigError(*status_field(s) != '\0' ? prefix + "." + status_field(s) : prefix,
                    status_reason(s), prefix + "." + status_message(s)) {}

  //! Dotted path of the offending field in the engine's config.
  const std::string& field() const noexcept { return field_; }
  //! The rule the field breaks, with its unit (what() without "field: ").
  const std::string& reason() const noexcept { return reason_; }

 private:
  ConfigError(std::string field, std::string reason, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)), reason_(std::move(reason)) {}

  std::string field_;
  std::string reason_;
};

//! The CVODE integrator failed; what() carries CVODE's flag name, number and message.
class SimulationError : public std::runtime_error {
 public:
  SimulationError(int flag, const std::string& message)
      : std::runtime_error(message), flag_(flag) {}
  //! CVODE return flag (negative, e.g. CV_TOO_MUCH_WORK = -1).
  int flag() const noexcept { return flag_; }

 private:
  int flag_;
};

}  // namespace predstop::sim
