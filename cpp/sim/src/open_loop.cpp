// Open-loop plant simulation under fixed inputs; see open_loop.hpp.
#include "predstop/sim/open_loop.hpp"

#include <cmath>

#include "check.hpp"

namespace predstop::sim {

void validate(const OpenLoopInputs& u, const std::string& prefix) {
  check::finite(u.voltage_v, prefix, "voltage_v", "V");
  check::non_negative(u.brake_command_nm, prefix, "brake_command_nm", "N*m");
  const PlantState& s = u.initial;
  const std::string init = prefix + ".initial";
  check::finite(s.angle_rad, init, "angle_rad", "rad");
  check::finite(s.speed_rad_s, init, "speed_rad_s", "rad/s");
  check::finite(s.current_a, init, "current_a", "A");
  check::finite(s.bristle_rad, init, "bristle_rad", "rad");
  check::non_negative(s.brake_level_nm, init, "brake_level_nm", "N*m");
  if (!(std::abs(s.brake_bristle) <= 1.0))
    check::fail(init, "brake_bristle", "must be in [-1, 1] [1]");
  check::finite(s.friction_work_j, init, "friction_work_j", "J");
  check::finite(s.brake_work_j, init, "brake_work_j", "J");
}

Trajectory simulate_open_loop(const PlantParams& plant, const OpenLoopInputs& inputs,
                              const std::vector<double>& times_s,
                              const IntegratorOptions& options) {
  validate(inputs);
  double previous = 0.0;
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    const double t = times_s[k];
    if (!(std::isfinite(t) && t >= previous)) {
      throw ConfigError("times_s[" + std::to_string(k) + "]",
                        "must be finite, >= 0 and non-decreasing [s]");
    }
    previous = t;
  }
  PlantIntegrator integrator(plant, options);
  PlantInputs fixed;
  fixed.drive_enabled = inputs.drive_enabled;
  fixed.voltage_v = inputs.voltage_v;
  fixed.brake_command_nm = inputs.brake_command_nm;
  integrator.reset(inputs.initial, 0.0, fixed);

  Trajectory out;
  out.t_s = times_s;
  out.states.resize(times_s.size() * kStateSize);
  for (std::size_t k = 0; k < times_s.size(); ++k) {
    integrator.advance_to(times_s[k], Landing::Interpolated);  // inputs never change
    for (std::size_t i = 0; i < kStateSize; ++i) out.states[k * kStateSize + i] = integrator.y()[i];
  }
  out.cvode = integrator.stats();
  return out;
}

}  // namespace predstop::sim
