// The default chain on the Cortex-M4F: per sample, as the engine calls them (experiment.cpp's
// run_move: observer, identification, stop, brake monitor, drive), with the `paper` parameters
// and six replayed closed-loop runs (chain_inputs.inc, make_chain_inputs.py; the sixth creeps):
//   CurrentObserver::update                    (the angle, the measured current, last V)
//   identification front end                   (its tracking observer, the K_t·i and sgn ω
//                                               double-integral filters, DriveIdentifier::update)
//   DriveAwareStop::step                       (the drive's reference, integrator, current, d̂)
//   brake monitor                              (its safety observer + BrakeMonitor::update)
//   the drive's speed PI                       (DriveModel::drive_update: sim::SpeedDrive's law)
// Each call is counted exactly (firmware.hpp) and printed with its sample:
//   N call category ticks stack_bytes case k
// Also a minimal image for the sizes: this file is the default-chain image (its text/data/bss).
#include <cstdint>
#include <limits>

#include "firmware.hpp"
#include "predstop/brake_monitor.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/identification.hpp"
#include "predstop/observer.hpp"
// after the core: the generated configure functions name its parameter types
#include "chain_inputs.inc"

namespace {

using predstop_fw::begin_measure;
using predstop_fw::calibrate_counter;
using predstop_fw::Line;
using predstop_fw::measured_ticks;
using predstop_fw::report_call;
using predstop::Command;
using predstop::Estimate;
using predstop::Status;
using predstop::StopPhase;

enum ChainCall : std::uint32_t { kObserve = 0, kIdentify, kStop, kMonitor, kSpeedPi };
enum StopCategory : std::uint32_t {
  kBeyond = 0,  // driving, the command instant past the look-ahead's horizon
  kWithin,      // driving, the command instant inside the horizon (averaged)
  kFire,        // the sample that leaves Driving
  kAfter,       // scheduled, braking, stopped
  kIdle = 10,   // monitor: not armed
  kChecking,    // monitor: armed
  kFirstArmed,  // monitor: the first sample after arming
  kCall = 20,   // the other calls
};

struct Chain {
  predstop::CurrentObserver<float> observer;
  predstop::DriveAwareStop<float> stop;
  predstop::DriveModel<float> drive;  // the speed PI's law (drive_update)
  predstop::DriveState<float> drive_state;
  predstop::TrackingObserver<float> safety;
  predstop::BrakeMonitor<float> monitor;
  predstop::TrackingObserver<float> id_observer, torque_filter, sign_filter;
  predstop::DriveIdentifier<float> identifier;
  float torque_first = 0, torque_second = 0, torque_last = 0;  // ∫∫ K_t i (trapezoid)
  float sign_first = 0, sign_second = 0, sign_last = 0;        // ∫∫ sgn ω
};

Chain g_chain;  // .bss, as in a drive
int g_failures = 0;

// One noinline function per measured call (the region is bl + call + return).
__attribute__((noinline)) Status call_observe(Chain& c, float t, float angle, float current,
                                              float volts) {
  return c.observer.update(t, angle, current, volts);
}
__attribute__((noinline)) void call_identify(Chain& c, float t, float angle, bool flagged,
                                             float current, float direction) {
  c.id_observer.update(t, angle);
  const float ts = c.identifier.params().sample_period;
  const float kt = c.identifier.params().torque_constant;
  const float torque = kt * current;
  const float t_before = c.torque_first;
  c.torque_first += 0.5f * ts * (torque + c.torque_last);
  c.torque_second += 0.5f * ts * (c.torque_first + t_before);
  c.torque_last = torque;
  const float s_before = c.sign_first;
  c.sign_first += 0.5f * ts * (direction + c.sign_last);
  c.sign_second += 0.5f * ts * (c.sign_first + s_before);
  c.sign_last = direction;
  c.torque_filter.update(t, c.torque_second);
  c.sign_filter.update(t, c.sign_second);
  predstop::DriveSample<float> sample;
  sample.estimate = c.id_observer.estimate();
  sample.current = c.torque_filter.estimate().acceleration / kt;
  sample.sign_regressor = c.sign_filter.estimate().acceleration;
  sample.flags = c.id_observer.faulted() || flagged ? 1 : 0;
  if (sample.sign_regressor * direction >= 0.3f) (void)c.identifier.update(sample);
}
__attribute__((noinline)) Command<float> call_stop(Chain& c, const Estimate<float>& e,
                                                   const predstop::DriveSignals<float>& s) {
  return c.stop.step(e, s);
}
__attribute__((noinline)) Status call_monitor(Chain& c, float t, float angle) {
  (void)c.safety.update(t, angle);
  Estimate<float> est = c.safety.estimate();
  if (c.safety.faulted()) est.speed = std::numeric_limits<float>::quiet_NaN();
  return c.monitor.update(est).status;
}
__attribute__((noinline)) float call_speed_pi(Chain& c, float speed) {
  c.drive_state.speed = speed;
  return c.drive.drive_update(c.drive_state);
}

using Configure = void (*)(predstop::DriveAwareStopParams<float>&,
                           predstop::CurrentObserverParams<float>&,
                           predstop::BrakeMonitorParams<float>&,
                           predstop::TrackingObserverParams<float>&,
                           predstop::TrackingObserverParams<float>&,
                           predstop::DriveIdentifierParams<float>&);

void run_case(std::uint32_t id, Configure configure, const std::uint32_t* data, int samples) {
  Chain& c = g_chain;
  predstop::DriveAwareStopParams<float> d;
  predstop::CurrentObserverParams<float> o;
  predstop::BrakeMonitorParams<float> m;
  predstop::TrackingObserverParams<float> safety, id_obs;
  predstop::DriveIdentifierParams<float> ip;
  configure(d, o, m, safety, id_obs, ip);
  if (c.observer.configure(o) != Status::Ok) ++g_failures;
  if (c.stop.configure(d) != Status::Ok) ++g_failures;
  if (c.drive.configure(predstop::drive_model_of(d)) != Status::Ok) ++g_failures;
  if (c.safety.configure(safety) != Status::Ok) ++g_failures;
  if (c.monitor.configure(m) != Status::Ok) ++g_failures;
  predstop::TrackingObserverParams<float> linear = id_obs;
  linear.outlier_gate = 0.0f;
  if (c.id_observer.configure(id_obs) != Status::Ok || c.torque_filter.configure(linear) != Status::Ok ||
      c.sign_filter.configure(linear) != Status::Ok || c.identifier.configure(ip) != Status::Ok)
    ++g_failures;
  c.drive_state = predstop::DriveState<float>{};
  c.torque_first = c.torque_second = c.torque_last = 0;
  c.sign_first = c.sign_second = c.sign_last = 0;
  const float direction = d.drive.cruise_speed > 0 ? 1.0f : -1.0f;
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float td = d.stop.dead_time;
  float volts = nan;  // the bridge's voltage since the last sample (NaN: off)
  bool latched = false, armed = false, first_armed = false, creeping = false;
  float actuation = 0;
  const float horizon = d.horizon + td + 2.0f * d.stop.sample_period;
  for (int k = 0; k < samples; ++k) {
    const auto [t, angle, current, flags] = predstop_fw::replayed(data, k);

    begin_measure();
    (void)call_observe(c, t, angle, current, volts);
    report_call(kObserve, kCall, measured_ticks(), id, k);
    const Estimate<float> est = c.observer.estimate();

    if (!latched) {
      begin_measure();
      call_identify(c, t, angle, flags != 0.0f, current, direction);
      report_call(kIdentify, kCall, measured_ticks(), id, k);
    }

    const predstop::DriveSignals<float> sig{c.drive_state.reference, c.drive_state.integral,
                                            current, c.observer.disturbance()};
    const StopPhase before = c.stop.phase();
    begin_measure();
    const Command<float> cmd = call_stop(c, est, sig);
    const std::uint32_t stop_ticks = measured_ticks();
    std::uint32_t category = kAfter;
    if (before == StopPhase::Driving) {
      if (c.stop.phase() != StopPhase::Driving) {
        category = kFire;
      } else {
        const float ahead = predstop::elapsed<float>(cmd.fire_time, est.time);
        category = ahead <= horizon ? kWithin : kBeyond;
      }
    }
    report_call(kStop, category, stop_ticks, id, k);
    if (!latched && !creeping && cmd.kind == predstop::CommandKind::SpeedReference) {
      // The creep's drop (creep_approach.hpp): the drive heads for ω_c at a_c with the inertia
      // feed-forward, as DriveAwareStop predicts it.
      c.drive.set_heading(direction * d.stop.creep_speed, d.stop.creep_deceleration,
                          c.drive.inertia_feed_forward());
      creeping = true;
    }
    if (!latched && cmd.kind != predstop::CommandKind::Drive &&
        cmd.kind != predstop::CommandKind::SpeedReference) {
      latched = true;
      actuation = predstop::elapsed<float>(cmd.fire_time, est.time) + td + t;
    }
    if (latched && !armed && t >= actuation) {
      c.monitor.arm(actuation);
      armed = first_armed = true;
    }

    begin_measure();
    (void)call_monitor(c, t, angle);
    report_call(kMonitor, first_armed ? kFirstArmed : (armed ? kChecking : kIdle), measured_ticks(),
           id, k);
    first_armed = false;

    if (!latched) {
      float speed = est.speed;
      asm volatile("" : "+t"(speed));
      begin_measure();
      volts = call_speed_pi(c, speed);
      report_call(kSpeedPi, kCall, measured_ticks(), id, k);
    } else {
      volts = nan;
    }
  }
  if (!latched) ++g_failures;  // every replayed move fires
}

}  // namespace

int main() {
  predstop_fw::start_counter();
  calibrate_counter();
  using namespace chain_inputs;
  run_case(0, configure_paper, k_paper, kSamples_paper);
  run_case(1, configure_fast_long, k_fast_long, kSamples_fast_long);
  run_case(2, configure_slow, k_slow, kSamples_slow);
  run_case(3, configure_short_in_ramp, k_short_in_ramp, kSamples_short_in_ramp);
  run_case(4, configure_reverse, k_reverse, kSamples_reverse);
  run_case(5, configure_creep, k_creep, kSamples_creep);
  Line().tag('H').u(predstop_fw::stack_high_water()).send();
  predstop_fw::write(g_failures == 0 ? "done\n" : "chain failed\n");
  return g_failures == 0 ? 0 : 1;
}
