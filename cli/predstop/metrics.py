"""Stop metrics of one trajectory. Definitions (also in docs/predictors.md, Metrics):

- overshoot: largest excursion past the target in the direction of motion, >= 0 [deg];
- final error: signed final angle − target once at rest [deg]; NaN when the shaft is not at rest at
  the end (|ω| below rest_speed_dps over the last rest_window_s of the run), since the angle of a
  moving shaft is no final result;
- settle time: from the start until the angle enters and stays within ±settle_band_deg of the
  target with |ω| below rest_speed_dps [s];
- command time: instant the stop (brake or ramp) command was issued [s];
- stop time: first instant after the command from which |ω| stays below rest_speed_dps [s];
- cycle time: from the move's start until the shaft is at rest for good (the engine's start of the
  final rest, |ω| <= 1e-3 rad/s = 0.057 °/s), for every controller: what the landing costs in
  time [s]; NaN when it did not come to rest;
- speed tracking error (ramp mode): mean |ω − ω_ref| / ω_c over the ramp, in percent, where ω_c
  is the speed at the ramp start.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

SETTLE_BAND_DEG = 0.5  # ±band around the target that counts as "on target" [deg]
REST_SPEED_DPS = 1.0  # |ω| below which the shaft counts as at rest [deg/s]


@dataclass(frozen=True)
class StopMetrics:
    """Scalar metrics of one stop; NaN where a metric does not apply."""

    overshoot_deg: float
    final_error_deg: float
    settle_time_s: float
    command_time_s: float
    stop_time_s: float
    speed_tracking_error_pct: float
    at_rest: bool
    cycle_time_s: float = math.nan

    def as_dict(self) -> dict[str, float | bool | None]:
        """Plain dict with NaN replaced by None (JSON null)."""
        return {k: (None if isinstance(v, float) and math.isnan(v) else v) for k, v in asdict(self).items()}


def _stays_from(mask: np.ndarray) -> int | None:
    """First index from which `mask` holds until the end, or None."""
    if mask.size == 0 or not mask[-1]:
        return None
    failing = np.flatnonzero(~mask)
    return 0 if failing.size == 0 else int(failing[-1]) + 1


def compute_metrics(
    time_s: np.ndarray,
    angle_rad: np.ndarray,
    speed_rad_s: np.ndarray,
    target_rad: float,
    overshoot_rad: float,
    command_time_s: float = math.nan,
    speed_reference_rad_s: np.ndarray | None = None,
    ramp_mask: np.ndarray | None = None,
    settle_band_deg: float = SETTLE_BAND_DEG,
    rest_speed_dps: float = REST_SPEED_DPS,
    rest_window_s: float = 0.0,
    cycle_time_s: float = math.nan,
) -> StopMetrics:
    """Metrics of a trajectory sampled at `time_s` (true plant angle and speed). The overshoot and
    the cycle time are the engine's (Result.overshoot_rad, MoveResult.stop_time_s; same definitions
    as above), not computed a second time."""
    t = np.asarray(time_s, dtype=float)
    theta = np.asarray(angle_rad, dtype=float)
    omega = np.asarray(speed_rad_s, dtype=float)
    if not (t.shape == theta.shape == omega.shape) or t.size == 0:
        raise ValueError("time_s, angle_rad, speed_rad_s: must be non-empty arrays of equal length")
    rest_speed = math.radians(rest_speed_dps)
    resting = np.abs(omega) < rest_speed
    # At rest: |ω| below the rest speed at every sample of the last rest_window_s (at least the last).
    window = t >= t[-1] - max(rest_window_s, 0.0)
    at_rest = bool(np.all(resting[window]))
    final_error = math.degrees(theta[-1] - target_rad) if at_rest else math.nan

    on_target = (np.abs(theta - target_rad) <= math.radians(settle_band_deg)) & resting
    i_settle = _stays_from(on_target)
    settle_time = float(t[i_settle]) if i_settle is not None else math.nan

    stop_time = math.nan
    if math.isfinite(command_time_s):
        after = t >= command_time_s
        i_rest = _stays_from(resting | ~after)
        if i_rest is not None:
            stop_time = float(t[max(i_rest, int(np.argmax(after)))])

    tracking = math.nan
    if speed_reference_rad_s is not None and ramp_mask is not None and np.any(ramp_mask):
        ref = np.asarray(speed_reference_rad_s, dtype=float)[ramp_mask]
        w = omega[ramp_mask]
        w_c = abs(w[0])  # the shaft's speed at the ramp start
        if w_c > 0:
            tracking = 100.0 * float(np.mean(np.abs(w - ref))) / w_c

    return StopMetrics(
        overshoot_deg=math.degrees(overshoot_rad),
        final_error_deg=final_error,
        settle_time_s=settle_time,
        command_time_s=float(command_time_s),
        stop_time_s=stop_time,
        speed_tracking_error_pct=tracking,
        at_rest=at_rest,
        cycle_time_s=float(cycle_time_s) if at_rest else math.nan,
    )
