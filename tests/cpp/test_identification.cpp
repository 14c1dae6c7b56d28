// In-move identification: RLS against the batch least-squares solution, forgetting, bounded
// covariance, plausibility band, outlier gate and faults; the drive identifier on a synthetic
// start ramp + cruise (eq. 1 with the measured current).
#include <gtest/gtest.h>

#include <Eigen/Dense>
#include <cmath>
#include <limits>
#include <random>
#include <vector>

#include "predstop/identification.hpp"

namespace {

using predstop::DriveIdentifier;
using predstop::DriveIdentifierParams;
using predstop::DriveSample;
using predstop::RecursiveLeastSquares;
using predstop::RlsParams;
using predstop::Status;

struct Data {
  std::vector<Eigen::Vector3d> phi;
  std::vector<double> y;
};

Data make_data(int n, unsigned seed, double noise) {
  std::mt19937 rng(seed);
  std::normal_distribution<double> g(0.0, 1.0);
  const Eigen::Vector3d truth(1.5, -0.7, 0.25);
  Data d;
  for (int k = 0; k < n; ++k) {
    Eigen::Vector3d p(g(rng), g(rng), 1.0);
    d.phi.push_back(p);
    d.y.push_back(p.dot(truth) + noise * g(rng));
  }
  return d;
}

// min λⁿ (x − x₀)ᵀP₀⁻¹(x − x₀) + Σ λ^{n−k}(y_k − φ_kᵀx)²/σ²: the normal equations, solved at once.
Eigen::Vector3d batch_solution(const Data& d, const RlsParams<double, 3>& p) {
  const int n = static_cast<int>(d.y.size());
  const double s2 = p.noise_std * p.noise_std;
  Eigen::Matrix3d a = std::pow(p.forgetting, n) * p.prior_std.cwiseAbs2().cwiseInverse().asDiagonal().toDenseMatrix();
  Eigen::Vector3d b = a * p.prior;
  for (int k = 0; k < n; ++k) {
    const double w = std::pow(p.forgetting, n - 1 - k) / s2;
    a += w * d.phi[static_cast<std::size_t>(k)] * d.phi[static_cast<std::size_t>(k)].transpose();
    b += w * d.phi[static_cast<std::size_t>(k)] * d.y[static_cast<std::size_t>(k)];
  }
  return a.ldlt().solve(b);
}

RlsParams<double, 3> wide_params(double forgetting) {
  RlsParams<double, 3> p;
  p.prior = Eigen::Vector3d(0.2, 0.1, -0.3);
  p.prior_std = Eigen::Vector3d(3.0, 2.0, 1.0);
  p.forgetting = forgetting;
  p.noise_std = 0.1;
  p.max_covariance_trace = 1e9;
  return p;
}

TEST(Rls, MatchesBatchLeastSquaresWithoutForgetting) {
  const Data d = make_data(400, 1, 0.1);
  RecursiveLeastSquares<double, 3> rls;
  const auto p = wide_params(1.0);
  ASSERT_EQ(rls.configure(p), Status::Ok);
  for (std::size_t k = 0; k < d.y.size(); ++k) ASSERT_EQ(rls.update(d.phi[k], d.y[k]), Status::Ok);
  const Eigen::Vector3d batch = batch_solution(d, p);
  EXPECT_LT((rls.estimate() - batch).norm(), 1e-10);
  EXPECT_NEAR(rls.estimate()(0), 1.5, 0.02);
  EXPECT_EQ(rls.updates(), 400u);
}

TEST(Rls, MatchesExponentiallyWeightedBatchSolution) {
  for (double lambda : {0.99, 0.95}) {
    const Data d = make_data(300, 7, 0.05);
    RecursiveLeastSquares<double, 3> rls;
    const auto p = wide_params(lambda);
    ASSERT_EQ(rls.configure(p), Status::Ok);
    for (std::size_t k = 0; k < d.y.size(); ++k) rls.update(d.phi[k], d.y[k]);
    EXPECT_LT((rls.estimate() - batch_solution(d, p)).norm(), 1e-9) << "lambda " << lambda;
  }
}

TEST(Rls, CovarianceIsTheBatchInverseInformation) {
  const Data d = make_data(50, 3, 0.1);
  RecursiveLeastSquares<double, 3> rls;
  const auto p = wide_params(1.0);
  ASSERT_EQ(rls.configure(p), Status::Ok);
  Eigen::Matrix3d info = p.prior_std.cwiseAbs2().cwiseInverse().asDiagonal();
  for (std::size_t k = 0; k < d.y.size(); ++k) {
    rls.update(d.phi[k], d.y[k]);
    info += d.phi[k] * d.phi[k].transpose() / (p.noise_std * p.noise_std);
  }
  EXPECT_LT((rls.covariance() - info.inverse()).norm(), 1e-12);
  EXPECT_NEAR(rls.std_dev(0), std::sqrt(info.inverse()(0, 0)), 1e-12);
}

TEST(Rls, FloatBuildMatchesDoubleBatchSolution) {
  const Data d = make_data(400, 5, 0.1);
  RecursiveLeastSquares<float, 3> rls;
  RlsParams<float, 3> p;
  const auto pd = wide_params(0.995);
  p.prior = pd.prior.cast<float>();
  p.prior_std = pd.prior_std.cast<float>();
  p.forgetting = 0.995f;
  p.noise_std = 0.1f;
  p.max_covariance_trace = 1e9f;
  ASSERT_EQ(rls.configure(p), Status::Ok);
  for (std::size_t k = 0; k < d.y.size(); ++k)
    ASSERT_EQ(rls.update(d.phi[k].cast<float>(), static_cast<float>(d.y[k])), Status::Ok);
  const Eigen::Vector3d batch = batch_solution(d, pd);
  EXPECT_LT((rls.estimate().cast<double>() - batch).norm(), 1e-4);
}

TEST(Rls, NonFiniteSampleNeverChangesTheEstimate) {
  const Data d = make_data(100, 2, 0.1);
  RecursiveLeastSquares<double, 3> rls;
  ASSERT_EQ(rls.configure(wide_params(0.99)), Status::Ok);
  for (std::size_t k = 0; k < 50; ++k) rls.update(d.phi[k], d.y[k]);
  const Eigen::Vector3d x = rls.estimate();
  const Eigen::Matrix3d pm = rls.covariance();
  const double nan = std::numeric_limits<double>::quiet_NaN();
  const double inf = std::numeric_limits<double>::infinity();
  EXPECT_EQ(rls.update(Eigen::Vector3d(nan, 0, 1), 1.0), Status::NonFiniteSample);
  EXPECT_EQ(rls.update(Eigen::Vector3d(1, 0, 1), inf), Status::NonFiniteSample);
  EXPECT_EQ(rls.update(Eigen::Vector3d(1, 0, 1), 1.0, nan), Status::NonFiniteSample);
  EXPECT_EQ(rls.update(Eigen::Vector3d(1e300, 1e300, 1), 1e300), Status::NonFiniteSample);
  EXPECT_EQ(rls.estimate(), x);
  EXPECT_EQ(rls.covariance(), pm);
  EXPECT_EQ(rls.updates(), 50u);
}

TEST(Rls, OutlierGateRejectsSpikesAndKeepsTheEstimate) {
  auto p = wide_params(1.0);
  p.outlier_gate = 5.0;
  const Data d = make_data(300, 4, 0.1);
  RecursiveLeastSquares<double, 3> gated;
  ASSERT_EQ(gated.configure(p), Status::Ok);
  std::mt19937 rng(11);
  int rejected = 0;
  for (std::size_t k = 0; k < d.y.size(); ++k) {
    const bool spike = k > 50 && k % 17 == 0;  // isolated: the gate never reaches its limit
    const Status s = gated.update(d.phi[k], d.y[k] + (spike ? 25.0 : 0.0));
    if (spike) {
      EXPECT_EQ(s, Status::OutlierRejected) << k;
      ++rejected;
    }
  }
  EXPECT_GT(rejected, 10);
  EXPECT_NEAR(gated.estimate()(0), 1.5, 0.03);
  EXPECT_NEAR(gated.estimate()(1), -0.7, 0.03);
}

TEST(Rls, CovarianceStaysBoundedWithoutExcitation) {
  auto p = wide_params(0.9);
  p.max_covariance_trace = 20.0;
  RecursiveLeastSquares<double, 3> rls;
  ASSERT_EQ(rls.configure(p), Status::Ok);
  // Only the first parameter is excited: forgetting would wind up the other directions as 0.9⁻ᵏ.
  for (int k = 0; k < 5000; ++k) {
    ASSERT_EQ(rls.update(Eigen::Vector3d(1, 0, 0), 1.5), Status::Ok);
    ASSERT_LE(rls.covariance().trace(), 20.0 * (1 + 1e-12));
    ASSERT_TRUE(rls.covariance().allFinite());
  }
  EXPECT_NEAR(rls.estimate()(0), 1.5, 1e-6);
}

TEST(Rls, EstimateNeverLeavesThePlausibilityBand) {
  auto p = wide_params(0.99);
  p.lower = Eigen::Vector3d(-1, -1, -1);
  p.upper = Eigen::Vector3d(1, 1, 1);
  p.prior.setZero();
  RecursiveLeastSquares<double, 3> rls;
  ASSERT_EQ(rls.configure(p), Status::Ok);
  std::mt19937 rng(9);
  std::normal_distribution<double> g(0.0, 1.0);
  for (int k = 0; k < 2000; ++k) {
    const Eigen::Vector3d phi(g(rng), g(rng), 1.0);
    rls.update(phi, phi.dot(Eigen::Vector3d(50, -50, 3)) + 10 * g(rng));  // a plant far outside
    for (int i = 0; i < 3; ++i) {
      ASSERT_GE(rls.estimate()(i), -1.0);
      ASSERT_LE(rls.estimate()(i), 1.0);
    }
  }
  EXPECT_GT(rls.estimate()(0), 0.5);  // pulled towards the plant, held by the band
  EXPECT_LT(rls.estimate()(1), -0.5);
}

TEST(Rls, AnEstimateThatTouchesTheBandOnTheWayIsNotBiasedByIt) {
  // J and T of eq. 1 from a ramp (α = 25 rad/s², its noise 2 rad/s²) then a cruise: during the
  // ramp only 25·J + T is known and Ĵ runs to the band's lower edge; at the end the batch
  // solution (J 6.3e-4, inside the band) is what counts. Had the recursion's own state been
  // projected onto the band, it would end at 8.8e-4.
  RlsParams<double, 2> p;
  p.prior << 5e-4, 2e-3;
  p.prior_std << 2.5e-4, 5e-3;
  p.lower << 2.5e-4, -0.01;
  p.upper << 1e-3, 0.02;
  p.noise_std = 1e-3;
  p.max_covariance_trace = 1.0;
  RecursiveLeastSquares<double, 2> rls;
  ASSERT_EQ(rls.configure(p), Status::Ok);
  Eigen::Matrix2d a = p.prior_std.cwiseAbs2().cwiseInverse().asDiagonal();
  Eigen::Vector2d b = a * p.prior;
  std::mt19937 rng(1);
  std::normal_distribution<double> g(0.0, 1.0);
  bool touched = false;
  for (int k = 0; k < 200; ++k) {
    const double alpha = k < 100 ? 25.0 : 0.0;
    const Eigen::Vector2d phi(alpha + 2.0 * g(rng), 1.0);
    const double y = 6.5e-4 * alpha + 3e-3;
    ASSERT_EQ(rls.update(phi, y), Status::Ok);
    a += phi * phi.transpose() / 1e-6;
    b += phi * y / 1e-6;
    touched = touched || rls.estimate()(0) == p.lower(0);
  }
  EXPECT_TRUE(touched);
  const Eigen::Vector2d batch = a.ldlt().solve(b);
  ASSERT_GT(batch(0), p.lower(0));
  EXPECT_NEAR(rls.estimate()(0), batch(0), 1e-6 * batch(0));
  EXPECT_NEAR(rls.estimate()(1), batch(1), 1e-6 * std::abs(batch(1)));
}

TEST(Rls, FreezeAndResetAndValidation) {
  RecursiveLeastSquares<double, 3> rls;
  EXPECT_EQ(rls.update(Eigen::Vector3d(1, 0, 0), 1.0), Status::NotConfigured);
  auto p = wide_params(1.0);
  ASSERT_EQ(rls.configure(p), Status::Ok);
  rls.set_frozen(true);
  EXPECT_EQ(rls.update(Eigen::Vector3d(1, 0, 0), 10.0), Status::Ok);
  EXPECT_EQ(rls.estimate(), p.prior);
  rls.set_frozen(false);
  rls.update(Eigen::Vector3d(1, 0, 0), 10.0);
  EXPECT_NE(rls.estimate(), p.prior);
  rls.reset();
  EXPECT_EQ(rls.estimate(), p.prior);
  auto bad = p;
  bad.forgetting = 0.0;
  EXPECT_EQ(rls.configure(bad), Status::InvalidForgetting);
  bad = p;
  bad.forgetting = 1.01;
  EXPECT_EQ(rls.configure(bad), Status::InvalidForgetting);
  bad = p;
  bad.prior_std(1) = -1;
  EXPECT_EQ(rls.configure(bad), Status::InvalidCovarianceBound);
  bad = p;
  bad.max_covariance_trace = 1.0;  // below the prior's own trace
  EXPECT_EQ(rls.configure(bad), Status::InvalidCovarianceBound);
  bad = p;
  bad.lower(0) = 5.0;  // prior outside the band
  EXPECT_EQ(rls.configure(bad), Status::InvalidPlausibilityBand);
  bad = p;
  bad.noise_std = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(rls.configure(bad), Status::InvalidMeasurementNoise);
  bad = p;
  bad.max_consecutive_outliers = 0;
  EXPECT_EQ(rls.configure(bad), Status::InvalidMaxConsecutiveOutliers);
  EXPECT_STREQ(predstop::status_field(Status::InvalidMaxConsecutiveOutliers),
               "max_consecutive_outliers");
  bad = p;
  bad.outlier_gate = -1.0;
  EXPECT_EQ(rls.configure(bad), Status::InvalidOutlierGate);
  EXPECT_STREQ(predstop::status_field(Status::InvalidForgetting), "forgetting");
}

// A synthetic move: start ramp at α = 25 rad/s² for 0.1 s, then cruise at 2.5 rad/s; the drive's
// current follows eq. 1, the observer's α̂ is α through a first-order filter tf (as in observer.hpp)
// and the identifier filters K_t·i the same way.
template <class Scalar>
struct SyntheticMove {
  double inertia = 6.5e-4;   // kg·m² (model believes 5e-4)
  double resisting = 3.0e-3; // N·m
  double kt = 0.02;          // N·m/A
  double tf = 0.02;          // s
  double ts = 1e-3;          // s
  double current_noise = 0.005;  // A
  double spike_probability = 0.0;
  double fault_probability = 0.0;

