// Plant right-hand side and analytic Jacobian; the equations are listed in plant.hpp.
#include "predstop/sim/plant.hpp"

#include <cmath>

#include "check.hpp"

namespace predstop::sim {

void validate(const PlantParams& p, const std::string& prefix) {
  check::positive(p.inertia_kgm2, prefix, "inertia_kgm2", "kg*m^2");
  check::non_negative(p.viscous_nm_s_per_rad, prefix, "viscous_nm_s_per_rad", "N*m*s/rad");
  check::positive(p.resistance_ohm, prefix, "resistance_ohm", "Ohm");
  check::positive(p.inductance_h, prefix, "inductance_h", "H");
  check::positive(p.torque_constant_nm_per_a, prefix, "torque_constant_nm_per_a", "N*m/A");
  check::positive(p.back_emf_v_s_per_rad, prefix, "back_emf_v_s_per_rad", "V*s/rad");
  check::non_negative(p.coulomb_torque_nm, prefix, "coulomb_torque_nm", "N*m");
  check::non_negative(p.static_torque_nm, prefix, "static_torque_nm", "N*m");
  if (p.static_torque_nm < p.coulomb_torque_nm)
    check::fail(prefix, "static_torque_nm", "must be >= coulomb_torque_nm [N*m]");
  if (p.static_torque_nm > 0.0 && p.coulomb_torque_nm == 0.0)
    check::fail(prefix, "coulomb_torque_nm", "must be > 0 when static_torque_nm > 0 [N*m]");
  check::positive(p.stribeck_speed_rad_s, prefix, "stribeck_speed_rad_s", "rad/s");
  check::positive(p.bristle_stiffness_nm_per_rad, prefix, "bristle_stiffness_nm_per_rad",
                  "N*m/rad");
  check::non_negative(p.bristle_damping_nm_s_per_rad, prefix, "bristle_damping_nm_s_per_rad",
                      "N*m*s/rad");
  check::positive(p.brake_torque_nm, prefix, "brake_torque_nm", "N*m");
  check::positive(p.brake_lag_s, prefix, "brake_lag_s", "s");
  check::positive(p.brake_presliding_rad, prefix, "brake_presliding_rad", "rad");
  check::non_negative(p.brake_delivered_fraction, prefix, "brake_delivered_fraction", "1");
  if (p.brake_delivered_fraction > 10.0)
    check::fail(prefix, "brake_delivered_fraction", "must be <= 10 [1]");
  const std::string load = prefix + ".load";
  check::finite(p.load.torque_nm, load, "torque_nm", "N*m");
  switch (p.load.kind) {
    case LoadKind::Constant:
      break;
    case LoadKind::StepAtTime:
      check::finite(p.load.step_torque_nm, load, "step_torque_nm", "N*m");
      check::non_negative(p.load.step_time_s, load, "step_time_s", "s");
      break;
    case LoadKind::StepAtAngle:
      check::finite(p.load.step_torque_nm, load, "step_torque_nm", "N*m");
      check::finite(p.load.step_angle_rad, load, "step_angle_rad", "rad");
      break;
    case LoadKind::Spring:
      check::finite(p.load.spring_nm_per_rad, load, "spring_nm_per_rad", "N*m/rad");
      check::finite(p.load.spring_rest_angle_rad, load, "spring_rest_angle_rad", "rad");
      break;
    default:
      check::fail(load, "kind", "unknown load kind");
  }
}

StateVector to_vector(const PlantState& s) noexcept {
  StateVector y{};
  y[kAngle] = s.angle_rad;
  y[kSpeed] = s.speed_rad_s;
  y[kCurrent] = s.current_a;
  y[kBristle] = s.bristle_rad;
  y[kBrakeLevel] = s.brake_level_nm;
  y[kBrakeBristle] = s.brake_bristle;
  y[kFrictionWork] = s.friction_work_j;
  y[kBrakeWork] = s.brake_work_j;
  return y;
}

PlantState to_state(const StateVector& y) noexcept {
  PlantState s;
  s.angle_rad = y[kAngle];
  s.speed_rad_s = y[kSpeed];
  s.current_a = y[kCurrent];
  s.bristle_rad = y[kBristle];
  s.brake_level_nm = y[kBrakeLevel];
  s.brake_bristle = y[kBrakeBristle];
  s.friction_work_j = y[kFrictionWork];
  s.brake_work_j = y[kBrakeWork];
  return s;
}

namespace {

bool lugre_on(const PlantParams& p) noexcept { return p.static_torque_nm > 0.0; }

double sgn(double x) noexcept { return static_cast<double>((0.0 < x) - (x < 0.0)); }

// e^{−(ω/ω_s)²}, the Stribeck shape.
double stribeck_shape(const PlantParams& p, double w) noexcept {
  const double r = w / p.stribeck_speed_rad_s;
  return std::exp(-r * r);
}

}  // namespace

double stribeck_torque(const PlantParams& p, double speed) noexcept {
  return p.coulomb_torque_nm +
         (p.static_torque_nm - p.coulomb_torque_nm) * stribeck_shape(p, speed);
}

double load_torque(const PlantParams& p, const PlantInputs& u, double angle) noexcept {
  const LoadParams& l = p.load;
  switch (l.kind) {
    case LoadKind::StepAtTime:
    case LoadKind::StepAtAngle:
      return u.load_stepped ? l.step_torque_nm : l.torque_nm;
    case LoadKind::Spring:
      return l.torque_nm + l.spring_nm_per_rad * (angle - l.spring_rest_angle_rad);
    case LoadKind::Constant:
    default:
      return l.torque_nm;
  }
}

PlantTorques plant_torques(const PlantParams& p, const PlantInputs& u, const double* y) noexcept {
  const double w = y[kSpeed];
  const double aw = std::abs(w);
  PlantTorques t;
  t.motor = p.torque_constant_nm_per_a * y[kCurrent];
  t.load = load_torque(p, u, y[kAngle]);
  if (lugre_on(p)) {
    // LuGre: ż = ω − |ω| z / g(ω), g = S(ω)/σ0; T_f = σ0 z + σ1 ż + B ω.
    const double s = stribeck_torque(p, w);
    t.bristle_rate = w - aw * y[kBristle] * p.bristle_stiffness_nm_per_rad / s;
    t.friction = p.bristle_stiffness_nm_per_rad * y[kBristle] +
                 p.bristle_damping_nm_s_per_rad * t.bristle_rate + p.viscous_nm_s_per_rad * w;
  } else {
    t.bristle_rate = 0.0;
    t.friction = p.viscous_nm_s_per_rad * w;
  }
  // Brake contact: u̇_b = (ω − |ω| u_b)/z_b, T_brake = T_b u_b.
  t.brake_bristle_rate = (w - aw * y[kBrakeBristle]) / p.brake_presliding_rad;
  t.brake = y[kBrakeLevel] * y[kBrakeBristle];
  return t;
}

void plant_rhs(const PlantParams& p, const PlantInputs& u, const double* y, double* ydot) noexcept {
  const PlantTorques t = plant_torques(p, u, y);
  const double w = y[kSpeed];
  ydot[kAngle] = w;                                                            // eq. 2
  ydot[kSpeed] = (t.motor - t.load - t.friction - t.brake) / p.inertia_kgm2;  // eq. 1
  // Disabled drive: V = K_e ω cancels the back-EMF exactly.
  const double drive = u.drive_enabled ? u.voltage_v - p.back_emf_v_s_per_rad * w : 0.0;
  ydot[kCurrent] = (drive - p.resistance_ohm * y[kCurrent]) / p.inductance_h;
  ydot[kBristle] = t.bristle_rate;
  // A failing brake delivers only its share of the commanded level.
  ydot[kBrakeLevel] =
      (p.brake_delivered_fraction * u.brake_command_nm - y[kBrakeLevel]) / p.brake_lag_s;
  ydot[kBrakeBristle] = t.brake_bristle_rate;
  ydot[kFrictionWork] = t.friction * w;
  ydot[kBrakeWork] = t.brake * w;
}

void plant_jacobian(const PlantParams& p, const PlantInputs& u, const double* y,
                    double* jac) noexcept {
  constexpr std::size_t n = kStateSize;
  for (std::size_t k = 0; k < n * n; ++k) jac[k] = 0.0;
  auto at = [jac](std::size_t row, std::size_t col) -> double& { return jac[col * n + row]; };

  const PlantTorques t = plant_torques(p, u, y);
  const double w = y[kSpeed];
  const double aw = std::abs(w);
  const double sw = sgn(w);
  const double J = p.inertia_kgm2;

  // LuGre partials: ∂ż/∂ω, ∂ż/∂z and ∂T_f/∂ω, ∂T_f/∂z.
  double dzdot_dw = 0.0;
  double dzdot_dz = 0.0;
  double dtf_dw = p.viscous_nm_s_per_rad;
  double dtf_dz = 0.0;
  if (lugre_on(p)) {
    const double sigma0 = p.bristle_stiffness_nm_per_rad;
    const double sigma1 = p.bristle_damping_nm_s_per_rad;
    const double s = stribeck_torque(p, w);
    const double ws = p.stribeck_speed_rad_s;
    const double ds = (p.static_torque_nm - p.coulomb_torque_nm) * stribeck_shape(p, w) *
                      (-2.0 * w / (ws * ws));
    const double z = y[kBristle];
    dzdot_dw = 1.0 - sigma0 * z * (sw * s - aw * ds) / (s * s);
    dzdot_dz = -aw * sigma0 / s;
    dtf_dw += sigma1 * dzdot_dw;
    dtf_dz = sigma0 + sigma1 * dzdot_dz;
  }
  const double dload_dtheta =
      p.load.kind == LoadKind::Spring ? p.load.spring_nm_per_rad : 0.0;
  const double ub = y[kBrakeBristle];
  const double tb = y[kBrakeLevel];
  const double zb = p.brake_presliding_rad;

  at(kAngle, kSpeed) = 1.0;

  at(kSpeed, kAngle) = -dload_dtheta / J;
  at(kSpeed, kSpeed) = -dtf_dw / J;
  at(kSpeed, kCurrent) = p.torque_constant_nm_per_a / J;
  at(kSpeed, kBristle) = -dtf_dz / J;
  at(kSpeed, kBrakeLevel) = -ub / J;
  at(kSpeed, kBrakeBristle) = -tb / J;

  at(kCurrent, kSpeed) = u.drive_enabled ? -p.back_emf_v_s_per_rad / p.inductance_h : 0.0;
  at(kCurrent, kCurrent) = -p.resistance_ohm / p.inductance_h;

  at(kBristle, kSpeed) = dzdot_dw;
  at(kBristle, kBristle) = dzdot_dz;

  at(kBrakeLevel, kBrakeLevel) = -1.0 / p.brake_lag_s;

  at(kBrakeBristle, kSpeed) = (1.0 - sw * ub) / zb;
  at(kBrakeBristle, kBrakeBristle) = -aw / zb;

  at(kFrictionWork, kSpeed) = dtf_dw * w + t.friction;
  at(kFrictionWork, kBristle) = dtf_dz * w;

  at(kBrakeWork, kSpeed) = tb * ub;
  at(kBrakeWork, kBrakeLevel) = ub * w;
  at(kBrakeWork, kBrakeBristle) = tb * w;
}

}  // namespace predstop::sim
