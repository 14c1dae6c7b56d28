// The default chain (CurrentObserver → DriveAwareStop) replayed open loop from a recorded log on a
// clock that has been running for t0 seconds, in float and in double (bench/uptime_envelope.py
// makes the logs and reads the answers; docs/embedded.md, "Time that does not decay").
//
// Per sample k, in the engine's call order (experiment.cpp; cpp/sim/src/replay.cpp, which runs
// the same loop in double on the engine's own classes):
//   t = Time<Scalar>(t0 + k·Ts)              the drive's clock, built in double as a drive
//                                            builds it from its counter
//   observer.update(t, θ_meas, i_meas, V)    V: the PI's voltage of the last sample (NaN first
//                                            and once the stop acts); a flagged sample is NaN
//   arm once ω̂ points towards the target faster than drive.stop_arm_speed_rad_s, or on a fault
//   stop.step(ω̂ …, {r, I, i_meas, d̂})       the drive's reference and integrator before its
//                                            update; after a fault a NaN estimate
//   latch the first Brake/Hold: fire = max(fire_time, t), its predicted rest angle (eq. 12–16)
//   the speed PI (DriveModel::drive_update, sim::SpeedDrive's law) on ω̂ until fire + τ_d
//
// Usage: uptime_chain T0[,T0…] RUN_DIR…   (each RUN_DIR holds params.txt and log.bin)
//   params.txt: "stop.<field> v", "drive.<field> v", "observer.<field> v", "horizon v",
//               "average_delay v", "arm_speed v", "dead_time v" (v a double in text); every
//               field of the three parameter structs must be given exactly once.
//   log.bin:    little-endian float64 rows (time, measured angle, measured current, flags).
// Prints one JSON line per run and per (scalar, t0):
//   {"run": DIR, "scalar": "float", "t0": T0, "sample": k, "fire_s": fire − t0,
//    "rest_rad": predicted rest angle, "speed_rad_s": ω̂ at the latching sample,
//    "status": "Ok" or the stop's fault reason}
// fire − t0 is formed in double from the instant's whole seconds and fraction (exact: t0 is a
// whole number of seconds).
#include <cmath>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <fstream>
#include <limits>
#include <map>
#include <sstream>
#include <string>
#include <vector>

#include "predstop/predstop.hpp"

