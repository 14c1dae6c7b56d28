// Per-stop actuation scatter (actuation_scatter.hpp): each source is drawn per stop with its
// configured σ, bounded at ±3σ, on its own stream; the direction asymmetry; the lining's heat and
// cooling; bad values refused naming the field; and in the engine: each move's stop gets its own
// draw, the plant brakes with it, and no scatter leaves the run as it was.
#include <gtest/gtest.h>

#include <cmath>
#include <string>
#include <vector>

#include "predstop/sim/actuation_scatter.hpp"
#include "predstop/sim/errors.hpp"
#include "predstop/sim/experiment.hpp"

namespace {

namespace ps = predstop::sim;

constexpr double kDeadTime = 0.02;  // paper's τ_d [s]
constexpr double kLag = 5e-3;       // paper's τ_b [s]
constexpr double kTorque = 0.02;    // paper's T_b [N·m]
constexpr int kStops = 200000;
// Excess kurtosis of a normal truncated at ±2.9545 σ_parent (the draw's shape): −0.18606.
constexpr double kExcessKurtosis = -0.18606437648783114;
// Tolerances are this many standard errors of the estimate (two-sided p ≈ 6e-5 per check).
constexpr double kSigmas = 4.0;

struct Moments {
  double mean{0.0};
  double std{0.0};
  double max_abs_z{0.0};  // largest |x − mean_true| / σ_true
};

Moments moments(const std::vector<double>& x, double mean_true, double std_true) {
  Moments m;
  for (double v : x) m.mean += v;
  m.mean /= static_cast<double>(x.size());
  double ss = 0.0;
  for (double v : x) {
    ss += (v - m.mean) * (v - m.mean);
    m.max_abs_z = std::max(m.max_abs_z, std::abs(v - mean_true) / std_true);
  }
  m.std = std::sqrt(ss / static_cast<double>(x.size() - 1));
  return m;
}

// Standard errors of the sample mean and of the sample σ of n draws with σ and excess kurtosis
// κ: σ/√n and σ·√((κ + 2)/(4n)).
double mean_se(double sigma, int n) { return sigma / std::sqrt(static_cast<double>(n)); }
double std_se(double sigma, int n) {
  return sigma * std::sqrt((kExcessKurtosis + 2.0) / (4.0 * static_cast<double>(n)));
}

void expect_drawn_with(const std::vector<double>& x, double mean, double sigma, const char* what) {
  const Moments m = moments(x, mean, sigma);
  const int n = static_cast<int>(x.size());
  EXPECT_NEAR(m.mean, mean, kSigmas * mean_se(sigma, n)) << what;
  EXPECT_NEAR(m.std, sigma, kSigmas * std_se(sigma, n)) << what;
  // Bounded at ±3σ, and not narrower: 200000 draws reach beyond 2.9σ (P(|z| > 2.9) ≈ 0.3 %).
  EXPECT_LE(m.max_abs_z, 3.0 + 1e-12) << what;
  EXPECT_GT(m.max_abs_z, 2.9) << what;
}

ps::ActuationScatterParams field_like() {
  ps::ActuationScatterParams p;
  p.dead_time_std_s = 0.5e-3;
  p.brake_lag_std_s = 0.5e-3;
  p.brake_torque_std = 0.03;
  return p;
}

TEST(ActuationScatter, EachSourceIsDrawnPerStopWithItsSigma) {
  ps::ActuationScatter s;
  const ps::ActuationScatterParams p = field_like();
  s.configure(p, kDeadTime, kLag);
  s.reset(7);
  std::vector<double> dead, lag, torque;
  for (int k = 0; k < kStops; ++k) {
    const ps::ActuationDraw d = s.draw(0.5 * k, 1.0, kTorque, 0.0);
    dead.push_back(d.dead_time_s);
    lag.push_back(d.brake_lag_s);
    torque.push_back(d.brake_torque_nm);
  }
  EXPECT_EQ(s.stops(), kStops);
  expect_drawn_with(dead, kDeadTime, p.dead_time_std_s, "dead time");
  expect_drawn_with(lag, kLag, p.brake_lag_std_s, "brake lag");
  expect_drawn_with(torque, kTorque, p.brake_torque_std * kTorque, "brake torque");
}

TEST(ActuationScatter, SourcesAreUncorrelatedFromStopToStopAndWithEachOther) {
  ps::ActuationScatter s;
  s.configure(field_like(), kDeadTime, kLag);
  s.reset(11);
  std::vector<double> dead, torque;
  for (int k = 0; k < kStops; ++k) {
    const ps::ActuationDraw d = s.draw(0.5 * k, 1.0, kTorque, 0.0);
    dead.push_back(d.dead_time_s - kDeadTime);
    torque.push_back(d.brake_torque_nm - kTorque);
  }
  auto correlation = [](const std::vector<double>& a, const std::vector<double>& b,
                        std::size_t lag) {
    double ab = 0.0, aa = 0.0, bb = 0.0;
    for (std::size_t k = 0; k + lag < a.size(); ++k) {
      ab += a[k] * b[k + lag];
      aa += a[k] * a[k];
      bb += b[k + lag] * b[k + lag];
    }
    return ab / std::sqrt(aa * bb);
  };
  // Under independence a sample correlation has standard error 1/√n.
  const double tolerance = kSigmas / std::sqrt(static_cast<double>(kStops));
  EXPECT_NEAR(correlation(dead, dead, 1), 0.0, tolerance);
  EXPECT_NEAR(correlation(torque, torque, 1), 0.0, tolerance);
  EXPECT_NEAR(correlation(dead, torque, 0), 0.0, tolerance);
}

TEST(ActuationScatter, EachSourceHasItsOwnStreamKeyedByTheSeed) {
  ps::ActuationScatterParams only_dead;
  only_dead.dead_time_std_s = 0.5e-3;
  const ps::ActuationScatterParams all = field_like();
  ps::ActuationScatter a, b, c;
  a.configure(only_dead, kDeadTime, kLag);
  b.configure(all, kDeadTime, kLag);
  c.configure(all, kDeadTime, kLag);
  a.reset(3);
  b.reset(3);
  c.reset(4);
  bool differs_by_seed = false;
  for (int k = 0; k < 100; ++k) {
    const ps::ActuationDraw da = a.draw(k, 1.0, kTorque, 0.0);
    const ps::ActuationDraw db = b.draw(k, 1.0, kTorque, 0.0);
    const ps::ActuationDraw dc = c.draw(k, 1.0, kTorque, 0.0);
    // The other sources' σ do not move the dead time's draws; without its σ a source is nominal.
    EXPECT_EQ(da.dead_time_s, db.dead_time_s);
    EXPECT_EQ(da.brake_lag_s, kLag);
    EXPECT_EQ(da.brake_torque_nm, kTorque);
    differs_by_seed = differs_by_seed || dc.dead_time_s != db.dead_time_s;
  }
  EXPECT_TRUE(differs_by_seed);
  // reset() replays a seed's draws.
  b.reset(3);
  a.reset(3);
  EXPECT_EQ(a.draw(0.0, 1.0, kTorque, 0.0).dead_time_s, b.draw(0.0, 1.0, kTorque, 0.0).dead_time_s);
}

TEST(ActuationScatter, WithoutScatterADrawIsTheNominalActuation) {
  ps::ActuationScatterParams none;
  none.thermal_capacity_j_per_k = 2.0;  // heat without a torque loss: no effect either
  EXPECT_FALSE(ps::scatters(none));
  EXPECT_TRUE(ps::scatters(field_like()));
  ps::ActuationScatter s;
  s.configure(none, kDeadTime, kLag);
  s.reset(1);
  for (int k = 0; k < 10; ++k) {
    const ps::ActuationDraw d = s.draw(k, k % 2 ? -1.0 : 1.0, kTorque, 0.1 * k);
    EXPECT_EQ(d.dead_time_s, kDeadTime);
    EXPECT_EQ(d.brake_lag_s, kLag);
    EXPECT_EQ(d.brake_torque_nm, kTorque);
  }
}

TEST(ActuationScatter, AsymmetrySplitsTheTorqueByDirection) {
  ps::ActuationScatterParams p;
  p.brake_asymmetry = 0.05;
  ps::ActuationScatter s;
  s.configure(p, kDeadTime, kLag);
  s.reset(1);
  EXPECT_DOUBLE_EQ(s.draw(0.0, 1.0, kTorque, 0.0).brake_torque_nm, kTorque * 1.025);
  EXPECT_DOUBLE_EQ(s.draw(1.0, -1.0, kTorque, 0.0).brake_torque_nm, kTorque * 0.975);

  // With the per-stop scatter on top: the two directions' mean torques differ by a·T_b, within
  // the standard error of a difference of two means.
  p.brake_torque_std = 0.03;
  s.configure(p, kDeadTime, kLag);
  s.reset(5);
  double up = 0.0, down = 0.0;
  for (int k = 0; k < kStops; ++k) {
    const double d = k % 2 ? -1.0 : 1.0;
    (d > 0.0 ? up : down) += s.draw(k, d, kTorque, 0.0).brake_torque_nm;
  }
  const int half = kStops / 2;
  up /= half;
  down /= half;
  const double se = std::sqrt(2.0) * mean_se(p.brake_torque_std * kTorque * 1.025, half);
  EXPECT_NEAR(up - down, 0.05 * kTorque, kSigmas * se);
}

TEST(ActuationScatter, TheLiningHeatsWithEachStopsEnergyAndCools) {
  ps::ActuationScatterParams p;
  p.thermal_capacity_j_per_k = 2.0;  // [J/K]
  p.thermal_time_s = 60.0;           // [s]
  p.torque_per_kelvin = 0.002;       // 0.2 %/K
  ps::ActuationScatter s;
  s.configure(p, kDeadTime, kLag);
  s.reset(1);
  // 4 J per stop, a stop every 2 s: ΔT_{k+1} = (ΔT_k + 2 K)·q, q = e^{−2/60}.
  const double q = std::exp(-2.0 / 60.0);
  double expected = 0.0;
  double work = 0.0;
  for (int k = 0; k < 200; ++k) {
    const ps::ActuationDraw d = s.draw(2.0 * k, 1.0, kTorque, work);
    EXPECT_NEAR(d.lining_temperature_rise_k, expected, 1e-9 * (1.0 + expected)) << k;
    EXPECT_NEAR(d.brake_torque_nm, kTorque * (1.0 - 0.002 * expected), 1e-15) << k;
    expected = (expected + 2.0) * q;
    work += 4.0;
  }
  // Close to the steady state 2 K·q/(1 − q) = 59 K: the torque has faded by 12 %.
  const double steady = 2.0 * q / (1.0 - q);
  EXPECT_NEAR(expected, steady, 0.01 * steady);
  // Ten time constants of rest after the last stop: (ΔT + 2 K)·e^{−10}, back to ambient within
  // 5e-5 of the rise, the torque within 1e-5 of full.
  const ps::ActuationDraw cool = s.draw(2.0 * 199 + 600.0, 1.0, kTorque, work);
  EXPECT_NEAR(cool.lining_temperature_rise_k, expected / q * std::exp(-10.0), 1e-12);
  EXPECT_LT(cool.lining_temperature_rise_k, 5e-5 * steady);
  EXPECT_NEAR(cool.brake_torque_nm, kTorque, 1e-5 * kTorque);
  // A new run starts cold.
  s.reset(1);
  EXPECT_EQ(s.draw(0.0, 1.0, kTorque, 0.0).lining_temperature_rise_k, 0.0);
}

std::string refusal(const ps::ActuationScatterParams& p) {
  try {
    ps::validate(p, kDeadTime, kLag);
  } catch (const ps::ConfigError& e) {
    return e.what();
  }
  return "";
}

TEST(ActuationScatter, BadValuesAreRefusedNamingTheField) {
  auto with = [](auto set) {
    ps::ActuationScatterParams p;
    set(p);
    return refusal(p);
  };
  EXPECT_EQ(refusal(field_like()), "");
  EXPECT_NE(with([](auto& p) { p.dead_time_std_s = -1e-3; })
                .find("actuation_scatter.dead_time_std_s: must be finite and >= 0"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.dead_time_std_s = 0.021; })
                .find("actuation_scatter.dead_time_std_s: must be <= the mean dead time"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.brake_lag_std_s = 6e-3; })
                .find("actuation_scatter.brake_lag_std_s: must be <= the mean brake lag"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.brake_lag_std_s = NAN; }).find("actuation_scatter.brake_lag_std_s"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.brake_torque_std = 1.5; }).find("actuation_scatter.brake_torque_std"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.brake_torque_std = -0.1; }).find("actuation_scatter.brake_torque_std"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.brake_asymmetry = 1.2; }).find("actuation_scatter.brake_asymmetry"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.thermal_capacity_j_per_k = -1.0; })
                .find("actuation_scatter.thermal_capacity_j_per_k"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.thermal_time_s = 0.0; }).find("actuation_scatter.thermal_time_s"),
            std::string::npos);
  EXPECT_NE(with([](auto& p) { p.torque_per_kelvin = -0.01; }).find("actuation_scatter.torque_per_kelvin"),
            std::string::npos);
  // The engine refuses them too, against its own dead time and lag.
  ps::ExperimentConfig c;
  c.actuation_scatter.dead_time_std_s = 2.0 * c.drive.dead_time_s;
  EXPECT_THROW(ps::Experiment{c}, ps::ConfigError);
}

