// The braking learner on the target: BrakingLearner<float, kCapacity> fed synthetic stops (the
// learner's own lagged-brake model with a per-stop scatter of a, τ_d and τ_b, 0.05° angle noise
// and 12-bit quantization, 1 kHz), 30–400 °/s in both directions, one glitch stop and stops with
// an observed dead time; each finish_stop() measured like the benchmark's calls (instructions,
// painted stack). The image links the learner and the cut-off detector alone, so that its text
// and bss are theirs.
// Beside each stop with an observed dead time, the bridge's cut-off detector (BridgeCutoff<float>,
// which a drive runs on every sample after a command) on that stop's synthetic motor current:
// 0.1 A driven until the cut at t_c + τ_d, then its L/R decay, 5 mA noise of its own stream,
// 12-bit quantization; each update() measured.
//
// Output lines:
//   L stop samples iterations status ticks stack_bytes   one finish_stop()
//   C stop detected ticks stack_bytes                    one BridgeCutoff::update()
//   K instructions ticks                                 counter calibration block
//   B bss_bytes_of_the_learner                           sizeof the learner object
#include <cmath>
#include <cstdint>

#include "firmware.hpp"
#include "predstop/adaptation.hpp"
#include "predstop/bridge_cutoff.hpp"

namespace {

using predstop_fw::begin_measure;
using predstop_fw::calibrate_counter;
using predstop_fw::Line;
using predstop_fw::measured_stack;
using predstop_fw::measured_ticks;

// 256 samples: the longest stop here (400 °/s, a = 38 rad/s²) lasts 20 ms + 190 ms, plus rest.
constexpr int kCapacity = 256;
using Learner = predstop::BrakingLearner<float, kCapacity>;

Learner g_learner;  // static: in .bss, as in a drive

struct Lcg {  // deterministic noise without libc's rand
  std::uint32_t state = 12345u;
  float uniform() noexcept {
    state = state * 1664525u + 1013904223u;
    return static_cast<float>(state >> 8) * (1.0f / 16777216.0f);
  }
  float normal() noexcept {  // Irwin–Hall(12) − 6: unit variance, bounded at ±6
    float s = 0.0f;
    for (int k = 0; k < 12; ++k) s += uniform();
    return s - 6.0f;
  }
};
Lcg g_rng;
Lcg g_current_noise{777u};  // the cut-off's current: its own stream, the stops' draws unchanged
predstop::BridgeCutoff<float> g_cutoff;

// The measured region is exactly bl + finish_stop + return.
__attribute__((noinline)) predstop::Status call_finish_stop(Learner& l, float rest) {
  return l.finish_stop(rest);
}
__attribute__((noinline)) void call_cutoff_update(predstop::BridgeCutoff<float>& c, float t,
                                                   float current) {
  c.update(predstop::Time<float>(t), current);
}

// The cut-off detector over the stop's current, from 10 samples before the command until it is
// confirmed or 40 samples after the cut (the engine's call order: every sample after the command).
void measure_cutoff(float t0, float td, std::uint32_t id) {
  g_cutoff.arm(predstop::Time<float>(t0));
  const float cut = t0 + td;
  const float q = 5.0f / 4096.0f;  // ±2.5 A, 12 bit
  const int last = static_cast<int>(cut * 1000.0f) + 40;
  for (int k = -10; k <= last && !g_cutoff.detected(); ++k) {
    const float t = 1e-3f * static_cast<float>(k);
    const float i = t < cut ? 0.1f : 0.1f * std::exp(-(t - cut) / 2.5e-4f);
    const float measured = std::round((i + 5e-4f + 5e-3f * g_current_noise.normal()) / q) * q;
    begin_measure();
    call_cutoff_update(g_cutoff, t, measured);
    const std::uint32_t ticks = measured_ticks();
    const std::uint32_t stack = measured_stack();
    Line().tag('C').u(id).u(g_cutoff.detected() ? 1u : 0u).u(ticks).u(stack).send();
  }
}

__attribute__((noinline)) bool configure_learner() {
  predstop::BrakingLearnerParams<float> p;
  p.prior = predstop::BrakingModel<float>{44.0f, 0.02f, 0.005f};
  p.settle_prior_std = 2e-4f;
  p.viscous_rate = 0.1f;
  p.angle_noise_std = 8.7e-4f;
  return g_learner.configure(p) == predstop::Status::Ok;
}

struct StopCase {
  float speed;      // at the command, signed [rad/s]
  float dead_time;  // the stop's own τ_d [s]
  bool observe;     // the bridge cut-off dates the dead time
  bool glitch;      // the brake grabs 8 ms late and 20 % weak
};

// One stop: samples from the command until 40 samples after rest, into the learner.
void feed(const StopCase& c, std::uint32_t id) {
  const float dir = c.speed < 0.0f ? -1.0f : 1.0f;
  const float w0 = std::fabs(c.speed);
  const float share = 0.9f;
  float a = 40.0f * (1.0f + 0.03f * g_rng.normal());
  float td = c.dead_time + 5e-4f * g_rng.normal();
  const float tb = 0.005f + 5e-4f * g_rng.normal();
  if (c.glitch) {
    a *= 0.8f;
    td += 0.008f;
  }
  const float us = predstop::brake_transient_stop_time(w0, share * a, a, tb);
  const float t0 = 0.37e-3f;  // the command between two samples
  const float angle0 = 1.0f;
  (void)g_learner.begin_stop(predstop::Time<float>(t0), angle0, c.speed);
  if (c.observe) {
    (void)g_learner.observe_dead_time(td, 1e-4f);
    measure_cutoff(t0, td, id);
  }
  const float lsb = 6.2831853f / 4096.0f;
  const int n = static_cast<int>((td + us) * 1000.0f) + 40;
  float rest = angle0;
  for (int k = 1; k <= n && k <= kCapacity; ++k) {
    const float t = 1e-3f * static_cast<float>(k);
    const float travel = Learner::travel(t - t0, a, td, tb, w0, share, us, 0.0f, 0.0f, 0.1f);
    rest = angle0 + dir * travel;
    const float measured = std::round((rest + 8.7e-4f * g_rng.normal()) / lsb) * lsb;
    (void)g_learner.add_sample(predstop::Time<float>(t), measured);
  }
  begin_measure();
  const predstop::Status s = call_finish_stop(g_learner, rest);
  const std::uint32_t ticks = measured_ticks();
  const std::uint32_t stack = measured_stack();
  Line()
      .tag('L').u(id).u(static_cast<std::uint32_t>(g_learner.last_fit().samples))
      .u(static_cast<std::uint32_t>(g_learner.last_fit().iterations))
      .u(static_cast<std::uint32_t>(s)).u(ticks).u(stack)
      .send();
}

}  // namespace

