"""The side-by-side benchmark of predstop, in one run on one machine (docs/design.md §8: ratios, never
absolute times alone):

  1. core step costs (Google Benchmark, bench/bench_core.cpp): predictive step vs PID step;
  2. predictive step vs one OSQP solve of the MPC baseline, measured in the closed loop;
  3. the open-loop plant on CVODE vs SciPy solve_ivp BDF (bench/plant_vs_scipy.py);
  4. Monte Carlo accuracy on `paper`: p50/p99 of |final error| and overshoot for the reactive,
     PID, predictive and MPC stops over N seeded runs.

Writes bench/results.json and bench/RESULTS.md.

    .venv/bin/python bench/run.py [--runs 500] [--jobs 2]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

import numpy as np

HERE = Path(__file__).resolve().parent
ROOT = HERE.parent
sys.path.insert(0, str(HERE))

import plant_vs_scipy  # noqa: E402

from predstop import __version__, _core, experiments  # noqa: E402
from predstop.sweep import run_sweep  # noqa: E402
from predstop.scenario import load_scenario  # noqa: E402

CONTROLLERS = ("reactive", "pid", "predictive", "mpc")
TARGETS = {
    "predictive_over_pid_step": ("<=", 5.0, "predictive step <= 5x a PID step"),
    "mpc_solve_over_predictive_step": (">=", 1000.0, "predictive step >= 1000x cheaper than the OSQP MPC solve"),
    "scipy_over_plant": (">=", 100.0, "plant simulation >= 100x faster than SciPy BDF"),
    "predictive_p99_abs_final_error_deg": ("<=", 0.1, "predictive p99 |final error| <= 0.1 deg on nominal paper"),
    "overshoot_reduction_pct": (">=", 98.0, "overshoot reduction >= 98 % against reactive (mean overshoot)"),
}


def machine() -> dict[str, object]:
    mem = "unknown"
    try:
        for line in Path("/proc/meminfo").read_text().splitlines():
            if line.startswith("MemTotal"):
                mem = f"{int(line.split()[1]) / 2**20:.1f} GiB"
    except OSError:
        pass
    return {"cpu_model": plant_vs_scipy.cpu_model(), "cores": os.cpu_count(), "memory": mem,
            "system": f"{platform.system()} {platform.release()}", "python": platform.python_version(),
            "predstop": __version__}


def build_core_benchmark() -> Path:
    """Configure and build bench_core (Release) in build/bench."""
    build = ROOT / "build" / "bench"
    cmake = shutil.which("cmake") or "cmake"
    subprocess.run([cmake, "-S", str(ROOT), "-B", str(build), "-DCMAKE_BUILD_TYPE=Release",
                    "-DPREDSTOP_BUILD_BENCH=ON", "-DPREDSTOP_BUILD_SIM=OFF"], check=True,
                   stdout=subprocess.DEVNULL)
    subprocess.run([cmake, "--build", str(build), "--target", "bench_core", "--parallel", "2"], check=True,
                   stdout=subprocess.DEVNULL)
    return build / "bench" / "bench_core"


def core_steps(binary: Path) -> dict[str, float]:
    """Median CPU time per call [ns] of every core benchmark, 5 repetitions."""
    out = subprocess.run([str(binary), "--benchmark_format=json", "--benchmark_repetitions=5",
                          "--benchmark_report_aggregates_only=true", "--benchmark_min_time=0.2"],
                         check=True, capture_output=True, text=True)
    data = json.loads(out.stdout)
    return {b["run_name"]: float(b["cpu_time"]) for b in data["benchmarks"] if b.get("aggregate_name") == "median"}


def mpc_solve_times(seeds: int) -> list[float]:
    """Every OSQP solve time [s] of the MPC baseline over `seeds` closed-loop runs on paper."""
    times: list[float] = []
    for seed in range(1, seeds + 1):
        scenario = load_scenario("paper", seed=seed)
        cfg = experiments.build_config(scenario, "mpc", "brake")
        mpc = experiments.build_mpc(scenario)
        _core.Experiment(cfg).run(mpc)
        times.extend(mpc.solve_times_s)
    return times


def check(name: str, value: float) -> dict[str, object]:
    op, bound, text = TARGETS[name]
    met = value <= bound if op == "<=" else value >= bound
    return {"target": text, "value": value, "bound": bound, "met": bool(met),
            "margin": (bound / value if op == "<=" else value / bound)}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--runs", type=int, default=500, help="Monte Carlo runs per controller")
    parser.add_argument("--jobs", type=int, default=2, help="worker processes for the Monte Carlo")
    parser.add_argument("--mpc-seeds", type=int, default=5, help="closed-loop MPC runs timed")
    parser.add_argument("--plant-repeats", type=int, default=7, help="interleaved plant/SciPy repetitions")
    args = parser.parse_args()
    started = time.time()

    print("core step costs (Google Benchmark) ...", flush=True)
    steps = core_steps(build_core_benchmark())
    predictive_ns = steps["BM_PredictiveStep<double>/0"]
    pid_ns = steps["BM_PidStep<double>"]

    print("MPC solve times in the closed loop ...", flush=True)
    solves = mpc_solve_times(args.mpc_seeds)
    mpc_median_ns = statistics.median(solves) * 1e9

    print("plant vs SciPy ...", flush=True)
    plant = [plant_vs_scipy.bench_case(*case, args.plant_repeats) for case in plant_vs_scipy.cases()]
    scipy_total = sum(c["scipy_bdf_median_s"] for c in plant)
    ours_total = sum(c["predstop_median_s"] for c in plant)

    print(f"Monte Carlo, {args.runs} runs x {len(CONTROLLERS)} controllers ...", flush=True)
    mc = run_sweep(load_scenario("paper"), runs=args.runs, jobs=args.jobs, controllers=CONTROLLERS)
    summary = {s["controller"]: s for s in mc.summary}
    reduction = 100.0 * (1 - summary["predictive"]["overshoot_deg_mean"] / summary["reactive"]["overshoot_deg_mean"])

    ratios = {
        "predictive_over_pid_step": predictive_ns / pid_ns,
        "mpc_solve_over_predictive_step": mpc_median_ns / predictive_ns,
        "scipy_over_plant": scipy_total / ours_total,
        "predictive_p99_abs_final_error_deg": summary["predictive"]["abs_final_error_deg_p99"],
        "overshoot_reduction_pct": reduction,
    }
    results = {
        "command": "python bench/run.py " + " ".join(sys.argv[1:]),
        "machine": machine(),
        "elapsed_s": time.time() - started,
        "core_step_cpu_ns": steps,
        "mpc": {"solves": len(solves), "median_s": statistics.median(solves),
                "p99_s": float(np.percentile(solves, 99))},
        "plant_vs_scipy": plant,
        "monte_carlo": {"scenario": "paper", "runs": args.runs, "summary": mc.summary},
        "note": "Debian's libbenchmark-dev reports itself as built in debug mode; it times the "
                "benchmarked code, which is built Release, and the ratios compare calls timed alike.",
        "ratios": ratios,
        "targets": {name: check(name, value) for name, value in ratios.items()},
    }
    (HERE / "results.json").write_text(json.dumps(results, indent=2, sort_keys=True) + "\n")
    # Keep the sections bench/embedded/run (two), bench/sweep_throughput.py,
    # bench/adaptation_acceptance.py, bench/envelope_results.py, bench/field_envelope.py,
    # bench/band_calibration.py, bench/brake_monitor_rates.py, bench/tolerance_acceptance.py,
    # bench/suspicion_cost.py and bench/uptime_envelope.py write (between their markers) across
    # regenerations.
    old = (HERE / "RESULTS.md").read_text() if (HERE / "RESULTS.md").exists() else ""
    kept = ""
    for marker in ("embedded", "default-chain", "blend-landing", "sweep", "adaptation", "envelope", "field-envelope", "band",
                   "brake-monitor", "tolerance", "suspicion-cost", "uptime"):
        begin, end = old.find(f"<!-- {marker}:begin"), old.find(f"<!-- {marker}:end -->")
        section = old[begin:end + len(f"<!-- {marker}:end -->\n")] if 0 <= begin < end else ""
        kept += ("\n" + section) if section else ""
    (HERE / "RESULTS.md").write_text(render(results) + kept)
    print((HERE / "RESULTS.md").read_text())


def render(r: dict) -> str:
    m = r["machine"]
    s = r["core_step_cpu_ns"]
    lines = [
        "# predstop benchmark results",
        "",
        "Generated by `" + r["command"].strip() + "` (this file and `results.json` are its output; do not edit).",
        "",
        f"Machine: {m['cpu_model']}, {m['cores']} cores, {m['memory']}, {m['system']}, Python {m['python']}, "
        f"predstop {m['predstop']}. Wall time of the run: {r['elapsed_s']:.0f} s.",
        "All ratios are measured side by side in this one run; absolute times are context only.",
        r["note"],
        "",
        "## Targets",
        "",
        "| target | measured | bound | met |",
        "|---|---|---|---|",
    ]
    for t in r["targets"].values():
        target = t["target"].replace("|", "\\|")
        lines.append(f"| {target} | {t['value']:.4g} | {t['bound']:g} | {'yes' if t['met'] else 'NO'} |")
    lines += ["", "## Core step costs (median CPU time per call, Google Benchmark)", "",
              "| call | double [ns] | float [ns] |", "|---|---|---|"]
    pairs = [("predictive stop, ε = 0", "BM_PredictiveStep<{}>/0"), ("predictive stop, with ε (Newton)", "BM_PredictiveStep<{}>/1"),
             ("reactive stop", "BM_ReactiveStep<{}>"), ("ramp stop", "BM_RampStep<{}>"), ("PID", "BM_PidStep<{}>"),
             ("event-time solve", "BM_EventTime<{}>"), ("tracking observer update", "BM_TrackingObserverUpdate<{}>"),
             ("Kalman observer update", "BM_KalmanObserverUpdate<{}>"), ("magnet decode", "BM_MagnetDecode<{}>")]
    for label, key in pairs:
        lines.append(f"| {label} | {s[key.format('double')]:.1f} | {s[key.format('float')]:.1f} |")
    mpc = r["mpc"]
    lines += ["", f"MPC (OSQP, warm-started, in the closed loop): {mpc['solves']} solves, median "
              f"{mpc['median_s'] * 1e6:.0f} µs, p99 {mpc['p99_s'] * 1e6:.0f} µs per sample.", "",
              "## Plant simulation vs SciPy solve_ivp BDF (same equations, tolerances and output grid)", "",
              "| case | predstop [ms] | CVODE steps | SciPy BDF [ms] | SciPy rhs evals | ratio | max \\|Δθ\\| [rad] |",
              "|---|---|---|---|---|---|---|"]
    for c in r["plant_vs_scipy"]:
        lines.append(f"| {c['name']} | {c['predstop_median_s'] * 1e3:.2f} | {c['predstop_cvode_steps']} | "
                     f"{c['scipy_bdf_median_s'] * 1e3:.1f} | {c['scipy_bdf_rhs_evals']} | "
                     f"{c['ratio_scipy_over_predstop']:.1f} | {c['max_abs_theta_difference_rad']:.1e} |")
    lines += ["", f"Overall (sum of SciPy medians / sum of predstop medians): {r['ratios']['scipy_over_plant']:.1f}x."]
    mc = r["monte_carlo"]
    lines += ["", f"## Monte Carlo accuracy on `{mc['scenario']}` ({mc['runs']} seeded runs per controller)", "",
              "| controller | \\|final error\\| p50 [deg] | p99 [deg] | mean final error [deg] | overshoot p50 [deg] | p99 [deg] | mean [deg] | at rest |",
              "|---|---|---|---|---|---|---|---|"]
    for row in mc["summary"]:
        lines.append(f"| {row['controller']} | {row['abs_final_error_deg_p50']:.3f} | {row['abs_final_error_deg_p99']:.3f} | "
                     f"{row['final_error_deg_mean']:+.3f} | {row['overshoot_deg_p50']:.3f} | {row['overshoot_deg_p99']:.3f} | "
                     f"{row['overshoot_deg_mean']:.3f} | {row['at_rest_fraction']:.0%} |")
    return "\n".join(lines) + "\n"


if __name__ == "__main__":
    main()
