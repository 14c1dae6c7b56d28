// The module's Python exceptions. ParameterError is a ValueError whose instances carry .field
// (the offending field: a dotted engine-config path such as
// "current_observer.disturbance_hold_time", or an argument name) and .reason (the rule it
// breaks); str() is the message, "field: reason". Errors the Python package raises with a message
// only have .field and .reason None.
#include <pybind11/eval.h>
#include <pybind11/pybind11.h>

#include "errors.hpp"

namespace py = pybind11;

namespace predstop::bindings {
namespace {

constexpr const char* kParameterError = R"(
class ParameterError(ValueError):
    """An invalid parameter: .field names it (for the engine, its dotted path in the engine's
    config, e.g. "current_observer.disturbance_hold_time"), .reason is the rule it breaks and
    str() is "field: reason". Raised with a message only, .field and .reason are None."""

    def __init__(self, message, field=None, reason=None):
        super().__init__(message)
        self.field = field
        self.reason = reason

    def __reduce__(self):  # picklable across worker processes, .field and .reason included
        return (type(self), (str(self), self.field, self.reason))
)";

// The Python class, created once at import and kept for the life of the process.
PyObject* parameter_error_type = nullptr;

}  // namespace

void register_errors(py::module_& m) {
  py::dict scope;
  scope["__builtins__"] = py::module_::import("builtins");
  scope["__name__"] = m.attr("__name__");
  py::exec(kParameterError, scope);
  py::object cls = scope["ParameterError"];
  m.attr("ParameterError") = cls;
  parameter_error_type = cls.inc_ref().ptr();
  py::register_exception_translator([](std::exception_ptr p) {
    try {
      if (p) std::rethrow_exception(p);
    } catch (const ParameterError& e) {
      py::handle type(parameter_error_type);
      py::object exc = type(e.what(), e.field(), e.reason());
      PyErr_SetObject(parameter_error_type, exc.ptr());
    }
  });
  py::register_exception<SimulationError>(m, "SimulationError", PyExc_RuntimeError);
}

}  // namespace predstop::bindings
