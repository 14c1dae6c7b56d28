// The bridge's cut-off in the measured current: a synthetic driven current (offset, white noise,
// 12-bit quantization) switched off at a known instant between samples and decaying with τ_e;
// the detector must date it within its own σ, and never on a noise spike, a slow zero crossing
// or a drive that runs on almost no current.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>

#include "predstop/bridge_cutoff.hpp"

namespace {

using predstop::BridgeCutoff;
using predstop::BridgeCutoffParams;
using predstop::Status;

constexpr double kTs = 1e-3;
constexpr double kTau = 2.5e-4;

// Measured current at sample k: `driven(t)` until the cut at t_cut, then its decay.
template <class Driven>
double measured(const Driven& driven, double t, double t_cut, std::mt19937& rng) {
  std::normal_distribution<double> g(0.0, 5e-3);
  const double i = t < t_cut ? driven(t) : driven(t_cut) * std::exp(-(t - t_cut) / kTau);
  const double q = 5.0 / 4096.0;  // ±2.5 A, 12 bit
  return std::round((i + 5e-4 + g(rng)) / q) * q;
}

template <class Driven>
BridgeCutoff<double> run(const Driven& driven, double t_cut, unsigned seed, double command = 0.5) {
  BridgeCutoff<double> d;
  EXPECT_EQ(d.configure(BridgeCutoffParams<double>{}), Status::Ok);
  d.arm(command);
  std::mt19937 rng(seed);
  for (int k = 400; k < 700; ++k) {
    const double t = k * kTs;
    d.update(t, measured(driven, t, t_cut, rng));
  }
  return d;
}

TEST(BridgeCutoff, DatesTheCutWithinItsSigmaAtAnyPhaseAndSign) {
  int detected = 0;
  double worst_z = 0.0;
  for (double level : {0.1, -0.06, 0.05}) {
    for (int phase = 0; phase < 10; ++phase) {
      const double t_cut = 0.527 + 0.1e-3 * phase;  // all positions inside the sample
      const auto driven = [level](double t) { return level * (1.0 + 0.2 * std::sin(30.0 * t)); };
      const BridgeCutoff<double> d = run(driven, t_cut, 7 + phase);
      if (!d.detected()) continue;
      ++detected;
      EXPECT_GT(d.cutoff_std(), 0.0);
      EXPECT_LT(d.cutoff_std(), 0.4 * kTs);
      worst_z = std::max(worst_z, std::abs(predstop::seconds_of(d.cutoff_time()) - t_cut) / d.cutoff_std());
      EXPECT_NEAR(predstop::seconds_of(d.cutoff_time()), t_cut, 0.5 * kTs) << level << " " << phase;
      EXPECT_DOUBLE_EQ(d.dead_time(), predstop::seconds_of(d.cutoff_time()) - 0.5);  // armed at the command, 0.5 s
    }
  }
  EXPECT_GE(detected, 26);  // of 30: a cut just before a sample may be passed over
  EXPECT_LT(worst_z, 4.0);
}

TEST(BridgeCutoff, ASampleWithinTheNoiseAfterADecayedCutIsNotDatedByTheDecay) {
  // 250 Hz: the cut falls 1.5–3.9 ms before the next sample, so that sample reads the noise of
  // a decayed current (e^{-6} of 0.1 A at most). A reading a few σ above zero must widen the
  // cut's window, not date it a fraction of τ_e before the sample with a σ of 0.1 ms.
  constexpr double ts = 4e-3;
  BridgeCutoffParams<double> p;
  p.sample_period = ts;
  int detected = 0, beyond_4_sigma = 0;
  for (unsigned seed = 1; seed <= 3000; ++seed) {
    BridgeCutoff<double> d;
    ASSERT_EQ(d.configure(p), Status::Ok);
    d.arm(0.5);
    std::mt19937 rng(seed);
    const double t_cut = 0.5201 + 2.4e-3 * (seed % 17) / 17.0;  // 1.5–3.9 ms before 0.524 s
    const auto driven = [](double) { return 0.1; };
    for (int k = 100; k < 175; ++k) {
      const double t = k * ts;
      d.update(t, measured(driven, t, t_cut, rng));
    }
    if (!d.detected()) continue;
    ++detected;
    const double z = std::abs(predstop::seconds_of(d.cutoff_time()) - t_cut) / d.cutoff_std();
    if (z > 4.0) ++beyond_4_sigma;
  }
  EXPECT_GE(detected, 2940);  // a confirm sample above offset + 3σ passes a stop over (≈ 1 %)
  // Gaussian noise above 4σ on one side: 3·10⁻⁵ of the samples (with the old 2σ gate, ≈ 2 %).
  EXPECT_LE(beyond_4_sigma, 2);
}

TEST(BridgeCutoff, NoCutOnASpikeASlowZeroCrossingOrANearZeroCurrent) {
  // One noise spike above the threshold, then nothing (the drive cruises on 2 mA).
  const auto spike = [](double t) { return std::abs(t - 0.55) < 0.5e-3 ? 0.08 : 0.002; };
  EXPECT_FALSE(run(spike, 10.0, 3).detected());
  // The driven current crossing zero in 20 ms (a speed loop's overshoot), never cut.
  const auto crossing = [](double t) { return 0.08 - 4.0 * (t - 0.5); };
  for (unsigned seed = 1; seed <= 20; ++seed) EXPECT_FALSE(run(crossing, 10.0, seed).detected());
  // Almost no current before the cut: nothing to see.
  const auto idle = [](double) { return 0.01; };
  EXPECT_FALSE(run(idle, 0.527, 5).detected());
  // A cut before the command is not this stop's.
  const auto on = [](double) { return 0.1; };
  EXPECT_FALSE(run(on, 0.45, 5, 0.5).detected());
}

TEST(BridgeCutoff, BadSettingsNameTheFieldAndNonFiniteSamplesAreSkipped) {
  BridgeCutoffParams<double> p;
  p.electrical_time_constant = 0.0;
  BridgeCutoff<double> d;
  EXPECT_EQ(d.configure(p), Status::InvalidElectricalTimeConstant);
  p = BridgeCutoffParams<double>{};
  p.current_noise_std = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(d.configure(p), Status::InvalidMeasurementNoise);
  p = BridgeCutoffParams<double>{};
  p.sample_period = -1e-3;
  EXPECT_EQ(d.configure(p), Status::InvalidSamplePeriod);
  p = BridgeCutoffParams<double>{};
  p.confirm_samples = 0;
  EXPECT_EQ(d.configure(p), Status::InvalidCutoffGate);
  p = BridgeCutoffParams<double>{};
  p.decay_sigmas = p.on_sigmas;  // the decay must be seen below the "on" level
  EXPECT_EQ(d.configure(p), Status::InvalidCutoffGate);
  EXPECT_STREQ(predstop::status_field(Status::InvalidCutoffGate), "on_sigmas");
  // Unconfigured: never detects.
  d.arm(0.0);
  for (int k = 0; k < 50; ++k) d.update(k * kTs, k < 20 ? 0.1 : 0.0);
  EXPECT_FALSE(d.detected());
  EXPECT_TRUE(std::isnan(predstop::seconds_of(d.cutoff_time())));
  EXPECT_TRUE(std::isnan(d.dead_time()));
  // Configured, with NaN samples in between: still dated right.
  ASSERT_EQ(d.configure(BridgeCutoffParams<double>{}), Status::Ok);
  d.arm(0.0);
  for (int k = 0; k < 50; ++k) {
    d.update(k * kTs + 0.5e-3, std::numeric_limits<double>::quiet_NaN());
    d.update(k * kTs, k < 20 ? 0.1 : 0.0);
  }
  ASSERT_TRUE(d.detected());
  EXPECT_GT(predstop::seconds_of(d.cutoff_time()), 19e-3);
  EXPECT_LT(predstop::seconds_of(d.cutoff_time()), 20e-3);
}

TEST(BridgeCutoff, FloatFindsTheSameCut) {
  BridgeCutoff<float> f;
  ASSERT_EQ(f.configure(BridgeCutoffParams<float>{}), Status::Ok);
  f.arm(0.0f);
  const double t_cut = 20.4e-3;
  for (int k = 0; k < 50; ++k) {
    const double t = k * kTs;
    const double i = t < t_cut ? 0.1 : 0.1 * std::exp(-(t - t_cut) / kTau);
    f.update(static_cast<float>(t), static_cast<float>(i));
  }
  ASSERT_TRUE(f.detected());
  EXPECT_NEAR(predstop::seconds_of(f.cutoff_time()), t_cut, 3.0 * f.cutoff_std());
  EXPECT_LT(f.cutoff_std(), 0.2 * kTs);
}

}  // namespace
