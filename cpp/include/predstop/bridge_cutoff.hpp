#pragma once
//! \file bridge_cutoff.hpp
//! The instant the drive's bridge switched off, seen in its own measured current: when a stop
//! reaches bridge and brake through one dead time (eq. 16), that instant dates the actuation,
//! t_a = t_fire + τ_d, to a fraction of a sample. The motor current then decays with the
//! electrical time constant τ_e = L/R, i(t) = i_on·e^{−(t − t_a)/τ_e}: a sample caught in the
//! decay gives t_a = t − τ_e·ln(i_on/i); one below the noise bounds t_a to
//! (t_on, t − τ_e·ln(i_on/(i + 2σ))]. Only a sample beyond the noise (offset + `decay_sigmas`·σ)
//! counts as caught in the decay: one a few σ above zero is as likely a decayed current's noise,
//! and dating it by ln(i_on/i) would put the cut a fraction of τ_e before that sample when it was
//! up to a whole sample earlier (at 250 Hz: 2 % of stops dated ≈ 2.5 ms late with σ ≈ 0.1 ms).
//! The current must have been on for `on_samples` (a noise spike is
//! not a driven current), and a dip of the driven current is told from the cut by the current
//! staying near zero for `confirm_samples`.
//! Used between stops by the braking learner (BrakingLearner::observe_dead_time); allocation-free.

#include <cmath>
#include <limits>

#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! Settings of the bridge cut-off detector. Units: s, A.
template <class Scalar>
struct BridgeCutoffParams {
  Scalar electrical_time_constant{Scalar(2.5e-4)};  //!< τ_e = L/R of the motor [s]
  Scalar current_noise_std{Scalar(5e-3)};  //!< σ of one current sample (noise, quantization) [A]
  Scalar current_offset{Scalar(5e-4)};     //!< bound of the measurement's offset [A]
  Scalar sample_period{Scalar(1e-3)};      //!< Ts [s]
  //! The current before the cut must exceed offset + this many σ (and near zero is within
  //! offset + 3σ): a drive that cruises on almost no current tells nothing [1].
  Scalar on_sigmas{Scalar(6)};
  //! A sample after the cut dates it by its decay, t − τ_e·ln(i_on/i), only above offset + this
  //! many σ (Gaussian noise exceeds 4σ on one side in 3·10⁻⁵ samples); below, it bounds the cut [1].
  Scalar decay_sigmas{Scalar(4)};
  int on_samples{3};       //!< samples on in a row before the cut
  int confirm_samples{5};  //!< samples near zero after the cut that confirm it
};

//! Validate detector settings; the Status names the first bad field.
template <class Scalar>
inline Status validate(const BridgeCutoffParams<Scalar>& p) noexcept {
  if (!detail::finite_positive(p.electrical_time_constant))
    return Status::InvalidElectricalTimeConstant;
  if (!detail::finite_positive(p.current_noise_std) ||
      !detail::finite_non_negative(p.current_offset))
    return Status::InvalidMeasurementNoise;
  if (!detail::finite_positive(p.sample_period)) return Status::InvalidSamplePeriod;
  if (!(p.on_sigmas > Scalar(3)) || !is_finite(p.on_sigmas) || !(p.decay_sigmas >= Scalar(2)) ||
      !(p.decay_sigmas < p.on_sigmas) || p.confirm_samples < 1 ||
      p.confirm_samples > 1000 || p.on_samples < 1 || p.on_samples > 1000)
    return Status::InvalidCutoffGate;
  return Status::Ok;
}

//! Finds the bridge's cut-off in the measured current after a stop command.
template <class Scalar>
class BridgeCutoff {
 public:
  //! Validate and adopt settings; disarmed. Not real-time.
  Status configure(const BridgeCutoffParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    arm(std::numeric_limits<Scalar>::infinity());
    return s;
  }

  //! Look for the cut-off in the samples after `command_time` [s] (a new stop).
  void arm(Time<Scalar> command_time) noexcept {
    command_time_ = command_time;
    on_time_ = candidate_ = Time<Scalar>(nan());
    on_current_ = candidate_std_ = nan();
    on_run_ = 0;
    confirmed_ = 0;
    detected_ = false;
  }

