"""Whether a move reached its target: the bound of a following error, derived from the move.

A drive reports a *following error* (CiA 402) when the shaft does not follow the commanded motion
within a window. Here the commanded motion is "go to θ_ref and stop there", so a move whose shaft
came to rest outside the target's neighbourhood did not follow, whatever the controller (reactive,
PID, predictive in any mode, MPC): a stall (a load or friction the motor cannot overcome, an inertia
it cannot accelerate) rests short of the target, a brake that cannot stop the inertia rests far past
it. Such a run is not `stopped` but `following_error`.

The neighbourhood is what the commanded move itself lets a stop miss by, from the controller's
belief (the scenario's controller.model_* keys), not from the plant it failed to move:

    d_stop = ω_c·(τ_d + τ_b + Ts) + ω_c²/(2a),   a = (T_b + T_c)/J            (eq. 5, 12–14)

the travel of a *reactive* stop (the least exact one) commanded at the cruise speed ω_c: the
dead time, the brake lag and one sample at ω_c, then the braking distance. A stop may end up to
REACH_MARGIN·d_stop past the target (on `paper`: 3 × 7.3° = 22°; the reactive stop overshoots
7.3°) and up to min(REACH_MARGIN·d_stop, ½·|move|) short of it (a shaft that did not cover half
its move did not follow, however short the move); never less than REACH_FLOOR_DEG either way."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

RAD = math.pi / 180.0
REACH_MARGIN = 3.0  # the neighbourhood in units of d_stop [1]
REACH_FLOOR_DEG = 1.0  # smallest half-width of the neighbourhood [deg]
FOLLOWING_ERROR = "following_error"


def stop_distance_rad(s: Mapping[str, Any], cruise_speed_rad_s: float) -> float:
    """d_stop of the module docstring at |cruise_speed_rad_s| with the controller's belief [rad]."""
    w = abs(cruise_speed_rad_s)
    delay = s["controller.model_dead_time_s"] + s["controller.model_brake_lag_s"] + 1.0 / s["simulation.sample_rate_hz"]
    decel = (s["controller.model_brake_torque_nm"] + s["controller.model_coulomb_torque_nm"]) / s["controller.model_inertia_kgm2"]
    return w * delay + w * w / (2.0 * decel)


def target_band_rad(s: Mapping[str, Any], cruise_speed_rad_s: float, distance_rad: float) -> tuple[float, float]:
    """(short, past): how far short of and past the target a move of `distance_rad` commanded at
    `cruise_speed_rad_s` may come to rest and still count as having reached it [rad]."""
    floor = REACH_FLOOR_DEG * RAD
    past = max(floor, REACH_MARGIN * stop_distance_rad(s, cruise_speed_rad_s))
    short = max(floor, min(past, 0.5 * abs(distance_rad)))
    return short, past


def reached(final_error_rad: float, direction: float, band: tuple[float, float]) -> bool:
    """Whether a shaft at rest `final_error_rad` (angle − target) from the target of a move in
    `direction` (±1) lies within `band` = (short, past) of target_band_rad."""
    along = final_error_rad * (1.0 if direction >= 0.0 else -1.0)  # > 0: past the target
    short, past = band
    return -short <= along <= past
