// Move sequences in the engine: the plant's state carries over from one move to the next, the
// drift per move reaches the plant, per-move results, and learning across stops (the braking
// learner between moves) on a plant that differs from the controller's model.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <string>
#include <vector>

#include "predstop/sim/experiment.hpp"
#include "quiet_sensors.hpp"

namespace {

namespace ps = predstop::sim;
constexpr double kDeg = 3.14159265358979323846 / 180.0;

ps::ExperimentConfig sequence(int moves) {
  ps::ExperimentConfig c;
  c.sequence.moves = moves;
  c.simulation.duration_s = 4.0;
  return c;
}

// The mismatch case: J +30 %, brake torque −25 %, dead time +35 %, load −0.002 N·m; the
// controller keeps the nominal model.
ps::ExperimentConfig mismatch(int moves, ps::AdaptationKind kind) {
  ps::ExperimentConfig c = sequence(moves);
  c.plant.inertia_kgm2 *= 1.3;
  c.plant.brake_torque_nm *= 0.75;
  c.drive.dead_time_s *= 1.35;
  c.plant.load.torque_nm = -0.002;
  c.adaptation.kind = kind;
  // The brake delivers 52 % of the deceleration the nominal belief expects, at the brake
  // monitor's threshold: these tests are about learning, not about the safety channel.
  c.brake_monitor.monitor = false;
  return c;
}

TEST(SimMoves, OneMoveIsTheSingleRunOfBefore) {
  ps::ExperimentConfig c = sequence(1);
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 1u);
  const ps::MoveResult& m = r.moves[0];
  EXPECT_EQ(m.move, 1);
  EXPECT_EQ(m.first_sample, 0u);
  EXPECT_EQ(m.samples, r.t_s.size());
  EXPECT_DOUBLE_EQ(m.final_error_rad, r.final_error_rad);
  EXPECT_DOUBLE_EQ(m.overshoot_rad, r.overshoot_rad);
  EXPECT_DOUBLE_EQ(m.command_time_s, r.brake_fire_time_s);
  EXPECT_DOUBLE_EQ(m.stop_time_s, r.stop_time_s);
  EXPECT_TRUE(m.at_rest);
  EXPECT_EQ(m.adaptation_status, predstop::Status::Ok);  // learning is on by default
  // Learning acts only between moves: one move alone is the same without it.
  c.adaptation.kind = ps::AdaptationKind::Off;
  const ps::Result off = ps::Experiment(c).run();
  EXPECT_EQ(off.theta_rad, r.theta_rad);
  EXPECT_EQ(off.moves[0].adaptation_status, predstop::Status::NotConfigured);
}

TEST(SimMoves, StateCarriesOverAndTimeContinues) {
  ps::ExperimentConfig c = sequence(4);
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 4u);
  for (std::size_t m = 0; m < r.moves.size(); ++m) {
    const ps::MoveResult& mv = r.moves[m];
    EXPECT_NEAR(mv.target_rad, static_cast<double>(m + 1) * c.target_rad, 1e-12);
    EXPECT_TRUE(mv.at_rest) << "move " << mv.move;
    EXPECT_LT(std::abs(mv.final_error_rad), 0.5 * kDeg) << "move " << mv.move;
    if (m == 0) continue;
    const ps::MoveResult& prev = r.moves[m - 1];
    // Not reset: the move starts where the previous one came to rest (not at its target).
    EXPECT_EQ(mv.first_sample, prev.first_sample + prev.samples);
    const double end = r.theta_rad[mv.first_sample - 1];
    EXPECT_NEAR(mv.start_angle_rad, end, 1e-9);
    EXPECT_NEAR(end, prev.target_rad + prev.final_error_rad, 1e-6);
    EXPECT_NEAR(r.t_s[mv.first_sample] - r.t_s[mv.first_sample - 1], c.simulation.sample_period_s,
                1e-12);
    EXPECT_NEAR(mv.start_time_s, r.t_s[mv.first_sample], 1e-12);
    // The drive starts from rest again: its reference ramps up from 0 in the new move.
    EXPECT_LT(std::abs(r.speed_reference_rad_s[mv.first_sample]), 0.1 * c.drive.cruise_speed_rad_s);
  }
  EXPECT_TRUE(std::is_sorted(r.t_s.begin(), r.t_s.end()));
  EXPECT_DOUBLE_EQ(r.final_error_rad, r.moves.back().final_error_rad);
}

