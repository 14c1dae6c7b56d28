#pragma once
//! \file blend_trim.hpp
//! The engine's per-sample blend landing (predictive mode "blend", blend_landing.hpp): from the
//! actuation the motor trims the landing onto the target. It reads an observer of its own, a
//! current-input observer that takes the landing model's brake torque as an input (T_b(t)/K_t
//! along the motion taken off the measured current, eq. 12), and keeps the trim's own travel
//! (its torque over the model's J, held over each sample), which the brake monitor takes off the
//! measured angle so that the motor's share never makes a healthy brake look weak.

#include "predstop/blend_landing.hpp"
#include "predstop/current_observer.hpp"
#include "predstop/types.hpp"

namespace predstop::sim {

//! `landing` with the σ of θ̂, ω̂ and d̂ that its trim must beat to engage (blend_landing.hpp):
//! those of its own observer `observer` under the variance of one angle sample's noise [rad²]
//! and σ of one current sample [A] (an acceleration input K_t·i/J, K_t [N·m/A]).
BlendLandingParams<double> landing_with_estimate_noise(const BlendLandingParams<double>& landing,
                                                       const CurrentObserverParams<double>& observer,
                                                       double torque_constant, double angle_noise_var,
                                                       double current_noise_std) noexcept;

class BlendTrim {
 public:
  //! A move's start: the landing and its observer (validated by the caller), K_t [N·m/A], the
  //! variance of one angle sample's noise [rad²] and σ of one current sample [A]. The landing's
  //! σ of θ̂, ω̂ and d̂ (what its trim must beat to engage, blend_landing.hpp) are the
  //! observer's under those noises.
  void configure(const BlendLandingParams<double>& landing,
                 const CurrentObserverParams<double>& observer, double torque_constant,
                 double angle_noise_var, double current_noise_std) noexcept;
  //! The stop acts at t [s], moving along `direction` (±1); the σ of the brake alone's landing
  //! error the stop predicted [rad] (NaN: unknown; blend_landing.hpp's engagement).
  void start(double t, double direction, double brake_landing_std) noexcept {
    landing_.start(t, direction, brake_landing_std);
  }
  //! The motor's trim is in effect.
  bool landing() const noexcept { return landing_.landing(); }
  //! At the start of a sample: the trim's travel over the last sample of Ts [s].
  void advance(double ts) noexcept;
  //! The landing observer's sample: `angle` NaN when flagged, the measured current [A], the
  //! move's direction ±1.
  void observe(double t, double angle, double current, double direction) noexcept;
  //! The trim's command for the sample (flagged: the sample's decoder flags were set) and the
  //! landing's speed estimate the drive's torque loop runs on.
  struct Trim {
    Command<double> command;
    double speed;
  };
  Trim step(bool flagged) noexcept;
  //! The trim's travel so far [rad].
  double travel() const noexcept { return travel_.angle; }
  bool faulted() const noexcept { return landing_.faulted(); }
  //! σ_t of the trim's own landing (BlendLanding::trim_landing_std) [rad]
  double landing_std() const noexcept { return landing_.trim_landing_std(); }
  Status fault_reason() const noexcept { return landing_.fault_reason(); }

 private:
  BlendLanding<double> landing_{};
  CurrentObserver<double> observer_{};  // the landing's θ̂, ω̂ during braking
  double torque_constant_{1.0};
  struct {
    double angle{0}, speed{0}, acceleration{0};
  } travel_;
};

}  // namespace predstop::sim
