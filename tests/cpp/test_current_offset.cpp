// The current reading's offset, learned with the bridge off: the mean of the readings once the
// winding current has decayed, in double and float; the bridge on, a flowing current or a
// non-finite reading never enters it; bad settings name their field.
#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <random>
#include <tuple>

#include "predstop/current_offset.hpp"

namespace {

using predstop::CurrentOffset;
using predstop::CurrentOffsetParams;
using predstop::Status;

template <class Scalar>
CurrentOffset<Scalar> configured(int memory = 1000, int settle = 3) {
  CurrentOffsetParams<Scalar> p;
  p.memory_samples = memory;
  p.settle_samples = settle;
  CurrentOffset<Scalar> c;
  EXPECT_EQ(c.configure(p), Status::Ok);
  return c;
}

TEST(CurrentOffset, AtPowerOnTheMeanOfTheReadingsIsTheOffset) {
  CurrentOffset<double> c = configured<double>();
  EXPECT_EQ(c.corrected(0.25), 0.25);  // nothing learned: the reading itself
  std::mt19937 rng(3);
  std::normal_distribution<double> noise(0.0, 0.01);
  double sum = 0.0;
  for (int k = 0; k < 100; ++k) {
    const double r = 0.01 + noise(rng);
    sum += r;
    c.update(r, false);  // at rest, the bridge off since power-on: every reading counts
  }
  EXPECT_EQ(c.samples(), 100);
  EXPECT_NEAR(c.offset(), sum / 100.0, 1e-15);
  EXPECT_NEAR(c.offset(), 0.01, 3.0 * 0.01 / 10.0);  // σ/√n
  EXPECT_NEAR(c.corrected(0.5), 0.5 - c.offset(), 1e-15);
}

TEST(CurrentOffset, TheBridgeOnAndItsDecayNeverEnterTheMean) {
  CurrentOffset<double> c = configured<double>(1000, 3);
  for (int k = 0; k < 10; ++k) c.update(0.02, false);
  ASSERT_DOUBLE_EQ(c.offset(), 0.02);
  for (int k = 0; k < 50; ++k) c.update(0.08, true);  // driven: a current, not the offset
  // the cut: the first settle_samples readings carry the decay and are skipped
  c.update(0.09, false);
  c.update(0.05, false);
  c.update(0.03, false);
  EXPECT_EQ(c.samples(), 10);
  EXPECT_DOUBLE_EQ(c.offset(), 0.02);
  c.update(0.02, false);  // settled
  EXPECT_EQ(c.samples(), 11);
  EXPECT_DOUBLE_EQ(c.offset(), 0.02);
  // beyond max_offset (0.1 A): a current flows, whatever the drive says; a NaN is skipped too
  c.update(0.5, false);
  c.update(std::numeric_limits<double>::quiet_NaN(), false);
  EXPECT_EQ(c.samples(), 11);
  EXPECT_DOUBLE_EQ(c.offset(), 0.02);
}

TEST(CurrentOffset, PastItsMemoryItFollowsADriftExponentially) {
  CurrentOffset<double> c = configured<double>(10, 0);
  for (int k = 0; k < 10; ++k) c.update(0.0, false);
  for (int k = 0; k < 10; ++k) c.update(0.01, false);
  EXPECT_EQ(c.samples(), 10);
  // b̂ += (r − b̂)/10 ten times from 0: 0.01·(1 − 0.9¹⁰)
  EXPECT_NEAR(c.offset(), 0.01 * (1.0 - std::pow(0.9, 10)), 1e-15);
  c.reset();
  EXPECT_EQ(c.samples(), 0);
  EXPECT_EQ(c.offset(), 0.0);
}

TEST(CurrentOffset, FloatMatchesDouble) {
  CurrentOffset<double> d = configured<double>();
  CurrentOffset<float> f = configured<float>();
  std::mt19937 rng(5);
  std::normal_distribution<double> noise(0.0, 0.01);
  for (int k = 0; k < 1000; ++k) {
    const double r = -0.004 + noise(rng);
    d.update(r, false);
    f.update(static_cast<float>(r), false);
  }
  EXPECT_NEAR(static_cast<double>(f.offset()), d.offset(), 1e-6);
}

TEST(CurrentOffset, BadSettingsNameTheirFieldAndLearnNothing) {
  for (const auto& [memory, settle, bound] :
       {std::tuple{0, 3, 0.1}, std::tuple{2000000, 3, 0.1}, std::tuple{10, -1, 0.1},
        std::tuple{10, 3, 0.0}, std::tuple{10, 3, std::numeric_limits<double>::infinity()}}) {
    CurrentOffsetParams<double> p;
    p.memory_samples = memory;
    p.settle_samples = settle;
    p.max_offset = bound;
    CurrentOffset<double> c;
    EXPECT_EQ(c.configure(p), Status::InvalidCurrentOffsetMemory);
    EXPECT_STREQ(predstop::status_field(Status::InvalidCurrentOffsetMemory), "memory_samples");
    c.update(0.01, false);
    EXPECT_EQ(c.samples(), 0);
    EXPECT_EQ(c.corrected(0.3), 0.3);
  }
}

}  // namespace
