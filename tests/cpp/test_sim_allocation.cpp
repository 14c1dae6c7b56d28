// "Allocation at setup only": every heap allocation of a run — C++ and SUNDIALS (C malloc)
// alike — happens before the sampled loop, so their number does not grow with the run's length.
// glibc lets an executable replace malloc/calloc/realloc; the replacements count and forward.
#include <gtest/gtest.h>

#include <cmath>
#include <cstddef>

#include "predstop/sim/experiment.hpp"
#include "predstop/sim/open_loop.hpp"

extern "C" {
void* __libc_malloc(std::size_t size);
void* __libc_calloc(std::size_t n, std::size_t size);
void* __libc_realloc(void* p, std::size_t size);

namespace {
bool g_counting = false;
long g_allocations = 0;
}  // namespace

void* malloc(std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_malloc(size);
}
void* calloc(std::size_t n, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_calloc(n, size);
}
void* realloc(void* p, std::size_t size) {
  if (g_counting) ++g_allocations;
  return __libc_realloc(p, size);
}
}

namespace ps = predstop::sim;

namespace {

long allocations_of_a_run(ps::ControllerKind kind, double duration_s,
                          ps::SensorModel model = ps::SensorModel::Ideal,
                          ps::ObserverKind observer = ps::ObserverKind::Tracking) {
  ps::ExperimentConfig c;
  c.controller = kind;
  c.observer_kind = observer;
  c.simulation.duration_s = duration_s;
  c.sensor.model = model;
  ps::MagnetSensorParams& m = c.sensor.magnet;
  m.offset_x_rel = 0.01;
  m.skew_s = 5e-5;
  m.calibration_source = ps::CalibrationSource::Fit;  // the fit allocates at construction
  for (int i = 0; i < 90; ++i) {
    const double a = 6.283185307179586 * i / 90.0;
    m.table_angle_rad.push_back(a);
    m.table_bx_t.push_back(0.08 * std::cos(a));
    m.table_by_t.push_back(0.08 * std::sin(a));
  }
  ps::Experiment e(c);
  g_allocations = 0;
  g_counting = true;
  const ps::Result r = e.run();
  g_counting = false;
  EXPECT_EQ(r.t_s.size(), static_cast<std::size_t>(duration_s * 1000.0 + 0.5) + 1);
  return g_allocations;
}

}  // namespace

TEST(Allocation, TheCounterSeesAllocations) {
  g_allocations = 0;
  g_counting = true;
  const ps::Experiment e{ps::ExperimentConfig{}};  // allocates CVODE memory, buffers
  g_counting = false;
  EXPECT_GT(g_allocations, 5);
}

TEST(Allocation, RunAllocatesOnlyAtSetup) {
  for (const ps::ControllerKind kind :
       {ps::ControllerKind::Predictive, ps::ControllerKind::Pid, ps::ControllerKind::Ramp}) {
    // Both runs end before the stop, so they take the same path apart from their length.
    const long short_run = allocations_of_a_run(kind, 0.2);
    const long long_run = allocations_of_a_run(kind, 0.6);
    EXPECT_EQ(short_run, long_run);
    EXPECT_EQ(short_run, 16);  // the result's 15 buffers and its list of moves, nothing else
  }
}

// A sequence allocates its buffers once, for all its moves: no allocation between moves.
TEST(Allocation, MoveSequenceAllocatesOnlyAtSetup) {
  for (const ps::AdaptationKind kind : {ps::AdaptationKind::Off, ps::AdaptationKind::Braking}) {
    ps::ExperimentConfig c;
    c.sequence.moves = 3;
    c.adaptation.kind = kind;
    c.simulation.duration_s = 2.0;
    ps::Experiment e(c);
    g_allocations = 0;
    g_counting = true;
    const ps::Result r = e.run();
    g_counting = false;
    EXPECT_EQ(r.moves.size(), 3u);
    EXPECT_EQ(g_allocations, 16);
  }
}

// Per-stop actuation scatter (each stop's draw, its lag set on the plant) allocates nothing.
TEST(Allocation, ActuationScatterAllocatesOnlyAtSetup) {
  ps::ExperimentConfig c;
  c.sequence.moves = 3;
  c.adaptation.kind = ps::AdaptationKind::Off;
  c.simulation.duration_s = 2.0;
  c.actuation_scatter.dead_time_std_s = 5e-4;
  c.actuation_scatter.brake_lag_std_s = 5e-4;
  c.actuation_scatter.brake_torque_std = 0.03;
  c.actuation_scatter.brake_asymmetry = 0.05;
  c.actuation_scatter.thermal_capacity_j_per_k = 1e-3;
  c.actuation_scatter.torque_per_kelvin = 1e-3;
  ps::Experiment e(c);
  g_allocations = 0;
  g_counting = true;
  const ps::Result r = e.run();
  g_counting = false;
  EXPECT_EQ(r.moves.size(), 3u);
  EXPECT_NE(r.moves[1].actuation.brake_lag_s, c.plant.brake_lag_s);
  EXPECT_EQ(g_allocations, 16);  // as the sequence without scatter
}

// The magnet path (field model, skew, ADC, decoder) does not allocate per sample either.
TEST(Allocation, MagnetPathAllocatesOnlyAtSetup) {
  for (const ps::SensorModel model : {ps::SensorModel::Harmonic, ps::SensorModel::Table}) {
    const long short_run = allocations_of_a_run(ps::ControllerKind::Predictive, 0.2, model);
    const long long_run = allocations_of_a_run(ps::ControllerKind::Predictive, 0.6, model);
    EXPECT_EQ(short_run, long_run);
    EXPECT_EQ(short_run, 16);
  }
}

// Nor does the Kalman observer.
TEST(Allocation, KalmanObserverAllocatesOnlyAtSetup) {
  for (const ps::ControllerKind kind : {ps::ControllerKind::Predictive, ps::ControllerKind::Ramp}) {
    const long short_run =
        allocations_of_a_run(kind, 0.2, ps::SensorModel::Ideal, ps::ObserverKind::Kalman);
    const long long_run =
        allocations_of_a_run(kind, 0.6, ps::SensorModel::Ideal, ps::ObserverKind::Kalman);
    EXPECT_EQ(short_run, long_run);
    EXPECT_EQ(short_run, 16);
  }
}

TEST(Allocation, IntegratorStepsDoNotAllocate) {
  ps::PlantIntegrator plant(ps::PlantParams{}, ps::IntegratorOptions{});
  plant.reset(ps::PlantState{});
  g_allocations = 0;
  g_counting = true;
  for (int k = 1; k <= 500; ++k) {
    plant.set_voltage(k % 2 == 0 ? 1.0 : 0.8);
    plant.advance_to(1e-3 * k);
  }
  plant.disable_drive();
  plant.set_brake_command(0.02);
  plant.advance_to(1.0);
  g_counting = false;
  EXPECT_EQ(g_allocations, 0);
}
