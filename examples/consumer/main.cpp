// Minimal drive-side use of the installed predstop core: plan a stop at 90° from 2.5 rad/s.
#include <cstdio>

#include <predstop/predstop.hpp>

int main() {
  predstop::PredictiveStopParams<float> params;
  params.target = 1.5707964f;    // 90° [rad]
  params.inertia = 5e-4f;        // [kg·m²]
  params.brake_torque = 0.02f;   // [N·m]
  params.dead_time = 0.02f;      // [s]
  params.sample_period = 1e-3f;  // [s]
  predstop::PredictiveStop<float> stop;
  if (stop.configure(params) != predstop::Status::Ok) return 1;

  const float speed = 2.5f;  // [rad/s]
  for (int k = 0; k < 2000; ++k) {
    const float t = 1e-3f * static_cast<float>(k);
    const predstop::Command<float> cmd = stop.step({t, speed * t, speed, 0.0f});
    if (cmd.kind == predstop::CommandKind::Brake) {
      std::printf("brake command at t = %.6f s (angle %.4f rad)\n", double(cmd.fire_time),
                  double(speed) * double(cmd.fire_time));
      return 0;
    }
  }
  return 2;
}
