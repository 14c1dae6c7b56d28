"""Brake monitor rates (issue: a brake monitor that does not cry wolf), measured with the CLI's own
sweep so that the numbers are the ones a user gets: over the envelope (`--vary
motion.speed_dps=30:400 --vary motion.target_deg=5:720`, the predictive stop in brake mode),

  healthy   the false suspicion rate (runs whose brake the monitor suspected: the safe reaction
            starts, no fault) and the false confirmed rate (status `brake_fault`);
  30 %      `--set brake.delivered_pct=30`: how many stops were acted upon (suspected) within
            τ_d + τ_b + 20 ms of the fire time (the scenario's nominal τ_d and τ_b), how many
            confirmed, and the latency of each from the fire time (max and p99).

on `paper` (10⁴ stops at 1 kHz, 3000 at 250 Hz) and on `field` (per-stop dead-time, lag and torque
scatter, asymmetry, the magnet path: 10⁴ stops at 1 kHz), and writes bench/brake_monitor_rates.json
and the "Brake monitor" section of bench/RESULTS.md between its markers.

Usage: python bench/brake_monitor_rates.py [--scale 1.0] [--jobs 2] [--only NAME ...]
(--scale 0.01 runs a hundredth of each case's stops, for a quick look.)
"""

from __future__ import annotations

import argparse
import csv
import json
import math
import platform
import subprocess
import sys
import tempfile
import time
from pathlib import Path

from predstop.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_section import write_section  # noqa: E402  (bench/ is the script's directory)

HERE = Path(__file__).resolve().parent
OUT = HERE / "brake_monitor_rates.json"
BEGIN = "<!-- brake-monitor:begin (python bench/brake_monitor_rates.py writes this section) -->"
END = "<!-- brake-monitor:end -->"
ENVELOPE = ["--vary", "motion.speed_dps=30:400", "--vary", "motion.target_deg=5:720"]
WEAK = ["--set", "brake.delivered_pct=30"]
RATE_250 = ["--set", "simulation.sample_rate_hz=250"]
# name, scenario, runs, seed, extra arguments
CASES = [
    ("paper healthy 1 kHz", "paper", 10_000, 31, []),
    ("paper healthy 250 Hz", "paper", 3_000, 21, RATE_250),
    ("paper 30 % brake 1 kHz", "paper", 100, 22, WEAK),
    ("paper 30 % brake 250 Hz", "paper", 100, 23, WEAK + RATE_250),
    ("field healthy 1 kHz", "field", 10_000, 41, []),
    ("field 30 % brake 1 kHz", "field", 100, 42, WEAK),
]


def sweep_rows(scenario: str, runs: int, seed: int, extra: list[str], jobs: int) -> tuple[list[dict], list[str]]:
    """The sweep's CSV rows and the command that made them."""
    with tempfile.TemporaryDirectory() as tmp:
        path = Path(tmp) / "rows.csv"
        cmd = ["predstop", "sweep", "--scenario", scenario, "--runs", str(runs), "--jobs", str(jobs),
               "--seed", str(seed), "--controllers", "predictive", "--mode", "brake", *ENVELOPE, *extra,
               "--csv", str(path)]
        subprocess.run([sys.executable, "-m", "predstop", *cmd[1:]], check=True, capture_output=True, text=True)
        with path.open() as f:
            return list(csv.DictReader(f)), cmd[:-2]


def number(text: str) -> float:
    return float(text) if text not in ("", "None", "nan") else math.nan


def percentile(values: list[float], p: float) -> float | None:
    if not values:
        return None
    v = sorted(values)
    return v[min(len(v) - 1, max(0, math.ceil(p / 100 * len(v)) - 1))]


def ms(v: float | None) -> float | None:
    return None if v is None else round(1e3 * v, 2)


