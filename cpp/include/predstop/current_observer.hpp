#pragma once
//! \file current_observer.hpp
//! Observer that uses the drive's input: the acceleration comes from the measured motor current
//! through the motor model, α_u = (K_t i − B ω̂ − T_f(ω̂) sgn ω̂ − T_L)/J (eq. 1) with the Stribeck
//! curve T_f(ω) = T_c + (T_s − T_c)·e^{−(ω/ω_s)²} (T_s <= T_c: Coulomb only), plus a slow
//! disturbance state d that absorbs what the model misses (load, friction and inertia errors,
//! current offset). A speed-loop transient therefore no longer biases ω̂, as it does in a
//! tracking loop that must infer the acceleration from its own innovations.
//! State x = (θ, ω, d), per sample:
//!   predict θ ← θ + ω Ts + ½(α_u(i_θ) + d) Ts², ω ← ω + (α_u(i_ω) + d) Ts
//!   correct e = θ_m − θ: θ += k1 e, ω += k2 e, d += k3 e
//! with the gains that place the error poles at z = p, p, p_d (p = e^{−bw·Ts}, p_d = e^{−bw_d·Ts};
//! deadbeat-free α-β-γ form). For poles r1..r3 with elementary sums s1, s2, s3 the error matrix
//! (I − K·[1 0 0])·F has z³ − (3 − k1 − Ts k2 − Ts² k3/2) z² + … , so
//!   k1 = 1 − s3,  k2 = (3 − s1 − s2 + 3 s3)/(2Ts),  k3 = (1 − r1)(1 − r2)(1 − r3)/Ts²,
//! which for a triple pole is k1 = 1 − p³, k2 = 3(1 − p)²(1 + p)/(2Ts), k3 = (1 − p)³/Ts².
//! A disturbance pole slower than the angle/speed pair (bw_d < bw) passes less angle noise into
//! ω̂ through d̂ (at bw = 30, 1 kHz, 0.057° white noise: 0.46 °/s rms with bw_d = bw, 0.24 with
//! bw_d = 5 rad/s), at the price of a slower answer to a load the model misses. Between samples the
//! drive holds its voltage, so the current moves from i_k−1 towards its settled value i_∞ with
//! the electrical time constant τ_e = L/R: i(s) = i_∞ + (i_k−1 − i_∞)e^{−s/τ_e}, i_∞ from the
//! measured i_k. i_ω and i_θ are that current's averages weighted as the speed and the angle
//! integrate it (exact for any Ts; τ_e = 0 is the quasi-static limit i_ω = i_θ = i_k). While the shaft
//! sticks (|ω̂| below stick_speed and the motor torque within the breakaway band, T_s or T_c)
//! α_u = 0. Without the breakaway a start through static friction reads as a shaft that moves
//! early: ω̂ ran +0.95 °/s ahead 30 ms into a `paper` start (T_s = 1.5 T_c).
//! The angle is measured L (latency) before the sample instant, so the state (θ, ω, d) is that of
//! t − L, and the current that moved it over a sample is the path L earlier: i_ω and i_θ are
//! taken from the kept paths of the last samples, L/Ts samples back (linear between two; up to
//! kCurrentDelaySamples − 2 whole samples). Without that delay the current led the angle by L: at
//! the end of a 25 rad/s² drop to a creep speed ω̂ ran 1.5 °/s ahead for ~60 ms at L = 1 ms.
//! Outlier gating and latency extrapolation as in the tracking observer (observer.hpp); a time
//! that does not increase is skipped and re-acquired after a few, as in the Kalman observer.
//! Optionally the pole narrows while the shaft keeps moving (cruise_bandwidth, narrowing_time):
//! the start needs the wide one, the cruise passes less angle noise into ω̂ with the narrow one.
//! Optionally the current comes from the drive's voltage (current_correction_bandwidth ω_c > 0
//! and update() given the voltage applied since the last sample): i_∞ = (V − K_e ω̂)/R + b̂ (eq. 2
//! at rest of L di/dt), the path from the last sample's î as above, and the measured current
//! corrects the model's î_k through a first-order filter, r = i_m − î_k, b̂ += g r, î_k += g r
//! (g = 1 − e^{−ω_c Ts}). The measurement's white noise then reaches α_u through g instead of
//! whole: at 250 Hz with 5 mA rms the pole can narrow and ω̂'s error halves. R, K_e errors and
//! the current offset end up in b̂ (DC) or, faster than ω_c, in d̂.

