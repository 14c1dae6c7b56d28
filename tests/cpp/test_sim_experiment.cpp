// The closed-loop engine on the `paper` scenario: the headline numbers (reactive overshoot 6–8°,
// predictive ≤ 15 % of it), determinism, callbacks, validation and failures.
#include <gtest/gtest.h>

#include <chrono>
#include <cmath>
#include <cstring>
#include <string>

#include "predstop/reactive_stop.hpp"
#include "predstop/sim/errors.hpp"
#include "predstop/sim/experiment.hpp"

namespace ps = predstop::sim;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;

ps::Result run(ps::ControllerKind kind, std::uint64_t seed = 1) {
  ps::ExperimentConfig c;
  c.controller = kind;
  c.simulation.seed = seed;
  ps::Experiment e(c);
  return e.run();
}

std::string config_error(void (*mutate)(ps::ExperimentConfig&)) {
  ps::ExperimentConfig c;
  mutate(c);
  try {
    ps::Experiment e(c);
  } catch (const ps::ConfigError& e) {
    return e.what();
  }
  return "";
}

}  // namespace

TEST(PaperScenario, ReactiveOvershootsSixToEightDegrees) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ps::Result r = run(ps::ControllerKind::Reactive, seed);
    EXPECT_TRUE(r.settled);
    EXPECT_GE(r.overshoot_rad, 6.0 * kDeg) << "seed " << seed;
    EXPECT_LE(r.overshoot_rad, 8.0 * kDeg) << "seed " << seed;
    // At rest past the target: the final error is the overshoot less the brake's spring-back.
    EXPECT_NEAR(r.final_error_rad, r.overshoot_rad, 0.05 * kDeg);
  }
}

TEST(PaperScenario, PredictiveCutsTheOvershootByAtLeast85Percent) {
  for (std::uint64_t seed : {1u, 2u, 3u, 4u, 5u}) {
    const ps::Result reactive = run(ps::ControllerKind::Reactive, seed);
    const ps::Result predictive = run(ps::ControllerKind::Predictive, seed);
    EXPECT_LE(predictive.overshoot_rad, 0.15 * reactive.overshoot_rad) << "seed " << seed;
    EXPECT_LT(std::abs(predictive.final_error_rad), 0.5 * kDeg) << "seed " << seed;  // ±0.5°
    // The predictive command fires earlier, between two samples.
    EXPECT_LT(predictive.brake_fire_time_s, reactive.brake_fire_time_s);
    EXPECT_NE(std::fmod(predictive.brake_fire_time_s, 1e-3), 0.0);
    EXPECT_DOUBLE_EQ(predictive.actuation_time_s, predictive.brake_fire_time_s + 0.02);
  }
}

