// Embedded benchmark driver: feeds the shared input set (inputs.inc) through
// decoder → observer → predictive stop (and the Kalman observer and the PID on the recorded
// case), prints every output as float bit patterns, and — on the Cortex-M4F image — the exact
// instruction count and stack depth of every core call.
//
// Output lines (whitespace-separated, floats as 8 hex digits of their IEEE-754 bits):
//   D case k angle flags                      decoder reading
//   T case k status angle speed acceleration  tracking observer status and estimate
//   A case k status angle speed acceleration  Kalman observer status and estimate
//   S case k kind status phase t fire_time stop_angle overshoot   predictive stop command
//   P case k kind speed_reference             PID command
//   N call category ticks stack_bytes         (image only) one measured call
//   K instructions ticks                      (image only) counter calibration block
//   H stack_high_water_bytes                  (image only) whole-run painted-stack mark
#include <cstdint>
#include <cstring>
#include <limits>

#include "firmware.hpp"  // host_platform.hpp on the host

#include "inputs.inc"
#include "predstop/kalman_observer.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/observer.hpp"
#include "predstop/pid.hpp"
#include "predstop/predictive_stop.hpp"

namespace {

using predstop_fw::begin_measure;
using predstop_fw::calibrate_counter;
using predstop_fw::Line;
using predstop_fw::measured_ticks;
using predstop::Command;
using predstop::Estimate;
using predstop::Status;
using predstop::StopPhase;

float f32(std::uint32_t bits) noexcept {
  float x;
  std::memcpy(&x, &bits, sizeof x);
  return x;
}
//! An instant as float seconds (the replayed moves are seconds long: no resolution lost).
float seconds_f(const predstop::Time<float>& t) noexcept {
  return static_cast<float>(t.whole()) + t.fraction();
}

// --- measured calls -----------------------------------------------------------------------

enum Call : std::uint32_t { kDecode = 0, kTrack, kKalman, kStop, kPid };
enum Category : std::uint32_t {
  kGood = 0,       // decoder: good sample; observers: update
  kFlagged,        // decoder: flagged sample; observers: fault
  kDrive,          // stop: driving, ε = 0 (eq. 15)
  kDriveNewton,    // stop: driving, ε ≠ 0 (eq. 8–10 with ω(τ))
  kFire,           // stop: the sample that leaves Driving
  kBraking,        // stop: StopScheduled / Braking / Stopped
  kFault,          // stop: non-finite input or latched fault
};

//! Compute x into a register now, so that no argument work falls inside a measured region.
__attribute__((always_inline)) inline void pin(float& x) {
#if defined(__arm__)
  asm volatile("" : "+t"(x));
#else
  asm volatile("" : "+x"(x));
#endif
}

__attribute__((always_inline)) inline void end_measure(Call call, Category category) {
  const std::uint32_t ticks = measured_ticks();
  if constexpr (predstop_fw::kMeasures) {
    const std::uint32_t used = predstop_fw::measured_stack();  // before the line's buffer
    Line().tag('N').u(call).u(category).u(ticks).u(used).send();
  }
}

// One noinline function per core call: the measured region is exactly bl + call + return.
__attribute__((noinline)) predstop::MagnetReading<float> call_decode(
    predstop::MagnetDecoder<float>& d, float bx, float by) {
  return d.decode(bx, by);
}
__attribute__((noinline)) Status call_track(predstop::TrackingObserver<float>& o, float t,
                                            float angle) {
  return o.update(t, angle);
}
__attribute__((noinline)) Status call_kalman(predstop::KalmanObserver<float>& o, float t,
                                             float angle) {
  return o.update(t, angle);
}
__attribute__((noinline)) Command<float> call_stop(predstop::PredictiveStop<float>& s,
                                                   const Estimate<float>& e) {
  return s.step(e);
}
__attribute__((noinline)) Command<float> call_pid(predstop::Pid<float>& p,
                                                  const Estimate<float>& e) {
  return p.step(e);
}

// --- configuration from inputs.inc ----------------------------------------------------------

predstop::MagnetDecoderParams<float> decoder_params() {
  predstop::MagnetDecoderParams<float> p;
  auto& c = p.calibration;
  c.offset_x = f32(inputs::kCalOffsetX);
  c.offset_y = f32(inputs::kCalOffsetY);
  c.amplitude = f32(inputs::kCalAmplitude);
  c.gain_ratio = f32(inputs::kCalGainRatio);
  c.phase = f32(inputs::kCalPhase);
  c.angle_offset = f32(inputs::kCalAngleOffset);
  for (std::size_t k = 0; k < predstop::kMaxHarmonic; ++k) {
    c.harmonic_cos[k] = f32(inputs::kCalHarmonicCos[k]);
    c.harmonic_sin[k] = f32(inputs::kCalHarmonicSin[k]);
  }
  return p;
}

predstop::TrackingObserverParams<float> observer_params() {
  predstop::TrackingObserverParams<float> p;
  p.bandwidth = f32(inputs::kBandwidth);
  p.sample_period = f32(inputs::kSamplePeriod);
  p.latency = f32(inputs::kLatency);
  p.acceleration_filter_time = f32(inputs::kAccelerationFilter);
  return p;
}

predstop::KalmanObserverParams<float> kalman_params() {
  predstop::KalmanObserverParams<float> p;
  p.process_noise = f32(inputs::kProcessNoise);
  p.measurement_noise = f32(inputs::kMeasurementNoise);
  p.latency = f32(inputs::kLatency);
  p.initial_speed_std = f32(inputs::kInitialSpeedStd);
  p.initial_acceleration_std = f32(inputs::kInitialAccelerationStd);
  return p;
}

predstop::PredictiveStopParams<float> stop_params(bool use_acceleration, bool filter) {
  predstop::PredictiveStopParams<float> p;
  p.target = f32(inputs::kTarget);
  p.inertia = f32(inputs::kInertia);
  p.brake_torque = f32(inputs::kBrakeTorque);
  p.coulomb_torque = f32(inputs::kCoulombTorque);
  p.viscous_coefficient = f32(inputs::kViscous);
  p.load_torque = f32(inputs::kLoadTorque);
  p.dead_time = f32(inputs::kDeadTime);
  p.brake_lag = f32(inputs::kBrakeLag);
  p.sample_period = f32(inputs::kSamplePeriod);
  p.rest_speed = f32(inputs::kRestSpeed);
  p.fire_time_filter = filter ? f32(inputs::kFireTimeFilter) : 0.0f;
  p.use_acceleration = use_acceleration;
  return p;
}

predstop::PidParams<float> pid_params() {
  predstop::PidParams<float> p;
  p.target = f32(inputs::kTarget);
  p.sample_period = f32(inputs::kSamplePeriod);
  return p;
}

int g_failures = 0;
void require(bool ok) {
  if (!ok) ++g_failures;
}

// --- one sample through the chain -----------------------------------------------------------

struct Chain {
  predstop::MagnetDecoder<float> decoder;
  predstop::TrackingObserver<float> observer;
  predstop::PredictiveStop<float> stop;
  predstop::KalmanObserver<float> kalman;
  predstop::Pid<float> pid;
  bool with_kalman_and_pid = false;
};

Category stop_category(StopPhase before, StopPhase after, const Estimate<float>& est,
                       bool use_acceleration) {
  if (before == StopPhase::Fault || after == StopPhase::Fault) return kFault;
  if (before != StopPhase::Driving) return kBraking;
  if (after != StopPhase::Driving) return kFire;
  return use_acceleration && est.acceleration != 0.0f ? kDriveNewton : kDrive;
}

void stop_sample(std::uint32_t id, int k, predstop::PredictiveStop<float>& stop,
                 const Estimate<float>& est) {
  const StopPhase before = stop.phase();
  begin_measure();
  const Command<float> cmd = call_stop(stop, est);
  end_measure(kStop, stop_category(before, stop.phase(), est, stop.params().use_acceleration));
  Line()
      .tag('S').u(id).u(static_cast<std::uint32_t>(k))
      .u(static_cast<std::uint32_t>(cmd.kind)).u(static_cast<std::uint32_t>(cmd.status))
      .u(static_cast<std::uint32_t>(stop.phase()))
      .f(seconds_f(est.time)).f(seconds_f(cmd.fire_time))
      .f(cmd.predicted_stop_angle).f(cmd.predicted_overshoot)
      .send();
}

void chain_sample(std::uint32_t id, int k, Chain& c, float t, float bx, float by) {
  pin(t);
  pin(bx);
  pin(by);
  begin_measure();
  const predstop::MagnetReading<float> r = call_decode(c.decoder, bx, by);
  end_measure(kDecode, r.ok() ? kGood : kFlagged);
  Line().tag('D').u(id).u(static_cast<std::uint32_t>(k)).f(r.angle).u(r.flags).send();

  // A flagged reading holds the last good angle; the drive feeds the observer only good ones.
  float angle = r.ok() ? r.angle : std::numeric_limits<float>::quiet_NaN();
  pin(angle);
  begin_measure();
  const Status ts = call_track(c.observer, t, angle);
  end_measure(kTrack, ts == Status::Fault ? kFlagged : kGood);
  const Estimate<float> est = c.observer.estimate();
  Line().tag('T').u(id).u(static_cast<std::uint32_t>(k)).u(static_cast<std::uint32_t>(ts))
      .f(est.angle).f(est.speed).f(est.acceleration).send();

  if (c.with_kalman_and_pid) {
    begin_measure();
    const Status ks = call_kalman(c.kalman, t, angle);
    end_measure(kKalman, ks == Status::Fault ? kFlagged : kGood);
    const Estimate<float> ke = c.kalman.estimate();
    Line().tag('A').u(id).u(static_cast<std::uint32_t>(k)).u(static_cast<std::uint32_t>(ks))
        .f(ke.angle).f(ke.speed).f(ke.acceleration).send();
  }

  // A faulted observer's estimate is its last finite one: the drive passes NaN to the stop so
  // that it latches its fault and brakes (the same contract as a NaN measurement).
  Estimate<float> to_stop = est;
  if (ts == Status::Fault) to_stop.angle = std::numeric_limits<float>::quiet_NaN();
  stop_sample(id, k, c.stop, to_stop);

  if (c.with_kalman_and_pid) {
    begin_measure();
    const Command<float> pc = call_pid(c.pid, est);
    end_measure(kPid, pc.status == Status::Ok ? kGood : kFlagged);
    Line().tag('P').u(id).u(static_cast<std::uint32_t>(k))
        .u(static_cast<std::uint32_t>(pc.kind)).f(pc.speed_reference).send();
  }
}

void configure(Chain& c, bool use_acceleration, bool filter) {
  require(c.decoder.configure(decoder_params()) == Status::Ok);
  require(c.observer.configure(observer_params()) == Status::Ok);
  require(c.stop.configure(stop_params(use_acceleration, filter)) == Status::Ok);
  require(c.kalman.configure(kalman_params()) == Status::Ok);
  require(c.pid.configure(pid_params()) == Status::Ok);
}

// Case 0: the paper's recorded field, paper parameters (as the scenario sets use_acceleration).
void run_recorded(Chain& c) {
  configure(c, inputs::kPaperUsesAcceleration, true);
  c.with_kalman_and_pid = true;
  const float ts = f32(inputs::kSamplePeriod);
  for (int k = 0; k < inputs::kRecordedSamples; ++k) {
    chain_sample(0, k, c, static_cast<float>(k) * ts, f32(inputs::kRecordedField[2 * k]),
                 f32(inputs::kRecordedField[2 * k + 1]));
  }
}

// Case 1: the synthetic field, the stop predicting with ε̂ (Newton on every driving sample).
void run_synthetic(Chain& c) {
  configure(c, true, true);
  c.with_kalman_and_pid = false;
  const float ts = f32(inputs::kSamplePeriod);
  for (int k = 0; k < inputs::kSyntheticSamples; ++k) {
    chain_sample(1, k, c, static_cast<float>(k) * ts, f32(inputs::kSyntheticField[2 * k]),
                 f32(inputs::kSyntheticField[2 * k + 1]));
  }
}

// Case 2: estimates straight into the stop, ε ≠ 0 up to ±20 rad/s², each from Driving.
void run_newton(predstop::PredictiveStop<float>& stop) {
  require(stop.configure(stop_params(true, false)) == Status::Ok);
  for (int k = 0; k < inputs::kNewtonStates; ++k) {
    const std::uint32_t* s = &inputs::kNewtonState[4 * k];
    stop.reset();
    stop_sample(2, k, stop, Estimate<float>{f32(s[0]), f32(s[1]), f32(s[2]), f32(s[3])});
  }
}

// Case 3: faults: NaN/Inf/lost/saturated field, then NaN into the observer and the stop.
void run_faults(Chain& c) {
  configure(c, true, false);
  c.with_kalman_and_pid = false;
  const float ts = f32(inputs::kSamplePeriod);
  const float nan = std::numeric_limits<float>::quiet_NaN();
  const float inf = std::numeric_limits<float>::infinity();
  for (int k = 0; k < 60; ++k) {
    float bx = f32(inputs::kRecordedField[2 * (300 + k)]);
    float by = f32(inputs::kRecordedField[2 * (300 + k) + 1]);
    if (k == 20) bx = nan;
    if (k == 21) by = inf;
    if (k == 22) bx = by = 0.0f;          // magnet lost: FieldLow
    if (k == 23) bx = 10.0f * bx;         // saturating: FieldHigh
    if (k >= 40) by = nan;                // the sensor dies: the chain latches its faults
    chain_sample(3, k, c, static_cast<float>(300 + k) * ts, bx, by);
  }
}

}  // namespace

int main() {
  predstop_fw::start_counter();
  calibrate_counter();
  static Chain chain;  // static: the objects live in .bss, as in a drive
  run_recorded(chain);
  run_synthetic(chain);
  run_newton(chain.stop);
  run_faults(chain);
  if constexpr (predstop_fw::kMeasures) Line().tag('H').u(predstop_fw::stack_high_water()).send();
  predstop_fw::write(g_failures == 0 ? "done\n" : "configure failed\n");
  return g_failures == 0 ? 0 : 1;
}
