#pragma once
//! \file time.hpp
//! Instants and durations. An instant (the drive's clock: its uptime, the simulation's time) is a
//! `Time<Scalar>`; a duration (a time since an instant of the move, a fire delay, a look-ahead) is
//! a Scalar, the difference of two instants (elapsed()). A float clock resolves its samples only
//! while it is young: its step is 2^(⌊log₂ t⌋ − 23) s, 0.24 ms at 1 h and 62.5 ms at 10⁶ s, so a
//! 1 ms sample is gone after 2.3 h and a stop that fires at t + τ in float fires up to 31 ms off.
//! Time<float> is therefore whole seconds (int32) plus a float fraction in [0, 1): elapsed() of
//! two instants a move apart is exact to ~2⁻²⁴ s at any uptime, and no double arithmetic is
//! needed (a Cortex-M4F has none in hardware). Time<double> is a double (2·10⁻¹⁰ s at 10⁶ s),
//! so the double build computes exactly as with a plain clock. A drive builds its instants from
//! its tick counter (Time<float>::from_ticks) or from seconds.

#include <cmath>
#include <cstdint>
#include <limits>
#include <type_traits>

namespace predstop {

//! An instant as whole seconds + a fraction in [0, 1) [s]: see the file comment. Instants beyond
//! ±2³⁰ s (34 years) or not finite are kept as a non-finite fraction (is_finite() false), so the
//! core's input checks treat them as a NaN or Inf time.
template <class Scalar>
class SplitTime {
 public:
  constexpr SplitTime() noexcept = default;

  //! From seconds of any arithmetic type (a float clock keeps the resolution it had: give
  //! an integer, ticks (from_ticks) or a double to keep the sample period at a large uptime).
  template <class T, class = std::enable_if_t<std::is_arithmetic_v<T>>>
  constexpr SplitTime(T value) noexcept {  // NOLINT: implicit, a time is a time
    if constexpr (std::is_integral_v<T>) {
      set_whole(static_cast<long long>(value), Scalar(0));
    } else if (!(value > T(-kRange) && value < T(kRange))) {
      non_finite(static_cast<Scalar>(value));
    } else {
      T whole = static_cast<T>(static_cast<std::int32_t>(value));
      if (whole > value) whole -= T(1);
      whole_ = static_cast<std::int32_t>(whole);
      part_ = static_cast<Scalar>(value - whole);
      if (part_ >= Scalar(1)) {  // a fraction just below 1 rounded up
        part_ -= Scalar(1);
        ++whole_;
      }
    }
  }

  //! `ticks` of a counter running at `per_second` ticks per second (> 0), e.g. a 1 MHz timer.
  static constexpr SplitTime from_ticks(std::int64_t ticks, std::int64_t per_second) noexcept {
    SplitTime t;
    if (per_second <= 0) {
      t.non_finite(std::numeric_limits<Scalar>::quiet_NaN());
      return t;
    }
    std::int64_t whole = ticks / per_second;
    std::int64_t rest = ticks % per_second;
    if (rest < 0) {
      rest += per_second;
      --whole;
    }
    t.set_whole(whole, static_cast<Scalar>(rest) / static_cast<Scalar>(per_second));
    return t;
  }

  //! Whole seconds (⌊t⌋) and the fraction t − ⌊t⌋ [s].
  constexpr std::int32_t whole() const noexcept { return whole_; }
  constexpr Scalar fraction() const noexcept { return part_; }
  //! The instant in double seconds (for a host: logs, the simulation; not for the hot path).
  constexpr double seconds() const noexcept {
    return static_cast<double>(whole_) + static_cast<double>(part_);
  }
  //! The same, by an explicit conversion (never implicit: a Scalar would lose the resolution).
  explicit constexpr operator double() const noexcept { return seconds(); }
  //! ⌊t⌋ as an instant.
  constexpr SplitTime whole_second() const noexcept {
    SplitTime t = *this;
    if (std::isfinite(part_)) t.part_ = Scalar(0);
    return t;
  }

  //! this − earlier [s]: exact whole seconds, then the fractions (one rounding).
  constexpr Scalar since(const SplitTime& earlier) const noexcept {
    // |whole_| < 2³⁰ also when not finite, so the difference fits; a non-finite fraction makes
    // the result non-finite.
    const std::int32_t whole = whole_ - earlier.whole_;
    return static_cast<Scalar>(whole) + (part_ - earlier.part_);
  }

  //! The instant `delay` seconds later (earlier when negative). A finite result beyond ±2³⁰ s
  //! saturates there (a prediction "later than any clock" stays finite, as in double); a NaN or
  //! ±Inf delay gives a non-finite instant.
  constexpr SplitTime plus(Scalar delay) const noexcept {
    const Scalar sum = part_ + delay;
    if (sum >= Scalar(0) && sum < Scalar(1)) {  // within the second (a NaN or Inf fails both)
      SplitTime t;
      t.whole_ = whole_;
      t.part_ = sum;
      return t;
    }
    return carried(sum);
  }

