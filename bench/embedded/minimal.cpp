// The smallest image a drive would link: the magnet decoder, the tracking observer and the
// predictive stop in a sampling loop, on the same startup and linker script as the benchmark.
// Its size (text/data/bss) and its painted-stack high-water mark are the numbers a drive pays.
// The "sensor" is a rotating field vector (a constant-speed shaft, no trigonometric call),
// written to and read back from volatile registers like an ADC result; the command goes to a
// volatile "timer compare" register. Each class has noinline entry points so that analyze.py
// can attribute code to it through the call graph.
#include <cstdint>

#include "firmware.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/observer.hpp"
#include "predstop/predictive_stop.hpp"

namespace {

struct Sensor {  // stands in for the ADC result registers
  volatile float bx;
  volatile float by;
};
struct Timer {  // stands in for a one-shot timer's compare register
  volatile float compare;
  volatile std::uint32_t armed;
};
Sensor g_sensor;
Timer g_timer;

predstop::MagnetDecoder<float> g_decoder;
predstop::TrackingObserver<float> g_observer;
predstop::PredictiveStop<float> g_stop;

__attribute__((noinline)) bool configure_decoder() {
  predstop::MagnetDecoderParams<float> p;
  p.calibration.amplitude = 0.082f;  // B0 [T]
  return g_decoder.configure(p) == predstop::Status::Ok;
}
__attribute__((noinline)) bool configure_observer() {
  predstop::TrackingObserverParams<float> p;
  p.bandwidth = 100.0f;                // [rad/s]
  p.acceleration_filter_time = 0.1f;   // [s]
  p.latency = 1e-4f;                   // [s]
  return g_observer.configure(p) == predstop::Status::Ok;
}
__attribute__((noinline)) bool configure_stop() {
  predstop::PredictiveStopParams<float> p;  // the paper's drive (paper.hpp)
  p.target = 1.5707964f;         // 90° [rad]
  p.coulomb_torque = 2e-3f;      // [N·m]
  p.viscous_coefficient = 1e-5f; // [N·m·s/rad]
  p.brake_lag = 5e-3f;           // [s]
  p.rest_speed = 0.05f;          // [rad/s]
  p.fire_time_filter = 0.03f;    // [s]
  return g_stop.configure(p) == predstop::Status::Ok;
}

__attribute__((noinline)) predstop::MagnetReading<float> sample_decode() {
  return g_decoder.decode(g_sensor.bx, g_sensor.by);
}
__attribute__((noinline)) predstop::Estimate<float> sample_observe(float t, float angle) {
  g_observer.update(t, angle);
  return g_observer.estimate();
}
__attribute__((noinline)) predstop::Command<float> sample_stop(const predstop::Estimate<float>& e) {
  return g_stop.step(e);
}

}  // namespace

int main() {
  if (!configure_decoder() || !configure_observer() || !configure_stop()) return 1;
  // Shaft at 2.4 rad/s sampled at 1 kHz: rotate (c, s) by 2.4 mrad per sample.
  const float cr = 0.99999712f, sr = 2.3999977e-3f;  // cos, sin of 2.4e-3 rad
  float c = 1.0f, s = 0.0f;
  for (std::uint32_t k = 0; k < 1000 && g_timer.armed == 0; ++k) {
    g_sensor.bx = 0.082f * c;
    g_sensor.by = 0.082f * s;
    const float t = static_cast<float>(k) * 1e-3f;
    const predstop::MagnetReading<float> r = sample_decode();
    const predstop::Estimate<float> e = sample_observe(t, r.angle);
    const predstop::Command<float> cmd = sample_stop(e);
    if (cmd.kind == predstop::CommandKind::Brake) {
      // t < 1 s here: the instant as float seconds (a drive would compare ticks)
      g_timer.compare = static_cast<float>(cmd.fire_time.whole()) + cmd.fire_time.fraction();
      g_timer.armed = 1;
    }
    const float nc = c * cr - s * sr;
    s = s * cr + c * sr;
    c = nc;
  }
  char line[32] = "H ";
  char* end = predstop_fw::put_unsigned(line + 2, predstop_fw::stack_high_water());
  *end++ = g_timer.armed ? '\n' : '!';
  *end = '\0';
  predstop_fw::write(line);
  return g_timer.armed ? 0 : 2;
}