TEST(SimMoves, TargetsListAndReverseMovesLand) {
  ps::ExperimentConfig c = sequence(1);
  c.sequence.targets_rad = {c.target_rad, 0.0, -c.target_rad};
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 3u);
  EXPECT_GT(r.moves[0].cruise_speed_rad_s, 0.0);
  EXPECT_LT(r.moves[1].cruise_speed_rad_s, 0.0);
  EXPECT_LT(r.moves[2].cruise_speed_rad_s, 0.0);
  for (const ps::MoveResult& m : r.moves) {
    EXPECT_TRUE(m.at_rest);
    EXPECT_LT(std::abs(m.final_error_rad), 0.5 * kDeg) << "move " << m.move;
  }
}

TEST(SimMoves, DriftReachesThePlant) {
  ps::ExperimentConfig c = sequence(5);
  c.adaptation.kind = ps::AdaptationKind::Off;  // the drift itself, unlearned
  c.sequence.brake_fade_per_move = 0.02;
  c.sequence.load_change_nm_per_move = -0.0005;  // T_L along +θ: a load pushing the move on
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 5u);
  for (const ps::MoveResult& m : r.moves) {
    const double k = static_cast<double>(m.move - 1);
    EXPECT_NEAR(m.plant_brake_torque_nm, c.plant.brake_torque_nm * std::pow(0.98, k), 1e-15);
    EXPECT_NEAR(m.plant_load_torque_nm, c.plant.load.torque_nm - 0.0005 * k, 1e-15);
  }
  // A weaker brake against a growing forward load: without learning the stops land ever later.
  EXPECT_GT(r.moves[4].final_error_rad, r.moves[0].final_error_rad + 0.3 * kDeg);
  // The next run starts from the configured plant again.
  const ps::Result again = e.run();
  EXPECT_DOUBLE_EQ(again.moves[0].final_error_rad, r.moves[0].final_error_rad);
}

TEST(SimMoves, PerMoveCruiseSpeeds) {
  ps::ExperimentConfig c = sequence(3);
  c.sequence.cruise_speeds_rad_s = {1.5, 4.0, 2.5};
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 3u);
  for (std::size_t m = 0; m < 3; ++m) {
    EXPECT_DOUBLE_EQ(r.moves[m].cruise_speed_rad_s, c.sequence.cruise_speeds_rad_s[m]);
    const auto first = r.moves[m].first_sample;
    const auto last = first + r.moves[m].samples;
    const double top = *std::max_element(r.omega_rad_s.begin() + static_cast<long>(first),
                                         r.omega_rad_s.begin() + static_cast<long>(last));
    EXPECT_NEAR(top, c.sequence.cruise_speeds_rad_s[m], 0.15 * c.sequence.cruise_speeds_rad_s[m]);
  }
}

TEST(SimMoves, BadSequencesNameTheField) {
  ps::ExperimentConfig c = sequence(0);
  EXPECT_THROW({ ps::Experiment e(c); }, ps::ConfigError);
  c = sequence(3);
  c.sequence.cruise_speeds_rad_s = {1.0};
  EXPECT_THROW({ ps::Experiment e(c); }, ps::ConfigError);
  c = sequence(3);
  c.sequence.brake_fade_per_move = 1.0;
  EXPECT_THROW({ ps::Experiment e(c); }, ps::ConfigError);
  c = sequence(2);
  c.controller = ps::ControllerKind::Callback;
  EXPECT_THROW({ ps::Experiment e(c); }, ps::ConfigError);
}

double worst_late_error(const ps::Result& r, std::size_t from) {
  double worst = 0.0;
  for (std::size_t m = from; m < r.moves.size(); ++m)
    worst = std::max(worst, std::abs(r.moves[m].final_error_rad));
  return worst;
}

