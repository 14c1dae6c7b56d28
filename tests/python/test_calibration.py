"""Magnet calibration through the Python API: synthetic distortions, a magpylib field table,
unwrapped decoding, the JSON round trip and typed errors naming the argument."""

import dataclasses
import json
import math

import numpy as np
import pytest

from predstop import ParameterError
from predstop.calibration import MAX_HARMONIC, Calibration, calibrate
from predstop.magnet_field import cylinder_field_table

DEG = math.pi / 180.0


def wrap(x):
    return (np.asarray(x) + np.pi) % (2.0 * np.pi) - np.pi


def distorted(theta, noise=0.0, rng=None, amplitude=0.045):
    """1 % offsets, 2 % gain mismatch, 1° non-orthogonality, 1 % 3rd harmonic, optional noise
    (fraction of the amplitude, per channel)."""
    nx = noise * rng.standard_normal(theta.size) if noise else 0.0
    ny = noise * rng.standard_normal(theta.size) if noise else 0.0
    bx = 0.01 + np.cos(theta) + 0.01 * np.cos(3 * theta) + nx
    by = -0.01 + 1.02 * (np.sin(theta + DEG) - 0.01 * np.sin(3 * theta)) + ny
    return amplitude * bx, amplitude * by


def peak_error(angle, reference, free_zero):
    """max |angle − reference| over a turn; with free_zero about the mean (no absolute zero)."""
    e = wrap(angle - reference)
    if free_zero:
        e = wrap(e - np.angle(np.mean(np.exp(1j * e))))
    return float(np.max(np.abs(e)))


@pytest.fixture(scope="module")
def slow_turn():
    """Two turns at constant speed, 8000 samples at 1 kHz, 0.03 % noise."""
    rng = np.random.default_rng(7)
    time = np.arange(8000) * 1e-3
    theta = 0.4 + 2 * (2 * np.pi) * time / 8.0
    bx, by = distorted(theta, noise=3e-4, rng=rng)
    return bx, by, theta, time


@pytest.mark.parametrize("with_angle, with_time", [(True, False), (False, True), (False, False)])
def test_synthetic_distortions_calibrate_below_0_05_degrees(slow_turn, with_angle, with_time):
    bx, by, theta, time = slow_turn
    cal = calibrate(bx, by, angle=theta if with_angle else None, time=time if with_time else None)
    check = np.linspace(-np.pi, np.pi, 7200, endpoint=False)
    cx, cy = distorted(check)
    raw = peak_error(np.arctan2(cy, cx), check, free_zero=False)
    calibrated = peak_error(cal.decode(cx, cy), check, free_zero=not with_angle)
    print(f"angle={with_angle} time={with_time}: raw atan2 peak error {raw / DEG:.3f} deg, "
          f"calibrated {calibrated / DEG:.4f} deg")
    assert raw > 1.0 * DEG
    assert calibrated <= 0.05 * DEG
    assert cal.gain_ratio == pytest.approx(1.02, abs=2e-3)
    assert cal.phase == pytest.approx(DEG, abs=0.1 * DEG)


def test_magpylib_cylinder_with_radial_offset():
    # 6 mm × 2.5 mm cylinder, 1.2 T diametric, 2 mm air gap, sensor 0.5 mm off the axis.
    angle, bx, by = cylinder_field_table(6.0, 2.5, 1.2, 2.0, 0.5)
    raw = peak_error(np.arctan2(by, bx), angle, free_zero=True)
    with_reference = calibrate(bx, by, angle=angle)
    time_linear = calibrate(np.tile(bx, 2), np.tile(by, 2))  # two turns at constant speed
    calibrated_ref = peak_error(with_reference.decode(bx, by), angle, free_zero=False)
    calibrated_time = peak_error(time_linear.decode(bx, by), angle, free_zero=True)
    field_mt = np.hypot(bx, by) * 1e3
    print(f"magpylib: raw atan2 peak error {raw / DEG:.3f} deg, calibrated "
          f"{calibrated_ref / DEG:.2e} deg (reference), {calibrated_time / DEG:.2e} deg "
          f"(time-linear); |B| {field_mt.min():.1f}-{field_mt.max():.1f} mT")
    assert 0.3 * DEG <= raw <= 0.5 * DEG  # a 0.5 mm misalignment at a 2 mm gap → ≈ 0.4°
    assert calibrated_ref <= 0.05 * DEG
    assert calibrated_time <= 0.05 * DEG


def test_decode_unwraps_both_directions():
    theta = np.concatenate([np.linspace(-3.0, 40.0, 4000), np.linspace(40.0, -25.0, 6000)])
    cal = Calibration(amplitude=0.045)
    angle = cal.decode(0.045 * np.cos(theta), 0.045 * np.sin(theta))
    assert np.max(np.abs(angle - theta)) < 1e-12


def test_decode_holds_the_last_good_angle():
    cal = Calibration(amplitude=0.045)
    theta = np.array([0.5, 0.6, 0.7, 0.8])
    bx, by = 0.045 * np.cos(theta), 0.045 * np.sin(theta)
    bx[2] = by[2] = 0.0  # magnet lost for one sample
    angle = cal.decode(bx, by)
    assert angle[2] == pytest.approx(0.6, abs=1e-12)
    assert angle[3] == pytest.approx(0.8, abs=1e-12)


def test_json_round_trip(slow_turn):
    bx, by, theta, _ = slow_turn
    cal = calibrate(bx, by, angle=theta)
    text = cal.to_json()
    assert set(json.loads(text)) == {f.name for f in dataclasses.fields(Calibration)}
    again = Calibration.from_json(text)
    assert again == cal
    assert len(again.harmonic_cos) == MAX_HARMONIC
    np.testing.assert_array_equal(again.decode(bx, by), cal.decode(bx, by))


def test_bad_input_raises_parameter_error_naming_the_argument(slow_turn):
    bx, by, theta, time = slow_turn
    assert issubclass(ParameterError, ValueError)
    cases = [
        (lambda: calibrate(bx, by[:-1]), "by"),
        (lambda: calibrate(bx, by, angle=theta[:10]), "angle"),
        (lambda: calibrate(bx, by, time=np.where(time > 1, np.nan, time)), "time"),
        (lambda: calibrate(bx.reshape(80, 100), by), "bx"),
        (lambda: calibrate(bx[:10], by[:10]), "bx"),            # fewer samples than unknowns
        (lambda: calibrate(bx[:2000], by[:2000], angle=theta[:2000]), "angle"),  # half a turn
        (lambda: calibrate(bx, np.zeros_like(by)), "bx"),       # one dead channel: no ellipse
        (lambda: calibrate(["a"] * 30, by[:30]), "bx"),
        (lambda: Calibration(gain_ratio=-1.0), "calibration"),
        (lambda: Calibration(amplitude=float("nan")), "amplitude"),
        (lambda: Calibration(harmonic_cos=(0.0,) * 3), "harmonic_cos"),
        (lambda: Calibration.from_json('{"offset_x": 0.0}'), "amplitude"),
        (lambda: Calibration.from_json(Calibration().to_json()[:-1] + ', "gain": 1}'), "gain"),
        (lambda: Calibration.from_json("[1, 2]"), "calibration"),
        (lambda: Calibration(angle_offset="0"), "angle_offset"),  # type: ignore[arg-type]
        (lambda: cylinder_field_table(6.0, 2.5, 1.2, -2.0, 0.5), "air_gap_mm"),
    ]
    for call, name in cases:
        with pytest.raises(ParameterError, match=f"^{name}"):
            call()
