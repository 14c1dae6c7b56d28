#pragma once
//! \file calibration.hpp
//! Fit the magnet sensor model of magnet_decoder.hpp from a slow turn (configure time, not hot
//! path): a Heydemann ellipse fit (conic least squares of the (bx, by) samples → offsets,
//! gain ratio, non-orthogonality), then a Fourier fit (k ≤ 8) of the remaining angle error,
//! either against a reference angle or, without one, against the time-linear angle
//! θ_ref = θ0 + ω·t of a near-constant-speed turn. Streams over the samples with fixed-size
//! normal equations in double precision: no allocation, no exception; errors are a Status.

#include <Eigen/Cholesky>
#include <Eigen/Core>
#include <cmath>
#include <cstddef>

#include "predstop/detail/angle.hpp"
#include "predstop/detail/harmonics.hpp"
#include "predstop/magnet_decoder.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! The samples of a slow calibration turn; every array has `count` entries.
template <class Scalar>
struct CalibrationSamples {
  const Scalar* bx{nullptr};     //!< x field channel
  const Scalar* by{nullptr};     //!< y field channel (leads bx by about +90°)
  const Scalar* angle{nullptr};  //!< reference shaft angle [rad], or nullptr: time-linear fit
  //! Sample instants [s] for the time-linear fit, or nullptr: uniform (sample index).
  const Scalar* time{nullptr};
  std::size_t count{0};
};

//! A fitted calibration with the residual angle error over the fitting samples.
template <class Scalar>
struct CalibrationFit {
  MagnetCalibration<Scalar> calibration{};
  Status status{Status::Ok};
  Scalar residual_rms{0};   //!< rms of the corrected angle minus the reference [rad]
  Scalar residual_peak{0};  //!< max |corrected angle − reference| [rad] (includes noise)
};

namespace detail {

//! Normal equations of a P-parameter linear least-squares problem, accumulated row by row.
template <int P>
struct NormalEquations {
  Eigen::Matrix<double, P, P> gram = Eigen::Matrix<double, P, P>::Zero();
  Eigen::Matrix<double, P, 1> rhs = Eigen::Matrix<double, P, 1>::Zero();

  void add(const Eigen::Matrix<double, P, 1>& row, double target) noexcept {
    gram.template selfadjointView<Eigen::Lower>().rankUpdate(row);
    rhs += target * row;
  }

  //! Solve with Jacobi scaling; false when the problem is (numerically) rank deficient.
  bool solve(Eigen::Matrix<double, P, 1>& solution) const noexcept {
    const Eigen::Matrix<double, P, P> full = gram.template selfadjointView<Eigen::Lower>();
    const Eigen::Matrix<double, P, 1> diagonal = full.diagonal();
    if (!(diagonal.minCoeff() > 0.0)) return false;
    const Eigen::Matrix<double, P, 1> scale = diagonal.cwiseSqrt().cwiseInverse();
    const Eigen::Matrix<double, P, P> scaled = scale.asDiagonal() * full * scale.asDiagonal();
    const Eigen::LDLT<Eigen::Matrix<double, P, P>> ldlt(scaled);
    if (ldlt.info() != Eigen::Success) return false;
    // Pivoted LDLᵀ of the unit-diagonal matrix: a tiny pivot means a (near) rank deficiency.
    const Eigen::Matrix<double, P, 1> pivots = ldlt.vectorD();
    if (!(pivots.minCoeff() > 1e-12 * pivots.maxCoeff())) return false;
    solution = scale.cwiseProduct(ldlt.solve(scale.cwiseProduct(rhs)));
    return solution.allFinite();
  }
};

template <class Scalar>
inline bool all_finite(const Scalar* v, std::size_t n) noexcept {
  for (std::size_t i = 0; i < n; ++i)
    if (!is_finite(v[i])) return false;
  return true;
}

//! The calibration's ellipse part in double precision (the fit works in double for any Scalar).
template <class Scalar>
inline MagnetCalibration<double> to_double(const MagnetCalibration<Scalar>& c) noexcept {
  MagnetCalibration<double> d;
  d.offset_x = double(c.offset_x);
  d.offset_y = double(c.offset_y);
  d.amplitude = double(c.amplitude);
  d.gain_ratio = double(c.gain_ratio);
  d.phase = double(c.phase);
  d.angle_offset = double(c.angle_offset);
  for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
    d.harmonic_cos[k] = double(c.harmonic_cos[k]);
    d.harmonic_sin[k] = double(c.harmonic_sin[k]);
  }
  return d;
}