#include <array>
#include <cmath>
#include <cstddef>
#include <limits>

#include "predstop/detail/current_path.hpp"
#include "predstop/detail/validate.hpp"
#include "predstop/detail/latency.hpp"
#include "predstop/types.hpp"

namespace predstop {

template <class Scalar>
struct CurrentObserverParams {
  Scalar bandwidth{Scalar(60)};        //!< bw [rad/s]: the triple error pole at e^{−bw·Ts}
  //! bw_c [rad/s]: with 0 < bw_c < bw the pole narrows from bw to bw_c as the shaft keeps
  //! moving, bw(τ) = bw_c + (bw − bw_c)·e^{−τ/T_n}, τ the time since |ω̂| rose to stick_speed;
  //! 0 = bw throughout
  Scalar cruise_bandwidth{0};
  Scalar narrowing_time{0};            //!< T_n of that narrowing [s]
  //! bw_d [rad/s]: the disturbance state's own error pole e^{−bw_d·Ts}, fixed while bw narrows;
  //! 0 = the triple pole at bw
  Scalar disturbance_bandwidth{0};
  //! g [σ]: with bw_d > 0, the d pole widens towards bw while the innovations' mean (over
  //! kInnovationWindow) stands more than g of its own σ from zero (an acceleration the model
  //! misses: a load step, an inertia error during a ramp), fully at 2g; 0 = bw_d always
  Scalar disturbance_gate{0};
  //! ω_h [rad/s]: from the breakaway until |ω̂| reaches ω_h, d̂ is held (not corrected); 0 = never
  Scalar disturbance_hold_speed{0};
  //! T_h [s]: d̂ is also held for T_h from the breakaway, however fast the shaft already is: on a
  //! fast ramp ω_h comes within 20 ms, while the start's error in (θ̂, ω̂) (the shaft's presliding
  //! runs ahead of the Stribeck curve) takes ~4/bw to decay, and d̂ would learn it; 0 = by ω_h alone
  Scalar disturbance_hold_time{0};
  Scalar sample_period{Scalar(1e-3)};  //!< Ts [s]
  Scalar latency{0};                   //!< measurement age compensated by extrapolation [s]
  Scalar inertia{Scalar(5e-4)};        //!< J of the motor model [kg·m²]
  Scalar torque_constant{Scalar(0.02)};  //!< K_t [N·m/A]
  Scalar coulomb_torque{0};            //!< T_c [N·m]
  Scalar viscous_coefficient{0};       //!< B [N·m·s/rad]
  //! T_s, breakaway torque [N·m]; at or below T_c (e.g. 0) the friction is Coulomb only, so an
  //! identified T_c above the configured T_s needs no second change
  Scalar static_torque{0};
  Scalar stribeck_speed{Scalar(0.1)};  //!< ω_s of the Stribeck curve [rad/s]
  Scalar load_torque{0};               //!< T_L along +θ [N·m]
  Scalar stick_speed{Scalar(0.02)};    //!< |ω̂| below which the shaft may be stuck [rad/s]
  Scalar electrical_time_constant{0};  //!< τ_e = L/R of the motor [s]; 0 = quasi-static
  Scalar resistance{Scalar(2)};        //!< R of the voltage model [Ω] (with ω_c > 0)
  Scalar back_emf{Scalar(0.02)};       //!< K_e of the voltage model [V·s/rad] (with ω_c > 0)
  //! ω_c [rad/s]: the measured current corrects the voltage model's current through a filter at
  //! ω_c (see the file comment); 0 = the measured current as it is, voltage or not
  Scalar current_correction_bandwidth{0};
  Scalar outlier_gate{0};              //!< |innovation| above which a sample is skipped [rad]; 0 = off
  int max_consecutive_outliers{3};     //!< after this many skipped samples, re-lock on the data
};

//! The torque the motor must exceed to move a shaft at rest: T_s when above T_c, else T_c [N·m].
template <class Scalar>
inline Scalar breakaway_torque(const CurrentObserverParams<Scalar>& p) noexcept {
  return p.static_torque > p.coulomb_torque ? p.static_torque : p.coulomb_torque;
}

template <class Scalar>
inline Status validate(const CurrentObserverParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!detail::finite_positive(p.bandwidth) || p.bandwidth * p.sample_period > Scalar(0.5))
    return Status::InvalidBandwidth;
  // Every parameter must be a number even while the feature using it is off, so that params()
  // never holds a NaN that a later switch-on (or a copy into another component) would carry.
  if (!detail::finite_non_negative(p.cruise_bandwidth) || p.cruise_bandwidth > p.bandwidth ||
      !detail::finite_non_negative(p.narrowing_time) ||
      (p.cruise_bandwidth > Scalar(0) && !detail::finite_positive(p.narrowing_time)))
    return Status::InvalidCruiseBandwidth;
  if (!detail::finite_non_negative(p.disturbance_bandwidth) ||
      p.disturbance_bandwidth * p.sample_period > Scalar(0.5) ||
      !detail::finite_non_negative(p.disturbance_gate))
    return Status::InvalidDisturbanceBandwidth;
  if (!detail::finite_non_negative(p.disturbance_hold_speed)) return Status::InvalidDisturbanceHold;
  if (!detail::finite_non_negative(p.disturbance_hold_time))
    return Status::InvalidDisturbanceHoldTime;
  if (!detail::finite_non_negative(p.latency)) return Status::InvalidLatency;
  if (!detail::finite_positive(p.inertia)) return Status::InvalidInertia;
  if (!detail::finite_positive(p.torque_constant)) return Status::InvalidTorqueConstant;
  if (!detail::finite_non_negative(p.coulomb_torque) ||
      !detail::finite_non_negative(p.viscous_coefficient) ||
      !detail::finite_non_negative(p.stick_speed))
    return Status::InvalidFriction;
  if (!detail::finite_non_negative(p.static_torque) || !detail::finite_positive(p.stribeck_speed) ||
      !is_finite(p.static_torque / p.inertia))
    return Status::InvalidStaticFriction;
  if (!is_finite(p.load_torque)) return Status::InvalidLoadTorque;
  // The friction and load accelerations must be numbers, and so must their extrapolation over
  // the latency: (|T_L| + T_c)/J or its ·L² overflowing (T_L = −3e38 in float, L = 1e23 s) would
  // make every estimate infinite, at rest already.
  if (!is_finite(p.coulomb_torque / p.inertia)) return Status::InvalidFriction;
  const Scalar rest_acceleration = (std::abs(p.load_torque) + breakaway_torque(p)) / p.inertia;
  if (!is_finite(rest_acceleration)) return Status::InvalidLoadTorque;
  if (!is_finite(rest_acceleration * p.latency * p.latency)) return Status::InvalidLatency;
  if (!detail::finite_non_negative(p.electrical_time_constant))
    return Status::InvalidElectricalTimeConstant;
  if (!detail::finite_non_negative(p.current_correction_bandwidth) ||
      p.current_correction_bandwidth * p.sample_period > Scalar(0.5))
    return Status::InvalidCurrentCorrection;
  if (!is_finite(p.resistance)) return Status::InvalidResistance;
  if (!is_finite(p.back_emf)) return Status::InvalidBackEmf;
  if (p.current_correction_bandwidth > Scalar(0)) {
    if (!detail::finite_positive(p.resistance)) return Status::InvalidResistance;
    if (!detail::finite_positive(p.back_emf) || !is_finite(p.back_emf / p.resistance))
      return Status::InvalidBackEmf;
  }
  if (!detail::finite_non_negative(p.outlier_gate)) return Status::InvalidOutlierGate;
  if (p.max_consecutive_outliers < 1) return Status::InvalidMaxConsecutiveOutliers;
  return Status::Ok;
}

