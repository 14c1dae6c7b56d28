"""Float vs double landing at an uptime over the envelope (issue 30, acceptance: ≤ 0.005° p99 at
t0 = 0, 10³ and 10⁶ s, 200 runs): the default chain of `paper` (CurrentObserver → DriveAwareStop,
mode brake) replayed in double at t0 = 0 and in float at each t0 from the same sensor logs.

  runs:     RUNS moves drawn over the envelope (seeded, deterministic): cruise speed uniform in
            30–400 °/s, distance uniform in 5–720°, direction ± with equal odds, run i on
            simulation.seed = SEED + i; each simulated once in double by the engine
            (predstop.experiments.run, the `predstop run --csv` columns t_s, theta_meas_rad,
            current_meas_a, decoder_flags);
  replay:   bench/uptime_chain (a C++ harness, bench/CMakeLists.txt) runs each log through the
            default chain in the engine's call order with the run's own parameters
            (_core.prepared(config): drive_aware_params, the current observer, the arming speed,
            τ_d), instants built as Time<Scalar>(t0 + k·Ts) in double, the way a drive builds
            them from its counter. Open loop: the logged measurements are the same whatever the
            replayed chain commands.
  compared: per run and t0, the float stop's latched command against double's at t0 = 0:
              Δ landing = ω̂ · (t_fire,float − t_fire,double)  [the shaft brakes from the same
                          trajectory Δt later: where it comes to rest moves by ω·Δt; ω̂ is
                          double's estimate at its latching sample]
              Δ rest    = predicted rest angle float − double  [the stop's own prediction, eq. 12–16]
            and, as a check of the harness, double's replayed fire instant against the engine's
            recorded command instant, and double at each t0 against double at 0.

Writes bench/uptime_envelope.json and the "Uptime envelope" section of bench/RESULTS.md (between its
markers; bench/run.py keeps it when it regenerates the file).

    cmake -S . -B build/cpp -DCMAKE_BUILD_TYPE=Release -DPREDSTOP_BUILD_BENCH=ON
    cmake --build build/cpp --target uptime_chain
    python bench/uptime_envelope.py [--runs 200] [--seed 30] [--chain build/cpp/bench/uptime_chain]
"""

from __future__ import annotations

import argparse
import json
import math
import os
import subprocess
import sys
import tempfile
from pathlib import Path
from typing import Any

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

from predstop import __version__, _core, experiments  # noqa: E402
from predstop.scenario import load_scenario  # noqa: E402
from results_section import write_section  # noqa: E402  (bench/ is the script's directory)

BEGIN = "<!-- uptime:begin (python bench/uptime_envelope.py writes this section) -->"
END = "<!-- uptime:end -->"
UPTIMES = (0.0, 1e3, 1e6)  # t0 [s]
SPEED_DPS = (30.0, 400.0)
TARGET_DEG = (5.0, 720.0)
BOUND_DEG = 0.005  # the acceptance: |Δ landing| p99 at every t0 [deg]
DEG = 180.0 / math.pi
ENGINE_TOLERANCE_S = 1e-9  # double's replayed fire instant vs the engine's (the same loop in double) [s]


def draw(runs: int, seed: int) -> list[dict[str, float]]:
    """The envelope's moves: speed, distance and direction per run (one generator, seeded)."""
    rng = np.random.default_rng(seed)
    moves = []
    for i in range(runs):
        speed, target = rng.uniform(*SPEED_DPS), rng.uniform(*TARGET_DEG)
        sign = 1.0 if rng.random() < 0.5 else -1.0
        moves.append({"speed_dps": sign * speed, "target_deg": sign * target, "seed": seed + i})
    return moves


def numeric_fields(obj: Any) -> dict[str, float]:
    """The parameter struct's numeric fields (bools and ints as numbers)."""
    out = {}
    for name in dir(obj):
        if name.startswith("_"):
            continue
        value = getattr(obj, name)
        if isinstance(value, (bool, int, float)):
            out[name] = float(value)
    return out


