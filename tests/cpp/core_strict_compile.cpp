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
  Pid<Scalar> pid;
  if (pid.configure(PidParams<Scalar>{}) != Status::Ok) return 1;
  TrackingObserver<Scalar> observer;
  if (observer.configure(TrackingObserverParams<Scalar>{}) != Status::Ok) return 1;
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
    (void)monitor.update(est);
  }
  return brakes > 0 ? 0 : 1;
}

}  // namespace

int main() {
  const int rc = exercise<float>() + exercise<double>();
  std::printf("core strict compile: %s\n", rc == 0 ? "ok" : "FAILED");
  return rc;
}