TEST(SimMoves, AdaptationReducesTheErrorOnTheMismatchCase) {
  ps::Experiment off(mismatch(8, ps::AdaptationKind::Off));
  ps::Experiment on(mismatch(8, ps::AdaptationKind::Braking));
  const ps::Result a = off.run();
  const ps::Result b = on.run();
  ASSERT_EQ(a.moves.size(), 8u);
  ASSERT_EQ(b.moves.size(), 8u);
  // Both start from the same nominal belief.
  EXPECT_DOUBLE_EQ(a.moves[0].final_error_rad, b.moves[0].final_error_rad);
  EXPECT_GT(std::abs(a.moves[0].final_error_rad), 0.5 * kDeg);
  EXPECT_GT(worst_late_error(a, 4), 0.5 * kDeg);
  EXPECT_LT(worst_late_error(b, 4), 0.15 * kDeg);
  for (const ps::MoveResult& m : b.moves) EXPECT_EQ(m.adaptation_status, predstop::Status::Ok);
  // The learned deceleration approaches the true (T_b + T_c + T_L)/J.
  const ps::ExperimentConfig c = on.config();
  const double truth =
      (c.plant.brake_torque_nm + c.plant.coulomb_torque_nm + c.plant.load.torque_nm) / c.plant.inertia_kgm2;
  EXPECT_NEAR(b.moves.back().estimate.deceleration, truth, 0.08 * truth);
  EXPECT_GT(b.moves.back().estimate_std.deceleration, 0.0);
  EXPECT_LT(b.moves.back().estimate_std.deceleration, b.moves[0].estimate_std.deceleration);
  // The belief used in move m is the estimate after move m − 1 with (a share of) its trend
  // carried forward: between the estimate and the estimate plus the whole trend.
  const double carried = b.moves[3].belief.deceleration - b.moves[2].estimate.deceleration;
  const double trend = b.moves[2].estimate_trend;
  EXPECT_GE(carried * (trend < 0.0 ? -1.0 : 1.0), -1e-9);
  EXPECT_LE(std::abs(carried), std::abs(trend) + 1e-9);
  EXPECT_DOUBLE_EQ(b.moves[3].belief.dead_time, b.moves[2].estimate.dead_time);
}

// At 300 °/s a 90° move fires as its start ramp ends: the drive's acceleration through the dead
// time is the drive-aware stop's closed loop, not the observer's α̂ at the command. Given α̂, the
// learner fitted a model that the stop then used to land +0.5° on every late move.
TEST(SimMoves, TheLearnerTakesTheDrivesAccelerationThroughTheDeadTimeFromTheStop) {
  ps::ExperimentConfig c = mismatch(10, ps::AdaptationKind::Braking);
  c.drive.cruise_speed_rad_s = 300.0 * kDeg;
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 10u);
  double mean = 0.0;
  for (std::size_t m = 5; m < 10; ++m) mean += r.moves[m].final_error_rad / 5.0;
  EXPECT_LT(std::abs(mean), 0.2 * kDeg);
  EXPECT_LT(worst_late_error(r, 5), 0.35 * kDeg);
}

TEST(SimMoves, DriveIdentificationFindsTheInertiaAndTheLoadAndTheNextMovesUseThem) {
  ps::ExperimentConfig c = mismatch(4, ps::AdaptationKind::Braking);
  c.sequence.cruise_speeds_rad_s = {4.5, 2.0, 4.0, 5.0};  // transients: where J matters
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 4u);
  const double j = c.plant.inertia_kgm2;
  EXPECT_DOUBLE_EQ(r.moves[0].model_inertia_kgm2, c.belief.inertia_kgm2);  // the nominal belief
  for (std::size_t m = 1; m < 4; ++m) {
    // Each move uses the identification after the one before.
    EXPECT_DOUBLE_EQ(r.moves[m].model_inertia_kgm2, r.moves[m - 1].identified_inertia_kgm2);
    EXPECT_NEAR(r.moves[m].identified_inertia_kgm2, j, 0.03 * j);
  }
  // T_resist = T_c + B·ω + T_L along the motion: the −2 mN·m load cancels the 2 mN·m friction.
  const double resisting = c.plant.coulomb_torque_nm + c.plant.load.torque_nm +
                           c.plant.viscous_nm_s_per_rad * c.sequence.cruise_speeds_rad_s[3];
  EXPECT_NEAR(r.moves[3].identified_resisting_torque_nm, resisting, 5e-4);
  EXPECT_NEAR(r.moves[3].model_load_torque_nm, c.plant.load.torque_nm, 7e-4);
  // Without it the belief keeps the nominal mechanics and nothing is reported.
  c.adaptation.identify_drive = false;
  ps::Experiment plain(c);
  const ps::Result n = plain.run();
  EXPECT_DOUBLE_EQ(n.moves[3].model_inertia_kgm2, c.belief.inertia_kgm2);
  EXPECT_TRUE(std::isnan(n.moves[3].identified_inertia_kgm2));
  // The short fast moves land closer with the identified mechanics.
  EXPECT_LT(worst_late_error(r, 2), worst_late_error(n, 2));
}