// Ramp mode (Fig. 2–3) on `paper`: the speed follows the re-planned ramp within 5 % of the
// ramp-start speed, the shaft comes to rest on the target and the brake holds it there.
TEST(PaperScenario, RampTracksTheReferenceAndEndsOnTarget) {
  using predstop::CommandKind;
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    const ps::Result r = run(ps::ControllerKind::Ramp, seed);
    ASSERT_TRUE(std::isfinite(r.ramp_start_time_s)) << "seed " << seed;
    EXPECT_TRUE(r.settled);
    EXPECT_LT(std::abs(r.final_error_rad), 0.5 * kDeg) << "seed " << seed;
    EXPECT_LT(r.overshoot_rad, 0.1 * kDeg) << "seed " << seed;
    const auto start = static_cast<std::size_t>(std::lround(r.ramp_start_time_s / 1e-3));
    ASSERT_EQ(r.t_s[start], r.ramp_start_time_s);
    ASSERT_EQ(r.command_kind[start], static_cast<std::uint8_t>(CommandKind::SpeedReference));
    ASSERT_EQ(r.command_kind[start - 1], static_cast<std::uint8_t>(CommandKind::Drive));
    // Speed tracking error: mean |ω − ω_ref| / ω_c over the ramp, ω_c = |ω| at its start.
    const double start_speed = std::abs(r.omega_rad_s[start]);
    double sum = 0.0;
    std::size_t k = start;
    for (; r.command_kind[k] == static_cast<std::uint8_t>(CommandKind::SpeedReference); ++k)
      sum += std::abs(r.omega_rad_s[k] - r.speed_reference_rad_s[k]);
    const std::size_t hold = k;
    ASSERT_GT(hold - start, 100u);
    EXPECT_LE(sum / static_cast<double>(hold - start) / start_speed, 0.05) << "seed " << seed;
    // Latched at the first Hold: through the dead time the drive keeps the last ramp reference
    // (small: inside the hold band), then the bridge is off and the brake holds the shaft.
    EXPECT_EQ(r.command_kind[hold], static_cast<std::uint8_t>(CommandKind::Hold));
    EXPECT_DOUBLE_EQ(r.brake_fire_time_s, r.t_s[hold]);
    EXPECT_DOUBLE_EQ(r.actuation_time_s, r.t_s[hold] + 0.02);
    EXPECT_LT(std::abs(r.speed_reference_rad_s[hold - 1]), 0.05);
    for (k = hold; r.t_s[k] < r.actuation_time_s; ++k)
      EXPECT_EQ(r.speed_reference_rad_s[k], r.speed_reference_rad_s[hold - 1]);
    EXPECT_TRUE(std::isnan(r.speed_reference_rad_s.back()));
    EXPECT_EQ(r.command_kind.back(), static_cast<std::uint8_t>(CommandKind::Hold));
    EXPECT_EQ(r.phase.back(), static_cast<std::uint8_t>(predstop::StopPhase::Stopped));
    EXPECT_LE(std::abs(r.omega_rad_s.back()), 1e-3);
  }
}

// SpeedReference commands carry a torque feed-forward: the drive adds R·T_ff/K_t to its voltage.
TEST(Engine, SpeedReferenceAddsTheTorqueFeedForward) {
  ps::ExperimentConfig c;
  c.controller = ps::ControllerKind::Callback;
  c.simulation.duration_s = 0.01;
  auto with_feed_forward = [&](double torque) {
    ps::Experiment e(c);
    return e.run([torque](const predstop::Estimate<double>&) {
      predstop::Command<double> cmd;
      cmd.kind = predstop::CommandKind::SpeedReference;
      cmd.speed_reference = 1.0;
      cmd.torque_reference = torque;
      return cmd;
    });
  };
  const ps::Result plain = with_feed_forward(0.0);
  const ps::Result fed = with_feed_forward(5e-3);
  const ps::PlantParams& p = c.plant;
  // First sample: ω̂ = 0 and an empty integrator, so only the feed-forward differs.
  EXPECT_DOUBLE_EQ(fed.voltage_v[0] - plain.voltage_v[0],
                   p.resistance_ohm * 5e-3 / p.torque_constant_nm_per_a);
  EXPECT_GT(fed.omega_rad_s.back(), plain.omega_rad_s.back());
}

