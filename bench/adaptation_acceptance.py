"""Acceptance numbers of learning across stops (issue: unknown and drifting plants), measured on
move sequences through predstop.experiments, each case over seeded runs:

  mismatch   plant J +30 %, brake torque −25 %, dead time +35 %, load −0.002 N·m, controller model
             nominal; 10 moves; p99 |final error| of moves 6–10 and first move |error|, with and
             without adaptation (and the terminal-correction baseline)
  speeds     the same plant, each move's cruise speed drawn from 60–300 °/s; moves 6–10 p99
  fade       brake torque −2 % per move over 20 moves (nominal model, brake monitor off): worst
             |error| after move 5; with the monitor on, the sequences that end in a BrakeFault
  nominal    paper, 10-move sequences over --nominal-runs seeds, adaptation on vs off: p99
             |final error| of moves 6–10 and of all moves (one move alone is the same either way:
             the learner acts only between moves); the same reversed, at 250 Hz and at 4 kHz
  field      `field` (per-stop brake scatter, asymmetry, heat), 20-move sequences alternating
             between 90° and 0° (both directions), brake mode, adaptation on vs off: p99 |final
             error| of moves 6–20 (on within off + 0.02°), and the learner's spread per direction
             after the 20 moves against the plant's (delay τ_d + share·τ_b, relative a)
  thermal    `field` with a lining that heats enough for its torque to fall ≈ 10 % over 50 stops
             (THERMAL below), 50-move sequences alternating between 90° and 0°, brake mode,
             adaptation on: p99 |final error| of moves 10–50 against the same run without heat
             (lining capacity 0), which must be no worse than + 0.05°; both also with adaptation off
  blend      closed-loop landing on the first stop: the mismatch plant, one move, in brake, blend
             and ramp mode: p99 |final error| and the mean stop duration (command → rest and
             move start → rest); the same plant at a random speed, distance and direction per
             seed, brake vs blend; blend vs brake on the nominal plant over --nominal-runs seeds

Usage: python bench/adaptation_acceptance.py [--seeds 20] [--nominal-runs 200] [--jobs 2] [--json] [--results]
       python bench/adaptation_acceptance.py --field-only [--seeds 20] [--jobs 2]   (the field case alone)
       python bench/adaptation_acceptance.py --thermal-only [--seeds 20] [--jobs 2]   (the thermal case alone)
(--results also writes the "Unknown plants" section of bench/RESULTS.md between its markers)
"""

from __future__ import annotations

import argparse
import json
import math
import sys
from concurrent.futures import ProcessPoolExecutor
from pathlib import Path

import numpy as np

from predstop import _core, experiments
from predstop.scenario import load_scenario

sys.path.insert(0, str(Path(__file__).resolve().parent))
from results_section import write_section  # noqa: E402  (bench/ is the script's directory)

BEGIN = "<!-- adaptation:begin (python bench/adaptation_acceptance.py --results writes this section) -->"
END = "<!-- adaptation:end -->"

MISMATCH = ["brake.monitor=off", "plant.inertia_kgm2=6.5e-4", "brake.torque_nm=0.015", "brake.dead_time_s=0.027",
            "load.torque_nm=-0.002"]
SPEEDS = ["motion.speed_random_min_dps=60", "motion.speed_random_max_dps=300"]
# "Never worse at nominal" beyond `paper` itself: reverse, and the slowest and fastest loop rates.
NOMINAL_VARIANTS = {
    "nominal": [],
    "nominal_reverse": ["motion.speed_dps=-137.50987083139756", "motion.target_deg=-90"],
    "nominal_250hz": ["simulation.sample_rate_hz=250"],
    "nominal_4khz": ["simulation.sample_rate_hz=4000"],
}


def _moves(args: tuple[list[str], int, str | None]) -> list[dict]:
    keys, seed, mode = args
    r = experiments.run(load_scenario("paper", keys, seed=seed), mode=mode)
    return [dict(m) for m in r.moves] if r.moves else [{"move": 1, "final_error_deg": r.metrics.final_error_deg,
                                                        "command_time_s": r.metrics.command_time_s,
                                                        "stop_time_s": r.metrics.stop_time_s}]


