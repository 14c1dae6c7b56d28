// The creep approach (creep_approach.hpp) of both predictive stops: the reference plan drops to
// ω_c and holds it for the settle time before the command, the stop lands from the creep on a
// perfect model, in float too, bad values are refused, and creep_speed 0 commands as without it.
#include <gtest/gtest.h>

#include <array>
#include <cmath>
#include <cstdio>
#include <utility>
#include <vector>

#include "predstop/creep_approach.hpp"
#include "predstop/drive_aware_stop.hpp"
#include "predstop/predictive_stop.hpp"
#include "predstop/speed_loop_windup.hpp"
#include "drive_loop_params.hpp"

using namespace predstop;

namespace {

// The drive as sim::SpeedDrive runs it, on the drive model's parameters: Drive ramps to the
// cruise speed, SpeedReference follows the command with the feed-forward R·T_ff/K_t, a stop
// command keeps the last other command. Returns the voltage held over the next sample.
template <class Scalar>
Scalar commanded_update(const DriveModelParams<Scalar>& p, DriveState<Scalar>& s,
                        const Command<Scalar>& c, Command<Scalar>& last) {
  if (c.kind != CommandKind::Brake && c.kind != CommandKind::Hold) last = c;
  Scalar ff = 0;
  if (last.kind == CommandKind::SpeedReference) {
    s.reference = last.speed_reference;
    ff = p.resistance * last.torque_reference / p.torque_constant;
  } else {
    const Scalar step = p.start_acceleration * p.sample_period;
    const Scalar gap = p.cruise_speed - s.reference;
    s.reference += gap > step ? step : (gap < -step ? -step : gap);
  }
  const Scalar error = s.reference - s.speed;
  const Scalar unsaturated = p.back_emf * s.reference + ff + p.speed_kp * error + s.integral;
  const Scalar vs = p.supply_voltage;
  auto sat = [vs](Scalar v) { return v > vs ? vs : (v < -vs ? -vs : v); };
  const bool out = (unsaturated > vs && error > 0) || (unsaturated < -vs && error < 0);
  if (!out) s.integral = sat(s.integral + p.speed_ki * error * p.sample_period);
  return sat(unsaturated);
}

template <class Scalar>
DriveAwareStopParams<Scalar> creep_params(double target, double cruise, double ts, double creep) {
  DriveAwareStopParams<Scalar> p = loop_params<Scalar>(target, cruise, ts);
  p.stop.creep_speed = Scalar(creep);
  return p;
}

// One closed loop whose truth is the drive model driven by the stop's commands, the estimate
// exact: the commands, the state at each sample, and the landing (rest angle − target) [rad].
template <class Scalar>
struct Loop {
  std::vector<Command<Scalar>> commands;
  std::vector<DriveState<Scalar>> states;
  double miss{NAN};
  double fire{NAN};          // fire instant [s]
  double fire_speed{NAN};    // true ω at the fire instant's sample [rad/s]
  bool settled{false};
};

// `Stop` is PredictiveStop or DriveAwareStop; `constant_speed` selects the former's step().
template <class Scalar, class Stop>
Loop<Scalar> run_loop(Stop& stop, const DriveAwareStopParams<Scalar>& p, bool constant_speed) {
  Loop<Scalar> out;
  DriveModel<Scalar> truth;
  EXPECT_EQ(truth.configure(drive_model_of(p)), Status::Ok);
  // The truth's braking: the drive-aware stop's braking part (zero dead time, the kick).
  DriveAwareStop<Scalar> braking;
  EXPECT_EQ(braking.configure(p), Status::Ok);
  const Scalar ts = p.stop.sample_period;
  DriveState<Scalar> s{};
  Command<Scalar> last{};
  for (int k = 0; k < 400000; ++k) {
    const Time<Scalar> t = Time<Scalar>(double(k) * double(ts));
    const Estimate<Scalar> est{t, s.angle, s.speed, truth.acceleration(s)};
    Command<Scalar> c;
    if constexpr (std::is_same_v<Stop, PredictiveStop<Scalar>>) {
      c = stop.step(est);
    } else {
      c = stop.step(est, {s.reference, s.integral, s.current, Scalar(0)});
    }
    (void)constant_speed;
    out.commands.push_back(c);
    out.states.push_back(s);
    const Scalar v = commanded_update(truth.params(), s, c, last);
    if (c.kind == CommandKind::Brake) {
      out.fire = seconds_of(c.fire_time);
      out.fire_speed = double(s.speed);
      out.settled = stop.creep_settled();
      const Scalar actuation = elapsed<Scalar>(c.fire_time, est.time) + p.stop.dead_time;
      Scalar now = Scalar(0);
      Scalar volts = v;
      while (now + ts <= actuation) {
        truth.propagate_sample(s, volts);
        now += ts;
        volts = commanded_update(truth.params(), s, c, last);
      }
      const DriveState<Scalar> a = truth.state_after(s, volts, actuation - now);
      out.miss = double(braking.rest_angle(a)) - double(p.stop.target);
      return out;
    }
    truth.propagate_sample(s, v);
  }
  return out;
}

// run_loop() of the drive-aware stop or of the constant-speed one on the same parameters.
template <class Scalar>
Loop<Scalar> run_either(const DriveAwareStopParams<Scalar>& p, bool drive_aware) {
  if (drive_aware) {
    DriveAwareStop<Scalar> stop;
    EXPECT_EQ(stop.configure(p), Status::Ok);
    return run_loop<Scalar>(stop, p, false);
  }
  PredictiveStop<Scalar> stop;
  EXPECT_EQ(stop.configure(p.stop), Status::Ok);
  return run_loop<Scalar>(stop, p, true);
}

}  // namespace