TEST(PaperScenario, ResultArraysAreConsistent) {
  const ps::Result r = run(ps::ControllerKind::Predictive);
  const std::size_t n = r.t_s.size();
  ASSERT_GT(n, 100u);
  for (const auto* v : {&r.theta_rad, &r.omega_rad_s, &r.current_a, &r.brake_torque_nm,
                        &r.voltage_v, &r.theta_meas_rad, &r.theta_est_rad, &r.omega_est_rad_s,
                        &r.fire_time_s, &r.speed_reference_rad_s})
    EXPECT_EQ(v->size(), n);
  EXPECT_EQ(r.phase.size(), n);
  EXPECT_EQ(r.command_kind.size(), n);
  ASSERT_EQ(r.decoder_flags.size(), n);
  for (const std::uint32_t flags : r.decoder_flags) EXPECT_EQ(flags, 0u);  // ideal sensor
  EXPECT_TRUE(std::isnan(r.ramp_start_time_s));  // not a ramp run
  EXPECT_DOUBLE_EQ(r.t_s[1] - r.t_s[0], 1e-3);
  // Before the actuation: driving, no brake torque; afterwards: brake on, bridge off.
  for (std::size_t k = 0; k < n; ++k) {
    if (r.t_s[k] < r.actuation_time_s) {
      EXPECT_EQ(r.brake_torque_nm[k], 0.0);
      EXPECT_FALSE(std::isnan(r.speed_reference_rad_s[k]));
    } else {
      EXPECT_TRUE(std::isnan(r.speed_reference_rad_s[k]));
      EXPECT_DOUBLE_EQ(r.voltage_v[k], 0.02 * r.omega_rad_s[k]);
    }
  }
  EXPECT_NEAR(r.brake_torque_nm.back(), 0.0, 0.02);  // holding an unloaded shaft: ≈ 0
  EXPECT_EQ(r.command_kind.back(), static_cast<std::uint8_t>(predstop::CommandKind::Hold));
  EXPECT_EQ(r.phase.back(), static_cast<std::uint8_t>(predstop::StopPhase::Stopped));
  EXPECT_GT(r.cvode.steps, 0);
  EXPECT_GT(r.cvode.rhs_evals, r.cvode.steps);
  EXPECT_GT(r.cvode.jac_evals, 0);
  EXPECT_GT(r.brake_work_j, 0.0);
  EXPECT_NEAR(r.stop_time_s + 0.1, r.t_s.back(), 1.5e-3);  // ended after the settle time
}

TEST(PaperScenario, SameSeedIdenticalOtherSeedDifferent) {
  const ps::Result a = run(ps::ControllerKind::Predictive, 11);
  const ps::Result b = run(ps::ControllerKind::Predictive, 11);
  const ps::Result c = run(ps::ControllerKind::Predictive, 12);
  ASSERT_EQ(a.theta_meas_rad.size(), b.theta_meas_rad.size());
  EXPECT_EQ(0, std::memcmp(a.theta_meas_rad.data(), b.theta_meas_rad.data(),
                           a.theta_meas_rad.size() * sizeof(double)));
  EXPECT_EQ(0, std::memcmp(a.theta_rad.data(), b.theta_rad.data(),
                           a.theta_rad.size() * sizeof(double)));
  EXPECT_EQ(a.brake_fire_time_s, b.brake_fire_time_s);
  EXPECT_NE(a.theta_meas_rad[10], c.theta_meas_rad[10]);
  EXPECT_NE(a.brake_fire_time_s, c.brake_fire_time_s);
}

TEST(Engine, RunTwiceGivesTheSameResult) {
  // What one Experiment learned carries over to its next run() (as a drive's would): the same
  // result again once the learning is reset, or without learning.
  ps::ExperimentConfig c;
  ps::Experiment e(c);
  const ps::Result first = e.run();
  const ps::Result learned = e.run();
  EXPECT_NE(first.theta_rad, learned.theta_rad);
  e.reset_adaptation();
  const ps::Result second = e.run();
  EXPECT_EQ(first.theta_rad, second.theta_rad);
  EXPECT_EQ(first.cvode.steps, second.cvode.steps);
  c.adaptation.kind = ps::AdaptationKind::Off;
  ps::Experiment off(c);
  const ps::Result a = off.run();
  const ps::Result b = off.run();
  EXPECT_EQ(a.theta_rad, b.theta_rad);
  EXPECT_EQ(a.cvode.steps, b.cvode.steps);
}