def write_run(directory: Path, move: dict[str, float]) -> dict[str, Any]:
    """Simulate one move in double and write its parameters and sensor log for the harness; the
    engine's own command instant for the check."""
    scenario = load_scenario("paper", [f"motion.speed_dps={move['speed_dps']!r}",
                                       f"motion.target_deg={move['target_deg']!r}"], seed=int(move["seed"]))
    config = experiments.build_config(scenario, "predictive", "brake")
    if config.observer_kind != _core.ObserverKind.CURRENT or config.predictor != _core.PredictorKind.DRIVE_MODEL:
        raise SystemExit("paper's chain is no longer CurrentObserver → DriveAwareStop: update the harness")
    c = _core.prepared(config)
    lines = [f"stop.{k} {v!r}" for k, v in numeric_fields(c.predictive).items()]
    lines += [f"drive.{k} {v!r}" for k, v in numeric_fields(c.drive_model).items()]
    lines += [f"observer.{k} {v!r}" for k, v in numeric_fields(c.current_observer).items()]
    lines += [f"horizon {c.prediction_horizon_s!r}", f"average_delay {c.fire_time_average_delay_s!r}",
              f"arm_speed {c.drive.stop_arm_speed_rad_s!r}", f"dead_time {c.drive.dead_time_s!r}"]
    directory.mkdir(parents=True)
    (directory / "params.txt").write_text("\n".join(lines) + "\n")
    result = experiments.run(scenario, "predictive", "brake")
    a = result.arrays
    log = np.column_stack([a["t_s"], a["theta_meas_rad"], a["current_meas_a"], a["decoder_flags"]])
    log.astype("<f8").tofile(directory / "log.bin")
    return {"engine_fire_s": result.summary()["command_time_s"], "samples": len(log)}


def percentiles(values: list[float]) -> dict[str, float]:
    v = np.abs(np.asarray(values, dtype=float))
    return {"p50": float(np.percentile(v, 50)), "p99": float(np.percentile(v, 99)), "max": float(v.max())}


def analyse(moves: list[dict[str, float]], engine: list[dict[str, Any]],
            lines: list[dict[str, Any]]) -> dict[str, Any]:
    by = {(int(Path(r["run"]).name), r["scalar"], r["t0"]): r for r in lines}
    reference = [by[(i, "double", 0.0)] for i in range(len(moves))]
    if any(r["sample"] < 0 for r in reference):
        raise SystemExit("a replayed move did not fire in double")
    engine_gap = [r["fire_s"] - e["engine_fire_s"] for r, e in zip(reference, engine)]
    if max(map(abs, engine_gap)) > ENGINE_TOLERANCE_S:
        raise SystemExit(f"the double replay does not fire where the engine did (max {max(map(abs, engine_gap)):.1e} s): "
                         "the harness no longer follows the engine's chain")
    table = []
    for t0 in UPTIMES:
        landing, rest, double_drift, other_sample, float_moved, worst = [], [], [], 0, 0, (0.0, -1)
        for i, d in enumerate(reference):
            f = by[(i, "float", t0)]
            if f["sample"] < 0 or f["status"] != d["status"]:
                raise SystemExit(f"run {i} at t0 = {t0}: float did not fire as double did")
            dl = d["speed_rad_s"] * (f["fire_s"] - d["fire_s"]) * DEG
            landing.append(dl)
            rest.append((f["rest_rad"] - d["rest_rad"]) * DEG)
            other_sample += f["sample"] != d["sample"]
            f0 = by[(i, "float", UPTIMES[0])]
            float_moved += (f["fire_s"], f["rest_rad"]) != (f0["fire_s"], f0["rest_rad"])
            dd = by[(i, "double", t0)]
            double_drift.append(dd["speed_rad_s"] * (dd["fire_s"] - d["fire_s"]) * DEG)
            if abs(dl) > worst[0]:
                worst = (abs(dl), i)
        row = {"t0_s": t0, "landing_deg": percentiles(landing), "rest_deg": percentiles(rest),
               "double_vs_t0_0_landing_deg": percentiles(double_drift), "other_latching_sample": other_sample,
               "float_differs_from_float_at_first_t0": float_moved,
               "worst_run": {"run": worst[1], **moves[worst[1]]}}
        row["met"] = row["landing_deg"]["p99"] <= BOUND_DEG
        table.append(row)
    return {"rows": table, "double_replay_vs_engine_fire_s": percentiles(engine_gap)}


