// Calibration source and parameters of the decoder in the loop; see magnet_decoding.hpp.
#include "predstop/sim/magnet_decoding.hpp"

#include <cstddef>
#include <string>
#include <vector>

#include "predstop/sim/errors.hpp"
#include "predstop/sim/magnet_sensor.hpp"

namespace predstop::sim {

namespace {

constexpr double kTwoPi = 6.283185307179586476925286766559;
// Decorrelates the calibration turn's random sequence from the run's (same seed otherwise).
constexpr std::uint64_t kCalibrationStream = 0x9E3779B97F4A7C15ull;

CalibrationFit<double> fitted(const SensorParams& params, double sample_period_s,
                              std::uint64_t seed) {
  MagnetSensor bench(params, sample_period_s, seed ^ kCalibrationStream);
  const auto n = static_cast<std::size_t>(params.magnet.calibration_samples);
  std::vector<double> bx(n), by(n), angle(n);
  for (std::size_t i = 0; i < n; ++i) {
    angle[i] = kTwoPi * static_cast<double>(i) / static_cast<double>(n);
    const FieldPair f = bench.convert_at(angle[i]);
    bx[i] = f.bx;
    by[i] = f.by;
  }
  CalibrationSamples<double> samples;
  samples.bx = bx.data();
  samples.by = by.data();
  samples.angle = angle.data();
  samples.count = n;
  const CalibrationFit<double> fit = calibrate(samples);
  if (fit.status != Status::Ok) {
    throw ConfigError("sensor.magnet.calibration_source",
                      std::string("the calibration fit of the sensor model failed: ") +
                          status_message(fit.status));
  }
  return fit;
}

}  // namespace

CalibrationFit<double> magnet_calibration(const SensorParams& params, double sample_period_s,
                                          std::uint64_t seed) {
  CalibrationFit<double> out;
  switch (params.magnet.calibration_source) {
    case CalibrationSource::Fit: return fitted(params, sample_period_s, seed);
    case CalibrationSource::Given: out.calibration = params.magnet.calibration; break;
    case CalibrationSource::None:
    default:
      out.calibration.amplitude = MagnetField(params.model, params.magnet).nominal_amplitude();
  }
  return out;
}

MagnetDecoderParams<double> magnet_decoder_params(const SensorParams& params,
                                                  const MagnetCalibration<double>& calibration) {
  const MagnetSensorParams& m = params.magnet;
  MagnetDecoderParams<double> d;
  d.calibration = calibration;
  d.mode = m.channels == 1 ? DecoderMode::SingleChannel : DecoderMode::TwoChannel;
  d.field_low = m.field_low_rel;
  d.field_high = m.field_high_rel;
  d.single_channel_phase = m.single_channel_phase_rad;
  d.single_channel_range = m.single_channel_range_rad;
  return d;
}

}  // namespace predstop::sim
