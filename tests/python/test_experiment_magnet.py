"""The closed loop through the magnet path (field channels → MagnetDecoder → observer) from Python:
calibration sources, a magpylib field table, magnet loss, spikes, determinism and configuration."""

import math

import numpy as np
import pytest

from predstop import _core
from predstop.magnet_field import cylinder_field_table

DEG = math.pi / 180.0


def distorted(source, seed=1):
    """`paper` with the two-channel harmonic magnet model of a cheap sensor: 1 % offsets, 2 % gain
    mismatch, 1° non-orthogonality, 1 % 3rd harmonic."""
    c = _core.ExperimentConfig()
    c.simulation.seed = seed
    c.sensor.model = _core.SensorModel.HARMONIC
    m = c.sensor.magnet
    m.offset_x_rel = 0.01
    m.offset_y_rel = 0.01
    m.gain_mismatch_rel = 0.02
    m.phase_error_rad = 1.0 * DEG
    m.harmonic3_rel = 0.01
    m.calibration_source = source
    return c


def run(config):
    return _core.Experiment(config).run()


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_fitted_calibration_keeps_the_predictive_stop_within_half_a_degree(seed):
    fit = run(distorted(_core.CalibrationSource.FIT, seed))
    none = run(distorted(_core.CalibrationSource.NONE, seed))
    assert fit["settled"] and none["settled"]
    assert abs(math.degrees(fit["final_error_rad"])) < 0.5
    # Uncalibrated, the 1 % x offset reads 0.57° short at 90°: the shaft stops that far past.
    assert abs(none["final_error_rad"]) > abs(fit["final_error_rad"]) + 0.3 * DEG
    assert not fit["decoder_flags"].any()


def test_fit_is_exposed_and_given_reproduces_it():
    experiment = _core.Experiment(distorted(_core.CalibrationSource.FIT))
    fit = experiment.calibration
    assert fit.status == _core.Status.OK
    b0 = experiment.config.sensor.magnet.amplitude_t
    assert fit.calibration.offset_x == pytest.approx(0.01 * b0, abs=2e-5)
    assert fit.calibration.gain_ratio == pytest.approx(1.02, abs=2e-3)
    assert math.degrees(fit.residual_rms) < 0.07  # the reading noise
    given = distorted(_core.CalibrationSource.GIVEN)
    given.sensor.magnet.calibration = fit.calibration
    a, b = run(distorted(_core.CalibrationSource.FIT)), run(given)
    np.testing.assert_array_equal(a["theta_meas_rad"], b["theta_meas_rad"])


def test_magpylib_field_table_with_fitted_calibration():
    # 6 mm × 2.5 mm, 1.2 T diametric disc, 2 mm air gap, sensor 0.5 mm off the axis: ≈ 0.4°
    # 2nd-harmonic error and a field against +x at angle 0 (a 180° zero), both calibrated away.
    angle, bx, by = cylinder_field_table(6.0, 2.5, 1.2, 2.0, radial_offset_mm=0.5)
    for seed in (1, 2, 3, 4):
        c = _core.ExperimentConfig()
        c.simulation.seed = seed
        c.sensor.model = _core.SensorModel.TABLE
        m = c.sensor.magnet
        m.table_angle_rad = angle
        m.table_bx_t = bx
        m.table_by_t = by
        m.calibration_source = _core.CalibrationSource.FIT
        np.testing.assert_array_equal(m.table_bx_t, bx)
        experiment = _core.Experiment(c)
        assert abs(experiment.calibration.calibration.angle_offset) == pytest.approx(math.pi, abs=0.01)
        r = experiment.run()
        # The zero is ≈ ±π: the single-turn absolute reading starts at 0 whatever the noise.
        assert abs(math.degrees(r["theta_meas_rad"][0])) < 0.5
        assert r["settled"]
        assert abs(math.degrees(r["final_error_rad"])) < 0.5
        assert not r["decoder_flags"].any()


def test_ramp_mode_through_the_magnet_path():
    c = distorted(_core.CalibrationSource.FIT)
    c.controller = _core.ControllerKind.RAMP
    r = run(c)
    assert r["settled"] and math.isfinite(r["ramp_start_time_s"])
    assert abs(math.degrees(r["final_error_rad"])) < 0.5