TEST(CreepApproach, TheReferenceDropsAtItsRateAndHoldsTheCreep) {
  CreepApproach<double> c;
  const double ts = 1e-3, wc = 0.2, a = 25.0, settle = 0.05;
  c.configure(wc, a, settle, ts, 0.01, 0.02);
  ASSERT_TRUE(c.enabled());
  // 4 rad/s towards +θ: D = (16 − 0.04)/50 + 0.2·0.05 + 0.02
  const double d = (16.0 - wc * wc) / (2 * a) + wc * settle + 0.02;
  EXPECT_NEAR(c.distance(1.0, 4.0), d, 1e-12);
  EXPECT_NEAR(c.distance(-1.0, -4.0), d - 0.01, 1e-12);
  // Not due: the crossing is more than a sample ahead.
  EXPECT_FALSE(c.plan(0.0, 1.0, d + 4.0 * 2 * ts, 4.0, 4.0));
  // Due inside the sample: t* = t + (e − D)/|ω|.
  ASSERT_TRUE(c.plan(1.0, 1.0, d + 4.0 * 0.4 * ts, 4.0, 4.0));
  EXPECT_NEAR(c.start_time(), 1.0 + 0.4 * ts, 1e-12);
  EXPECT_NEAR(c.hold_start(), 1.0 + 0.4 * ts + (4.0 - wc) / a, 1e-12);
  Command<double> cmd;
  c.command(1.0, 5e-4, cmd);  // before t*: still 4 rad/s, the feed-forward of the partial step
  EXPECT_EQ(cmd.kind, CommandKind::SpeedReference);
  EXPECT_DOUBLE_EQ(cmd.speed_reference, 4.0);
  EXPECT_NEAR(cmd.torque_reference, -5e-4 * a * 0.6, 1e-12);  // J·Δr/Ts to the next sample
  c.command(1.0 + ts, 5e-4, cmd);  // after the first, partial step: a·0.6 Ts
  EXPECT_NEAR(cmd.speed_reference, 4.0 - a * 0.6 * ts, 1e-12);
  EXPECT_NEAR(cmd.torque_reference, -5e-4 * a, 1e-12);
  EXPECT_FALSE(c.holding(1.0 + 2 * ts));
  const double hold = c.hold_start();
  c.command(hold + 1e-9, 5e-4, cmd);
  EXPECT_DOUBLE_EQ(cmd.speed_reference, wc);
  EXPECT_TRUE(c.holding(hold + 1e-9));
  EXPECT_FALSE(c.settled(hold + 0.4 * settle));
  EXPECT_TRUE(c.settled(hold + 0.51 * settle));
  // A reference below the creep rises to it (a move too short for the cruise).
  c.reset();
  ASSERT_TRUE(c.plan(0.0, -1.0, 0.0, -0.05, -0.05));
  EXPECT_NEAR(c.reference_at(0.002), -(0.05 + a * 0.002), 1e-12);
  EXPECT_DOUBLE_EQ(c.reference_at(1.0), -wc);
}

