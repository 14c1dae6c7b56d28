// Calibration (Heydemann ellipse + Fourier table) of synthetic distorted sensors: 1 % offsets,
// 2 % gain mismatch, 1° non-orthogonality, 1 % signal 3rd harmonic, 0.03 % noise.
#include <gtest/gtest.h>

#include <cmath>
#include <cstdio>
#include <limits>
#include <random>
#include <vector>

#include "predstop/calibration.hpp"

namespace {

using predstop::CalibrationFit;
using predstop::CalibrationSamples;
using predstop::MagnetDecoder;
using predstop::MagnetDecoderParams;
using predstop::Status;

constexpr double kPi = 3.141592653589793;
constexpr double kDeg = kPi / 180.0;

double wrap(double x) { return x - 2.0 * kPi * std::floor((x + kPi) / (2.0 * kPi)); }

//! A distorted two-channel sensor; every term is relative to the amplitude A.
struct Sensor {
  double amplitude = 0.045;  // [T]
  double offset_x = 0.01;
  double offset_y = -0.01;
  double gain_ratio = 1.02;
  double phase = 1.0 * kDeg;
  double third = 0.01;    // signal 3rd harmonic → 4th-harmonic angle error
  double noise = 3e-4;    // rms per channel

  template <class Scalar>
  void field(double theta, double nx, double ny, Scalar& bx, Scalar& by) const {
    const double a = amplitude;
    bx = Scalar(a * (offset_x + std::cos(theta) + third * std::cos(3.0 * theta) + nx));
    const double y = std::sin(theta + phase) - third * std::sin(3.0 * theta);
    by = Scalar(a * (offset_y + gain_ratio * y + ny));
  }
};

//! Samples of a constant-speed turn: θ = θ0 + ω·t, t = k·Ts.
template <class Scalar>
struct Turn {
  std::vector<Scalar> bx, by, angle, time;

  Turn(const Sensor& s, double turns, std::size_t n, double theta0, std::uint64_t seed) {
    std::mt19937_64 rng(seed);
    std::normal_distribution<double> noise(0.0, s.noise);
    const double ts = 1e-3;
    const double omega = 2.0 * kPi * turns / (double(n) * ts);
    for (std::size_t k = 0; k < n; ++k) {
      const double t = double(k) * ts;
      const double theta = theta0 + omega * t;
      Scalar x, y;
      s.field(theta, noise(rng), noise(rng), x, y);
      bx.push_back(x);
      by.push_back(y);
      angle.push_back(Scalar(theta));
      time.push_back(Scalar(t));
    }
  }