FIELD_MOVES = 20
THERMAL_MOVES = 50
# The thermal case's lining. `field`'s own (2 J/K, 120 s, 0.1 %/K) heats < 0.03 K over 50 stops:
# each of paper's stops dissipates ≈ 1.3 mJ. Kept: the cooling time and the loss per kelvin (an
# organic lining ≈ 5 % weaker 50 K hot); the capacity is scaled down to 0.53 mJ/K so that 50 such
# stops heat the lining ≈ 100 K, i.e. the torque falls ≈ 10 % — what many more stops of a drive
# with a larger J·ω² do to a real lining, compressed into one 50-stop sequence.
THERMAL_LOSS_PCT_PER_K = 0.1
THERMAL = ["brake.thermal_capacity_j_per_k=5.3e-4", "brake.thermal_time_s=120",
           f"brake.torque_loss_pct_per_k={THERMAL_LOSS_PCT_PER_K}"]
NO_HEAT = ["brake.thermal_capacity_j_per_k=0"]


def _field(args: tuple[str, int] | tuple[str, int, list[str], int]) -> dict:
    """One `field` sequence alternating 90° / 0° (FIELD_MOVES moves, or `moves` with the extra
    `keys`): its moves' final errors and lining temperature rise and, adaptation on, the
    learner's spread per direction after it."""
    kind, seed, keys, moves = args if len(args) == 4 else (*args, [], FIELD_MOVES)
    scenario = load_scenario("field", [f"motion.moves={moves}", f"controller.adaptation={kind}", *keys],
                             seed=seed)
    cfg = experiments.build_config(scenario, "predictive", "brake")
    cfg.sequence.targets_rad = [math.radians(90.0 if m % 2 == 0 else 0.0) for m in range(moves)]
    experiment = _core.Experiment(cfg)
    raw = experiment.run()
    rows = experiments.move_rows(raw["moves"])
    out = {"errors": [m["final_error_deg"] for m in rows],
           "heat_k": [m["lining_temperature_rise_k"] for m in rows],
           "faults": sum(m["brake_fault_time_s"] is not None for m in rows)}
    if kind == "on":
        learner = experiment.learner
        for d in (1, -1):
            s = learner.scatter(d)
            out[f"spread_{d:+d}"] = (s.dead_time_std, s.deceleration_rel_std, s.stops)
        # The plant's spread: delay σ_d ⊕ share·σ_b, torque share·s_T (the asymmetry is per
        # direction, the heat < 0.01 % on this drive).
        p = cfg.predictive
        share = p.brake_torque / (p.brake_torque + p.coulomb_torque)
        a = cfg.actuation_scatter
        out["true_delay_std"] = math.hypot(a.dead_time_std_s, share * a.brake_lag_std_s)
        out["true_rel_std"] = share * a.brake_torque_std
    return out


def field_case(pool: ProcessPoolExecutor, seeds: range) -> dict[str, float]:
    out: dict[str, float] = {}
    for kind in ("on", "off"):
        runs = list(pool.map(_field, [(kind, s) for s in seeds]))
        errors = [e for r in runs for m, e in enumerate(r["errors"], start=1) if 6 <= m <= FIELD_MOVES]
        out[f"field_{kind}_moves6_20_p99_deg"] = _p99(errors)
        if kind == "on":
            for d in ("+1", "-1"):
                delay = [r[f"spread_{d}"][0] / r["true_delay_std"] for r in runs]
                rel = [r[f"spread_{d}"][1] / r["true_rel_std"] for r in runs]
                out[f"field_spread_delay_ratio_{d}_median"] = float(np.median(delay))
                out[f"field_spread_delay_within30_{d}"] = sum(abs(x - 1) < 0.3 for x in delay) / len(delay)
                out[f"field_spread_deceleration_ratio_{d}_median"] = float(np.median(rel))
                out[f"field_spread_deceleration_within30_{d}"] = sum(abs(x - 1) < 0.3 for x in rel) / len(rel)
            out["field_true_delay_std_ms"] = 1e3 * runs[0]["true_delay_std"]
            out["field_true_deceleration_rel_std_pct"] = 100 * runs[0]["true_rel_std"]
    out["field_on_minus_off_p99_deg"] = out["field_on_moves6_20_p99_deg"] - out["field_off_moves6_20_p99_deg"]
    return out