// A callback wrapping the core's reactive stop reproduces the built-in reactive run (noise-free
// sensor, so ω̂ = 0 at rest and arming at 0 rad/s changes nothing).
TEST(Engine, CallbackControllerMatchesTheBuiltInOne) {
  ps::ExperimentConfig c;
  c.sensor.white_noise_rms_rad = 0.0;
  c.sensor.colored_noise_rms_rad = 0.0;
  c.drive.stop_arm_speed_rad_s = 0.0;
  c.controller = ps::ControllerKind::Reactive;
  const ps::Result builtin = ps::Experiment(c).run();

  c.controller = ps::ControllerKind::Callback;
  predstop::ReactiveStop<double> mine;
  predstop::ReactiveStopParams<double> rp;
  rp.target = c.target_rad;
  ASSERT_EQ(mine.configure(rp), predstop::Status::Ok);
  int calls = 0;
  ps::Experiment e(c);
  const ps::Result cb = e.run([&](const predstop::Estimate<double>& est) {
    ++calls;
    return mine.step(est);
  });
  EXPECT_EQ(static_cast<std::size_t>(calls), cb.t_s.size());
  EXPECT_EQ(builtin.theta_rad, cb.theta_rad);
  EXPECT_EQ(builtin.brake_fire_time_s, cb.brake_fire_time_s);
  EXPECT_GT(cb.overshoot_rad, 6.0 * kDeg);
}

TEST(Engine, CallbackExceptionsPropagate) {
  ps::ExperimentConfig c;
  c.controller = ps::ControllerKind::Callback;
  ps::Experiment e(c);
  EXPECT_THROW(e.run([](const predstop::Estimate<double>& est) -> predstop::Command<double> {
    if (est.time > 0.1) throw std::runtime_error("controller gave up");
    return {};
  }),
               std::runtime_error);
  // The engine is still usable afterwards.
  const ps::Result r = e.run([](const predstop::Estimate<double>&) {
    predstop::Command<double> brake;
    brake.kind = predstop::CommandKind::Brake;
    brake.fire_time = 0.0105;
    return brake;
  });
  EXPECT_DOUBLE_EQ(r.brake_fire_time_s, 0.0105);
  EXPECT_EQ(r.phase.front(), static_cast<std::uint8_t>(predstop::StopPhase::StopScheduled));
}

TEST(Engine, ControllerSelectionMustMatchTheCall) {
  ps::ExperimentConfig c;
  ps::Experiment e(c);
  EXPECT_THROW(e.run([](const predstop::Estimate<double>&) { return predstop::Command<double>{}; }),
               ps::ConfigError);
  c.controller = ps::ControllerKind::Callback;
  ps::Experiment cb(c);
  EXPECT_THROW(cb.run(), ps::ConfigError);
}

TEST(Engine, PidRunsTheSpeedLoopWithoutBraking) {
  ps::ExperimentConfig c;
  c.controller = ps::ControllerKind::Pid;
  c.simulation.duration_s = 1.0;
  const ps::Result r = ps::Experiment(c).run();
  EXPECT_TRUE(std::isnan(r.brake_fire_time_s));
  EXPECT_NEAR(r.theta_rad.back(), c.target_rad, 2.0 * kDeg);
  for (const std::uint8_t kind : r.command_kind)
    ASSERT_EQ(kind, static_cast<std::uint8_t>(predstop::CommandKind::SpeedReference));
}

// TorqueReference: V = R·T/K_t + K_e ω̂ makes the motor deliver T; from rest the shaft then
// accelerates at (T − T_c − Bω)/J (eq. 1).
TEST(Engine, TorqueReferenceDrivesTheRequestedTorque) {
  ps::ExperimentConfig c;
  c.controller = ps::ControllerKind::Callback;
  c.simulation.duration_s = 0.1;
  const double torque = 0.01;
  ps::Experiment e(c);
  const ps::Result r = e.run([&](const predstop::Estimate<double>&) {
    predstop::Command<double> cmd;
    cmd.kind = predstop::CommandKind::TorqueReference;
    cmd.torque_reference = torque;
    return cmd;
  });
  const ps::PlantParams& p = c.plant;
  const double expected = (torque - p.coulomb_torque_nm) / p.inertia_kgm2 * 0.1;
  EXPECT_NEAR(r.omega_rad_s.back(), expected, 0.03 * expected);
  EXPECT_NEAR(r.current_a.back(), torque / p.torque_constant_nm_per_a, 0.05);
  const std::size_t k = r.t_s.size() / 2;
  EXPECT_DOUBLE_EQ(r.voltage_v[k], p.resistance_ohm * torque / p.torque_constant_nm_per_a +
                                       p.back_emf_v_s_per_rad * r.omega_est_rad_s[k]);
  EXPECT_TRUE(std::isnan(r.speed_reference_rad_s[k]));
}

