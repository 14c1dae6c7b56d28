#pragma once
//! \file brake_monitor.hpp
//! Deceleration monitoring of a brake stop, as a drive does for a safe stop 1 (IEC 61800-5-2
//! SS1). Once the brake command is issued at t_c, the bridge goes off and the brake acts after
//! the dead time τ_d, building up with the lag τ_b (the model of kinematics.hpp). With
//! u = t − t_c, s = (u − τ_d)⁺ and d the direction of motion, the angle along the motion is
//!
//!   d·θ(u) = θ0 + ω0·u + c·H(u) − a_c·s²/2 − b·G(s),
//!   H(u) = u²/2 (u <= τ_d), τ_d²/2 + τ_d·(u − τ_d) after:   the drive's acceleration c until
//!                                                            the bridge is off,
//!   G(s) = s²/2 − τ_b·s + τ_b²·(1 − e^{−s/τ_b}):            the brake's deceleration b with its
//!                                                            lag (∫∫ of 1 − e^{−s/τ_b}),
//!
//! a_c the known coasting deceleration (friction ± load). The monitor fits (θ0, ω0, c, b) by
//! least squares to the measured angles from `history` before t_c on — the matched filter of a
//! white angle noise, far less noisy than differences of a speed estimate — and from
//! t_c + τ_d + τ_b + T_w on (and, given the angle noise, once the fit is precise enough)
//! requires the measured deceleration a_c + b̂ to be at least fraction × a_e, the expected
//! one (with angle_noise > 0: not below it by more than kBrakeMonitorFaultMargin·σ_b, so that
//! only a fit that is sure of a weak brake trips); otherwise it latches Status::BrakeFault and, if configured,
//! asks the drive for motor braking torque. Judging ends (phase Stopped, the stop passed) when
//! the fitted speed says the shaft is within two samples of rest, or the estimated speed is at
//! rest: samples of a shaft at rest do not fit the model. A stop that ends before the first
//! judgement is not judged. Detection takes τ_d + τ_b + T_w (+ one sample).

#include <Eigen/Dense>
#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>

#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct BrakeMonitorParams {
  //! a_e, deceleration of a healthy brake at full torque, (T_b + T_c ± T_L)/J [rad/s²]
  Scalar expected_deceleration{Scalar(40)};
  //! a_c, deceleration with the bridge off before the brake acts, (T_c ± T_L)/J [rad/s²];
  //! 0 when unknown (the fit then counts it into the brake's share)
  Scalar coast_deceleration{0};
  Scalar dead_time{Scalar(0.02)};   //!< τ_d, command-to-brake (and bridge-off) dead time [s]
  Scalar brake_lag{0};              //!< τ_b, first-order brake torque lag [s]
  Scalar fraction{Scalar(0.5)};     //!< required share of the expected deceleration, in (0, 1]
  //! T_w, how long the brake acts at full torque before the first judgement [s]
  Scalar window{Scalar(0.02)};
  //! how far before t_c the fit reaches back, at most kBrakeMonitorHistory samples [s]
  Scalar history{Scalar(0.02)};
  //! σ_θ, rms noise of the angle samples [rad]; > 0 holds each judgement until the fit's
  //! standard deviation σ_b satisfies kBrakeMonitorConfidence·σ_b <= (1 − fraction)·a_e (a
  //! healthy brake that far from the threshold); 0 judges from τ_d + τ_b + T_w on
  Scalar angle_noise{0};
  Scalar rest_speed{Scalar(1e-3)};  //!< |ω̂| at or below which the stop is complete [rad/s]
  bool motor_braking{false};        //!< on a BrakeFault, ask the drive for motor braking torque
};

