#pragma once
//! \file observer.hpp
//! Type-II tracking observer (a PLL, as in resolver-to-digital converters and ODrive's encoder
//! estimator) with acceleration feed-forward: predict θ̂ ← θ̂ + ω̂·Ts + ½α̂·Ts², ω̂ ← ω̂ + α̂·Ts,
//! correct with e = θ_m − θ̂: θ̂ ← θ̂ + kp·Ts·e, ω̂ ← ω̂ + ki·Ts·e, kp = 2·bw, ki = bw² (bandwidth
//! bw [rad/s]); α̂ is a first-order low-pass (time constant tf) of dω̂/dt. The feed-forward makes
//! the loop type III (α̂ integrates ki·Ts·e/(tf + Ts)), so it tracks a constant speed *and* a
//! constant acceleration without steady error. Outlier gating skips a correction whose innovation
//! exceeds the gate and re-locks on the measurement after too many in a row; the estimate is
//! extrapolated over the measurement latency (age) so the controller sees the state *now*. A time
//! that does not increase is skipped and re-acquired after a few, as in the Kalman observer.

#include <cmath>

#include "predstop/detail/validate.hpp"
#include "predstop/detail/latency.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct TrackingObserverParams {
  Scalar bandwidth{Scalar(300)};       //!< bw [rad/s]; kp = 2·bw, ki = bw²
  Scalar sample_period{Scalar(1e-3)};  //!< Ts [s]
  Scalar latency{0};                   //!< measurement age compensated by extrapolation [s]
  //! Low-pass time constant on dω̂/dt [s]; damping needs (tf + Ts)·bw >= 2.
  Scalar acceleration_filter_time{Scalar(0.01)};
  //! |innovation| above which a sample is skipped [rad]; 0 = off. The acquisition from an
  //! unknown speed may exceed it (reset(speed) with a known speed avoids that): re-lock handles it.
  Scalar outlier_gate{0};
  int max_consecutive_outliers{3};     //!< after this many skipped samples, re-lock on the data
};

template <class Scalar>
inline Status validate(const TrackingObserverParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  // Discrete stability needs kp·Ts < 2 with margin; require bw·Ts <= 0.5.
  if (!detail::finite_positive(p.bandwidth) || p.bandwidth * p.sample_period > Scalar(0.5))
    return Status::InvalidBandwidth;
  if (!detail::finite_non_negative(p.latency)) return Status::InvalidLatency;
  // s³ + 2bw·s² + bw²·s + bw²/(tf + Ts) is stable for (tf + Ts)·bw > ½; >= 2 keeps it damped.
  if (!detail::finite_non_negative(p.acceleration_filter_time) ||
      (p.acceleration_filter_time + p.sample_period) * p.bandwidth < Scalar(2))
    return Status::InvalidAccelerationFilterTime;
  if (!detail::finite_non_negative(p.outlier_gate)) return Status::InvalidOutlierGate;
  if (p.max_consecutive_outliers < 1) return Status::InvalidMaxConsecutiveOutliers;
  return Status::Ok;
}

template <class Scalar>
class TrackingObserver {
 public:
  Status configure(const TrackingObserverParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    if (configured_) {  // per-sample gains, fixed here so that update() does not divide
      const Scalar ts = params_.sample_period;
      const Scalar bw = params_.bandwidth;
      angle_gain_ = Scalar(2) * bw * ts;  // kp·Ts
      speed_gain_ = bw * bw * ts;         // ki·Ts
      filter_keep_ = params_.acceleration_filter_time / (params_.acceleration_filter_time + ts);
      filter_gain_ = Scalar(1) / (params_.acceleration_filter_time + ts);
    }
    reset();
    return s;
  }

  //! Forget the state; the next update() initializes on its measurement with speed `speed`
  //! (0 when it is not finite or so large that the extrapolation over the latency overflows).
  void reset(Scalar speed = Scalar(0)) noexcept {
    initialized_ = false;
    angle_ = Scalar(0);
    speed_ = is_finite(speed) && is_finite(speed * params_.latency) ? speed : Scalar(0);
    acceleration_ = Scalar(0);
    outliers_ = 0;
    stale_ = 0;
    faulted_ = false;
  }

  //! One sample with the (unwrapped) measured angle taken `latency` before `time`.
  //! Non-finite input, or input so large that the estimate would not be finite, latches a fault
  //! and returns Status::Fault with the last finite estimate. A time that does not increase skips
  //! the sample (Status::NonIncreasingTime, estimate unchanged); after max_consecutive_outliers
  //! such samples in a row the observer re-initializes on the next one, so it never freezes.
  Status update(Time<Scalar> time, Scalar measured_angle) noexcept {
    if (!configured_ || faulted_ || !is_finite(time) || !is_finite(measured_angle)) {
      faulted_ = true;
      return Status::Fault;
    }
    const Status status = track(time, measured_angle);
    const Estimate<Scalar> e = estimate();
    if (is_finite(angle_) && is_finite(speed_) && is_finite(acceleration_) &&
        is_finite(e.angle) && is_finite(e.speed))
      return status;
    time_ = saved_time_;  // overflow: back to the last finite estimate, latched fault
    angle_ = saved_[0];
    speed_ = saved_[1];
    acceleration_ = saved_[2];
    faulted_ = true;
    return Status::Fault;
  }

