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
//! white angle noise, far less noisy than differences of a speed estimate — and judges the
//! measured deceleration a_c + b̂ against the threshold a_r = fraction × a_e (a_e the expected
//! one) with its standard deviation σ (the fit's σ_b from the angle noise, widened by the healthy
//! brake's stop-to-stop spread: below). It acts before it declares (IEC 61800-5-2 SS1 wants the
//! reaction early, a false fault stops a healthy machine):
//!
//!   suspicion  from the last sample at or before t_c + τ_d + τ_b + T_w on, every sample:
//!              a_c + b̂ − k_s·σ < a_r (the fit cannot yet rule out a weak brake). Latched until
//!              the fit is precise (below) and the deceleration is again k_s·σ above a_r. It
//!              asks for the safe reaction (motor braking, if configured); it is no fault.
//!   fault      once the fit is precise enough, k_p·σ <= a_e − a_r (a healthy brake that far
//!              from the threshold), every sample: a_c + b̂ + k_f·σ < a_r (the fit is sure of a
//!              weak brake): Status::BrakeFault, latched.
//!
//! (k_s, k_p, k_f = kBrakeMonitorSuspicionMargin, kBrakeMonitorConfidence,
//! kBrakeMonitorFaultMargin; without angle noise σ = 0 and both judge a_c + b̂ < a_r at once.)
//! σ² = σ_b² + σ_a² + (∂b̂/∂τ_b·σ_τ)²: σ_a the spread of a healthy brake's deceleration from
//! stop to stop, σ_τ that of its lag, whose effect on the fit the fit itself gives (the
//! regression of b·∂G/∂τ_b on the regressors: large right after the onset, fading with the
//! samples). Judging ends (phase Stopped, the stop passed) when the fitted speed says the shaft
//! is within two samples of rest, or the estimated speed is at rest: samples of a shaft at rest do
//! not fit the model. A fit that reads rest while it cannot rule out a brake below the threshold
//! under which the shaft would still move (a_c + b̂ − k_s·σ) suspects instead, until the
//! estimated speed is at rest (a slow stop's few noisy samples past the onset read a weak
//! brake's shaft at rest too); from the first such reading on no fault is judged. A stop that
//! ends before the first judgement is not judged. Suspicion comes within τ_d + τ_b + T_w of t_c,
//! whatever the sample period; the fault when the fit is sure.
//!
//! Cost per sample is bounded: the samples of the history within reach are not fitted at once on
//! the first sample after arm() but queued with the new ones, and each update before the first
//! judgement fits a few of them, oldest first: 1 + ⌈backlog / samples left before the first
//! judgement⌉ (at the sample interval of arming), so the backlog is gone by the judgement
//! (`paper`: 60 samples of history, the judgement 23 samples after arming: 4 a sample). The fit
//! sees the same samples in the same order as a fit of the whole history at arming, so its sums
//! and decisions are identical.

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
  //! T_w: the first judgement is at the last sample at or before t_c + τ_d + τ_b + T_w [s]
  Scalar window{Scalar(0.02)};
  //! how far before t_c the fit reaches back, at most kBrakeMonitorHistory samples [s]
  Scalar history{Scalar(0.02)};
  //! σ_θ, rms noise of the angle samples [rad]; > 0 gives the fit's standard deviation σ_b,
  //! which holds the fault until kBrakeMonitorConfidence·σ <= (1 − fraction)·a_e; 0 judges
  //! the fitted deceleration alone
  Scalar angle_noise{0};
  //! σ_a, stop-to-stop standard deviation of a healthy brake's deceleration about a_e [rad/s²]
  Scalar deceleration_std{0};
  //! σ_τ, stop-to-stop standard deviation of the brake lag about τ_b [s]
  Scalar brake_lag_std{0};
  Scalar rest_speed{Scalar(1e-3)};  //!< |ω̂| at or below which the stop is complete [rad/s]
  //! while suspected and on a BrakeFault, ask the drive for motor braking torque
  bool motor_braking{false};
};

