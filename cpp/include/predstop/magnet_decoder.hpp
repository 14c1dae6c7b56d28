#pragma once
//! \file magnet_decoder.hpp
//! Angle of a diametrically polarized magnet from its field (eq. 11: B(θ) = B0·sin(θ + φ)).
//! Two channels: undo offsets, gain ratio and non-orthogonality (the Heydemann ellipse model),
//! θ = atan2(By', Bx') (ratiometric: air gap and remanence cancel), subtract the Fourier error
//! table, unwrap across ±π into a multi-turn angle. One channel: θ = asin(B/B0) − φ on the
//! monotonic range only. Every sample carries health flags; a flagged sample never yields a NaN,
//! the decoder holds the last good angle instead.

#include <array>
#include <cmath>
#include <cstddef>
#include <cstdint>
#include <limits>

#include "predstop/detail/angle.hpp"
#include "predstop/detail/harmonics.hpp"
#include "predstop/types.hpp"

namespace predstop {

//! Highest harmonic k of the angle-error table.
inline constexpr std::size_t kMaxHarmonic = 8;

//! Sensor model the decoder inverts (fitted by calibration.hpp):
//! bx = offset_x + A·cos θ_e, by = offset_y + gain_ratio·A·sin(θ_e + phase), and the electrical
//! angle θ_e = atan2 of the corrected pair differs from the shaft angle by
//! angle_offset + Σ_k (harmonic_cos[k−1]·cos kθ_e + harmonic_sin[k−1]·sin kθ_e).
template <class Scalar>
struct MagnetCalibration {
  Scalar offset_x{0};    //!< x-channel offset (units of bx)
  Scalar offset_y{0};    //!< y-channel offset (units of by)
  Scalar amplitude{1};   //!< A, x-channel amplitude = nominal |B| after correction (B0, eq. 11)
  Scalar gain_ratio{1};  //!< y amplitude / x amplitude
  Scalar phase{0};       //!< non-orthogonality: by leads by 90° + phase [rad]
  Scalar angle_offset{0};  //!< constant angle error (zero position) [rad]
  std::array<Scalar, kMaxHarmonic> harmonic_cos{};  //!< a_k [rad], k = 1..8
  std::array<Scalar, kMaxHarmonic> harmonic_sin{};  //!< b_k [rad], k = 1..8
};

//! Validate a calibration; the harmonic table must keep the correction monotonic.
template <class Scalar>
inline Status validate(const MagnetCalibration<Scalar>& c) noexcept {
  if (!is_finite(c.offset_x) || !is_finite(c.offset_y) || !is_finite(c.angle_offset))
    return Status::InvalidCalibration;
  if (!(is_finite(c.amplitude) && c.amplitude > Scalar(0)) ||
      !(is_finite(c.gain_ratio) && c.gain_ratio > Scalar(0)))
    return Status::InvalidCalibration;
  if (!is_finite(c.phase) || !(std::abs(c.phase) < detail::pi<Scalar>() / Scalar(2)))
    return Status::InvalidCalibration;
  Scalar slope_bound = Scalar(0);  // |d(error)/dθ| <= Σ k(|a_k| + |b_k|)
  for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
    if (!is_finite(c.harmonic_cos[k]) || !is_finite(c.harmonic_sin[k]))
      return Status::InvalidCalibration;
    slope_bound += static_cast<Scalar>(k + 1) *
                   (std::abs(c.harmonic_cos[k]) + std::abs(c.harmonic_sin[k]));
  }
  if (!(slope_bound < Scalar(1))) return Status::InvalidCalibration;
  return Status::Ok;
}

namespace detail {

//! The ellipse part of a calibration, precomputed for the hot path: (bx, by) → (x, y) with
//! x = bx − offset_x = A·cos θ_e, y = ((by − offset_y)/gain_ratio − x·sin φ)/cos φ = A·sin θ_e.
template <class Scalar>
struct EllipseCorrection {
  Scalar offset_x{0};
  Scalar offset_y{0};
  Scalar inv_gain_ratio{1};
  Scalar sin_phase{0};
  Scalar inv_cos_phase{1};

  static EllipseCorrection from(const MagnetCalibration<Scalar>& c) noexcept {
    return {c.offset_x, c.offset_y, Scalar(1) / c.gain_ratio, std::sin(c.phase),
            Scalar(1) / std::cos(c.phase)};
  }

