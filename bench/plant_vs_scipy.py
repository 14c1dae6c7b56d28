"""Side-by-side benchmark: the open-loop `paper` plant on predstop's CVODE integrator versus the
same equations (tests/python/plant_reference.py) on SciPy's solve_ivp BDF with the analytic
Jacobian: same tolerances (the experiment's defaults), same 1 kHz output grid, interleaved
repetitions, medians. Two fixed-input regimes, five operating points each: driving away from
rest (breakaway out of stiction, stiff electrics) and braking from cruise to rest, then holding.
Writes bench/plant_vs_scipy.json.

    .venv/bin/python bench/plant_vs_scipy.py [--repeats N]
"""

from __future__ import annotations

import argparse
import json
import os
import platform
import statistics
import sys
import time
from pathlib import Path

import numpy as np
import scipy

HERE = Path(__file__).resolve().parent
sys.path.insert(0, str(HERE.parent / "tests" / "python"))

from plant_reference import Inputs, Plant, simulate  # noqa: E402

from predstop import _core  # noqa: E402

DURATION_S = 1.0
TIMES = np.linspace(0.0, DURATION_S, 1001)  # the 1 kHz sample grid
RTOL, ATOL = _core.SimulationParams().rtol, _core.SimulationParams().atol
STATE_FIELDS = ("angle_rad", "speed_rad_s", "current_a", "bristle_rad", "brake_level_nm",
                "brake_bristle", "friction_work_j", "brake_work_j")


# Each regime is timed at five nearby operating points, not one: CVODE's step count on this plant
# varies up to 3x between neighbouring inputs (the shaft rings on its bristles after it stops,
# and |ω| in the friction laws is not smooth at each zero crossing), so one point is a draw, not
# a measurement. The middle point of each regime is the original single case.
DRIVE_VOLTAGES_V = (0.8, 0.9, 1.0, 1.1, 1.2)
BRAKE_START_SPEEDS_RAD_S = (2.0, 2.25, 2.5, 2.75, 3.0)


def cases():
    """(name, load torque [N·m], inputs, initial state) of each open-loop case."""
    for volts in DRIVE_VOLTAGES_V:
        inputs = Inputs(voltage_v=volts, brake_command_nm=5e-3)
        yield f"drive_from_rest {volts:.1f} V", 1e-3, inputs, _core.PlantState()
    plant = _core.PlantParams()
    brake = Inputs(brake_command_nm=plant.brake_torque_nm, drive_enabled=False)
    for speed in BRAKE_START_SPEEDS_RAD_S:
        cruise = _core.PlantState()
        cruise.speed_rad_s = speed
        cruise.bristle_rad = plant.coulomb_torque_nm / plant.bristle_stiffness_nm_per_rad
        cruise.brake_bristle = 1.0
        yield f"brake_to_rest {speed:.2f} rad/s", 0.0, brake, cruise


def cpu_model() -> str:
    try:
        for line in Path("/proc/cpuinfo").read_text().splitlines():
            if line.startswith("model name"):
                return line.split(":", 1)[1].strip()
    except OSError:
        pass
    return platform.processor() or "unknown"


def timed(fn):
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def bench_case(name, load, inputs, state, repeats):
    params = _core.PlantParams()
    params.load.torque_nm = load
    plant = Plant.from_core(params)
    y0 = np.array([getattr(state, f) for f in STATE_FIELDS])

    def ours():
        return _core.simulate_plant(params, TIMES, voltage_v=inputs.voltage_v,
                                    brake_command_nm=inputs.brake_command_nm,
                                    drive_enabled=inputs.drive_enabled, initial=state,
                                    rtol=RTOL, atol=ATOL, max_steps=1_000_000)

    def theirs():
        result = simulate(plant, inputs, y0, TIMES, method="BDF", rtol=RTOL, atol=ATOL)
        if not result.success:
            raise RuntimeError(f"{name}: SciPy BDF failed: {result.message}")
        return result

    ours()  # warm-up
    theirs()
    t_ours, t_theirs = [], []
    for _ in range(repeats):  # interleaved, so machine noise hits both alike
        t, mine = timed(ours)
        t_ours.append(t)
        t, ref = timed(theirs)
        t_theirs.append(t)
    m_ours, m_theirs = statistics.median(t_ours), statistics.median(t_theirs)
    return {
        "name": name,
        "load_torque_nm": load,
        "voltage_v": inputs.voltage_v,
        "brake_command_nm": inputs.brake_command_nm,
        "drive_enabled": inputs.drive_enabled,
        "initial_speed_rad_s": state.speed_rad_s,
        "predstop_s": t_ours,
        "scipy_bdf_s": t_theirs,
        "predstop_median_s": m_ours,
        "scipy_bdf_median_s": m_theirs,
        "ratio_scipy_over_predstop": m_theirs / m_ours,
        "predstop_cvode_steps": int(mine["cvode_steps"]),
        "scipy_bdf_rhs_evals": int(ref.nfev),
        "max_abs_theta_difference_rad": float(np.max(np.abs(mine["theta_rad"] - ref.y[0]))),
    }


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--repeats", type=int, default=11, help="interleaved repetitions")
    parser.add_argument("--output", type=Path, default=HERE / "plant_vs_scipy.json")
    args = parser.parse_args()

    results = [bench_case(*case, args.repeats) for case in cases()]
    total_ours = sum(r["predstop_median_s"] for r in results)
    total_theirs = sum(r["scipy_bdf_median_s"] for r in results)
    report = {
        "benchmark": "open-loop paper plant: predstop (SUNDIALS CVODE) vs SciPy solve_ivp BDF",
        "command": " ".join(["python", f"bench/{Path(__file__).name}", *sys.argv[1:]]),
        "machine": {"cpu_model": cpu_model(), "cores": os.cpu_count(),
                    "python": platform.python_version(), "numpy": np.__version__,
                    "scipy": scipy.__version__},
        "problem": {"duration_s": DURATION_S, "output_points": len(TIMES), "rtol": RTOL,
                    "atol": ATOL},
        "repeats": args.repeats,
        "cases": results,
        "ratio_scipy_over_predstop": total_theirs / total_ours,
    }
    args.output.write_text(json.dumps(report, indent=2) + "\n")
    for r in results:
        print(f"{r['name']:>16}: predstop {r['predstop_median_s'] * 1e3:8.3f} ms "
              f"({r['predstop_cvode_steps']} steps) | "
              f"SciPy BDF {r['scipy_bdf_median_s'] * 1e3:8.2f} ms ({r['scipy_bdf_rhs_evals']} rhs)"
              f" | ratio {r['ratio_scipy_over_predstop']:5.1f}x | "
              f"max |Δθ| {r['max_abs_theta_difference_rad']:.1e} rad")
    print(f"overall ratio SciPy/predstop: {report['ratio_scipy_over_predstop']:.1f}x")
    print(f"wrote {args.output.name}")


if __name__ == "__main__":
    main()
