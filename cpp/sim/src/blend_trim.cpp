// The engine's per-sample blend landing; see blend_trim.hpp.
#include "predstop/sim/blend_trim.hpp"

#include <limits>

namespace predstop::sim {

void BlendTrim::configure(const BlendLandingParams<double>& landing,
                          const CurrentObserverParams<double>& observer,
                          double torque_constant) noexcept {
  landing_.configure(landing);
  observer_.configure(observer);
  torque_constant_ = torque_constant;
  travel_ = {};
}

void BlendTrim::advance(double ts) noexcept {
  travel_.angle += travel_.speed * ts + 0.5 * travel_.acceleration * ts * ts;
  travel_.speed += travel_.acceleration * ts;
  travel_.acceleration = 0.0;
}

void BlendTrim::observe(double t, double angle, double current, double direction) noexcept {
  // The model's brake as an input (eq. 12).
  observer_.update(t, angle, current - direction * landing_.brake_torque_at(t) / torque_constant_);
}

BlendTrim::Trim BlendTrim::step(bool flagged) noexcept {
  constexpr double kNaN = std::numeric_limits<double>::quiet_NaN();
  Estimate<double> est = observer_.estimate();
  if (observer_.faulted() || flagged) est.angle = est.speed = est.acceleration = kNaN;
  // d̂: what the model (its brake an input) does not explain, e.g. a weaker brake, a larger J.
  const Command<double> trim = landing_.step(est, observer_.faulted() ? kNaN : observer_.disturbance());
  if (trim.kind == CommandKind::TorqueReference)
    travel_.acceleration = trim.torque_reference / landing_.params().inertia;
  return {trim, est.speed};
}

}  // namespace predstop::sim