TEST(Validation, DefaultConfigIsValid) { EXPECT_NO_THROW(ps::validate(ps::ExperimentConfig{})); }

TEST(Validation, ErrorsNameTheField) {
  struct Case {
    void (*mutate)(ps::ExperimentConfig&);
    const char* field;
  };
  const Case cases[] = {
      {[](ps::ExperimentConfig& c) { c.target_rad = NAN; }, "config.target_rad: "},
      {[](ps::ExperimentConfig& c) { c.plant.inertia_kgm2 = -1.0; }, "plant.inertia_kgm2: "},
      {[](ps::ExperimentConfig& c) { c.drive.supply_voltage_v = 0.0; }, "drive.supply_voltage_v: "},
      {[](ps::ExperimentConfig& c) { c.drive.dead_time_s = -0.02; }, "drive.dead_time_s: "},
      {[](ps::ExperimentConfig& c) { c.sensor.latency_s = NAN; }, "sensor.latency_s: "},
      {[](ps::ExperimentConfig& c) { c.simulation.duration_s = 0.0; }, "simulation.duration_s: "},
      {[](ps::ExperimentConfig& c) { c.simulation.sample_period_s = -1e-3; },
       "simulation.sample_period_s: "},
      {[](ps::ExperimentConfig& c) { c.simulation.rtol = 2.0; }, "simulation.rtol: "},
      {[](ps::ExperimentConfig& c) { c.simulation.atol = 0.0; }, "simulation.atol: "},
      {[](ps::ExperimentConfig& c) { c.simulation.max_steps = 0; }, "simulation.max_steps: "},
      {[](ps::ExperimentConfig& c) { c.simulation.settle_time_s = -1.0; },
       "simulation.settle_time_s: "},
      {[](ps::ExperimentConfig& c) {
         c.observer_kind = ps::ObserverKind::Tracking;
         c.observer.bandwidth = 0.0;
       },
       "observer.bandwidth: "},
      {[](ps::ExperimentConfig& c) {
         c.observer_kind = ps::ObserverKind::Tracking;
         c.observer.latency = -1.0;
       },
       "observer.latency: "},
      {[](ps::ExperimentConfig& c) { c.current_observer.bandwidth = 0.0; },
       "current_observer.bandwidth: "},
      {[](ps::ExperimentConfig& c) { c.belief.torque_constant_nm_per_a = -1.0; },
       "belief.torque_constant_nm_per_a: "},
      {[](ps::ExperimentConfig& c) { c.belief.resistance_ohm = 0.0; }, "belief.resistance_ohm: "},
      {[](ps::ExperimentConfig& c) { c.belief.back_emf_v_s_per_rad = NAN; },
       "belief.back_emf_v_s_per_rad: "},
      {[](ps::ExperimentConfig& c) { c.belief.stribeck_speed_rad_s = 0.0; },
       "belief.stribeck_speed_rad_s: "},
      {[](ps::ExperimentConfig& c) { c.prediction_horizon_s = -1.0; }, "drive_model.horizon: "},
      {[](ps::ExperimentConfig& c) { c.current_sensor.full_scale_a = 0.0; },
       "current_sensor.full_scale_a: "},
      {[](ps::ExperimentConfig& c) { c.belief.inertia_kgm2 = 0.0; }, "belief.inertia_kgm2: "},
      {[](ps::ExperimentConfig& c) { c.belief.brake_torque_nm = -1.0; }, "belief.brake_torque_nm: "},
      // A rule of the predictive stop's that joins several belief fields names the belief field.
      {[](ps::ExperimentConfig& c) { c.belief.load_torque_nm = 1.0; },
       "belief.load_torque_nm: "},
      {[](ps::ExperimentConfig& c) { c.belief.rest_compliance_rad_per_nm = 1e3; },
       "belief.rest_compliance_rad_per_nm: "},
      {[](ps::ExperimentConfig& c) { c.predictive.rest_speed = NAN; }, "predictive.rest_speed: "},
      {[](ps::ExperimentConfig& c) {
         c.controller = ps::ControllerKind::Reactive;
         c.reactive.rest_speed = -1.0;
       },
       "reactive.rest_speed: "},
      {[](ps::ExperimentConfig& c) {
         c.controller = ps::ControllerKind::Pid;
         c.pid.output_limit = 0.0;
       },
       "pid.output_limit: "},
      {[](ps::ExperimentConfig& c) {
         c.controller = ps::ControllerKind::Ramp;
         c.ramp.deceleration = 0.0;
       },
       "ramp.deceleration: "},
      {[](ps::ExperimentConfig& c) {
         c.controller = ps::ControllerKind::Ramp;
         c.ramp.hold_band = -1.0;
       },
       "ramp.final_band/hold_band: "},
  };
  for (const Case& c : cases) {
    const std::string message = config_error(c.mutate);
    EXPECT_EQ(message.rfind(c.field, 0), 0u) << "expected '" << c.field << "…', got '" << message
                                            << "'";
  }
  // Only the selected controller is checked (the belief is every controller's: always checked).
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.controller = ps::ControllerKind::Reactive;
              c.predictive.rest_speed = NAN;
            }),
            "");
  // The components' own model fields are derived from the belief, not read.
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.predictive.inertia = 0.0; }), "");
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.ramp.deceleration = 0.0; }), "");
}