//! Averaging time of the innovations' mean and mean square for disturbance_gate [s]. Over 1/bw
//! (33 ms) instead, the start's unmodeled presliding and the colored angle noise widened the
//! pole often enough to cost the envelope p99 0.070 → 0.102°; over 0.1 s a `load-step` stop is as
//! exact as with the triple pole (p99 0.94° against 0.92°; 5.2° with the slow pole alone).
inline constexpr double kInnovationWindow = 0.1;

//! Current paths kept for the latency: L up to kCurrentDelaySamples − 2 samples is delayed
//! exactly (interpolated), a longer one by that much.
inline constexpr std::size_t kCurrentDelaySamples = 4;

//! The correction gains a current-input observer applies to the innovation e = θ_m − θ̂.
template <class Scalar>
struct CurrentObserverGains {
  Scalar angle{0};        //!< k1 [1]
  Scalar speed{0};        //!< k2 [1/s]
  Scalar disturbance{0};  //!< k3 [1/s²]
};

template <class Scalar>
class CurrentObserver {
 public:
  Status configure(const CurrentObserverParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    pole_d_bandwidth_ = std::numeric_limits<Scalar>::quiet_NaN();
    if (configured_) {
      const Scalar ts = params_.sample_period;
      // Weights of the current's exponential approach over one sample (see the file comment).
      path_ = detail::CurrentPath<Scalar>::of(params_.electrical_time_constant, ts);
      correction_gain_ = Scalar(1) - std::exp(-params_.current_correction_bandwidth * ts);
      const Scalar delay = params_.latency / ts;  // L in samples
      constexpr std::size_t kMostWhole = kCurrentDelaySamples - 2;
      if (!(delay < Scalar(kMostWhole))) {
        delay_whole_ = kMostWhole;
        delay_fraction_ = Scalar(1);
      } else {
        delay_whole_ = static_cast<std::size_t>(delay);
        delay_fraction_ = delay - Scalar(delay_whole_);
      }
      // e^{−r²} rounds to 0 once r² > 1 − ln(smallest positive Scalar): no libm call there
      const Scalar smallest = std::numeric_limits<Scalar>::has_denorm == std::denorm_present
                                  ? std::numeric_limits<Scalar>::denorm_min()
                                  : std::numeric_limits<Scalar>::min();
      stribeck_cutoff_ = Scalar(1) - std::log(smallest);
    }
    reset();
    return s;
  }

