// Bindings of the header-only core (double precision): statuses, kinematics, event time and the
// stopping controllers. Configure errors raise ParameterError naming the field.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cctype>
#include <string>
#include <tuple>

#include "errors.hpp"
#include "predstop/predstop.hpp"

namespace py = pybind11;

namespace predstop::bindings {
namespace {

using Est = Estimate<double>;
using Cmd = Command<double>;

void bind_enums(py::module_& m) {
  // One value per row of PREDSTOP_STATUS_LIST, named by its upper-case status_name().
  py::enum_<Status> status(m, "Status");
  for (int i = 0; i < kStatusCount; ++i) {
    const auto s = static_cast<Status>(i);
    std::string name = status_name(s);
    for (char& c : name) c = static_cast<char>(std::toupper(static_cast<unsigned char>(c)));
    status.value(name.c_str(), s);
  }
  m.def("status_message", &status_message, py::arg("status"));
  m.def("status_field", &status_field, py::arg("status"));
  m.def("status_name", &status_name, py::arg("status"));
  m.attr("STATUS_COUNT") = kStatusCount;

  py::enum_<CommandKind>(m, "CommandKind")
      .value("DRIVE", CommandKind::Drive)
      .value("BRAKE", CommandKind::Brake)
      .value("SPEED_REFERENCE", CommandKind::SpeedReference)
      .value("TORQUE_REFERENCE", CommandKind::TorqueReference)
      .value("HOLD", CommandKind::Hold);
  py::enum_<StopPhase>(m, "StopPhase")
      .value("DRIVING", StopPhase::Driving)
      .value("STOP_SCHEDULED", StopPhase::StopScheduled)
      .value("BRAKING", StopPhase::Braking)
      .value("STOPPED", StopPhase::Stopped)
      .value("FAULT", StopPhase::Fault);
}

void bind_data(py::module_& m) {
  py::class_<Est>(m, "Estimate", "Shaft state estimate at one sample (SI units)")
      .def(py::init([](double time, double angle, double speed, double acceleration) {
             return Est{time, angle, speed, acceleration};
           }),
           py::arg("time") = 0.0, py::arg("angle") = 0.0, py::arg("speed") = 0.0,
           py::arg("acceleration") = 0.0)
      .def_readwrite("time", &Est::time, "t [s]")
      .def_readwrite("angle", &Est::angle, "θ [rad]")
      .def_readwrite("speed", &Est::speed, "ω [rad/s]")
      .def_readwrite("acceleration", &Est::acceleration, "ε [rad/s²]");
  py::class_<Cmd>(m, "Command", "A controller's output for one sample")
      .def(py::init([](CommandKind kind, double fire_time, double speed_reference,
                       double torque_reference) {
             Cmd c;
             c.kind = kind;
             c.fire_time = fire_time;
             c.speed_reference = speed_reference;
             c.torque_reference = torque_reference;
             return c;
           }),
           py::arg("kind") = CommandKind::Drive, py::arg("fire_time") = 0.0,
           py::arg("speed_reference") = 0.0, py::arg("torque_reference") = 0.0)
      .def_readonly("kind", &Cmd::kind)
      .def_readonly("fire_time", &Cmd::fire_time, "brake command instant [s]")
      .def_readonly("speed_reference", &Cmd::speed_reference, "[rad/s]")
      .def_readonly("torque_reference", &Cmd::torque_reference, "[N·m]")
      .def_readonly("predicted_stop_angle", &Cmd::predicted_stop_angle, "[rad]")
      .def_readonly("predicted_overshoot", &Cmd::predicted_overshoot, "[rad]")
      .def_readonly("status", &Cmd::status);
}

void bind_math(py::module_& m) {
  m.def("braking_distance_constant", py::vectorize(&braking_distance_constant<double>),
        py::arg("speed"), py::arg("deceleration"), "ω²/(2|ε|) [rad] (eq. 5, 12)");
  m.def("braking_distance_coulomb_viscous",
        py::vectorize(&braking_distance_coulomb_viscous<double>), py::arg("speed"), py::arg("a"),
        py::arg("b"), "exact distance to rest for ω̇ = −(a + bω) [rad]");
  m.def("stop_time_coulomb_viscous", py::vectorize(&stop_time_coulomb_viscous<double>),
        py::arg("speed"), py::arg("a"), py::arg("b"), "time to rest for ω̇ = −(a + bω) [s]");
  m.def("travel_during_delay", py::vectorize(&travel_during_delay<double>), py::arg("speed"),
        py::arg("acceleration"), py::arg("delay"), "ω τ + ½ α τ² [rad]");
  m.def(
      "solve_event_time",
      [](double angle, double speed, double acceleration, double target) {
        const EventTime<double> ev = solve_event_time(angle, speed, acceleration, target);
        return std::make_tuple(ev.tau, ev.status);
      },
      py::arg("angle"), py::arg("speed"), py::arg("acceleration"), py::arg("target"),
      "smallest τ >= 0 with θ + ωτ + ½ετ² = θ_ref (eq. 8–10) → (tau [s], Status)");
  m.def(
      "solve_event_time_many",
      [](py::array_t<double> angle, py::array_t<double> speed, py::array_t<double> acceleration,
         py::array_t<double> target) {
        auto a = angle.unchecked<1>();
        auto w = speed.unchecked<1>();
        auto e = acceleration.unchecked<1>();
        auto r = target.unchecked<1>();
        const py::ssize_t n = a.shape(0);
        if (w.shape(0) != n || e.shape(0) != n || r.shape(0) != n)
          throw ParameterError("solve_event_time_many", "arrays must have equal length");
        py::array_t<double> tau(n);
        py::array_t<int> status(n);
        auto t = tau.mutable_unchecked<1>();
        auto s = status.mutable_unchecked<1>();
        for (py::ssize_t i = 0; i < n; ++i) {
          const EventTime<double> ev = solve_event_time(a(i), w(i), e(i), r(i));
          t(i) = ev.tau;
          s(i) = static_cast<int>(ev.status);
        }
        return std::make_tuple(tau, status);
      },
      py::arg("angle"), py::arg("speed"), py::arg("acceleration"), py::arg("target"),
      "vectorized solve_event_time → (tau array [s], status codes as int)");
}

template <class Controller, class Params>
void bind_controller_common(py::class_<Controller>& c, const char* name) {
  c.def(py::init([name](const Params& p) {
          auto ctrl = Controller{};
          raise_if_error(ctrl.configure(p), name);
          return ctrl;
        }),
        py::arg("params"))
      .def(
          "configure",
          [name](Controller& self, const Params& p) { raise_if_error(self.configure(p), name); },
          py::arg("params"))
      .def("reset", &Controller::reset)
      .def("step", &Controller::step, py::arg("estimate"))
      .def("step_many",
           [](Controller& self, py::array_t<double> time, py::array_t<double> angle,
              py::array_t<double> speed, py::array_t<double> acceleration) {
             auto t = time.unchecked<1>();
             auto a = angle.unchecked<1>();
             auto w = speed.unchecked<1>();
             auto e = acceleration.unchecked<1>();
             const py::ssize_t n = t.shape(0);
             if (a.shape(0) != n || w.shape(0) != n || e.shape(0) != n)
               throw ParameterError("step_many", "arrays must have equal length");
             py::array_t<int> kind(n);
             py::array_t<double> fire(n);
             auto k = kind.mutable_unchecked<1>();
             auto f = fire.mutable_unchecked<1>();
             for (py::ssize_t i = 0; i < n; ++i) {
               const Cmd cmd = self.step(Est{t(i), a(i), w(i), e(i)});
               k(i) = static_cast<int>(cmd.kind);
               f(i) = cmd.fire_time;
             }
             return std::make_tuple(kind, fire);
           },
           py::arg("time"), py::arg("angle"), py::arg("speed"), py::arg("acceleration"),
           "step over arrays of samples → (CommandKind codes, fire times [s])");
}

void bind_controllers(py::module_& m) {
  using PP = PredictiveStopParams<double>;
  py::class_<PP>(m, "PredictiveStopParams", "controller's belief of the drive (SI units)")
      .def(py::init<>())
      .def_readwrite("target", &PP::target, "θ_ref [rad]")
      .def_readwrite("inertia", &PP::inertia, "J [kg·m²]")
      .def_readwrite("brake_torque", &PP::brake_torque, "T_b [N·m]")
      .def_readwrite("coulomb_torque", &PP::coulomb_torque, "T_c [N·m]")
      .def_readwrite("viscous_coefficient", &PP::viscous_coefficient, "B [N·m·s/rad]")
      .def_readwrite("load_torque", &PP::load_torque, "T_L [N·m]")
      .def_readwrite("dead_time", &PP::dead_time, "τ_d [s]")
      .def_readwrite("brake_lag", &PP::brake_lag, "τ_b [s]")
      .def_readwrite("sample_period", &PP::sample_period, "Ts [s]")
      .def_readwrite("rest_speed", &PP::rest_speed, "[rad/s]")
      .def_readwrite("use_acceleration", &PP::use_acceleration)
      .def_readwrite("fire_time_filter", &PP::fire_time_filter,
                     "T_f, time constant of the averaged command instant [s]; 0 = off")
      .def_readwrite("rest_compliance", &PP::rest_compliance,
                     "C, spring-back at rest per braking torque [rad/(N·m)]; 0 = none")
      .def_readwrite("creep_speed", &PP::creep_speed,
                     "ω_c, creep approach: the speed reference drops to it before the command "
                     "[rad/s]; 0 = none")
      .def_readwrite("creep_deceleration", &PP::creep_deceleration,
                     "a_c, rate of the creep reference's drop [rad/s²]")
      .def_readwrite("creep_settle_time", &PP::creep_settle_time,
                     "T_settle, creep kept before the command [s]");
  py::class_<PredictiveStop<double>> ps(m, "PredictiveStop", "predictive stop, eq. 12–16");
  bind_controller_common<PredictiveStop<double>, PP>(ps, "PredictiveStopParams");
  ps.def_property_readonly("phase", &PredictiveStop<double>::phase)
      .def_property_readonly("fault_reason", &PredictiveStop<double>::fault_reason)
      .def("reach", &PredictiveStop<double>::reach, py::arg("speed"), py::arg("acceleration"),
           "signed travel from command to rest [rad]")
      .def("set_target", &PredictiveStop<double>::set_target, py::arg("target"))
      .def_property_readonly("creep_settled", &PredictiveStop<double>::creep_settled,
                             "the brake command came from the settled creep");

  using RP = ReactiveStopParams<double>;
  py::class_<RP>(m, "ReactiveStopParams")
      .def(py::init<>())
      .def_readwrite("target", &RP::target, "θ_ref [rad]")
      .def_readwrite("rest_speed", &RP::rest_speed, "[rad/s]");
  py::class_<ReactiveStop<double>> rs(m, "ReactiveStop", "reactive stop (paper Fig. 1)");
  bind_controller_common<ReactiveStop<double>, RP>(rs, "ReactiveStopParams");
  rs.def_property_readonly("phase", &ReactiveStop<double>::phase)
      .def_property_readonly("fault_reason", &ReactiveStop<double>::fault_reason);

  using MP = RampStopParams<double>;
  py::class_<MP>(m, "RampStopParams", "ramp-to-target stop (paper Fig. 2–3)")
      .def(py::init<>())
      .def_readwrite("target", &MP::target, "θ_ref [rad]")
      .def_readwrite("deceleration", &MP::deceleration, "a_r [rad/s²]")
      .def_readwrite("inertia", &MP::inertia, "J for the feed-forward [kg·m²]")
      .def_readwrite("sample_period", &MP::sample_period, "Ts [s]")
      .def_readwrite("final_band", &MP::final_band, "linear final approach [rad]")
      .def_readwrite("hold_band", &MP::hold_band, "[rad]")
      .def_readwrite("rest_speed", &MP::rest_speed, "[rad/s]");
  py::class_<RampStop<double>> ms(m, "RampStop", "ramp-to-target stop, re-planned every sample");
  bind_controller_common<RampStop<double>, MP>(ms, "RampStopParams");
  ms.def_property_readonly("phase", &RampStop<double>::phase)
      .def_property_readonly("fault_reason", &RampStop<double>::fault_reason)
      .def_property_readonly("ramp_start_speed", &RampStop<double>::ramp_start_speed);

  using BP = BlendLandingParams<double>;
  py::class_<BP>(m, "BlendLandingParams", "closed-loop landing of predictive mode blend")
      .def(py::init<>())
      .def_readwrite("target", &BP::target, "θ_ref [rad]")
      .def_readwrite("inertia", &BP::inertia, "J of the model [kg·m²]")
      .def_readwrite("brake_torque", &BP::brake_torque, "T_b of the model [N·m]")
      .def_readwrite("coulomb_torque", &BP::coulomb_torque, "T_c of the model [N·m]")
      .def_readwrite("brake_lag", &BP::brake_lag, "τ_b of the model [s]")
      .def_readwrite("torque_limit", &BP::torque_limit, "|T_m| the motor may apply [N·m]")
      .def_readwrite("final_band", &BP::final_band,
                     "remaining distance below which the required deceleration is held [rad]")
      .def_readwrite("taper_speed", &BP::taper_speed,
                     "the trim fades out below this speed towards the target [rad/s]")
      .def_readwrite("rest_speed", &BP::rest_speed, "the landing ends at or below it [rad/s]")
      .def_readwrite("filter_time", &BP::filter_time,
                     "low-pass time constant of the disturbance d̂ in the trim; 0 = none [s]")
      .def_readwrite("sample_period", &BP::sample_period, "Ts of the landing's samples [s]")
      .def_readwrite("angle_std", &BP::angle_std, "σ of the angle estimate the landing reads [rad]")
      .def_readwrite("speed_std", &BP::speed_std, "σ of the speed estimate [rad/s]")
      .def_readwrite("disturbance_std", &BP::disturbance_std,
                     "σ of d̂ after its low-pass [rad/s²]")
      .def_readwrite("engage_z", &BP::engage_z,
                     "miss / its σ that refutes the stop's band and engages the trim [1]");
  py::class_<BlendLanding<double>> bl(m, "BlendLanding",
                                      "the motor's trim of a brake stop onto the target");
  bl.def(py::init([](const BP& p) {
           BlendLanding<double> b;
           raise_if_error(b.configure(p), "BlendLandingParams");
           return b;
         }),
         py::arg("params"))
      .def(
          "configure",
          [](BlendLanding<double>& self, const BP& p) {
            raise_if_error(self.configure(p), "BlendLandingParams");
          },
          py::arg("params"))
      .def("reset", &BlendLanding<double>::reset)
      .def("set_target", &BlendLanding<double>::set_target, py::arg("target"))
      .def("start", &BlendLanding<double>::start, py::arg("actuation_time"), py::arg("direction"),
           py::arg("brake_landing_std") = std::numeric_limits<double>::infinity(),
           "the brake acts from actuation_time [s]; the move goes in direction (±1); "
           "brake_landing_std: the σ of the brake alone's landing error the stop predicted "
           "[rad] (inf: unknown, the trim engages at once)")
      .def("step", &BlendLanding<double>::step, py::arg("estimate"), py::arg("disturbance") = 0.0,
           "TORQUE_REFERENCE while landing, HOLD at rest, BRAKE until the trim engages and when "
           "idle or faulted; "
           "disturbance: the acceleration along +θ the model does not explain [rad/s²]")
      .def("brake_torque_at", &BlendLanding<double>::brake_torque_at, py::arg("time"),
           "the model's lagged brake torque against the motion while landing [N·m]")
      .def_property_readonly("landing", &BlendLanding<double>::landing)
      .def_property_readonly("at_rest", &BlendLanding<double>::at_rest)
      .def_property_readonly("faulted", &BlendLanding<double>::faulted)
      .def_property_readonly("engaged", &BlendLanding<double>::engaged,
                             "the trim has engaged in this landing")
      .def_property_readonly("fault_reason", &BlendLanding<double>::fault_reason)
      .def_property_readonly("required_deceleration", &BlendLanding<double>::required_deceleration,
                             "a_req of the last sample [rad/s²]")
      .def_property_readonly("torque", &BlendLanding<double>::torque,
                             "T_m of the last sample [N·m]");

  using IP = PidParams<double>;
  py::class_<IP>(m, "PidParams")
      .def(py::init<>())
      .def_readwrite("target", &IP::target, "θ_ref [rad]")
      .def_readwrite("kp", &IP::kp, "[1/s]")
      .def_readwrite("ki", &IP::ki, "[1/s²]")
      .def_readwrite("kd", &IP::kd, "[1]")
      .def_readwrite("derivative_filter_time", &IP::derivative_filter_time, "[s]")
      .def_readwrite("output_limit", &IP::output_limit, "[rad/s]")
      .def_readwrite("sample_period", &IP::sample_period, "[s]")
      .def_readwrite("deadband", &IP::deadband, "δ, position error the P and I terms ignore [rad]");
  py::class_<Pid<double>> pid(m, "Pid", "position PID → speed reference");
  bind_controller_common<Pid<double>, IP>(pid, "PidParams");
  pid.def_property_readonly("integral", &Pid<double>::integral)
      .def("set_target", &Pid<double>::set_target, py::arg("target"));
}

}  // namespace

void bind_core(py::module_& m) {
  bind_enums(m);
  bind_data(m);
  bind_math(m);
  bind_controllers(m);
}

}  // namespace predstop::bindings