  void apply(Scalar bx, Scalar by, Scalar& x, Scalar& y) const noexcept {
    x = bx - offset_x;
    y = ((by - offset_y) * inv_gain_ratio - x * sin_phase) * inv_cos_phase;
  }
};

//! Angle error of the table at θ_e given as the unit vector (c, s) = (cos θ_e, sin θ_e).
template <class Scalar>
inline Scalar harmonic_error(const MagnetCalibration<Scalar>& cal, Scalar c, Scalar s) noexcept {
  // The recurrence of harmonic_basis() summed on the fly: no basis arrays to fill (hot path).
  Scalar e = cal.angle_offset;
  Scalar ck = c;
  Scalar sk = s;
  for (std::size_t k = 0; k < kMaxHarmonic; ++k) {
    e += cal.harmonic_cos[k] * ck + cal.harmonic_sin[k] * sk;
    const Scalar next_c = ck * c - sk * s;  // cos((k+1)θ)
    sk = sk * c + ck * s;                   // sin((k+1)θ)
    ck = next_c;
  }
  return e;
}

}  // namespace detail

//! Health bits of a MagnetReading (OR-ed together in MagnetReading::flags).
enum class DecoderFlag : std::uint32_t {
  FieldLow = 1u << 0,       //!< |B| below the band: magnet lost or air gap too large
  FieldHigh = 1u << 1,      //!< |B| above the band: magnet too close, sensor saturating
  NonFinite = 1u << 2,      //!< NaN or Inf in the raw field
  OutOfRange = 1u << 3,     //!< single channel: outside the monotonic asin range (eq. 11)
  NotConfigured = 1u << 4,  //!< decode() before a successful configure()
};

//! The bit of a flag, for masks.
constexpr std::uint32_t flag_bit(DecoderFlag f) noexcept { return static_cast<std::uint32_t>(f); }

//! Which field channels the decoder reads.
enum class DecoderMode : std::uint8_t {
  TwoChannel = 0,  //!< (bx, by) pair → atan2 (ratiometric)
  SingleChannel,   //!< bx only = B0·sin(θ + φ) (eq. 11) → asin; by is ignored
};

template <class Scalar>
struct MagnetDecoderParams {
  MagnetCalibration<Scalar> calibration{};  //!< sensor model (calibration.hpp fits it)
  DecoderMode mode{DecoderMode::TwoChannel};
  Scalar field_low{Scalar(0.5)};   //!< two channels: |B| < field_low·A flags FieldLow
  Scalar field_high{Scalar(2)};    //!< two channels: |B| > field_high·A flags FieldHigh
  Scalar single_channel_phase{0};  //!< φ of eq. 11 [rad]
  //! Single channel: usable |θ + φ| [rad], <= π/2; the asin noise gain is 1/cos(range).
  Scalar single_channel_range{Scalar(1.3)};
};

template <class Scalar>
inline Status validate(const MagnetDecoderParams<Scalar>& p) noexcept {
  const Status c = validate(p.calibration);
  if (c != Status::Ok) return c;
  if (!is_finite(p.field_low) || !is_finite(p.field_high) || !(p.field_low >= Scalar(0)) ||
      !(p.field_low < Scalar(1)) || !(p.field_high > Scalar(1)))
    return Status::InvalidFieldBand;
  if (!is_finite(p.single_channel_phase) || !is_finite(p.single_channel_range) ||
      !(p.single_channel_range > Scalar(0)) ||
      !(p.single_channel_range <= detail::pi<Scalar>() / Scalar(2)))
    return Status::InvalidSingleChannelRange;
  return Status::Ok;
}

//! One decoded sample.
template <class Scalar>
struct MagnetReading {
  Scalar angle{0};          //!< θ, unwrapped [rad]; the last good angle when flags != 0
  Scalar field{0};          //!< corrected |B| (units of bx); single channel |bx − offset_x|;
                            //!< the largest finite value when it overflows
  std::uint32_t flags{0};   //!< DecoderFlag bits; 0 = good sample

  bool ok() const noexcept { return flags == 0; }
  bool has(DecoderFlag f) const noexcept { return (flags & flag_bit(f)) != 0; }
};

template <class Scalar>
class MagnetDecoder {
 public:
  //! Validate and adopt parameters; resets the unwrapping state. Not real-time.
  Status configure(const MagnetDecoderParams<Scalar>& params) noexcept {
    const Status s = validate(params);
    configured_ = (s == Status::Ok);
    if (configured_) {
      params_ = params;
      ellipse_ = detail::EllipseCorrection<Scalar>::from(params.calibration);
      const Scalar a = params.calibration.amplitude;
      field_low_ = params.field_low * a;
      field_high_ = params.field_high * a;
      sin_range_ = std::sin(params.single_channel_range);
    }
    reset();
    return s;
  }

  //! Forget the turn count and the last good angle (0 until the next good sample).
  void reset() noexcept {
    initialized_ = false;
    turns_ = 0;
    previous_ = Scalar(0);
    last_good_ = Scalar(0);
  }