  //! Forget the state; the next update() initializes on its measurement at rest.
  void reset() noexcept {
    initialized_ = false;
    angle_ = speed_ = disturbance_ = Scalar(0);
    current_ = current_bias_ = Scalar(0);
    outliers_ = 0;
    stale_ = 0;
    moving_ = false;
    held_ = false;
    broken_away_ = false;
    breakaway_time_ = Time<Scalar>{};
    moving_since_ = Time<Scalar>{};
    pair_bandwidth_ = configured_ ? params_.bandwidth : Scalar(0);
    innovation_mean_ = innovation_power_ = innovation_weight_ = Scalar(0);
    if (configured_) gains(params_.bandwidth, params_.disturbance_bandwidth);  // until it moves
    faulted_ = false;
  }

  //! One sample: the (unwrapped) angle measured `latency` before `time` and the motor current
  //! measured at `time` [A]. Non-finite input, or input so large that the estimate would not be
  //! finite, latches a fault (Status::Fault, last finite estimate kept). A time that does not
  //! increase skips the sample (Status::NonIncreasingTime); after max_consecutive_outliers such
  //! samples in a row the observer re-initializes on the next one, so it never freezes.
  Status update(Time<Scalar> time, Scalar measured_angle, Scalar measured_current) noexcept {
    return update(time, measured_angle, measured_current,
                  std::numeric_limits<Scalar>::quiet_NaN());
  }

