// The blend landing on the Cortex-M4F (predictive mode "blend"): what it adds to a drive's chain,
// in the engine's order (sim::BlendTrim), on six replayed closed-loop blend runs
// (blend_inputs.inc, make_blend_inputs.py):
//   the landing's CurrentObserver::update     every sample of the move: the angle, the measured
//                                             current less the landing model's brake
//                                             (T_b(t)/K_t along the motion, eq. 12)
//   BlendLanding::step                        from the brake's actuation until rest: the motor's
//                                             trim (TorqueReference), no trim yet (Brake), or
//                                             at rest (Hold)
// Each call is counted exactly (firmware.hpp) and printed with its sample:
//   N call category ticks stack_bytes case k
// and each case's outcome: E case trimmed_samples engaged held.
#include <cstdint>
#include <limits>

#include "firmware.hpp"
#include "predstop/blend_landing.hpp"
#include "predstop/current_observer.hpp"

namespace {

// What the generated configure functions fill beside the two parameter sets.
struct Case {
  float torque_constant = 0, direction = 0, actuation_time = 0, brake_landing_std = 0;
  int actuation_sample = 0, samples = 0;
  bool engages = false;
};

}  // namespace

// after the core and Case: the generated configure functions name them
#include "blend_inputs.inc"

namespace {

using predstop::Command;
using predstop::CommandKind;
using predstop::Estimate;
using predstop::Status;
using predstop_fw::begin_measure;
using predstop_fw::calibrate_counter;
using predstop_fw::Line;
using predstop_fw::measured_ticks;
using predstop_fw::report_call;

enum BlendCall : std::uint32_t { kObserve = 0, kLanding };
enum BlendCategory : std::uint32_t {
  kBeforeActuation = 0,  // observer: driving, the brake not yet acting
  kAfterActuation,       // observer: from the actuation on
  kWaiting = 10,         // landing: Brake (the trim not engaged, the bridge off)
  kTrimming,             // landing: TorqueReference
  kHolding,              // landing: Hold (at rest)
};

struct Landing {
  predstop::CurrentObserver<float> observer;
  predstop::BlendLanding<float> landing;
  float torque_constant = 1;
};

Landing g_landing;  // .bss, as in a drive
int g_failures = 0;

// One noinline function per measured call (the region is bl + call + return), as BlendTrim.
__attribute__((noinline)) Status call_observe(Landing& l, float t, float angle, float current,
                                              float direction) {
  return l.observer.update(t, angle,
                           current - direction * l.landing.brake_torque_at(t) / l.torque_constant);
}
__attribute__((noinline)) Command<float> call_landing(Landing& l, bool flagged) {
  constexpr float kNaN = std::numeric_limits<float>::quiet_NaN();
  Estimate<float> est = l.observer.estimate();
  if (l.observer.faulted() || flagged) est.angle = est.speed = est.acceleration = kNaN;
  return l.landing.step(est, l.observer.faulted() ? kNaN : l.observer.disturbance());
}

using Configure = void (*)(predstop::BlendLandingParams<float>&,
                           predstop::CurrentObserverParams<float>&, Case&);

void run_case(std::uint32_t id, Configure configure, const std::uint32_t* data) {
  Landing& l = g_landing;
  predstop::BlendLandingParams<float> lp;
  predstop::CurrentObserverParams<float> op;
  Case c;
  configure(lp, op, c);
  if (l.observer.configure(op) != Status::Ok) ++g_failures;
  if (l.landing.configure(lp) != Status::Ok) ++g_failures;
  l.torque_constant = c.torque_constant;
  int trimmed = 0;
  bool held = false;
  for (int k = 0; k < c.samples; ++k) {
    const auto [t, angle, current, flags] = predstop_fw::replayed(data, k);
    if (k == c.actuation_sample) l.landing.start(c.actuation_time, c.direction, c.brake_landing_std);

    begin_measure();
    (void)call_observe(l, t, angle, current, c.direction);
    report_call(kObserve, k < c.actuation_sample ? kBeforeActuation : kAfterActuation, measured_ticks(),
           id, k);

    if (!l.landing.landing()) continue;  // the engine steps the trim only while it lands
    begin_measure();
    const Command<float> cmd = call_landing(l, flags != 0.0f);
    const std::uint32_t ticks = measured_ticks();
    std::uint32_t category = kWaiting;
    if (cmd.kind == CommandKind::TorqueReference) {
      category = kTrimming;
      ++trimmed;
    } else if (cmd.kind == CommandKind::Hold) {
      category = kHolding;
      held = true;
    }
    report_call(kLanding, category, ticks, id, k);
  }
  Line().tag('E').u(id).u(static_cast<std::uint32_t>(trimmed)).u(l.landing.engaged() ? 1u : 0u)
      .u(held ? 1u : 0u).send();
  // Every replayed landing ends at rest, and trims where the case says the trim engages.
  if (!held || (c.engages && trimmed == 0) || l.landing.faulted()) ++g_failures;
}

}  // namespace

int main() {
  predstop_fw::start_counter();
  calibrate_counter();
  using namespace blend_inputs;
  run_case(0, configure_paper, k_paper);
  run_case(1, configure_weak_brake, k_weak_brake);
  run_case(2, configure_strong_brake, k_strong_brake);
  run_case(3, configure_reverse_weak, k_reverse_weak);
  run_case(4, configure_weak_250hz, k_weak_250hz);
  run_case(5, configure_field, k_field);
  Line().tag('H').u(predstop_fw::stack_high_water()).send();
  predstop_fw::write(g_failures == 0 ? "done\n" : "blend failed\n");
  return g_failures == 0 ? 0 : 1;
}