  //! Decode one raw sample (by is ignored in single-channel mode). noexcept, allocation-free.
  MagnetReading<Scalar> decode(Scalar bx, Scalar by) noexcept {
    MagnetReading<Scalar> r;
    r.angle = last_good_;
    if (!configured_) {
      r.flags = flag_bit(DecoderFlag::NotConfigured);
      return r;
    }
    if (params_.mode == DecoderMode::SingleChannel) return decode_single(bx);
    if (!is_finite(bx) || !is_finite(by)) {
      r.flags = flag_bit(DecoderFlag::NonFinite);
      return r;
    }
    Scalar x;
    Scalar y;
    ellipse_.apply(bx, by, x, y);
    const Scalar m = std::sqrt(x * x + y * y);
    r.field = m;
    // m = 0 has no direction (x/m = 0/0) even when field_low = 0; x² + y² may also underflow.
    if (!(m >= field_low_) || !(m > Scalar(0))) r.flags |= flag_bit(DecoderFlag::FieldLow);
    if (m > field_high_) r.flags |= flag_bit(DecoderFlag::FieldHigh);
    if (!is_finite(m)) {  // overflow of x² + y² (or of the correction): report a finite field
      r.flags |= flag_bit(DecoderFlag::NonFinite);
      r.field = std::numeric_limits<Scalar>::max();
    }
    if (r.flags != 0) return r;
    // θ = atan2(By', Bx') minus the harmonic error table evaluated at the electrical angle.
    const Scalar inv_m = Scalar(1) / m;
    const Scalar wrapped =
        std::atan2(y, x) - detail::harmonic_error(params_.calibration, x * inv_m, y * inv_m);
    if (!is_finite(wrapped)) {  // guard: a NaN never becomes the last good angle
      r.flags = flag_bit(DecoderFlag::NonFinite);
      return r;
    }
    r.angle = unwrap(wrapped);
    return r;
  }

  bool configured() const noexcept { return configured_; }
  //! Completed turns counted by the unwrapping (signed).
  long turns() const noexcept { return turns_; }
  const MagnetDecoderParams<Scalar>& params() const noexcept { return params_; }

 private:
  //! eq. 11 inverted on its monotonic branch: θ = asin((bx − offset)/B0) − φ.
  MagnetReading<Scalar> decode_single(Scalar b) noexcept {
    MagnetReading<Scalar> r;
    r.angle = last_good_;
    if (!is_finite(b)) {
      r.flags = flag_bit(DecoderFlag::NonFinite);
      return r;
    }
    const Scalar centered = b - params_.calibration.offset_x;
    const Scalar s = centered / params_.calibration.amplitude;
    r.field = std::abs(centered);
    if (!is_finite(r.field)) r.field = std::numeric_limits<Scalar>::max();  // b − offset overflowed
    if (!(std::abs(s) <= sin_range_)) {
      r.flags = flag_bit(DecoderFlag::OutOfRange);
      return r;
    }
    r.angle = std::asin(s) - params_.single_channel_phase;
    last_good_ = r.angle;
    return r;
  }

  //! Continuous angle: the reading is first brought into [−π, π) (the corrections may push
  //! atan2's result past ±π), so the first good sample of a single-turn absolute sensor lies in
  //! [−π, π); then a turn is counted whenever the angle jumps by more than π.
  Scalar unwrap(Scalar raw) noexcept {
    const Scalar two_pi = detail::two_pi<Scalar>();
    // atan2 lies in [−π, π] and the table's correction is small: one ±2π usually suffices.
    Scalar wrapped = raw;
    if (raw >= detail::pi<Scalar>()) wrapped = raw - two_pi;
    else if (raw < -detail::pi<Scalar>()) wrapped = raw + two_pi;
    if (!(wrapped >= -detail::pi<Scalar>() && wrapped < detail::pi<Scalar>()))
      wrapped = raw - two_pi * std::floor((raw + detail::pi<Scalar>()) / two_pi);
    if (initialized_) {
      const Scalar d = wrapped - previous_;
      if (d > detail::pi<Scalar>()) --turns_;
      else if (d < -detail::pi<Scalar>()) ++turns_;
    }
    initialized_ = true;
    previous_ = wrapped;
    last_good_ = wrapped + static_cast<Scalar>(turns_) * detail::two_pi<Scalar>();
    return last_good_;
  }

  MagnetDecoderParams<Scalar> params_{};
  detail::EllipseCorrection<Scalar> ellipse_{};
  Scalar field_low_{0};
  Scalar field_high_{0};
  Scalar sin_range_{1};
  Scalar previous_{0};
  Scalar last_good_{0};
  long turns_{0};
  bool initialized_{false};
  bool configured_{false};
};

}  // namespace predstop
