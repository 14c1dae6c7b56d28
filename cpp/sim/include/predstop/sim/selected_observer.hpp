#pragma once
//! \file selected_observer.hpp
//! The observer a configuration selects (tracking, Kalman or current-input), dispatched on its
//! kind without a virtual call: the engine's (experiment.cpp) and the replay's (replay.cpp).

#include <cstdint>

#include "predstop/current_observer.hpp"
#include "predstop/estimate_covariance.hpp"
#include "predstop/kalman_observer.hpp"
#include "predstop/observer.hpp"

namespace predstop::sim {

enum class ObserverKind : std::uint8_t {
  Tracking = 0,  //!< TrackingObserver: type-II PLL with acceleration feed-forward (observer.hpp)
  Kalman,        //!< KalmanObserver: (θ, ω, α), white-jerk process noise (kalman_observer.hpp)
  Current,       //!< CurrentObserver: (θ, ω, d) driven by the motor current (current_observer.hpp)
};

//! All three observers, configured; only the selected one is updated.
struct SelectedObserver {
  ObserverKind kind{ObserverKind::Tracking};
  TrackingObserver<double> tracking{};
  KalmanObserver<double> kalman{};
  CurrentObserver<double> current{};

  //! Parameters validated by the caller (a configuration error is the caller's to report).
  void configure(ObserverKind selected, const TrackingObserverParams<double>& tracking_params,
                 const KalmanObserverParams<double>& kalman_params,
                 const CurrentObserverParams<double>& current_params) noexcept {
    kind = selected;
    tracking.configure(tracking_params);
    kalman.configure(kalman_params);
    current.configure(current_params);
  }
  //! One sample; `voltage`: what the drive applied since the last sample [V], NaN while the
  //! bridge is off (the current observer's voltage model).
  void update(double t, double angle, double measured_current, double voltage) noexcept {
    switch (kind) {
      case ObserverKind::Kalman: kalman.update(t, angle); break;
      case ObserverKind::Current: current.update(t, angle, measured_current, voltage); break;
      case ObserverKind::Tracking:
      default: tracking.update(t, angle); break;
    }
  }
  Estimate<double> estimate() const noexcept {
    switch (kind) {
      case ObserverKind::Kalman: return kalman.estimate();
      case ObserverKind::Current: return current.estimate();
      case ObserverKind::Tracking:
      default: return tracking.estimate();
    }
  }
  bool faulted() const noexcept {
    switch (kind) {
      case ObserverKind::Kalman: return kalman.faulted();
      case ObserverKind::Current: return current.faulted();
      case ObserverKind::Tracking:
      default: return tracking.faulted();
    }
  }
  //! Covariance of the estimate (estimate_covariance.hpp): the Kalman filter's own; the
  //! fixed-gain observers' steady state under white angle noise of variance `angle_noise_var`
  //! [rad²].
  EstimateCovariance<double> covariance(double angle_noise_var) const noexcept {
    switch (kind) {
      case ObserverKind::Kalman: return estimate_covariance(kalman);
      case ObserverKind::Current: return estimate_covariance(current, angle_noise_var);
      case ObserverKind::Tracking:
      default: return estimate_covariance(tracking, angle_noise_var);
    }
  }
  //! d̂, the acceleration the current observer's motor model misses; the others know none.
  double disturbance() const noexcept {
    return kind == ObserverKind::Current ? current.disturbance() : 0.0;
  }
};

}  // namespace predstop::sim
