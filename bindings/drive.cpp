// Bindings of the drive-aware parts of the core: the drive model's parameters, the current-input
// observer, and the drive-aware stop with its parameters and drive signals (double precision).
// No logic of their own.
#include <limits>

#include <pybind11/pybind11.h>

#include "errors.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/drive_model.hpp"

namespace py = pybind11;

namespace predstop::bindings {

void bind_drive(py::module_& m) {
  using DM = DriveModelParams<double>;
  py::class_<DM>(m, "DriveModelParams",
                 "the controller's belief of the drive's speed loop and motor (SI units)")
      .def(py::init<>())
      .def_readwrite("inertia", &DM::inertia, "J [kg·m²]")
      .def_readwrite("viscous_coefficient", &DM::viscous_coefficient, "B [N·m·s/rad]")
      .def_readwrite("coulomb_torque", &DM::coulomb_torque, "T_c [N·m]")
      .def_readwrite("load_torque", &DM::load_torque, "T_L along +θ [N·m]")
      .def_readwrite("resistance", &DM::resistance, "R [Ω]")
      .def_readwrite("inductance", &DM::inductance, "L [H]")
      .def_readwrite("torque_constant", &DM::torque_constant, "K_t [N·m/A]")
      .def_readwrite("back_emf", &DM::back_emf, "K_e [V·s/rad]")
      .def_readwrite("supply_voltage", &DM::supply_voltage, "±V_s [V]")
      .def_readwrite("speed_kp", &DM::speed_kp, "PI proportional gain [V·s/rad]")
      .def_readwrite("speed_ki", &DM::speed_ki, "PI integral gain [V/rad]")
      .def_readwrite("cruise_speed", &DM::cruise_speed, "signed cruise speed [rad/s]")
      .def_readwrite("start_acceleration", &DM::start_acceleration, "ramp limit [rad/s²]")
      .def_readwrite("sample_period", &DM::sample_period, "Ts [s]");

  using CP = CurrentObserverParams<double>;
  using CO = CurrentObserver<double>;
  py::class_<CP>(m, "CurrentObserverParams",
                 "observer on (θ, ω, d) driven by the measured motor current (SI units)")
      .def(py::init<>())
      .def_readwrite("bandwidth", &CP::bandwidth,
                     "angle/speed error poles at e^(−bw·Ts) (and d's, unless disturbance_bandwidth) [rad/s]")
      .def_readwrite("disturbance_bandwidth", &CP::disturbance_bandwidth,
                     "the disturbance state's own error pole at e^(−bw_d·Ts) [rad/s]; 0 = bandwidth")
      .def_readwrite("disturbance_gate", &CP::disturbance_gate,
                     "σ of the innovations' mean beyond which the d pole widens towards bandwidth; 0 = off")
      .def_readwrite("disturbance_hold_speed", &CP::disturbance_hold_speed,
                     "|ω̂| below which, once the shaft has broken away, d̂ is held [rad/s]; 0 = never")
      .def_readwrite("disturbance_hold_time", &CP::disturbance_hold_time,
                     "time from the breakaway during which d̂ is held as well [s]; 0 = by speed alone")
      .def_readwrite("cruise_bandwidth", &CP::cruise_bandwidth,
                     "bandwidth the pole narrows to while the shaft keeps moving [rad/s]; 0 = off")
      .def_readwrite("narrowing_time", &CP::narrowing_time,
                     "time constant of that narrowing, from the start of the motion [s]")
      .def_readwrite("sample_period", &CP::sample_period, "Ts [s]")
      .def_readwrite("latency", &CP::latency, "measurement age [s]")
      .def_readwrite("inertia", &CP::inertia, "J [kg·m²]")
      .def_readwrite("torque_constant", &CP::torque_constant, "K_t [N·m/A]")
      .def_readwrite("coulomb_torque", &CP::coulomb_torque, "T_c [N·m]")
      .def_readwrite("viscous_coefficient", &CP::viscous_coefficient, "B [N·m·s/rad]")
      .def_readwrite("static_torque", &CP::static_torque,
                     "T_s, breakaway torque of the Stribeck curve [N·m]; 0 = Coulomb only")
      .def_readwrite("stribeck_speed", &CP::stribeck_speed, "ω_s of the Stribeck curve [rad/s]")
      .def_readwrite("load_torque", &CP::load_torque, "T_L along +θ [N·m]")
      .def_readwrite("stick_speed", &CP::stick_speed, "|ω̂| below which it may stick [rad/s]")
      .def_readwrite("electrical_time_constant", &CP::electrical_time_constant,
                     "τ_e = L/R [s]; 0 = quasi-static current")
      .def_readwrite("resistance", &CP::resistance, "R of the voltage model [Ω]")
      .def_readwrite("back_emf", &CP::back_emf, "K_e of the voltage model [V·s/rad]")
      .def_readwrite("current_correction_bandwidth", &CP::current_correction_bandwidth,
                     "the measured current corrects the voltage model's through a filter at this "
                     "[rad/s]; 0 = the measured current alone")
      .def_readwrite("outlier_gate", &CP::outlier_gate, "|innovation| gate [rad], 0 = off")
      .def_readwrite("max_consecutive_outliers", &CP::max_consecutive_outliers);
  py::class_<CO>(m, "CurrentObserver")
      .def(py::init([](const CP& p) {
             CO o;
             raise_if_error(o.configure(p), "CurrentObserverParams");
             return o;
           }),
           py::arg("params"))
      .def("reset", &CO::reset)
      .def("update",
           py::overload_cast<double, double, double, double>(&CO::update),
           py::arg("time"), py::arg("measured_angle"), py::arg("measured_current"),
           py::arg("applied_voltage") = std::numeric_limits<double>::quiet_NaN(),
           "one sample; applied_voltage: the drive's voltage since the last sample [V], NaN = none")
      .def("estimate", &CO::estimate)
      .def_property_readonly("disturbance", &CO::disturbance, "d̂ [rad/s²]")
      .def_property_readonly("current", &CO::current, "î, the current the observer used [A]")
      .def_property_readonly("current_bias", &CO::current_bias,
                             "b̂, the measured current's excess over the voltage model [A]")
      .def_property_readonly("faulted", &CO::faulted);

  using DS = DriveSignals<double>;
  py::class_<DS>(m, "DriveSignals", "what the drive knows at a sample, before its update (SI units)")
      .def(py::init<>())
      .def(py::init([](double speed_reference, double integral, double current, double disturbance) {
             return DS{speed_reference, integral, current, disturbance};
           }),
           py::arg("speed_reference"), py::arg("integral") = 0.0, py::arg("current") = 0.0,
           py::arg("disturbance") = 0.0)
      .def_readwrite("speed_reference", &DS::speed_reference,
                     "ramped speed reference of the drive's last update [rad/s]")
      .def_readwrite("integral", &DS::integral, "PI integrator of the speed loop [V]")
      .def_readwrite("current", &DS::current, "measured motor current at this sample [A]")
      .def_readwrite("disturbance", &DS::disturbance,
                     "unexplained acceleration, e.g. the current observer's d̂ [rad/s²]");

  using DP = DriveAwareStopParams<double>;
  py::class_<DP>(m, "DriveAwareStopParams",
                 "drive-aware stop: the braking belief and the drive's loop through the dead time")
      .def(py::init<>())
      .def_readwrite("stop", &DP::stop,
                     "PredictiveStopParams: target, J, T_b, T_c, B, T_L, τ_d, τ_b, Ts, rest speed, "
                     "fire_time_filter (use_acceleration unused)")
      .def_readwrite("drive", &DP::drive,
                     "DriveModelParams: motor, supply, PI gains, cruise speed, ramp (mechanics and Ts "
                     "from stop)")
      .def_readwrite("horizon", &DP::horizon,
                     "look-ahead beyond the next sample for the averaged command instant [s]")
      .def_readwrite("average_delay", &DP::average_delay,
                     "T_a: the command instant's average starts T_a after the first prediction [s]");

  using DA = DriveAwareStop<double>;
  py::class_<DA>(m, "DriveAwareStop",
                 "predictive stop that predicts the drive's own loop through the dead time (eq. 12–16)")
      .def(py::init([](const DP& p) {
             DA stop;
             raise_if_error(stop.configure(p), "DriveAwareStopParams");
             return stop;
           }),
           py::arg("params"))
      .def(
          "configure",
          [](DA& self, const DP& p) { raise_if_error(self.configure(p), "DriveAwareStopParams"); },
          py::arg("params"))
      .def("reset", &DA::reset)
      .def("set_target", &DA::set_target, py::arg("target"))
      .def("step", &DA::step, py::arg("estimate"), py::arg("drive"))
      .def_property_readonly("phase", &DA::phase)
      .def_property_readonly("fault_reason", &DA::fault_reason)
      .def_property_readonly("onset_speed", &DA::onset_speed,
                             "predicted speed at the stop's onset, fire time + τ_d [rad/s]; NaN before")
      .def_property_readonly("onset_kick", &DA::onset_kick,
                             "the onset's kick of the current's decay [rad]; NaN before")
      .def_property_readonly("creep_settled", &DA::creep_settled,
                             "the brake command came from the settled creep")
      .def_property_readonly("params", &DA::params);
}

}  // namespace predstop::bindings
