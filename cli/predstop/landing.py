"""The landing a move's stop made and its verdict against `controller.tolerance_deg`.

The engine (Experiment::choose_landing) reports per move the landing (none, brake, blend,
creep), the brake alone's predicted σ at the command, the trim's own σ_t where the drive may trim,
and whether the landing's predicted 99 % band (TOLERANCE_BAND_Z·σ) fits the tolerance. Mode auto
on a drive that can trim creeps instead where the trim's band does not fit and a creep's does. This module turns that into the results' fields:

- ``landing``: "brake", "blend" (brake + the motor's trim), "creep" (the brake from a creep
  approach, creep_approach.hpp), None for a controller without a predictive stop (reactive, PID,
  MPC, ramp);
- ``landing_reason``: one line, with the band that decided it;
- ``tolerance_met``: with a tolerance, true when the move came to rest within ±tolerance_deg and
  its landing was predicted to fit it (a landing the prediction could not promise is never "met",
  even when it happened to land inside); None without a tolerance;
- ``creep_speed_dps``: the creep speed the move's stop dropped to [deg/s] (0: no creep, or its drop
  did not begin), ``creep_settled``: whether its brake fired from the settled creep (None without
  a creep).
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

from predstop import _core

Z = float(_core.TOLERANCE_BAND_Z)  # 99 % two-sided normal quantile
DEG = 180.0 / math.pi


def _name(kind: Any) -> str | None:
    return None if kind == _core.LandingKind.NONE else kind.name.lower()


def landing_fields(move: Mapping[str, Any], mode: str, tolerance_deg: float,
                   final_error_deg: float | None, at_rest: bool) -> dict[str, Any]:
    """landing, landing_reason and tolerance_met of one engine move dict (Experiment.run()'s
    ``moves`` entries), its final error [deg] (None: not at rest) and the run's mode."""
    landing = _name(move["landing"])
    creep = float(move["creep_speed_rad_s"]) * DEG
    brake_band = Z * float(move["brake_landing_std_rad"]) * DEG  # the brake alone's 99 % band [deg]
    tolerance = tolerance_deg > 0.0
    fits = bool(move["landing_fits"])
    band = f"±{brake_band:.3g}°" if math.isfinite(brake_band) else "none (no prediction)"
    trim_band = Z * float(move["trim_landing_std_rad"]) * DEG  # the trim's own 99 % band [deg]
    if landing is None:
        reason = None
    elif mode != "auto":
        reason = f"mode {mode}" + (f", creep {creep:.3g}°/s" if landing == "creep" else "")
    elif landing == "brake":  # chosen because it fits, or because a planned creep never began
        verdict = "fits" if fits else "does not fit"
        reason = f"the brake alone's 99 % band {band} {verdict} ±{tolerance_deg:g}°"
    elif landing == "creep":
        why = (f"the trim's 99 % band ±{trim_band:.3g}° exceeds ±{tolerance_deg:g}°"
               if math.isfinite(trim_band) else "no trim")
        reason = (f"{why}: creep at {creep:.3g}°/s, where the brake's 99 % band is {band} "
                  f"(±{tolerance_deg:g}° asked)")
    else:
        reason = (f"the brake alone's 99 % band {band} exceeds ±{tolerance_deg:g}°: brake + trim "
                  f"(its 99 % band ±{trim_band:.3g}°)")
    if landing is not None and tolerance and not fits:
        reason = (f"{reason}; no landing is predicted to fit ±{tolerance_deg:g}°: best effort" if mode == "auto"
                  else f"{reason}; its 99 % band is not predicted to fit ±{tolerance_deg:g}°")
    met = None
    if tolerance:
        inside = at_rest and final_error_deg is not None and abs(final_error_deg) <= tolerance_deg
        met = bool(inside and (landing is None or fits))
    return {"landing": landing, "landing_reason": reason, "tolerance_met": met, "creep_speed_dps": creep,
            "creep_settled": bool(move["creep_settled"]) if creep > 0.0 else None}


def tolerance_warning(moves: Sequence[Mapping[str, Any]], tolerance_deg: float) -> str | None:
    """One warning line when a move's predictive landing was not predicted to fit the tolerance
    (engine move dicts, as landing_fields() reads them), else None."""
    if not tolerance_deg > 0.0:
        return None
    unfit = sum(1 for m in moves if _name(m["landing"]) is not None and not m["landing_fits"])
    if not unfit:
        return None
    return (f"warning: controller.tolerance_deg ±{tolerance_deg:g}° is below what this drive is predicted "
            f"to land within on {unfit} of {len(moves)} move(s): landed as well as possible, "
            "tolerance_met false")


__all__ = ["Z", "landing_fields", "tolerance_warning"]
