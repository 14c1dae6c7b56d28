#pragma once
// Exceptions the bindings raise; registered as Python types by register_errors (errors.cpp).
#include <pybind11/pybind11.h>

#include <stdexcept>
#include <string>
#include <utility>

#include "predstop/types.hpp"

namespace predstop::bindings {

//! Invalid parameter; Python sees predstop.ParameterError (a ValueError) whose .field and
//! .reason are field() and reason() and whose str() is what(), "field: reason".
class ParameterError : public std::invalid_argument {
 public:
  //! `field` breaks `reason`: what() is "field: reason".
  ParameterError(const std::string& field, const std::string& reason)
      : ParameterError(field, reason, field + ": " + reason) {}
  //! With the message `what` as it is (an engine error whose what() names several fields).
  ParameterError(std::string field, std::string reason, const std::string& what)
      : std::invalid_argument(what), field_(std::move(field)), reason_(std::move(reason)) {}

  const std::string& field() const noexcept { return field_; }
  const std::string& reason() const noexcept { return reason_; }

 private:
  std::string field_;
  std::string reason_;
};

//! The plant integrator (CVODE) failed; Python sees predstop._core.SimulationError (a
//! RuntimeError) whose message carries CVODE's flag name, number and message.
struct SimulationError : std::runtime_error {
  using std::runtime_error::runtime_error;
};

//! Raise ParameterError for a non-Ok configure status; `where` names the component. Its field
//! is "where.<status_field>", its message "where.<status_message>".
inline void raise_if_error(Status s, const char* where) {
  if (s == Status::Ok) return;
  const std::string prefix(where);
  throw ParameterError(*status_field(s) != '\0' ? prefix + "." + status_field(s) : prefix,
                       status_reason(s), prefix + "." + status_message(s));
}

//! Registers ParameterError and SimulationError as predstop._core's Python exceptions.
void register_errors(pybind11::module_& m);

}  // namespace predstop::bindings