// The plan in the closed loop: Drive at cruise, then a reference that steps down by at most
// a_c·Ts per sample to sgn·ω_c and holds it, the command T_settle after the hold or later, the
// shaft at ω_c when it fires, and the landing on a perfect model (both directions, both
// predictors, 1 kHz and 250 Hz).
TEST(CreepApproach, PlansTheDropSettlesAndLandsFromTheCreep) {
  for (double ts : {1e-3, 4e-3}) {
    for (double dir : {1.0, -1.0}) {
      for (double wc : {0.17, 0.35, 0.7}) {
        for (bool drive_aware : {true, false}) {
          const double target = dir * 4.0, cruise = dir * 5.0;
          DriveAwareStopParams<double> p = creep_params<double>(target, cruise, ts, wc);
          const Loop<double> loop = run_either<double>(p, drive_aware);
          const auto label = [&] {
            return std::to_string(ts) + " " + std::to_string(dir) + " " + std::to_string(wc) +
                   (drive_aware ? " drive" : " constant");
          };
          ASSERT_TRUE(std::isfinite(loop.miss)) << label();
          EXPECT_TRUE(loop.settled) << label();
          // The plan: Drive, then SpeedReference monotone towards the creep, then held.
          std::size_t first = 0;
          while (loop.commands[first].kind == CommandKind::Drive) ++first;
          ASSERT_LT(first, loop.commands.size());
          double previous = loop.commands[first].speed_reference;  // |ω̂| or the drive's
          double held_since = NAN;
          for (std::size_t k = first + 1; k < loop.commands.size(); ++k) {
            const Command<double>& c = loop.commands[k];
            if (c.kind == CommandKind::Brake) break;
            ASSERT_EQ(c.kind, CommandKind::SpeedReference) << label() << " " << k;
            const double step = dir * (previous - c.speed_reference);
            EXPECT_GE(step, -1e-12) << label();
            EXPECT_LE(step, 25.0 * ts + 1e-9) << label();
            if (std::isnan(held_since) && c.speed_reference == dir * wc) held_since = double(k) * ts;
            if (!std::isnan(held_since)) {
              EXPECT_EQ(c.speed_reference, dir * wc);
            }
            previous = c.speed_reference;
          }
          ASSERT_FALSE(std::isnan(held_since)) << label();
          EXPECT_GE(loop.fire - held_since, 0.025 - ts) << label();
          // the creep runs a few % fast after the drop's corner (the current's lag L/R)
          EXPECT_NEAR(loop.fire_speed, dir * wc, 0.05 * wc) << label();
          // Landing: the drive-aware stop predicts this truth exactly; the constant-speed stop
          // misses by what ω's settling and the current's kick (its model has none) leave.
          EXPECT_LT(std::abs(loop.miss), drive_aware ? 1e-6 : 2e-4) << label() << " " << loop.miss;
          // The time the creep costs beyond the plan's settle: less than a few samples' worth.
          EXPECT_LT(loop.fire - held_since, 0.05 + (drive_aware ? 0.02 : 0.03)) << label();
        }
      }
    }
  }
}

// The drive-aware stop's table path from the held creep predicts as its stepped model does.
// The closed loop of `p` twice: with the drive-aware stop's tables (`tables`) and with its
// stepped model alone (`stepped`); the loops of each, in that order.
std::pair<Loop<double>, Loop<double>> tables_and_stepped(const DriveAwareStopParams<double>& p,
                                                         DriveAwareStop<double>& tables,
                                                         DriveAwareStop<double>& stepped) {
  EXPECT_EQ(tables.configure(p), Status::Ok);
  EXPECT_EQ(stepped.configure(p), Status::Ok);
  stepped.use_closed_form(false);
  return {run_loop<double>(tables, p, false), run_loop<double>(stepped, p, false)};
}