  //! The same with the voltage the drive applied to the motor since the last sample [V] (NaN:
  //! none known, e.g. the bridge off: the measured current alone, as above); it is used when
  //! current_correction_bandwidth > 0. An infinite voltage latches the fault.
  Status update(Time<Scalar> time, Scalar measured_angle, Scalar measured_current,
                Scalar applied_voltage) noexcept {
    if (!configured_ || faulted_ || !is_finite(time) || !is_finite(measured_angle) ||
        !is_finite(measured_current) || std::isinf(applied_voltage)) {
      faulted_ = true;
      return Status::Fault;
    }
    // A finite but huge current, angle, voltage or latency can overflow the state or its
    // extrapolation: keep the last finite estimate and latch the fault, as the tracking
    // observer does.
    const Time<Scalar> saved_time = time_;
    const Scalar saved[5] = {angle_, speed_, disturbance_, current_, current_bias_};
    const bool was_initialized = initialized_;
    const Status status = observe(time, measured_angle, measured_current, applied_voltage);
    const Estimate<Scalar> e = estimate();
    if (is_finite(angle_) && is_finite(speed_) && is_finite(disturbance_) && is_finite(current_) &&
        is_finite(current_bias_) && is_finite(e.angle) && is_finite(e.speed) &&
        is_finite(e.acceleration))
      return status;
    time_ = saved_time;
    angle_ = saved[0];
    speed_ = saved[1];
    disturbance_ = saved[2];
    current_ = saved[3];
    current_bias_ = saved[4];
    initialized_ = was_initialized;
    faulted_ = true;
    return Status::Fault;
  }

  //! Estimate extrapolated over the latency to the sample instant; ε = α_u(i_k) + d̂.
  Estimate<Scalar> estimate() const noexcept {
    return detail::extrapolated_over_latency(time_, angle_, speed_, acceleration(),
                                             params_.latency);
  }

  //! ε̂ at the last sample: the current's acceleration plus the disturbance [rad/s²].
  Scalar acceleration() const noexcept {
    return input_acceleration(current_, speed_) + disturbance_;
  }
  //! d̂, the acceleration the motor model does not explain [rad/s²].
  Scalar disturbance() const noexcept { return disturbance_; }
  //! î, the motor current of the last sample the observer used [A]: the measured one, or the
  //! voltage model's corrected by it (current_correction_bandwidth).
  Scalar current() const noexcept { return current_; }
  //! b̂, the measured current's mean excess over the voltage model [A] (0 without one).
  Scalar current_bias() const noexcept { return current_bias_; }
  bool faulted() const noexcept { return faulted_; }
  bool initialized() const noexcept { return initialized_; }
  const CurrentObserverParams<Scalar>& params() const noexcept { return params_; }
  //! The gains of the last correction (k3 = 0 while d̂ is held).
  CurrentObserverGains<Scalar> correction_gains() const noexcept { return {k1_, k2_, k3_}; }

 private:
  //! (Re-)initialize on a measurement at rest (as after reset()).
  Status start(Time<Scalar> time, Scalar measured_angle, Scalar measured_current) noexcept {
    time_ = time;
    angle_ = measured_angle;
    current_ = measured_current;
    past_speed_current_.fill(measured_current);
    past_angle_current_.fill(measured_current);
    speed_ = disturbance_ = Scalar(0);
    outliers_ = 0;
    stale_ = 0;
    initialized_ = true;
    return Status::Ok;
  }