  CalibrationSamples<Scalar> samples(bool with_angle, bool with_time) const {
    return {bx.data(), by.data(), with_angle ? angle.data() : nullptr,
            with_time ? time.data() : nullptr, bx.size()};
  }
};

//! Peak error of raw atan2 and of the calibrated decoder over a dense noise-free turn; with
//! `free_zero` the constant part is removed (the time-linear fit has no absolute zero).
template <class Scalar>
void peak_errors(const Sensor& s, const CalibrationFit<Scalar>& fit, bool free_zero,
                 double& raw_peak, double& calibrated_peak) {
  MagnetDecoderParams<Scalar> p;
  p.calibration = fit.calibration;
  MagnetDecoder<Scalar> dec;
  ASSERT_EQ(dec.configure(p), Status::Ok);
  std::vector<double> err;
  raw_peak = 0.0;
  for (int i = 0; i < 7200; ++i) {
    const double theta = -kPi + 2.0 * kPi * i / 7200.0;
    Scalar bx, by;
    s.field(theta, 0.0, 0.0, bx, by);
    raw_peak = std::fmax(raw_peak, std::abs(wrap(std::atan2(double(by), double(bx)) - theta)));
    dec.reset();
    const auto r = dec.decode(bx, by);
    ASSERT_TRUE(r.ok());
    err.push_back(wrap(double(r.angle) - theta));
  }
  double mean = 0.0;
  for (double e : err) mean += e / double(err.size());
  calibrated_peak = 0.0;
  for (double e : err)
    calibrated_peak = std::fmax(calibrated_peak, std::abs(free_zero ? e - mean : e));
}

template <class Scalar>
class CalibrationTest : public ::testing::Test {};
using Scalars = ::testing::Types<float, double>;
TYPED_TEST_SUITE(CalibrationTest, Scalars);

TYPED_TEST(CalibrationTest, SyntheticDistortionsCalibrateBelow005Degrees) {
  using S = TypeParam;
  const Sensor sensor;
  const Turn<S> turn(sensor, 2.0, 8000, 0.4, 7);
  struct Case {
    const char* name;
    bool angle, time, free_zero;
  };
  for (const Case c : {Case{"reference angle", true, false, false},
                       Case{"time-linear", false, true, true},
                       Case{"time-linear, sample index", false, false, true}}) {
    const auto fit = predstop::calibrate(turn.samples(c.angle, c.time));
    ASSERT_EQ(fit.status, Status::Ok) << c.name;
    double raw = 0.0, calibrated = 0.0;
    peak_errors(sensor, fit, c.free_zero, raw, calibrated);
    std::printf("[%s, %s] raw atan2 peak error %.3f deg, calibrated %.4f deg, fit residual "
                "rms %.4f deg\n",
                sizeof(S) == 4 ? "float" : "double", c.name, raw / kDeg, calibrated / kDeg,
                double(fit.residual_rms) / kDeg);
    EXPECT_GT(raw, 1.0 * kDeg) << c.name;  // the distortions are far from negligible
    EXPECT_LE(calibrated, 0.05 * kDeg) << c.name;
    // The fit residual is the sensor noise (0.03 % of A ≈ 0.017° rms), nothing systematic.
    EXPECT_LT(double(fit.residual_rms), 0.025 * kDeg) << c.name;
    EXPECT_NEAR(double(fit.calibration.gain_ratio), sensor.gain_ratio, 2e-3) << c.name;
    EXPECT_NEAR(double(fit.calibration.phase), sensor.phase, 0.1 * kDeg) << c.name;
  }
}

TYPED_TEST(CalibrationTest, ReferenceZeroIsRecoveredAcrossTheWrap) {
  using S = TypeParam;
  const Sensor sensor;
  Turn<S> turn(sensor, 1.0, 6000, -1.0, 3);
  for (auto& a : turn.angle) a = S(double(a) + 3.0);  // reference zero 3 rad away from θ_e
  const auto fit = predstop::calibrate(turn.samples(true, false));
  ASSERT_EQ(fit.status, Status::Ok);
  EXPECT_NEAR(double(fit.calibration.angle_offset), -3.0, 0.05 * kDeg);
}

TYPED_TEST(CalibrationTest, EllipseFitRecoversTheModelExactly) {
  using S = TypeParam;
  Sensor sensor;
  sensor.third = 0.0;
  sensor.noise = 0.0;
  sensor.offset_x = 0.05;
  sensor.offset_y = -0.02;
  sensor.gain_ratio = 0.9;
  sensor.phase = -3.0 * kDeg;
  const Turn<S> turn(sensor, 0.8, 500, 0.0, 1);  // a partial turn is enough for the ellipse
  const auto fit = predstop::fit_ellipse(turn.bx.data(), turn.by.data(), turn.bx.size());
  ASSERT_EQ(fit.status, Status::Ok);
  const double tol = sizeof(S) == 4 ? 2e-5 : 1e-9;
  const double a = sensor.amplitude;
  EXPECT_NEAR(double(fit.calibration.offset_x), a * sensor.offset_x, tol * a);
  EXPECT_NEAR(double(fit.calibration.offset_y), a * sensor.offset_y, tol * a);
  EXPECT_NEAR(double(fit.calibration.amplitude), a, tol * a);
  EXPECT_NEAR(double(fit.calibration.gain_ratio), sensor.gain_ratio, tol);
  EXPECT_NEAR(double(fit.calibration.phase), sensor.phase, tol);
}

//! A sensor without offsets, gain mismatch, skew or harmonic, with `noise` rms per channel.
Sensor perfect_sensor(double noise) {
  Sensor s;
  s.offset_x = s.offset_y = s.phase = s.third = 0.0;
  s.gain_ratio = 1.0;
  s.noise = noise;
  return s;
}

TYPED_TEST(CalibrationTest, AFullTurnCountsByItsReferenceAnglesNotTheirNoise) {
  // A perfect magnet turned once in 720 even steps, whose first and last readings are 0.2° off
  // towards each other (the sensor's noise): the reference angles cover the turn, the electrical
  // angle falls 0.4° short of it, more than the half step the coverage allows.
  using S = TypeParam;
  const Sensor perfect = perfect_sensor(0.0);
  Turn<S> turn(perfect, 1.0, 720, 0.0, 5);
  const auto read = [&](std::size_t k, double theta) {
    perfect.field(theta, 0.0, 0.0, turn.bx[k], turn.by[k]);
  };
  read(0, double(turn.angle[0]) + 0.2 * kDeg);
  read(719, double(turn.angle[719]) - 0.2 * kDeg);
  const CalibrationFit<S> fit = predstop::calibrate(turn.samples(true, false));
  EXPECT_EQ(fit.status, Status::Ok);
}

TYPED_TEST(CalibrationTest, ATimeLinearTurnIsNotRefusedForItsEndsNoise) {
  // Without reference angles: a perfect magnet turned once in 2000 samples (a half step of
  // 0.09°) with 0.057° of angle noise. The span of the noisy angle falls short of the turn by more
  // than the half step in about 1 fit in 10; the fitted advance does not. 0.99 of a turn is still
  // refused, by either check.
  using S = TypeParam;
  const Sensor perfect = perfect_sensor(1e-3);
  int refused_full = 0, accepted_short = 0;
  for (std::uint64_t seed = 1; seed <= 60; ++seed) {
    const Turn<S> full(perfect, 1.0, 2000, 0.3, seed);
    refused_full += predstop::calibrate(full.samples(false, true)).status != Status::Ok;
    const Turn<S> short_turn(perfect, 0.99, 2000, 0.3, seed);
    accepted_short += predstop::calibrate(short_turn.samples(false, true)).status == Status::Ok;
  }
  EXPECT_EQ(refused_full, 0);
  EXPECT_EQ(accepted_short, 0);
}

TYPED_TEST(CalibrationTest, BadSamplesReturnAStatus) {
  using S = TypeParam;
  const Sensor sensor;
  Turn<S> turn(sensor, 2.0, 400, 0.0, 2);
  auto samples = turn.samples(false, true);

  samples.count = 4;
  EXPECT_EQ(predstop::calibrate(samples).status, Status::TooFewSamples);
  samples = turn.samples(false, true);
  samples.bx = nullptr;
  EXPECT_EQ(predstop::calibrate(samples).status, Status::TooFewSamples);

  turn.by[17] = std::numeric_limits<S>::quiet_NaN();
  EXPECT_EQ(predstop::calibrate(turn.samples(false, true)).status, Status::NonFiniteSample);
  turn.by[17] = S(0);
  turn.time[3] = std::numeric_limits<S>::infinity();
  EXPECT_EQ(predstop::calibrate(turn.samples(false, true)).status, Status::NonFiniteSample);

  // Collinear points (one channel dead) do not determine an ellipse.
  std::vector<S> line_x, line_y;
  for (int i = 0; i < 100; ++i) {
    line_x.push_back(S(0.01 * std::cos(0.1 * i)));
    line_y.push_back(S(0));
  }
  EXPECT_EQ(predstop::fit_ellipse(line_x.data(), line_y.data(), line_x.size()).status,
            Status::DegenerateEllipse);

  // Half a turn: the ellipse is fine, the harmonic table is not determined.
  const Turn<S> half(sensor, 0.5, 400, 0.0, 4);
  EXPECT_EQ(predstop::calibrate(half.samples(true, false)).status, Status::IncompleteTurn);
  EXPECT_EQ(predstop::calibrate(half.samples(false, true)).status, Status::IncompleteTurn);
  EXPECT_STREQ(predstop::status_field(Status::IncompleteTurn), "samples");
}

}  // namespace