TEST(CreepApproach, TheDriveAwareTablesAgreeWithTheSteppedModelFromTheCreep) {
  for (double ts : {1e-3, 4e-3}) {
    DriveAwareStopParams<double> p = creep_params<double>(3.0, 6.0, ts, 0.35);
    p.stop.fire_time_filter = 0.06;
    DriveAwareStop<double> tables, stepped;
    const auto [a, b] = tables_and_stepped(p, tables, stepped);
    EXPECT_GT(tables.closed_form_steps(), 10);
    EXPECT_NEAR(a.fire, b.fire, 1e-9) << ts;
    EXPECT_LT(std::abs(a.miss), 1e-5) << ts;
  }
}

// float: the same plan and landing to float's precision of the instants (Time<float>).
TEST(CreepApproach, FloatLandsAsDouble) {
  for (double ts : {1e-3, 4e-3}) {
    for (bool drive_aware : {true, false}) {
      DriveAwareStopParams<float> pf = creep_params<float>(-4.0, -5.0, ts, 0.35);
      DriveAwareStopParams<double> pd = creep_params<double>(-4.0, -5.0, ts, 0.35);
      const Loop<float> f = run_either<float>(pf, drive_aware);
      const Loop<double> d = run_either<double>(pd, drive_aware);
      EXPECT_TRUE(f.settled) << ts << " " << drive_aware;
      EXPECT_TRUE(d.settled) << ts << " " << drive_aware;
      EXPECT_NEAR(f.miss, d.miss, 2e-4) << ts << " " << drive_aware;
      EXPECT_NEAR(f.fire, d.fire, 2e-3) << ts << " " << drive_aware;
    }
  }
}

// The speed loop's windup (speed_loop_windup.hpp) against a fine simulation of its own
// equations: a wound-up integral and a shaft ahead of its reference travel what ė = −a·e − b·ΔI,
// Δİ = K_i·e says, over a few samples and over the whole unwinding ((ΔI − e·0)/K_i at the end).
TEST(SpeedLoopWindup, TravelsWhatTheLoopsEquationsSay) {
  DriveModelParams<double> d;  // paper's loop: K_p 1 V·s/rad, K_i 5 V/rad
  SpeedLoopWindup<double> windup;
  windup.configure(d);
  const double a = d.torque_constant * (d.back_emf + d.speed_kp) / (d.inertia * d.resistance);
  const double b = d.torque_constant / (d.inertia * d.resistance);
  for (const auto& start : {std::array<double, 2>{-0.6, 0.6}, std::array<double, 2>{0.4, 0.2}}) {
    double e = start[0], di = start[1], travel = 0.0;
    const double h = 1e-6;
    for (int n = 1; n <= 2000; ++n) {  // 2 s in 1 µs Euler steps, compared every 0.5 s
      for (int k = 0; k < 1000; ++k) {
        const double de = -a * e - b * di, ddi = d.speed_ki * e;
        travel -= e * h;  // ∫(ω − r) = −∫e
        e += h * de;
        di += h * ddi;
      }
      if (n % 500 == 0) {
        EXPECT_NEAR(windup.travel(start[0], start[1], n), travel, 2e-4 * (1.0 + std::abs(travel)))
            << n;
      }
    }
    // Unwound: K_i·∫e = −ΔI(0).
    EXPECT_NEAR(windup.travel(start[0], start[1], 4000), start[1] / d.speed_ki, 1e-4);
  }
  // Φᴺ is kept for the last N: interleaved N answer as fresh objects do, to the bit; a new
  // configure forgets it.
  for (int n : {300, 301, 300, 7, 300}) {
    SpeedLoopWindup<double> fresh;
    fresh.configure(d);
    EXPECT_EQ(windup.travel(-0.6, 0.6, n), fresh.travel(-0.6, 0.6, n)) << n;
    EXPECT_EQ(windup.travel(0.4, 0.2, n), fresh.travel(0.4, 0.2, n)) << n;
  }
  DriveModelParams<double> p_only = d;
  p_only.speed_ki = 0.0;
  windup.configure(p_only);
  EXPECT_EQ(windup.travel(-0.6, 0.6, 100), 0.0);
  EXPECT_EQ(SpeedLoopWindup<double>{}.travel(-0.6, 0.6, 0), 0.0);
  DriveModelParams<double> slow = d;
  slow.speed_ki = 2.5;  // the kept Φᴺ of the earlier loop must not answer for this one
  windup.configure(d);
  (void)windup.travel(-0.6, 0.6, 300);
  windup.configure(slow);
  SpeedLoopWindup<double> fresh;
  fresh.configure(slow);
  EXPECT_EQ(windup.travel(-0.6, 0.6, 300), fresh.travel(-0.6, 0.6, 300));
}