 private:
  //! plus() across a whole second (or not finite): one copy, out of the callers' code.
  __attribute__((noinline)) constexpr SplitTime carried(Scalar sum) const noexcept {
    SplitTime t;
    if (!std::isfinite(part_) || !std::isfinite(sum)) {
      t.non_finite(std::isfinite(part_) ? sum : part_);
      return t;
    }
    if (!(sum > -Scalar(kRange) && sum < Scalar(kRange))) {
      t.saturate(sum > Scalar(0));
      return t;
    }
    std::int32_t carry = static_cast<std::int32_t>(sum);
    if (static_cast<Scalar>(carry) > sum) --carry;
    Scalar part = sum - static_cast<Scalar>(carry);
    if (part >= Scalar(1)) {
      part -= Scalar(1);
      ++carry;
    }
    const long long whole = static_cast<long long>(whole_) + carry;
    if (!(whole > -kRange && whole < kRange)) {
      t.saturate(whole > 0);
      return t;
    }
    t.whole_ = static_cast<std::int32_t>(whole);
    t.part_ = part;
    return t;
  }

 public:
  friend constexpr bool operator<(const SplitTime& a, const SplitTime& b) noexcept {
    if (std::isnan(a.part_) || std::isnan(b.part_)) return false;
    return a.whole_ != b.whole_ ? a.whole_ < b.whole_ : a.part_ < b.part_;
  }
  friend constexpr bool operator>(const SplitTime& a, const SplitTime& b) noexcept {
    return b < a;
  }
  friend constexpr bool operator<=(const SplitTime& a, const SplitTime& b) noexcept {
    return a < b || a == b;
  }
  friend constexpr bool operator>=(const SplitTime& a, const SplitTime& b) noexcept {
    return b <= a;
  }
  friend constexpr bool operator==(const SplitTime& a, const SplitTime& b) noexcept {
    return a.whole_ == b.whole_ && a.part_ == b.part_;
  }
  friend constexpr bool operator!=(const SplitTime& a, const SplitTime& b) noexcept {
    return !(a == b);
  }

 private:
  static constexpr std::int32_t kRange = std::int32_t(1) << 30;  // ±2³⁰ s

  constexpr void set_whole(long long whole, Scalar part) noexcept {
    if (!(whole > -kRange && whole < kRange)) {
      non_finite(whole > 0 ? std::numeric_limits<Scalar>::infinity()
                           : -std::numeric_limits<Scalar>::infinity());
      return;
    }
    whole_ = static_cast<std::int32_t>(whole);
    part_ = part;
  }
  //! The latest (earliest) finite instant, just inside ±2³⁰ s.
  constexpr void saturate(bool up) noexcept {
    whole_ = up ? kRange - 1 : -(kRange - 1);
    part_ = up ? Scalar(1) - std::numeric_limits<Scalar>::epsilon() / Scalar(2) : Scalar(0);
  }
  //! A NaN or ±Inf instant: ±Inf orders after (before) every finite one.
  constexpr void non_finite(Scalar value) noexcept {
    const bool nan = std::isnan(value);
    whole_ = nan ? 0 : (value > Scalar(0) ? kRange - 1 : -(kRange - 1));
    part_ = nan ? value : (value > Scalar(0) ? std::numeric_limits<Scalar>::infinity()
                                             : -std::numeric_limits<Scalar>::infinity());
  }

  std::int32_t whole_{0};  // ⌊t⌋ [s]
  Scalar part_{0};         // t − ⌊t⌋ in [0, 1) [s]; NaN/±Inf: the instant is not finite
};

namespace detail {
template <class Scalar>
struct TimeOf {  // a double (or wider) Scalar resolves any uptime: the plain number
  using type = std::conditional_t<(sizeof(Scalar) >= sizeof(double)), Scalar, SplitTime<Scalar>>;
};
}  // namespace detail

//! The instant type of a Scalar build [s]: double for double, SplitTime<float> for float.
template <class Scalar>
using Time = typename detail::TimeOf<Scalar>::type;

//! True when the instant is neither NaN nor ±Inf (nor out of SplitTime's range).
template <class Scalar>
constexpr bool is_finite(const SplitTime<Scalar>& t) noexcept {
  return std::isfinite(t.fraction());
}

//! The instant in double seconds (host side: output, logs).
constexpr double seconds_of(double t) noexcept { return t; }
template <class Scalar>
constexpr double seconds_of(const SplitTime<Scalar>& t) noexcept {
  return t.seconds();
}

//! later − earlier [s], a duration of the Scalar build.
template <class Scalar>
constexpr Scalar elapsed(const Time<Scalar>& later, const Time<Scalar>& earlier) noexcept {
  if constexpr (std::is_same_v<Time<Scalar>, Scalar>) {
    return later - earlier;
  } else {
    return later.since(earlier);
  }
}

//! The instant `delay` after t [s].
template <class Scalar>
constexpr Time<Scalar> after(const Time<Scalar>& t, Scalar delay) noexcept {
  if constexpr (std::is_same_v<Time<Scalar>, Scalar>) {
    return t + delay;
  } else {
    return t.plus(delay);
  }
}

//! The instant halfway between a and b.
template <class Scalar>
constexpr Time<Scalar> midpoint(const Time<Scalar>& a, const Time<Scalar>& b) noexcept {
  if constexpr (std::is_same_v<Time<Scalar>, Scalar>) {
    return Scalar(0.5) * (a + b);
  } else {
    return a.plus(Scalar(0.5) * b.since(a));
  }
}

//! ⌊t⌋, the whole second at or before t.
template <class Scalar>
inline Time<Scalar> whole_second(const Time<Scalar>& t) noexcept {
  if constexpr (std::is_same_v<Time<Scalar>, Scalar>) {
    return std::floor(t);
  } else {
    return t.whole_second();
  }
}

}  // namespace predstop
