"""Magnet sensor calibration (eq. 11): fit, decode, save and load.

``calibrate(bx, by)`` fits the sensor model of one slow turn — a Heydemann ellipse (offsets, gain
ratio, non-orthogonality), then a Fourier table (k <= 8) of the remaining angle error against a
reference angle or, without one, against a constant-speed (time-linear) angle. The fit and the
decoding run in the compiled core; this module validates the arguments and carries the result.
"""

from __future__ import annotations

import dataclasses
import json
import math
import numbers

import numpy as np
import numpy.typing as npt

from predstop import _core
from predstop.errors import ParameterError

MAX_HARMONIC: int = _core.MAX_HARMONIC

_FLOAT_FIELDS = ("offset_x", "offset_y", "amplitude", "gain_ratio", "phase", "angle_offset")
_TABLE_FIELDS = ("harmonic_cos", "harmonic_sin")


def _zeros() -> tuple[float, ...]:
    return (0.0,) * MAX_HARMONIC


@dataclasses.dataclass(frozen=True)
class Calibration:
    """Sensor model: bx = offset_x + A·cos θe, by = offset_y + gain_ratio·A·sin(θe + phase),
    shaft angle θ = θe − angle_offset − Σ_k (harmonic_cos[k−1]·cos kθe + harmonic_sin[k−1]·sin kθe).

    Offsets and amplitude are in the unit of the field samples, angles in radians. A time-linear
    fit leaves angle_offset = 0: its zero is the shaft's electrical zero.
    """

    offset_x: float = 0.0
    offset_y: float = 0.0
    amplitude: float = 1.0
    gain_ratio: float = 1.0
    phase: float = 0.0
    angle_offset: float = 0.0
    harmonic_cos: tuple[float, ...] = dataclasses.field(default_factory=_zeros)
    harmonic_sin: tuple[float, ...] = dataclasses.field(default_factory=_zeros)

    def __post_init__(self) -> None:
        for name in _FLOAT_FIELDS:
            object.__setattr__(self, name, _as_float(getattr(self, name), name))
        for name in _TABLE_FIELDS:
            object.__setattr__(self, name, _as_table(getattr(self, name), name))
        status = _core.validate_calibration(self._to_core())
        if status != _core.Status.OK:
            raise ParameterError(_core.status_message(status))

    def _to_core(self) -> _core.MagnetCalibration:
        c = _core.MagnetCalibration()
        for name in _FLOAT_FIELDS + _TABLE_FIELDS:
            setattr(c, name, getattr(self, name))
        return c

    @classmethod
    def _from_core(cls, c: _core.MagnetCalibration) -> Calibration:
        return cls(**{name: getattr(c, name) for name in _FLOAT_FIELDS + _TABLE_FIELDS})

    def decode(self, bx: npt.ArrayLike, by: npt.ArrayLike) -> np.ndarray:
        """Shaft angle [rad], unwrapped across ±π, of the field samples (bx, by).

        A sample outside the field band (magnet lost or too close) or non-finite repeats the
        last good angle, as the real-time decoder does.
        """
        x, y = _vectors(bx=bx, by=by)
        params = _core.MagnetDecoderParams()
        params.calibration = self._to_core()
        angle, _flags = _core.MagnetDecoder(params).decode_many(x, y)
        return angle

    def decode_with_flags(self, bx: npt.ArrayLike, by: npt.ArrayLike) -> tuple[np.ndarray, np.ndarray]:
        """(angle [rad], flags) of the field samples: the decoder's DecoderFlag bits per sample
        (0 = good) and the angle of each good sample, NaN for a flagged one (the real-time
        decoder would repeat its last good angle there). Non-finite samples are allowed: they are
        flagged NON_FINITE."""
        x, y = _vectors(finite=False, bx=bx, by=by)
        params = _core.MagnetDecoderParams()
        params.calibration = self._to_core()
        angle, flags = _core.MagnetDecoder(params).decode_many(x, y)
        angle = np.where(flags == 0, angle, np.nan)
        return angle, np.asarray(flags)

    def to_json(self) -> str:
        """The calibration as a JSON object (round trip with ``from_json``)."""
        return json.dumps(dataclasses.asdict(self), indent=2)

    @classmethod
    def from_json(cls, text: str) -> Calibration:
        """Parse ``to_json`` output; unknown or missing keys raise ParameterError naming them."""
        try:
            data = json.loads(text)
        except json.JSONDecodeError as exc:
            raise ParameterError(f"calibration JSON: {exc}") from None
        if not isinstance(data, dict):
            raise ParameterError("calibration JSON: must be an object")
        names = {f.name for f in dataclasses.fields(cls)}
        unknown = sorted(set(data) - names)
        missing = sorted(names - set(data))
        if unknown:
            raise ParameterError(f"{unknown[0]}: unknown calibration key")
        if missing:
            raise ParameterError(f"{missing[0]}: missing from the calibration JSON")
        return cls(**data)


