#pragma once
//! \file detail/current_path.hpp
//! The motor current over one sample while the drive holds its voltage (eq. 2, L di/dt =
//! V − R i − K_e ω at a steady ω): from the last sample's i_{k−1} it approaches its settled value
//! i_∞ with τ_e = L/R, i(s) = i_∞ + (i_{k−1} − i_∞)·e^{−s/τ_e}, so the sample's measured i_k
//! gives i_∞ = (i_k − i_{k−1}·e)/(1 − e), e = e^{−Ts/τ_e}. The speed integrates that path's mean,
//! the angle its double integral: both are i_∞ + (i_{k−1} − i_∞)·w with the weights below (exact
//! for any Ts; τ_e = 0 is the zero-order hold, w = 0).

#include <cmath>

namespace predstop::detail {

template <class Scalar>
struct CurrentPath {
  Scalar settle{0};  //!< e = e^{−Ts/τ_e}: i_k = i_∞ + (i_{k−1} − i_∞)·e
  Scalar speed{0};   //!< (τ_e/Ts)(1 − e): weight of (i_{k−1} − i_∞) in ∫i ds / Ts
  Scalar angle{0};   //!< 2[τ_e/Ts − (τ_e/Ts)²(1 − e)]: its weight in 2∫∫i ds du / Ts²

  //! The weights for τ_e = electrical_time_constant >= 0 and Ts = sample_period > 0.
  static CurrentPath of(Scalar electrical_time_constant, Scalar sample_period) noexcept {
    CurrentPath w;
    const Scalar r = electrical_time_constant / sample_period;
    w.settle = r > Scalar(0) ? std::exp(-Scalar(1) / r) : Scalar(0);
    w.speed = r * (Scalar(1) - w.settle);
    w.angle = Scalar(2) * (r - r * r * (Scalar(1) - w.settle));
    return w;
  }
  //! i_∞ of a sample from the last one's current and this one's measured current.
  Scalar settled(Scalar last, Scalar measured) const noexcept {
    return (measured - last * settle) / (Scalar(1) - settle);
  }
};

}  // namespace predstop::detail