//! Samples kept from before the command for the fit (history / Ts, capped here); also the queue
//! of samples not yet fitted after arm().
inline constexpr std::size_t kBrakeMonitorHistory = 64;
//! Standard deviations σ between a healthy brake and the threshold before the fault is judged
//! (with angle_noise > 0).
inline constexpr double kBrakeMonitorConfidence = 3.0;
//! Standard deviations by which a judged deceleration must fall below the threshold to be a
//! fault. A healthy brake's fit is then ≥ 3 + 1.5 = 4.5 σ from it at its first judgement (3.4e-6
//! a sample), where 2.5 + 1 tripped 2 healthy envelope stops in 9600 at 250 Hz (docs/reliability.md);
//! a 30 % brake on `paper` is ~1.5 σ past it then, and the next samples' narrower fit catches the
//! rest.
inline constexpr double kBrakeMonitorFaultMargin = 1.5;
//! Standard deviations within which a deceleration above the threshold is still suspected: the
//! fit must be that sure of a healthy brake, or the drive reacts. At 250 Hz on `paper` the fit's
//! σ at τ_d + τ_b + 20 ms is 5.5–10 rad/s² (by the sample's phase), the threshold 14 from a
//! healthy and from a 30 % brake: a 30 % brake is missed with ≤ 3.4e-4 (3.4 σ; with 1.5, 2e-3
//! missed 1 of 100 envelope stops at 250 Hz), a healthy one suspected in about 60 % of the
//! stops; at 1 kHz (σ ≈ 3.2–4) in ~6 % of synthetic stops, 10.7 % over `paper`'s envelope. A
//! suspicion costs at most the healthy brake's deficit in motor torque (brake_supervision.cpp),
//! nothing without motor braking.
inline constexpr double kBrakeMonitorSuspicionMargin = 2.0;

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
  if (!detail::finite_non_negative(p.deceleration_std) ||
      !detail::finite_non_negative(p.brake_lag_std))
    return Status::InvalidMonitorSpread;
  if (!detail::finite_non_negative(p.rest_speed)) return Status::InvalidRestSpeed;
  return Status::Ok;
}

//! Phase of the brake monitor.
enum class BrakeMonitorPhase : std::uint8_t {
  Idle = 0,  //!< no brake command yet (arm() not called)
  Waiting,   //!< the fit collects samples; from the first judgement on it may suspect
  Checking,  //!< the fit is precise: judging suspicion and fault sample by sample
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
  //! the fit suspects a weak brake (a_c + b̂ − k_s·σ below the threshold): no fault, the drive
  //! may react; cleared once the fit is precise and sure of the brake, and when the stop ends
  bool suspected{false};
  bool motor_braking{false};         //!< ask the drive for braking torque against `direction`
  Scalar direction{0};               //!< direction of the motion being stopped (±1; 0 unknown)
  //! a_c + b̂ along the motion, last judgement; where the fit reads rest but suspects, the
  //! weakest it allows, a_c + b̂ − k_s·σ [rad/s²]
  Scalar measured_deceleration{0};
  Scalar required_deceleration{0};   //!< fraction × a_e [rad/s²]
  //! σ of measured_deceleration: the fit's (angle_noise > 0) and the healthy spread [rad/s²]
  Scalar deceleration_std{0};
  //! speed along the motion of the fit, last judgement (where the fit reads rest but
  //! suspects, under the weakest brake it allows) [rad/s]
  Scalar fitted_speed{0};
  Time<Scalar> suspect_time{};       //!< sample instant the last suspicion began [s]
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
    resting_ = false;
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
    if (std::abs(est.speed) <= params_.rest_speed) return stopped();
    const Scalar u = elapsed<Scalar>(est.time, command_time_);
    // The first judgement: the last sample at or before τ_d + τ_b + T_w (the next one is later).
    const Scalar first = params_.dead_time + params_.brake_lag + params_.window;
    if (!fit_open_) open_fit(est.speed, first - u, dt);
    if (history_count_ == kBrakeMonitorHistory) fit_queued(1);  // room for the new sample
    remember(est.time, est.angle);
    if (u < first && !(dt > Scalar(0) && u + dt > first)) {
      fit_queued(catch_up_);
      return check_;
    }
    fit_queued(history_count_);
    Scalar decel = 0;
    Scalar speed = 0;
    Scalar deviation = 0;
    if (!solve(u, decel, speed, deviation)) return latch(Status::NonFiniteMeasurement, est.time);
    check_.measured_deceleration = decel;
    check_.deceleration_std = deviation;
    check_.fitted_speed = speed;
    const Scalar required = check_.required_deceleration;
    const bool unsure = decel - Scalar(kBrakeMonitorSuspicionMargin) * deviation < required;
    // Within two samples of rest by the fit: later samples of a shaft at rest do not fit.
    const Scalar ending = Scalar(2) * dt * (decel > Scalar(0) ? decel : Scalar(0));
    if (speed <= ending || resting_) {
      // The fit reads rest: from here samples may be of a shaft at rest, which do not fit, so
      // no fault is judged. But a noisy fit of a slow stop reads a weak brake's shaft at rest
      // too (its few samples past the onset curve too much). Under the weakest brake the fit
      // allows, a_lo = a_c + b̂ − k_s·σ, the fitted speed would be speed + k_s·σ·∫(1 − e^{−s/τ_b}):
      // while a_lo is below the threshold and that shaft still moves, suspect, and let the
      // drive react to that brake (its deceleration and speed); the estimated speed's rest ends
      // the stop.
      resting_ = true;
      const Scalar weakest = decel - Scalar(kBrakeMonitorSuspicionMargin) * deviation;
      const Scalar moving =
          speed + Scalar(kBrakeMonitorSuspicionMargin) * deviation * brake_ramp(u);
      if (!unsure || !(moving > Scalar(0))) return stopped();
      suspect(est.time);
      check_.measured_deceleration = weakest;
      check_.fitted_speed = moving;
      check_.motor_braking = params_.motor_braking;
      return check_;
    }
    // Precise enough to tell a healthy brake from the threshold: the fault may be judged.
    const bool precise = Scalar(kBrakeMonitorConfidence) * deviation <=
                         params_.expected_deceleration - required;
    if (unsure)
      suspect(est.time);
    else if (precise)
      check_.suspected = false;
    if (precise) {
      check_.phase = BrakeMonitorPhase::Checking;
      if (decel + Scalar(kBrakeMonitorFaultMargin) * deviation < required) {
        suspect(est.time);
        latch(Status::BrakeFault, est.time);
      }
    }
    check_.motor_braking = params_.motor_braking && check_.suspected;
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