template <class Scalar>
inline MagnetCalibration<Scalar> from_double(const MagnetCalibration<double>& d) noexcept {
  MagnetCalibration<Scalar> c;
  c.offset_x = static_cast<Scalar>(d.offset_x);
  c.offset_y = static_cast<Scalar>(d.offset_y);
  c.amplitude = static_cast<Scalar>(d.amplitude);
  c.gain_ratio = static_cast<Scalar>(d.gain_ratio);
  c.phase = static_cast<Scalar>(d.phase);
  c.angle_offset = static_cast<Scalar>(d.angle_offset);
  for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
    c.harmonic_cos[k] = static_cast<Scalar>(d.harmonic_cos[k]);
    c.harmonic_sin[k] = static_cast<Scalar>(d.harmonic_sin[k]);
  }
  return c;
}

//! Electrical angle θ_e of one sample after the ellipse correction, with its unit vector.
struct ElectricalAngle {
  double angle{0};
  double c{1};
  double s{0};
};

inline ElectricalAngle electrical_angle(const EllipseCorrection<double>& e, double bx,
                                        double by) noexcept {
  double x;
  double y;
  e.apply(bx, by, x, y);
  const double m = std::sqrt(x * x + y * y);
  if (!(m > 0.0)) return {};
  return {std::atan2(y, x), x / m, y / m};
}

//! Sample-to-sample unwrapping of a wrapped angle sequence.
struct Unwrapper {
  double previous{0};
  double offset{0};
  bool started{false};

  double operator()(double wrapped) noexcept {
    if (started) {
      const double d = wrapped - previous;
      if (d > pi<double>()) offset -= two_pi<double>();
      else if (d < -pi<double>()) offset += two_pi<double>();
    }
    started = true;
    previous = wrapped;
    return wrapped + offset;
  }
};

constexpr int kHarmonicTerms = 2 * static_cast<int>(kMaxHarmonic);

//! Row of harmonic regressors cos kθ_e, sin kθ_e (k = 1..8) after `lead` leading entries.
template <int P>
inline void put_harmonics(const ElectricalAngle& a, int lead,
                          Eigen::Matrix<double, P, 1>& row) noexcept {
  const auto b = harmonic_basis<double, kMaxHarmonic>(a.c, a.s);
  for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
    row(lead + 2 * static_cast<int>(k)) = b.cos_k[k];
    row(lead + 2 * static_cast<int>(k) + 1) = b.sin_k[k];
  }
}

template <int P>
inline void take_harmonics(const Eigen::Matrix<double, P, 1>& p, int lead,
                           MagnetCalibration<double>& cal) noexcept {
  for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
    cal.harmonic_cos[k] = p(lead + 2 * static_cast<int>(k));
    cal.harmonic_sin[k] = p(lead + 2 * static_cast<int>(k) + 1);
  }
}

}  // namespace detail

//! Heydemann ellipse fit: the conic a·x² + b·xy + c·y² + d·x + e·y = 1 through the centred,
//! scaled samples gives offsets (the centre), gain_ratio = √(a/c), sin(phase) = −b/(2√(ac)) and
//! the amplitude. Keeps the harmonic table and angle offset of `initial`.
template <class Scalar>
CalibrationFit<Scalar> fit_ellipse(const Scalar* bx, const Scalar* by, std::size_t count,
                                   const MagnetCalibration<Scalar>& initial = {}) noexcept {
  CalibrationFit<Scalar> out;
  out.calibration = initial;
  if (bx == nullptr || by == nullptr || count < 5) {
    out.status = Status::TooFewSamples;
    return out;
  }
  if (!detail::all_finite(bx, count) || !detail::all_finite(by, count)) {
    out.status = Status::NonFiniteSample;
    return out;
  }
  const double n = double(count);
  double mx = 0.0;
  double my = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    mx += double(bx[i]);
    my += double(by[i]);
  }
  mx /= n;
  my /= n;
  double spread = 0.0;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = double(bx[i]) - mx;
    const double y = double(by[i]) - my;
    spread += x * x + y * y;
  }
  const double scale = std::sqrt(spread / n);
  if (!(scale > 0.0)) {
    out.status = Status::DegenerateEllipse;
    return out;
  }
  detail::NormalEquations<5> ne;
  for (std::size_t i = 0; i < count; ++i) {
    const double x = (double(bx[i]) - mx) / scale;
    const double y = (double(by[i]) - my) / scale;
    ne.add((Eigen::Matrix<double, 5, 1>() << x * x, x * y, y * y, x, y).finished(), 1.0);
  }
  Eigen::Matrix<double, 5, 1> p;
  if (!ne.solve(p)) {
    out.status = Status::DegenerateEllipse;
    return out;
  }
  double a = p(0), b = p(1), c = p(2);
  const double d = p(3), e = p(4);
  const double det = 4.0 * a * c - b * b;  // > 0: an ellipse
  if (!(det > 0.0)) {
    out.status = Status::DegenerateEllipse;
    return out;
  }
  const double x0 = (b * e - 2.0 * c * d) / det;  // centre: ∇(conic) = 0
  const double y0 = (b * d - 2.0 * a * e) / det;
  double g = 1.0 - 0.5 * (d * x0 + e * y0);  // a·u² + b·uv + c·v² = g about the centre
  if (a < 0.0) {
    a = -a;
    b = -b;
    c = -c;
    g = -g;
  }
  if (!(g > 0.0)) {
    out.status = Status::DegenerateEllipse;
    return out;
  }
  // u = A·cos θ, v = rA·sin(θ + φ)  ⇔  u²/A² − 2uv·sin φ/(rA²) + v²/(rA)² = cos²φ.
  const double sin_phase = -b / (2.0 * std::sqrt(a * c));
  const double cos2_phase = 1.0 - sin_phase * sin_phase;
  MagnetCalibration<double> cal = detail::to_double(initial);
  cal.offset_x = mx + scale * x0;
  cal.offset_y = my + scale * y0;
  cal.gain_ratio = std::sqrt(a / c);
  cal.phase = std::asin(sin_phase);
  cal.amplitude = scale * std::sqrt(g / (a * cos2_phase));
  out.calibration = detail::from_double<Scalar>(cal);
  out.status = validate(out.calibration);
  return out;
}

