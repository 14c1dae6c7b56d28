#pragma once
//! \file current_sensor.hpp
//! The drive's motor-current measurement (shunt + amplifier + ADC): the true current plus a
//! constant offset and white Gaussian noise, clipped to the ADC's ±full scale and quantized to
//! its resolution. Its random stream is its own (seeded from the run's seed), so the angle
//! sensor's noise is the same with or without it.

#include <cstdint>
#include <string>

#include "predstop/sim/noise.hpp"
#include "predstop/sim/paper.hpp"

namespace predstop::sim {

struct CurrentSensorParams {
  double white_noise_rms_a{paper::current_noise_rms_a};  //!< white noise rms [A]
  double offset_a{paper::current_offset_a};              //!< constant offset [A]
  int adc_bits{paper::current_adc_bits};                 //!< ADC resolution; 0 = no ADC [bit]
  double full_scale_a{paper::current_full_scale_a};      //!< ADC input range ±full scale [A]
  //! The drive's offset calibration: time at rest with the bridge off, before the first move,
  //! over which it averages the reading (predstop/current_offset.hpp), then refined whenever the
  //! bridge is off; the estimate is subtracted from every reading. 0 = uncalibrated [s]
  double calibration_s{0.0};
};

//! Throws ConfigError naming the first bad field as "<prefix>.<field>: …".
void validate(const CurrentSensorParams& params, const std::string& prefix = "current_sensor");

class CurrentSensor {
 public:
  //! Validates (prefix "current_sensor").
  CurrentSensor(const CurrentSensorParams& params, std::uint64_t seed);

  //! Restart the random sequence for the run seeded `seed`.
  void reset(std::uint64_t seed) noexcept;
  //! Measured current for the true current `current_a` [A]: one normal draw per call.
  double measure(double current_a) noexcept;

 private:
  CurrentSensorParams params_;
  double quantum_a_{0.0};  // 2·full scale / 2^bits, 0 = no ADC
  NormalSource random_;
};

}  // namespace predstop::sim
