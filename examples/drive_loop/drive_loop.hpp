#pragma once
//! \file drive_loop.hpp
//! How a drive firmware wires the predstop core into its interrupts: the sampling interrupt
//! runs decode → observer → predictive stop, and the first brake command arms a one-shot timer
//! at Command::fire_time, so the brake is issued at the exact instant even between samples
//! (eq. 16). A flagged field reading (magnet lost, NaN) or a faulted observer is passed on as a
//! non-finite angle: the stop latches its fault and commands the brake now (Status::Fault).
//!
//! OneShotTimer: arm(delay_s) schedules one call of DriveLoop::on_timer() delay_s [s] after the
//!               sample instant (a delay, as a timer counts: no float instant of the clock).
//! BrakeOutput:  engage() switches the bridge off and releases the brake.
//! Both are the drive's hardware; the example (drive_loop.cpp) simulates them.

#include <cstdint>
#include <limits>

#include "predstop/magnet_decoder.hpp"
#include "predstop/observer.hpp"
#include "predstop/predictive_stop.hpp"

namespace drive {

struct DriveLoopParams {
  predstop::MagnetDecoderParams<float> decoder{};
  predstop::TrackingObserverParams<float> observer{};
  predstop::PredictiveStopParams<float> stop{};
};

template <class OneShotTimer, class BrakeOutput>
class DriveLoop {
 public:
  DriveLoop(OneShotTimer& timer, BrakeOutput& brake) noexcept : timer_(timer), brake_(brake) {}

  //! Configure all three stages (not real-time: call before enabling the interrupts).
  predstop::Status configure(const DriveLoopParams& p) noexcept {
    predstop::Status s = decoder_.configure(p.decoder);
    if (s == predstop::Status::Ok) s = observer_.configure(p.observer);
    if (s == predstop::Status::Ok) s = stop_.configure(p.stop);
    commanded_ = false;
    return s;
  }

  //! The sampling interrupt, every Ts: t [s] the sample instant (the drive's clock, e.g.
  //! Time<float>::from_ticks of its counter), bx, by the field channels.
  void on_sample(predstop::Time<float> t, float bx, float by) noexcept {
    const predstop::MagnetReading<float> reading = decoder_.decode(bx, by);
    const float nan = std::numeric_limits<float>::quiet_NaN();
    observer_.update(t, reading.ok() ? reading.angle : nan);
    predstop::Estimate<float> est = observer_.estimate();
    if (observer_.faulted()) est.angle = nan;  // latch the stop's fault: brake now
    const predstop::Command<float> cmd = stop_.step(est);
    last_status_ = cmd.status;
    if (commanded_ || cmd.kind == predstop::CommandKind::Drive) return;
    commanded_ = true;  // Brake (or Hold): issue it once, at its exact instant
    if (cmd.fire_time > t) {
      timer_.arm(predstop::elapsed<float>(cmd.fire_time, t));
    } else {
      brake_.engage();
    }
  }

  //! The one-shot timer's interrupt, at the armed fire time.
  void on_timer() noexcept { brake_.engage(); }

  bool commanded() const noexcept { return commanded_; }
  predstop::Status last_status() const noexcept { return last_status_; }
  const predstop::PredictiveStop<float>& stop() const noexcept { return stop_; }

 private:
  OneShotTimer& timer_;
  BrakeOutput& brake_;
  predstop::MagnetDecoder<float> decoder_{};
  predstop::TrackingObserver<float> observer_{};
  predstop::PredictiveStop<float> stop_{};
  predstop::Status last_status_{predstop::Status::Ok};
  bool commanded_{false};
};

}  // namespace drive
