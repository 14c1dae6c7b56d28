// The engine's brake supervision (SS1 deceleration monitoring, brake_supervision.hpp) on `paper`:
// a healthy brake never trips it, a brake at 30 % of its torque is suspected within dead time +
// lag + 20 ms of the fire instant and a confirmed BrakeFault soon after, motor braking (from the
// suspicion) still stops the shaft, a healthy brake's false suspicion at 250 Hz is cleared and
// the stop ends `stopped`, a brake that does not engage without motor braking leaves the shaft
// running, and a lost sensor is no BrakeFault.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <string>

#include "predstop/sim/errors.hpp"
#include "predstop/sim/experiment.hpp"

namespace ps = predstop::sim;
using predstop::Status;

namespace {

constexpr double kDeg = 3.14159265358979323846 / 180.0;
// Dead time + brake lag + 20 ms on `paper`: the latest detection allowed after the fire time [s].
constexpr double kDetectionBound = ps::paper::dead_time_s + ps::paper::brake_lag_s + 0.020;

ps::Result run(ps::ExperimentConfig c, std::uint64_t seed = 1) {
  c.simulation.seed = seed;
  ps::Experiment e(c);
  return e.run();
}

ps::ExperimentConfig weak_brake(double share, double motor_braking_nm = 0.0) {
  ps::ExperimentConfig c;
  c.plant.brake_delivered_fraction = share;
  c.brake_monitor.motor_braking_nm = motor_braking_nm;
  return c;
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

TEST(BrakeSupervision, AHealthyBrakeNeverTripsTheMonitor) {
  double margin = 1e9;  // smallest measured/required ratio of the last window
  for (ps::ControllerKind kind :
       {ps::ControllerKind::Predictive, ps::ControllerKind::Reactive, ps::ControllerKind::Ramp}) {
    for (std::uint64_t seed = 1; seed <= 10; ++seed) {
      ps::ExperimentConfig c;
      c.controller = kind;
      const ps::Result r = run(c, seed);
      EXPECT_TRUE(std::isnan(r.brake_fault_time_s)) << ps::controller_name(kind) << " " << seed;
      EXPECT_EQ(r.fault_status, Status::Ok);
      EXPECT_TRUE(std::isnan(r.motor_braking_time_s));
      EXPECT_TRUE(r.settled);
      // The predictive stop's windows are all judged while braking; the reactive stop's last
      // measured window can fall into its overshoot's turn-around, which is not judged.
      if (kind == ps::ControllerKind::Predictive) {
        ASSERT_TRUE(std::isfinite(r.brake_required_deceleration_rad_s2));
        margin = std::min(margin, r.brake_measured_deceleration_rad_s2 /
                                      r.brake_required_deceleration_rad_s2);
      }
    }
  }
  EXPECT_GT(margin, 1.0);
  std::printf("healthy brake: smallest measured/required deceleration %.2f\n", margin);
}

TEST(BrakeSupervision, ABrakeAtThirtyPercentIsABrakeFaultWithinDeadTimeLagAnd20ms) {
  // Without sensor noise every stop is caught in the first window.
  for (std::uint64_t seed = 1; seed <= 3; ++seed) {
    ps::ExperimentConfig c = weak_brake(0.3);
    c.sensor.white_noise_rms_rad = 0.0;
    c.sensor.colored_noise_rms_rad = 0.0;
    const ps::Result r = run(c, seed);
    ASSERT_TRUE(std::isfinite(r.brake_fault_time_s)) << seed;
    EXPECT_LE(r.brake_fault_time_s - r.brake_fire_time_s, kDetectionBound + 1e-9) << seed;
  }
  // With the paper's sensor noise: the suspicion at the fit's first judgement (the last sample
  // within dead time + lag + 20 ms; a 30 % brake is missed with ~1e-5 at 1 kHz) acts on every
  // one of these; the fault is confirmed once the fit is sure, a few samples later.
  constexpr int kSeeds = 30;
  double latest = 0.0, latest_fault = 0.0;
  int within = 0;
  for (std::uint64_t seed = 1; seed <= kSeeds; ++seed) {
    const ps::Result r = run(weak_brake(0.3), seed);
    ASSERT_TRUE(std::isfinite(r.brake_suspect_time_s)) << seed;
    ASSERT_TRUE(std::isfinite(r.brake_fault_time_s)) << seed;
    EXPECT_EQ(r.fault_status, Status::BrakeFault);
    EXPECT_DOUBLE_EQ(r.fault_time_s, r.brake_fault_time_s);
    EXPECT_EQ(r.fault_decoder_flags, 0u);
    const double after = r.brake_suspect_time_s - r.brake_fire_time_s;
    const double confirmed = r.brake_fault_time_s - r.brake_fire_time_s;
    EXPECT_GE(after, ps::paper::dead_time_s + ps::paper::brake_lag_s) << seed;
    EXPECT_GE(confirmed, after) << seed;
    EXPECT_LE(confirmed, kDetectionBound + 0.015) << seed;
    EXPECT_LT(r.brake_measured_deceleration_rad_s2, r.brake_required_deceleration_rad_s2);
    EXPECT_TRUE(std::isnan(r.motor_braking_time_s));  // motor braking off on `paper`
    ASSERT_EQ(r.moves.size(), 1u);
    EXPECT_DOUBLE_EQ(r.moves[0].brake_suspect_time_s, r.brake_suspect_time_s);
    EXPECT_DOUBLE_EQ(r.moves[0].brake_fault_time_s, r.brake_fault_time_s);
    latest = std::max(latest, after);
    latest_fault = std::max(latest_fault, confirmed);
    within += after <= kDetectionBound + 1e-9;
  }
  EXPECT_EQ(within, kSeeds);
  std::printf("30 %% brake: %d of %d suspected within %.0f ms of the fire instant, latest %.1f ms; "
              "confirmed by %.1f ms\n",
              within, kSeeds, kDetectionBound * 1e3, latest * 1e3, latest_fault * 1e3);
}

TEST(BrakeSupervision, MotorBrakingStopsTheShaftWhenTheBrakeIsWeakOrDead) {
  for (double share : {0.3, 0.0}) {
    for (std::uint64_t seed = 1; seed <= 5; ++seed) {
      const ps::Result r = run(weak_brake(share, ps::paper::brake_torque_nm), seed);
      ASSERT_TRUE(std::isfinite(r.brake_fault_time_s)) << share << " " << seed;
      EXPECT_EQ(r.fault_status, Status::BrakeFault);
      EXPECT_LE(r.brake_fault_time_s - r.brake_fire_time_s, kDetectionBound + 0.015);
      // The bridge is back on from the suspecting sample, driving against the motion; the
      // motor's own travel taken off, the fit still confirms the weak brake.
      ASSERT_TRUE(std::isfinite(r.motor_braking_time_s));
      EXPECT_DOUBLE_EQ(r.motor_braking_time_s, r.brake_suspect_time_s);
      EXPECT_LE(r.brake_suspect_time_s - r.brake_fire_time_s, kDetectionBound + 1e-9);
      const auto k = static_cast<std::size_t>(std::lround(r.motor_braking_time_s / 1e-3));
      EXPECT_LT(r.voltage_v[k], 0.0);
      EXPECT_TRUE(r.settled) << share << " " << seed;
      ASSERT_TRUE(std::isfinite(r.final_error_rad));
      EXPECT_LT(std::abs(r.final_error_rad), 10.0 * kDeg) << share << " " << seed;
      // At rest the bridge is off again.
      EXPECT_NEAR(r.voltage_v.back(), ps::paper::back_emf_v_s_per_rad * r.omega_rad_s.back(),
                  1e-12);
      if (seed == 1)
        std::printf("brake at %.0f %% + motor braking %.3f N*m: at rest, final error %+.2f deg, "
                    "overshoot %.2f deg\n",
                    share * 100, ps::paper::brake_torque_nm, r.final_error_rad / kDeg,
                    r.overshoot_rad / kDeg);
    }
  }
}

TEST(BrakeSupervision, AFalseSuspicionAt250HzIsClearedAndTheStopEndsStopped) {
  // At 250 Hz the fit at dead time + lag + 20 ms cannot tell a healthy brake from a weak one
  // (σ 5.5–10 rad/s²): about a third of healthy stops are suspected, with motor braking the
  // bridge comes on, and once the fit is sure of the brake the motor lets go; no BrakeFault.
  int suspected = 0;
  for (std::uint64_t seed = 1; seed <= 12; ++seed) {
    ps::ExperimentConfig c = weak_brake(1.0, ps::paper::brake_torque_nm);
    c.simulation.sample_period_s = 4e-3;
    const ps::Result r = run(c, seed);
    EXPECT_TRUE(std::isnan(r.brake_fault_time_s)) << seed;
    EXPECT_EQ(r.fault_status, Status::Ok) << seed;
    EXPECT_TRUE(r.settled) << seed;
    EXPECT_EQ(std::isfinite(r.brake_suspect_time_s), std::isfinite(r.motor_braking_time_s)) << seed;
    if (!std::isfinite(r.brake_suspect_time_s)) continue;
    ++suspected;
    EXPECT_LE(r.brake_suspect_time_s - r.brake_fire_time_s, kDetectionBound + 1e-9) << seed;
    // The motor's share ended while the shaft still moved: the brake stopped it.
    const auto k = static_cast<std::size_t>(std::lround(r.motor_braking_time_s / 4e-3));
    std::size_t released = k;
    while (released < r.voltage_v.size() && r.voltage_v[released] < 0.0) ++released;
    ASSERT_LT(released, r.voltage_v.size());
    EXPECT_GT(std::abs(r.omega_rad_s[released]), 0.1) << seed;
  }
  EXPECT_GE(suspected, 1);  // the clearing was exercised (seeds chosen, fixed)
  std::printf("250 Hz, motor braking on: %d of 12 healthy stops suspected, none confirmed\n",
              suspected);
}

TEST(BrakeSupervision, ADeadBrakeWithoutMotorBrakingLeavesTheShaftRunning) {
  ps::ExperimentConfig c = weak_brake(0.0);
  c.plant.coulomb_torque_nm = 0.0;  // only the viscous drag is left to stop it
  c.plant.static_torque_nm = 0.0;
  const ps::Result r = run(c);
  ASSERT_TRUE(std::isfinite(r.brake_fault_time_s));
  EXPECT_EQ(r.fault_status, Status::BrakeFault);
  EXPECT_LE(r.brake_suspect_time_s - r.brake_fire_time_s, kDetectionBound + 1e-9);
  EXPECT_LE(r.brake_fault_time_s - r.brake_fire_time_s, kDetectionBound + 2e-3 + 1e-9);
  EXPECT_FALSE(r.settled);
  EXPECT_TRUE(std::isnan(r.final_error_rad));
  EXPECT_GT(std::abs(r.omega_rad_s.back()), 1.0);
}

TEST(BrakeSupervision, OffMeansNoVerdict) {
  ps::ExperimentConfig c = weak_brake(0.3, ps::paper::brake_torque_nm);
  c.brake_monitor.monitor = false;
  const ps::Result r = run(c);
  EXPECT_TRUE(std::isnan(r.brake_fault_time_s));
  EXPECT_TRUE(std::isnan(r.brake_required_deceleration_rad_s2));
  EXPECT_TRUE(std::isnan(r.motor_braking_time_s));
  EXPECT_EQ(r.fault_status, Status::Ok);
}

TEST(BrakeSupervision, ALostSensorIsNoBrakeFaultAndNeverMotorBrakes) {
  ps::ExperimentConfig c = weak_brake(1.0, ps::paper::brake_torque_nm);
  c.sensor.model = ps::SensorModel::Harmonic;
  c.sensor.magnet.field_loss_time_s = 0.3;
  const ps::Result r = run(c);
  ASSERT_TRUE(std::isfinite(r.fault_time_s));
  EXPECT_NE(r.fault_decoder_flags, 0u);
  EXPECT_NE(r.fault_status, Status::BrakeFault);
  EXPECT_TRUE(std::isnan(r.brake_fault_time_s));
  EXPECT_TRUE(std::isnan(r.motor_braking_time_s));
}

TEST(BrakeSupervision, BadParametersNameTheField) {
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.brake_monitor.fraction = 0.0; }),
            "brake_monitor.fraction: must be in (0, 1] [1]");
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.brake_monitor.fraction = 1.5; }),
            "brake_monitor.fraction: must be in (0, 1] [1]");
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.brake_monitor.window_s = -1.0; }),
            "brake_monitor.window_s: must be finite and > the angle's measurement latency [s]");
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.brake_monitor.bandwidth_rad_s = 0.0; }),
            "brake_monitor.bandwidth_rad_s: must be finite and > 0 [rad/s]");
  // Above the observer's bound 0.5/Ts it is limited there, not refused.
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.brake_monitor.bandwidth_rad_s = 600.0; }),
            "");
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) { c.brake_monitor.motor_braking_nm = -1.0; }),
            "brake_monitor.motor_braking_nm: must be finite and >= 0 [N*m]");
  EXPECT_EQ(
      config_error([](ps::ExperimentConfig& c) { c.plant.brake_delivered_fraction = -0.1; }),
      "plant.brake_delivered_fraction: must be finite and >= 0 [1]");
  // A belief whose load outweighs brake and friction expects no deceleration at all (the
  // reactive stop does not check the belief's load against its brake itself).
  const auto loaded = [](ps::ExperimentConfig& c) {
    c.controller = ps::ControllerKind::Reactive;
    c.belief.load_torque_nm = -1.0;
  };
  EXPECT_EQ(config_error(loaded).rfind("brake_monitor.expected_deceleration", 0), 0u)
      << config_error(loaded);
  // Off: its parameters are not checked.
  EXPECT_EQ(config_error([](ps::ExperimentConfig& c) {
              c.brake_monitor.monitor = false;
              c.brake_monitor.fraction = 0.0;
            }),
            "");
}