  //! One sample of the measured current [A] at `time` [s]. Non-finite samples are skipped.
  void update(Time<Scalar> time, Scalar current) noexcept {
    if (!configured_ || detected_ || !is_finite(time) || !is_finite(current)) return;
    const Scalar noise = params_.current_noise_std;
    const Scalar low = params_.current_offset + Scalar(3) * noise;
    const Scalar high = params_.current_offset + params_.on_sigmas * noise;
    const Scalar mag = std::abs(current);
    if (is_finite(candidate_)) {  // confirm: the current stays near zero
      if (mag < low) {
        if (++confirmed_ >= params_.confirm_samples) detected_ = true;
        return;
      }
      candidate_ = Time<Scalar>(nan());  // a dip of the driven current
    }
    const bool same_sign = (current > Scalar(0)) == (on_current_ > Scalar(0));
    // Right after a run of samples above `high` (the drive on), after the command.
    const bool next = is_finite(on_time_) &&
                      elapsed<Scalar>(time, on_time_) < Scalar(1.5) * params_.sample_period &&
                      on_run_ >= params_.on_samples && time > command_time_;
    // A drop beyond the noise of two samples: the decay (a cut just before a sample leaves it
    // above `high`).
    const Scalar two_samples_noise = std::sqrt(Scalar(2)) * noise;
    const bool dropped = !same_sign || std::abs(on_current_) - mag >= Scalar(4) * two_samples_noise;
    if (mag >= high && !(next && dropped)) {
      on_run_ = is_finite(on_time_) && same_sign ? on_run_ + 1 : 1;
      on_time_ = time;
      on_current_ = current;
      return;
    }
    // Below `high` without a run before it, or a fall within the noise (the driven current
    // falling on its own, or a cut too close before the sample to tell): the run starts again.
    if (!next || (mag >= low && !dropped)) {
      on_time_ = Time<Scalar>(nan());
      on_run_ = 0;
      return;
    }
    const Scalar tau = params_.electrical_time_constant;
    const Scalar on = std::abs(on_current_);
    const Scalar decay_seen = params_.current_offset + params_.decay_sigmas * noise;
    if (same_sign && mag > decay_seen) {  // caught in the decay: t_a = t − τ_e·ln(i_on/i)
      const Scalar back = tau * std::log(on / mag);
      const Scalar gap = elapsed<Scalar>(time, on_time_);  // since the last sample on [s]
      candidate_ = after<Scalar>(time, -(back < gap ? back : gap));
      // σ of ln(i_on/i) from the noise of both samples, at most the uniform one of (t_on, t].
      const Scalar s = tau * noise * std::sqrt(Scalar(1) / (mag * mag) + Scalar(1) / (on * on));
      const Scalar uniform = gap / std::sqrt(Scalar(12));
      candidate_std_ = s < uniform ? s : uniform;
    } else {  // within the noise: t_a in (t_on, t − τ_e·ln(i_on/(i + 2σ))], i >= 0 along i_on
      const Scalar along = same_sign ? mag : Scalar(0);
      const Scalar bound = along + Scalar(2) * noise;
      Time<Scalar> latest = bound < on ? after<Scalar>(time, -tau * std::log(on / bound)) : time;
      if (latest < on_time_) latest = on_time_;
      candidate_ = midpoint<Scalar>(on_time_, latest);
      candidate_std_ = elapsed<Scalar>(latest, on_time_) / std::sqrt(Scalar(12));
    }
    const Scalar floor = Scalar(0.05) * tau;  // the model's own error (e.g. τ_e belief)
    if (candidate_std_ < floor) candidate_std_ = floor;
    if (candidate_ < command_time_) candidate_ = command_time_;
    confirmed_ = 0;
  }

  bool detected() const noexcept { return detected_; }
  //! The cut-off instant [s] (NaN until detected()).
  Time<Scalar> cutoff_time() const noexcept { return detected_ ? candidate_ : Time<Scalar>(nan()); }
  //! The dead time the cut-off shows: cutoff_time() − the armed command instant (>= 0, the cut
  //! is never dated before it) [s]; NaN until detected(). One dead time for bridge and brake.
  Scalar dead_time() const noexcept {
    return detected_ ? elapsed<Scalar>(candidate_, command_time_) : nan();
  }
  //! σ of the cut-off instant [s] (NaN until detected()).
  Scalar cutoff_std() const noexcept { return detected_ ? candidate_std_ : nan(); }
  const BridgeCutoffParams<Scalar>& params() const noexcept { return params_; }

 private:
  static constexpr Scalar nan() noexcept { return std::numeric_limits<Scalar>::quiet_NaN(); }

  BridgeCutoffParams<Scalar> params_{};
  Time<Scalar> command_time_{};
  Time<Scalar> on_time_{};
  Scalar on_current_{0};
  Time<Scalar> candidate_{};  // the cut-off instant [s]
  Scalar candidate_std_{0};
  int on_run_{0};
  int confirmed_{0};
  bool detected_{false};
  bool configured_{false};
};

}  // namespace predstop
