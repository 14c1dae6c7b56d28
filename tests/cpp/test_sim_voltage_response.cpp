// The motor's exact response to voltage steps (voltage_response.hpp) and the integrator that
// carries it instead of restarting CVODE at each step: the response against a fine RK4 solution
// of ġ = A g + b u, and the integrated plant with and without it on the same driven sequences.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <vector>

#include "predstop/sim/integrator.hpp"
#include "predstop/sim/plant.hpp"
#include "predstop/sim/voltage_response.hpp"

namespace ps = predstop::sim;

namespace {

// ġ = A g + b u of voltage_response.hpp, written out from the motor's equations (eq. 1–2).
std::array<double, 3> linear_rate(const ps::PlantParams& p, const std::array<double, 3>& g,
                                  double u) {
  const double j = p.inertia_kgm2, l = p.inductance_h;
  return {g[1], p.torque_constant_nm_per_a * g[2] / j,
          (u - p.resistance_ohm * g[2] - p.back_emf_v_s_per_rad * g[1]) / l};
}

// Classic RK4 over [0, span] in n steps.
std::array<double, 3> rk4(const ps::PlantParams& p, std::array<double, 3> g, double u,
                          double span, int n) {
  const double h = span / n;
  auto add = [](const std::array<double, 3>& a, const std::array<double, 3>& b, double s) {
    return std::array<double, 3>{a[0] + s * b[0], a[1] + s * b[1], a[2] + s * b[2]};
  };
  for (int k = 0; k < n; ++k) {
    const auto k1 = linear_rate(p, g, u);
    const auto k2 = linear_rate(p, add(g, k1, h / 2), u);
    const auto k3 = linear_rate(p, add(g, k2, h / 2), u);
    const auto k4 = linear_rate(p, add(g, k3, h), u);
    for (int i = 0; i < 3; ++i) g[i] += h / 6 * (k1[i] + 2 * k2[i] + 2 * k3[i] + k4[i]);
  }
  return g;
}

ps::IntegratorOptions options(bool voltage_response, double rtol) {
  ps::IntegratorOptions o;
  o.rtol = rtol;
  o.atol = 1e-12;
  o.max_steps = 1000000;
  o.voltage_response = voltage_response;
  return o;
}

// A speed-loop-like drive: a new voltage every 1 ms sample (a ramp with a ripple) for `samples`.
struct Driven {
  std::vector<ps::StateVector> states;
  long steps{0};
  long restarts{0};
};

Driven drive(const ps::PlantParams& p, const ps::IntegratorOptions& o, int samples) {
  ps::PlantIntegrator plant(p, o);
  plant.reset(ps::PlantState{}, 0.0);
  Driven out;
  for (int k = 0; k <= samples; ++k) {
    const double t = 1e-3 * k;
    plant.advance_to(t);
    ps::StateVector y{};
    for (std::size_t i = 0; i < ps::kStateSize; ++i) y[i] = plant.y()[i];
    out.states.push_back(y);
    plant.set_voltage(std::min(2.0, 0.02 * k) + 0.2 * std::sin(0.7 * k));
  }
  out.steps = plant.stats().steps;
  out.restarts = plant.stats().restarts;
  return out;
}

}  // namespace

TEST(VoltageResponse, MatchesTheLinearPartsSolutionAcrossSteps) {
  const ps::PlantParams p;  // paper: eigenvalues 0, ≈ −0.4 and ≈ −4000 s⁻¹
  ps::VoltageResponse response;
  response.configure(p);
  ASSERT_TRUE(response.available());
  response.reset(0.0, 0.0);  // V₀ = 0: the inputs below are the voltages
  std::array<double, 3> reference{0.0, 0.0, 0.0};
  const double inputs[] = {1.5, -0.7, 3.0, 0.0, 2.2};
  double t = 0.0;
  for (double u : inputs) {
    response.rebase(t, u);
    const double span = 1.3e-3;  // longer than L/R: each step's transient and the next's
    reference = rk4(p, reference, u, span, 20000);
    t += span;
    std::array<double, 3> g{}, rate{};
    response.at(t, g, rate);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(g[i], reference[i], 1e-10 * (1.0 + std::abs(reference[i]))) << "component " << i;
    const auto expected_rate = linear_rate(p, g, u);
    for (int i = 0; i < 3; ++i)
      EXPECT_NEAR(rate[i], expected_rate[i], 1e-9 * (1.0 + std::abs(expected_rate[i])));
  }
}

