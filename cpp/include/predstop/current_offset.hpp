#pragma once
//! \file current_offset.hpp
//! The motor-current measurement's offset, learned where the true current is known: zero while
//! the drive's bridge is off (its decay through the windings, τ_e = L/R, over once a few samples
//! have passed). Uncorrected, the current observer reads the offset b as a torque K_t·b that the
//! motor does not make; d̂ absorbs it while the bridge drives, and the stop then carries that
//! phantom torque through the dead time and the braking after the cut (eq. 12–16):
//! ≈ ½·K_t·b/J·(τ_d + t_b)² of landing, 0.019° for 10 mA on `paper`'s drive. A drive calibrates
//! at power-on (the shaft at rest, the bridge off) and keeps refining while the bridge is off
//! (braking, holding): the mean of the readings, b̂ = Σ r / n over the first `memory_samples`,
//! then b̂ += (r − b̂)/memory_samples. corrected(r) = r − b̂. Readings beyond ±max_offset are not
//! an offset (a current flows: the bridge is not off) and are skipped. Allocation-free.

#include <cmath>

#include "predstop/detail/validate.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! Settings of the current offset's estimate. Units: samples, A.
template <class Scalar>
struct CurrentOffsetParams {
  int memory_samples{1000};  //!< n of the running mean, then its exponential memory [samples]
  //! samples the bridge must have been off before a reading counts: the winding current's decay
  //! e^{−k·Ts/τ_e} (3 samples at 1 kHz, τ_e = 0.25 ms: e^{−12}) [samples]
  int settle_samples{3};
  Scalar max_offset{Scalar(0.1)};  //!< |reading| above this is a current, not an offset [A]
};

//! Validate the settings; the Status names the first bad field.
template <class Scalar>
inline Status validate(const CurrentOffsetParams<Scalar>& p) noexcept {
  if (p.memory_samples < 1 || p.memory_samples > 1000000 || p.settle_samples < 0 ||
      p.settle_samples > 1000 || !detail::finite_positive(p.max_offset))
    return Status::InvalidCurrentOffsetMemory;
  return Status::Ok;
}

//! The current measurement's offset from the samples taken with the bridge off.
template <class Scalar>
class CurrentOffset {
 public:
  //! Validate and adopt settings; forgets the estimate. Not real-time.
  Status configure(const CurrentOffsetParams<Scalar>& params) noexcept {
    const Status s = detail::adopt_params(params, params_, configured_);
    reset();
    return s;
  }

  //! Forget the estimate (b̂ = 0, no samples); the bridge counts as off long since (power-on),
  //! so the next reading with the bridge off counts.
  void reset() noexcept {
    offset_ = Scalar(0);
    samples_ = 0;
    off_run_ = params_.settle_samples;
  }

  //! One measured current [A] and whether the bridge was on over the sample before it. A
  //! non-finite reading is skipped; it breaks a run of samples off.
  void update(Scalar measured, bool bridge_on) noexcept {
    if (!configured_ || bridge_on || !is_finite(measured)) {
      off_run_ = 0;
      return;
    }
    if (off_run_ < params_.settle_samples) {
      ++off_run_;
      return;
    }
    if (std::abs(measured) > params_.max_offset) return;
    if (samples_ < params_.memory_samples) ++samples_;
    offset_ += (measured - offset_) / static_cast<Scalar>(samples_);
  }

  //! The measurement less the estimated offset [A] (the measurement itself before any sample).
  Scalar corrected(Scalar measured) const noexcept { return measured - offset_; }
  Scalar offset() const noexcept { return offset_; }  //!< b̂ [A]
  int samples() const noexcept { return samples_; }   //!< readings in b̂ (at most memory_samples)
  const CurrentOffsetParams<Scalar>& params() const noexcept { return params_; }

 private:
  CurrentOffsetParams<Scalar> params_{};
  Scalar offset_{0};  // b̂ [A]
  int samples_{0};
  int off_run_{0};    // samples in a row with the bridge off
  bool configured_{false};
};

}  // namespace predstop