// --- in the engine ---------------------------------------------------------------------------

ps::ExperimentConfig alternating(int moves) {
  ps::ExperimentConfig c;
  c.simulation.duration_s = 4.0;
  std::vector<double> targets;
  for (int m = 0; m < moves; ++m) targets.push_back(m % 2 ? 0.0 : c.target_rad);
  c.sequence.targets_rad = targets;
  return c;
}

TEST(ActuationScatterInTheEngine, EachStopGetsItsOwnDrawAndThePlantBrakesWithIt) {
  ps::ExperimentConfig c = alternating(6);
  c.actuation_scatter = field_like();
  c.actuation_scatter.brake_asymmetry = 0.05;
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 6U);
  // The same draws, replayed outside the engine (no heat: the draws do not depend on the work).
  ps::ActuationScatter replay;
  replay.configure(c.actuation_scatter, c.drive.dead_time_s, c.plant.brake_lag_s);
  replay.reset(c.simulation.seed);
  for (const ps::MoveResult& m : r.moves) {
    const double direction = m.move % 2 ? 1.0 : -1.0;
    const ps::ActuationDraw d = replay.draw(0.0, direction, c.plant.brake_torque_nm, 0.0);
    EXPECT_EQ(m.actuation.dead_time_s, d.dead_time_s) << m.move;
    EXPECT_EQ(m.actuation.brake_lag_s, d.brake_lag_s) << m.move;
    EXPECT_EQ(m.actuation.brake_torque_nm, d.brake_torque_nm) << m.move;
    EXPECT_NE(d.dead_time_s, c.drive.dead_time_s);
    EXPECT_TRUE(m.at_rest) << m.move;
    // The plant's brake reaches the drawn torque while the shaft slides (T_b → T_b,k with τ_b,k,
    // u_b = ±1): the largest |T_brake| of the move within 0.5 %.
    double peak = 0.0;
    for (std::size_t i = m.first_sample; i < m.first_sample + m.samples; ++i)
      peak = std::max(peak, std::abs(r.brake_torque_nm[i]));
    EXPECT_NEAR(peak, d.brake_torque_nm, 5e-3 * d.brake_torque_nm) << m.move;
  }
  // The last move's actuation instant is its fire time plus its own dead time.
  EXPECT_NEAR(r.actuation_time_s - r.brake_fire_time_s, r.moves.back().actuation.dead_time_s,
              1e-12);
}

