#pragma once
//! \file drive_identification.hpp
//! The engine's per-sample drive identification (eq. 1, K_t·i = J·α + T_resist, while the drive
//! drives): DriveIdentifier on both sides of eq. 1 through the same linear filter — one tracking
//! observer on the measured angle (α̂ free of the motor model) and two more on the double
//! integrals of K_t·i and of sgn ω, whose "accelerations" are K_t·i and sgn ω filtered exactly as
//! α̂ is. The identifier's belief carries over from move to move (and run to run) until reset().

#include "predstop/detail/current_path.hpp"
#include "predstop/identification.hpp"
#include "predstop/observer.hpp"

namespace predstop::sim {

class DriveIdentification {
 public:
  //! The identifier's settings (validated by the caller); its belief starts from their priors.
  void configure(const DriveIdentifierParams<double>& params) noexcept { id_.configure(params); }
  //! A move's start: the filters afresh on `observer` (validated by the caller), the current's
  //! path over a sample of the drive's L/R = electrical_time_constant_s [s] and Ts [s]; the
  //! breakaway's excess over T_c [N·m] that holds the shaft before it slides.
  void begin_move(const TrackingObserverParams<double>& observer, double electrical_time_constant_s,
                  double sample_period_s, double breakaway_excess_nm) noexcept;
  //! One sample while the drive drives: `angle` NaN when flagged, `flagged` the sample's flags;
  //! the measured current [A], the move's direction ±1 and the brake torque still holding the
  //! shaft [N·m].
  void update(double t, double angle, bool flagged, double current, double direction,
              double held_brake_nm) noexcept;
  const DriveIdentifier<double>& identifier() const noexcept { return id_; }
  DriveIdentifier<double>& identifier() noexcept { return id_; }

 private:
  struct DoubleIntegral {  // ∫∫ x dt of a sampled signal, from rest (trapezoidal, or a current's path)
    double last{0}, first{0}, second{0};
    double add(double x, double ts) noexcept;
    // A current (or K_t·i) measured at the end of the sample over which the drive held its
    // voltage: its path from the last sample's value (detail/current_path.hpp) integrated
    // exactly; `from_hold`: no last value (the first sample that counts), held over the sample.
    double add_path(double x, double ts, const detail::CurrentPath<double>& path,
                    bool from_hold) noexcept;
  };
  DriveIdentifier<double> id_{};
  TrackingObserver<double> observer_{};
  TrackingObserver<double> torque_filter_{};
  TrackingObserver<double> sign_filter_{};
  DoubleIntegral torque_integral_{};
  DoubleIntegral sign_integral_{};
  detail::CurrentPath<double> current_path_{};  // the drive's current over a sample (L/R, Ts)
  double ts_{0.0};
  double breakaway_excess_{0.0};
  bool sliding_{false};
};

}  // namespace predstop::sim