  //! The observer step proper (prediction, gate, correction).
  Status observe(Time<Scalar> time, Scalar measured_angle, Scalar measured_current,
                 Scalar applied_voltage) noexcept {
    if (!initialized_) return start(time, measured_angle, measured_current);
    if (!(time > time_)) {
      if (stale_ < params_.max_consecutive_outliers) {
        ++stale_;
        return Status::NonIncreasingTime;
      }
      // A forward time glitch or a clock reset would skip every later sample: acquire afresh.
      return start(time, measured_angle, measured_current);
    }
    stale_ = 0;
    time_ = time;
    const Scalar ts = params_.sample_period;
    // The current's path over the sample: settled value i_∞, then its speed and angle averages.
    const bool modeled = params_.current_correction_bandwidth > Scalar(0) &&
                         !std::isnan(applied_voltage);
    const Scalar settled =
        modeled ? (applied_voltage - params_.back_emf * speed_) / params_.resistance + current_bias_
                : path_.settled(current_, measured_current);
    const Scalar start = current_ - settled;
    // This sample's path kept; the state at t − L moves with the one L earlier.
    past_next_ = (past_next_ + 1) % kCurrentDelaySamples;
    past_speed_current_[past_next_] = settled + path_.speed * start;
    past_angle_current_[past_next_] = settled + path_.angle * start;
    Scalar friction = Scalar(-1);  // T_f(ω̂), once for both averages (same ω̂)
    const Scalar a_speed =
        input_acceleration(delayed(past_speed_current_), speed_, friction) + disturbance_;
    const Scalar a_angle =
        input_acceleration(delayed(past_angle_current_), speed_, friction) + disturbance_;
    if (modeled) {  // the model's î_k, corrected by the measurement through g
      const Scalar correction =
          correction_gain_ * (measured_current - (settled + start * path_.settle));
      current_bias_ += correction;
      current_ = settled + start * path_.settle + correction;
    } else {
      current_ = measured_current;
    }
    angle_ += (speed_ + Scalar(0.5) * a_angle * ts) * ts;
    speed_ += a_speed * ts;
    const Scalar innovation = measured_angle - angle_;
    const bool outside = params_.outlier_gate > Scalar(0) &&
                         std::abs(innovation) > params_.outlier_gate;
    if (outside && outliers_ < params_.max_consecutive_outliers) {
      ++outliers_;
      return Status::OutlierRejected;
    }
    outliers_ = 0;
    if (outside) {
      angle_ = measured_angle;  // re-lock: the jump persisted, it is real
      return Status::Ok;
    }
    // The poles of this sample: the pair's (narrowing) and the disturbance's (gated).
    const bool narrowing = narrow(time);
    const bool holding = holds_disturbance(measured_current, time);
    if (narrowing || gated() || holding || held_) {
      const Scalar pole_d = disturbance_pole(innovation);
      gains(pair_bandwidth_, pole_d);
    }
    held_ = holding;
    if (holding) pair_gains(pair_bandwidth_);
    angle_ += k1_ * innovation;
    speed_ += k2_ * innovation;
    disturbance_ += k3_ * innovation;
    return Status::Ok;
  }

  //! The kept path's average L back: (1 − f)·of sample k − n + f·of k − n − 1, L/Ts = n + f.
  Scalar delayed(const std::array<Scalar, kCurrentDelaySamples>& past) const noexcept {
    const std::size_t newer =
        (past_next_ + kCurrentDelaySamples - delay_whole_) % kCurrentDelaySamples;
    const std::size_t older = (newer + kCurrentDelaySamples - 1) % kCurrentDelaySamples;
    return (Scalar(1) - delay_fraction_) * past[newer] + delay_fraction_ * past[older];
  }

  //! α_u = (K_t i − B ω − T_f(ω) sgn ω − T_L)/J; 0 while stuck (friction balances the torque).
  Scalar input_acceleration(Scalar current, Scalar speed) const noexcept {
    Scalar friction = Scalar(-1);
    return input_acceleration(current, speed, friction);
  }

  //! The same, with T_f(ω) from `friction` when it is >= 0, else computed into it: the calls of
  //! one sample at the same ω share the Stribeck curve's exp.
  Scalar input_acceleration(Scalar current, Scalar speed, Scalar& friction) const noexcept {
    const CurrentObserverParams<Scalar>& p = params_;
    const Scalar drive = p.torque_constant * current - p.load_torque;
    if (std::abs(speed) < p.stick_speed && std::abs(drive) <= breakaway_torque(p)) return Scalar(0);
    const Scalar friction_sign = speed != Scalar(0) ? sign(speed) : sign(drive);
    if (friction < Scalar(0)) friction = friction_torque(speed);
    return (drive - p.viscous_coefficient * speed - friction * friction_sign) / p.inertia;
  }

  //! T_f(ω) = T_c + (T_s − T_c)·e^{−(ω/ω_s)²} (the Stribeck curve; T_c alone for T_s <= T_c).
  Scalar friction_torque(Scalar speed) const noexcept {
    const CurrentObserverParams<Scalar>& p = params_;
    Scalar friction = p.coulomb_torque;
    if (p.static_torque > p.coulomb_torque) {
      const Scalar r = speed / p.stribeck_speed;
      const Scalar r2 = r * r;
      // past the cutoff the exp is 0 (a NaN still goes through it)
      if (!(r2 > stribeck_cutoff_))
        friction += (p.static_torque - p.coulomb_torque) * std::exp(-r2);
    }
    return friction;
  }