//! Samples kept from before the command for the fit (history / Ts, capped here).
inline constexpr std::size_t kBrakeMonitorHistory = 64;
//! Standard deviations of the fit between a healthy brake and the threshold before a judgement
//! (with angle_noise > 0).
inline constexpr double kBrakeMonitorConfidence = 2.5;
//! Standard deviations by which a judged deceleration must fall below the threshold to trip
//! (with angle_noise > 0). A healthy brake's fit is then ≥ 2.5 + 1 σ from tripping at its first
//! judgement (≤ 2e-4; on `paper`, σ ≈ 4.4 rad/s², 4.2 σ: 1e-5), where the threshold alone
//! (0 here) tripped 12 healthy stops in 10⁴; a 30 % brake is ~2.2 σ past it then, and the next
//! samples' narrower fit catches the rest.
inline constexpr double kBrakeMonitorFaultMargin = 1.0;

template <class Scalar>
inline Status validate(const BrakeMonitorParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.expected_deceleration)) return Status::InvalidDeceleration;
  if (!is_finite(p.coast_deceleration) || !(p.coast_deceleration < p.expected_deceleration))
    return Status::InvalidCoastDeceleration;
  if (!detail::finite_non_negative(p.dead_time)) return Status::InvalidDeadTime;
  if (!detail::finite_non_negative(p.brake_lag)) return Status::InvalidBrakeLag;
  if (!detail::finite_positive(p.fraction) || p.fraction > Scalar(1))
    return Status::InvalidBrakeFraction;
  if (!detail::finite_positive(p.window)) return Status::InvalidMonitorWindow;
  if (!detail::finite_non_negative(p.history)) return Status::InvalidMonitorHistory;
  if (!detail::finite_non_negative(p.angle_noise)) return Status::InvalidAngleNoise;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  return Status::Ok;
}

//! Phase of the brake monitor.
enum class BrakeMonitorPhase : std::uint8_t {
  Idle = 0,  //!< no brake command yet (arm() not called)
  Waiting,   //!< before the first judgement: the fit collects samples
  Checking,  //!< judging the fitted deceleration sample by sample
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
  Scalar measured_deceleration{0};   //!< a_c + b̂ along the motion, last judgement [rad/s²]
  Scalar required_deceleration{0};   //!< fraction × a_e [rad/s²]
  Scalar deceleration_std{0};        //!< σ_b of measured_deceleration (angle_noise > 0) [rad/s²]
  Scalar fitted_speed{0};            //!< speed along the motion of the fit, last judgement [rad/s]
  Time<Scalar> fault_time{};         //!< sample instant the fault was detected [s]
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

  //! Back to Idle (e.g. for the next move); the history is dropped.
  void reset() noexcept {
    check_ = BrakeCheck<Scalar>{};
    command_time_ = Time<Scalar>{};
    last_time_ = Time<Scalar>{};
    has_sample_ = false;
    fit_open_ = false;
    history_count_ = 0;
    history_next_ = 0;
    clear_fit();
  }

  //! The brake command was issued at `command_time` [s] (the controller's fire time).
  //! Ignored once armed; a non-finite instant latches NonFiniteMeasurement.
  void arm(Time<Scalar> command_time) noexcept {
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
    check_.required_deceleration = params_.fraction * params_.expected_deceleration;
  }

