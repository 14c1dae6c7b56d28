// Predictive mode blend in the engine: the brake fires at the predicted instant as in brake mode,
// then the motor trims the landing. On the mismatch plant (J +30 %, brake −25 %, dead time
// +35 %, load −0.002 N·m, nominal model) the first stop lands within 0.2° where brake mode misses
// by over 4°, and no later than the brake's own stop; on the nominal plant it stays as exact as
// brake mode. Bad settings name their field; a blended stop is not learned from.
#include <gtest/gtest.h>

#include <cmath>
#include <string>

#include "predstop/sim/errors.hpp"
#include "predstop/sim/experiment.hpp"

namespace {

namespace ps = predstop::sim;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

ps::ExperimentConfig nominal(bool blend, unsigned seed) {
  ps::ExperimentConfig c;
  c.simulation.duration_s = 2.0;
  c.simulation.seed = seed;
  c.blend.enabled = blend;
  return c;
}

// The configuration's error, "" when it is accepted.
std::string message(const ps::ExperimentConfig& c) {
  try {
    ps::Experiment e(c);
  } catch (const ps::ConfigError& err) {
    return err.what();
  }
  return "";
}

ps::ExperimentConfig mismatch(bool blend, unsigned seed) {
  ps::ExperimentConfig c = nominal(blend, seed);
  c.plant.inertia_kgm2 *= 1.3;
  c.plant.brake_torque_nm *= 0.75;
  c.drive.dead_time_s *= 1.35;
  c.plant.load.torque_nm = -0.002;
  c.brake_monitor.monitor = false;  // the weak brake is below the monitor's threshold
  return c;
}

TEST(SimBlend, TheFirstStopOnAnUnknownPlantLandsWhereBrakeModeMissesByDegrees) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    ps::Experiment brake(mismatch(false, seed));
    ps::Experiment blend(mismatch(true, seed));
    const ps::Result a = brake.run();
    const ps::Result b = blend.run();
    ASSERT_TRUE(a.settled && b.settled) << seed;
    EXPECT_GT(a.final_error_rad, 4.0 * kDeg) << seed;
    EXPECT_LT(std::abs(b.final_error_rad), 0.2 * kDeg) << seed;
    // The same command instant (the trim acts only after the actuation), an earlier rest.
    EXPECT_DOUBLE_EQ(a.brake_fire_time_s, b.brake_fire_time_s);
    EXPECT_LT(b.stop_time_s - b.brake_fire_time_s, a.stop_time_s - a.brake_fire_time_s) << seed;
    EXPECT_EQ(b.fault_status, predstop::Status::Ok);
    // The motor is driven after the actuation and off again at rest.
    std::size_t trimmed = 0;
    for (std::size_t k = 0; k < b.t_s.size(); ++k)
      if (b.t_s[k] > b.actuation_time_s && std::abs(b.voltage_v[k]) > 0.2) ++trimmed;
    EXPECT_GT(trimmed, 10u) << seed;
    EXPECT_LT(std::abs(b.current_a.back()), 1e-3);
  }
}

TEST(SimBlend, OnTheNominalPlantItIsAsExactAsBrakeMode) {
  for (const unsigned seed : {1u, 2u, 3u}) {
    ps::Experiment brake(nominal(false, seed));
    ps::Experiment blend(nominal(true, seed));
    const ps::Result a = brake.run();
    const ps::Result b = blend.run();
    ASSERT_TRUE(b.settled);
    EXPECT_LT(std::abs(b.final_error_rad), 0.12 * kDeg) << seed;
    EXPECT_LT(std::abs(b.final_error_rad), std::abs(a.final_error_rad) + 0.08 * kDeg) << seed;
  }
}

TEST(SimBlend, TheBrakeMonitorJudgesTheBrakeNotTheMotorsTrim) {
  // It judges the measured angle less the trim's own travel: a healthy brake passes on every
  // seed, a 30 % brake is found at the same sample as in brake mode, and the trim still lands.
  for (const unsigned seed : {1u, 2u, 3u, 4u, 5u}) {
    ps::ExperimentConfig c = nominal(true, seed);
    ASSERT_TRUE(c.brake_monitor.monitor);
    ps::Experiment healthy(c);
    const ps::Result h = healthy.run();
    EXPECT_TRUE(std::isnan(h.brake_fault_time_s)) << seed;
    EXPECT_EQ(h.fault_status, predstop::Status::Ok) << seed;
    c.plant.brake_delivered_fraction = 0.3;
    ps::ExperimentConfig brake_mode = c;
    brake_mode.blend.enabled = false;
    ps::Experiment weak(c);
    ps::Experiment weak_brake(brake_mode);
    const ps::Result w = weak.run();
    const ps::Result wb = weak_brake.run();
    EXPECT_EQ(w.fault_status, predstop::Status::BrakeFault) << seed;
    EXPECT_DOUBLE_EQ(w.brake_fault_time_s, wb.brake_fault_time_s) << seed;
    EXPECT_LT(std::abs(w.final_error_rad), std::abs(wb.final_error_rad)) << seed;
  }
}

TEST(SimBlend, BlendedStopsAreNotLearnedFrom) {
  ps::ExperimentConfig c = mismatch(true, 1);
  c.sequence.moves = 2;
  c.simulation.duration_s = 4.0;
  c.adaptation.kind = ps::AdaptationKind::Braking;
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 2u);
  EXPECT_EQ(r.moves[0].adaptation_status, predstop::Status::TooFewSamples);
  for (const ps::MoveResult& m : r.moves) EXPECT_LT(std::abs(m.final_error_rad), 0.2 * kDeg);
}

