// Bindings of the log replay (predstop/sim/replay.hpp): arrays in, a dict of arrays out; the
// per-sample loop is C++. Config errors raise ParameterError naming the field.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <vector>

#include "errors.hpp"
#include "predstop/sim/replay.hpp"

namespace py = pybind11;

namespace predstop::bindings {
namespace {

namespace ps = predstop::sim;
using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

template <class T>
py::array_t<T> to_array(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

// A 1-D column of `n` samples (n = 0: the first column sets it), or null when absent.
const double* column(const std::optional<Array>& a, const char* name, std::size_t& n) {
  if (!a) return nullptr;
  if (a->ndim() != 1) throw ParameterError(name, "must be a one-dimensional array");
  const auto size = static_cast<std::size_t>(a->size());
  if (n == 0) n = size;
  if (size != n)
    throw ParameterError(name, "length " + std::to_string(size) + " differs from time_s (" +
                                   std::to_string(n) + ")");
  return a->data();
}

}  // namespace

void bind_replay(py::module_& m) {
  m.def(
      "replay",
      [](const ps::ExperimentConfig& config, const Array& time_s,
         const std::optional<Array>& angle_rad, const std::optional<Array>& bx,
         const std::optional<Array>& by, const std::optional<Array>& current_a,
         const std::optional<Array>& speed_reference_rad_s,
         const std::optional<MagnetDecoderParams<double>>& decoder) {
        ps::ReplayLog log;
        std::size_t n = 0;
        log.time_s = column(std::optional<Array>(time_s), "time_s", n);
        if (n == 0) throw ParameterError("time_s", "no samples");
        log.samples = n;
        log.angle_rad = column(angle_rad, "angle_rad", n);
        log.bx = column(bx, "bx", n);
        log.by = column(by, "by", n);
        log.current_a = column(current_a, "current_a", n);
        log.speed_reference_rad_s = column(speed_reference_rad_s, "speed_reference_rad_s", n);
        ps::ReplayResult r;
        {
          py::gil_scoped_release release;
          try {
            r = ps::replay(config, log, decoder ? &*decoder : nullptr);
          } catch (const ps::ConfigError& e) {
            throw ParameterError(e.field(), e.reason(), e.what());
          }
        }
        py::dict d;
        d["theta_est_rad"] = to_array(r.theta_est_rad);
        d["omega_est_rad_s"] = to_array(r.omega_est_rad_s);
        d["alpha_est_rad_s2"] = to_array(r.alpha_est_rad_s2);
        d["event_time_s"] = to_array(r.event_time_s);
        d["fire_time_s"] = to_array(r.fire_time_s);
        d["rest_angle_rad"] = to_array(r.rest_angle_rad);
        d["angle_rad"] = to_array(r.angle_rad);
        d["command_kind"] = to_array(r.command_kind);
        d["phase"] = to_array(r.phase);
        d["decoder_flags"] = to_array(r.decoder_flags);
        d["command_time_s"] = r.command_time_s;
        d["command_rest_angle_rad"] = r.command_rest_angle_rad;
        d["command_sample"] = static_cast<long long>(r.command_sample);
        d["fault_time_s"] = r.fault_time_s;
        d["fault_status"] = r.fault_status;
        return d;
      },
      py::arg("config"), py::arg("time_s"), py::arg("angle_rad") = py::none(),
      py::arg("bx") = py::none(), py::arg("by") = py::none(), py::arg("current_a") = py::none(),
      py::arg("speed_reference_rad_s") = py::none(), py::arg("decoder") = py::none(),
      "Replay a recorded log through the core's pipeline (decoder when bx, by and `decoder` are "
      "given, else angle_rad; the configured observer; the predictive stop of config), sample by "
      "sample in C++. Returns a dict of per-sample arrays (theta_est_rad, omega_est_rad_s, "
      "alpha_est_rad_s2, event_time_s, fire_time_s, rest_angle_rad, angle_rad, command_kind, "
      "phase, decoder_flags) and the latched stop (command_time_s, command_rest_angle_rad, "
      "command_sample, fault_time_s, fault_status).");
}

}  // namespace predstop::bindings