  //! The gains that place the error poles at p, p, p_d (p = e^{−bw·Ts}, p_d = e^{−bw_d·Ts}; bw_d
  //! = 0: p_d = p; see the file comment).
  void gains(Scalar bw, Scalar bw_d) noexcept {
    const Scalar ts = params_.sample_period;
    const Scalar p = std::exp(-bw * ts);
    // p_d's bandwidth changes only while the gate opens: its exp is kept from the last sample.
    if (!(bw_d == pole_d_bandwidth_)) {
      pole_d_bandwidth_ = bw_d;
      pole_d_ = std::exp(-bw_d * ts);
    }
    const Scalar pd = bw_d > Scalar(0) ? pole_d_ : p;
    const Scalar s1 = Scalar(2) * p + pd;
    const Scalar s2 = p * p + Scalar(2) * p * pd;
    const Scalar s3 = p * p * pd;
    const Scalar q = Scalar(1) - p;
    k1_ = Scalar(1) - s3;
    k2_ = (Scalar(3) - s1 - s2 + Scalar(3) * s3) / (Scalar(2) * ts);
    k3_ = q * q * (Scalar(1) - pd) / (ts * ts);
  }

  //! bw(τ) of the angle/speed pair while the shaft moves (see cruise_bandwidth), into
  //! pair_bandwidth_; back to bw when it sticks. The start (breakaway, the speed loop's
  //! transient) needs the wide pole, the cruise the narrow one. The d pole stays at
  //! disturbance_bandwidth (narrowing it from bw as well, over 0.1 s, was worse on every
  //! acceptance sweep of the envelope: p99 0.069–0.117° → 0.082–0.154°). Returns whether the
  //! gains must follow (narrowing configured, and the pair's pole moved or came back).
  bool narrow(Time<Scalar> time) noexcept {
    const CurrentObserverParams<Scalar>& p = params_;
    if (!(p.cruise_bandwidth > Scalar(0))) return false;
    if (std::abs(speed_) < p.stick_speed) {
      const bool was_moving = moving_;
      pair_bandwidth_ = p.bandwidth;
      moving_ = false;
      return was_moving;
    }
    if (!moving_) {
      moving_ = true;
      moving_since_ = time;
    }
    const Scalar tau = elapsed<Scalar>(time, moving_since_);
    pair_bandwidth_ =
        p.cruise_bandwidth + (p.bandwidth - p.cruise_bandwidth) * std::exp(-tau / p.narrowing_time);
    return true;
  }

  //! Whether d̂ is held this sample: the shaft has broken away (not stuck), and |ω̂| < ω_h or
  //! less than T_h has passed since the breakaway (the first sample not stuck).
  bool holds_disturbance(Scalar current, Time<Scalar> time) noexcept {
    const CurrentObserverParams<Scalar>& p = params_;
    const Scalar drive = p.torque_constant * current - p.load_torque;
    if (std::abs(speed_) < p.stick_speed && std::abs(drive) <= breakaway_torque(p)) {
      broken_away_ = false;  // stuck: the next breakaway starts the hold afresh
      return false;
    }
    if (!broken_away_) {
      broken_away_ = true;
      breakaway_time_ = time;
    }
    const bool slow = p.disturbance_hold_speed > Scalar(0) && std::abs(speed_) < p.disturbance_hold_speed;
    return slow || elapsed<Scalar>(time, breakaway_time_) < p.disturbance_hold_time;
  }

  //! The (θ, ω) pair's gains for a double pole at p = e^{−bw·Ts} with d̂ held (k3 = 0).
  void pair_gains(Scalar bw) noexcept {
    const Scalar ts = params_.sample_period;
    const Scalar q = Scalar(1) - std::exp(-bw * ts);
    k1_ = q * (Scalar(2) - q);  // 1 − p²
    k2_ = q * q / ts;           // (1 − p)²/Ts
    k3_ = Scalar(0);
  }

  //! A slow d pole with its gate (disturbance_gate and disturbance_bandwidth > 0).
  bool gated() const noexcept {
    return params_.disturbance_gate > Scalar(0) && params_.disturbance_bandwidth > Scalar(0);
  }