// The error carries the offending field's dotted path and the rule apart; what() stays
// "field: reason" (the first field when a core message names several).
TEST(Validation, TheErrorCarriesItsFieldAndReason) {
  struct Case {
    void (*mutate)(ps::ExperimentConfig&);
    const char* field;
    const char* reason;
    const char* what;
  };
  const Case cases[] = {
      {[](ps::ExperimentConfig& c) { c.current_observer.disturbance_hold_time = -1.0; },
       "current_observer.disturbance_hold_time", "must be finite and >= 0 [s]",
       "current_observer.disturbance_hold_time: must be finite and >= 0 [s]"},
      {[](ps::ExperimentConfig& c) { c.simulation.duration_s = 0.0; }, "simulation.duration_s",
       "must be finite and > 0 [s]", "simulation.duration_s: must be finite and > 0 [s]"},
      {[](ps::ExperimentConfig& c) {
         c.controller = ps::ControllerKind::Ramp;
         c.ramp.hold_band = -1.0;
       },
       "ramp.final_band", "must be finite and > 0 [rad]",
       "ramp.final_band/hold_band: must be finite and > 0 [rad]"},
      {[](ps::ExperimentConfig& c) { c.observer_kind = static_cast<ps::ObserverKind>(7); },
       "observer_kind", "unknown observer kind", "observer_kind: unknown observer kind"},
      {[](ps::ExperimentConfig& c) { c.adaptation.learner.iterations = 0; },
       "adaptation.learner.iterations", "must be in [1, 100]",
       "adaptation.learner.iterations: must be in [1, 100]"},
      {[](ps::ExperimentConfig& c) { c.adaptation.learner.brake_share = 2.0; },
       "adaptation.learner.brake_share", "must be in [0, 1]",
       "adaptation.learner.brake_share: must be in [0, 1]"},
  };
  for (const Case& k : cases) {
    ps::ExperimentConfig c;
    k.mutate(c);
    try {
      ps::Experiment e(c);
      ADD_FAILURE() << "no error for " << k.field;
    } catch (const ps::ConfigError& e) {
      EXPECT_EQ(e.field(), k.field);
      EXPECT_EQ(e.reason(), k.reason);
      EXPECT_STREQ(e.what(), k.what);
    }
  }
}