def calibrate(
    bx: npt.ArrayLike,
    by: npt.ArrayLike,
    angle: npt.ArrayLike | None = None,
    time: npt.ArrayLike | None = None,
) -> Calibration:
    """Fit a Calibration from one slow turn (at least one full turn; two are better without a
    reference angle).

    bx, by: the two field channels (by leads bx by about +90°). angle: reference shaft angle
    [rad], optional. time: sample instants [s], optional; without a reference angle the shaft is
    assumed to turn at near-constant speed, and without times the samples are taken as evenly
    spaced.
    """
    arrays = _vectors(bx=bx, by=by, angle=angle, time=time)
    fit = _core.calibrate(*arrays)
    if fit.status != _core.Status.OK:
        # The core names its input "samples"; name the Python argument instead.
        incomplete = fit.status == _core.Status.INCOMPLETE_TURN
        blame = "angle" if angle is not None and incomplete else "bx"
        reason = _core.status_message(fit.status).removeprefix("samples: ")
        raise ParameterError(f"{blame}: {reason}")
    return Calibration._from_core(fit.calibration)


def _vectors(finite: bool = True, **arrays: npt.ArrayLike | None) -> list[np.ndarray | None]:
    """The named arguments as 1-D float arrays of the first one's length (None passes), finite
    unless finite=False."""
    out: list[np.ndarray | None] = []
    length = None
    first = next(iter(arrays))
    for name, value in arrays.items():
        if value is None:
            out.append(None)
            continue
        try:
            a = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            raise ParameterError(f"{name}: must be an array of numbers") from None
        if a.ndim != 1:
            raise ParameterError(f"{name}: must be one-dimensional, got shape {a.shape}")
        if length is None:
            length = a.size
        elif a.size != length:
            raise ParameterError(f"{name}: length {a.size} differs from {first} ({length})")
        if finite and not np.all(np.isfinite(a)):
            raise ParameterError(f"{name}: must be finite (NaN or Inf found)")
        out.append(np.ascontiguousarray(a))
    return out


def _as_float(value: object, name: str) -> float:
    if isinstance(value, bool) or not isinstance(value, numbers.Real) or not math.isfinite(value):
        raise ParameterError(f"{name}: must be a finite number, got {value!r}")
    return float(value)


def _as_table(value: object, name: str) -> tuple[float, ...]:
    if isinstance(value, (str, bytes)) or not hasattr(value, "__len__"):
        raise ParameterError(f"{name}: must be a sequence of {MAX_HARMONIC} numbers")
    items = list(value)  # type: ignore[call-overload]
    if len(items) != MAX_HARMONIC:
        raise ParameterError(f"{name}: must be a sequence of {MAX_HARMONIC} numbers")
    return tuple(_as_float(v, f"{name}[{k}]") for k, v in enumerate(items))


__all__ = ["MAX_HARMONIC", "Calibration", "calibrate"]
