"""Envelope map — "where is my drive exact?": a grid of cruise speeds × move distances, several
seeded runs per cell, and per cell and controller the p99 of |final error| and of the overshoot
over the runs that came to rest (runs still moving at the end are counted, never averaged in)."""

from __future__ import annotations

import math
from collections.abc import Callable, Iterable, Sequence
from concurrent.futures import ProcessPoolExecutor
from typing import Any

import numpy as np

from predstop import experiments
from predstop.errors import ScenarioError
from predstop.scenario import Scenario, validate

SPEED_KEY = "motion.speed_dps"
TARGET_KEY = "motion.target_deg"


def parse_axis(text: str, name: str) -> list[float]:
    """``LO:HI:N`` → N values evenly spaced from LO to HI (N = 1 gives LO)."""
    parts = text.split(":")
    if len(parts) != 3:
        raise ScenarioError(name, f"expected LO:HI:N, got {text!r}")
    try:
        lo, hi, count = float(parts[0]), float(parts[1]), int(parts[2])
    except ValueError:
        raise ScenarioError(name, f"expected LO:HI:N with numbers and an integer N, got {text!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi)) or not 1 <= count <= 100:
        raise ScenarioError(name, f"{text!r}: LO and HI must be finite and 1 <= N <= 100")
    return [float(v) for v in np.linspace(lo, hi, count)]


def cell_scenario(scenario: Scenario, speed_dps: float, target_deg: float, seed: int) -> Scenario:
    """The scenario of one run of a cell, validated (ScenarioError names the key)."""
    values = dict(scenario.values)
    values[SPEED_KEY] = speed_dps
    values[TARGET_KEY] = target_deg
    values["simulation.seed"] = seed
    return validate(scenario.name, values)


def cell_summaries(scenario: Scenario, speed_dps: float, target_deg: float, seeds: int, controller: str,
                   mode: str | None = None) -> list[dict[str, Any]]:
    """The run summaries of one cell and controller: run k on seed simulation.seed + k."""
    base = int(scenario["simulation.seed"])
    return [experiments.run(cell_scenario(scenario, speed_dps, target_deg, base + k), controller, mode).summary()
            for k in range(seeds)]


def cell_row(controller: str, speed_dps: float, target_deg: float,
             summaries: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """One cell's row from its run summaries: p99 (and max) of |final error| and p99 overshoot over
    the runs at rest, their mean cycle time (move start → at rest), and how many were not."""
    errors, overshoots, cycles, not_stopped = [], [], [], 0
    for summary in summaries:
        if summary.get("at_rest") and summary["final_error_deg"] is not None:
            errors.append(abs(summary["final_error_deg"]))
            overshoots.append(summary["overshoot_deg"])
            if summary.get("cycle_time_s") is not None:
                cycles.append(summary["cycle_time_s"])
        else:
            not_stopped += 1
    return {
        "controller": controller,
        "speed_dps": speed_dps,
        "target_deg": target_deg,
        "runs": len(summaries),
        "not_stopped": not_stopped,
        "abs_final_error_deg_p99": float(np.percentile(errors, 99)) if errors else None,
        "abs_final_error_deg_max": float(max(errors)) if errors else None,
        "overshoot_deg_p99": float(np.percentile(overshoots, 99)) if overshoots else None,
        "cycle_time_s_mean": float(np.mean(cycles)) if cycles else None,
    }


def _cell(args: tuple[Scenario, float, float, int, Sequence[str], str | None]) -> list[dict[str, Any]]:
    scenario, speed, target, seeds, controllers, mode = args
    return [cell_row(c, speed, target, cell_summaries(scenario, speed, target, seeds, c, mode)) for c in controllers]


def run_envelope(scenario: Scenario, speeds: Iterable[float], targets: Iterable[float], seeds: int = 5,
                 controllers: Sequence[str] = ("predictive",), mode: str | None = None, jobs: int = 1,
                 progress: Callable[[int], None] | None = None) -> list[dict[str, Any]]:
    """One row per (speed, target, controller), ordered by speed, then target, then controller.
    Run k of every cell uses seed simulation.seed + k, so results do not depend on `jobs`."""
    cells = [(scenario, float(v), float(d), seeds, tuple(controllers), mode) for v in speeds for d in targets]
    for _, speed, target, *_ in cells:  # every cell must be a valid scenario, checked before any work
        cell_scenario(scenario, speed, target, int(scenario["simulation.seed"]))
    rows: list[dict[str, Any]] = []
    if jobs <= 1:
        results: Iterable[list[dict[str, Any]]] = map(_cell, cells)
        for cell_rows in results:
            rows.extend(cell_rows)
            if progress:
                progress(1)
        return rows
    with ProcessPoolExecutor(max_workers=jobs) as pool:
        for cell_rows in pool.map(_cell, cells):
            rows.extend(cell_rows)
            if progress:
                progress(1)
    return rows


def worst(rows: Sequence[dict[str, Any]], controller: str) -> dict[str, Any]:
    """Largest p99s over the grid of one controller and the cells with runs not at rest."""
    own = [r for r in rows if r["controller"] == controller]
    err = [r["abs_final_error_deg_p99"] for r in own if r["abs_final_error_deg_p99"] is not None]
    over = [r["overshoot_deg_p99"] for r in own if r["overshoot_deg_p99"] is not None]
    return {"controller": controller, "cells": len(own),
            "cells_with_runs_not_stopped": sum(1 for r in own if r["not_stopped"]),
            "worst_abs_final_error_deg_p99": max(err) if err else None,
            "worst_overshoot_deg_p99": max(over) if over else None}


def format_envelope(rows: Sequence[dict[str, Any]], controllers: Sequence[str]) -> str:
    """Text map per controller: rows are speeds, columns targets, cells p99 |final error| [deg]."""
    lines = []
    for controller in controllers:
        own = [r for r in rows if r["controller"] == controller]
        targets = sorted({r["target_deg"] for r in own})
        speeds = sorted({r["speed_dps"] for r in own}, key=abs)
        lines.append(f"{controller}: p99 |final error| [deg] (speed [deg/s] x target [deg]; '-': not at rest)")
        lines.append(f"{'':>9} " + " ".join(f"{t:>9.1f}" for t in targets))
        table = {(r["speed_dps"], r["target_deg"]): r for r in own}
        for v in speeds:
            cells = []
            for t in targets:
                r = table[(v, t)]
                value = r["abs_final_error_deg_p99"]
                cells.append(f"{'-':>9}" if value is None or r["not_stopped"] else f"{value:>9.4f}")
            lines.append(f"{v:>9.1f} " + " ".join(cells))
        w = worst(rows, controller)
        lines.append(f"worst p99 |final error| {w['worst_abs_final_error_deg_p99']} deg, worst p99 overshoot "
                     f"{w['worst_overshoot_deg_p99']} deg, cells with runs not at rest: "
                     f"{w['cells_with_runs_not_stopped']}")
        lines.append("")
    return "\n".join(lines).rstrip() + "\n"
