// predstop._core: the compiled half of the Python package. One file per area; no logic here.
#include <pybind11/pybind11.h>

#include "errors.hpp"

namespace py = pybind11;

namespace predstop::bindings {
void bind_core(py::module_& m);
void bind_magnet(py::module_& m);
void bind_drive(py::module_& m);
void bind_identification(py::module_& m);
#ifdef PREDSTOP_BINDINGS_HAVE_SIM
void bind_sim(py::module_& m);
void bind_replay(py::module_& m);
#endif
}  // namespace predstop::bindings

PYBIND11_MODULE(_core, m) {
  m.doc() = "predstop compiled core: controllers, event-time estimation, plant simulation";
  m.attr("__version__") = PREDSTOP_VERSION;
  predstop::bindings::register_errors(m);
  predstop::bindings::bind_core(m);
  predstop::bindings::bind_magnet(m);
  predstop::bindings::bind_drive(m);
  predstop::bindings::bind_identification(m);
#ifdef PREDSTOP_BINDINGS_HAVE_SIM
  predstop::bindings::bind_sim(m);
  predstop::bindings::bind_replay(m);
#endif
}
