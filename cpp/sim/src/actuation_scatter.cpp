// Per-stop actuation scatter and the lining's heat; see actuation_scatter.hpp.
#include "predstop/sim/actuation_scatter.hpp"

#include <algorithm>
#include <cmath>

#include "check.hpp"

namespace predstop::sim {

namespace {
// Each source's stream is keyed apart from the others' and from the sensors' (same run seed).
constexpr std::uint64_t kDeadTimeKey = 0xD1B54A32D192ED03ULL;
constexpr std::uint64_t kLagKey = 0xABA0C6E4A1F7D2B9ULL;
constexpr std::uint64_t kTorqueKey = 0x8CB92BA72F3D8DD7ULL;
// A standard normal truncated at ±b has σ = c(b) < 1; b = 3·c(b) makes z/c a unit-variance
// draw bounded at exactly ±3: b = 2.954538559349336, c = 0.9848461864497788.
constexpr double kBound = 2.954538559349336;
constexpr double kTruncatedStd = 0.9848461864497788;
// The drawn brake lag never falls below this share of its mean (the plant needs τ_b > 0) [1].
constexpr double kMinLagShare = 0.01;
}  // namespace

bool scatters(const ActuationScatterParams& p) noexcept {
  return p.dead_time_std_s != 0.0 || p.brake_lag_std_s != 0.0 || p.brake_torque_std != 0.0 ||
         p.brake_asymmetry != 0.0 ||
         (p.thermal_capacity_j_per_k != 0.0 && p.torque_per_kelvin != 0.0);
}

void validate(const ActuationScatterParams& p, double dead_time_s, double brake_lag_s,
              const std::string& prefix) {
  check::non_negative(p.dead_time_std_s, prefix, "dead_time_std_s", "s");
  if (!(p.dead_time_std_s <= dead_time_s))
    check::fail(prefix, "dead_time_std_s", "must be <= the mean dead time drive.dead_time_s [s]");
  check::non_negative(p.brake_lag_std_s, prefix, "brake_lag_std_s", "s");
  if (!(p.brake_lag_std_s <= brake_lag_s))
    check::fail(prefix, "brake_lag_std_s", "must be <= the mean brake lag plant.brake_lag_s [s]");
  check::non_negative(p.brake_torque_std, prefix, "brake_torque_std", "1");
  if (p.brake_torque_std > 1.0)
    check::fail(prefix, "brake_torque_std", "must be <= 1 (σ at most the mean torque) [1]");
  check::finite(p.brake_asymmetry, prefix, "brake_asymmetry", "1");
  if (std::abs(p.brake_asymmetry) > 1.0)
    check::fail(prefix, "brake_asymmetry", "must be in [-1, 1] [1]");
  check::non_negative(p.thermal_capacity_j_per_k, prefix, "thermal_capacity_j_per_k", "J/K");
  check::positive(p.thermal_time_s, prefix, "thermal_time_s", "s");
  check::non_negative(p.torque_per_kelvin, prefix, "torque_per_kelvin", "1/K");
  if (p.torque_per_kelvin > 1.0)
    check::fail(prefix, "torque_per_kelvin", "must be <= 1 [1/K]");
}

void apply(const ActuationDraw& draw, PlantIntegrator& plant) {
  if (draw.brake_lag_s != plant.params().brake_lag_s) {
    PlantParams p = plant.params();
    p.brake_lag_s = draw.brake_lag_s;
    plant.set_params(p);
  }
  plant.set_brake_command(draw.brake_torque_nm);
}

void ActuationScatter::configure(const ActuationScatterParams& params, double dead_time_s,
                                 double brake_lag_s) {
  validate(params, dead_time_s, brake_lag_s);
  params_ = params;
  dead_time_s_ = dead_time_s;
  brake_lag_s_ = brake_lag_s;
}

void ActuationScatter::reset(std::uint64_t seed) noexcept {
  dead_time_source_.seed(seed ^ kDeadTimeKey);
  lag_source_.seed(seed ^ kLagKey);
  torque_source_.seed(seed ^ kTorqueKey);
  stops_ = 0;
  last_time_s_ = last_work_j_ = temperature_k_ = 0.0;
}

double ActuationScatter::bounded_normal(NormalSource& source) noexcept {
  double z = source.normal();
  while (std::abs(z) > kBound) z = source.normal();  // rejected: 0.3 % of the draws
  return z / kTruncatedStd;
}

ActuationDraw ActuationScatter::draw(double t, double direction, double brake_torque_nm,
                                     double brake_work_j) noexcept {
  const ActuationScatterParams& p = params_;
  // The lining: the last stop's heat E/C, then the cooling since its command.
  if (stops_ > 0 && p.thermal_capacity_j_per_k > 0.0) {
    const double heat_k = (brake_work_j - last_work_j_) / p.thermal_capacity_j_per_k;
    temperature_k_ = (temperature_k_ + heat_k) * std::exp(-(t - last_time_s_) / p.thermal_time_s);
  }
  last_time_s_ = t;
  last_work_j_ = brake_work_j;
  ++stops_;

  ActuationDraw d;
  d.lining_temperature_rise_k = temperature_k_;
  d.dead_time_s = dead_time_s_;
  d.brake_lag_s = brake_lag_s_;
  d.brake_torque_nm = brake_torque_nm;
  if (p.dead_time_std_s > 0.0)
    d.dead_time_s = std::max(0.0, dead_time_s_ + p.dead_time_std_s * bounded_normal(dead_time_source_));
  if (p.brake_lag_std_s > 0.0)
    d.brake_lag_s = std::max(kMinLagShare * brake_lag_s_,
                             brake_lag_s_ + p.brake_lag_std_s * bounded_normal(lag_source_));
  if (p.brake_torque_std > 0.0)
    d.brake_torque_nm *= std::max(0.0, 1.0 + p.brake_torque_std * bounded_normal(torque_source_));
  if (p.brake_asymmetry != 0.0)
    d.brake_torque_nm *= 1.0 + (direction < 0.0 ? -0.5 : 0.5) * p.brake_asymmetry;
  if (p.torque_per_kelvin > 0.0 && temperature_k_ > 0.0)
    d.brake_torque_nm *= std::max(0.0, 1.0 - p.torque_per_kelvin * temperature_k_);
  return d;
}

}  // namespace predstop::sim