  //! One sample: `est.angle` the measured angle (a raw sample fits best), `est.speed` a speed
  //! estimate (direction and rest), at `est.time`. noexcept, allocation-free.
  BrakeCheck<Scalar> update(const Estimate<Scalar>& est) noexcept {
    if (check_.phase == BrakeMonitorPhase::Fault) return check_;
    if (!configured_) return latch(Status::NotConfigured, last_time_);
    if (!is_finite(est.time) || !is_finite(est.angle) || !is_finite(est.speed))
      return latch(Status::NonFiniteMeasurement, last_time_);
    if (has_sample_ && est.time < last_time_) return latch(Status::NonIncreasingTime, last_time_);
    const Scalar dt = has_sample_ ? elapsed<Scalar>(est.time, last_time_) : Scalar(0);
    has_sample_ = true;
    last_time_ = est.time;
    if (check_.phase == BrakeMonitorPhase::Stopped) return check_;
    if (check_.phase == BrakeMonitorPhase::Idle) {
      remember(est.time, est.angle);
      return check_;
    }
    if (std::abs(est.speed) <= params_.rest_speed) {
      check_.phase = BrakeMonitorPhase::Stopped;
      return check_;
    }
    if (!fit_open_) open_fit(est.speed);
    add(est.time, est.angle);
    const Scalar u = elapsed<Scalar>(est.time, command_time_);
    if (u < params_.dead_time + params_.brake_lag + params_.window) return check_;
    Scalar decel = 0;
    Scalar speed = 0;
    Scalar deviation = 0;
    if (!solve(u, decel, speed, deviation)) return latch(Status::NonFiniteMeasurement, est.time);
    check_.measured_deceleration = decel;
    check_.deceleration_std = deviation;
    check_.fitted_speed = speed;
    // Within two samples of rest by the fit: later samples of a shaft at rest do not fit.
    const Scalar ending = Scalar(2) * dt * (decel > Scalar(0) ? decel : Scalar(0));
    if (speed <= ending) {
      check_.phase = BrakeMonitorPhase::Stopped;
      return check_;
    }
    // Not yet precise enough to tell a healthy brake from the threshold: the next sample.
    const Scalar margin = params_.expected_deceleration - check_.required_deceleration;
    if (Scalar(kBrakeMonitorConfidence) * deviation > margin) return check_;
    check_.phase = BrakeMonitorPhase::Checking;
    if (decel + Scalar(kBrakeMonitorFaultMargin) * deviation < check_.required_deceleration) {
      latch(Status::BrakeFault, est.time);
      check_.motor_braking = params_.motor_braking;
    }
    return check_;
  }

  const BrakeCheck<Scalar>& last() const noexcept { return check_; }
  BrakeMonitorPhase phase() const noexcept { return check_.phase; }
  bool configured() const noexcept { return configured_; }
  const BrakeMonitorParams<Scalar>& params() const noexcept { return params_; }

 private:
  static constexpr int kFit = 4;  // θ0, ω0·T, c·T², b·T² (T = scale_)
  using Matrix = Eigen::Matrix<Scalar, kFit, kFit>;
  using Vector = Eigen::Matrix<Scalar, kFit, 1>;

  void remember(Time<Scalar> t, Scalar angle) noexcept {
    history_time_[history_next_] = t;
    history_angle_[history_next_] = angle;
    history_next_ = (history_next_ + 1) % kBrakeMonitorHistory;
    if (history_count_ < kBrakeMonitorHistory) ++history_count_;
  }

  void clear_fit() noexcept {
    normal_.setZero();
    moment_.setZero();
    reference_angle_ = Scalar(0);
    samples_ = 0;
  }

  //! First sample after arm(): the direction, the scale, then the history within reach.
  void open_fit(Scalar speed) noexcept {
    fit_open_ = true;
    check_.direction = speed > Scalar(0) ? Scalar(1) : Scalar(-1);
    scale_ = params_.dead_time + params_.brake_lag + params_.window;
    const std::size_t first = (history_next_ + kBrakeMonitorHistory - history_count_) %
                              kBrakeMonitorHistory;
    for (std::size_t i = 0; i < history_count_; ++i) {
      const std::size_t k = (first + i) % kBrakeMonitorHistory;
      if (history_time_[k] >= after<Scalar>(command_time_, -params_.history))
        add(history_time_[k], history_angle_[k]);
    }
  }