namespace {

using namespace predstop;

// Every field of the parameter structs the chain is configured with (one list per struct; a
// field missing here or in params.txt is an error, so none is left at a default unnoticed).
#define PREDSTOP_STOP_FIELDS(X)                                                                  \
  X(target) X(inertia) X(brake_torque) X(coulomb_torque) X(viscous_coefficient) X(load_torque) \
  X(dead_time) X(brake_lag) X(sample_period) X(rest_speed) X(rest_compliance)                   \
  X(fire_time_filter) X(use_acceleration) X(creep_speed) X(creep_deceleration)                  \
  X(creep_settle_time)
#define PREDSTOP_DRIVE_FIELDS(X)                                                                 \
  X(inertia) X(viscous_coefficient) X(coulomb_torque) X(load_torque) X(resistance)               \
  X(inductance) X(torque_constant) X(back_emf) X(supply_voltage) X(speed_kp) X(speed_ki)        \
  X(cruise_speed) X(start_acceleration) X(sample_period)
#define PREDSTOP_OBSERVER_FIELDS(X)                                                              \
  X(bandwidth) X(cruise_bandwidth) X(narrowing_time) X(disturbance_bandwidth)                    \
  X(disturbance_gate) X(disturbance_hold_speed) X(disturbance_hold_time) X(sample_period)       \
  X(latency) X(inertia) X(torque_constant) X(coulomb_torque) X(viscous_coefficient)             \
  X(static_torque) X(stribeck_speed) X(load_torque) X(stick_speed) X(electrical_time_constant)  \
  X(resistance) X(back_emf) X(current_correction_bandwidth) X(outlier_gate)                     \
  X(max_consecutive_outliers)

template <class T>
void assign(T& field, double value) {
  field = static_cast<T>(value);  // a float build is configured with the double's nearest float
}
void assign(bool& field, double value) { field = value != 0.0; }

template <class Scalar>
struct ChainParams {
  DriveAwareStopParams<Scalar> stop{};
  CurrentObserverParams<Scalar> observer{};
  Scalar arm_speed{0};  // drive.stop_arm_speed_rad_s [rad/s]
  Scalar dead_time{0};  // drive.dead_time_s: the latched stop acts at fire + τ_d [s]
};

// Sets the named field; false for an unknown name.
template <class Scalar>
bool set_field(ChainParams<Scalar>& p, const std::string& name, double v) {
  const auto is = [&name](const char* prefix, const char* field) {
    return name == std::string(prefix) + field;
  };
#define PREDSTOP_STOP(f) if (is("stop.", #f)) return assign(p.stop.stop.f, v), true;
#define PREDSTOP_DRIVE(f) if (is("drive.", #f)) return assign(p.stop.drive.f, v), true;
#define PREDSTOP_OBSERVER(f) if (is("observer.", #f)) return assign(p.observer.f, v), true;
  PREDSTOP_STOP_FIELDS(PREDSTOP_STOP)
  PREDSTOP_DRIVE_FIELDS(PREDSTOP_DRIVE)
  PREDSTOP_OBSERVER_FIELDS(PREDSTOP_OBSERVER)
#undef PREDSTOP_STOP
#undef PREDSTOP_DRIVE
#undef PREDSTOP_OBSERVER
  if (name == "horizon") return assign(p.stop.horizon, v), true;
  if (name == "average_delay") return assign(p.stop.average_delay, v), true;
  if (name == "arm_speed") return assign(p.arm_speed, v), true;
  if (name == "dead_time") return assign(p.dead_time, v), true;
  return false;
}

std::size_t field_count() {
#define PREDSTOP_COUNT(f) +1
  return 4 PREDSTOP_STOP_FIELDS(PREDSTOP_COUNT) PREDSTOP_DRIVE_FIELDS(PREDSTOP_COUNT)
      PREDSTOP_OBSERVER_FIELDS(PREDSTOP_COUNT);
#undef PREDSTOP_COUNT
}

[[noreturn]] void fail(const std::string& what) {
  std::fprintf(stderr, "uptime_chain: %s\n", what.c_str());
  std::exit(2);
}

std::map<std::string, double> read_params(const std::string& dir) {
  std::ifstream in(dir + "/params.txt");
  if (!in) fail(dir + "/params.txt: cannot read");
  std::map<std::string, double> values;
  std::string line;
  while (std::getline(in, line)) {
    std::istringstream fields(line);
    std::string name, text;
    if (!(fields >> name >> text)) continue;
    if (!values.emplace(name, std::strtod(text.c_str(), nullptr)).second)
      fail(dir + ": " + name + " given twice");
  }
  return values;
}

template <class Scalar>
ChainParams<Scalar> chain_params(const std::string& dir, const std::map<std::string, double>& v) {
  ChainParams<Scalar> p;
  for (const auto& [name, value] : v)
    if (!set_field(p, name, value)) fail(dir + ": unknown parameter " + name);
  if (v.size() != field_count())
    fail(dir + ": " + std::to_string(v.size()) + " parameters, the chain has " +
         std::to_string(field_count()));
  return p;
}

struct Log {
  std::vector<double> time, angle, current, flags;
};

Log read_log(const std::string& dir) {
  std::ifstream in(dir + "/log.bin", std::ios::binary);
  if (!in) fail(dir + "/log.bin: cannot read");
  std::vector<double> raw;
  double row[4];
  while (in.read(reinterpret_cast<char*>(row), sizeof row)) raw.insert(raw.end(), row, row + 4);
  Log log;
  for (std::size_t k = 0; k < raw.size(); k += 4) {
    log.time.push_back(raw[k]);
    log.angle.push_back(raw[k + 1]);
    log.current.push_back(raw[k + 2]);
    log.flags.push_back(raw[k + 3]);
  }
  if (log.time.empty()) fail(dir + "/log.bin: no samples");
  return log;
}

struct Landing {
  long sample{-1};  // the latching sample, −1 without a stop
  double fire_s{NAN};       // fire instant − t0 [s]
  double rest_rad{NAN};     // predicted rest angle [rad]
  double speed_rad_s{NAN};  // ω̂ at the latching sample [rad/s]
  Status status{Status::Ok};
};

template <class Scalar>
Landing replay(const ChainParams<Scalar>& p, const Log& log, double ts, double t0) {
  CurrentObserver<Scalar> observer;
  DriveAwareStop<Scalar> stop;
  DriveModel<Scalar> pi;  // the speed PI's law
  if (observer.configure(p.observer) != Status::Ok) fail("observer parameters");
  if (stop.configure(p.stop) != Status::Ok) fail("stop parameters");
  if (pi.configure(drive_model_of(p.stop)) != Status::Ok) fail("drive parameters");
  DriveState<Scalar> drive{};
  const Scalar nan = std::numeric_limits<Scalar>::quiet_NaN();
  const Scalar direction =
      p.stop.stop.target != Scalar(0) ? (p.stop.stop.target > Scalar(0) ? Scalar(1) : Scalar(-1))
                                      : (p.stop.drive.cruise_speed >= Scalar(0) ? Scalar(1) : Scalar(-1));
  Scalar volts = nan;
  bool armed = false, latched = false, actuated = false;
  Time<Scalar> actuation{};
  Landing out;
  for (std::size_t k = 0; k < log.time.size(); ++k) {
    if (!(std::abs(log.time[k] - static_cast<double>(k) * ts) <= 1e-9))
      fail("the log's samples are not k·Ts apart");
    const Time<Scalar> t(t0 + static_cast<double>(k) * ts);
    if (latched && !actuated && actuation <= t) actuated = true;
    const Scalar angle = log.flags[k] != 0.0 ? nan : Scalar(log.angle[k]);
    const Scalar current = Scalar(log.current[k]);
    (void)observer.update(t, angle, current, volts);
    Estimate<Scalar> est = observer.estimate();
    const bool fault = observer.faulted();
    if (!armed && (fault || direction * est.speed > p.arm_speed)) armed = true;
    if (fault) est.angle = est.speed = est.acceleration = nan;
    Command<Scalar> cmd{};
    if (armed)
      cmd = stop.step(est, {drive.reference, drive.integral, current, observer.disturbance()});
    if (!latched && (cmd.kind == CommandKind::Brake || cmd.kind == CommandKind::Hold)) {
      latched = true;
      const Time<Scalar> fire = is_finite(cmd.fire_time) && cmd.fire_time > t ? cmd.fire_time : t;
      actuation = after<Scalar>(fire, p.dead_time);
      out.sample = static_cast<long>(k);
      out.fire_s = seconds_of(fire) - t0;
      out.rest_rad = double(cmd.predicted_stop_angle);
      out.speed_rad_s = double(est.speed);
      if (actuation <= t) actuated = true;
    }
    volts = nan;
    if (!actuated) {
      drive.speed = est.speed;
      volts = pi.drive_update(drive);
    }
  }
  out.status = stop.fault_reason();
  return out;
}

void print(const std::string& dir, const char* scalar, double t0, const Landing& l) {
  std::printf(
      "{\"run\": \"%s\", \"scalar\": \"%s\", \"t0\": %.17g, \"sample\": %ld, \"fire_s\": %.17g, "
      "\"rest_rad\": %.17g, \"speed_rad_s\": %.17g, \"status\": \"%s\"}\n",
      dir.c_str(), scalar, t0, l.sample, l.fire_s, l.rest_rad, l.speed_rad_s,
      status_name(l.status));
}

}  // namespace

int main(int argc, char** argv) {
  if (argc < 3) fail("usage: uptime_chain T0[,T0...] RUN_DIR...");
  std::vector<double> uptimes;
  {
    std::istringstream list(argv[1]);
    std::string item;
    while (std::getline(list, item, ',')) uptimes.push_back(std::strtod(item.c_str(), nullptr));
  }
  for (int i = 2; i < argc; ++i) {
    const std::string dir = argv[i];
    const std::map<std::string, double> values = read_params(dir);
    const ChainParams<double> pd = chain_params<double>(dir, values);
    const ChainParams<float> pf = chain_params<float>(dir, values);
    const Log log = read_log(dir);
    const double ts = values.at("stop.sample_period");  // in double: the drive's counter period
    for (double t0 : uptimes) {
      print(dir, "double", t0, replay(pd, log, ts, t0));
      print(dir, "float", t0, replay(pf, log, ts, t0));
    }
  }
  return 0;
}