TEST(SimMoves, TheFirstMoveAlreadyIdentifiesTheInertiaDespiteTheBreakaway) {
  // Nominal plant with its breakaway (T_s = 1.5 T_c): the friction acts from the first
  // millimetre, before a noisy ω̂ clears any speed threshold. Regressing on the drive's direction
  // keeps it out of J; sgn ω̂ left J at +20 % (seed 1) on the first move.
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ps::ExperimentConfig c = sequence(2);
    c.adaptation.kind = ps::AdaptationKind::Braking;
    c.brake_monitor.monitor = false;
    c.simulation.seed = seed;
    ps::Experiment e(c);
    const ps::Result r = e.run();
    ASSERT_EQ(r.moves.size(), 2u);
    const double j = c.plant.inertia_kgm2;
    EXPECT_NEAR(r.moves[0].identified_inertia_kgm2, j, 0.04 * j) << "seed " << seed;
    EXPECT_NEAR(r.moves[1].identified_inertia_kgm2, j, 0.02 * j) << "seed " << seed;
  }
}

// Before the shaft can slide, the brake (released at a move's start, from the second move on)
// and the static friction take whatever torque the motor applies; counted as samples of
// K_t i = J α + T_resist from the move's first sample, that stuck phase left the filters biased
// into a 300 °/s move's short ramp: noise-free, J +2.9 % (load +2 mN·m) and −1.6 % (−2 mN·m)
// after 5 moves, and the late stops 0.4° and 0.22° off (now 0.6 % and 0.1 %, within 0.05°).
TEST(SimMoves, TheStuckPhaseOfAMoveStartIsNoSampleOfTheInertia) {
  for (const double load : {0.002, -0.002}) {
    ps::ExperimentConfig c = sequence(6);
    c.adaptation.kind = ps::AdaptationKind::Braking;
    c.brake_monitor.monitor = false;
    c.drive.cruise_speed_rad_s = 300.0 * kDeg;
    c.plant.load.torque_nm = load;
    ps::testing::quiet_sensors(c);
    ps::Experiment e(c);
    const ps::Result r = e.run();
    ASSERT_EQ(r.moves.size(), 6u);
    const double j = c.plant.inertia_kgm2;
    for (std::size_t m = 4; m < 6; ++m) {
      EXPECT_NEAR(r.moves[m].identified_inertia_kgm2, j, 0.01 * j) << "load " << load << " move " << m;
      EXPECT_LT(std::abs(r.moves[m].final_error_rad), 0.1 * kDeg) << "load " << load << " move " << m;
    }
  }
}