  //! bw_d of this sample while the innovations are biased (see disturbance_gate): their mean m
  //! and mean square ⟨e²⟩, both over kInnovationWindow (β = Ts/T), give z = |m|/σ_m with
  //! σ_m² = ⟨e²⟩·β/(2 − β), the variance of that mean for white innovations;
  //! bw_d(z) = bw_d + (bw − bw_d)·clamp(z/g − 1, 0, 1). Without the gate: bw_d.
  Scalar disturbance_pole(Scalar innovation) noexcept {
    const CurrentObserverParams<Scalar>& p = params_;
    if (!gated()) return p.disturbance_bandwidth;
    const Scalar beta = std::min(Scalar(1), p.sample_period / Scalar(kInnovationWindow));
    innovation_mean_ += beta * (innovation - innovation_mean_);
    innovation_power_ += beta * (innovation * innovation - innovation_power_);
    innovation_weight_ += beta * (Scalar(1) - innovation_weight_);  // 1 − (1 − β)^k
    if (!is_finite(innovation_power_)) {  // an absurd (finite) innovation overflowed e²
      innovation_mean_ = innovation_power_ = innovation_weight_ = Scalar(0);
      return pair_bandwidth_;  // judged afresh; wide meanwhile
    }
    // ⟨e²⟩ unbiased for its start from 0, so that the first samples of a move are judged too.
    const Scalar power = innovation_power_ / innovation_weight_;
    const Scalar spread = std::sqrt(power * beta / (Scalar(2) - beta));
    Scalar share = Scalar(1);
    if (spread > Scalar(0)) {
      const Scalar z = std::abs(innovation_mean_) / spread;
      share = std::min(Scalar(1), std::max(Scalar(0), z / p.disturbance_gate - Scalar(1)));
    }
    // A narrowed pair widens back with d's pole: the narrow pole is for a model that fits.
    pair_bandwidth_ += (p.bandwidth - pair_bandwidth_) * share;
    return p.disturbance_bandwidth + (pair_bandwidth_ - p.disturbance_bandwidth) * share;
  }

  CurrentObserverParams<Scalar> params_{};
  Scalar k1_{0}, k2_{0}, k3_{0};
  //! e^{−bw_d·Ts} of the last gains() and its bw_d (NaN: none yet, or Ts changed)
  Scalar pole_d_{0}, pole_d_bandwidth_{std::numeric_limits<Scalar>::quiet_NaN()};
  Time<Scalar> moving_since_{};  // instant |ω̂| last rose to stick_speed [s]
  Scalar pair_bandwidth_{0};      // bw(τ) of the angle/speed pair now [rad/s]
  Scalar innovation_mean_{0};     // m, the innovations' mean over kInnovationWindow [rad]
  Scalar innovation_power_{0};    // ⟨e²⟩ over kInnovationWindow [rad²]
  Scalar innovation_weight_{0};   // 1 − (1 − β)^k, the weight ⟨e²⟩ has gathered
  bool moving_{false};
  bool held_{false};  // d̂ was held on the last sample
  bool broken_away_{false};   // the shaft has not been stuck since breakaway_time_
  Time<Scalar> breakaway_time_{};  // first sample of this motion that was not stuck [s]
  detail::CurrentPath<Scalar> path_{};  // the current's path over a sample (τ_e, Ts)
  Time<Scalar> time_{};
  Scalar angle_{0};
  Scalar speed_{0};
  Scalar disturbance_{0};
  Scalar current_{0};       // î, current of the last sample [A]
  Scalar current_bias_{0};  // b̂, the measured current's excess over the voltage model [A]
  Scalar correction_gain_{0};  // g = 1 − e^{−ω_c·Ts}
  // i_ω and i_θ of the last kCurrentDelaySamples samples (ring, newest at past_next_) [A]
  std::array<Scalar, kCurrentDelaySamples> past_speed_current_{};
  std::array<Scalar, kCurrentDelaySamples> past_angle_current_{};
  std::size_t past_next_{0};
  std::size_t delay_whole_{0};  // n of L/Ts = n + f
  Scalar delay_fraction_{0};    // f
  Scalar stribeck_cutoff_{std::numeric_limits<Scalar>::infinity()};  // r² past which e^{−r²} = 0
  int outliers_{0};
  int stale_{0};  // samples in a row whose time did not increase
  bool initialized_{false};
  bool faulted_{false};
  bool configured_{false};
};

}  // namespace predstop
