#pragma once
// Noise-free measurements for the engine's tests: exact angle and current samples (no white or
// coloured noise, no quantization, no offset), so that only the model under test is measured.
#include "predstop/sim/experiment.hpp"

namespace predstop::sim::testing {

inline void quiet_sensors(ExperimentConfig& c) {
  c.sensor.white_noise_rms_rad = 0.0;
  c.sensor.colored_noise_rms_rad = 0.0;
  c.sensor.resolution_bits = 0;
  c.current_sensor.white_noise_rms_a = 0.0;
  c.current_sensor.offset_a = 0.0;
  c.current_sensor.adc_bits = 0;
}

}  // namespace predstop::sim::testing
