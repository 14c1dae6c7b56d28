// The cheap PredictiveStop::step (reach() constants fixed at configure, the quadratic model of
// g(τ), Newton on its Taylor remainder) against a reference: the smallest root of
// g(τ) = θ(τ) + reach(ω(τ)) − θ_ref, found by bisection in long double with the kinematics
// functions themselves (eq. 5/12, brake lag, dead time). Random drives with Coulomb + viscous
// friction, a load, brake lag and approach accelerations up to ±20 rad/s²: the emitted command
// instant equals the reference to float (double) rounding, scaled by the problem's conditioning.
#include <gtest/gtest.h>

#include <cmath>
#include <random>

#include "predstop/kinematics.hpp"
#include "predstop/predictive_stop.hpp"

namespace {

using predstop::CommandKind;
using predstop::PredictiveStop;
using predstop::PredictiveStopParams;
using predstop::Status;
using LD = long double;

struct Drive {
  LD inertia, brake, coulomb, viscous, load, dead_time, lag;
};

// reach() as the physics defines it (predictive_stop.hpp's doc), in long double.
LD reference_reach(const Drive& d, LD w, LD acc) {
  const LD dir = w > 0 ? 1 : -1;
  LD travel = predstop::travel_during_delay(w, acc, d.dead_time);
  const LD wb = w + acc * d.dead_time;
  if (wb * dir <= 0) return predstop::travel_during_delay(w, acc, -w / acc);
  const LD a = (d.brake + d.coulomb + dir * d.load) / d.inertia;
  const LD b = d.viscous / d.inertia;
  travel += dir * predstop::travel_during_brake_lag(wb, d.brake / d.inertia, a, d.lag);
  travel += dir * predstop::braking_distance_coulomb_viscous(wb, a, b);
  return travel;
}

// Smallest τ >= 0 with g(τ) = 0 (g < 0 before it), by scanning then bisecting.
LD reference_tau(const Drive& d, LD angle, LD w, LD acc, LD target) {
  auto g = [&](LD tau) {
    return angle + w * tau + 0.5L * acc * tau * tau + reference_reach(d, w + acc * tau, acc) - target;
  };
  const LD dir = w > 0 ? 1 : -1;
  LD lo = 0, hi = 1e-3L;
  while (dir * g(hi) < 0) {
    lo = hi;
    hi *= 1.5L;
    if (hi > 100) return NAN;
  }
  for (int i = 0; i < 200; ++i) {
    const LD mid = 0.5L * (lo + hi);
    (dir * g(mid) < 0 ? lo : hi) = mid;
  }
  return 0.5L * (lo + hi);
}

template <class Scalar>
class FastPathTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(FastPathTest, Scalars);

TYPED_TEST(FastPathTest, CommandInstantIsTheRootOfG) {
  using S = TypeParam;
  std::mt19937_64 rng(1216);
  auto uni = [&](double lo, double hi) { return std::uniform_real_distribution<double>(lo, hi)(rng); };
  int checked = 0;
  double worst = 0;
  for (int n = 0; n < 4000; ++n) {
    Drive d{};
    d.inertia = static_cast<S>(uni(1e-4, 2e-3));
    d.brake = static_cast<S>(uni(5e-3, 5e-2));
    d.coulomb = static_cast<S>(n % 3 == 0 ? 0.0 : uni(0, 0.2) * static_cast<double>(d.brake));
    d.viscous = static_cast<S>(n % 2 == 0 ? 0.0 : uni(1e-6, 1e-3));
    d.load = static_cast<S>(n % 5 == 0 ? uni(-0.3, 0.3) * static_cast<double>(d.brake) : 0.0);
    d.dead_time = static_cast<S>(uni(0, 0.05));
    d.lag = static_cast<S>(n % 4 == 0 ? 0.0 : uni(0, 0.01));
    const double dir = n % 7 == 0 ? -1.0 : 1.0;
    const double speed = uni(0.5, 5.0);
    const double acc = (n % 6 == 0) ? 0.0 : uni(-20, 20);
    const double lead = uni(0.002, 0.8);
    if (speed + 1.5 * acc * lead <= 0.3 * speed) continue;  // clear of ω(τ) = 0 at the command
    const double approx_reach = speed * static_cast<double>(d.dead_time) +
                                speed * speed * static_cast<double>(d.inertia) /
                                    (2 * static_cast<double>(d.brake + d.coulomb));
    const double travel = speed * lead + 0.5 * acc * lead * lead;
    if (travel <= 0) continue;
    const S target = static_cast<S>(dir * uni(-3, 3));
    const S angle = static_cast<S>(static_cast<double>(target) - dir * (approx_reach + travel));
    const S t = static_cast<S>(uni(0, 2));
    const S w = static_cast<S>(dir * speed), a = static_cast<S>(dir * acc);

    PredictiveStopParams<S> p;
    p.target = target;
    p.inertia = static_cast<S>(d.inertia);
    p.brake_torque = static_cast<S>(d.brake);
    p.coulomb_torque = static_cast<S>(d.coulomb);
    p.viscous_coefficient = static_cast<S>(d.viscous);
    p.load_torque = static_cast<S>(d.load);
    p.dead_time = static_cast<S>(d.dead_time);
    p.brake_lag = static_cast<S>(d.lag);
    p.sample_period = S(1e-4);
    PredictiveStop<S> ctrl;
    ASSERT_EQ(ctrl.configure(p), Status::Ok);
    // The reference sees exactly the float (double) inputs the controller sees.
    const LD late = (LD(angle) + reference_reach(d, w, a) - LD(target)) * LD(dir);
    if (late >= 0) continue;  // too close: brakes now, not the case under test
    const LD tau = reference_tau(d, angle, w, a, target);
    if (!std::isfinite(static_cast<double>(tau))) continue;  // decelerates to rest before it
    const auto cmd = ctrl.step({t, angle, w, a});
    ASSERT_NE(cmd.kind, CommandKind::Hold) << "case " << n;
    const double fire = static_cast<double>(cmd.fire_time);
    const double expected = static_cast<double>(LD(t) + tau);
    // Conditioning: τ inherits the rounding of θ, θ_ref and t (|θ|/|ω| per ulp) and of t + τ.
    const double eps = std::numeric_limits<S>::epsilon();
    const double scale = 1.0 + std::fabs(expected) +
                         (std::fabs(static_cast<double>(angle)) + std::fabs(static_cast<double>(target)) +
                          static_cast<double>(reference_reach(d, w, a)) * dir) / speed;
    const double tol = 64 * eps * scale;
    const double err = std::fabs(fire - expected);
    worst = std::fmax(worst, err / (eps * scale));
    ASSERT_LE(err, tol) << "case " << n << " tau " << static_cast<double>(tau) << " acc " << acc
                        << " viscous " << static_cast<double>(d.viscous);
    ++checked;
  }
  EXPECT_GT(checked, 1500);
  std::printf("%d cases, worst |fire − reference| = %.1f eps × conditioning\n", checked, worst);
}

// The series and closed forms of the Taylor remainders agree with long double references.
TYPED_TEST(FastPathTest, SeriesHelpersMatchTheirClosedForms) {
  using S = TypeParam;
  const double eps = std::numeric_limits<S>::epsilon();
  for (double x = -0.9; x < 10; x += 0.0123) {
    const S xs = static_cast<S>(x);
    const LD xl = xs;
    // References: the long-double series where the closed forms cancel (|x| < 0.2), else those.
    LD ref2 = (xl - std::log1p(xl)) / (xl * xl);
    LD ref3 = (std::log1p(xl) - xl + 0.5L * xl * xl) / (xl * xl * xl);
    if (std::fabs(x) < 0.2) {
      ref2 = ref3 = 0;
      LD power = 1;  // (−x)^(n−2) for ref2, then reused shifted for ref3
      for (int n = 2; n < 80; ++n, power *= -xl) {
        ref2 += power / n;
        ref3 += power / (n + 1);
      }
    }
    const double r2 = static_cast<double>(predstop::detail::x_minus_log1p_over_x2(xs));
    const double r3 = static_cast<double>(predstop::detail::log1p_cubic_remainder(xs));
    // Cancellation of the closed forms just above the series range: ~x²/2 of x (40x) and
    // ~x³/3 of x (1000x); inside the series range the fixed-degree Horner sums are exact.
    const bool series = std::fabs(x) < 0.05;
    EXPECT_NEAR(r2, static_cast<double>(ref2), (series ? 4 : 128) * eps * std::fabs(static_cast<double>(ref2)))
        << "x = " << x;
    EXPECT_NEAR(r3, static_cast<double>(ref3), (series ? 4 : 4096) * eps * std::fabs(static_cast<double>(ref3)))
        << "z = " << x;
  }
}

}  // namespace
