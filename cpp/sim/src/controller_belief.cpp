// The controller's belief: its validation and the belief field behind a component's field; see
// controller_belief.hpp.
#include "predstop/sim/controller_belief.hpp"

#include "check.hpp"

namespace predstop::sim {

void validate(const ControllerBelief& b) {
  const std::string p = "belief";
  check::positive(b.inertia_kgm2, p, "inertia_kgm2", "kg*m^2");
  check::positive(b.brake_torque_nm, p, "brake_torque_nm", "N*m");
  check::non_negative(b.dead_time_s, p, "dead_time_s", "s");
  check::non_negative(b.brake_lag_s, p, "brake_lag_s", "s");
  check::non_negative(b.coulomb_torque_nm, p, "coulomb_torque_nm", "N*m");
  check::non_negative(b.viscous_nm_s_per_rad, p, "viscous_nm_s_per_rad", "N*m*s/rad");
  check::non_negative(b.static_torque_nm, p, "static_torque_nm", "N*m");
  check::positive(b.stribeck_speed_rad_s, p, "stribeck_speed_rad_s", "rad/s");
  check::finite(b.load_torque_nm, p, "load_torque_nm", "N*m");
  check::non_negative(b.rest_compliance_rad_per_nm, p, "rest_compliance_rad_per_nm", "rad/(N*m)");
  check::positive(b.resistance_ohm, p, "resistance_ohm", "ohm");
  check::positive(b.inductance_h, p, "inductance_h", "H");
  check::positive(b.torque_constant_nm_per_a, p, "torque_constant_nm_per_a", "N*m/A");
  check::positive(b.back_emf_v_s_per_rad, p, "back_emf_v_s_per_rad", "V*s/rad");
  check::non_negative(b.dead_time_std_s, p, "dead_time_std_s", "s");
  if (b.dead_time_std_s > b.dead_time_s)
    check::fail(p, "dead_time_std_s", "must be <= the believed dead time [s]");
  check::non_negative(b.brake_torque_std, p, "brake_torque_std", "1");
  if (b.brake_torque_std > 1.0)
    check::fail(p, "brake_torque_std", "must be <= 1 (σ at most the mean torque) [1]");
  check::non_negative(b.brake_lag_std_s, p, "brake_lag_std_s", "s");
  if (b.brake_lag_std_s > b.brake_lag_s)
    check::fail(p, "brake_lag_std_s", "must be <= the believed brake lag [s]");
}

std::string belief_field(const std::string& component_field) {
  // The core's field names (status_field) of the model fields apply_belief() sets.
  static const struct {
    const char* component;
    const char* belief;
  } links[] = {
      {"inertia", "inertia_kgm2"},
      {"brake_torque", "brake_torque_nm"},
      {"dead_time", "dead_time_s"},
      {"brake_lag", "brake_lag_s"},
      {"coulomb_torque", "coulomb_torque_nm"},
      {"viscous_coefficient", "viscous_nm_s_per_rad"},
      {"static_torque", "static_torque_nm"},
      {"stribeck_speed", "stribeck_speed_rad_s"},
      {"load_torque", "load_torque_nm"},
      {"rest_compliance", "rest_compliance_rad_per_nm"},
      {"resistance", "resistance_ohm"},
      {"inductance", "inductance_h"},
      {"electrical_time_constant", "inductance_h"},  // L/R
      {"torque_constant", "torque_constant_nm_per_a"},
      {"back_emf", "back_emf_v_s_per_rad"},
  };
  for (const auto& l : links)
    if (component_field == l.component) return std::string("belief.") + l.belief;
  return {};
}

}  // namespace predstop::sim
