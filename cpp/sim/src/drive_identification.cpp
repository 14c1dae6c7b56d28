// The engine's per-sample drive identification; see drive_identification.hpp.
#include "predstop/sim/drive_identification.hpp"

#include <cmath>

namespace predstop::sim {

namespace {

// The drive identification uses a sample once the filtered sign of the motion has reached this
// share of its final ±1: the filters have then mostly forgotten the stick phase [1].
constexpr double kIdentificationSettledSign = 0.3;

}  // namespace

double DriveIdentification::DoubleIntegral::add(double x, double ts) noexcept {
  const double before = first;
  first += 0.5 * ts * (x + last);
  second += 0.5 * ts * (first + before);
  last = x;
  return second;
}

double DriveIdentification::DoubleIntegral::add_path(double x, double ts,
                                                     const detail::CurrentPath<double>& path,
                                                     bool from_hold) noexcept {
  const double from = from_hold ? x : last;
  const double settled = path.settled(from, x);
  const double start = from - settled;
  second += ts * first + 0.5 * ts * ts * (settled + path.angle * start);
  first += ts * (settled + path.speed * start);
  last = x;
  return second;
}

void DriveIdentification::begin_move(const TrackingObserverParams<double>& observer,
                                     double electrical_time_constant_s, double sample_period_s,
                                     double breakaway_excess_nm) noexcept {
  observer_.configure(observer);
  TrackingObserverParams<double> linear = observer;  // no gate: a filter of exact signals
  linear.outlier_gate = 0.0;
  torque_filter_.configure(linear);
  sign_filter_.configure(linear);
  torque_integral_ = DoubleIntegral{};
  current_path_ = detail::CurrentPath<double>::of(electrical_time_constant_s, sample_period_s);
  sign_integral_ = DoubleIntegral{};
  ts_ = sample_period_s;
  breakaway_excess_ = breakaway_excess_nm;
  sliding_ = false;
}

void DriveIdentification::update(double t, double angle, bool flagged, double current,
                                 double direction, double held_brake_nm) noexcept {
  observer_.update(t, angle);
  const Estimate<double> moving = observer_.estimate();
  const double kt = id_.params().torque_constant;
  // T_resist opposes the direction the drive drives the move in (its speed reference's sign),
  // known from the start: sgn ω̂ would switch on only once the noisy ω̂ clears min_speed, some ms
  // after the breakaway, and the friction of those ms would be learned as inertia (J +4 %
  // noise-free, ±20 % on a first move under sensor noise). Until the motor's torque along the
  // move first reaches what holds the shaft (T̂_resist, the breakaway's excess over T_c, the
  // brake still releasing) it cannot slide: brake and static friction take whatever the motor
  // applies (K_t i = F, α = 0), which K_t i = J α + T_resist says nothing about. Both sides are 0
  // there, an exact sample of the model, so the filters carry no stuck phase into the sliding one.
  const bool was_sliding = sliding_;
  if (!sliding_ &&
      direction * kt * current >= id_.resisting_torque() + breakaway_excess_ + held_brake_nm)
    sliding_ = true;
  const double sign = sliding_ ? direction : 0.0;
  const double torque = sliding_ ? kt * current : 0.0;
  // K_t·i along the current's path inside the sample, not the trapezoid's straight line: at
  // 250 Hz (Ts = 16 τ_e) the current settles at the start of each sample, and the trapezoid's
  // lag of Ts/2 made Ĵ −0.6 % and T̂_resist +1.3 % (the next stops 0.016° long on average).
  torque_filter_.update(t, torque_integral_.add_path(torque, ts_, current_path_, !was_sliding));
  sign_filter_.update(t, sign_integral_.add(sign, ts_));
  DriveSample<double> sample;
  sample.estimate = moving;
  sample.current = torque_filter_.estimate().acceleration / kt;
  sample.sign_regressor = sign_filter_.estimate().acceleration;
  sample.flags = observer_.faulted() || flagged ? 1 : 0;
  // While stuck, the friction equals the applied torque, not T_resist: the filters carry that
  // into the next samples until the filtered sign has risen (a wide prior would otherwise fit it
  // and the outlier gate then lock the estimate out).
  if (std::abs(sample.sign_regressor) >= kIdentificationSettledSign) id_.update(sample);
}

}  // namespace predstop::sim