// With the windup known, a start ramp's overshoot no longer makes the plan fire from the drop:
// these moves (6 rad/s, ω_c = 0.17 rad/s) fired with the reference still at ≈ 3–3.7 rad/s
// before; now the reference holds the creep for T_settle/2 first. The loop is still unwinding
// then (the shaft at 0.46–0.53 rad/s here: the windup's distance is reserved, not its time).
TEST(CreepApproach, TheLoopsWindupLetsAStartRampsOvershootSettle) {
  for (const double target : {1.4, 1.6}) {
    DriveAwareStopParams<double> p = creep_params<double>(target, 6.0, 1e-3, 0.17);
    const Loop<double> loop = run_either<double>(p, true);
    EXPECT_TRUE(loop.settled) << target;
    EXPECT_LT(std::abs(loop.miss), 1e-9) << target;
    EXPECT_LT(loop.fire_speed, 4.0 * 0.17) << target;  // (before: ≈ 3 rad/s)
  }
}

// A move too short for the plan: the drop starts at once and the stop fires when it must, from
// the drop, and says so (creep_settled() false); it still lands.
TEST(CreepApproach, AMoveTooShortForThePlanFiresFromTheDropAndSaysSo) {
  for (bool drive_aware : {true, false}) {
    DriveAwareStopParams<double> p = creep_params<double>(0.3, 6.0, 1e-3, 0.17);
    const Loop<double> loop = run_either<double>(p, drive_aware);
    ASSERT_TRUE(std::isfinite(loop.miss)) << drive_aware;
    EXPECT_FALSE(loop.settled) << drive_aware;
    EXPECT_LT(std::abs(loop.miss), drive_aware ? 1e-5 : 0.05) << drive_aware << " " << loop.miss;
  }
}

// A drop too slow for the move (a_c = 5 rad/s²), the stop fires while the reference is dropping.
// From the command on the drive repeats the last reference it was given (with its feed-forward)
// until the actuation, so the stop's model must hold it too through the dead time: a model that
// went on dropping landed such fires 0.22–0.53° past the target; holding it, they land exactly.
TEST(CreepApproach, AFireFromTheDropHoldsTheDrivesLastReferenceThroughTheDeadTime) {
  for (const double target : {1.6, 2.0}) {
    DriveAwareStopParams<double> p = creep_params<double>(target, 6.0, 1e-3, 0.17);
    p.stop.creep_deceleration = 5.0;
    const Loop<double> loop = run_either<double>(p, true);
    ASSERT_TRUE(std::isfinite(loop.miss)) << target;
    EXPECT_FALSE(loop.settled) << target;
    EXPECT_GT(loop.states.back().reference, 2.0 * 0.17) << target;  // mid-drop
    EXPECT_LT(std::abs(loop.miss), 1e-9) << target << " " << loop.miss;
  }
}

