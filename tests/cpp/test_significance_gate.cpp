// The significance gate: how much of a learned change reaches a model (none within its σ, all
// well beyond), by Mahalanobis distance, as a convex blend that stays exact at its ends.
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>

#include "predstop/detail/significance_gate.hpp"

namespace {

using predstop::detail::gated_estimate;
using predstop::detail::gated_share;

TEST(SignificanceGate, NoneWithinTheGateAllFromTwiceItLinearBetween) {
  EXPECT_EQ(gated_share(0.0, 3.0), 0.0);
  EXPECT_EQ(gated_share(3.0, 3.0), 0.0);
  EXPECT_DOUBLE_EQ(gated_share(4.5, 3.0), 0.5);
  EXPECT_EQ(gated_share(6.0, 3.0), 1.0);
  EXPECT_EQ(gated_share(1e30, 3.0), 1.0);
  EXPECT_EQ(gated_share(std::numeric_limits<double>::quiet_NaN(), 3.0), 0.0);
  EXPECT_EQ(gated_share(4.5f, 3.0f), 0.5f);
}

TEST(SignificanceGate, MeasuresTheChangeByItsCovariance) {
  // σ = 1 and 0.1, strongly correlated: a change along the well-known direction stands out even
  // where each coordinate alone is within its σ.
  Eigen::Matrix2d c;
  c << 1.0, 0.099, 0.099, 0.01;  // correlation 0.99
  const Eigen::Vector2d along(1.0, 0.1);     // along the correlation: z ≈ 1
  const Eigen::Vector2d across(0.5, -0.05);  // across it: each within 1 σ, z ≈ 7
  EXPECT_EQ((gated_share)(along, c, 3.0), 0.0);
  EXPECT_EQ((gated_share)(across, c, 3.0), 1.0);
  // A diagonal covariance: z = √(Σ (Δ_i/σ_i)²) = 4.5 → half.
  const Eigen::Matrix2d d = Eigen::Vector2d(4.0, 1.0).asDiagonal();
  const Eigen::Vector2d change(2.0 * 4.5 / std::sqrt(2.0), 4.5 / std::sqrt(2.0));
  EXPECT_NEAR((gated_share)(change, d, 3.0), 0.5, 1e-12);
}

TEST(SignificanceGate, ACovarianceItCannotUseCarriesTheWholeChange) {
  const Eigen::Vector2d change(1e-3, 0.0);
  const Eigen::Matrix2d zero = Eigen::Matrix2d::Zero();
  EXPECT_EQ((gated_share)(change, zero, 3.0), 1.0);
  Eigen::Matrix2d nan = Eigen::Matrix2d::Identity();
  nan(0, 0) = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ((gated_share)(change, nan, 3.0), 1.0);
  const Eigen::Matrix2d indefinite = Eigen::Vector2d(1.0, -1.0).asDiagonal();
  EXPECT_EQ((gated_share)(change, indefinite, 3.0), 1.0);
}

TEST(SignificanceGate, TheBlendIsExactAtItsEndsAndStaysPositive) {
  const Eigen::Matrix2d c = Eigen::Vector2d(1e-12, 1e-12).asDiagonal();
  const Eigen::Vector2d prior(5e-4, 2e-3);
  // A tiny estimate far out of its σ: the estimate itself, not prior + (estimate − prior) = 0.
  const Eigen::Vector2d tiny(3e-292, 2e-3);
  EXPECT_EQ((gated_estimate(prior, tiny, c, 3.0)), tiny);
  EXPECT_GT((gated_estimate(prior, tiny, c, 3.0))(0), 0.0);
  // Within σ: the prior exactly.
  const Eigen::Vector2d near = prior + Eigen::Vector2d(1e-6, -1e-6);
  EXPECT_EQ((gated_estimate(prior, near, c, 3.0)), prior);
  // Between: on the segment, at the share.
  const Eigen::Vector2d mid = prior + Eigen::Vector2d(4.5e-6, 0.0);
  const Eigen::Vector2d m = gated_estimate(prior, mid, c, 3.0);
  EXPECT_NEAR(m(0), prior(0) + 0.5 * 4.5e-6, 1e-15);
  EXPECT_EQ(m(1), prior(1));
}

}  // namespace