TEST(SimMoves, TheBridgeCutOffInTheCurrentPinsTheDeadTime) {
  // Nominal plant but a 27 ms dead time: the current's collapse dates each actuation, so the
  // learner's τ_d is exact after one stop; from the angle alone τ_d and τ_b trade off (±2 ms).
  ps::ExperimentConfig c = sequence(3);
  c.adaptation.kind = ps::AdaptationKind::Braking;
  c.brake_monitor.monitor = false;
  c.drive.dead_time_s = 0.027;
  ps::Experiment with(c);
  const ps::Result r = with.run();
  ASSERT_EQ(r.moves.size(), 3u);
  for (const ps::MoveResult& m : r.moves) {
    EXPECT_NEAR(m.estimate.dead_time, 0.027, 0.4e-3);
    // The stop's own τ_d is exact, but one stop pins the mean of a brake that may scatter by
    // the learner's spread prior (0.5 ms) only to that spread; two stops to 1/√2 of it.
    EXPECT_LT(m.estimate_std.dead_time, m.move == 1 ? 0.55e-3 : 0.4e-3) << m.move;
  }
  c.adaptation.bridge_cutoff = false;
  ps::Experiment without(c);
  const ps::Result n = without.run();
  EXPECT_GT(n.moves[0].estimate_std.dead_time, 1e-3);
}

TEST(SimMoves, BadDriveIdentificationSettingsNameTheField) {
  ps::ExperimentConfig c = mismatch(2, ps::AdaptationKind::Braking);
  c.adaptation.identifier_memory_s = 0.0;
  EXPECT_THROW({ ps::Experiment e(c); }, ps::ConfigError);
  c = mismatch(2, ps::AdaptationKind::Braking);
  c.adaptation.identifier.inertia_min = 2.0 * c.adaptation.identifier.inertia_prior;  // J₀ outside
  try {
    ps::Experiment e(c);
    FAIL() << "no ConfigError";
  } catch (const ps::ConfigError& err) {
    EXPECT_NE(std::string(err.what()).find("adaptation.identifier"), std::string::npos) << err.what();
  }
  c = mismatch(2, ps::AdaptationKind::Braking);
  c.adaptation.identifier_observer_bandwidth_rad_s = -1.0;
  EXPECT_THROW({ ps::Experiment e(c); }, ps::ConfigError);
}

TEST(SimMoves, FrozenAndResetAdaptation) {
  ps::Experiment e(mismatch(3, ps::AdaptationKind::Braking));
  const ps::Result first = e.run();
  EXPECT_EQ(e.learner().stops(), 3);
  // The belief carries over into the next run, as a drive's would.
  const double next = e.learner().predicted_model().deceleration;
  EXPECT_NE(next, predstop::braking_model_of(e.config().predictive, 1.0).deceleration);
  const ps::Result second = e.run();
  EXPECT_NEAR(second.moves[0].belief.deceleration, next, 1e-9);
  e.reset_adaptation();
  EXPECT_EQ(e.learner().stops(), 0);
  e.set_adaptation_frozen(true);
  const ps::Result frozen = e.run();
  EXPECT_DOUBLE_EQ(frozen.moves[2].belief.deceleration, frozen.moves[0].belief.deceleration);
  EXPECT_EQ(frozen.moves[2].adaptation_status, predstop::Status::Ok);  // fitted, not adopted
  EXPECT_EQ(e.learner().stops(), 0);
}

TEST(SimMoves, AFaultEndsTheSequenceAndNeverUpdates) {
  ps::ExperimentConfig c = mismatch(4, ps::AdaptationKind::Braking);
  c.sensor.model = ps::SensorModel::Harmonic;
  c.sensor.magnet.field_loss_time_s = 0.3;  // the magnet is lost during the first move
  ps::Experiment e(c);
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 1u);
  EXPECT_EQ(r.moves[0].adaptation_status, predstop::Status::Fault);
  EXPECT_EQ(e.learner().stops(), 0);
  EXPECT_DOUBLE_EQ(r.moves[0].estimate.deceleration, r.moves[0].belief.deceleration);
}

TEST(SimMoves, TerminalCorrectionBaseline) {
  ps::Experiment e(mismatch(6, ps::AdaptationKind::Terminal));
  const ps::Result r = e.run();
  ASSERT_EQ(r.moves.size(), 6u);
  EXPECT_DOUBLE_EQ(r.moves[0].aim_offset_rad, 0.0);
  EXPECT_NE(r.moves[1].aim_offset_rad, 0.0);
  EXPECT_LT(std::abs(r.moves[5].final_error_rad), std::abs(r.moves[0].final_error_rad));
}

}  // namespace