TEST(VoltageResponse, AComplexPairIsNotAvailable) {
  ps::PlantParams p;
  p.inductance_h = 2.0;  // (R/L)² = 1 < 4 K_t K_e/(J L) = 1.6: an oscillating (ω, i) pair
  ps::VoltageResponse response;
  response.configure(p);
  EXPECT_FALSE(response.available());
}

TEST(VoltageResponseIntegrator, TheSameDrivenPlantInAFractionOfTheSteps) {
  const ps::PlantParams p;  // LuGre friction on: the shaft breaks away and slides
  const Driven restarted = drive(p, options(false, 1e-10), 300);
  const Driven carried = drive(p, options(true, 1e-10), 300);
  ASSERT_EQ(restarted.states.size(), carried.states.size());
  for (std::size_t k = 0; k < carried.states.size(); ++k) {
    EXPECT_NEAR(carried.states[k][ps::kAngle], restarted.states[k][ps::kAngle], 1e-8) << k;
    EXPECT_NEAR(carried.states[k][ps::kSpeed], restarted.states[k][ps::kSpeed], 1e-7) << k;
    EXPECT_NEAR(carried.states[k][ps::kCurrent], restarted.states[k][ps::kCurrent], 1e-7) << k;
  }
  EXPECT_GT(restarted.states.back()[ps::kSpeed], 1.0);  // it did move
  EXPECT_GE(restarted.restarts, 290);  // a restart per voltage step
  EXPECT_EQ(carried.restarts, 0);      // none
  EXPECT_LT(3 * carried.steps, restarted.steps);
}

TEST(VoltageResponseIntegrator, FallsBackToRestartsWhereTheResponseIsNotAvailable) {
  ps::PlantParams p;
  p.inductance_h = 2.0;  // a complex (ω, i) pair, as above
  const Driven restarted = drive(p, options(false, 1e-8), 50);
  const Driven fallback = drive(p, options(true, 1e-8), 50);
  for (std::size_t k = 0; k < restarted.states.size(); ++k)
    for (std::size_t i = 0; i < ps::kStateSize; ++i)
      EXPECT_EQ(fallback.states[k][i], restarted.states[k][i]);  // the same operations
  EXPECT_EQ(fallback.restarts, restarted.restarts);
  EXPECT_GE(fallback.restarts, 45);
}

TEST(VoltageResponseIntegrator, BrakeParametersAndAngleStepsFoldTheResponseIn) {
  // Driving, then a parameter change (fold with the old parameters), an angle-triggered load
  // step found by the root search on the plant's θ, the bridge off and the brake on.
  for (bool carried : {false, true}) {
    SCOPED_TRACE(carried ? "voltage response" : "restarts");
    ps::PlantParams p;
    p.load.kind = ps::LoadKind::StepAtAngle;
    p.load.step_angle_rad = 0.05;
    p.load.step_torque_nm = 0.002;
    ps::PlantIntegrator plant(p, options(carried, 1e-10));
    plant.reset(ps::PlantState{}, 0.0);
    for (int k = 0; k < 200; ++k) {
      plant.advance_to(1e-3 * k);
      plant.set_voltage(std::min(2.0, 0.02 * k));
      if (k == 120) {
        ps::PlantParams hotter = p;
        hotter.resistance_ohm = 2.2;
        plant.set_params(hotter);
      }
    }
    plant.advance_to(0.2);
    EXPECT_EQ(plant.stats().roots, 1);
    EXPECT_TRUE(plant.inputs().load_stepped);
    plant.disable_drive();
    plant.set_brake_command(p.brake_torque_nm);
    plant.advance_to(0.5);
    static double reference_angle = 0.0;
    if (!carried) {
      reference_angle = plant.y(ps::kAngle);
      EXPECT_GT(reference_angle, 0.05);
    } else {
      EXPECT_NEAR(plant.y(ps::kAngle), reference_angle, 1e-8);
    }
    EXPECT_NEAR(plant.y(ps::kSpeed), 0.0, 1e-3);  // the brake stopped it
  }
}
