#pragma once
//! \file brake_monitor.hpp
//! Deceleration monitoring of a brake stop, as a drive does for a safe stop 1 (IEC 61800-5-2
//! SS1): once the brake command is issued at t_c, the brake acts after the dead time τ_d and
//! builds up with the lag τ_b (a(t) = a_e·(1 − e^{−(t − t_c − τ_d)/τ_b}), the model of
//! kinematics.hpp). From t_c + τ_d + τ_b on, the deceleration measured from the estimated speed
//! over consecutive windows of length T_w, −Δω/Δt along the motion, must be at least
//! fraction × the expected mean deceleration over the same window; otherwise the monitor latches
//! Status::BrakeFault and, if configured, asks the drive for motor braking torque. Monitoring
//! ends when the shaft is at rest; a window that ends below the speed the required deceleration
//! removes in one window is not judged (the stop is ending). Detection takes at most
//! τ_d + τ_b + T_w + 2·Ts.

#include <cmath>
#include <cstdint>

#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct BrakeMonitorParams {
  //! a_e, deceleration of a healthy brake at full torque, (T_b + T_c ± T_L)/J [rad/s²]
  Scalar expected_deceleration{Scalar(40)};
  //! τ_d, command-to-brake dead time [s]; include the lag of the speed estimate (≈ 2/bw for the
  //! tracking observer) so that the check does not start before the estimate sees the brake.
  Scalar dead_time{Scalar(0.02)};
  Scalar brake_lag{0};              //!< τ_b, first-order brake torque lag [s]
  Scalar fraction{Scalar(0.5)};     //!< required share of the expected deceleration, in (0, 1]
  Scalar window{Scalar(0.01)};      //!< T_w, window of one deceleration measurement [s]
  Scalar rest_speed{Scalar(1e-3)};  //!< |ω| at or below which the stop is complete [rad/s]
  bool motor_braking{false};        //!< on a BrakeFault, ask the drive for motor braking torque
};

template <class Scalar>
inline Status validate(const BrakeMonitorParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.expected_deceleration)) return Status::InvalidDeceleration;
  if (!detail::finite_non_negative(p.dead_time)) return Status::InvalidDeadTime;
  if (!detail::finite_non_negative(p.brake_lag)) return Status::InvalidBrakeLag;
  if (!detail::finite_positive(p.fraction) || p.fraction > Scalar(1))
    return Status::InvalidBrakeFraction;
  if (!detail::finite_positive(p.window)) return Status::InvalidMonitorWindow;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  return Status::Ok;
}

//! Phase of the brake monitor.
enum class BrakeMonitorPhase : std::uint8_t {
  Idle = 0,  //!< no brake command yet (arm() not called)
  Waiting,   //!< inside the dead time + brake lag: nothing is checked yet
  Checking,  //!< measuring the deceleration window by window
  Stopped,   //!< the shaft came to rest: the stop passed
  Fault,     //!< latched: BrakeFault, or a sample the monitor cannot judge
};

//! The monitor's verdict for one sample.
template <class Scalar>
struct BrakeCheck {
  //! Ok, BrakeFault; NonFiniteMeasurement / NonIncreasingTime / NotConfigured when the samples
  //! cannot be judged (latched too: the stop is not known to be safe).
  Status status{Status::Ok};
  BrakeMonitorPhase phase{BrakeMonitorPhase::Idle};
  bool motor_braking{false};         //!< ask the drive for braking torque against `direction`
  Scalar direction{0};               //!< direction of the motion being stopped (±1; 0 unknown)
  Scalar measured_deceleration{0};   //!< −Δω/Δt along the motion, last window [rad/s²]
  Scalar required_deceleration{0};   //!< fraction × expected mean over that window [rad/s²]
  Scalar fault_time{0};              //!< sample instant the fault was detected [s]
};