  DriveIdentifierParams<Scalar> params() const {
    DriveIdentifierParams<Scalar> p;
    p.torque_constant = Scalar(kt);
    p.current_filter_time = Scalar(tf);
    p.sample_period = Scalar(ts);
    p.current_noise_std = Scalar(current_noise);
    return p;
  }

  // Runs n samples; returns the number of updates that changed nothing because of a fault.
  int run(DriveIdentifier<Scalar>& id, int n, unsigned seed) const {
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    std::uniform_real_distribution<double> u(0.0, 1.0);
    double alpha_hat = 0.0, w = 0.0, theta = 0.0;
    int faults = 0;
    for (int k = 0; k < n; ++k) {
      const double t = k * ts;
      const double alpha = t < 0.1 ? 25.0 : 0.0;
      alpha_hat = (tf * alpha_hat + ts * alpha) / (tf + ts);
      w += alpha * ts;
      theta += w * ts;
      double i = (inertia * alpha + resisting) / kt + current_noise * g(rng);
      if (u(rng) < spike_probability) i += 3.0;  // a current-sense spike
      DriveSample<Scalar> s;
      s.estimate = predstop::Estimate<Scalar>{Scalar(t), Scalar(theta), Scalar(w), Scalar(alpha_hat)};
      s.current = Scalar(i);
      if (u(rng) < fault_probability) {
        s.flags = 1;
        s.current = Scalar(1e3);  // garbage that must never reach the estimate
        const auto before = id.estimator().estimate();
        EXPECT_EQ(id.update(s), Status::Fault);
        EXPECT_EQ(id.estimator().estimate(), before);
        ++faults;
        continue;
      }
      id.update(s);
    }
    return faults;
  }
};

template <class Scalar>
void recovers_inertia_and_resisting_torque() {
  SyntheticMove<Scalar> move;
  DriveIdentifier<Scalar> id;
  ASSERT_EQ(id.configure(move.params()), Status::Ok);
  move.run(id, 400, 1);
  EXPECT_NEAR(double(id.inertia()), move.inertia, 0.03 * move.inertia);
  EXPECT_NEAR(double(id.resisting_torque()), move.resisting, 0.03 * move.resisting);
  EXPECT_GT(double(id.inertia_std()), 0.0);
  EXPECT_LT(double(id.inertia_std()), 0.05 * move.inertia);
  EXPECT_LT(double(id.resisting_torque_std()), 0.05 * move.resisting);
}

TEST(DriveIdentifier, RecoversInertiaAndResistingTorqueDouble) {
  recovers_inertia_and_resisting_torque<double>();
}
TEST(DriveIdentifier, RecoversInertiaAndResistingTorqueFloat) {
  recovers_inertia_and_resisting_torque<float>();
}

TEST(DriveIdentifier, ACallerFilteredSignRegressorKeepsEquationOneExact) {
  // The caller passes K_t·i, α and sgn ω through one filter of its own (a low-pass here; the
  // engine uses a tracking observer) and hands over the filtered sign: the regression is exact,
  // also while the filtered sign rises after the start, where sgn ω̂ itself would be 1 at once.
  const double kt = 0.02, j = 6.5e-4, resisting = 2e-3, ts = 1e-3, tf = 0.08;
  DriveIdentifierParams<double> p;
  p.torque_constant = kt;
  p.current_filter_time = 0.0;
  p.sample_period = ts;
  p.current_noise_std = 1e-4;
  p.min_speed = 0.0;
  DriveIdentifier<double> with_sign, without;
  ASSERT_EQ(with_sign.configure(p), Status::Ok);
  ASSERT_EQ(without.configure(p), Status::Ok);
  double fa = 0.0, ft = 0.0, fs = 0.0, w = 0.0;
  for (int k = 0; k < 300; ++k) {
    const double t = k * ts;
    const double alpha = t < 0.15 ? 25.0 : 0.0;
    w += alpha * ts;
    const auto lpf = [&](double& y, double x) { y = (tf * y + ts * x) / (tf + ts); };
    lpf(fa, alpha);
    lpf(ft, j * alpha + resisting);
    lpf(fs, 1.0);
    DriveSample<double> s;
    s.estimate = predstop::Estimate<double>{t, 0.0, w + 1e-3, fa};
    s.current = ft / kt;
    without.update(s);
    s.sign_regressor = fs;
    with_sign.update(s);
  }
  EXPECT_NEAR(with_sign.inertia(), j, 1e-3 * j);
  EXPECT_NEAR(with_sign.resisting_torque(), resisting, 1e-3 * resisting);
  EXPECT_GT(std::abs(without.inertia() - j), 0.05 * j);  // sgn ω̂ unfiltered: biased
}

TEST(DriveIdentifier, SpikesAndFaultsNeverPushItOff) {
  SyntheticMove<double> move;
  move.spike_probability = 0.02;
  move.fault_probability = 0.05;
  DriveIdentifier<double> id;
  auto p = move.params();
  p.current_spike_gate = 1.5;  // A: above the 0.96 A step at the start, below the 3 A spikes
  ASSERT_EQ(id.configure(p), Status::Ok);
  const int faults = move.run(id, 400, 3);
  EXPECT_GT(faults, 5);
  EXPECT_NEAR(id.inertia(), move.inertia, 0.05 * move.inertia);
  EXPECT_NEAR(id.resisting_torque(), move.resisting, 0.05 * move.resisting);
}

TEST(DriveIdentifier, HeavyNoiseStaysInsideTheBand) {
  SyntheticMove<float> move;
  move.current_noise = 2.0;  // 40 × the cruise current
  DriveIdentifier<float> id;
  auto p = move.params();
  p.current_noise_std = 0.01f;  // and the identifier is told the wrong noise
  p.outlier_gate = 0;
  ASSERT_EQ(id.configure(p), Status::Ok);
  for (unsigned seed = 1; seed < 6; ++seed) {
    move.run(id, 400, seed);
    EXPECT_GE(id.inertia(), p.inertia_min);
    EXPECT_LE(id.inertia(), p.inertia_max);
    EXPECT_GE(id.resisting_torque(), p.resisting_min);
    EXPECT_LE(id.resisting_torque(), p.resisting_max);
    EXPECT_TRUE(std::isfinite(id.inertia_std()));
  }
}

TEST(DriveIdentifier, NonFiniteSamplesAndRestChangeNothing) {
  DriveIdentifier<double> id;
  ASSERT_EQ(id.configure(DriveIdentifierParams<double>{}), Status::Ok);
  const double j0 = id.inertia(), r0 = id.resisting_torque();
  DriveSample<double> s;
  s.estimate = predstop::Estimate<double>{0.0, 0.0, 2.0, std::numeric_limits<double>::quiet_NaN()};
  s.current = 0.5;
  EXPECT_EQ(id.update(s), Status::NonFiniteSample);
  s.estimate.acceleration = 10.0;
  s.estimate.speed = 0.0;  // at rest: stiction, not eq. 1
  EXPECT_EQ(id.update(s), Status::Ok);
  EXPECT_EQ(id.inertia(), j0);
  EXPECT_EQ(id.resisting_torque(), r0);
  EXPECT_EQ(id.estimator().updates(), 0u);
}

TEST(DriveIdentifier, AppliesToThePredictiveStopModel) {
  SyntheticMove<double> move;
  move.resisting = 4.0e-3;
  DriveIdentifier<double> id;
  ASSERT_EQ(id.configure(move.params()), Status::Ok);
  move.run(id, 400, 5);
  predstop::PredictiveStopParams<double> model;
  model.coulomb_torque = 2e-3;
  model.viscous_coefficient = 1e-5;
  const auto adapted = id.apply(model, 1.0);
  EXPECT_EQ(adapted.inertia, id.inertia());
  EXPECT_NEAR(adapted.coulomb_torque + adapted.load_torque + 1e-5 * id.last_speed(),
              id.resisting_torque(), 1e-12);
  EXPECT_EQ(predstop::validate(adapted), Status::Ok);
  const auto reverse = id.apply(model, -1.0);
  EXPECT_EQ(reverse.load_torque, -adapted.load_torque);
}

TEST(DriveIdentifier, OnTheDriveItWasCommissionedForTheModelKeepsThePriors) {
  // J and T_resist equal the priors: the identified change stays within the estimate's σ and
  // the model keeps the priors exactly (carried_estimate, kIdentificationGate); J +30 % stands
  // out and is carried whole.
  SyntheticMove<double> same;
  same.inertia = 5e-4;
  same.resisting = 2e-3;
  DriveIdentifier<double> id;
  ASSERT_EQ(id.configure(same.params()), Status::Ok);
  same.run(id, 400, 7);
  EXPECT_NE(id.inertia(), 5e-4);
  EXPECT_EQ(id.carried_estimate()(0), 5e-4);
  EXPECT_EQ(id.carried_estimate()(1), 2e-3);
  predstop::PredictiveStopParams<double> model;
  model.coulomb_torque = 2e-3;
  model.viscous_coefficient = 0.0;
  EXPECT_EQ(id.apply(model, 1.0).inertia, 5e-4);
  EXPECT_EQ(id.apply(model, 1.0).load_torque, 0.0);
  SyntheticMove<double> heavier;  // 6.5e-4 kg·m², 3e-3 N·m
  ASSERT_EQ(id.configure(heavier.params()), Status::Ok);
  heavier.run(id, 400, 7);
  EXPECT_EQ(id.carried_estimate(), id.estimator().estimate());
}

TEST(DriveIdentifier, NoisyAccelerationIsTheRegressorsOwnError) {
  // The same move, α̂ with white noise of 2 rad/s²: told only of the current's noise, its outlier
  // gate rejects the noisy samples in bursts and its σ claims far less than its error; told of
  // α̂'s noise too (J₀·σ_α on the torque), it weighs them as they are.
  SyntheticMove<double> move;
  double worst_blind = 0.0, worst_told = 0.0, worst_told_error = 0.0;
  for (unsigned seed = 1; seed <= 10; ++seed) {
    DriveIdentifier<double> blind, told;
    DriveIdentifierParams<double> p = move.params();
    p.current_filter_time = 0.0;  // α̂ below is α itself plus noise, not filtered
    ASSERT_EQ(blind.configure(p), Status::Ok);
    p.acceleration_noise_std = 2.0;
    ASSERT_EQ(told.configure(p), Status::Ok);
    std::mt19937 rng(seed);
    std::normal_distribution<double> g(0.0, 1.0);
    double w = 0.0;
    for (int k = 0; k < 200; ++k) {
      const double t = k * move.ts;
      const double alpha = t < 0.1 ? 25.0 : 0.0;
      w += alpha * move.ts;
      DriveSample<double> s;
      s.estimate = predstop::Estimate<double>{t, 0.0, w + 0.1, alpha + 2.0 * g(rng)};
      s.current = (move.inertia * alpha + move.resisting) / move.kt;
      s.sign_regressor = 1.0;
      blind.update(s);
      told.update(s);
    }
    worst_blind = std::max(worst_blind, std::abs(blind.inertia() - move.inertia) / blind.inertia_std());
    worst_told = std::max(worst_told, std::abs(told.inertia() - move.inertia) / told.inertia_std());
    worst_told_error = std::max(worst_told_error, std::abs(told.inertia() - move.inertia) / move.inertia);
  }
  EXPECT_GT(worst_blind, 20.0);  // its σ is no measure of its error (−8 % at σ 0.14 %)
  // Told: within 5 % (what is left is α̂'s noise attenuating the regression, −2…−4 %), and its σ
  // within a factor 6 of the error.
  EXPECT_LT(worst_told_error, 0.05);
  EXPECT_LT(worst_told, 6.0);
  DriveIdentifierParams<double> bad;
  bad.acceleration_noise_std = -1.0;
  DriveIdentifier<double> id;
  EXPECT_EQ(id.configure(bad), Status::InvalidMeasurementNoise);
}

TEST(DriveIdentifier, ValidationNamesTheField) {
  DriveIdentifier<double> id;
  DriveIdentifierParams<double> p;
  p.torque_constant = 0;
  EXPECT_EQ(id.configure(p), Status::InvalidTorqueConstant);
  p = {};
  p.inertia_min = 1e-3;
  p.inertia_max = 5e-4;
  EXPECT_EQ(id.configure(p), Status::InvalidPlausibilityBand);
  p = {};
  p.forgetting = 2;
  EXPECT_EQ(id.configure(p), Status::InvalidForgetting);
  // The two gates each by their own name (the spike gate was refused as the outlier gate, whose
  // message names max_consecutive_outliers, a setting the identifier does not have).
  p = {};
  p.outlier_gate = -1;
  EXPECT_EQ(id.configure(p), Status::InvalidOutlierGate);
  p = {};
  p.current_spike_gate = std::numeric_limits<double>::quiet_NaN();
  EXPECT_EQ(id.configure(p), Status::InvalidCurrentSpikeGate);
  EXPECT_STREQ(predstop::status_field(Status::InvalidCurrentSpikeGate), "current_spike_gate");
  DriveSample<double> s;
  s.estimate.speed = 1;
  EXPECT_EQ(id.update(s), Status::NotConfigured);
}

}  // namespace