int main() {
  predstop_fw::start_counter();
  calibrate_counter();
  if (!configure_learner() || g_cutoff.configure(predstop::BridgeCutoffParams<float>{}) !=
                                   predstop::Status::Ok) {
    predstop_fw::write("configure failed\n");
    return 1;
  }
  Line().tag('B').u(static_cast<std::uint32_t>(sizeof(Learner))).send();
  constexpr float kDeg = 0.017453293f;
  const StopCase cases[] = {
      {137.5f * kDeg, 0.02f, false, false},  {-137.5f * kDeg, 0.02f, false, false},
      {30.0f * kDeg, 0.02f, false, false},   {-60.0f * kDeg, 0.02f, false, false},
      {250.0f * kDeg, 0.02f, false, false},  {-400.0f * kDeg, 0.02f, false, false},
      {400.0f * kDeg, 0.02f, true, false},   {-200.0f * kDeg, 0.02f, true, false},
      {137.5f * kDeg, 0.02f, false, true},   {-137.5f * kDeg, 0.02f, false, true},
      {90.0f * kDeg, 0.02f, true, false},    {-320.0f * kDeg, 0.02f, false, false},
  };
  std::uint32_t id = 0;
  for (int round = 0; round < 2; ++round)
    for (const StopCase& c : cases) feed(c, id++);
  predstop_fw::write("done\n");
  return 0;
}
