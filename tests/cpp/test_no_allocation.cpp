// Zero heap allocations in the hot path: 10^5 calls of every core step()/update()/decode()/solve, with
// global operator new and (on glibc) malloc/calloc/realloc counted.
#include <gtest/gtest.h>

#include <atomic>
#include <cmath>
#include <cstdlib>
#include <new>

#include "predstop/predstop.hpp"

namespace {
std::atomic<long> g_allocations{0};
std::atomic<bool> g_counting{false};
void note_allocation() {
  if (g_counting.load(std::memory_order_relaxed)) g_allocations.fetch_add(1);
}
}  // namespace

#if defined(__GLIBC__)
extern "C" {
void* __libc_malloc(std::size_t);
void* __libc_calloc(std::size_t, std::size_t);
void* __libc_realloc(void*, std::size_t);
void* malloc(std::size_t n) {
  note_allocation();
  return __libc_malloc(n);
}
void* calloc(std::size_t n, std::size_t m) {
  note_allocation();
  return __libc_calloc(n, m);
}
void* realloc(void* p, std::size_t n) {
  note_allocation();
  return __libc_realloc(p, n);
}
}
#endif

void* operator new(std::size_t n) {
  note_allocation();
  if (void* p = std::malloc(n ? n : 1)) return p;
  throw std::bad_alloc();
}
void* operator new[](std::size_t n) { return operator new(n); }
void operator delete(void* p) noexcept { std::free(p); }
void operator delete[](void* p) noexcept { std::free(p); }
void operator delete(void* p, std::size_t) noexcept { std::free(p); }
void operator delete[](void* p, std::size_t) noexcept { std::free(p); }

