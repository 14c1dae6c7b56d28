// A drive integration of the predstop core (drive_loop.hpp) against a simulated shaft, one
// source for the host and for the Cortex-M4F image (bench/embedded builds it for QEMU's
// mps2-an386; tests/cpp builds it for the host). The shaft starts from rest at 25 rad/s² to
// 2.4 rad/s, a 1 kHz interrupt samples a two-channel magnet field, and the one-shot timer fires
// between samples; the brake acts after a 20 ms dead time with (T_b + T_c)/J = 44 rad/s².
// Prints the fire instant and the rest angle; exits 0 when the shaft rests within 0.05° of
// the 90° target, the brake fired from the timer and no fault was latched.
#include <cstdint>

#include "drive_loop.hpp"

#if defined(__arm__)
#include "firmware.hpp"  // bench/embedded: semihosting output on the QEMU board
namespace {
void print(const char* s) { predstop_fw::write(s); }
}  // namespace
#else
#include <cstdio>
namespace {
void print(const char* s) { std::fputs(s, stdout); }
}  // namespace
#endif

namespace {

constexpr float kTs = 1e-3f;            // sample period [s]
constexpr float kTarget = 1.5707964f;   // θ_ref = 90° [rad]
constexpr float kDeadTime = 0.02f;      // command → brake [s]
constexpr float kBrakeDecel = 44.0f;    // (T_b + T_c)/J = (0.02 + 0.002)/5e-4 [rad/s²]
constexpr float kCruise = 2.4f;         // [rad/s]
constexpr float kStartAccel = 25.0f;    // [rad/s²]
constexpr float kB0 = 0.082f;           // field amplitude [T]

//! The simulated shaft: constant-acceleration pieces, exact between events.
struct Shaft {
  float angle = 0;  // θ [rad]
  float speed = 0;  // ω [rad/s]
  float brake_at = -1;  // instant the brake torque acts [s] (< 0: not yet)

  float acceleration(float t) const {
    if (brake_at >= 0 && t >= brake_at) return speed > 0 ? -kBrakeDecel : 0.0f;
    return speed < kCruise ? kStartAccel : 0.0f;
  }
  //! Advance from t0 to t1 with the acceleration of t0 (callers split at every event).
  void advance(float t0, float t1) {
    float dt = t1 - t0;
    const float a = acceleration(t0);
    if (a > 0 && speed + a * dt > kCruise) {  // reaches cruise inside the step
      const float ta = (kCruise - speed) / a;
      angle += speed * ta + 0.5f * a * ta * ta;
      speed = kCruise;
      dt -= ta;
      angle += speed * dt;
      return;
    }
    if (a < 0 && speed + a * dt < 0) dt = -speed / a;  // comes to rest inside the step
    angle += speed * dt + 0.5f * a * dt * dt;
    speed += a * dt;
    if (a < 0 && speed < 0) speed = 0;
  }
};

struct SimTimer {  // the drive's one-shot timer
  float now = 0;   // the simulation's clock at the current sample [s]
  float at = -1;   // armed instant [s] (< 0: idle)
  void arm(float delay_s) { at = now + delay_s; }
};

struct SimBrake {  // the drive's brake output
  Shaft* shaft = nullptr;
  float now = 0;           // the simulation's clock when engage() is called [s]
  float engaged_at = -1;   // [s]
  void engage() {
    if (engaged_at >= 0) return;
    engaged_at = now;
    shaft->brake_at = now + kDeadTime;
  }
};

//! Field of a diametric magnet (eq. 11, two channels). cos/sin by a short series around the
//! nearest multiple of π/4 would do; the example keeps it plain with a rotation recurrence.
struct FieldModel {
  float c = 1, s = 0, angle = 0;  // unit vector at `angle`
  void to(float theta) {
    const float d = theta - angle;  // < 3 mrad per sample: cos/sin series to 1e-12
    const float d2 = d * d;
    const float cd = 1.0f - 0.5f * d2 + d2 * d2 / 24.0f;
    const float sd = d * (1.0f - d2 / 6.0f);
    const float nc = c * cd - s * sd;
    s = s * cd + c * sd;
    c = nc;
    angle = theta;
  }
};

char* put_int(char* p, long v) {
  if (v < 0) {
    *p++ = '-';
    v = -v;
  }
  char tmp[12];
  int n = 0;
  do {
    tmp[n++] = static_cast<char>('0' + v % 10);
    v /= 10;
  } while (v != 0);
  while (n > 0) *p++ = tmp[--n];
  return p;
}

}  // namespace

int main() {
  Shaft shaft;
  SimTimer timer;
  SimBrake brake;
  brake.shaft = &shaft;
  drive::DriveLoop<SimTimer, SimBrake> loop(timer, brake);

  drive::DriveLoopParams p;
  p.decoder.calibration.amplitude = kB0;
  p.observer.bandwidth = 100.0f;
  p.observer.acceleration_filter_time = 0.1f;
  p.stop.target = kTarget;
  p.stop.coulomb_torque = 2e-3f;   // with T_b = 0.02 N·m, J = 5e-4 kg·m²: 44 rad/s²
  p.stop.dead_time = kDeadTime;
  p.stop.rest_speed = 0.05f;
  p.stop.use_acceleration = false;  // eq. 15: constant speed at the command
  if (loop.configure(p) != predstop::Status::Ok) {
    print("drive_loop: configure failed\n");
    return 1;
  }

  FieldModel field;
  bool timer_fired = false;
  for (int k = 0; k < 2000; ++k) {
    const float t = static_cast<float>(k) * kTs;
    field.to(shaft.angle);
    brake.now = t;
    timer.now = t;
    loop.on_sample(t, kB0 * field.c, kB0 * field.s);  // the sampling interrupt
    const float next = static_cast<float>(k + 1) * kTs;
    float now = t;
    if (timer.at >= 0 && timer.at < next) {  // the one-shot timer expires inside this period
      const float at = timer.at < now ? now : timer.at;
      shaft.advance(now, at);
      now = at;
      timer.at = -1;
      brake.now = now;
      loop.on_timer();
      timer_fired = true;
    }
    if (shaft.brake_at >= now && shaft.brake_at < next) {  // the brake starts to act
      shaft.advance(now, shaft.brake_at);
      now = shaft.brake_at;
    }
    shaft.advance(now, next);
    if (brake.engaged_at >= 0 && shaft.speed == 0.0f) break;
  }

  const float error_deg = (shaft.angle - kTarget) * 57.29578f;
  char line[96];
  char* q = line;
  for (const char* s = "drive_loop: fire at "; *s;) *q++ = *s++;
  q = put_int(q, static_cast<long>(brake.engaged_at * 1e6f));
  for (const char* s = " us, rest error "; *s;) *q++ = *s++;
  q = put_int(q, static_cast<long>(error_deg * 1e4f));
  for (const char* s = " x1e-4 deg\n"; *s;) *q++ = *s++;
  *q = '\0';
  print(line);

  const bool ok = timer_fired && loop.last_status() == predstop::Status::Ok &&
                  error_deg < 0.05f && error_deg > -0.05f;
  print(ok ? "drive_loop: ok\n" : "drive_loop: FAILED\n");
  return ok ? 0 : 1;
}
