// Bindings of identification and adaptation (double precision): the lagged-brake transient, the
// braking learner, the terminal-error correction and the in-move drive identifier. Configure
// errors raise ParameterError naming the field.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <memory>
#include <string>

#include "errors.hpp"
#include "predstop/predstop.hpp"

namespace py = pybind11;

namespace predstop::bindings {
namespace {

//! Braking samples a learner bound to Python keeps per stop (4 s at 1 kHz).
constexpr int kLearnerCapacity = 4096;
using BM = BrakingModel<double>;
using BLP = BrakingLearnerParams<double>;
using BL = BrakingLearner<double, kLearnerCapacity>;
using BS = BrakingScatter<double>;
using BF = BrakingFit<double>;
using DIP = DriveIdentifierParams<double>;
using DI = DriveIdentifier<double>;
using TCP = TerminalCorrectionParams<double>;
using TC = TerminalCorrection<double>;
using PP = PredictiveStopParams<double>;

void bind_models(py::module_& m) {
  py::class_<BM>(m, "BrakingModel", "braking deceleration, dead time and brake lag (SI units)")
      .def(py::init([](double deceleration, double dead_time, double brake_lag) {
             return BM{deceleration, dead_time, brake_lag};
           }),
           py::arg("deceleration") = 44.0, py::arg("dead_time") = 0.02,
           py::arg("brake_lag") = 0.005)
      .def_readwrite("deceleration", &BM::deceleration, "a = (T_b + T_c ± T_L)/J [rad/s²]")
      .def_readwrite("dead_time", &BM::dead_time, "τ_d [s]")
      .def_readwrite("brake_lag", &BM::brake_lag, "τ_b [s]")
      .def("__repr__", [](const BM& b) {
        return "BrakingModel(deceleration=" + std::to_string(b.deceleration) +
               ", dead_time=" + std::to_string(b.dead_time) +
               ", brake_lag=" + std::to_string(b.brake_lag) + ")";
      });
  m.def("braking_model_of", &braking_model_of<double>, py::arg("params"), py::arg("direction"),
        "the braking model a PredictiveStopParams describes for motion along `direction`");
  m.def("brake_share_of", &brake_share_of<double>, py::arg("params"), py::arg("direction"),
        "a_b/a = T_b/(T_b + T_c ± T_L) [1]");
  m.def("with_braking_model", &with_braking_model<double>, py::arg("params"), py::arg("model"),
        py::arg("direction"), "params with T_b, τ_d, τ_b set from a braking model");
  m.def(
      "brake_transient_travel",
      py::vectorize([](double speed, double a_brake, double a_total, double lag, double u) {
        return brake_transient(speed, a_brake, a_total, lag, u).travel;
      }),
      py::arg("speed"), py::arg("a_brake"), py::arg("a_total"), py::arg("lag"), py::arg("u"),
      "travel u [s] after the lagged brake starts to act [rad]");
  m.def("brake_transient_stop_time", py::vectorize(&brake_transient_stop_time<double>),
        py::arg("speed"), py::arg("a_brake"), py::arg("a_total"), py::arg("lag"),
        "rest instant of the lagged brake transient [s]");
  m.def("brake_transient_viscous_loss", py::vectorize(&brake_transient_viscous_loss<double>),
        py::arg("speed"), py::arg("a_brake"), py::arg("a_total"), py::arg("lag"),
        py::arg("viscous_rate"), py::arg("u"), py::arg("stop_time"),
        "travel a viscous b·ω takes off the lagged brake transient by u [s] (first order) [rad]");
}

void bind_learner(py::module_& m) {
  py::class_<BLP>(m, "BrakingLearnerParams", "settings of the braking learner (SI units)")
      .def(py::init<>())
      .def_readwrite("prior", &BLP::prior)
      .def_readwrite("prior_std", &BLP::prior_std, "σ of the prior; the uncertainty ceiling")
      .def_readwrite("lower", &BLP::lower, "plausibility band min")
      .def_readwrite("upper", &BLP::upper, "plausibility band max")
      .def_readwrite("drift_std", &BLP::drift_std, "random-walk σ added before each stop")
      .def_readwrite("trend_prior_std", &BLP::trend_prior_std,
                     "σ of the trend of a before the first stop (0: no trend) [rad/s² per stop]")
      .def_readwrite("trend_drift_std", &BLP::trend_drift_std,
                     "random walk of the trend per stop [rad/s² per stop]")
      .def_readwrite("brake_share", &BLP::brake_share, "a_b/a [1]")
      .def_readwrite("viscous_rate", &BLP::viscous_rate, "b = B/J of a + b·ω, modeled by the fit [1/s]")
      .def_readwrite("angle_noise_std", &BLP::angle_noise_std, "[rad]")
      .def_readwrite("angle_prior_std", &BLP::angle_prior_std, "[rad]")
      .def_readwrite("speed_prior_std", &BLP::speed_prior_std, "[rad/s]")
      .def_readwrite("settle_prior_std", &BLP::settle_prior_std, "σ of the spring-back once at rest; 0 = none fitted [rad]")
      .def_readwrite("rest_angle_std", &BLP::rest_angle_std, "[rad] (0: rest angle unused)")
      .def_readwrite("robust_threshold", &BLP::robust_threshold, "Huber threshold [σ]")
      .def_readwrite("scatter_prior", &BLP::scatter_prior,
                     "the brake's stop-to-stop spread believed before the first stop (stops: its weight)")
      .def_readwrite("scatter_memory", &BLP::scatter_memory, "memory of the learned spread [stops]")
      .def_readwrite("iterations", &BLP::iterations)
      .def_readwrite("min_samples", &BLP::min_samples);
  py::class_<BS>(m, "BrakingScatter", "the brake's stop-to-stop spread (1σ) for one direction")
      .def(py::init([](double dead_time_std, double deceleration_rel_std, int stops) {
             return BS{dead_time_std, deceleration_rel_std, stops};
           }),
           py::arg("dead_time_std") = 0.0, py::arg("deceleration_rel_std") = 0.0, py::arg("stops") = 0)
      .def_readwrite("dead_time_std", &BS::dead_time_std, "of the delay τ_d + (a_b/a)·τ_b [s]")
      .def_readwrite("deceleration_rel_std", &BS::deceleration_rel_std, "of a, relative [1]")
      .def_readwrite("stops", &BS::stops, "stops that entered the estimate");
  py::class_<BF>(m, "BrakingFit", "what the last stop told the learner")
      .def_readonly("status", &BF::status)
      .def_readonly("samples", &BF::samples)
      .def_readonly("dropped", &BF::dropped)
      .def_readonly("faults", &BF::faults)
      .def_readonly("iterations", &BF::iterations)
      .def_readonly("residual_rms", &BF::residual_rms, "[rad]")
      .def_readonly("noise_ratio", &BF::noise_ratio, "√(χ²/dof) [1]")
      .def_readonly("residual_correlation", &BF::residual_correlation,
                    "lag-1 autocorrelation ρ of the angle residuals, in [0, 0.9] [1]")
      .def_readonly("fitted", &BF::fitted)
      .def_readonly("alone_std", &BF::alone_std, "σ from this stop alone")
      .def_readonly("command_angle", &BF::command_angle, "[rad]")
      .def_readonly("command_speed", &BF::command_speed, "[rad/s]")
      .def_readonly("predicted_rest", &BF::predicted_rest, "[rad]")
      .def_readonly("settle", &BF::settle, "spring-back fitted once at rest, against the motion [rad]")
      .def_readonly("delay_z", &BF::delay_z, "the stop's delay against the belief [σ]")
      .def_readonly("deceleration_z", &BF::deceleration_z, "the stop's deceleration against the belief [σ]")
      .def_readonly("stop_weight", &BF::stop_weight, "Huber weight of the stop in the belief [1]");
  py::class_<BL>(m, "BrakingLearner",
                 "learns deceleration, dead time and brake lag from whole stops (4096 samples)")
      .def(py::init([](const BLP& p) {
             auto l = std::make_unique<BL>();  // ~330 kB: built on the heap, not the stack
             raise_if_error(l->configure(p), "BrakingLearner");
             return l;
           }),
           py::arg("params"))
      .def("reset", &BL::reset)
      .def("set_frozen", &BL::set_frozen, py::arg("frozen"))
      .def_property_readonly("frozen", &BL::frozen)
      .def("set_brake_share", &BL::set_brake_share, py::arg("share"))
      .def("set_viscous_rate", &BL::set_viscous_rate, py::arg("rate"),
           "b = B/J the stop's model adds to a as b·ω [1/s]")
      .def("set_measurement_noise", &BL::set_measurement_noise, py::arg("angle_noise_std"),
           py::arg("rest_angle_std"))
      .def("begin_stop", &BL::begin_stop, py::arg("command_time"), py::arg("angle"),
           py::arg("speed"), py::arg("acceleration") = 0.0, py::arg("kick") = 0.0)
      .def("revise_drive_motion", &BL::revise_drive_motion, py::arg("acceleration"), py::arg("kick"),
           "replace begin_stop's acceleration through the dead time and onset kick [rad/s², rad/s]")
      .def("set_command_prior_std", &BL::set_command_prior_std, py::arg("angle_std"),
           py::arg("speed_std"), "σ of the angle and speed given at the command [rad], [rad/s]")
      .def("observe_dead_time", &BL::observe_dead_time, py::arg("dead_time"), py::arg("std"),
           "a direct measurement of this stop's dead time and its σ [s]")
      .def_property_readonly("trend", py::overload_cast<>(&BL::trend, py::const_), "learned trend of a [rad/s² per stop]")
      .def_property_readonly("trend_std", py::overload_cast<>(&BL::trend_std, py::const_), "[rad/s² per stop]")
      .def("add_sample", &BL::add_sample, py::arg("time"), py::arg("angle"),
           py::arg("flags") = 0)
      .def(
          "add_samples",
          [](BL& self, py::array_t<double> time, py::array_t<double> angle) {
            auto t = time.unchecked<1>();
            auto a = angle.unchecked<1>();
            if (a.shape(0) != t.shape(0))
              throw ParameterError("add_samples", "arrays must have equal length");
            int accepted = 0;
            for (py::ssize_t i = 0; i < t.shape(0); ++i)
              accepted += self.add_sample(t(i), a(i)) == Status::Ok;
            return accepted;
          },
          py::arg("time"), py::arg("angle"), "add_sample over arrays → samples accepted")
      .def("finish_stop", &BL::finish_stop, py::arg("rest_angle"))
      .def("model", py::overload_cast<>(&BL::model, py::const_), "the last stop's direction")
      .def("model", py::overload_cast<int>(&BL::model, py::const_), py::arg("direction"))
      .def("carried_model", py::overload_cast<>(&BL::carried_model, py::const_),
           "the prior plus the learned change where it stands out of its σ (kModelGate)")
      .def("carried_model", py::overload_cast<int>(&BL::carried_model, py::const_), py::arg("direction"))
      .def("predicted_model", py::overload_cast<>(&BL::predicted_model, py::const_),
           "the belief for the next stop: carried_model() with the carried trend of a")
      .def("predicted_model", py::overload_cast<int>(&BL::predicted_model, py::const_),
           py::arg("direction"))
      .def("std_dev", py::overload_cast<>(&BL::std_dev, py::const_))
      .def("std_dev", py::overload_cast<int>(&BL::std_dev, py::const_), py::arg("direction"))
      .def("scatter", &BL::scatter, py::arg("direction"),
           "the brake's learned stop-to-stop spread along direction (+1 / −1)")
      .def("set_prior", &BL::set_prior, py::arg("direction"), py::arg("prior"),
           "the prior of one direction (its belief restarts from it)")
      .def("prior", &BL::prior, py::arg("direction"))
      .def("stops_in", py::overload_cast<int>(&BL::stops, py::const_), py::arg("direction"),
           "stops that updated the belief of one direction")
      .def("covariance",
           [](const BL& self, int direction) {
             py::array_t<double> out({3, 3});
             auto o = out.mutable_unchecked<2>();
             for (int i = 0; i < 3; ++i)
               for (int j = 0; j < 3; ++j)
                 o(i, j) = (direction == 0 ? self.covariance() : self.covariance(direction))(i, j);
             return out;
           },
           py::arg("direction") = 0,
           "covariance of (a [rad/s²], τ_d [s], τ_b [s]); direction 0: the last stop's")
      .def_property_readonly("stops", py::overload_cast<>(&BL::stops, py::const_))
      .def("last_fit", &BL::last_fit)
      .def("apply", &BL::apply, py::arg("params"), py::arg("direction"));

  py::class_<TCP>(m, "TerminalCorrectionParams")
      .def(py::init<>())
      .def_readwrite("gain", &TCP::gain, "[1]")
      .def_readwrite("max_offset", &TCP::max_offset, "[rad]");
  py::class_<TC>(m, "TerminalCorrection", "per-stop aim offset learned from the final error")
      .def(py::init([](const TCP& p) {
             TC c;
             raise_if_error(c.configure(p), "TerminalCorrection");
             return c;
           }),
           py::arg("params"))
      .def("reset", &TC::reset)
      .def("set_frozen", &TC::set_frozen, py::arg("frozen"))
      .def("update", &TC::update, py::arg("rest_angle"), py::arg("target"))
      .def_property_readonly("offset", &TC::offset, "[rad]")
      .def("aimed_target", &TC::aimed_target, py::arg("target"))
      .def_property_readonly("last_error", &TC::last_error, "[rad]")
      .def_property_readonly("stops", &TC::stops);
}

void bind_drive_identifier(py::module_& m) {
  py::class_<DIP>(m, "DriveIdentifierParams", "in-move identification of J and T_resist")
      .def(py::init<>())
      .def_readwrite("torque_constant", &DIP::torque_constant, "K_t [N·m/A]")
      .def_readwrite("inertia_prior", &DIP::inertia_prior, "[kg·m²]")
      .def_readwrite("inertia_prior_std", &DIP::inertia_prior_std, "[kg·m²]")
      .def_readwrite("inertia_min", &DIP::inertia_min, "[kg·m²]")
      .def_readwrite("inertia_max", &DIP::inertia_max, "[kg·m²]")
      .def_readwrite("resisting_prior", &DIP::resisting_prior, "[N·m]")
      .def_readwrite("resisting_prior_std", &DIP::resisting_prior_std, "[N·m]")
      .def_readwrite("resisting_min", &DIP::resisting_min, "[N·m]")
      .def_readwrite("resisting_max", &DIP::resisting_max, "[N·m]")
      .def_readwrite("current_noise_std", &DIP::current_noise_std, "[A]")
      .def_readwrite("acceleration_noise_std", &DIP::acceleration_noise_std,
                     "σ of the noise on α̂ [rad/s²] (0: α̂ exact)")
      .def_readwrite("forgetting", &DIP::forgetting, "λ per sample")
      .def_readwrite("current_filter_time", &DIP::current_filter_time, "[s]")
      .def_readwrite("sample_period", &DIP::sample_period, "[s]")
      .def_readwrite("min_speed", &DIP::min_speed, "[rad/s]")
      .def_readwrite("outlier_gate", &DIP::outlier_gate, "[σ]")
      .def_readwrite("current_spike_gate", &DIP::current_spike_gate, "[A]");
  py::class_<DI>(m, "DriveIdentifier", "RLS on K_t·i − T_resist = J·α (eq. 1)")
      .def(py::init([](const DIP& p) {
             DI d;
             raise_if_error(d.configure(p), "DriveIdentifier");
             return d;
           }),
           py::arg("params"))
      .def("reset", &DI::reset)
      .def("set_frozen", &DI::set_frozen, py::arg("frozen"))
      .def(
          "update",
          [](DI& self, const Estimate<double>& est, double current, int flags) {
            DriveSample<double> s;
            s.estimate = est;
            s.current = current;
            s.flags = static_cast<std::uint8_t>(flags != 0);
            return self.update(s);
          },
          py::arg("estimate"), py::arg("current"), py::arg("flags") = 0)
      .def(
          "update_many",
          [](DI& self, py::array_t<double> time, py::array_t<double> speed,
             py::array_t<double> acceleration, py::array_t<double> current) {
            auto t = time.unchecked<1>();
            auto w = speed.unchecked<1>();
            auto e = acceleration.unchecked<1>();
            auto i = current.unchecked<1>();
            const py::ssize_t n = t.shape(0);
            if (w.shape(0) != n || e.shape(0) != n || i.shape(0) != n)
              throw ParameterError("update_many", "arrays must have equal length");
            int accepted = 0;
            for (py::ssize_t k = 0; k < n; ++k) {
              DriveSample<double> s;
              s.estimate = Estimate<double>{t(k), 0.0, w(k), e(k)};
              s.current = i(k);
              accepted += self.update(s) == Status::Ok;
            }
            return accepted;
          },
          py::arg("time"), py::arg("speed"), py::arg("acceleration"), py::arg("current"),
          "update over arrays of samples → samples accepted")
      .def_property_readonly("inertia", &DI::inertia, "Ĵ [kg·m²]")
      .def_property_readonly("resisting_torque", &DI::resisting_torque, "T̂_resist [N·m]")
      .def_property_readonly("inertia_std", &DI::inertia_std, "[kg·m²]")
      .def_property_readonly("resisting_torque_std", &DI::resisting_torque_std, "[N·m]")
      .def_property_readonly("last_speed", &DI::last_speed, "[rad/s]")
      .def_property_readonly("updates", [](const DI& d) { return d.estimator().updates(); })
      .def(
          "carried_estimate",
          [](const DI& d) {
            const auto x = d.carried_estimate();
            return py::make_tuple(x(0), x(1));
          },
          "(J [kg·m²], T_resist [N·m]) that apply() uses: the priors plus the identified change "
          "where it stands out of its covariance")
      .def("apply", &DI::apply, py::arg("params"), py::arg("direction"));
}

}  // namespace

void bind_bridge_cutoff(py::module_& m) {
  using CP = BridgeCutoffParams<double>;
  using C = BridgeCutoff<double>;
  py::class_<CP>(m, "BridgeCutoffParams", "settings of the bridge cut-off detector (SI units)")
      .def(py::init<>())
      .def_readwrite("electrical_time_constant", &CP::electrical_time_constant, "τ_e = L/R [s]")
      .def_readwrite("current_noise_std", &CP::current_noise_std,
                     "σ of one current sample (noise, quantization) [A]")
      .def_readwrite("current_offset", &CP::current_offset, "bound of the current's offset [A]")
      .def_readwrite("sample_period", &CP::sample_period, "Ts [s]")
      .def_readwrite("on_sigmas", &CP::on_sigmas, "the driven current exceeds offset + this many σ")
      .def_readwrite("decay_sigmas", &CP::decay_sigmas,
                     "a sample after the cut dates it by its decay only above offset + this many σ")
      .def_readwrite("on_samples", &CP::on_samples, "samples on in a row before the cut")
      .def_readwrite("confirm_samples", &CP::confirm_samples, "samples near zero that confirm it");
  py::class_<C>(m, "BridgeCutoff",
                "the instant the drive's bridge switched off, from its measured current")
      .def(py::init([](const CP& p) {
             auto c = std::make_unique<C>();
             raise_if_error(c->configure(p), "BridgeCutoff");
             return c;
           }),
           py::arg("params"))
      .def("arm", &C::arm, py::arg("command_time"), "look for the cut after this instant [s]")
      .def("update", &C::update, py::arg("time"), py::arg("current"), "one current sample [s, A]")
      .def_property_readonly("detected", &C::detected)
      .def_property_readonly("cutoff_time", &C::cutoff_time, "[s]; NaN until detected")
      .def_property_readonly("dead_time", &C::dead_time,
                             "cutoff_time − the armed command instant [s]; NaN until detected")
      .def_property_readonly("cutoff_std", &C::cutoff_std, "σ of the cut-off instant [s]");
}

void bind_identification(py::module_& m) {
  bind_models(m);
  bind_learner(m);
  bind_drive_identifier(m);
  bind_bridge_cutoff(m);
}

}  // namespace predstop::bindings
