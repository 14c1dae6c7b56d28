#pragma once
// The drive-aware stop's parameters of the tests' closed loops: the paper drive with friction
// and brake lag, a target [rad], a cruise speed [rad/s] and a sample period [s].
#include "predstop/drive_aware_stop.hpp"

template <class Scalar>
predstop::DriveAwareStopParams<Scalar> loop_params(double target, double cruise, double ts) {
  predstop::DriveAwareStopParams<Scalar> p;
  p.stop.target = Scalar(target);
  p.stop.sample_period = Scalar(ts);
  p.stop.coulomb_torque = Scalar(2e-3);
  p.stop.viscous_coefficient = Scalar(1e-5);
  p.stop.brake_lag = Scalar(5e-3);
  p.drive.cruise_speed = Scalar(cruise);
  return p;
}