def measure(name: str, scenario: str, runs: int, seed: int, extra: list[str], jobs: int) -> dict:
    s = load_scenario(scenario)
    deadline = s["brake.dead_time_s"] + s["brake.lag_s"] + 0.020  # after the fire time [s]
    start = time.monotonic()
    rows, cmd = sweep_rows(scenario, runs, seed, extra, jobs)
    suspected = confirmed = in_time = 0
    statuses: dict[str, int] = {}
    suspect_latency, fault_latency = [], []
    for r in rows:
        statuses[r["status"]] = statuses.get(r["status"], 0) + 1
        fire = number(r["command_time_s"])
        suspect, fault = number(r["brake_suspect_time_s"]), number(r["brake_fault_time_s"])
        if math.isfinite(suspect):
            suspected += 1
            suspect_latency.append(suspect - fire)
            in_time += suspect - fire <= deadline + 1e-9
        if r["status"] == "brake_fault":
            confirmed += 1
            fault_latency.append(fault - fire)
    return {
        "case": name, "command": " ".join(cmd), "runs": len(rows), "statuses": statuses,
        "suspected": suspected, "confirmed": confirmed, "suspected_in_time": in_time,
        "deadline_ms": round(1e3 * deadline, 3),
        "suspect_latency_ms_max": ms(max(suspect_latency) if suspect_latency else None),
        "suspect_latency_ms_p99": ms(percentile(suspect_latency, 99)),
        "fault_latency_ms_max": ms(max(fault_latency) if fault_latency else None),
        "fault_latency_ms_p99": ms(percentile(fault_latency, 99)),
        "wall_s": round(time.monotonic() - start, 1),
    }


def section(results: list[dict], scale: float, jobs: int) -> str:
    lines = [
        BEGIN,
        "## Brake monitor: suspicion (acting) and confirmed fault (declaring) over the envelope",
        "",
        f"Generated by `python bench/brake_monitor_rates.py --scale {scale:g} --jobs {jobs}`; each row is the "
        "`predstop sweep` command shown (predictive stop, brake mode). Targets: healthy ≤ 1e-4 confirmed "
        "(`brake_fault`) on `paper` and ≤ 1 in 10⁴ on `field`; a 30 % brake suspected (acted upon) in every "
        "stop within τ_d + τ_b + 20 ms of the fire time (τ_d, τ_b the scenario's nominal values). A suspicion "
        "is no fault: the run stays `stopped`.",
        "",
        "| case | runs | suspected | within τ_d + τ_b + 20 ms | confirmed `brake_fault` | suspicion latency max / p99 [ms] | "
        "fault latency max / p99 [ms] |",
        "|---|---|---|---|---|---|---|",
    ]
    for r in results:
        lines.append(
            f"| {r['case']} | {r['runs']} | {r['suspected']} ({r['suspected'] / r['runs']:.2%}) | "
            f"{r['suspected_in_time']} | {r['confirmed']} ({r['confirmed'] / r['runs']:.1e}) | "
            f"{r['suspect_latency_ms_max']} / {r['suspect_latency_ms_p99']} | "
            f"{r['fault_latency_ms_max']} / {r['fault_latency_ms_p99']} |")
    lines += ["", "Commands:", ""] + [f"- {r['case']}: `{r['command']}`" for r in results] + [END]
    return "\n".join(lines) + "\n"


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--scale", type=float, default=1.0, help="share of each case's stops to run")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--only", nargs="*", help="run only the cases whose name contains one of these")
    a = ap.parse_args()
    cases = [c for c in CASES if not a.only or any(o in c[0] for o in a.only)]
    results = []
    for name, scenario, runs, seed, extra in cases:
        r = measure(name, scenario, max(1, round(runs * a.scale)), seed, extra, a.jobs)
        print(json.dumps(r), flush=True)
        results.append(r)
    if a.scale == 1.0 and not a.only:
        OUT.write_text(json.dumps({"machine": f"{platform.processor() or platform.machine()}, "
                                              f"{subprocess.os.cpu_count()} cores",
                                   "command": f"python bench/brake_monitor_rates.py --jobs {a.jobs}",
                                   "cases": results}, indent=2) + "\n")
        write_section(BEGIN, END, section(results, a.scale, a.jobs))


if __name__ == "__main__":
    main()
