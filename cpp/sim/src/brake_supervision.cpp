// Deceleration monitoring and motor braking of a brake stop; see brake_supervision.hpp.
#include "predstop/sim/brake_supervision.hpp"

#include <algorithm>
#include <cmath>
#include <limits>

#include "check.hpp"

namespace predstop::sim {

namespace {

TrackingObserverParams<double> safety_observer(const BrakeSupervisionParams& p,
                                               const BrakeExpectation& e) noexcept {
  TrackingObserverParams<double> o;
  // Limited to the observer's stability bound bw·Ts <= 0.5 at slow sample rates.
  o.bandwidth = std::min(p.bandwidth_rad_s, 0.5 / e.sample_period_s);
  o.sample_period = e.sample_period_s;
  o.latency = e.latency_s;
  // (tf + Ts)·bw >= 4: well damped at any bandwidth (observer.hpp wants >= 2).
  o.acceleration_filter_time = o.bandwidth > 0.0 ? 4.0 / o.bandwidth : 0.0;
  o.outlier_gate = p.outlier_gate_rad;
  return o;
}

BrakeMonitorParams<double> core_monitor_params(const BrakeSupervisionParams& p,
                                          const BrakeExpectation& e) noexcept {
  BrakeMonitorParams<double> m;
  m.expected_deceleration = e.deceleration_rad_s2;
  m.coast_deceleration = e.coast_deceleration_rad_s2;
  m.dead_time = 0.0;  // armed at the actuation: the dead time is behind it
  m.brake_lag = e.brake_lag_s;
  m.history = p.history_s;
  m.angle_noise = e.angle_noise_rad;
  m.deceleration_std = e.deceleration_std_rad_s2;
  m.brake_lag_std = e.brake_lag_std_s;
  m.fraction = p.fraction;
  // In the drive's time: the judgement of the sample measured latency ago.
  m.window = p.window_s - e.latency_s;
  m.rest_speed = p.rest_speed_rad_s;
  m.motor_braking = p.motor_braking_nm > 0.0;
  return m;
}

}  // namespace

void validate(const BrakeSupervisionParams& p, const BrakeExpectation& e,
              const std::string& prefix) {
  if (!p.monitor) return;
  check::positive(p.bandwidth_rad_s, prefix, "bandwidth_rad_s", "rad/s");
  check::non_negative(p.history_s, prefix, "history_s", "s");
  check::non_negative(p.outlier_gate_rad, prefix, "outlier_gate_rad", "rad");
  check::non_negative(p.motor_braking_nm, prefix, "motor_braking_nm", "N*m");
  if (const Status s = predstop::validate(safety_observer(p, e)); s != Status::Ok) {
    if (s == Status::InvalidBandwidth)
      check::fail(prefix, "bandwidth_rad_s", "must be <= 0.5 / sample_period [rad/s]");
    throw ConfigError(prefix + ".observer", s);
  }
  const Status s = predstop::validate(core_monitor_params(p, e));
  switch (s) {
    case Status::Ok: return;
    case Status::InvalidDeceleration:
      check::fail(prefix, "expected_deceleration",
                  "(T_b + T_c + d*T_L)/J of the controller's belief must be finite and > 0 "
                  "[rad/s^2]");
    case Status::InvalidBrakeLag: check::fail(prefix, "brake_lag", "must be finite and >= 0 [s]");
    case Status::InvalidBrakeFraction: check::fail(prefix, "fraction", "must be in (0, 1] [1]");
    case Status::InvalidMonitorWindow:
      check::fail(prefix, "window_s", "must be finite and > the angle's measurement latency [s]");
    case Status::InvalidRestSpeed:
      check::fail(prefix, "rest_speed_rad_s", "must be finite and >= 0 [rad/s]");
    case Status::InvalidMonitorSpread:
      check::fail(prefix, "deceleration_std",
                  "the healthy brake's spread (actuation scatter) must be finite and >= 0");
    default: throw ConfigError(prefix, s);
  }
}

void BrakeSupervision::configure(const BrakeSupervisionParams& params,
                                 const BrakeExpectation& expectation) {
  validate(params, expectation);
  params_ = params;
  latency_s_ = expectation.latency_s;
  inertia_kgm2_ = expectation.inertia_kgm2;
  torque_constant_ = expectation.torque_constant_nm_per_a;
  expected_deceleration_ = expectation.deceleration_rad_s2;
  current_time_constant_ = expectation.current_time_constant_s;
  sample_period_ = expectation.sample_period_s;
  if (!params_.monitor) return;
  // Validated above: both return Ok.
  observer_.configure(safety_observer(params_, expectation));
  monitor_.configure(core_monitor_params(params_, expectation));
  reset();
}

Status BrakeSupervision::set_expectation(const BrakeExpectation& expectation) noexcept {
  if (!params_.monitor) return Status::Ok;
  const BrakeMonitorParams<double> m = core_monitor_params(params_, expectation);
  const Status s = predstop::validate(m);
  if (s != Status::Ok || !(expectation.inertia_kgm2 > 0.0) || !std::isfinite(expectation.inertia_kgm2))
    return s != Status::Ok ? s : Status::InvalidInertia;
  monitor_.configure(m);
  inertia_kgm2_ = expectation.inertia_kgm2;
  torque_constant_ = expectation.torque_constant_nm_per_a;
  expected_deceleration_ = expectation.deceleration_rad_s2;
  current_time_constant_ = expectation.current_time_constant_s;
  sample_period_ = expectation.sample_period_s;
  return Status::Ok;
}

void BrakeSupervision::reset() noexcept {
  observer_.reset();
  monitor_.reset();
  travel_ = {};
  motor_braking_ = false;
  motor_braking_done_ = false;
}

void BrakeSupervision::arm(double actuation_time) noexcept {
  if (params_.monitor) monitor_.arm(actuation_time);
}

const BrakeCheck<double>& BrakeSupervision::update(double time, double angle,
                                                   double current) noexcept {
  if (!params_.monitor) return monitor_.last();
  // The motor braking's travel over the sample since the last one, K_t·i/J of the current the
  // voltage held over it drives: i(s) = i_∞ − (i_∞ − i_0)·e^{−s/τ_e} (eq. 1, τ_e = L/R of the
  // belief), i_∞ from the two measured currents, integrated exactly (a NaN current: held).
  if (travel_.counting) {
    const double i1 = std::isfinite(current) ? current : travel_.current;
    const double i0 = travel_.current;
    const double dt = time - travel_.time;
    const double tau = current_time_constant_;
    const double decay = tau > 0.0 ? std::exp(-dt / tau) : 0.0;
    const double settled = decay < 1.0 ? (i1 - i0 * decay) / (1.0 - decay) : i1;  // i_∞
    const double lag = tau * (1.0 - decay);  // ∫ e^{−s/τ} ds over the sample
    const double k = torque_constant_ / inertia_kgm2_;
    travel_.angle += travel_.speed * dt +
                     k * (0.5 * settled * dt * dt - (settled - i0) * (tau * dt - tau * lag));
    travel_.speed += k * (settled * dt - (settled - i0) * lag);
    travel_.current = i1;
  }
  travel_.time = time;
  const Status seen = observer_.update(time, angle);
  Estimate<double> est = observer_.estimate();
  // A faulted channel (flagged sample) is nothing the monitor can judge: NaN latches its fault.
  if (observer_.faulted()) est.speed = std::numeric_limits<double>::quiet_NaN();
  // The fit takes the raw angle less the motor's travel, at the instant it was measured; a
  // spike the gate rejected is left out of it (its sample is skipped, the observer's prediction
  // is not data). Once motor braking has brought the shaft to rest, that angle no longer
  // continues what the real shaft does (the brake holds a shaft at rest instead of decelerating
  // one that moves, which the fit would read as a weak brake): the monitor's last judgement stands.
  if (seen != Status::OutlierRejected && !motor_braking_done_) {
    est.time = time - latency_s_;
    est.angle = angle - travel_.angle;
    monitor_.update(est);
  }
  const BrakeCheck<double>& c = monitor_.last();
  const bool judged = c.status == Status::Ok || c.status == Status::BrakeFault;
  if (c.motor_braking && judged && !motor_braking_done_) {
    // Until the safety estimate reads rest or reverses (the torque would drive it back).
    const bool moving = std::abs(est.speed) > params_.rest_speed_rad_s && c.direction * est.speed > 0.0;
    motor_braking_ = moving;
    if (!moving) motor_braking_done_ = true;
  } else if (motor_braking_) {
    motor_braking_ = false;  // the suspicion cleared, or the channel faulted while braking
    if (!judged) motor_braking_done_ = true;  // the speed is unknown
  }
  if (motor_braking_ && !travel_.counting) {  // the bridge comes on: count its current from here
    travel_.counting = true;
    travel_.current = std::isfinite(current) ? current : 0.0;
  }
  return c;
}

double BrakeSupervision::motor_torque_nm() const noexcept {
  if (!motor_braking_) return 0.0;
  const BrakeCheck<double>& c = monitor_.last();
  // The brake decelerates as the fit measures it (its own stop: the angle less the motor's
  // travel). While it is only suspected, the motor makes up what it lacks of a healthy brake's
  // a_e, so a healthy brake suspected from noise costs little (the full torque on a suspicion
  // landed healthy 250 Hz stops 2–7° short); once the fault is confirmed, the full torque.
  const double brake = c.measured_deceleration > 0.0 ? c.measured_deceleration : expected_deceleration_;
  const double wanted = brake_fault() ? params_.motor_braking_nm
                                      : inertia_kgm2_ * std::max(expected_deceleration_ - brake, 0.0);
  // At most what brings the shaft to rest by the next sample on top of the brake: held over a
  // sample, the full torque drove a healthy brake's shaft backwards (at 250 Hz and 0.05 N·m,
  // 0.58 rad/s per sample against 0.56 rad/s left), and its brake, now opposing the reversal,
  // read as a weak one. The speed left is the fit's less the motor's Δω from its measured
  // current (travel_); the safety estimate's lag under the motor's torque step is larger.
  const double fitted = c.fitted_speed > 0.0 ? c.fitted_speed : std::abs(observer_.estimate().speed);
  const double left = fitted + c.direction * travel_.speed;  // travel_.speed is against the motion
  const double stop = inertia_kgm2_ * (left / sample_period_ - brake);
  const double torque = std::min({params_.motor_braking_nm, wanted, std::max(stop, 0.0)});
  return -c.direction * torque;
}

}  // namespace predstop::sim