def thermal_case(pool: ProcessPoolExecutor, seeds: range) -> dict[str, float]:
    """The thermal fade followed: moves 10–50 with the heating lining against the same sequences
    without heat (adaptation on in both), and how far the torque fell (1 − κ·ΔT at each stop)."""
    out: dict[str, float] = {}
    for name, keys in (("heat", THERMAL), ("no_heat", NO_HEAT)):
        runs = list(pool.map(_field, [("on", s, keys, THERMAL_MOVES) for s in seeds]))
        errors = [e for r in runs for m, e in enumerate(r["errors"], start=1) if 10 <= m <= THERMAL_MOVES]
        out[f"thermal_{name}_moves10_50_p99_deg"] = _p99(errors)
        out[f"thermal_{name}_moves_run"] = sum(len(r["errors"]) for r in runs)
        out[f"thermal_{name}_brake_faults"] = sum(r["faults"] for r in runs)
        if name == "heat":
            last = [r["heat_k"][-1] for r in runs if len(r["heat_k"]) == THERMAL_MOVES]
            out["thermal_heat_move50_rise_k_mean"] = float(np.mean(last))
            out["thermal_heat_move50_torque_loss_pct_mean"] = THERMAL_LOSS_PCT_PER_K * float(np.mean(last))
    out["thermal_heat_minus_no_heat_p99_deg"] = (out["thermal_heat_moves10_50_p99_deg"]
                                                 - out["thermal_no_heat_moves10_50_p99_deg"])
    # What following the fade is worth: the same sequences with adaptation off.
    for name, keys in (("heat", THERMAL), ("no_heat", NO_HEAT)):
        runs = list(pool.map(_field, [("off", s, keys, THERMAL_MOVES) for s in seeds]))
        out[f"thermal_{name}_adaptation_off_moves10_50_p99_deg"] = _p99(
            [e for r in runs for m, e in enumerate(r["errors"], start=1) if 10 <= m <= THERMAL_MOVES])
    return out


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
    ap.add_argument("--results", action="store_true", help="write the section of bench/RESULTS.md")
    ap.add_argument("--field-only", action="store_true", help="run the field case alone")
    ap.add_argument("--thermal-only", action="store_true", help="run the thermal case alone")
    a = ap.parse_args()
    seeds = range(1, a.seeds + 1)
    out: dict[str, float] = {}
    if a.field_only or a.thermal_only:
        with ProcessPoolExecutor(a.jobs) as pool:
            out = field_case(pool, seeds) if a.field_only else thermal_case(pool, seeds)
        print(json.dumps(out, indent=2, sort_keys=True) if a.json else
              "\n".join(f"{k:<44}{v:10.4f}" for k, v in out.items()))
        return
    with ProcessPoolExecutor(a.jobs) as pool:
        out.update(field_case(pool, seeds))
        out.update(thermal_case(pool, seeds))
        for kind in ("on", "off", "terminal"):
            runs = _all(pool, MISMATCH + ["motion.moves=10", f"controller.adaptation={kind}"], seeds)
            out[f"mismatch_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
            out[f"mismatch_{kind}_first_move_p99_deg"] = _p99(_errors(runs, 1, 1))
        for kind in ("on", "off"):
            runs = _all(pool, MISMATCH + SPEEDS + ["motion.moves=10", f"controller.adaptation={kind}"], seeds)
            out[f"speeds_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
            # The learner's case: the monitor off, so that every sequence runs its 20 moves (with it
            # on, a sequence ends at its first BrakeFault; counted below).
            runs = _all(pool, ["motion.moves=20", "brake.fade_per_move_pct=2", "brake.monitor=off",
                               f"controller.adaptation={kind}"], seeds)
            out[f"fade_{kind}_moves_run"] = sum(len(run) for run in runs)
            errors = _errors(runs, 6, 20)
            out[f"fade_{kind}_moves6_20_max_deg"] = (max(abs(e) for e in errors)
                                                     if all(e is not None for e in errors) else math.inf)
            out[f"fade_{kind}_moves6_20_p99_deg"] = _p99(errors)
        # The same fade with the brake monitor on (as `paper`): sequences that end in a BrakeFault
        # before move 20, and the plant's brake torque (share of nominal) in their last move.
        runs = _all(pool, ["motion.moves=20", "brake.fade_per_move_pct=2", "controller.adaptation=on"], seeds)
        ended = [run for run in runs if len(run) < 20]
        out["fade_monitor_on_sequences_ended"] = len(ended)
        out["fade_monitor_on_ended_at_moves"] = sorted(run[-1]["move"] for run in ended)
        nominal = range(1, a.nominal_runs + 1)
        for variant, keys in NOMINAL_VARIANTS.items():
            for kind in ("on", "off"):
                runs = _all(pool, keys + ["motion.moves=10", f"controller.adaptation={kind}"], nominal)
                out[f"{variant}_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
                out[f"{variant}_{kind}_all_moves_p99_deg"] = _p99(_errors(runs, 1, 10))
        for mode in ("brake", "blend", "ramp"):
            runs = _all(pool, MISMATCH, seeds, mode)
            out[f"blend_mismatch_{mode}_first_move_p99_deg"] = _p99(_errors(runs, 1, 1))
            starts = [run[0]["stop_time_s"] for run in runs]
            out[f"blend_mismatch_{mode}_start_to_rest_mean_s"] = _mean(starts)
            if mode != "ramp":  # ramp mode issues no brake command
                out[f"blend_mismatch_{mode}_command_to_rest_mean_s"] = _mean(
                    [run[0]["stop_time_s"] - run[0]["command_time_s"] for run in runs])
        # The same plant across the envelope: speed 60–300 °/s, 30–360°, alternating directions.
        rng = np.random.default_rng(5)
        envelope = []
        for seed in seeds:
            sign = 1 if seed % 2 else -1
            envelope.append(MISMATCH + [f"motion.speed_dps={sign * rng.uniform(60, 300)}",
                                        f"motion.target_deg={sign * rng.uniform(30, 360)}"])
        for mode in ("brake", "blend"):
            runs = list(pool.map(_moves, [(keys, seed, mode) for keys, seed in zip(envelope, seeds)]))
            out[f"blend_mismatch_envelope_{mode}_p99_deg"] = _p99(_errors(runs, 1, 1))
        # Blend over 10-move sequences: the drive identification still gives the next moves J and
        # the load (the braking learner skips blended stops).
        for kind in ("off", "on"):
            runs = _all(pool, MISMATCH + ["motion.moves=10", f"controller.adaptation={kind}"], seeds, "blend")
            out[f"blend_mismatch_adaptation_{kind}_moves6_10_p99_deg"] = _p99(_errors(runs, 6, 10))
        out["blend_mismatch_stop_time_ratio_blend_to_brake"] = (
            out["blend_mismatch_blend_command_to_rest_mean_s"] / out["blend_mismatch_brake_command_to_rest_mean_s"])
        for mode in ("brake", "blend"):
            runs = _all(pool, [], nominal, mode)
            out[f"blend_nominal_{mode}_p99_deg"] = _p99(_errors(runs, 1, 1))
            out[f"blend_nominal_{mode}_command_to_rest_mean_s"] = _mean(
                [run[0]["stop_time_s"] - run[0]["command_time_s"] for run in runs])
    if a.results:
        write_section(BEGIN, END, render(out, a))
    if a.json:
        print(json.dumps(out, indent=2, sort_keys=True))
    else:
        for k, v in out.items():
            print(f"{k:<44}{v:10.4f}" if isinstance(v, (int, float)) else f"{k:<44}{v}")


def render(out: dict[str, float], a: argparse.Namespace) -> str:
    """The RESULTS.md section: each acceptance case with its target, p99 |final error| in degrees."""
    def deg(key: str) -> str:
        return f"{out[key]:.3f}"

    rows = [
        ("mismatch, brake mode, moves 6–10", "mismatch_off_moves6_10_p99_deg", "mismatch_on_moves6_10_p99_deg", "≤ 0.1"),
        ("random speeds 60–300 °/s, moves 6–10", "speeds_off_moves6_10_p99_deg", "speeds_on_moves6_10_p99_deg", "≤ 0.2"),
        ("brake fade 2 %/move, moves 6–20 (max)", "fade_off_moves6_20_max_deg", "fade_on_moves6_20_max_deg", "≤ 0.2"),
        ("nominal, moves 6–10", "nominal_off_moves6_10_p99_deg", "nominal_on_moves6_10_p99_deg", "on within 0.02 of off"),
        ("nominal reversed, moves 6–10", "nominal_reverse_off_moves6_10_p99_deg",
         "nominal_reverse_on_moves6_10_p99_deg", "on within 0.02 of off"),
        ("nominal at 250 Hz, moves 6–10", "nominal_250hz_off_moves6_10_p99_deg",
         "nominal_250hz_on_moves6_10_p99_deg", "on within 0.02 of off"),
        ("nominal at 4 kHz, moves 6–10", "nominal_4khz_off_moves6_10_p99_deg",
         "nominal_4khz_on_moves6_10_p99_deg", "on within 0.02 of off"),
    ]
    lines = [
        BEGIN,
        "## Unknown plants: learning across stops and closed-loop landing",
        "",
        f"Generated by `python bench/adaptation_acceptance.py --seeds {a.seeds} --nominal-runs {a.nominal_runs} "
        f"--jobs {a.jobs} --results`. Mismatch plant: J +30 %, brake torque −25 %, dead time +35 %, load "
        "−0.002 N·m, the controller's model nominal, brake monitor off. p99 |final error| in degrees over "
        f"{a.seeds} seeds ({a.nominal_runs} on the nominal plant).",
        "",
        "| case | adaptation off | adaptation on | target |",
        "|---|---|---|---|",
        *(f"| {name} | {deg(off)} | {deg(on)} | {target} |" for name, off, on, target in rows),
        f"| mismatch, terminal-correction baseline, moves 6–10 | | {deg('mismatch_terminal_moves6_10_p99_deg')} | |",
        f"| `field`, 20 moves alternating 90°/0°, moves 6–20 | {deg('field_off_moves6_20_p99_deg')} | "
        f"{deg('field_on_moves6_20_p99_deg')} | on ≤ off + 0.02 |",
        f"| `field`, lining fade over {THERMAL_MOVES} stops alternating, moves 10–{THERMAL_MOVES} (adaptation on "
        f"in both; off column: without heat, on column: with heat) | {deg('thermal_no_heat_moves10_50_p99_deg')} | "
        f"{deg('thermal_heat_moves10_50_p99_deg')} | heat ≤ no heat + 0.05 |",
        "",
        f"The thermal row's lining ({', '.join(f'`{k}`' for k in THERMAL)}) heats "
        f"{out['thermal_heat_move50_rise_k_mean']:.1f} K by stop {THERMAL_MOVES} (mean over the seeds), so "
        f"its torque has fallen {out['thermal_heat_move50_torque_loss_pct_mean']:.1f} %; the rest is `field` "
        f"(its per-stop scatter and asymmetry, brake monitor on): {out['thermal_heat_moves_run']} of "
        f"{THERMAL_MOVES * a.seeds} moves run, {out['thermal_heat_brake_faults']} BrakeFaults "
        f"(without heat {out['thermal_no_heat_moves_run']}, {out['thermal_no_heat_brake_faults']}).",
        "",
        f"The fade case runs with the brake monitor off ({out['fade_on_moves_run']} of {20 * a.seeds} moves "
        f"run; p99 of moves 6–20: off {deg('fade_off_moves6_20_p99_deg')}, on {deg('fade_on_moves6_20_p99_deg')}). With it on (as in `paper`), {out['fade_monitor_on_sequences_ended']} of {a.seeds} sequences "
        "end in a BrakeFault before move 20"
        + ((", at move (brake torque there, % of nominal) "
            + ", ".join(f"{m} ({100 * 0.98 ** (m - 1):.1f} %)" for m in out["fade_monitor_on_ended_at_moves"]))
           if out["fade_monitor_on_ended_at_moves"] else "")
        + "; the monitor judges each move against that move's belief (the learned one).",
        "",
        "First stop on the mismatch plant, one move, by predictive mode (blend: p99 ≤ 0.2°, stop time "
        "within 1.3× of brake mode):",
        "",
        "| mode | p99 \\|final error\\| [deg] | command → rest, mean [s] | move start → rest, mean [s] |",
        "|---|---|---|---|",
    ]
    for mode in ("brake", "blend", "ramp"):
        command = out.get(f"blend_mismatch_{mode}_command_to_rest_mean_s")
        lines.append(f"| {mode} | {deg(f'blend_mismatch_{mode}_first_move_p99_deg')} | "
                     f"{'—' if command is None else f'{command:.3f}'} | "
                     f"{out[f'blend_mismatch_{mode}_start_to_rest_mean_s']:.3f} |")
    lines += [
        "",
        "Across the envelope (the same plant, 60–300 °/s, 30–360°, alternating directions, one seed "
        f"each): brake {deg('blend_mismatch_envelope_brake_p99_deg')}, blend "
        f"{deg('blend_mismatch_envelope_blend_p99_deg')}.",
        "",
        "Blend over 10-move sequences on the mismatch plant, moves 6–10: adaptation off "
        f"{deg('blend_mismatch_adaptation_off_moves6_10_p99_deg')}, on "
        f"{deg('blend_mismatch_adaptation_on_moves6_10_p99_deg')} (the drive identification's J and load reach "
        "the landing's model; the braking learner skips blended stops).",
        "",
        f"Blend ÷ brake stop time (command → rest): {out['blend_mismatch_stop_time_ratio_blend_to_brake']:.2f} "
        "(target ≤ 1.3). Nominal plant, one move: brake p99 "
        f"{deg('blend_nominal_brake_p99_deg')}, blend {deg('blend_nominal_blend_p99_deg')}; command → rest "
        f"{out['blend_nominal_brake_command_to_rest_mean_s']:.3f} s and "
        f"{out['blend_nominal_blend_command_to_rest_mean_s']:.3f} s.",
        END,
        "",
    ]
    return "\n".join(lines)


if __name__ == "__main__":
    main()
