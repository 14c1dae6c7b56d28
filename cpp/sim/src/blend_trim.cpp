// The engine's per-sample blend landing; see blend_trim.hpp.
#include "predstop/sim/blend_trim.hpp"

#include <cmath>
#include <limits>

#include <Eigen/Core>

#include "predstop/estimate_covariance.hpp"

namespace predstop::sim {

BlendLandingParams<double> landing_with_estimate_noise(const BlendLandingParams<double>& landing,
                                                       const CurrentObserverParams<double>& observer,
                                                       double torque_constant, double angle_noise_var,
                                                       double current_noise_std) noexcept {
  // For d̂ the observer's own σ, not that of the low-passed d̂ the trim reads: the stationary
  // figure leaves out what the filter keeps of the brake's onset and the friction model's error
  // at low speed, and on `paper` the miss δ the trim is judged on scatters 1.0–1.5× this σ_δ
  // over a landing (1.4× at its first sample), against 1.4–2.1× with the filtered d̂'s σ.
  CurrentObserver<double> o;
  o.configure(observer);
  BlendLandingParams<double> p = landing;
  const double accel = torque_constant * current_noise_std / observer.inertia;
  const Eigen::Matrix3d error = current_observer_error_covariance(o, angle_noise_var, accel * accel);
  const EstimateCovariance<double> c =
      extrapolated_covariance<double, 3>(error, observer.latency);  // (θ̂, ω̂) as handed on
  p.angle_std = std::sqrt(c.angle);
  p.speed_std = std::sqrt(c.speed);
  p.disturbance_std = std::sqrt(error(2, 2));
  return p;
}

void BlendTrim::configure(const BlendLandingParams<double>& landing,
                          const CurrentObserverParams<double>& observer, double torque_constant,
                          double angle_noise_var, double current_noise_std) noexcept {
  observer_.configure(observer);
  torque_constant_ = torque_constant;
  travel_ = {};
  landing_.configure(landing_with_estimate_noise(landing, observer, torque_constant,
                                                 angle_noise_var, current_noise_std));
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