TEST(SimBlend, BadSettingsNameTheField) {
  ps::ExperimentConfig c = nominal(true, 1);
  c.blend.landing.torque_limit = 0.0;
  EXPECT_EQ(message(c).rfind("blend.torque_limit", 0), 0u) << message(c);
  c = nominal(true, 1);
  c.blend.landing.taper_speed = -1.0;
  EXPECT_EQ(message(c).rfind("blend.taper_speed", 0), 0u) << message(c);
  c = nominal(true, 1);
  c.blend.observer_bandwidth_rad_s = std::nan("");
  EXPECT_EQ(message(c).rfind("blend.observer_bandwidth_rad_s", 0), 0u) << message(c);
  // Off, or another controller: not checked.
  c.blend.enabled = false;
  EXPECT_EQ(message(c), "");
  c.blend.enabled = true;
  c.controller = ps::ControllerKind::Reactive;
  EXPECT_EQ(message(c), "");
}

// Mode auto (LandingParams::automatic): at the command the brake alone when its predicted 99 %
// band fits the tolerance (then the run is brake mode's, bit for bit), else the trim (blend's).
TEST(SimBlend, AutoChoosesTheBrakeWhereItsBandFitsAndTheTrimWhereNot) {
  ps::ExperimentConfig c = mismatch(true, 2);
  c.belief.dead_time_std_s = 1e-3;  // 1 ms believed: ±2.576·0.14° ≈ ±0.37° at paper's speed
  c.landing.automatic = true;
  c.landing.tolerance_rad = 5.0 * kDeg;
  ps::ExperimentConfig brake_mode = c;
  brake_mode.blend.enabled = false;
  brake_mode.landing.automatic = false;
  ps::ExperimentConfig blend_mode = c;
  blend_mode.landing.automatic = false;
  const ps::Result loose = ps::Experiment(c).run();
  const ps::Result brake = ps::Experiment(brake_mode).run();
  ASSERT_EQ(loose.moves.size(), 1u);
  EXPECT_EQ(loose.moves[0].landing, ps::LandingKind::Brake);
  EXPECT_TRUE(loose.moves[0].landing_fits);
  EXPECT_EQ(loose.final_error_rad, brake.final_error_rad);
  EXPECT_EQ(loose.theta_rad, brake.theta_rad);
  const double band = loose.moves[0].brake_landing_std_rad;
  EXPECT_EQ(loose.moves[0].predicted_error_std_rad, band);
  EXPECT_GT(ps::kToleranceBandZ * band, 0.3 * kDeg);

  c.landing.tolerance_rad = 0.1 * kDeg;  // below the brake's band: the trim
  const ps::Result tight = ps::Experiment(c).run();
  const ps::Result blend = ps::Experiment(blend_mode).run();
  EXPECT_EQ(tight.moves[0].landing, ps::LandingKind::Blend);
  EXPECT_TRUE(tight.moves[0].landing_fits);  // the estimate's floor is far below 0.1°
  EXPECT_TRUE(std::isnan(tight.moves[0].predicted_error_std_rad));
  EXPECT_EQ(tight.moves[0].brake_landing_std_rad, band);
  EXPECT_EQ(tight.theta_rad, blend.theta_rad);
  EXPECT_LT(std::abs(tight.final_error_rad), 0.2 * kDeg);

  c.landing.tolerance_rad = 1e-7;  // below the sensor's floor: trimmed, but no promise
  const ps::Result floor = ps::Experiment(c).run();
  EXPECT_EQ(floor.moves[0].landing, ps::LandingKind::Blend);
  EXPECT_FALSE(floor.moves[0].landing_fits);

  c.blend.enabled = false;  // a drive that cannot trim: the slowest creep, not promised
  const ps::Result untrimmed = ps::Experiment(c).run();
  EXPECT_EQ(untrimmed.moves[0].landing, ps::LandingKind::Creep);
  EXPECT_GT(untrimmed.moves[0].creep_speed_rad_s, 0.0);
  EXPECT_FALSE(untrimmed.moves[0].landing_fits);
  c.landing.tolerance_rad = 5.0 * kDeg;  // ... and the brake alone where its band fits
  const ps::Result fits = ps::Experiment(c).run();
  EXPECT_EQ(fits.moves[0].landing, ps::LandingKind::Brake);
  EXPECT_EQ(fits.moves[0].creep_speed_rad_s, 0.0);
  EXPECT_TRUE(fits.moves[0].landing_fits);
}

TEST(SimBlend, LandingSettingsAreChecked) {
  ps::ExperimentConfig c = nominal(false, 1);
  c.landing.automatic = true;  // auto without a tolerance
  EXPECT_EQ(message(c).rfind("landing.tolerance_rad", 0), 0u) << message(c);
  c.landing.tolerance_rad = -1.0;
  EXPECT_EQ(message(c).rfind("landing.tolerance_rad", 0), 0u) << message(c);
  c = nominal(true, 1);
  c.landing.can_trim = false;  // blend on a drive that cannot trim
  EXPECT_EQ(message(c).rfind("landing.can_trim", 0), 0u) << message(c);
  c.blend.enabled = false;
  EXPECT_EQ(message(c), "");
}

}  // namespace