  //! The stop passed: nothing left to react to (a suspicion's time stays in suspect_time).
  const BrakeCheck<Scalar>& stopped() noexcept {
    check_.phase = BrakeMonitorPhase::Stopped;
    check_.suspected = false;
    check_.motor_braking = false;
    return check_;
  }

  void suspect(Time<Scalar> t) noexcept {
    if (!check_.suspected) check_.suspect_time = t;
    check_.suspected = true;
  }

  void remember(Time<Scalar> t, Scalar angle) noexcept {
    history_time_[history_next_] = t;
    history_angle_[history_next_] = angle;
    history_next_ = (history_next_ + 1) % kBrakeMonitorHistory;
    if (history_count_ < kBrakeMonitorHistory) ++history_count_;
  }

  void clear_fit() noexcept {
    normal_.setZero();
    moment_.setZero();
    lag_moment_.setZero();
    reference_angle_ = Scalar(0);
    samples_ = 0;
  }

  //! Ring index of the i-th oldest queued sample.
  std::size_t queued(std::size_t i) const noexcept {
    return (history_next_ + kBrakeMonitorHistory - history_count_ + i) % kBrakeMonitorHistory;
  }

  //! First sample after arm(): the direction, the scale, the history out of reach dropped (the
  //! instants do not decrease: a binary search for the first at or after t_c − history) and the
  //! samples to fit per update, with `left` [s] to the first judgement at the interval dt.
  void open_fit(Scalar speed, Scalar left, Scalar dt) noexcept {
    fit_open_ = true;
    check_.direction = speed > Scalar(0) ? Scalar(1) : Scalar(-1);
    scale_ = params_.dead_time + params_.brake_lag + params_.window;
    const Time<Scalar> reach = after<Scalar>(command_time_, -params_.history);
    std::size_t lo = 0, hi = history_count_;
    while (lo < hi) {
      const std::size_t mid = lo + (hi - lo) / 2;
      if (history_time_[queued(mid)] >= reach)
        hi = mid;
      else
        lo = mid + 1;
    }
    history_count_ -= lo;
    const Scalar ahead = dt > Scalar(0) ? left / dt : Scalar(0);  // samples before the judgement
    const std::size_t n = ahead >= Scalar(kBrakeMonitorHistory)
                              ? kBrakeMonitorHistory
                              : (ahead >= Scalar(1) ? static_cast<std::size_t>(ahead) : 1);
    catch_up_ = 1 + (history_count_ + n - 1) / n;
  }

