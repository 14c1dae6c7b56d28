"""The source paper's headline claims next to predstop's measured values, pass/fail each:

C1  reactive stop overshoots 6–8°                      (median over the seeded runs)
C2  the predictive stop cuts the overshoot by >= 85 %  (mean overshoot, predictive vs reactive)
C3  final accuracy better than ±0.5°                   (worst |final error| of the predictive stop)
C4  speed tracks the reference ramp within 3–5 %       (ramp mode, mean tracking error; lower is better)
"""

from __future__ import annotations

import math
from array import array
from collections.abc import Sequence
from dataclasses import asdict, dataclass
from typing import Any

import numpy as np

from predstop.scenario import Scenario
from predstop.sweep import run_sweep


@dataclass(frozen=True)
class Claim:
    id: str
    claim: str
    paper: str
    measured: float
    unit: str
    passed: bool

    def as_dict(self) -> dict[str, Any]:
        return asdict(self)


def _columns(scenario: Scenario, runs: int, jobs: int, controllers: Sequence[str], mode: str,
             keys: Sequence[str]) -> dict[tuple[str, str], np.ndarray]:
    """(controller, key) → that metric over the runs (None, e.g. the final error of a run that did
    not stop, → NaN), streamed: no rows are kept."""
    cols = {(c, k): array("d") for c in controllers for k in keys}

    def keep(rows: Sequence[dict[str, Any]]) -> None:
        for r in rows:
            for k in keys:
                cols[(r["controller"], k)].append(math.nan if r[k] is None else float(r[k]))

    run_sweep(scenario, runs=runs, jobs=jobs, controllers=controllers, mode=mode, on_rows=keep, keep_rows=False)
    return {key: np.frombuffer(values, dtype=float) for key, values in cols.items()}


def reproduce(scenario: Scenario, runs: int = 20, jobs: int = 1) -> list[Claim]:
    """Measure C1–C4 on `scenario` over `runs` seeded runs. A run that did not stop has no final
    error (NaN), so C3 fails unless every predictive run stopped."""
    brake = _columns(scenario, runs, jobs, ("reactive", "predictive"), "brake", ("overshoot_deg", "final_error_deg"))
    ramp = _columns(scenario, runs, jobs, ("predictive",), "ramp", ("speed_tracking_error_pct",))
    reactive_over = brake[("reactive", "overshoot_deg")]
    predictive_over = brake[("predictive", "overshoot_deg")]
    predictive_err = brake[("predictive", "final_error_deg")]
    tracking = ramp[("predictive", "speed_tracking_error_pct")]
    c1 = float(np.median(reactive_over))
    c2 = 100.0 * (1.0 - float(np.mean(predictive_over)) / float(np.mean(reactive_over)))
    c3 = float(np.max(np.abs(predictive_err)))
    c4 = float(np.mean(tracking))
    return [
        Claim("C1", "reactive overshoot", "6–8°", c1, "deg", 6.0 <= c1 <= 8.0),
        Claim("C2", "overshoot reduction, predictive vs reactive", ">= 85 %", c2, "%", c2 >= 85.0),
        Claim("C3", "predictive final accuracy", "better than ±0.5°", c3, "deg", c3 < 0.5),
        Claim("C4", "speed tracking error in ramp mode", "3–5 % or better", c4, "%", bool(np.isfinite(c4) and c4 <= 5.0)),
    ]


def format_claims(claims: Sequence[Claim], scenario: str, runs: int) -> str:
    lines = [f"paper claims vs predstop on {scenario!r} ({runs} seeded runs)",
             f"{'':4}{'claim':<46}{'paper':>18}{'predstop':>12}  result"]
    for c in claims:
        lines.append(f"{c.id:<4}{c.claim:<46}{c.paper:>18}{c.measured:>9.3f} {c.unit:<3} {'PASS' if c.passed else 'FAIL'}")
    return "\n".join(lines)