namespace {

// Counts allocations made while `body` runs.
template <class F>
long allocations_during(F&& body) {
  g_allocations = 0;
  g_counting = true;
  body();
  g_counting = false;
  return g_allocations.load();
}

constexpr int kCalls = 100000;

TEST(NoAllocation, CounterSeesAnAllocation) {
  // The instrument itself must be able to fail.
  const long n = allocations_during([] {
    int* volatile p = new int(3);
    delete p;
  });
  EXPECT_GE(n, 1);
}

template <class Scalar>
void run_all_steps() {
  using namespace predstop;
  PredictiveStop<Scalar> predictive;
  PredictiveStopParams<Scalar> pp;
  pp.target = Scalar(1e6);
  pp.coulomb_torque = Scalar(0.002);
  pp.viscous_coefficient = Scalar(1e-4);
  pp.brake_lag = Scalar(0.005);
  ReactiveStop<Scalar> reactive;
  ReactiveStopParams<Scalar> rp;
  rp.target = Scalar(1e6);
  Pid<Scalar> pid;
  PidParams<Scalar> ip;
  ip.ki = Scalar(10);
  RampStop<Scalar> ramp;
  RampStopParams<Scalar> mp;
  mp.target = Scalar(3);
  BlendLanding<Scalar> blend;
  BlendLandingParams<Scalar> bp;
  bp.target = Scalar(1e6);
  TrackingObserver<Scalar> observer;
  TrackingObserverParams<Scalar> op;
  op.outlier_gate = Scalar(0.1);
  KalmanObserver<Scalar> kalman;
  KalmanObserverParams<Scalar> kp;
  kp.outlier_gate = Scalar(5);
  MagnetDecoder<Scalar> decoder;
  DriveAwareStop<Scalar> drive_aware;
  DriveAwareStopParams<Scalar> dp;
  dp.stop = pp;
  dp.stop.fire_time_filter = Scalar(0.06);  // the look-ahead runs every sample
  CurrentObserver<Scalar> current_observer;
  ASSERT_EQ(drive_aware.configure(dp), Status::Ok);
  ASSERT_EQ(current_observer.configure(CurrentObserverParams<Scalar>{}), Status::Ok);
  DriveIdentifier<Scalar> drive_id;
  ASSERT_EQ(drive_id.configure(DriveIdentifierParams<Scalar>{}), Status::Ok);
  BrakingLearner<Scalar, 128> learner;
  ASSERT_EQ(learner.configure(BrakingLearnerParams<Scalar>{}), Status::Ok);
  BridgeCutoff<Scalar> cutoff;
  ASSERT_EQ(cutoff.configure(BridgeCutoffParams<Scalar>{}), Status::Ok);
  TerminalCorrection<Scalar> correction;
  ASSERT_EQ(correction.configure(TerminalCorrectionParams<Scalar>{}), Status::Ok);
  BrakeMonitor<Scalar> monitor;
  ASSERT_EQ(monitor.configure(BrakeMonitorParams<Scalar>{}), Status::Ok);
  monitor.arm(Scalar(0.5));
  ASSERT_EQ(predictive.configure(pp), Status::Ok);
  ASSERT_EQ(reactive.configure(rp), Status::Ok);
  ASSERT_EQ(pid.configure(ip), Status::Ok);
  ASSERT_EQ(ramp.configure(mp), Status::Ok);
  ASSERT_EQ(blend.configure(bp), Status::Ok);
  blend.start(Scalar(0), Scalar(1));
  ASSERT_EQ(observer.configure(op), Status::Ok);
  ASSERT_EQ(kalman.configure(kp), Status::Ok);
  ASSERT_EQ(decoder.configure(MagnetDecoderParams<Scalar>{}), Status::Ok);
  Scalar sink = 0;
  const long n = allocations_during([&] {
    for (int k = 0; k < kCalls; ++k) {
      const Scalar t = Scalar(k) * Scalar(1e-3);
      const Estimate<Scalar> est{t, Scalar(2.5) * t, Scalar(2.5), Scalar(0.1)};
      sink += predstop::elapsed<Scalar>(predictive.step(est).fire_time, est.time);
      const DriveSignals<Scalar> drive{Scalar(2.5), Scalar(0.05), Scalar(0.1), Scalar(0)};
      sink += predstop::elapsed<Scalar>(drive_aware.step(est, drive).fire_time, est.time);
      current_observer.update(t, est.angle, Scalar(0.1));
      sink += current_observer.estimate().speed;
      sink += predstop::elapsed<Scalar>(reactive.step(est).fire_time, est.time);
      sink += pid.step(est).speed_reference;
      sink += ramp.step(est).speed_reference;
      sink += blend.step(est).torque_reference + blend.brake_torque_at(t);
      observer.update(t, est.angle);
      sink += observer.estimate().speed;
      kalman.update(t, est.angle);
      sink += kalman.estimate().speed;
      sink += decoder.decode(std::cos(est.angle), std::sin(est.angle)).angle;
      sink += solve_event_time(est.angle, est.speed, est.acceleration, Scalar(3)).tau;
      sink += braking_distance_coulomb_viscous(est.speed, Scalar(44), Scalar(0.2));
      DriveSample<Scalar> ds;
      ds.estimate = est;
      ds.current = Scalar(0.2) + Scalar(k % 7) * Scalar(0.01);
      ds.flags = static_cast<std::uint8_t>(k % 50 == 0);
      (void)drive_id.update(ds);
      sink += drive_id.inertia();
      // Between moves: a 100-sample braking phase, then the fit (every 1000 calls).
      const int phase = k % 1000;
      const Scalar u = Scalar(phase) * Scalar(1e-3);
      if (phase == 0) {
        (void)learner.begin_stop(Scalar(0), Scalar(0), Scalar(2.4), Scalar(1));
        cutoff.arm(Scalar(0));
      }
      if (phase < 100) {
        (void)learner.add_sample(u, Scalar(2.4) * u - Scalar(15) * u * u);
        cutoff.update(u, phase < 20 ? Scalar(0.1) : Scalar(0));
        if (phase == 30 && cutoff.detected())
          (void)learner.observe_dead_time(cutoff.dead_time(), cutoff.cutoff_std());
      }
      if (phase == 100) {
        (void)learner.finish_stop(Scalar(0.1));
        sink += learner.model().deceleration;
        (void)correction.update(Scalar(1.5), Scalar(1.49));
        sink += correction.offset();
      }
      sink += monitor.update(est).measured_deceleration;
    }
  });
  EXPECT_EQ(n, 0);
  EXPECT_TRUE(std::isfinite(sink) || std::isinf(sink));
}

TEST(NoAllocation, CoreStepsDouble) { run_all_steps<double>(); }
TEST(NoAllocation, CoreStepsFloat) { run_all_steps<float>(); }

}  // namespace