//! Fourier fit (k ≤ 8) of the angle error left after the ellipse part of `ellipse`:
//! error(θ_e) = θ_e − θ_ref = angle_offset + Σ a_k cos kθ_e + b_k sin kθ_e, with θ_ref the
//! reference angle, or θ0 + ω·t fitted jointly (then angle_offset = 0: the zero is arbitrary).
template <class Scalar>
CalibrationFit<Scalar> fit_harmonics(const CalibrationSamples<Scalar>& samples,
                                     const MagnetCalibration<Scalar>& ellipse) noexcept {
  using detail::kHarmonicTerms;
  CalibrationFit<Scalar> out;
  out.calibration = ellipse;
  const std::size_t n = samples.count;
  const bool with_reference = samples.angle != nullptr;
  const std::size_t unknowns = std::size_t(kHarmonicTerms) + (with_reference ? 1u : 2u);
  if (samples.bx == nullptr || samples.by == nullptr || n < unknowns) {
    out.status = Status::TooFewSamples;
    return out;
  }
  if (!detail::all_finite(samples.bx, n) || !detail::all_finite(samples.by, n) ||
      (with_reference && !detail::all_finite(samples.angle, n)) ||
      (samples.time != nullptr && !detail::all_finite(samples.time, n))) {
    out.status = Status::NonFiniteSample;
    return out;
  }
  out.status = validate(ellipse);
  if (out.status != Status::Ok) return out;

  MagnetCalibration<double> cal = detail::to_double(ellipse);
  const auto correction = detail::EllipseCorrection<double>::from(cal);
  const auto theta = [&](std::size_t i) {
    return detail::electrical_angle(correction, double(samples.bx[i]), double(samples.by[i]));
  };
  const auto time_of = [&](std::size_t i) {
    return samples.time != nullptr ? double(samples.time[i]) : double(i);
  };

  // Coverage: the samples must sweep at least one full turn. n evenly spread samples of one turn
  // span (n − 1) steps: the turn must close within 1.5. Judged on the reference angles where they
  // are given (exact). Without them the electrical angle's span carries the sensor's noise at
  // both ends, of the order of that half step (0.25° at 720 samples, 0.09° at 2000), and a perfect
  // magnet's turn failed 1 fit in 1000 at 720 samples and 1 in 10 at 2000: there the span may
  // fall short by 5·√2 σ̂ of the noise (σ̂² = mean (Δ²θ)²/6, white noise), and the fitted line's
  // advance, which the noise hardly moves, must close the turn (below).
  detail::Unwrapper unwrap;
  double lo = 0.0;
  double hi = 0.0;
  double mean_sin = 0.0;  // circular mean of θ_e − θ_ref (reference mode)
  double mean_cos = 0.0;
  double u1 = 0.0, u2 = 0.0;   // the two unwrapped angles before (time-linear mode)
  double second_diff2 = 0.0;   // Σ (Δ²θ)²
  for (std::size_t i = 0; i < n; ++i) {
    const detail::ElectricalAngle a = theta(i);
    const double u = unwrap(with_reference ? double(samples.angle[i]) : a.angle);
    lo = i == 0 ? u : std::fmin(lo, u);
    hi = i == 0 ? u : std::fmax(hi, u);
    if (with_reference) {
      mean_sin += std::sin(a.angle - double(samples.angle[i]));
      mean_cos += std::cos(a.angle - double(samples.angle[i]));
    } else if (i >= 2) {
      const double d2 = u - 2.0 * u1 + u2;
      second_diff2 += d2 * d2;
    }
    u2 = u1;
    u1 = u;
  }
  const double closes = (double(n) + 0.5) / double(n - 1);  // span × this >= 2π
  const double noise_margin =
      with_reference || n < 3 ? 0.0 : 5.0 * std::sqrt(2.0 * second_diff2 / (6.0 * double(n - 2)));
  if (!((hi - lo + noise_margin) * closes >= detail::two_pi<double>())) {
    out.status = Status::IncompleteTurn;
    return out;
  }

  double line0 = 0.0;  // time-linear mode: θ0 and ω·T of θ_ref = θ0 + ω·t, t → (t − t0)/T
  double line1 = 0.0;
  const double t0 = time_of(0);
  const double span = time_of(n - 1) - t0;
  const auto tau = [&](std::size_t i) { return (time_of(i) - t0) / span; };
  const double circular_mean = std::atan2(mean_sin, mean_cos);
  const auto reference_error = [&](const detail::ElectricalAngle& a, std::size_t i) {
    return detail::wrap_angle(a.angle - double(samples.angle[i]) - circular_mean) +
           circular_mean;
  };

  if (with_reference) {
    constexpr int P = kHarmonicTerms + 1;
    detail::NormalEquations<P> ne;
    Eigen::Matrix<double, P, 1> row;
    for (std::size_t i = 0; i < n; ++i) {
      const detail::ElectricalAngle a = theta(i);
      row(0) = 1.0;
      detail::put_harmonics<P>(a, 1, row);
      ne.add(row, reference_error(a, i));
    }
    Eigen::Matrix<double, P, 1> p;
    if (!ne.solve(p)) {
      out.status = Status::IncompleteTurn;
      return out;
    }
    cal.angle_offset = p(0);
    detail::take_harmonics<P>(p, 1, cal);
  } else {
    if (!(span > 0.0)) {
      out.status = Status::IncompleteTurn;
      return out;
    }
    constexpr int P = kHarmonicTerms + 2;
    detail::NormalEquations<P> ne;
    Eigen::Matrix<double, P, 1> row;
    detail::Unwrapper target;
    const double start = theta(0).angle;
    for (std::size_t i = 0; i < n; ++i) {
      const detail::ElectricalAngle a = theta(i);
      row(0) = 1.0;
      row(1) = tau(i);
      detail::put_harmonics<P>(a, 2, row);
      ne.add(row, target(a.angle) - start);
    }
    Eigen::Matrix<double, P, 1> p;
    if (!ne.solve(p)) {
      out.status = Status::IncompleteTurn;
      return out;
    }
    line0 = start + p(0);
    line1 = p(1);
    if (!(std::abs(line1) * closes >= detail::two_pi<double>())) {  // the fitted advance
      out.status = Status::IncompleteTurn;
      return out;
    }
    cal.angle_offset = 0.0;
    detail::take_harmonics<P>(p, 2, cal);
  }

  // Residual of the corrected angle against the reference over the fitting samples. Σ r² is
  // kept relative to the peak so far: reference angles of 1e183 rad (finite) overflowed it.
  double sum2 = 0.0;  // Σ (r/peak)²
  double peak = 0.0;
  detail::Unwrapper corrected;
  for (std::size_t i = 0; i < n; ++i) {
    const detail::ElectricalAngle a = theta(i);
    const double err = detail::harmonic_error(cal, a.c, a.s);
    const double r = std::abs(with_reference ? reference_error(a, i) - err
                                             : corrected(a.angle) - err - (line0 + line1 * tau(i)));
    if (!(r <= peak)) {  // (a NaN too, so that it still shows in the rms)
      sum2 = sum2 * (peak / r) * (peak / r) + 1.0;
      peak = r;
    } else if (r > 0.0) {
      sum2 += (r / peak) * (r / peak);
    }
  }
  out.calibration = detail::from_double<Scalar>(cal);
  out.residual_rms = static_cast<Scalar>(peak * std::sqrt(sum2 / double(n)));
  out.residual_peak = static_cast<Scalar>(peak);
  out.status = validate(out.calibration);
  return out;
}

//! Full calibration from one slow turn: fit_ellipse, then fit_harmonics on the same samples.
template <class Scalar>
CalibrationFit<Scalar> calibrate(const CalibrationSamples<Scalar>& samples) noexcept {
  const CalibrationFit<Scalar> ellipse = fit_ellipse(samples.bx, samples.by, samples.count);
  if (ellipse.status != Status::Ok) return ellipse;
  return fit_harmonics(samples, ellipse.calibration);
}

}  // namespace predstop