  //! Fit up to n queued samples, oldest first.
  void fit_queued(std::size_t n) noexcept {
    for (; n > 0 && history_count_ > 0; --n) {
      const std::size_t k = queued(0);
      --history_count_;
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
    if (params_.brake_lag_std > Scalar(0)) lag_moment_.noalias() += x * lag_sensitivity(s);
    ++samples_;
  }

  //! ∂(d·θ)/∂τ_b of a healthy brake at s: −b_e·∂G/∂τ_b, b_e = a_e − a_c [rad/s].
  Scalar lag_sensitivity(Scalar s) const noexcept {
    const Scalar lag = params_.brake_lag;
    const Scalar b = params_.expected_deceleration - params_.coast_deceleration;
    if (!(lag > Scalar(0))) return b * s;  // ∂G/∂τ_b = −s at τ_b = 0
    const Scalar e = std::exp(-s / lag);
    return -b * (-s + Scalar(2) * lag * (Scalar(1) - e) - s * e);
  }

  //! Least squares of the samples so far: the deceleration a_c + b̂, its standard deviation σ
  //! (σ_θ·√((XᵀX)⁻¹)_bb, σ_a and the lag's share, in quadrature) and the fitted speed at u.
  bool solve(Scalar u, Scalar& decel, Scalar& speed, Scalar& deviation) const noexcept {
    Matrix a = normal_;
    // A faint prior c ≈ 0 keeps the fit posed without samples before the bridge goes off.
    a(2, 2) += Scalar(1e-6) * (a(0, 0) + Scalar(1));
    const Eigen::LDLT<Matrix> ldlt(a);
    const Vector p = ldlt.solve(moment_);
    const Scalar t2 = scale_ * scale_;
    Scalar variance = params_.deceleration_std * params_.deceleration_std;
    if (params_.angle_noise > Scalar(0)) {
      const Vector unit = Vector::Unit(3);
      const Scalar var = ldlt.solve(unit)(3);
      const Scalar fit = params_.angle_noise * std::sqrt(var > Scalar(0) ? var : Scalar(0)) / t2;
      variance += fit * fit;
    }
    if (params_.brake_lag_std > Scalar(0)) {  // b̂'s shift per unit of lag error, times σ_τ
      const Scalar shift = ldlt.solve(lag_moment_)(3) / t2 * params_.brake_lag_std;
      variance += shift * shift;
    }
    deviation = std::sqrt(variance);
    const Scalar omega0 = p(1) / scale_;
    const Scalar c = p(2) / t2;
    const Scalar b = p(3) / t2;
    const Scalar td = params_.dead_time;
    const Scalar s = u > td ? u - td : Scalar(0);
    decel = params_.coast_deceleration + b;
    speed = omega0 + c * (u < td ? u : td) - params_.coast_deceleration * s - b * brake_ramp(u);
    return is_finite(decel) && is_finite(speed) && is_finite(deviation);
  }

  //! ∫ (1 − e^{−s/τ_b}) ds from the brake's onset (s = u − τ_d) to u: the speed a unit of brake
  //! deceleration has taken by u [s].
  Scalar brake_ramp(Scalar u) const noexcept {
    const Scalar td = params_.dead_time;
    const Scalar lag = params_.brake_lag;
    const Scalar s = u > td ? u - td : Scalar(0);
    return lag > Scalar(0) ? s + lag * std::expm1(-s / lag) : s;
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
  std::size_t catch_up_{1};  // queued samples fitted per update before the first judgement
  Matrix normal_{Matrix::Zero()};  // Σ x·xᵀ
  Vector moment_{Vector::Zero()};  // Σ x·y
  Vector lag_moment_{Vector::Zero()};  // Σ x·∂y/∂τ_b (brake_lag_std > 0)
  long samples_{0};
  bool has_sample_{false};
  bool fit_open_{false};
  bool resting_{false};  // the fit has read the shaft within two samples of rest
  bool configured_{false};
};

}  // namespace predstop
