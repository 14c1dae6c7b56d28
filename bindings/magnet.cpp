// Bindings of the magnet decoder, calibration and observers (double precision). Loops over
// numpy arrays run in C++; configure errors raise ParameterError naming the field.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>

#include <cstdint>
#include <optional>
#include <string>
#include <tuple>

#include "errors.hpp"
#include "predstop/calibration.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/observer.hpp"

namespace py = pybind11;

namespace predstop::bindings {
namespace {

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

using Vector = py::detail::unchecked_reference<double, 1>;

//! A 1-D array argument `name`, of the length of argument `like` when that is given.
Vector vector_of(const Array& a, const char* name, const char* like = nullptr,
                 py::ssize_t length = 0) {
  if (a.ndim() != 1) throw ParameterError(name, "must be one-dimensional");
  if (like != nullptr && a.shape(0) != length)
    throw ParameterError(name, "length " + std::to_string(a.shape(0)) + " differs from " + like +
                                   " (" + std::to_string(length) + ")");
  return a.unchecked<1>();
}

//! update() over arrays of samples → (angle, speed, acceleration) estimate arrays.
template <class Observer>
std::tuple<Array, Array, Array> update_many(Observer& self, const Array& time,
                                            const Array& measured_angle) {
  const Vector t = vector_of(time, "time");
  const Vector m = vector_of(measured_angle, "measured_angle", "time", t.shape(0));
  const py::ssize_t n = t.shape(0);
  Array angle(n), speed(n), acceleration(n);
  auto a = angle.mutable_unchecked<1>();
  auto w = speed.mutable_unchecked<1>();
  auto e = acceleration.mutable_unchecked<1>();
  for (py::ssize_t i = 0; i < n; ++i) {
    self.update(t(i), m(i));
    const Estimate<double> est = self.estimate();
    a(i) = est.angle;
    w(i) = est.speed;
    e(i) = est.acceleration;
  }
  return {angle, speed, acceleration};
}

void bind_tracking_observer(py::module_& m) {
  using OP = TrackingObserverParams<double>;
  using TO = TrackingObserver<double>;
  py::class_<OP>(m, "TrackingObserverParams",
                 "type-II tracking observer (kp = 2·bw, ki = bw²) with acceleration feed-forward")
      .def(py::init<>())
      .def_readwrite("bandwidth", &OP::bandwidth, "bw [rad/s]")
      .def_readwrite("sample_period", &OP::sample_period, "Ts [s]")
      .def_readwrite("latency", &OP::latency, "measurement age [s]")
      .def_readwrite("acceleration_filter_time", &OP::acceleration_filter_time,
                     "[s]; needs (tf + Ts)·bw >= 2")
      .def_readwrite("outlier_gate", &OP::outlier_gate, "[rad], 0 = off")
      .def_readwrite("max_consecutive_outliers", &OP::max_consecutive_outliers);
  m.def("acceleration_noise_gain", &acceleration_noise_gain<double>, py::arg("params"),
        "σ of α̂ per unit σ of white angle noise [rad/s² per rad]");
  py::class_<TO>(m, "TrackingObserver")
      .def(py::init([](const OP& p) {
             TO o;
             raise_if_error(o.configure(p), "TrackingObserverParams");
             return o;
           }),
           py::arg("params"))
      .def("reset", &TO::reset, py::arg("speed") = 0.0)
      .def("update", &TO::update, py::arg("time"), py::arg("measured_angle"))
      .def("update_many", &update_many<TO>, py::arg("time"), py::arg("measured_angle"),
           "update over arrays → (angle, speed, acceleration) estimates")
      .def("estimate", &TO::estimate)
      .def_property_readonly("faulted", &TO::faulted)
      .def_property_readonly("consecutive_outliers", &TO::consecutive_outliers);
}

void bind_kalman_observer(py::module_& m) {
  using KP = KalmanObserverParams<double>;
  using KO = KalmanObserver<double>;
  py::class_<KP>(m, "KalmanObserverParams", "Kalman filter on (θ, ω, α), white-jerk model")
      .def(py::init<>())
      .def_readwrite("process_noise", &KP::process_noise, "q, jerk spectral density [rad²/s⁵]")
      .def_readwrite("measurement_noise", &KP::measurement_noise, "r, angle variance [rad²]")
      .def_readwrite("latency", &KP::latency, "measurement age [s]")
      .def_readwrite("outlier_gate", &KP::outlier_gate, "normalized innovation [σ], 0 = off")
      .def_readwrite("max_consecutive_outliers", &KP::max_consecutive_outliers)
      .def_readwrite("initial_speed_std", &KP::initial_speed_std, "[rad/s]")
      .def_readwrite("initial_acceleration_std", &KP::initial_acceleration_std, "[rad/s²]");
  py::class_<KO>(m, "KalmanObserver")
      .def(py::init([](const KP& p) {
             KO o;
             raise_if_error(o.configure(p), "KalmanObserverParams");
             return o;
           }),
           py::arg("params"))
      .def("reset", &KO::reset, py::arg("speed") = 0.0)
      .def("update", &KO::update, py::arg("time"), py::arg("measured_angle"))
      .def("update_many", &update_many<KO>, py::arg("time"), py::arg("measured_angle"),
           "update over arrays → (angle, speed, acceleration) estimates")
      .def("estimate", &KO::estimate)
      .def_property_readonly("covariance",
                             [](const KO& self) {
                               py::array_t<double> p({3, 3});
                               auto v = p.mutable_unchecked<2>();
                               for (py::ssize_t i = 0; i < 3; ++i)
                                 for (py::ssize_t j = 0; j < 3; ++j)
                                   v(i, j) = self.covariance()(i, j);
                               return p;
                             },
                             "3×3 covariance of (θ, ω, α)")
      .def_property_readonly("faulted", &KO::faulted)
      .def_property_readonly("consecutive_outliers", &KO::consecutive_outliers);
}

void bind_decoder(py::module_& m) {
  using MC = MagnetCalibration<double>;
  py::class_<MC>(m, "MagnetCalibration", "sensor model the decoder inverts (eq. 11 + ellipse)")
      .def(py::init<>())
      .def_readwrite("offset_x", &MC::offset_x, "units of bx")
      .def_readwrite("offset_y", &MC::offset_y, "units of by")
      .def_readwrite("amplitude", &MC::amplitude, "x amplitude (B0), units of bx")
      .def_readwrite("gain_ratio", &MC::gain_ratio, "y amplitude / x amplitude")
      .def_readwrite("phase", &MC::phase, "non-orthogonality [rad]")
      .def_readwrite("angle_offset", &MC::angle_offset, "[rad]")
      .def_readwrite("harmonic_cos", &MC::harmonic_cos, "a_k, k = 1..8 [rad]")
      .def_readwrite("harmonic_sin", &MC::harmonic_sin, "b_k, k = 1..8 [rad]");
  m.def("validate_calibration", py::overload_cast<const MC&>(&validate<double>),
        py::arg("calibration"));
  m.attr("MAX_HARMONIC") = kMaxHarmonic;

  py::enum_<DecoderFlag>(m, "DecoderFlag", py::arithmetic(), "health bits of a reading")
      .value("FIELD_LOW", DecoderFlag::FieldLow)
      .value("FIELD_HIGH", DecoderFlag::FieldHigh)
      .value("NON_FINITE", DecoderFlag::NonFinite)
      .value("OUT_OF_RANGE", DecoderFlag::OutOfRange)
      .value("NOT_CONFIGURED", DecoderFlag::NotConfigured);
  py::enum_<DecoderMode>(m, "DecoderMode")
      .value("TWO_CHANNEL", DecoderMode::TwoChannel)
      .value("SINGLE_CHANNEL", DecoderMode::SingleChannel);

  using DP = MagnetDecoderParams<double>;
  py::class_<DP>(m, "MagnetDecoderParams")
      .def(py::init<>())
      .def_readwrite("calibration", &DP::calibration)
      .def_readwrite("mode", &DP::mode)
      .def_readwrite("field_low", &DP::field_low, "fraction of amplitude")
      .def_readwrite("field_high", &DP::field_high, "fraction of amplitude")
      .def_readwrite("single_channel_phase", &DP::single_channel_phase, "φ of eq. 11 [rad]")
      .def_readwrite("single_channel_range", &DP::single_channel_range, "usable |θ + φ| [rad]");
  using MR = MagnetReading<double>;
  py::class_<MR>(m, "MagnetReading")
      .def_readonly("angle", &MR::angle, "θ unwrapped [rad]")
      .def_readonly("field", &MR::field, "corrected |B|")
      .def_readonly("flags", &MR::flags, "DecoderFlag bits")
      .def_property_readonly("ok", &MR::ok)
      .def("has", &MR::has, py::arg("flag"));
  using MD = MagnetDecoder<double>;
  py::class_<MD>(m, "MagnetDecoder", "field → unwrapped angle with health flags (eq. 11)")
      .def(py::init([](const DP& p) {
             MD d;
             raise_if_error(d.configure(p), "MagnetDecoderParams");
             return d;
           }),
           py::arg("params"))
      .def("reset", &MD::reset)
      .def("decode", &MD::decode, py::arg("bx"), py::arg("by") = 0.0)
      .def(
          "decode_many",
          [](MD& self, const Array& bx, const std::optional<Array>& by) {
            const Vector x = vector_of(bx, "bx");
            const py::ssize_t n = x.shape(0);
            std::optional<Vector> y;  // absent in single-channel use
            if (by) y.emplace(vector_of(*by, "by", "bx", n));
            Array angle(n);
            py::array_t<std::uint32_t> flags(n);
            auto a = angle.mutable_unchecked<1>();
            auto f = flags.mutable_unchecked<1>();
            for (py::ssize_t i = 0; i < n; ++i) {
              const MR r = self.decode(x(i), y ? (*y)(i) : 0.0);
              a(i) = r.angle;
              f(i) = r.flags;
            }
            return std::make_tuple(angle, flags);
          },
          py::arg("bx"), py::arg("by") = py::none(),
          "decode arrays → (unwrapped angle [rad], DecoderFlag bits)")
      .def_property_readonly("turns", &MD::turns);

  using CF = CalibrationFit<double>;
  py::class_<CF>(m, "CalibrationFit")
      .def_readonly("calibration", &CF::calibration)
      .def_readonly("status", &CF::status)
      .def_readonly("residual_rms", &CF::residual_rms, "[rad]")
      .def_readonly("residual_peak", &CF::residual_peak, "[rad]");
  m.def(
      "calibrate",
      [](const Array& bx, const Array& by, const std::optional<Array>& angle,
         const std::optional<Array>& time) {
        const py::ssize_t n = vector_of(bx, "bx").shape(0);
        vector_of(by, "by", "bx", n);
        if (angle) vector_of(*angle, "angle", "bx", n);
        if (time) vector_of(*time, "time", "bx", n);
        CalibrationSamples<double> s;
        s.bx = bx.data();
        s.by = by.data();
        s.angle = angle ? angle->data() : nullptr;
        s.time = time ? time->data() : nullptr;
        s.count = static_cast<std::size_t>(n);
        return calibrate(s);
      },
      py::arg("bx"), py::arg("by"), py::arg("angle") = py::none(), py::arg("time") = py::none(),
      "ellipse + harmonic fit of a slow turn → CalibrationFit (check .status)");
}

}  // namespace

void bind_magnet(py::module_& m) {
  bind_tracking_observer(m);
  bind_kalman_observer(m);
  bind_decoder(m);
}

}  // namespace predstop::bindings