@pytest.mark.parametrize("controller", ["PREDICTIVE", "REACTIVE", "RAMP", "PID"])
def test_magnet_loss_flags_faults_and_brakes_at_that_sample(controller):
    c = distorted(_core.CalibrationSource.FIT)
    c.controller = getattr(_core.ControllerKind, controller)
    c.sensor.magnet.field_loss_time_s = 0.3005  # the 0.301 s reading is the first without field
    r = run(c)
    k = int(np.searchsorted(r["t_s"], 0.301 - 1e-9))
    flags = r["decoder_flags"]
    assert not flags[:k].any()
    assert flags[k] & int(_core.DecoderFlag.FIELD_LOW)
    assert flags[k:].all()
    assert r["phase"][k] == int(_core.StopPhase.FAULT)
    assert r["command_kind"][k] == int(_core.CommandKind.BRAKE)
    assert r["brake_fire_time_s"] == r["t_s"][k]
    assert r["phase"][-1] == int(_core.StopPhase.FAULT)
    # No NaN where a number is expected: the decoder holds its last good angle, the observer its
    # last estimate.
    for key in ("theta_rad", "omega_rad_s", "voltage_v", "theta_meas_rad", "theta_est_rad",
                "omega_est_rad_s", "current_a", "brake_torque_nm"):
        assert np.isfinite(r[key]).all(), key
    assert r["theta_meas_rad"][-1] == r["theta_meas_rad"][k - 1]


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_spikes_with_the_outlier_gate_do_not_stop_early(seed):
    c = distorted(_core.CalibrationSource.FIT, seed)
    clean = run(c)
    c.sensor.spike_probability = 0.05
    c.sensor.spike_amplitude_rad = 10.0 * DEG
    c.observer.outlier_gate = 2.0 * DEG
    c.current_observer.outlier_gate = 2.0 * DEG
    spiky = run(c)
    assert np.sum(np.abs(spiky["theta_meas_rad"] - spiky["theta_rad"]) > 5.0 * DEG) > 10
    assert not spiky["decoder_flags"].any()  # angle-equivalent: |B| unchanged
    assert spiky["brake_fire_time_s"] == pytest.approx(clean["brake_fire_time_s"], abs=2e-3)
    assert abs(math.degrees(spiky["final_error_rad"])) < 0.5


def test_same_seed_identical_arrays_on_the_magnet_path():
    c = distorted(_core.CalibrationSource.FIT, seed=5)
    c.sensor.magnet.skew_s = 5e-5
    c.sensor.spike_probability = 0.01
    a, b = run(c), run(c)
    for key in ("theta_meas_rad", "theta_rad", "omega_est_rad_s", "decoder_flags"):
        assert a[key].tobytes() == b[key].tobytes(), key
    c.simulation.seed = 6
    assert run(c)["theta_meas_rad"][10] != a["theta_meas_rad"][10]


def test_single_channel_path():
    c = _core.ExperimentConfig()
    c.sensor.model = _core.SensorModel.HARMONIC
    c.sensor.magnet.channels = 1
    r = run(c)
    assert r["settled"] and not r["decoder_flags"].any()
    assert abs(math.degrees(r["final_error_rad"])) < 0.5


def test_magnet_defaults():
    m = _core.ExperimentConfig().sensor.magnet
    assert _core.ExperimentConfig().sensor.model == _core.SensorModel.IDEAL
    assert m.channels == 2
    assert m.amplitude_t == pytest.approx(0.082)
    assert m.adc_bits == 12
    assert m.adc_full_scale_t == pytest.approx(0.2)
    assert m.field_loss_time_s < 0
    assert m.calibration_source == _core.CalibrationSource.NONE
    assert m.table_angle_rad.dtype == np.float64 and m.table_angle_rad.size == 0


@pytest.mark.parametrize("field,value,message", [
    ("channels", 3, "sensor.magnet.channels"),
    ("gain_mismatch_rel", -2.0, "sensor.magnet.gain_mismatch_rel"),
    ("adc_bits", 64, "sensor.magnet.adc_bits"),
    ("skew_s", -1.0, "sensor.magnet.skew_s"),
    ("field_low_rel", 1.5, "sensor.magnet.field_low_rel"),
])
def test_bad_magnet_config_names_the_field(field, value, message):
    c = _core.ExperimentConfig()
    c.sensor.model = _core.SensorModel.HARMONIC
    setattr(c.sensor.magnet, field, value)
    with pytest.raises(_core.ParameterError, match="^" + message.replace(".", r"\.") + ": "):
        _core.Experiment(c)


def test_bad_table_names_the_field():
    c = _core.ExperimentConfig()
    c.sensor.model = _core.SensorModel.TABLE
    with pytest.raises(_core.ParameterError, match=r"^sensor\.magnet\.table_angle_rad: "):
        _core.Experiment(c)
    angle = np.linspace(0.0, 6.0, 16)
    c.sensor.magnet.table_angle_rad = angle
    c.sensor.magnet.table_bx_t = np.cos(angle)
    c.sensor.magnet.table_by_t = np.sin(angle[:-1])
    with pytest.raises(_core.ParameterError, match=r"^sensor\.magnet\.table_by_t: "):
        _core.Experiment(c)
    with pytest.raises(_core.ParameterError, match=r"^table_bx_t: must be a one-dimensional"):
        c.sensor.magnet.table_bx_t = np.zeros((2, 2))
    c.sensor.model = _core.SensorModel.HARMONIC
    c.sensor.magnet.channels = 1
    c.sensor.magnet.calibration_source = _core.CalibrationSource.FIT
    with pytest.raises(_core.ParameterError, match=r"^sensor\.magnet\.calibration_source: "):
        _core.Experiment(c)