TEST(Validation, TheSelectedObserverIsCheckedAndNamed) {
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.observer_kind = ps::ObserverKind::Kalman;
              c.kalman.process_noise = 0.0;
            }).rfind("kalman.process_noise: ", 0),
            0u);
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.observer_kind = ps::ObserverKind::Kalman;
              c.kalman.measurement_noise = NAN;
            }).rfind("kalman.measurement_noise: ", 0),
            0u);
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.observer_kind = ps::ObserverKind::Kalman;
              c.kalman.latency = -1.0;
            }).rfind("kalman.latency: ", 0),
            0u);
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.observer_kind = static_cast<ps::ObserverKind>(7);
            }).rfind("observer_kind: ", 0),
            0u);
  // Only the selected observer is checked.
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.observer_kind = ps::ObserverKind::Kalman;
              c.observer.bandwidth = 0.0;
            }),
            "");
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.kalman.process_noise = 0.0; }), "");
  EXPECT_STREQ(ps::observer_name(ps::ObserverKind::Kalman), "kalman");
  EXPECT_STREQ(ps::observer_name(ps::ObserverKind::Tracking), "tracking");
}

TEST(KalmanObserver, EngineStopsOnTargetWithTheKalmanObserver) {
  for (std::uint64_t seed : {1u, 2u, 3u}) {
    ps::ExperimentConfig c;
    c.observer_kind = ps::ObserverKind::Kalman;
    c.simulation.seed = seed;
    ps::Experiment e(c);
    const ps::Result r = e.run();
    EXPECT_TRUE(r.settled) << "seed " << seed;
    EXPECT_LT(std::abs(r.final_error_rad), 0.5 * kDeg) << "seed " << seed;
    // The estimate is the Kalman filter's, not the tracking observer's: it differs.
    ps::ExperimentConfig t = c;
    t.observer_kind = ps::ObserverKind::Tracking;
    ps::Experiment et(t);
    const ps::Result rt = et.run();
    ASSERT_GT(rt.omega_est_rad_s.size(), 300u);
    EXPECT_NE(r.omega_est_rad_s[300], rt.omega_est_rad_s[300]);
    // The Kalman ω̂ follows the true speed at cruise (0.4–0.6 s), without bias.
    ASSERT_GT(r.omega_est_rad_s.size(), 600u);
    double bias = 0.0;
    for (std::size_t k = 400; k < 600; ++k) bias += r.omega_est_rad_s[k] - r.omega_rad_s[k];
    EXPECT_LT(std::abs(bias / 200.0), 0.02) << "seed " << seed;
  }
  // The reactive stop still overshoots 6–8° with the Kalman observer.
  ps::ExperimentConfig c;
  c.observer_kind = ps::ObserverKind::Kalman;
  c.controller = ps::ControllerKind::Reactive;
  ps::Experiment e(c);
  const ps::Result r = e.run();
  EXPECT_GE(r.overshoot_rad, 6.0 * kDeg);
  EXPECT_LE(r.overshoot_rad, 8.0 * kDeg);
}

TEST(Failures, CvodeFailureRaisesWithTheFlagAndDoesNotHang) {
  ps::ExperimentConfig c;
  c.simulation.max_steps = 2;
  ps::Experiment e(c);
  const auto start = std::chrono::steady_clock::now();
  try {
    e.run();
    FAIL() << "expected a SimulationError";
  } catch (const ps::SimulationError& err) {
    EXPECT_EQ(err.flag(), -1);
    EXPECT_NE(std::string(err.what()).find("CV_TOO_MUCH_WORK"), std::string::npos) << err.what();
  }
  EXPECT_LT(std::chrono::steady_clock::now() - start, std::chrono::seconds(5));
}