def render(r: dict[str, Any]) -> str:
    lines = [
        BEGIN,
        "## Uptime envelope (float vs double landing of the default chain at an uptime)",
        "",
        f"Generated by `{r['command']}` on {r['machine']}. {r['runs']} `paper` moves over the envelope "
        f"({SPEED_DPS[0]:.0f}–{SPEED_DPS[1]:.0f} °/s × {TARGET_DEG[0]:.0f}–{TARGET_DEG[1]:.0f}°, both directions, "
        f"seed {r['seed']}), each simulated once in double; its sensor log replayed open loop through "
        "CurrentObserver → DriveAwareStop (mode brake, the engine's call order and parameters) in double at "
        "t₀ = 0 and in float at each t₀, instants `Time<Scalar>(t0 + k·Ts)`. Δ landing = ω̂ · (t_fire,float − "
        "t_fire,double); Δ rest = the predicted rest angles' difference.",
        "",
        "| t₀ [s] | \\|Δ landing\\| p50 [°] | p99 [°] | max [°] | \\|Δ rest\\| p99 [°] | max [°] | "
        f"p99 ≤ {BOUND_DEG}° |",
        "|---|---|---|---|---|---|---|",
    ]
    for row in r["rows"]:
        lnd, rest = row["landing_deg"], row["rest_deg"]
        lines.append(f"| {row['t0_s']:.0e} | {lnd['p50']:.2e} | {lnd['p99']:.2e} | {lnd['max']:.2e} | "
                     f"{rest['p99']:.2e} | {rest['max']:.2e} | {'met' if row['met'] else 'NOT met'} |")
    gap = r["double_replay_vs_engine_fire_s"]
    drift = max(row["double_vs_t0_0_landing_deg"]["max"] for row in r["rows"])
    moved = sum(row["float_differs_from_float_at_first_t0"] for row in r["rows"])
    lines += [
        "",
        f"Checks: double's replayed fire instant vs the engine's recorded one: max {gap['max']:.1e} s; double at "
        f"any t₀ vs double at 0: max {drift:.1e}°; float runs whose fire instant or rest angle differs from "
        f"float's at t₀ = 0: {moved}.",
        END,
        "",
    ]
    return "\n".join(lines)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--runs", type=int, default=200)
    ap.add_argument("--seed", type=int, default=30)
    ap.add_argument("--chain", type=Path, default=ROOT / "build" / "cpp" / "bench" / "uptime_chain",
                    help="the harness binary (cmake --build BUILD --target uptime_chain)")
    ap.add_argument("--no-results", action="store_true", help="print only; write neither file")
    args = ap.parse_args()
    if not args.chain.exists():
        raise SystemExit(f"{args.chain}: not built (cmake -DPREDSTOP_BUILD_BENCH=ON, target uptime_chain)")
    import plant_vs_scipy

    moves = draw(args.runs, args.seed)
    with tempfile.TemporaryDirectory() as tmp:
        dirs = [Path(tmp) / str(i) for i in range(len(moves))]
        engine = [write_run(d, m) for d, m in zip(dirs, moves)]
        out = subprocess.run([str(args.chain), ",".join(repr(t) for t in UPTIMES), *map(str, dirs)],
                             check=True, capture_output=True, text=True).stdout
    lines = [json.loads(line) for line in out.splitlines()]
    command = "python bench/uptime_envelope.py" + (
        "" if (args.runs, args.seed) == (200, 30) else f" --runs {args.runs} --seed {args.seed}")
    result = {
        "command": command,
        "machine": f"{plant_vs_scipy.cpu_model()}, {os.cpu_count()} cores, predstop {__version__}",
        "runs": args.runs, "seed": args.seed, "scenario": "paper", "mode": "brake",
        "uptimes_s": list(UPTIMES), "bound_deg": BOUND_DEG,
        "samples": sum(e["samples"] for e in engine),
        **analyse(moves, engine, lines),
    }
    if not args.no_results:
        (HERE / "uptime_envelope.json").write_text(json.dumps(result, indent=2, sort_keys=True) + "\n")
        write_section(BEGIN, END, render(result))
    print(render(result))


if __name__ == "__main__":
    main()
