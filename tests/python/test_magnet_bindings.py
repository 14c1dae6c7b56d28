"""Bindings of the magnet decoder and the speed observers: vectorized loops in C++, health flags,
configure errors naming the field."""

import math

import numpy as np
import pytest

from predstop import ParameterError, _core


def test_decode_many_flags_and_holds():
    p = _core.MagnetDecoderParams()
    p.calibration.amplitude = 0.045
    dec = _core.MagnetDecoder(p)
    theta = np.array([0.1, 0.2, 0.3, 0.4, 0.5])
    bx, by = 0.045 * np.cos(theta), 0.045 * np.sin(theta)
    bx[1], by[1] = 0.0, 0.0  # magnet lost
    bx[3] = np.nan
    angle, flags = dec.decode_many(bx, by)
    assert flags[1] & int(_core.DecoderFlag.FIELD_LOW)
    assert flags[3] & int(_core.DecoderFlag.NON_FINITE)
    assert flags[[0, 2, 4]].tolist() == [0, 0, 0]
    np.testing.assert_allclose(angle, [0.1, 0.1, 0.3, 0.3, 0.5], atol=1e-12)
    with pytest.raises(ParameterError, match="^by: length 4 differs from bx"):
        dec.decode_many(bx, by[:4])


def test_single_channel_decode_needs_bx_only():
    p = _core.MagnetDecoderParams()
    p.mode = _core.DecoderMode.SINGLE_CHANNEL
    p.calibration.amplitude = 0.045
    p.single_channel_phase = 0.2
    theta = np.linspace(-1.0, 1.0, 101)
    angle, flags = _core.MagnetDecoder(p).decode_many(0.045 * np.sin(theta + 0.2))
    assert not flags.any()
    np.testing.assert_allclose(angle, theta, atol=1e-12)
    reading = _core.MagnetDecoder(p).decode(0.045)  # at the fold of the sine
    assert reading.has(_core.DecoderFlag.OUT_OF_RANGE)


@pytest.mark.parametrize("kind", ["tracking", "kalman"])
def test_observers_track_a_ramp(kind):
    if kind == "tracking":
        p = _core.TrackingObserverParams()
        p.bandwidth, p.acceleration_filter_time = 50.0, 0.08
        obs = _core.TrackingObserver(p)
    else:
        p = _core.KalmanObserverParams()
        p.process_noise, p.measurement_noise = 10.0, (0.05 * math.pi / 180) ** 2
        obs = _core.KalmanObserver(p)
    t = np.arange(3000) * 1e-3
    angle, speed, acceleration = obs.update_many(t, 0.5 * 100.0 * t**2)
    assert speed[-1] == pytest.approx(100.0 * t[-1], abs=1e-3)
    assert acceleration[-1] == pytest.approx(100.0, abs=1e-2)
    assert angle[-1] == pytest.approx(50.0 * t[-1] ** 2, abs=1e-5)


def test_configure_errors_name_the_field():
    k = _core.KalmanObserverParams()
    k.process_noise = -1.0
    with pytest.raises(ParameterError, match=r"^KalmanObserverParams\.process_noise"):
        _core.KalmanObserver(k)
    t = _core.TrackingObserverParams()
    t.bandwidth = 1e4
    with pytest.raises(ParameterError, match=r"^TrackingObserverParams\.bandwidth"):
        _core.TrackingObserver(t)
    t = _core.TrackingObserverParams()
    t.max_consecutive_outliers = 0  # its own field, not the outlier gate's
    with pytest.raises(ParameterError, match=r"^TrackingObserverParams\.max_consecutive_outliers: must be >= 1"):
        _core.TrackingObserver(t)
    t = _core.TrackingObserverParams()
    t.outlier_gate = -1.0
    with pytest.raises(ParameterError, match=r"^TrackingObserverParams\.outlier_gate: must be finite and >= 0"):
        _core.TrackingObserver(t)
    d = _core.MagnetDecoderParams()
    d.field_high = 0.5
    with pytest.raises(ParameterError, match=r"^MagnetDecoderParams\.field_low"):
        _core.MagnetDecoder(d)
    assert _core.KalmanObserver(_core.KalmanObserverParams()).covariance.shape == (3, 3)