  //! Estimate extrapolated over the latency to the sample instant (θ + ωL + ½αL², ω + αL).
  Estimate<Scalar> estimate() const noexcept {
    return detail::extrapolated_over_latency(time_, angle_, speed_, acceleration_,
                                             params_.latency);
  }

  bool faulted() const noexcept { return faulted_; }
  bool initialized() const noexcept { return initialized_; }
  int consecutive_outliers() const noexcept { return outliers_; }
  const TrackingObserverParams<Scalar>& params() const noexcept { return params_; }

 private:
  //! The observer step proper (prediction, gate, correction, acceleration filter).
  Status track(Time<Scalar> time, Scalar measured_angle) noexcept {
    saved_time_ = time_;
    saved_[0] = angle_;
    saved_[1] = speed_;
    saved_[2] = acceleration_;
    if (initialized_ && !(time > time_)) {
      if (stale_ < params_.max_consecutive_outliers) {
        ++stale_;
        return Status::NonIncreasingTime;
      }
      // The time base moved (a forward glitch, a clock reset): acquire afresh, at rest.
      initialized_ = false;
      speed_ = acceleration_ = Scalar(0);
      outliers_ = 0;
    }
    stale_ = 0;
    time_ = time;
    if (!initialized_) {
      angle_ = measured_angle;
      initialized_ = true;
      return Status::Ok;
    }
    const Scalar ts = params_.sample_period;
    const Scalar previous_speed = speed_;
    angle_ += (speed_ + Scalar(0.5) * acceleration_ * ts) * ts;  // predict with feed-forward
    speed_ += acceleration_ * ts;
    const Scalar innovation = measured_angle - angle_;
    const bool outside = params_.outlier_gate > Scalar(0) &&
                         std::abs(innovation) > params_.outlier_gate;
    Status status = Status::Ok;
    if (outside && outliers_ < params_.max_consecutive_outliers) {
      ++outliers_;
      status = Status::OutlierRejected;
    } else if (outside) {
      outliers_ = 0;
      angle_ = measured_angle;  // re-lock: the jump persisted, it is real
    } else {
      outliers_ = 0;
      angle_ += angle_gain_ * innovation;  // kp = 2·bw
      speed_ += speed_gain_ * innovation;  // ki = bw²
    }
    // α̂ ← (tf·α̂ + Ts·Δω̂/Ts)/(tf + Ts): first-order low-pass of dω̂/dt.
    acceleration_ = filter_keep_ * acceleration_ + filter_gain_ * (speed_ - previous_speed);
    return status;
  }

  TrackingObserverParams<Scalar> params_{};
  Scalar angle_gain_{0};   // kp·Ts = 2·bw·Ts [1]
  Scalar speed_gain_{0};   // ki·Ts = bw²·Ts [1/s]
  Scalar filter_keep_{0};  // tf/(tf + Ts) [1]
  Scalar filter_gain_{0};  // 1/(tf + Ts) [1/s]
  Time<Scalar> saved_time_{};  // time, angle, speed, acceleration before the step in progress
  Scalar saved_[3]{};
  Time<Scalar> time_{};
  Scalar angle_{0};
  Scalar speed_{0};
  Scalar acceleration_{0};
  int outliers_{0};
  int stale_{0};  // samples in a row whose time did not increase
  bool initialized_{false};
  bool faulted_{false};
  bool configured_{false};
};

//! σ of the observer's α̂ per unit σ of white noise on the angle samples [rad/s² per rad]:
//! √Σ h_k², h the response of α̂ to one angle sample (the loop is linear between its gates).
//! E.g. the errors in the regressor of a drive identification fed by α̂. Not real-time (about
//! 40·(1/(bw·Ts) + tf/Ts) steps); 0 for parameters that do not validate.
template <class Scalar>
inline Scalar acceleration_noise_gain(TrackingObserverParams<Scalar> p) noexcept {
  p.outlier_gate = Scalar(0);
  p.latency = Scalar(0);
  TrackingObserver<Scalar> o;
  if (o.configure(p) != Status::Ok) return Scalar(0);
  const Scalar ts = p.sample_period;
  const Scalar settle = Scalar(1) / (p.bandwidth * ts) + p.acceleration_filter_time / ts;
  const Scalar limit = Scalar(40) * settle;
  const long steps = limit < Scalar(1e6) ? static_cast<long>(limit) + 8 : 1000000L;
  o.update(Scalar(0), Scalar(0));  // initialized at rest
  Scalar sum = 0;
  for (long k = 1; k <= steps; ++k) {
    o.update(static_cast<Scalar>(k) * ts, k == 1 ? Scalar(1) : Scalar(0));
    const Scalar h = o.estimate().acceleration;
    sum += h * h;
  }
  return std::sqrt(sum);
}

}  // namespace predstop