TEST(ActuationScatterInTheEngine, TheLiningFadesTheTorqueOverASequence) {
  ps::ExperimentConfig c = alternating(4);
  c.actuation_scatter.thermal_capacity_j_per_k = 1e-4;  // tiny: ~1.4 mJ per stop heats it ≈ 10 K
  c.actuation_scatter.thermal_time_s = 30.0;
  c.actuation_scatter.torque_per_kelvin = 0.01;
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 4U);
  EXPECT_EQ(r.moves[0].actuation.lining_temperature_rise_k, 0.0);
  for (std::size_t m = 1; m < r.moves.size(); ++m) {
    const ps::ActuationDraw& d = r.moves[m].actuation;
    EXPECT_GT(d.lining_temperature_rise_k, r.moves[m - 1].actuation.lining_temperature_rise_k);
    EXPECT_DOUBLE_EQ(d.brake_torque_nm,
                     c.plant.brake_torque_nm * (1.0 - 0.01 * d.lining_temperature_rise_k));
  }
  // Each stop dissipates at least its ½Jω² less the friction's share: the first stop heats the
  // lining by several kelvin (ΔT_1 = E_1/C · e^{−Δt/τ}).
  EXPECT_GT(r.moves[1].actuation.lining_temperature_rise_k, 3.0);
}

