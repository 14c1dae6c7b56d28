// Built with -fno-exceptions -fno-rtti -Wall -Wextra -Wpedantic -Wshadow -Wconversion -Werror:
// the whole core, instantiated in float and double, as a drive firmware would build it.
#include <cstdio>

#include "predstop/predstop.hpp"

namespace {

template <class Scalar>
int exercise() {
  using namespace predstop;
  PredictiveStop<Scalar> predictive;
  PredictiveStopParams<Scalar> pp;
  pp.target = Scalar(1.5);
  if (predictive.configure(pp) != Status::Ok) return 1;
  ReactiveStop<Scalar> reactive;
  ReactiveStopParams<Scalar> rp;
  rp.target = Scalar(1.5);
  if (reactive.configure(rp) != Status::Ok) return 1;
  RampStop<Scalar> ramp;
  if (ramp.configure(RampStopParams<Scalar>{}) != Status::Ok) return 1;
  BlendLanding<Scalar> blend;
  if (blend.configure(BlendLandingParams<Scalar>{}) != Status::Ok) return 1;
  blend.start(Scalar(0), Scalar(1));
  Pid<Scalar> pid;
  if (pid.configure(PidParams<Scalar>{}) != Status::Ok) return 1;
  TrackingObserver<Scalar> observer;
  if (observer.configure(TrackingObserverParams<Scalar>{}) != Status::Ok) return 1;
  DriveAwareStop<Scalar> drive_aware;
  DriveAwareStopParams<Scalar> dp;
  dp.stop = pp;
  if (drive_aware.configure(dp) != Status::Ok) return 1;
  CurrentObserver<Scalar> current_observer;
  if (current_observer.configure(CurrentObserverParams<Scalar>{}) != Status::Ok) return 1;
  BrakeMonitor<Scalar> monitor;
  if (monitor.configure(BrakeMonitorParams<Scalar>{}) != Status::Ok) return 1;
  monitor.arm(Scalar(0.5));
  int brakes = 0;
  for (int k = 0; k < 1000; ++k) {
    const Scalar t = Scalar(k) * Scalar(1e-3);
    observer.update(t, Scalar(2.5) * t);
    const Estimate<Scalar> est{t, Scalar(2.5) * t, Scalar(2.5), Scalar(0)};
    brakes += predictive.step(est).kind == CommandKind::Brake;
    brakes += reactive.step(est).kind == CommandKind::Brake;
    (void)pid.step(observer.estimate());
    (void)ramp.step(est);
    brakes += blend.step(est).kind == CommandKind::Hold;
    current_observer.update(t, Scalar(2.5) * t, Scalar(0.1));
    const DriveSignals<Scalar> drive{Scalar(2.4), Scalar(0), current_observer.estimate().speed,
                                     Scalar(0)};
    brakes += drive_aware.step(est, drive).kind == CommandKind::Brake;
    (void)monitor.update(est);
  }
  // Identification and adaptation, as a drive would run them during and between moves.
  DriveIdentifier<Scalar> drive_id;
  if (drive_id.configure(DriveIdentifierParams<Scalar>{}) != Status::Ok) return 1;
  BrakingLearner<Scalar, 64> learner;
  if (learner.configure(BrakingLearnerParams<Scalar>{}) != Status::Ok) return 1;
  TerminalCorrection<Scalar> correction;
  if (correction.configure(TerminalCorrectionParams<Scalar>{}) != Status::Ok) return 1;
  BridgeCutoff<Scalar> cutoff;
  if (cutoff.configure(BridgeCutoffParams<Scalar>{}) != Status::Ok) return 1;
  cutoff.arm(Scalar(0));
  (void)learner.begin_stop(Scalar(0), Scalar(0), Scalar(2.4), Scalar(0.5));
  for (int k = 0; k < 60; ++k) {
    const Scalar t = Scalar(k) * Scalar(1e-3);
    DriveSample<Scalar> ds;
    ds.estimate = Estimate<Scalar>{t, Scalar(2.4) * t, Scalar(2.4), Scalar(1)};
    ds.current = Scalar(0.2);
    (void)drive_id.update(ds);
    (void)learner.add_sample(t, Scalar(2.4) * t - Scalar(20) * t * t);
    cutoff.update(t, k < 20 ? Scalar(0.2) : Scalar(0));
  }
  if (!cutoff.detected()) return 1;
  (void)learner.observe_dead_time(cutoff.dead_time(), cutoff.cutoff_std());
  (void)learner.finish_stop(Scalar(0.07));
  (void)correction.update(Scalar(1.5), Scalar(1.49));
  if (!(learner.model().deceleration > Scalar(0)) || !(drive_id.inertia() > Scalar(0))) return 1;
  return brakes > 0 ? 0 : 1;
}

}  // namespace

int main() {
  const int rc = exercise<float>() + exercise<double>();
  std::printf("core strict compile: %s\n", rc == 0 ? "ok" : "FAILED");
  return rc;
}