template <class Scalar>
class BrakeMonitor {
 public:
  //! Validate and adopt parameters; back to Idle. Not real-time.
  Status configure(const BrakeMonitorParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Back to Idle (e.g. for the next move).
  void reset() noexcept {
    check_ = BrakeCheck<Scalar>{};
    command_time_ = Scalar(0);
    window_start_ = Scalar(0);
    window_speed_ = Scalar(0);
    last_time_ = Scalar(0);
    has_window_ = false;
    has_sample_ = false;
  }

  //! The brake command was issued at `command_time` [s] (the controller's fire time).
  //! Ignored once armed; a non-finite instant latches NonFiniteMeasurement.
  void arm(Scalar command_time) noexcept {
    if (check_.phase != BrakeMonitorPhase::Idle) return;
    if (!configured_) {
      latch(Status::NotConfigured, last_time_);
      return;
    }
    if (!is_finite(command_time)) {
      latch(Status::NonFiniteMeasurement, last_time_);
      return;
    }
    command_time_ = command_time;
    check_.phase = BrakeMonitorPhase::Waiting;
  }

  //! One estimate (decoder + observer output). noexcept, allocation-free.
  BrakeCheck<Scalar> update(const Estimate<Scalar>& est) noexcept {
    if (check_.phase == BrakeMonitorPhase::Fault) return check_;
    if (!configured_) return latch(Status::NotConfigured, last_time_);
    if (!is_finite(est.time) || !is_finite(est.speed))
      return latch(Status::NonFiniteMeasurement, last_time_);
    if (has_sample_ && est.time < last_time_) return latch(Status::NonIncreasingTime, last_time_);
    has_sample_ = true;
    last_time_ = est.time;
    if (check_.phase == BrakeMonitorPhase::Idle || check_.phase == BrakeMonitorPhase::Stopped)
      return check_;
    if (std::abs(est.speed) <= params_.rest_speed) {
      check_.phase = BrakeMonitorPhase::Stopped;
      return check_;
    }
    if (check_.direction == Scalar(0)) check_.direction = sign(est.speed);
    const Scalar v = check_.direction * est.speed;  // speed along the motion being stopped
    const Scalar check_start = command_time_ + params_.dead_time + params_.brake_lag;
    if (est.time < check_start) return check_;
    check_.phase = BrakeMonitorPhase::Checking;
    if (!has_window_) {
      open_window(est.time, v);
      return check_;
    }
    const Scalar span = est.time - window_start_;
    if (span < params_.window) return check_;
    const Scalar measured = (window_speed_ - v) / span;
    const Scalar required = params_.fraction * expected_mean(window_start_, est.time);
    if (!is_finite(measured) || !is_finite(required))
      return latch(Status::NonFiniteMeasurement, est.time);
    check_.measured_deceleration = measured;
    check_.required_deceleration = required;
    // The end of the stop is not judged: once the remaining speed is one the required
    // deceleration removes within a window, a lagging estimate would read the rest as a fault.
    if (measured < required && v > required * params_.window) {
      latch(Status::BrakeFault, est.time);
      check_.motor_braking = params_.motor_braking;
      return check_;
    }
    open_window(est.time, v);
    return check_;
  }

  const BrakeCheck<Scalar>& last() const noexcept { return check_; }
  BrakeMonitorPhase phase() const noexcept { return check_.phase; }
  bool configured() const noexcept { return configured_; }
  const BrakeMonitorParams<Scalar>& params() const noexcept { return params_; }

  //! Mean of a_e·(1 − e^{−u/τ_b}) over the window [t0, t1], u = t − t_c − τ_d (u >= τ_b here):
  //! a_e·(1 − τ_b·(e^{−u0/τ_b} − e^{−u1/τ_b})/(u1 − u0)); a_e without a lag [rad/s²].
  Scalar expected_mean(Scalar t0, Scalar t1) const noexcept {
    const Scalar a = params_.expected_deceleration;
    const Scalar lag = params_.brake_lag;
    const Scalar span = t1 - t0;
    if (!(lag > Scalar(0)) || !(span > Scalar(0))) return a;
    const Scalar u0 = t0 - command_time_ - params_.dead_time;
    const Scalar u1 = t1 - command_time_ - params_.dead_time;
    const Scalar missing = lag * (std::exp(-u0 / lag) - std::exp(-u1 / lag)) / span;
    return a * (Scalar(1) - missing);
  }

 private:
  void open_window(Scalar t, Scalar v) noexcept {
    window_start_ = t;
    window_speed_ = v;
    has_window_ = true;
  }

  BrakeCheck<Scalar> latch(Status s, Scalar t) noexcept {
    check_.status = s;
    check_.phase = BrakeMonitorPhase::Fault;
    check_.fault_time = t;
    return check_;
  }

  BrakeMonitorParams<Scalar> params_{};
  BrakeCheck<Scalar> check_{};
  Scalar command_time_{0};  // t_c [s]
  Scalar window_start_{0};  // t0 of the open window [s]
  Scalar window_speed_{0};  // speed along the motion at t0 [rad/s]
  Scalar last_time_{0};     // last finite sample instant [s]
  bool has_window_{false};
  bool has_sample_{false};
  bool configured_{false};
};

}  // namespace predstop