TEST(ActuationScatterInTheEngine, TheDrawsLeaveTheSensorsStreamsAlone) {
  // With and without scatter the runs are the same up to the earlier of the two actuations:
  // the draw at the latch (≈ 20 ms before) takes nothing from the angle or current noise.
  ps::ExperimentConfig a;
  ps::ExperimentConfig b = a;
  b.actuation_scatter = field_like();
  ps::Experiment ea(a), eb(b);
  const ps::Result ra = ea.run(), rb = eb.run();
  ASSERT_EQ(ra.brake_fire_time_s, rb.brake_fire_time_s);
  ASSERT_NE(ra.actuation_time_s, rb.actuation_time_s);
  const double first = std::min(ra.actuation_time_s, rb.actuation_time_s);
  std::size_t after_latch = 0;
  for (std::size_t i = 0; i < ra.t_s.size() && ra.t_s[i] < first; ++i) {
    ASSERT_EQ(ra.theta_meas_rad[i], rb.theta_meas_rad[i]) << i;
    ASSERT_EQ(ra.current_meas_a[i], rb.current_meas_a[i]) << i;
    if (ra.t_s[i] >= ra.brake_fire_time_s) ++after_latch;
  }
  EXPECT_GE(after_latch, 10U);  // samples drawn after the scatter's draw were compared
  EXPECT_NE(ra.final_error_rad, rb.final_error_rad);
}

TEST(ActuationScatterInTheEngine, NoScatterLeavesTheRunAsItWas) {
  // Explicit zeros (and a lining that heats but loses no torque) against the default config:
  // the same trajectory to the bit, the nominal actuation recorded.
  ps::ExperimentConfig a = alternating(3);
  ps::ExperimentConfig b = a;
  b.actuation_scatter.thermal_capacity_j_per_k = 1e-4;
  ps::Experiment ea(a), eb(b);
  const ps::Result ra = ea.run(), rb = eb.run();
  ASSERT_EQ(ra.t_s.size(), rb.t_s.size());
  for (std::size_t i = 0; i < ra.t_s.size(); ++i) {
    ASSERT_EQ(ra.theta_rad[i], rb.theta_rad[i]) << i;
    ASSERT_EQ(ra.brake_torque_nm[i], rb.brake_torque_nm[i]) << i;
  }
  for (const ps::MoveResult& m : ra.moves) {
    EXPECT_EQ(m.actuation.dead_time_s, a.drive.dead_time_s);
    EXPECT_EQ(m.actuation.brake_lag_s, a.plant.brake_lag_s);
    EXPECT_EQ(m.actuation.brake_torque_nm, a.plant.brake_torque_nm);
  }
}

}  // namespace
