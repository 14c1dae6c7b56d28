// Offset, noisy, clipped and quantized motor-current measurement; see current_sensor.hpp.
#include "predstop/sim/current_sensor.hpp"

#include <cmath>

#include "check.hpp"

namespace predstop::sim {

namespace {
// The current sensor's stream is keyed apart from the angle sensor's (same run seed).
constexpr std::uint64_t kStreamKey = 0x9E3779B97F4A7C15ULL;
}  // namespace

void validate(const CurrentSensorParams& p, const std::string& prefix) {
  check::non_negative(p.white_noise_rms_a, prefix, "white_noise_rms_a", "A");
  check::finite(p.offset_a, prefix, "offset_a", "A");
  if (p.adc_bits < 0 || p.adc_bits > 24)
    check::fail(prefix, "adc_bits", "must be in [0, 24] (0 = no ADC) [bit]");
  check::positive(p.full_scale_a, prefix, "full_scale_a", "A");
  check::non_negative(p.calibration_s, prefix, "calibration_s", "s");
  if (p.calibration_s > 3600.0) check::fail(prefix, "calibration_s", "must be <= 3600 [s]");
}

CurrentSensor::CurrentSensor(const CurrentSensorParams& params, std::uint64_t seed)
    : params_(params) {
  validate(params_);
  quantum_a_ = params_.adc_bits > 0 ? 2.0 * params_.full_scale_a / std::ldexp(1.0, params_.adc_bits)
                                    : 0.0;
  reset(seed);
}

void CurrentSensor::reset(std::uint64_t seed) noexcept { random_.seed(seed ^ kStreamKey); }

double CurrentSensor::measure(double current_a) noexcept {
  double i = current_a + params_.offset_a + params_.white_noise_rms_a * random_.normal();
  if (quantum_a_ > 0.0) {
    const double fs = params_.full_scale_a;
    i = i > fs ? fs : (i < -fs ? -fs : i);
    i = quantum_a_ * std::floor(i / quantum_a_ + 0.5);
  }
  return i;
}

}  // namespace predstop::sim