// On the drop the dead time's drive, holding its last reference with that step's feed-forward,
// comes from the window's table (the integral shifted by the feed-forward voltage): the same
// command instant as the stepped model, for a fire from the drop and from the settled creep.
TEST(CreepApproach, TheDropsTableWindowAgreesWithTheSteppedModel) {
  for (double ts : {1e-3, 4e-3}) {
    for (const double target : {1.6, 2.0, 4.0}) {
      DriveAwareStopParams<double> p = creep_params<double>(target, 6.0, ts, 0.17);
      p.stop.creep_deceleration = 5.0;
      DriveAwareStop<double> tables, stepped;
      const auto [a, b] = tables_and_stepped(p, tables, stepped);
      EXPECT_GT(tables.drop_table_samples(), 10) << ts << " " << target;
      EXPECT_EQ(stepped.drop_table_samples(), 0);
      EXPECT_NEAR(a.fire, b.fire, 1e-9) << ts << " " << target;
      EXPECT_NEAR(a.miss, b.miss, 1e-9) << ts << " " << target;
    }
  }
}

TEST(CreepApproach, BadValuesAreRefused) {
  PredictiveStopParams<double> p;
  PredictiveStop<double> s;
  DriveAwareStop<double> d;
  DriveAwareStopParams<double> dp;
  const auto both = [&](Status expected) {
    EXPECT_EQ(s.configure(p), expected);
    dp.stop = p;
    EXPECT_EQ(d.configure(dp), expected);
  };
  for (double bad : {-0.1, double(NAN), double(INFINITY)}) {
    p = {};
    p.creep_speed = bad;
    both(Status::InvalidCreepSpeed);
  }
  p = {};
  p.creep_speed = p.rest_speed;  // would count as at rest
  both(Status::InvalidCreepSpeed);
  p = {};
  p.creep_speed = 0.2;
  p.creep_deceleration = 0.0;
  both(Status::InvalidCreepDeceleration);
  p.creep_deceleration = NAN;
  both(Status::InvalidCreepDeceleration);
  p = {};
  p.creep_speed = 0.2;
  p.creep_settle_time = -1e-3;
  both(Status::InvalidCreepSettleTime);
  p.creep_settle_time = INFINITY;
  both(Status::InvalidCreepSettleTime);
  p = {};
  p.creep_speed = 0.2;
  both(Status::Ok);
  EXPECT_STREQ(status_field(Status::InvalidCreepSpeed), "creep_speed");
  EXPECT_STREQ(status_field(Status::InvalidCreepDeceleration), "creep_deceleration");
  EXPECT_STREQ(status_field(Status::InvalidCreepSettleTime), "creep_settle_time");
}

// creep_speed 0 (the default): no approach, whatever its other settings; the commands are bit
// for bit those of a stop configured without them.
TEST(CreepApproach, CreepZeroCommandsAsWithoutIt) {
  for (double ts : {1e-3, 4e-3}) {
    DriveAwareStopParams<double> plain = creep_params<double>(2.0, 5.0, ts, 0.0);
    plain.stop.fire_time_filter = 0.06;
    DriveAwareStopParams<double> other = plain;
    other.stop.creep_deceleration = 3.0;
    other.stop.creep_settle_time = 0.3;
    DriveAwareStop<double> a, b;
    ASSERT_EQ(a.configure(plain), Status::Ok);
    ASSERT_EQ(b.configure(other), Status::Ok);
    const Loop<double> la = run_loop<double>(a, plain, false);
    const Loop<double> lb = run_loop<double>(b, other, false);
    PredictiveStop<double> c, e;
    ASSERT_EQ(c.configure(plain.stop), Status::Ok);
    ASSERT_EQ(e.configure(other.stop), Status::Ok);
    const Loop<double> lc = run_loop<double>(c, plain, true);
    const Loop<double> le = run_loop<double>(e, other, true);
    for (const auto* pair : {&la, &lc}) {
      const Loop<double>& x = *pair;
      const Loop<double>& y = pair == &la ? lb : le;
      ASSERT_EQ(x.commands.size(), y.commands.size());
      for (std::size_t k = 0; k < x.commands.size(); ++k) {
        EXPECT_EQ(x.commands[k].kind, y.commands[k].kind);
        EXPECT_NE(x.commands[k].kind, CommandKind::SpeedReference);
        EXPECT_EQ(x.commands[k].fire_time, y.commands[k].fire_time);
        EXPECT_EQ(x.commands[k].predicted_stop_angle, y.commands[k].predicted_stop_angle);
      }
      EXPECT_EQ(x.miss, y.miss);
      EXPECT_FALSE(x.settled);
    }
  }
}
