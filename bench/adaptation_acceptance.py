"""Acceptance numbers of learning across stops (issue: unknown and drifting plants), measured on
move sequences through predstop.experiments, each case over seeded runs:

  mismatch   plant J +30 %, brake torque −25 %, dead time +35 %, load −0.002 N·m, controller model
             nominal; 10 moves; p99 |final error| of moves 6–10 and first move |error|, with and
             without adaptation (and the terminal-correction baseline)
  speeds     the same plant, each move's cruise speed drawn from 60–300 °/s; moves 6–10 p99
  fade       brake torque −2 % per move over 20 moves (nominal model): worst |error| after move 5
  nominal    paper, 10-move sequences over --nominal-runs seeds, adaptation on vs off: p99
             |final error| of moves 6–10 and of all moves (one move alone is the same either way:
             the learner acts only between moves)
  blend      closed-loop landing on the first stop: the mismatch plant, one move, in brake, blend
             and ramp mode: p99 |final error| and the mean stop duration (command → rest and
             move start → rest); blend vs brake on the nominal plant over --nominal-runs seeds

Usage: python bench/adaptation_acceptance.py [--seeds 20] [--nominal-runs 200] [--jobs 2] [--json]
"""

from __future__ import annotations

import argparse
import json
import math
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from predstop import experiments
from predstop.scenario import load_scenario

MISMATCH = ["brake.monitor=off", "plant.inertia_kgm2=6.5e-4", "brake.torque_nm=0.015", "brake.dead_time_s=0.027",
            "load.torque_nm=-0.002"]
SPEEDS = ["motion.speed_random_min_dps=60", "motion.speed_random_max_dps=300"]


def _moves(args: tuple[list[str], int, str | None]) -> list[dict]:
    keys, seed, mode = args
    r = experiments.run(load_scenario("paper", keys, seed=seed), mode=mode)
    return [dict(m) for m in r.moves] if r.moves else [{"move": 1, "final_error_deg": r.metrics.final_error_deg,
                                                        "command_time_s": r.metrics.command_time_s,
                                                        "stop_time_s": r.metrics.stop_time_s}]


def _all(pool: ProcessPoolExecutor, keys: list[str], seeds: range, mode: str | None = None) -> list[list[dict]]:
    return list(pool.map(_moves, [(keys, s, mode) for s in seeds]))


def _mean(values: list[float | None]) -> float:
    if any(v is None or not math.isfinite(v) for v in values):
        return math.inf
    return float(np.mean(values))


def _p99(values: list[float | None]) -> float:
    if any(v is None or not math.isfinite(v) for v in values):
        return math.inf  # a move that did not rest fails the case
    return float(np.percentile(np.abs(values), 99))


def _errors(runs: list[list[dict]], first: int, last: int) -> list[float | None]:
    return [m["final_error_deg"] for run in runs for m in run if first <= m["move"] <= last]


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--seeds", type=int, default=20)
    ap.add_argument("--nominal-runs", type=int, default=200)
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--json", action="store_true")
    a = ap.parse_args()
    seeds = range(1, a.seeds + 1)
    out: dict[str, float] = {}
    with ProcessPoolExecutor(a.jobs) as pool:
        for kind in ("on", "off", "terminal"):
            runs = _all(pool, MISMATCH + ["motion.moves=10", f"controller.adaptation={kind}"], seeds)
            out[f"mismatch_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
            out[f"mismatch_{kind}_first_move_p99_deg"] = _p99(_errors(runs, 1, 1))
        for kind in ("on", "off"):
            runs = _all(pool, MISMATCH + SPEEDS + ["motion.moves=10", f"controller.adaptation={kind}"], seeds)
            out[f"speeds_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
            runs = _all(pool, ["motion.moves=20", "brake.fade_per_move_pct=2", f"controller.adaptation={kind}"], seeds)
            errors = _errors(runs, 6, 20)
            out[f"fade_{kind}_moves6_20_max_deg"] = (max(abs(e) for e in errors)
                                                     if all(e is not None for e in errors) else math.inf)
            out[f"fade_{kind}_moves6_20_p99_deg"] = _p99(errors)
        nominal = range(1, a.nominal_runs + 1)
        for kind in ("on", "off"):
            runs = _all(pool, ["motion.moves=10", f"controller.adaptation={kind}"], nominal)
            out[f"nominal_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
            out[f"nominal_{kind}_all_moves_p99_deg"] = _p99(_errors(runs, 1, 10))
        for mode in ("brake", "blend", "ramp"):
            runs = _all(pool, MISMATCH, seeds, mode)
            out[f"blend_mismatch_{mode}_first_move_p99_deg"] = _p99(_errors(runs, 1, 1))
            starts = [run[0]["stop_time_s"] for run in runs]
            out[f"blend_mismatch_{mode}_start_to_rest_mean_s"] = _mean(starts)
            if mode != "ramp":  # ramp mode issues no brake command
                out[f"blend_mismatch_{mode}_command_to_rest_mean_s"] = _mean(
                    [run[0]["stop_time_s"] - run[0]["command_time_s"] for run in runs])
        out["blend_mismatch_stop_time_ratio_blend_to_brake"] = (
            out["blend_mismatch_blend_command_to_rest_mean_s"] / out["blend_mismatch_brake_command_to_rest_mean_s"])
        for mode in ("brake", "blend"):
            runs = _all(pool, [], nominal, mode)
            out[f"blend_nominal_{mode}_p99_deg"] = _p99(_errors(runs, 1, 1))
            out[f"blend_nominal_{mode}_command_to_rest_mean_s"] = _mean(
                [run[0]["stop_time_s"] - run[0]["command_time_s"] for run in runs])
    if a.json:
        print(json.dumps(out, indent=2, sort_keys=True))
    else:
        for k, v in out.items():
            print(f"{k:<44}{v:10.4f}")


if __name__ == "__main__":
    main()
