"""Creep approach on `field`, brake mode: p99 |final error| and the time a landing costs, for
creep speeds side by side on the same drawn cases (speeds × targets × both directions × seeds,
the envelope's cells: predstop.envelope.cell_scenario), at 1 kHz and 250 Hz.

    PYTHONPATH=cli python bench/creep_landing.py [--speeds 30:400:4] [--targets 5:720:4]
        [--seeds 3] [--creeps 0,10,20,40] [--jobs 2] [--out bench/creep_landing.json]

Writes the JSON (the command, the machine, one row per rate × creep) and prints a table."""

from __future__ import annotations

import argparse
import json
import math
import platform
import sys
from concurrent.futures import ProcessPoolExecutor

import numpy as np

from predstop import experiments
from predstop.envelope import cell_scenario, parse_axis
from predstop.scenario import load_scenario


def one(args):
    rate, creep, speed, target, seed = args
    base = load_scenario("field", [f"simulation.sample_rate_hz={rate}", f"controller.creep_speed_dps={creep}",
                                   "controller.mode=brake"])
    s = cell_scenario(base, speed, target, seed)
    r = experiments.run(s).summary()
    return (rate, creep, r["status"], r["final_error_deg"], r["command_time_s"], r["stop_time_s"],
            r.get("creep_settled"))


def main() -> int:
    ap = argparse.ArgumentParser()
    ap.add_argument("--speeds", default="30:400:4")
    ap.add_argument("--targets", default="5:720:4")
    ap.add_argument("--seeds", type=int, default=3)
    ap.add_argument("--creeps", default="0,10,20,40")
    ap.add_argument("--rates", default="1000,250")
    ap.add_argument("--jobs", type=int, default=2)
    ap.add_argument("--out", default="bench/creep_landing.json")
    a = ap.parse_args()
    speeds = parse_axis(a.speeds, "--speeds")
    targets = parse_axis(a.targets, "--targets")
    creeps = [float(c) for c in a.creeps.split(",")]
    rates = [float(r) for r in a.rates.split(",")]
    cases = [(rate, c, d * v, d * t, 1 + k) for rate in rates for c in creeps for v in speeds
             for t in targets for d in (1.0, -1.0) for k in range(a.seeds)]  # d < 0: reversed (as --speeds -400:-30:N)
    with ProcessPoolExecutor(max_workers=a.jobs) as pool:
        results = list(pool.map(one, cases, chunksize=4))
    rows = []
    for rate in rates:
        for c in creeps:
            own = [r for r in results if r[0] == rate and r[1] == c]
            stopped = [r for r in own if r[2] == "stopped" and r[3] is not None]
            err = np.abs([r[3] for r in stopped])
            rest = [r[5] for r in stopped if r[5] is not None]
            cmd_rest = [r[5] - r[4] for r in stopped if r[5] is not None and r[4] is not None]
            rows.append({
                "sample_rate_hz": rate, "creep_speed_dps": c, "runs": len(own), "stopped": len(stopped),
                "creep_settled": sum(1 for r in stopped if r[6]) if c > 0 else None,
                "abs_final_error_deg_p99": float(np.percentile(err, 99)) if err.size else None,
                "abs_final_error_deg_p50": float(np.percentile(err, 50)) if err.size else None,
                "mean_command_to_rest_s": float(np.mean(cmd_rest)) if cmd_rest else None,
                "mean_start_to_rest_s": float(np.mean(rest)) if rest else None,
            })
    out = {"command": "PYTHONPATH=cli python " + " ".join(["bench/creep_landing.py"] + sys.argv[1:]),
           "scenario": "field", "mode": "brake", "speeds_dps": speeds, "targets_deg": targets,
           "directions": [1, -1], "seeds": a.seeds,
           "machine": f"{platform.machine()} {platform.processor() or platform.system()}, python {platform.python_version()}",
           "rows": rows}
    with open(a.out, "w", encoding="utf-8") as f:
        json.dump(out, f, indent=2)
        f.write("\n")
    print(f"{'rate':>6} {'creep':>6} {'stopped':>9} {'settled':>8} {'p99 |err|':>10} {'cmd→rest':>9} {'start→rest':>10}")
    for r in rows:
        fmt = lambda v, w, p: f"{v:{w}.{p}f}" if v is not None and math.isfinite(v) else f"{'-':>{w}}"
        print(f"{r['sample_rate_hz']:6.0f} {r['creep_speed_dps']:6.0f} {r['stopped']:4d}/{r['runs']:<4d} "
              f"{str(r['creep_settled']):>8} {fmt(r['abs_final_error_deg_p99'], 10, 3)} "
              f"{fmt(r['mean_command_to_rest_s'], 9, 3)} {fmt(r['mean_start_to_rest_s'], 10, 3)}")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
