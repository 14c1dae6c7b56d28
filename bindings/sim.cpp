// Bindings of the simulation library: configuration structs (units in field names and
// docstrings), the closed-loop Experiment and the open-loop plant. Config errors raise
// ParameterError naming the field, CVODE failures SimulationError carrying CVODE's flag.
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>

#include <cmath>
#include <cstdint>
#include <string>
#include <vector>

#include "errors.hpp"
#include "predstop/sim/sim.hpp"

namespace py = pybind11;

namespace predstop::bindings {
namespace {

namespace ps = predstop::sim;

// Runs f, turning the simulation library's exceptions into the module's Python exceptions.
template <class F>
auto translated(F&& f) -> decltype(f()) {
  try {
    return f();
  } catch (const ps::ConfigError& e) {
    throw ParameterError(e.field(), e.reason(), e.what());
  } catch (const ps::SimulationError& e) {
    throw SimulationError(e.what());
  }
}

template <class T>
py::array_t<T> to_array(const std::vector<T>& v) {
  return py::array_t<T>(static_cast<py::ssize_t>(v.size()), v.data());
}

void put_stats(py::dict& d, const ps::IntegratorStats& s) {
  d["cvode_steps"] = s.steps;
  d["cvode_rhs_evals"] = s.rhs_evals;
  d["cvode_jac_evals"] = s.jac_evals;
  d["cvode_linear_setups"] = s.linear_setups;
  d["cvode_error_test_failures"] = s.error_test_failures;
  d["cvode_convergence_failures"] = s.convergence_failures;
  d["cvode_restarts"] = s.restarts;
  d["cvode_roots"] = s.roots;
}

py::dict result_dict(const ps::Result& r) {
  py::dict d;
  d["t_s"] = to_array(r.t_s);
  d["theta_rad"] = to_array(r.theta_rad);
  d["omega_rad_s"] = to_array(r.omega_rad_s);
  d["current_a"] = to_array(r.current_a);
  d["brake_torque_nm"] = to_array(r.brake_torque_nm);
  d["voltage_v"] = to_array(r.voltage_v);
  d["theta_meas_rad"] = to_array(r.theta_meas_rad);
  d["theta_est_rad"] = to_array(r.theta_est_rad);
  d["omega_est_rad_s"] = to_array(r.omega_est_rad_s);
  d["current_meas_a"] = to_array(r.current_meas_a);
  d["fire_time_s"] = to_array(r.fire_time_s);
  d["speed_reference_rad_s"] = to_array(r.speed_reference_rad_s);
  d["phase"] = to_array(r.phase);
  d["command_kind"] = to_array(r.command_kind);
  d["decoder_flags"] = to_array(r.decoder_flags);
  d["brake_fire_time_s"] = r.brake_fire_time_s;
  d["actuation_time_s"] = r.actuation_time_s;
  d["stop_time_s"] = r.stop_time_s;
  d["overshoot_rad"] = r.overshoot_rad;
  d["final_error_rad"] = r.final_error_rad;
  d["predicted_error_std_rad"] = r.predicted_error_std_rad;
  d["ramp_start_time_s"] = r.ramp_start_time_s;
  d["friction_work_j"] = r.friction_work_j;
  d["brake_work_j"] = r.brake_work_j;
  d["settled"] = r.settled;
  d["fault_time_s"] = r.fault_time_s;
  d["fault_decoder_flags"] = r.fault_decoder_flags;
  d["fault_status"] = r.fault_status;
  d["brake_suspect_time_s"] = r.brake_suspect_time_s;
  d["brake_fault_time_s"] = r.brake_fault_time_s;
  d["brake_measured_deceleration_rad_s2"] = r.brake_measured_deceleration_rad_s2;
  d["brake_required_deceleration_rad_s2"] = r.brake_required_deceleration_rad_s2;
  d["motor_braking_time_s"] = r.motor_braking_time_s;
  put_stats(d, r.cvode);
  py::list moves;
  for (const ps::MoveResult& mv : r.moves) {
    py::dict x;
    x["move"] = mv.move;
    x["first_sample"] = mv.first_sample;
    x["samples"] = mv.samples;
    x["start_time_s"] = mv.start_time_s;
    x["start_angle_rad"] = mv.start_angle_rad;
    x["target_rad"] = mv.target_rad;
    x["cruise_speed_rad_s"] = mv.cruise_speed_rad_s;
    x["plant_brake_torque_nm"] = mv.plant_brake_torque_nm;
    x["plant_load_torque_nm"] = mv.plant_load_torque_nm;
    x["plant_dead_time_s"] = mv.actuation.dead_time_s;
    x["plant_brake_lag_s"] = mv.actuation.brake_lag_s;
    x["plant_stop_brake_torque_nm"] = mv.actuation.brake_torque_nm;
    x["lining_temperature_rise_k"] = mv.actuation.lining_temperature_rise_k;
    x["command_time_s"] = mv.command_time_s;
    x["stop_time_s"] = mv.stop_time_s;
    x["creep_speed_rad_s"] = mv.creep_speed_rad_s;
    x["creep_settled"] = mv.creep_settled;
    x["overshoot_rad"] = mv.overshoot_rad;
    x["final_error_rad"] = mv.final_error_rad;
    x["predicted_error_std_rad"] = mv.predicted_error_std_rad;
    x["landing"] = mv.landing;
    x["brake_landing_std_rad"] = mv.brake_landing_std_rad;
    x["trim_landing_std_rad"] = mv.trim_landing_std_rad;
    x["landing_fits"] = mv.landing_fits;
    x["at_rest"] = mv.at_rest;
    x["fault_time_s"] = mv.fault_time_s;
    x["brake_suspect_time_s"] = mv.brake_suspect_time_s;
    x["brake_fault_time_s"] = mv.brake_fault_time_s;
    x["fault_status"] = mv.fault_status;
    x["belief"] = mv.belief;
    x["aim_offset_rad"] = mv.aim_offset_rad;
    x["adaptation_status"] = mv.adaptation_status;
    x["estimate"] = mv.estimate;
    x["estimate_std"] = mv.estimate_std;
    x["estimate_trend"] = mv.estimate_trend;
    x["model_inertia_kgm2"] = mv.model_inertia_kgm2;
    x["model_load_torque_nm"] = mv.model_load_torque_nm;
    x["identified_inertia_kgm2"] = mv.identified_inertia_kgm2;
    x["identified_resisting_torque_nm"] = mv.identified_resisting_torque_nm;
    x["identified_inertia_std_kgm2"] = mv.identified_inertia_std_kgm2;
    x["identified_resisting_torque_std_nm"] = mv.identified_resisting_torque_std_nm;
    moves.append(x);
  }
  d["moves"] = moves;
  return d;
}

constexpr const char* kStateNames[ps::kStateSize] = {
    "theta_rad",      "omega_rad_s",   "current_a",       "bristle_rad",
    "brake_level_nm", "brake_bristle", "friction_work_j", "brake_work_j"};

py::dict trajectory_dict(const ps::Trajectory& tr) {
  py::dict d;
  d["t_s"] = to_array(tr.t_s);
  const auto n = static_cast<py::ssize_t>(tr.size());
  py::array_t<double> states({n, static_cast<py::ssize_t>(ps::kStateSize)}, tr.states.data());
  d["states"] = states;
  for (std::size_t i = 0; i < ps::kStateSize; ++i) {
    py::array_t<double> column(n);
    auto c = column.mutable_unchecked<1>();
    for (py::ssize_t k = 0; k < n; ++k)
      c(k) = tr.at(static_cast<std::size_t>(k), static_cast<ps::StateIndex>(i));
    d[kStateNames[i]] = column;
  }
  put_stats(d, tr.cvode);
  return d;
}

// A Python callable as the engine's controller. The loop runs with the GIL released, so each call
// takes it; the returned function is destroyed by the caller with the GIL held.
ps::ControllerCallback python_controller(const py::object& callback) {
  if (!PyCallable_Check(callback.ptr()))
    throw py::type_error("callback: must be callable as callback(Estimate) -> Command");
  return [fn = py::reinterpret_borrow<py::function>(callback)](const Estimate<double>& estimate) {
    py::gil_scoped_acquire gil;
    const py::object out = fn(estimate);
    if (!py::isinstance<Command<double>>(out)) {
      const std::string type = py::str(py::type::of(out).attr("__name__"));
      throw py::type_error("callback: must return a Command, got " + type);
    }
    return out.cast<Command<double>>();
  };
}

void bind_plant(py::module_& m) {
  py::enum_<ps::LoadKind>(m, "LoadKind", "how the load torque T_L depends on time and angle")
      .value("CONSTANT", ps::LoadKind::Constant)
      .value("STEP_AT_TIME", ps::LoadKind::StepAtTime)
      .value("STEP_AT_ANGLE", ps::LoadKind::StepAtAngle)
      .value("SPRING", ps::LoadKind::Spring);

  using LP = ps::LoadParams;
  py::class_<LP>(m, "LoadParams", "load torque T_L; T_L > 0 opposes motion along +θ")
      .def(py::init<>())
      .def_readwrite("kind", &LP::kind)
      .def_readwrite("torque_nm", &LP::torque_nm, "T_L before a step / spring offset [N·m]")
      .def_readwrite("step_torque_nm", &LP::step_torque_nm, "T_L after the step [N·m]")
      .def_readwrite("step_time_s", &LP::step_time_s, "instant of a STEP_AT_TIME step [s]")
      .def_readwrite("step_angle_rad", &LP::step_angle_rad, "angle of a STEP_AT_ANGLE step [rad]")
      .def_readwrite("spring_nm_per_rad", &LP::spring_nm_per_rad, "k of a SPRING load [N·m/rad]")
      .def_readwrite("spring_rest_angle_rad", &LP::spring_rest_angle_rad,
                     "θ0 of a SPRING load [rad]");

  using PP = ps::PlantParams;
  py::class_<PP>(m, "PlantParams", "true plant (default: the `paper` plant), SI units")
      .def(py::init<>())
      .def_readwrite("inertia_kgm2", &PP::inertia_kgm2, "J [kg·m²]")
      .def_readwrite("viscous_nm_s_per_rad", &PP::viscous_nm_s_per_rad, "B [N·m·s/rad]")
      .def_readwrite("resistance_ohm", &PP::resistance_ohm, "R [Ω]")
      .def_readwrite("inductance_h", &PP::inductance_h, "L [H]")
      .def_readwrite("torque_constant_nm_per_a", &PP::torque_constant_nm_per_a, "K_t [N·m/A]")
      .def_readwrite("back_emf_v_s_per_rad", &PP::back_emf_v_s_per_rad, "K_e [V·s/rad]")
      .def_readwrite("coulomb_torque_nm", &PP::coulomb_torque_nm, "LuGre T_c [N·m]")
      .def_readwrite("static_torque_nm", &PP::static_torque_nm,
                     "LuGre T_s >= T_c [N·m]; 0 switches LuGre off")
      .def_readwrite("stribeck_speed_rad_s", &PP::stribeck_speed_rad_s, "LuGre ω_s [rad/s]")
      .def_readwrite("bristle_stiffness_nm_per_rad", &PP::bristle_stiffness_nm_per_rad,
                     "LuGre σ0 [N·m/rad]")
      .def_readwrite("bristle_damping_nm_s_per_rad", &PP::bristle_damping_nm_s_per_rad,
                     "LuGre σ1 [N·m·s/rad]")
      .def_readwrite("brake_torque_nm", &PP::brake_torque_nm, "full brake torque T_b [N·m]")
      .def_readwrite("brake_lag_s", &PP::brake_lag_s, "brake lag τ_b [s]")
      .def_readwrite("brake_presliding_rad", &PP::brake_presliding_rad,
                     "brake contact deflection before sliding z_b [rad]")
      .def_readwrite("load", &PP::load, "load torque model")
      .def_readwrite("brake_delivered_fraction", &PP::brake_delivered_fraction,
                     "k_b, share of the commanded level the true brake delivers [1]; 1 healthy "
                     "(fault injection: < 1)");

  using ST = ps::PlantState;
  py::class_<ST>(m, "PlantState", "plant state (SI units)")
      .def(py::init<>())
      .def_readwrite("angle_rad", &ST::angle_rad, "θ [rad]")
      .def_readwrite("speed_rad_s", &ST::speed_rad_s, "ω [rad/s]")
      .def_readwrite("current_a", &ST::current_a, "i [A]")
      .def_readwrite("bristle_rad", &ST::bristle_rad, "LuGre z [rad]")
      .def_readwrite("brake_level_nm", &ST::brake_level_nm, "lagged brake level T_b [N·m]")
      .def_readwrite("brake_bristle", &ST::brake_bristle, "brake contact u_b in [−1, 1]")
      .def_readwrite("friction_work_j", &ST::friction_work_j, "∫T_f ω dt [J]")
      .def_readwrite("brake_work_j", &ST::brake_work_j, "∫T_brake ω dt [J]");

  py::tuple names(static_cast<std::size_t>(ps::kStateSize));
  for (std::size_t i = 0; i < ps::kStateSize; ++i) names[i] = kStateNames[i];
  m.attr("PLANT_STATE_NAMES") = names;

  m.def(
      "simulate_plant",
      [](const PP& plant,
         const py::array_t<double, py::array::c_style | py::array::forcecast>& times,
         double voltage_v,
         double brake_command_nm, bool drive_enabled, const ST& initial, double rtol, double atol,
         long max_steps) {
        if (times.ndim() != 1) throw ParameterError("times_s", "must be a 1-D array [s]");
        const std::vector<double> times_s(times.data(), times.data() + times.size());
        ps::OpenLoopInputs u;
        u.drive_enabled = drive_enabled;
        u.voltage_v = voltage_v;
        u.brake_command_nm = brake_command_nm;
        u.initial = initial;
        ps::IntegratorOptions o;
        o.rtol = rtol;
        o.atol = atol;
        o.max_steps = max_steps;
        const ps::Trajectory tr = translated([&] {
          py::gil_scoped_release release;
          return ps::simulate_open_loop(plant, u, times_s, o);
        });
        return trajectory_dict(tr);
      },
      py::arg("plant"), py::arg("times_s"), py::arg("voltage_v") = 0.0,
      py::arg("brake_command_nm") = 0.0, py::arg("drive_enabled") = true,
      py::arg("initial") = ST{}, py::arg("rtol") = ps::paper::rtol,
      py::arg("atol") = ps::paper::atol, py::arg("max_steps") = ps::paper::max_steps,
      "Open-loop plant from `initial` at t = 0 under fixed inputs (terminal voltage [V] or a "
      "disabled drive, brake command [N·m], the plant's load), sampled at times_s [s] "
      "(non-decreasing). Returns a dict: t_s, states (n × 8, columns PLANT_STATE_NAMES), one "
      "array per state name, and the cvode_* statistics.");
}

using Array = py::array_t<double, py::array::c_style | py::array::forcecast>;

// A std::vector<double> member as a numpy property: copied out on read, any 1-D array-like of
// numbers copied in on write.
template <class T>
void vector_property(py::class_<T>& cls, const char* name, std::vector<double> T::*member,
                     const char* doc) {
  cls.def_property(
      name, [member](const T& self) { return to_array(self.*member); },
      [member, name](T& self, const Array& values) {
        if (values.ndim() != 1)
          throw ParameterError(name, "must be a one-dimensional array");
        self.*member = std::vector<double>(values.data(), values.data() + values.size());
      },
      doc);
}

void bind_magnet_sensor(py::module_& m) {
  py::enum_<ps::SensorModel>(m, "SensorModel", "which sensor model produces the measured angle")
      .value("IDEAL", ps::SensorModel::Ideal, "delayed true angle + noise, quantized per rev")
      .value("HARMONIC", ps::SensorModel::Harmonic,
             "field channels of the harmonic magnet model, decoded by the MagnetDecoder")
      .value("TABLE", ps::SensorModel::Table,
             "field channels interpolated from a field table, decoded by the MagnetDecoder");
  py::enum_<ps::CalibrationSource>(m, "CalibrationSource",
                                   "where the magnet decoder's calibration comes from")
      .value("NONE", ps::CalibrationSource::None,
             "nominal: zero offsets, unit gain ratio, amplitude B0, no harmonics")
      .value("FIT", ps::CalibrationSource::Fit,
             "calibrate() on a slow bench turn of the same sensor model, at setup")
      .value("GIVEN", ps::CalibrationSource::Given, "MagnetSensorParams.calibration as given");

  using MP = ps::MagnetSensorParams;
  py::class_<MP> mp(m, "MagnetSensorParams",
                    "magnet path (eq. 11): field model, front end, magnet loss, "
                    "decoder calibration; used when SensorParams.model is not IDEAL");
  mp.def(py::init<>())
      .def_readwrite("channels", &MP::channels,
                     "2: (bx, by) pair decoded by atan2; 1: bx = B0·sin(θ + φ) decoded by asin")
      .def_readwrite("amplitude_t", &MP::amplitude_t, "harmonic model: B0 [T]")
      .def_readwrite("offset_x_rel", &MP::offset_x_rel, "bx offset [fraction of B0]")
      .def_readwrite("offset_y_rel", &MP::offset_y_rel, "by offset [fraction of B0]")
      .def_readwrite("gain_mismatch_rel", &MP::gain_mismatch_rel,
                     "by amplitude / bx amplitude − 1 [1]")
      .def_readwrite("phase_error_rad", &MP::phase_error_rad,
                     "non-orthogonality: by leads bx by 90° + this [rad]")
      .def_readwrite("harmonic2_rel", &MP::harmonic2_rel,
                     "2nd harmonic of each channel's waveform [fraction of B0]")
      .def_readwrite("harmonic3_rel", &MP::harmonic3_rel, "3rd harmonic [fraction of B0]")
      .def_readwrite("harmonic4_rel", &MP::harmonic4_rel, "4th harmonic [fraction of B0]")
      .def_readwrite("single_channel_phase_rad", &MP::single_channel_phase_rad,
                     "φ of eq. 11 with one channel [rad]");
  vector_property(mp, "table_angle_rad", &MP::table_angle_rad,
                  "table model: shaft angles [rad], >= 4, strictly increasing, spanning less "
                  "than one turn (copied in and out)");
  vector_property(mp, "table_bx_t", &MP::table_bx_t, "table model: bx at each angle [T]");
  vector_property(mp, "table_by_t", &MP::table_by_t, "table model: by at each angle [T]");
  mp.def_readwrite("field_noise_rms_t", &MP::field_noise_rms_t,
                   "white noise per field channel [T]")
      .def_readwrite("adc_bits", &MP::adc_bits, "ADC resolution per channel [bit]; 0 = no ADC")
      .def_readwrite("adc_full_scale_t", &MP::adc_full_scale_t, "ADC range ±full scale [T]")
      .def_readwrite("skew_s", &MP::skew_s,
                     "by converted this long after bx [s] (two channels); 0 = simultaneous")
      .def_readwrite("field_loss_time_s", &MP::field_loss_time_s,
                     "the magnet's field is 0 from this instant on [s]; negative = never")
      .def_readwrite("calibration_source", &MP::calibration_source, "CalibrationSource")
      .def_readwrite("calibration", &MP::calibration,
                     "MagnetCalibration used when calibration_source = GIVEN")
      .def_readwrite("calibration_samples", &MP::calibration_samples,
                     "readings of the calibration turn (calibration_source = FIT)")
      .def_readwrite("field_low_rel", &MP::field_low_rel,
                     "|B| below this × amplitude flags FIELD_LOW [1]")
      .def_readwrite("field_high_rel", &MP::field_high_rel,
                     "|B| above this × amplitude flags FIELD_HIGH [1]")
      .def_readwrite("single_channel_range_rad", &MP::single_channel_range_rad,
                     "one channel: usable |θ + φ| [rad], <= π/2");
}

void bind_experiment(py::module_& m) {
  using DP = ps::DriveParams;
  py::class_<DP>(m, "DriveParams", "drive at the control rate: PI speed loop, start ramp, delays")
      .def(py::init<>())
      .def_readwrite("cruise_speed_rad_s", &DP::cruise_speed_rad_s,
                     "signed cruise speed of DRIVE commands [rad/s]")
      .def_readwrite("start_acceleration_rad_s2", &DP::start_acceleration_rad_s2,
                     "start ramp limit [rad/s²]")
      .def_readwrite("speed_kp_v_s_per_rad", &DP::speed_kp_v_s_per_rad, "PI kp [V·s/rad]")
      .def_readwrite("speed_ki_v_per_rad", &DP::speed_ki_v_per_rad, "PI ki [V/rad]")
      .def_readwrite("supply_voltage_v", &DP::supply_voltage_v, "saturation ±V_supply [V]")
      .def_readwrite("dead_time_s", &DP::dead_time_s,
                     "τ_d: stop command → bridge off + brake on [s]")
      .def_readwrite("stop_arm_speed_rad_s", &DP::stop_arm_speed_rad_s,
                     "predictive/reactive armed once ω̂ towards the target exceeds this [rad/s]");

  using SP = ps::SensorParams;
  py::class_<SP>(m, "SensorParams",
                 "sensor: latency, noise, spikes, quantization; or the magnet path")
      .def(py::init<>())
      .def_readwrite("latency_s", &SP::latency_s, "measurement age [s]")
      .def_readwrite("white_noise_rms_rad", &SP::white_noise_rms_rad, "white noise rms [rad]")
      .def_readwrite("colored_noise_rms_rad", &SP::colored_noise_rms_rad,
                     "Gauss–Markov noise rms [rad]")
      .def_readwrite("colored_noise_time_s", &SP::colored_noise_time_s,
                     "Gauss–Markov correlation time [s]")
      .def_readwrite("spike_probability", &SP::spike_probability, "per sample, in [0, 1]")
      .def_readwrite("spike_amplitude_rad", &SP::spike_amplitude_rad, "± spike size [rad]")
      .def_readwrite("resolution_bits", &SP::resolution_bits,
                     "counts per revolution = 2^bits; 0 = no quantization")
      .def_readwrite("model", &SP::model,
                     "SensorModel: IDEAL uses the fields above; HARMONIC/TABLE the magnet path "
                     "(latency, colored noise and spikes apply to both)")
      .def_readwrite("magnet", &SP::magnet, "MagnetSensorParams of the magnet path");

  using SM = ps::SimulationParams;
  py::class_<SM>(m, "SimulationParams", "run length, sampling, CVODE tolerances, seed")
      .def(py::init<>())
      .def_readwrite("duration_s", &SM::duration_s, "longest run [s]")
      .def_readwrite("sample_period_s", &SM::sample_period_s,
                     "Ts of sensor, observer, controller and drive [s]")
      .def_readwrite("rtol", &SM::rtol, "CVODE relative tolerance [1]")
      .def_readwrite("atol", &SM::atol, "CVODE absolute tolerance [SI units of each state]")
      .def_readwrite("max_steps", &SM::max_steps, "CVODE internal steps allowed per sample")
      .def_readwrite("voltage_response", &SM::voltage_response,
                     "the motor's exact response to each voltage step carried analytically "
                     "instead of a CVODE restart at every sample")
      .def_readwrite("seed", &SM::seed, "sensor noise seed")
      .def_readwrite("settle_time_s", &SM::settle_time_s, "end the run once at rest this long [s]")
      .def_readwrite("rest_speed_rad_s", &SM::rest_speed_rad_s,
                     "|ω| at or below which the shaft is at rest [rad/s]");

  py::enum_<ps::ControllerKind>(m, "ControllerKind")
      .value("PREDICTIVE", ps::ControllerKind::Predictive)
      .value("REACTIVE", ps::ControllerKind::Reactive)
      .value("PID", ps::ControllerKind::Pid)
      .value("CALLBACK", ps::ControllerKind::Callback)
      .value("RAMP", ps::ControllerKind::Ramp);

  py::enum_<ps::ObserverKind>(m, "ObserverKind", "which observer feeds the controller")
      .value("TRACKING", ps::ObserverKind::Tracking)
      .value("KALMAN", ps::ObserverKind::Kalman)
      .value("CURRENT", ps::ObserverKind::Current);

  py::enum_<ps::PredictorKind>(m, "PredictorKind", "how the predictive stop predicts the motion")
      .value("CONSTANT_SPEED", ps::PredictorKind::ConstantSpeed)
      .value("DRIVE_MODEL", ps::PredictorKind::DriveModel);

  using CS = ps::CurrentSensorParams;
  py::class_<CS>(m, "CurrentSensorParams", "the drive's motor-current measurement")
      .def(py::init<>())
      .def_readwrite("white_noise_rms_a", &CS::white_noise_rms_a, "white noise rms [A]")
      .def_readwrite("offset_a", &CS::offset_a, "constant offset [A]")
      .def_readwrite("adc_bits", &CS::adc_bits, "ADC resolution; 0 = no ADC [bit]")
      .def_readwrite("full_scale_a", &CS::full_scale_a, "ADC range ±full scale [A]")
      .def_readwrite("calibration_s", &CS::calibration_s,
                     "the drive's offset calibration at rest before the first move, refined while "
                     "the bridge is off; 0 = uncalibrated [s]");

  using BS = ps::BrakeSupervisionParams;
  py::class_<BS>(m, "BrakeSupervisionParams",
                 "deceleration monitoring of the brake stop (IEC 61800-5-2 SS1) and motor "
                 "braking on a BRAKE_FAULT")
      .def(py::init<>())
      .def_readwrite("monitor", &BS::monitor, "monitoring on or off")
      .def_readwrite("fraction", &BS::fraction, "required share of the expected deceleration [1]")
      .def_readwrite("window_s", &BS::window_s,
                     "the first judgement is at the last sample at or before actuation + lag + "
                     "window [s]")
      .def_readwrite("bandwidth_rad_s", &BS::bandwidth_rad_s,
                     "bandwidth of the safety channel's speed estimate [rad/s]")
      .def_readwrite("history_s", &BS::history_s,
                     "how far before the actuation the monitor's fit of the angle reaches [s]")
      .def_readwrite("outlier_gate_rad", &BS::outlier_gate_rad,
                     "safety observer outlier gate [rad]; 0 = off")
      .def_readwrite("rest_speed_rad_s", &BS::rest_speed_rad_s,
                     "|ω̂| at or below which the stop is complete [rad/s]")
      .def_readwrite("motor_braking_nm", &BS::motor_braking_nm,
                     "motor braking torque while the brake is suspected and on a BRAKE_FAULT "
                     "[N·m]; 0 = off");
  using MS = ps::MoveSequenceParams;
  py::class_<MS> ms(m, "MoveSequenceParams",
                    "a run as N consecutive moves, each from rest where the previous ended; the "
                    "plant's state carries over");
  vector_property(ms, "targets_rad", &MS::targets_rad, "absolute targets, one per move [rad]");
  vector_property(ms, "cruise_speeds_rad_s", &MS::cruise_speeds_rad_s,
                  "|cruise speed| per move (empty: the drive's) [rad/s]");
  ms.def(py::init<>())
      .def_readwrite("moves", &MS::moves, "number of moves when targets_rad is empty [1]")
      .def_readwrite("step_rad", &MS::step_rad,
                     "signed step between targets; 0: target_rad (target_m = target_rad + m·step) [rad]")
      .def_readwrite("brake_fade_per_move", &MS::brake_fade_per_move,
                     "true brake torque × (1 − fade)^m in move m (0-based) [1]")
      .def_readwrite("load_change_nm_per_move", &MS::load_change_nm_per_move,
                     "true constant load + m·change in move m [N·m]");
  py::enum_<ps::AdaptationKind>(m, "AdaptationKind", "learning across stops")
      .value("OFF", ps::AdaptationKind::Off)
      .value("BRAKING", ps::AdaptationKind::Braking)
      .value("TERMINAL", ps::AdaptationKind::Terminal);
  using AP = ps::AdaptationParams;
  py::class_<AP>(m, "AdaptationParams",
                 "learning across stops between moves (controller = PREDICTIVE); the learner's "
                 "prior is set from the predictive belief by the engine")
      .def(py::init<>())
      .def_readwrite("kind", &AP::kind, "AdaptationKind")
      .def_readwrite("learner", &AP::learner, "BrakingLearnerParams (band, prior σ, drift σ)")
      .def_readwrite("terminal", &AP::terminal, "TerminalCorrectionParams")
      .def_readwrite("frozen", &AP::frozen, "fit and report, never change the belief")
      .def_readwrite("identify_drive", &AP::identify_drive,
                     "kind = BRAKING: also identify J and T_resist while driving and give the next "
                     "moves the identified inertia and load")
      .def_readwrite("identifier", &AP::identifier,
                     "DriveIdentifierParams: band and σ of J (scaled to the controller's J), band "
                     "of T_resist; priors, K_t, Ts, noise and filter set by the engine")
      .def_readwrite("identifier_memory_s", &AP::identifier_memory_s,
                     "memory of the identification: λ = exp(−Ts/memory) [s]")
      .def_readwrite("identifier_observer_bandwidth_rad_s",
                     &AP::identifier_observer_bandwidth_rad_s,
                     "bandwidth of the identification's tracking observer, at most 0.5/Ts [rad/s]")
      .def_readwrite("bridge_cutoff", &AP::bridge_cutoff,
                     "date each stop's actuation by the bridge's cut-off in the measured current "
                     "and give it to the learner as a measurement of the dead time");

  using BLP = ps::BlendParams;
  py::class_<BLP>(m, "BlendParams",
                  "predictive mode blend: the brake fires as in brake mode, the motor trims the "
                  "landing from the actuation on (controller = PREDICTIVE)")
      .def(py::init<>())
      .def_readwrite("enabled", &BLP::enabled)
      .def_readwrite("landing", &BLP::landing,
                     "BlendLandingParams: torque_limit, final_band, taper_speed, rest_speed; the "
                     "model and target are the move's belief")
      .def_readwrite("observer_bandwidth_rad_s", &BLP::observer_bandwidth_rad_s,
                     "bandwidth of the landing's current-input observer (the model's brake an input), at most 0.5/Ts [rad/s]");

  py::enum_<ps::LandingKind>(m, "LandingKind", "the landing a move's stop made")
      .value("NONE", ps::LandingKind::None, "no stop of the predictive kind")
      .value("BRAKE", ps::LandingKind::Brake, "the brake alone")
      .value("BLEND", ps::LandingKind::Blend, "brake + the motor's trim")
      .value("CREEP", ps::LandingKind::Creep, "the brake from a creep approach");
  using LP = ps::LandingParams;
  py::class_<LP>(m, "LandingParams",
                 "the tolerance a move must land within and, in mode auto, the landing chosen "
                 "per move to fit it (the predicted 99 % band, kToleranceBandZ·σ)")
      .def(py::init<>())
      .def_readwrite("tolerance_rad", &LP::tolerance_rad, "± on the final angle [rad]; 0 = none")
      .def_readwrite("automatic", &LP::automatic,
                     "mode auto: per move the brake alone when its band fits, else the trim")
      .def_readwrite("can_trim", &LP::can_trim,
                     "the drive's bridge may stay on while the brake acts (mode blend, auto)");
  m.attr("TOLERANCE_BAND_Z") = ps::kToleranceBandZ;

  using AS = ps::ActuationScatterParams;
  py::class_<AS>(m, "ActuationScatterParams",
                 "per-stop scatter of the true actuation: each stop's dead time, brake lag and "
                 "torque drawn from normals truncated at ±3σ (own streams keyed by the seed), a "
                 "direction asymmetry and the lining's heat; all zero by default (no scatter)")
      .def(py::init<>())
      .def_readwrite("dead_time_std_s", &AS::dead_time_std_s,
                     "σ of the per-stop dead time, <= drive.dead_time_s [s]")
      .def_readwrite("brake_lag_std_s", &AS::brake_lag_std_s,
                     "σ of the per-stop brake lag, <= plant.brake_lag_s [s]")
      .def_readwrite("brake_torque_std", &AS::brake_torque_std,
                     "σ of the per-stop brake torque relative to T_b, <= 1 [1]")
      .def_readwrite("brake_asymmetry", &AS::brake_asymmetry,
                     "a: T_b·(1 ± a/2) stopping a motion along ±θ, |a| <= 1 [1]")
      .def_readwrite("thermal_capacity_j_per_k", &AS::thermal_capacity_j_per_k,
                     "heat capacity of the lining; 0 = no heating [J/K]")
      .def_readwrite("thermal_time_s", &AS::thermal_time_s, "cooling time constant of the lining [s]")
      .def_readwrite("torque_per_kelvin", &AS::torque_per_kelvin,
                     "relative torque loss per kelvin of the lining's rise, in [0, 1] [1/K]");

  using CB = ps::ControllerBelief;
  py::class_<CB>(m, "ControllerBelief",
                 "what the controller believes about the plant; the engine derives the models of "
                 "`predictive`, `current_observer`, `drive_model` and `ramp` from it")
      .def(py::init<>())
      .def_readwrite("inertia_kgm2", &CB::inertia_kgm2, "J [kg·m²]")
      .def_readwrite("brake_torque_nm", &CB::brake_torque_nm, "T_b at full torque [N·m]")
      .def_readwrite("dead_time_s", &CB::dead_time_s, "τ_d, command → brake [s]")
      .def_readwrite("brake_lag_s", &CB::brake_lag_s, "τ_b, first-order torque rise [s]")
      .def_readwrite("coulomb_torque_nm", &CB::coulomb_torque_nm, "T_c [N·m]")
      .def_readwrite("viscous_nm_s_per_rad", &CB::viscous_nm_s_per_rad, "B [N·m·s/rad]")
      .def_readwrite("static_torque_nm", &CB::static_torque_nm,
                     "T_s, breakaway torque (current observer; <= T_c: Coulomb only) [N·m]")
      .def_readwrite("stribeck_speed_rad_s", &CB::stribeck_speed_rad_s, "ω_s [rad/s]")
      .def_readwrite("load_torque_nm", &CB::load_torque_nm,
                     "T_L, constant load; > 0 opposes motion along +θ [N·m]")
      .def_readwrite("rest_compliance_rad_per_nm", &CB::rest_compliance_rad_per_nm,
                     "spring-back at rest per braking torque [rad/(N·m)]")
      .def_readwrite("resistance_ohm", &CB::resistance_ohm, "R [Ω]")
      .def_readwrite("inductance_h", &CB::inductance_h, "L [H]")
      .def_readwrite("torque_constant_nm_per_a", &CB::torque_constant_nm_per_a, "K_t [N·m/A]")
      .def_readwrite("back_emf_v_s_per_rad", &CB::back_emf_v_s_per_rad, "K_e [V·s/rad]")
      .def_readwrite("dead_time_std_s", &CB::dead_time_std_s,
                     "believed stop-to-stop σ of τ_d (the landing band), <= dead_time_s [s]")
      .def_readwrite("brake_torque_std", &CB::brake_torque_std,
                     "believed stop-to-stop σ of T_b relative to it, <= 1 [1]")
      .def_readwrite("brake_lag_std_s", &CB::brake_lag_std_s,
                     "believed stop-to-stop σ of τ_b, <= brake_lag_s [s]");

  using EC = ps::ExperimentConfig;
  py::class_<EC>(m, "ExperimentConfig",
                 "closed-loop experiment; the default is the reference scenario `paper`. The "
                 "experiment copies target_rad and simulation.sample_period_s into the "
                 "controller and observer parameters.")
      .def(py::init<>())
      .def_readwrite("target_rad", &EC::target_rad, "θ_ref of the move from rest at 0 [rad]")
      .def_readwrite("plant", &EC::plant, "true plant")
      .def_readwrite("belief", &EC::belief,
                     "ControllerBelief: the controller's model of the plant (the model fields of "
                     "predictive, current_observer, drive_model and ramp are derived from it)")
      .def_readwrite("drive", &EC::drive)
      .def_readwrite("sensor", &EC::sensor)
      .def_readwrite("current_sensor", &EC::current_sensor, "CurrentSensorParams")
      .def_readwrite("observer_kind", &EC::observer_kind,
                     "ObserverKind: TRACKING uses `observer`, KALMAN uses `kalman`, CURRENT uses "
                     "`current_observer`")
      .def_readwrite("observer", &EC::observer,
                     "TrackingObserverParams (observer_kind = TRACKING)")
      .def_readwrite("kalman", &EC::kalman, "KalmanObserverParams (observer_kind = KALMAN)")
      .def_readwrite("current_observer", &EC::current_observer,
                     "CurrentObserverParams (observer_kind = CURRENT)")
      .def_readwrite("controller", &EC::controller, "which controller runs")
      .def_readwrite("predictive", &EC::predictive, "PredictiveStopParams (its model fields come from `belief`)")
      .def_readwrite("predictor", &EC::predictor,
                     "PredictorKind: CONSTANT_SPEED (eq. 15–16) or DRIVE_MODEL (drive-aware)")
      .def_readwrite("drive_model", &EC::drive_model,
                     "DriveModelParams: the drive-aware stop's motor model (R, L, K_t, K_e from "
                     "`belief`; cruise speed, ramp, PI gains and supply from `drive`, the "
                     "mechanics from `predictive`)")
      .def_readwrite("prediction_horizon_s", &EC::prediction_horizon_s,
                     "drive-aware stop: look-ahead of the averaged command instant [s]")
      .def_readwrite("fire_time_average_delay_s", &EC::fire_time_average_delay_s,
                     "drive-aware stop: the command instant's average starts this long after the "
                     "move's first prediction [s]")
      .def_readwrite("reactive", &EC::reactive, "ReactiveStopParams")
      .def_readwrite("ramp", &EC::ramp, "RampStopParams (controller = RAMP)")
      .def_readwrite("pid", &EC::pid, "PidParams")
      .def_readwrite("simulation", &EC::simulation)
      .def_readwrite("brake_monitor", &EC::brake_monitor, "BrakeSupervisionParams")
      .def_readwrite("sequence", &EC::sequence, "MoveSequenceParams (one move by default)")
      .def_readwrite("adaptation", &EC::adaptation, "AdaptationParams (off by default)")
      .def_readwrite("blend", &EC::blend, "BlendParams (off by default: brake mode)")
      .def_readwrite("landing", &EC::landing, "LandingParams (no tolerance by default)")
      .def_readwrite("actuation_scatter", &EC::actuation_scatter,
                     "ActuationScatterParams (none by default)");

  py::class_<ps::Experiment>(m, "Experiment",
                             "closed loop (docs/design.md §3), entirely in C++; run() releases the "
                             "GIL, so use one Experiment per thread")
      .def(py::init([](const EC& config) {
             return translated([&] { return std::make_unique<ps::Experiment>(config); });
           }),
           py::arg("config") = EC{}, "validate the config (ParameterError names the field)")
      .def(
          "run",
          [](ps::Experiment& self, const py::object& callback) {
            ps::Result r;
            if (callback.is_none()) {
              r = translated([&] {
                py::gil_scoped_release release;
                return self.run();
              });
            } else {
              const ps::ControllerCallback controller = python_controller(callback);
              r = translated([&] {
                py::gil_scoped_release release;
                return self.run(controller);
              });
            }
            return result_dict(r);
          },
          py::arg("callback") = py::none(),
          "Run the experiment. callback(Estimate) -> Command replaces the built-in controller "
          "(config.controller must be CALLBACK). Returns a dict of per-sample arrays (t_s, "
          "theta_rad, omega_rad_s, current_a, brake_torque_nm, voltage_v, theta_meas_rad, "
          "theta_est_rad, omega_est_rad_s, current_meas_a, fire_time_s, speed_reference_rad_s, phase, "
          "command_kind, decoder_flags) and scalars (brake_fire_time_s, actuation_time_s, "
          "stop_time_s, overshoot_rad, final_error_rad, predicted_error_std_rad, ramp_start_time_s, friction_work_j, "
          "brake_work_j, settled, cvode_*, fault_time_s, fault_decoder_flags, fault_status, "
          "brake_suspect_time_s, brake_fault_time_s, brake_measured_deceleration_rad_s2, "
          "brake_required_deceleration_rad_s2, motor_braking_time_s; those of the "
          "last move of a sequence) and moves: a list of per-move dicts (move, first_sample, "
          "samples, start_time_s, target_rad, command_time_s, stop_time_s from the move's start, "
          "creep_speed_rad_s, creep_settled, "
          "overshoot_rad, final_error_rad, predicted_error_std_rad, landing, brake_landing_std_rad, "
          "trim_landing_std_rad, landing_fits, at_rest, fault_*, brake_suspect_time_s, "
          "brake_fault_time_s, belief, estimate, estimate_std, "
          "estimate_trend, adaptation_status, aim_offset_rad, cruise_speed_rad_s, plant_brake_torque_nm, "
          "plant_load_torque_nm).")
      .def_property_readonly("config", &ps::Experiment::config,
                             "the configuration as used (target and Ts copied in)")
      .def_property_readonly("learner", &ps::Experiment::learner, py::return_value_policy::reference_internal,
                             "the braking learner's state (carries over between runs)")
      .def_property_readonly("terminal_correction", &ps::Experiment::terminal_correction,
                             py::return_value_policy::reference_internal, "the terminal correction's state")
      .def("reset_adaptation", &ps::Experiment::reset_adaptation, "back to the prior belief")
      .def("set_adaptation_frozen", &ps::Experiment::set_adaptation_frozen, py::arg("frozen"),
           "freeze (fit and report, never change the belief) or release the adaptation")
      .def_property_readonly("calibration", &ps::Experiment::calibration,
                             "CalibrationFit of the magnet decoder in use (residuals 0 unless "
                             "calibration_source = FIT)");
  m.def("prepared", &ps::prepared, py::arg("config"),
        "the configuration as the engine runs it: the controller's belief in every model "
        "(predictive, current_observer, drive_model, ramp), the target and Ts in the controllers "
        "and observers, the drive's settings in the drive-aware stop's loop model");
  m.def("bridge_cutoff_params", &ps::bridge_cutoff_params, py::arg("config"),
        "the bridge cut-off detector's settings the engine's learner uses for `config` "
        "(L/R of the belief, the current sensor's noise and offset, Ts)");
  m.def(
      "blend_landing_settings",
      [](const ps::ExperimentConfig& config) {
        const ps::ExperimentConfig c = ps::prepared(config);
        const CurrentObserverParams<double> observer = ps::landing_observer_params(c, c.predictive);
        const BlendLandingParams<double> landing = ps::landing_with_estimate_noise(
            ps::blend_landing_params(c, c.predictive, c.target_rad), observer,
            c.current_observer.torque_constant, std::pow(ps::sample_angle_noise_rad(c.sensor), 2),
            ps::current_sample_noise_a(c.current_sensor));
        return py::make_tuple(landing, observer);
      },
      py::arg("config"),
      "(BlendLandingParams, CurrentObserverParams): the blend landing and its own observer as the "
      "engine configures them for the first move of `config` (the prior belief, aimed at the "
      "target; the landing's σ of θ̂, ω̂ and d̂ from its observer under the sensors' noise)");
}

}  // namespace

void bind_sim(py::module_& m) {
  bind_plant(m);
  bind_magnet_sensor(m);
  bind_experiment(m);
}

}  // namespace predstop::bindings
