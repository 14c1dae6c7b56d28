// Closed-loop landing (predictive mode blend): from the actuation state of a stop planned on the
// model, the motor's trim lands a shaft whose brake and inertia differ from the model on the
// target, where the brake alone misses it by degrees; on the model's own plant, read through a
// noisy estimate, it leaves the landing to the brake; it holds at rest, names bad settings, and
// faults (no motor torque) on a sample it cannot use.
#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <cstdint>
#include <limits>
#include <vector>

#include "predstop/blend_landing.hpp"

namespace {

using predstop::BlendLanding;
using predstop::BlendLandingParams;
using predstop::CommandKind;
using predstop::Estimate;
using predstop::Status;

template <class Scalar>
class BlendLandingTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(BlendLandingTest, Scalars);

constexpr double kTs = 1e-3;
constexpr double kDegree = 3.14159265358979323846 / 180.0;

// A rigid shaft with a lagged friction brake (eq. 12) and Coulomb friction, integrated in 10 µs
// steps between the 1 ms samples; the motor applies the landing's torque over each sample.
struct Shaft {
  double inertia, brake_torque, lag, coulomb;
  double angle{0}, speed{0}, brake_level{0};
  void advance(double motor_torque, double direction) {
    const int steps = 100;
    const double h = kTs / steps;
    for (int i = 0; i < steps; ++i) {
      brake_level += (1.0 - brake_level) * h / lag;
      const double resist = (brake_torque * brake_level + coulomb) * direction;
      const double next = speed + (motor_torque - resist) / inertia * h;
      if (direction * next <= 0.0 && std::abs(motor_torque) <= brake_torque + coulomb) {
        speed = 0.0;  // the brake holds
        return;
      }
      angle += 0.5 * (speed + next) * h;
      speed = next;
    }
  }
};

template <class S>
BlendLandingParams<S> nominal_params(double target) {
  BlendLandingParams<S> p;
  p.target = S(target);
  p.inertia = S(5e-4);
  p.brake_torque = S(0.02);
  p.coulomb_torque = S(2e-3);
  p.brake_lag = S(5e-3);
  p.torque_limit = S(0.1);
  return p;
}

struct Landing {
  double final_error;  // rest angle − target [rad]
  double peak_torque;  // max |T_m| [N·m]
  double duration;     // actuation → Hold [s]
  bool held;
};

// The actuation at `speed` (signed) with the remaining distance a model stop would need (its
// braking distance through the lag), then landing on the true shaft; without `trim` the brake
// alone stops it. With `observed`, the landing is told the disturbance an observer with the
// model's brake as an input would see: the true acceleration less the model's for the same
// motor torque.
enum class Trim { None, Guidance, Observed };

// What the landing reads besides the truth: white noise on θ̂, ω̂ and d̂ of the σ it is told
// (BlendLandingParams angle_std/speed_std/disturbance_std; 0 = an exact estimate told nothing),
// the stop's predicted σ_p of the brake's landing (+∞: unknown), and the noise's seed.
struct Reading {
  double angle_std{0}, speed_std{0}, disturbance_std{0};
  bool noisy{false};
  double prior_std{std::numeric_limits<double>::infinity()};
  std::uint64_t seed{1};
};

// A standard normal draw (Box–Muller on a 64-bit LCG): deterministic across platforms.
struct Normal {
  std::uint64_t state;
  double uniform() {
    state = state * 6364136223846793005ULL + 1442695040888963407ULL;
    return (static_cast<double>(state >> 11) + 0.5) / 9007199254740992.0;
  }
  double operator()() {
    const double u = uniform(), v = uniform();
    return std::sqrt(-2.0 * std::log(u)) * std::cos(6.283185307179586 * v);
  }
};

template <class S>
Landing land(Shaft shaft, double speed, Trim trim, const Reading& reading = Reading{},
             bool* engaged = nullptr) {
  const double d = speed > 0 ? 1.0 : -1.0;
  const double a_model = (0.02 + 2e-3) / 5e-4;                        // (T_b + T_c)/J of the model
  const double reach = speed * speed / (2.0 * a_model) + std::abs(speed) * 5e-3 * 0.02 / 0.022;
  const double target = d * reach;  // the model's stop lands here from θ = 0
  BlendLandingParams<S> params = nominal_params<S>(target);
  params.angle_std = S(reading.angle_std);
  params.speed_std = S(reading.speed_std);
  params.disturbance_std = S(reading.disturbance_std);
  BlendLanding<S> landing;
  EXPECT_EQ(landing.configure(params), Status::Ok);
  landing.start(S(0), S(d), S(reading.prior_std));
  Normal noise{reading.seed};
  const double noisy = reading.noisy ? 1.0 : 0.0;
  shaft.speed = speed;
  Landing out{0, 0, 0, false};
  double torque = 0.0;
  for (int k = 0; k < 2000; ++k) {
    const double t = k * kTs;
    const double model = (torque - d * (double(landing.brake_torque_at(S(t))) + 2e-3)) / 5e-4;
    const double truth = (torque - d * (shaft.brake_torque * shaft.brake_level + shaft.coulomb)) /
                         shaft.inertia;
    const double disturbance = trim == Trim::Observed && shaft.speed != 0.0 ? truth - model : 0.0;
    const double angle = shaft.angle + noisy * reading.angle_std * noise();
    const double rate = shaft.speed + noisy * reading.speed_std * noise();
    const double seen = disturbance + noisy * reading.disturbance_std * noise();
    const auto cmd = landing.step(Estimate<S>{S(t), S(angle), S(rate), S(0)}, S(seen));
    torque = 0.0;
    if (cmd.kind == CommandKind::TorqueReference && trim != Trim::None)
      torque = double(cmd.torque_reference);
    if (cmd.kind == CommandKind::Hold && !out.held) {
      out.held = true;
      out.duration = t;
    }
    out.peak_torque = std::max(out.peak_torque, std::abs(torque));
    shaft.advance(torque, d);
    if (shaft.speed == 0.0 && out.held) break;
  }
  out.final_error = shaft.angle - target;
  if (engaged) *engaged = landing.engaged();
  return out;
}

// The landing observer's σ on `paper` at 1 kHz (BlendTrim: 150 rad/s, the sensor's angle and
// current noise): θ̂ 0.03°, ω̂ 0.075 rad/s, d̂ 2 rad/s²; the stop's predicted σ_p there 0.014°.
Reading paper_reading(std::uint64_t seed) {
  Reading r;
  r.angle_std = 0.03 * kDegree;
  r.speed_std = 0.075;
  r.disturbance_std = 2.0;
  r.noisy = true;
  r.prior_std = 0.014 * kDegree;
  r.seed = seed;
  return r;
}

TYPED_TEST(BlendLandingTest, LandsAnUnknownBrakeAndInertiaWhereTheBrakeAloneMissesByDegrees) {
  using S = TypeParam;
  for (const double speed : {2.4, -2.4, 1.2, 5.0}) {
    // The mismatch case: J +30 %, T_b −25 %.
    const Shaft weak{6.5e-4, 0.015, 5e-3, 2e-3};
    const Landing brake_only = land<S>(weak, speed, Trim::None);
    EXPECT_GT(std::abs(brake_only.final_error), 0.5 * kDegree * std::abs(speed) / 2.4) << speed;
    for (const Trim trim : {Trim::Guidance, Trim::Observed}) {
      const Landing blended = land<S>(weak, speed, trim);
      EXPECT_LT(std::abs(blended.final_error), 0.05 * kDegree) << speed;
      EXPECT_TRUE(blended.held);
      EXPECT_LE(blended.peak_torque, 0.1 + 1e-6);
    }
    // A brake stronger than the model (T_b +30 %, J −20 %): the motor pushes. The guidance
    // alone cannot push harder than the model's brake (a_req >= 0) and stops short; with the
    // observed disturbance it lands.
    const Shaft strong{4e-4, 0.026, 5e-3, 2e-3};
    const double short_of = 0.3 * kDegree * std::abs(speed) / 2.4;
    EXPECT_GT(std::abs(land<S>(strong, speed, Trim::None).final_error), short_of);
    EXPECT_GT(std::abs(land<S>(strong, speed, Trim::Guidance).final_error), 0.5 * short_of);
    EXPECT_LT(std::abs(land<S>(strong, speed, Trim::Observed).final_error), 0.05 * kDegree) << speed;
  }
}

TYPED_TEST(BlendLandingTest, OnTheModelsOwnPlantTheTrimStaysSmall) {
  using S = TypeParam;
  const Shaft exact{5e-4, 0.02, 5e-3, 2e-3};
  const Landing l = land<S>(exact, 2.4, Trim::Observed);
  EXPECT_LT(std::abs(l.final_error), 0.02 * kDegree);
  EXPECT_LT(l.peak_torque, 0.05 * 0.02);  // 5 % of the brake's torque at most
  // And not slower than the brake's own stop (ω/a plus the lag).
  EXPECT_LT(l.duration, 2.4 / 44.0 + 0.02);
}

TYPED_TEST(BlendLandingTest, OnTheModelsOwnPlantReadThroughNoiseTheBrakeAloneLands) {
  using S = TypeParam;
  // The estimate's noise near the end is larger than the stop's own prediction error: a trim
  // that follows it lands worse than the brake. Told the σ, the landing leaves it to the brake.
  const Shaft exact{5e-4, 0.02, 5e-3, 2e-3};
  const double brake_alone = std::abs(land<S>(exact, 2.4, Trim::None).final_error);
  std::vector<double> told, untold;
  int engaged_count = 0;
  for (std::uint64_t seed = 1; seed <= 200; ++seed) {
    bool engaged = true;
    Reading r = paper_reading(seed);
    told.push_back(std::abs(land<S>(exact, 2.4, Trim::Observed, r, &engaged).final_error));
    engaged_count += engaged ? 1 : 0;
    r.prior_std = std::numeric_limits<double>::infinity();  // σ_p unknown: it trims at once
    untold.push_back(std::abs(land<S>(exact, 2.4, Trim::Observed, r).final_error));
  }
  std::sort(told.begin(), told.end());
  std::sort(untold.begin(), untold.end());
  EXPECT_LE(engaged_count, 10);  // ≤ 5 % of the landings
  EXPECT_LT(told[197], brake_alone + 0.01 * kDegree);  // p99 at the brake's own
  EXPECT_GT(untold[197], 0.03 * kDegree);               // what following the noise costs
}

TYPED_TEST(BlendLandingTest, ABrakeTheBandNeverAllowedEngagesTheTrimAndLands) {
  using S = TypeParam;
  // The stop's band says ±0.014°; a brake 25 % weak (J +30 %) or 30 % strong misses by degrees,
  // which its first samples already refute: the trim engages and lands as without the rule.
  for (const double speed : {2.4, -2.4, 5.0}) {
    for (const Shaft& shaft : {Shaft{6.5e-4, 0.015, 5e-3, 2e-3}, Shaft{4e-4, 0.026, 5e-3, 2e-3}}) {
      Reading r = paper_reading(1);
      r.noisy = false;
      bool engaged = false;
      const Landing l = land<S>(shaft, speed, Trim::Observed, r, &engaged);
      EXPECT_TRUE(engaged) << speed;
      EXPECT_LT(std::abs(l.final_error), 0.05 * kDegree) << speed;
    }
  }
  // Slower, the refutation comes later (σ_δ is mostly ω̂'s share, s·σ_ω, and the stop is short):
  // at 1.2 rad/s the weak brake's 0.61° miss is refuted with ~8 ms to go and the trim lands within
  // 0.17°; a miss below engage_z·σ_δ of the last decision (at 0.6 rad/s, ±0.13°) is not refuted
  // at all and the brake alone lands it (a limit of judging one sample at a time).
  {
    const Shaft weak{6.5e-4, 0.015, 5e-3, 2e-3};
    Reading r = paper_reading(1);
    r.noisy = false;
    bool engaged = false;
    const double brake_only = land<S>(weak, 1.2, Trim::None).final_error;
    const Landing l = land<S>(weak, 1.2, Trim::Observed, r, &engaged);
    EXPECT_TRUE(engaged);
    EXPECT_LT(std::abs(l.final_error), 0.3 * std::abs(brake_only));
  }
  // Unengaged, it commands the brake (the bridge off), with an Ok status.
  BlendLanding<S> landing;
  BlendLandingParams<S> p = nominal_params<S>(1.0);
  p.angle_std = S(0.03 * kDegree);
  p.speed_std = S(0.075);
  ASSERT_EQ(landing.configure(p), Status::Ok);
  landing.start(S(0), S(1), S(1e-4));
  const double travel = 2.4 * 2.4 / (2.0 * 44.0) + 2.4 * 5e-3 * 0.02 / 0.022;  // the model's
  const auto cmd = landing.step(Estimate<S>{S(0), S(1.0 - travel), S(2.4), S(0)});
  EXPECT_EQ(cmd.kind, CommandKind::Brake);
  EXPECT_EQ(cmd.status, Status::Ok);
  EXPECT_FALSE(landing.engaged());
  EXPECT_TRUE(landing.landing());
  // A negative σ_p is misuse: faulted.
  landing.start(S(0), S(1), S(-1));
  EXPECT_TRUE(landing.faulted());
}

TYPED_TEST(BlendLandingTest, PastTheTargetTheMotorBrakesAtItsLimit) {
  using S = TypeParam;
  BlendLanding<S> landing;
  ASSERT_EQ(landing.configure(nominal_params<S>(1.0)), Status::Ok);
  landing.start(S(0), S(1));
  const auto cmd = landing.step(Estimate<S>{S(0.01), S(1.01), S(2), S(0)});  // 0.57° past
  ASSERT_EQ(cmd.kind, CommandKind::TorqueReference);
  EXPECT_NEAR(double(cmd.torque_reference), -0.1, 1e-6);
  // Reverse move: the same against −θ.
  ASSERT_EQ(landing.configure(nominal_params<S>(-1.0)), Status::Ok);
  landing.start(S(0), S(-1));
  EXPECT_NEAR(double(landing.step(Estimate<S>{S(0.01), S(-1.01), S(-2), S(0)}).torque_reference),
              0.1, 1e-6);
}

// At 250 Hz a shaft read 0.06° past the target at 13 °/s comes to rest within the sample under
// the motor's limit (a_max·Ts = 0.98 rad/s > 0.23 rad/s). The torque is held for the whole
// sample, so the limit's 0.1 N·m, five times the brake's hold, turned the shaft back once at rest:
// on `paper` at 250 Hz with the trim engaged such a sample (the estimate's noise near rest) took
// a landing 0.03° short to 0.32° short. The motor may add the larger of the brake's own torque
// (0.02 N·m) and what stops the shaft by the next sample with the brake (J·v/Ts − T_b − T_c =
// 0.006 N·m here; at 2 rad/s 0.23 N·m, so the limit stays).
TYPED_TEST(BlendLandingTest, NearRestPastTheTargetTheMotorDoesNotTurnTheShaftBack) {
  using S = TypeParam;
  for (const double d : {1.0, -1.0}) {
    BlendLandingParams<S> p = nominal_params<S>(d * 1.0);
    p.sample_period = S(4e-3);
    BlendLanding<S> landing;
    ASSERT_EQ(landing.configure(p), Status::Ok);
    landing.start(S(0), S(d));
    const double past = d * (1.0 + 0.06 * kDegree);
    const auto cmd = landing.step(Estimate<S>{S(0.1), S(past), S(d * 0.2265), S(0)});
    ASSERT_EQ(cmd.kind, CommandKind::TorqueReference);
    // against the motion, at most the brake's torque (fully on 0.1 s after the actuation)
    EXPECT_NEAR(d * double(cmd.torque_reference), -0.02, 1e-6) << "direction " << d;
    // Far from rest the limit stays: 2 rad/s is not shed within the sample.
    landing.start(S(0), S(d));
    const auto fast = landing.step(Estimate<S>{S(0.1), S(past), S(d * 2.0), S(0)});
    EXPECT_NEAR(d * double(fast.torque_reference), -0.1, 1e-6) << "direction " << d;
  }
}

TYPED_TEST(BlendLandingTest, TheModelsBrakeRisesWithItsLagFromTheActuation) {
  using S = TypeParam;
  BlendLanding<S> landing;
  ASSERT_EQ(landing.configure(nominal_params<S>(1.0)), Status::Ok);
  EXPECT_EQ(double(landing.brake_torque_at(S(1))), 0.0);  // not landing
  landing.start(S(1), S(1));
  EXPECT_EQ(double(landing.brake_torque_at(S(0.999))), 0.0);
  EXPECT_NEAR(double(landing.brake_torque_at(S(1.005))), 0.02 * (1 - std::exp(-1.0)), 1e-6);
  EXPECT_NEAR(double(landing.brake_torque_at(S(2))), 0.02, 1e-7);
}

TYPED_TEST(BlendLandingTest, AtRestItHoldsAndStaysHeld) {
  using S = TypeParam;
  BlendLanding<S> landing;
  ASSERT_EQ(landing.configure(nominal_params<S>(1.0)), Status::Ok);
  landing.start(S(0), S(1));
  EXPECT_EQ(landing.step(Estimate<S>{S(0.01), S(0.999), S(0.01), S(0)}).kind, CommandKind::Hold);
  EXPECT_TRUE(landing.at_rest());
  // A later sample that moves again does not restart the trim: the brake holds.
  EXPECT_EQ(landing.step(Estimate<S>{S(0.02), S(0.99), S(1), S(0)}).kind, CommandKind::Hold);
  EXPECT_EQ(double(landing.torque()), 0.0);
}

TYPED_TEST(BlendLandingTest, IdleUnconfiguredOrFaultedItCommandsTheBrakeWithoutMotorTorque) {
  using S = TypeParam;
  BlendLanding<S> idle;
  ASSERT_EQ(idle.configure(nominal_params<S>(1.0)), Status::Ok);
  auto cmd = idle.step(Estimate<S>{S(0), S(0.5), S(2), S(0)});
  EXPECT_EQ(cmd.kind, CommandKind::Brake);
  EXPECT_EQ(cmd.status, Status::Ok);

  BlendLanding<S> never;  // start() without configure()
  never.start(S(0), S(1));
  EXPECT_TRUE(never.faulted());
  EXPECT_EQ(never.fault_reason(), Status::NotConfigured);

  const S nan = std::numeric_limits<S>::quiet_NaN();
  const S inf = std::numeric_limits<S>::infinity();
  for (const Estimate<S>& bad : {Estimate<S>{nan, S(0.5), S(2), S(0)}, Estimate<S>{S(0), nan, S(2), S(0)},
                                 Estimate<S>{S(0), S(0.5), inf, S(0)}}) {
    BlendLanding<S> landing;
    ASSERT_EQ(landing.configure(nominal_params<S>(1.0)), Status::Ok);
    landing.start(S(0), S(1));
    cmd = landing.step(bad);
    EXPECT_EQ(cmd.kind, CommandKind::Brake);
    EXPECT_EQ(cmd.status, Status::Fault);
    EXPECT_EQ(landing.fault_reason(), Status::NonFiniteMeasurement);
  }
  {
    BlendLanding<S> landing;  // a disturbance that is not finite
    ASSERT_EQ(landing.configure(nominal_params<S>(1.0)), Status::Ok);
    landing.start(S(0), S(1));
    cmd = landing.step(Estimate<S>{S(0), S(0.5), S(2), S(0)}, nan);
    EXPECT_EQ(cmd.kind, CommandKind::Brake);
    EXPECT_EQ(cmd.status, Status::Fault);
    EXPECT_EQ(landing.fault_reason(), Status::NonFiniteMeasurement);
    // Latched: a good sample afterwards still brakes.
    EXPECT_EQ(landing.step(Estimate<S>{S(0.01), S(0.5), S(2), S(0)}).kind, CommandKind::Brake);
    EXPECT_EQ(double(landing.torque()), 0.0);
  }
  BlendLanding<S> sideways;  // a direction that is not ±1
  ASSERT_EQ(sideways.configure(nominal_params<S>(1.0)), Status::Ok);
  sideways.start(S(0), S(0));
  EXPECT_TRUE(sideways.faulted());
  BlendLanding<S> retarget;
  ASSERT_EQ(retarget.configure(nominal_params<S>(1.0)), Status::Ok);
  retarget.set_target(nan);
  EXPECT_EQ(retarget.fault_reason(), Status::InvalidTarget);
}

TYPED_TEST(BlendLandingTest, HugeFiniteInputGivesAFiniteTorqueWithinTheLimit) {
  using S = TypeParam;
  const S big = std::numeric_limits<S>::max() / S(4);
  BlendLanding<S> landing;
  ASSERT_EQ(landing.configure(nominal_params<S>(1.0)), Status::Ok);
  landing.start(S(0), S(1));
  for (const Estimate<S>& e : {Estimate<S>{S(0.01), S(0.5), big, S(0)}, Estimate<S>{S(0.01), -big, S(3), S(0)},
                               Estimate<S>{big, S(0.5), S(2), S(0)}}) {
    const auto cmd = landing.step(e);
    ASSERT_TRUE(std::isfinite(double(cmd.torque_reference)));
    EXPECT_LE(std::abs(double(cmd.torque_reference)), 0.1 + 1e-6);
  }
}

TYPED_TEST(BlendLandingTest, BadSettingsAreNamed) {
  using S = TypeParam;
  const S nan = std::numeric_limits<S>::quiet_NaN();
  struct Case {
    void (*spoil)(BlendLandingParams<S>&);
    const char* field;
  };
  const Case cases[] = {
      {[](BlendLandingParams<S>& p) { p.target = std::numeric_limits<S>::infinity(); }, "target"},
      {[](BlendLandingParams<S>& p) { p.inertia = 0; }, "inertia"},
      {[](BlendLandingParams<S>& p) { p.brake_torque = -1; }, "brake_torque"},
      {[](BlendLandingParams<S>& p) { p.coulomb_torque = -1; }, "coulomb_torque"},
      {[](BlendLandingParams<S>& p) { p.brake_lag = -1; }, "brake_lag"},
      {[](BlendLandingParams<S>& p) { p.torque_limit = 0; }, "torque_limit"},
      {[](BlendLandingParams<S>& p) { p.final_band = 0; }, "final_band"},
      {[](BlendLandingParams<S>& p) { p.taper_speed = 0; }, "taper_speed"},
      {[](BlendLandingParams<S>& p) { p.rest_speed = -1; }, "rest_speed"},
      {[](BlendLandingParams<S>& p) { p.filter_time = -1; }, "filter_time"},
      {[](BlendLandingParams<S>& p) { p.sample_period = 0; }, "sample_period"},
      {[](BlendLandingParams<S>& p) { p.angle_std = -1; }, "angle_std"},
      {[](BlendLandingParams<S>& p) { p.speed_std = std::numeric_limits<S>::quiet_NaN(); },
       "angle_std"},
      {[](BlendLandingParams<S>& p) { p.engage_z = 0; }, "angle_std"},
  };
  for (const Case& c : cases) {
    BlendLandingParams<S> p = nominal_params<S>(1.0);
    c.spoil(p);
    BlendLanding<S> landing;
    const Status s = landing.configure(p);
    EXPECT_STREQ(predstop::status_field(s), c.field);
    EXPECT_FALSE(landing.configured());
    landing.start(S(0), S(1));
    EXPECT_TRUE(landing.faulted());
  }
  BlendLandingParams<S> p = nominal_params<S>(1.0);
  p.torque_limit = nan;
  EXPECT_EQ(predstop::validate(p), Status::InvalidTorqueLimit);
}

}  // namespace
