// Google Benchmark of every core hot-path call, float and double. The side-by-side ratios
// (predictive vs PID, predictive vs MPC) are computed by bench/run.py from one run of this binary.
#include <benchmark/benchmark.h>

#include <cmath>

#include "predstop/predstop.hpp"

namespace {

using namespace predstop;

// A stream of approach samples at 2.5 rad/s; the target is far so every step plans (worst case).
// Time restarts every kWindow samples (float resolves 1 ms steps only up to ~10^4 s), and each
// component is reset there so that it never sees time run backwards.
constexpr long kWindow = 100000;
template <class Scalar>
Estimate<Scalar> sample(long k) {
  const Scalar t = Scalar(1e-3) * static_cast<Scalar>(k % kWindow);
  return {t, Scalar(2.5) * t, Scalar(2.5), Scalar(0.5)};
}
template <class Component>
void restart_if_wrapped(Component& c, long k) {
  if (k % kWindow == 0) c.reset();
}

template <class Scalar>
void BM_PredictiveStep(benchmark::State& state) {
  PredictiveStopParams<Scalar> p;
  p.target = Scalar(1e6);
  p.coulomb_torque = Scalar(0.002);
  p.viscous_coefficient = Scalar(1e-5);
  p.brake_lag = Scalar(0.005);
  p.use_acceleration = state.range(0) != 0;
  PredictiveStop<Scalar> ctrl;
  if (ctrl.configure(p) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(ctrl, k);
    benchmark::DoNotOptimize(ctrl.step(sample<Scalar>(k++)));
  }
}

// The drive-aware stop while driving (far from the target): τ_d/Ts + 2 model samples, two rest
// angles, and with range(0) != 0 the averaged instant's look-ahead over its horizon (0.1 s).
template <class Scalar>
void BM_DriveAwareStep(benchmark::State& state) {
  DriveAwareStopParams<Scalar> p;
  p.stop.target = Scalar(1e6);
  p.stop.coulomb_torque = Scalar(0.002);
  p.stop.viscous_coefficient = Scalar(1e-5);
  p.stop.brake_lag = Scalar(0.005);
  p.stop.fire_time_filter = state.range(0) != 0 ? Scalar(0.06) : Scalar(0);
  DriveAwareStop<Scalar> ctrl;
  if (ctrl.configure(p) != Status::Ok) state.SkipWithError("configure");
  const DriveSignals<Scalar> drive{Scalar(2.5), Scalar(0.05), Scalar(0.1), Scalar(0)};
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(ctrl, k);
    benchmark::DoNotOptimize(ctrl.step(sample<Scalar>(k++), drive));
  }
}

template <class Scalar>
void BM_CurrentObserverUpdate(benchmark::State& state) {
  CurrentObserver<Scalar> o;
  if (o.configure(CurrentObserverParams<Scalar>{}) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    const Estimate<Scalar> e = sample<Scalar>(k++);
    benchmark::DoNotOptimize(o.update(e.time, e.angle, Scalar(0.1)));
    benchmark::DoNotOptimize(o.estimate());
  }
}

template <class Scalar>
void BM_ReactiveStep(benchmark::State& state) {
  ReactiveStopParams<Scalar> p;
  p.target = Scalar(1e6);
  ReactiveStop<Scalar> ctrl;
  if (ctrl.configure(p) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(ctrl, k);
    benchmark::DoNotOptimize(ctrl.step(sample<Scalar>(k++)));
  }
}

template <class Scalar>
void BM_RampStep(benchmark::State& state) {
  RampStopParams<Scalar> p;
  p.target = Scalar(1e6);
  RampStop<Scalar> ctrl;
  if (ctrl.configure(p) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(ctrl, k);
    benchmark::DoNotOptimize(ctrl.step(sample<Scalar>(k++)));
  }
}

template <class Scalar>
void BM_PidStep(benchmark::State& state) {
  PidParams<Scalar> p;
  p.target = Scalar(1e6);
  p.ki = Scalar(10);
  Pid<Scalar> pid;
  if (pid.configure(p) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(pid, k);
    benchmark::DoNotOptimize(pid.step(sample<Scalar>(k++)));
  }
}

template <class Scalar>
void BM_EventTime(benchmark::State& state) {
  long k = 0;
  for (auto _ : state) {
    const Estimate<Scalar> e = sample<Scalar>(k++);
    benchmark::DoNotOptimize(solve_event_time(e.angle, e.speed, e.acceleration, Scalar(300)));
  }
}

template <class Scalar>
void BM_TrackingObserverUpdate(benchmark::State& state) {
  TrackingObserver<Scalar> obs;
  if (obs.configure(TrackingObserverParams<Scalar>{}) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(obs, k);
    const Estimate<Scalar> e = sample<Scalar>(k++);
    benchmark::DoNotOptimize(obs.update(e.time, e.angle));
    benchmark::DoNotOptimize(obs.estimate());
  }
}

template <class Scalar>
void BM_KalmanObserverUpdate(benchmark::State& state) {
  KalmanObserver<Scalar> obs;
  if (obs.configure(KalmanObserverParams<Scalar>{}) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    restart_if_wrapped(obs, k);
    const Estimate<Scalar> e = sample<Scalar>(k++);
    benchmark::DoNotOptimize(obs.update(e.time, e.angle));
    benchmark::DoNotOptimize(obs.estimate());
  }
}

template <class Scalar>
void BM_MagnetDecode(benchmark::State& state) {
  MagnetDecoder<Scalar> dec;
  if (dec.configure(MagnetDecoderParams<Scalar>{}) != Status::Ok) state.SkipWithError("configure");
  long k = 0;
  for (auto _ : state) {
    const Scalar th = Scalar(1e-3) * static_cast<Scalar>(k++ % 6283);
    benchmark::DoNotOptimize(dec.decode(std::cos(th), std::sin(th)));
  }
}

}  // namespace

BENCHMARK_TEMPLATE(BM_PredictiveStep, double)->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(BM_PredictiveStep, float)->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(BM_DriveAwareStep, double)->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(BM_DriveAwareStep, float)->Arg(0)->Arg(1);
BENCHMARK_TEMPLATE(BM_CurrentObserverUpdate, double);
BENCHMARK_TEMPLATE(BM_CurrentObserverUpdate, float);
BENCHMARK_TEMPLATE(BM_ReactiveStep, double);
BENCHMARK_TEMPLATE(BM_ReactiveStep, float);
BENCHMARK_TEMPLATE(BM_RampStep, double);
BENCHMARK_TEMPLATE(BM_RampStep, float);
BENCHMARK_TEMPLATE(BM_PidStep, double);
BENCHMARK_TEMPLATE(BM_PidStep, float);
BENCHMARK_TEMPLATE(BM_EventTime, double);
BENCHMARK_TEMPLATE(BM_EventTime, float);
BENCHMARK_TEMPLATE(BM_TrackingObserverUpdate, double);
BENCHMARK_TEMPLATE(BM_TrackingObserverUpdate, float);
BENCHMARK_TEMPLATE(BM_KalmanObserverUpdate, double);
BENCHMARK_TEMPLATE(BM_KalmanObserverUpdate, float);
BENCHMARK_TEMPLATE(BM_MagnetDecode, double);
BENCHMARK_TEMPLATE(BM_MagnetDecode, float);

BENCHMARK_MAIN();