  //! Regressors of the model at u = t − t_c, scaled by T so that all are O(1).
  Vector regressors(Scalar u) const noexcept {
    const Scalar td = params_.dead_time;
    const Scalar lag = params_.brake_lag;
    const Scalar s = u > td ? u - td : Scalar(0);
    const Scalar h = u <= td ? Scalar(0.5) * u * u : td * (Scalar(0.5) * td + s);
    const Scalar g = lag > Scalar(0)
                         ? Scalar(0.5) * s * s - lag * s + lag * lag * -std::expm1(-s / lag)
                         : Scalar(0.5) * s * s;
    Vector x;
    x << Scalar(1), u / scale_, h / (scale_ * scale_), -g / (scale_ * scale_);
    return x;
  }

  void add(Time<Scalar> t, Scalar angle) noexcept {
    const Scalar along = check_.direction * angle;
    if (samples_ == 0) reference_angle_ = along;
    const Scalar u = elapsed<Scalar>(t, command_time_);
    const Scalar s = u > params_.dead_time ? u - params_.dead_time : Scalar(0);
    // The known coasting deceleration moved to the measured side.
    const Scalar y = along - reference_angle_ + Scalar(0.5) * params_.coast_deceleration * s * s;
    const Vector x = regressors(u);
    normal_.noalias() += x * x.transpose();
    moment_.noalias() += x * y;
    ++samples_;
  }

  //! Least squares of the samples so far: the deceleration a_c + b̂, its standard deviation
  //! σ_θ·√((XᵀX)⁻¹)_bb and the fitted speed at u.
  bool solve(Scalar u, Scalar& decel, Scalar& speed, Scalar& deviation) const noexcept {
    Matrix a = normal_;
    // A faint prior c ≈ 0 keeps the fit posed without samples before the bridge goes off.
    a(2, 2) += Scalar(1e-6) * (a(0, 0) + Scalar(1));
    const Eigen::LDLT<Matrix> ldlt(a);
    const Vector p = ldlt.solve(moment_);
    const Scalar t2 = scale_ * scale_;
    deviation = Scalar(0);
    if (params_.angle_noise > Scalar(0)) {
      const Vector unit = Vector::Unit(3);
      const Scalar var = ldlt.solve(unit)(3);
      deviation = params_.angle_noise * std::sqrt(var > Scalar(0) ? var : Scalar(0)) / t2;
    }
    const Scalar omega0 = p(1) / scale_;
    const Scalar c = p(2) / t2;
    const Scalar b = p(3) / t2;
    const Scalar td = params_.dead_time;
    const Scalar lag = params_.brake_lag;
    const Scalar s = u > td ? u - td : Scalar(0);
    const Scalar ramp = lag > Scalar(0) ? s + lag * std::expm1(-s / lag) : s;  // ∫ (1 − e^{−s/τ_b})
    decel = params_.coast_deceleration + b;
    speed = omega0 + c * (u < td ? u : td) - params_.coast_deceleration * s - b * ramp;
    return is_finite(decel) && is_finite(speed) && is_finite(deviation);
  }

  BrakeCheck<Scalar> latch(Status s, Time<Scalar> t) noexcept {
    check_.status = s;
    check_.phase = BrakeMonitorPhase::Fault;
    check_.fault_time = t;
    return check_;
  }

  BrakeMonitorParams<Scalar> params_{};
  BrakeCheck<Scalar> check_{};
  Time<Scalar> command_time_{};  // t_c [s]
  Time<Scalar> last_time_{};     // last finite sample instant [s]
  Scalar scale_{1};            // T = τ_d + τ_b + T_w, the fit's time scale [s]
  Scalar reference_angle_{0};  // d·θ of the first sample in the fit [rad]
  std::array<Time<Scalar>, kBrakeMonitorHistory> history_time_{};
  std::array<Scalar, kBrakeMonitorHistory> history_angle_{};
  std::size_t history_count_{0};
  std::size_t history_next_{0};
  Matrix normal_{Matrix::Zero()};  // Σ x·xᵀ
  Vector moment_{Vector::Zero()};  // Σ x·y
  long samples_{0};
  bool has_sample_{false};
  bool fit_open_{false};
  bool configured_{false};
};

}  // namespace predstop
