"""Experiments: a scenario → the compiled engine's configuration → one closed-loop run → trajectory
and metrics. The loop itself runs in C++ (predstop._core.Experiment); only a Python controller
(the MPC baseline) is called back per sample."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from predstop import _core
# build_config and the run length live with the key table's engine mapping; re-exported here, where
# scripts have always found them.
from predstop.engine_config import (AUTO_MAX_S, AUTO_MAX_SAMPLES, auto_duration_s, build_config,  # noqa: F401
                                    move_speeds_dps, run_duration_s, scenario_error)
from predstop.landing import landing_fields, tolerance_warning
from predstop.metrics import StopMetrics, compute_metrics
from predstop.mpc import MpcController, MpcParams
from predstop.output import write_columns_csv, write_rows_csv
from predstop.reach import FOLLOWING_ERROR, reached, target_band_rad
from predstop.scenario import Scenario

RAD = math.pi / 180.0


def build_mpc(scenario: Scenario) -> MpcController:
    """The OSQP MPC baseline with the controller's belief of the plant."""
    s = scenario
    return MpcController(MpcParams(
        target_rad=s["motion.target_deg"] * RAD,
        inertia_kgm2=s["controller.model_inertia_kgm2"],
        viscous_nms_per_rad=s["controller.model_viscous_nms_per_rad"],
        coulomb_torque_nm=s["controller.model_coulomb_torque_nm"],
        torque_limit_nm=s["controller.mpc_torque_limit_nm"],
        speed_limit_rad_s=abs(s["motion.speed_dps"]) * RAD * 1.05,
        step_s=s["controller.mpc_step_s"],
        horizon=s["controller.mpc_horizon"],
    ))


@dataclass(frozen=True)
class RunResult:
    """One closed-loop run: its arrays (SI units, from the engine), metrics and context."""

    scenario: str
    controller: str
    mode: str
    target_rad: float
    arrays: Mapping[str, np.ndarray]
    metrics: StopMetrics
    extras: Mapping[str, Any] = field(default_factory=dict)
    # run status: stopped, not_stopped, fault:<reason>, brake_fault (run_status), following_error (reach)
    status: str = "stopped"
    fault_time_s: float = math.nan  # first faulted sample [s], NaN without a fault
    # The brake monitor: its first suspicion (no fault: the drive's safe reaction) and its
    # confirmed BrakeFault [s from the run start], NaN without
    brake_suspect_time_s: float = math.nan
    brake_fault_time_s: float = math.nan
    moves: Sequence[Mapping[str, Any]] = ()  # per-move rows (move_rows) when motion.moves > 1
    # The last move's target neighbourhood (short, past) [deg] (predstop.reach), and the moves
    # (1-based) that came to rest outside their own
    target_band_deg: tuple[float, float] = (math.nan, math.nan)
    following_error_moves: tuple[int, ...] = ()
    # σ of the landing the stop predicted at its command (the last move's) [deg]; NaN when the
    # controller's landing is no prediction of its own (reactive, PID, ramp, blend, MPC)
    predicted_error_std_deg: float = math.nan
    # The last move's landing and its verdict against controller.tolerance_deg (landing.py):
    # landing, landing_reason, tolerance_met (every move's, for a sequence)
    landing: Mapping[str, Any] = field(default_factory=dict)
    warnings: tuple[str, ...] = ()  # one line each, for the CLI's stderr (tolerance below the floor)

    def summary(self) -> dict[str, Any]:
        """Flat metrics dict (JSON-ready); predicted_error_std_deg beside final_error_deg, the
        landing's fields (landing.py) after it."""
        out: dict[str, Any] = {"controller": self.controller, "mode": self.mode}
        for key, value in self.metrics.as_dict().items():
            out[key] = value
            if key == "final_error_deg":
                out["predicted_error_std_deg"] = _finite(self.predicted_error_std_deg)
                out.update(self.landing)
        out["status"] = self.status
        out["fault_time_s"] = self.fault_time_s if math.isfinite(self.fault_time_s) else None
        out.update(self.brake_json())
        out.update(self.extras)
        if self.moves:
            out.update(sequence_summary(self.moves))
        return out

    def to_json(self) -> dict[str, Any]:
        """summary() plus the target's neighbourhood and, for a sequence, "moves": one dict per
        move (move_rows)."""
        out = self.summary()
        out.update(self.reach_json())
        if self.moves:
            out["moves"] = [dict(m) for m in self.moves]
        return out

    def brake_json(self) -> dict[str, Any]:
        """The brake monitor's times [s from the run start, None without]: brake_suspect_time_s
        (its first suspicion, the safe reaction's start; no fault) and brake_fault_time_s (the
        confirmed fault, status `brake_fault`)."""
        return {"brake_suspect_time_s": _finite(self.brake_suspect_time_s),
                "brake_fault_time_s": _finite(self.brake_fault_time_s)}

    def reach_json(self) -> dict[str, Any]:
        """The JSON fields of predstop.reach: target_band_deg [short, past] and, for a sequence,
        following_error_moves."""
        out: dict[str, Any] = {"target_band_deg": [_finite(v) for v in self.target_band_deg]}
        if self.moves:
            out["following_error_moves"] = list(self.following_error_moves)
        return out

    def columns(self) -> dict[str, np.ndarray]:
        """Trajectory columns for CSV: time first, units in the names."""
        a = self.arrays
        n = len(a["t_s"])
        deg = 180.0 / math.pi
        return {
            "time_s": a["t_s"],
            "angle_deg": a["theta_rad"] * deg,
            "speed_dps": a["omega_rad_s"] * deg,
            "current_a": a["current_a"],
            "current_meas_a": a["current_meas_a"],
            "brake_torque_nm": a["brake_torque_nm"],
            "voltage_v": a["voltage_v"],
            "angle_meas_deg": a["theta_meas_rad"] * deg,
            "angle_est_deg": a["theta_est_rad"] * deg,
            "speed_est_dps": a["omega_est_rad_s"] * deg,
            "speed_ref_dps": a["speed_reference_rad_s"] * deg,
            "phase": a["phase"],
            "command": a["command_kind"],
            "target_deg": np.full(n, self.target_rad * deg),
            "command_time_s": np.full(n, self.metrics.command_time_s),
        } | (self._move_columns(n) if self.moves else {})

    def _move_columns(self, n: int) -> dict[str, np.ndarray]:
        """A sequence: each row's move index, target and command time (from the move's start)."""
        index = np.zeros(n, dtype=np.int64)
        target = np.full(n, math.nan)
        command = np.full(n, math.nan)
        for m in self.moves:
            rows = slice(m["first_sample"], m["first_sample"] + m["samples"])
            index[rows], target[rows] = m["move"], m["target_deg"]
            command[rows] = math.nan if m["command_time_s"] is None else m["start_time_s"] + m["command_time_s"]
        return {"move": index, "target_deg": target, "command_time_s": command}


def run(scenario: Scenario, controller: str | None = None, mode: str | None = None) -> RunResult:
    """Run one closed-loop simulation of `scenario` with `controller` (default: the scenario's)."""
    controller = controller or scenario["controller.kind"]
    mode = mode or scenario["controller.mode"]
    return run_config(scenario, build_config(scenario, controller, mode), controller, mode)


def run_config(scenario: Scenario, cfg: "_core.ExperimentConfig", controller: str, mode: str) -> RunResult:
    """run() with the engine configuration already built (build_config(scenario, controller, mode);
    a sweep builds it once and changes only cfg.simulation.seed between runs)."""
    mpc = build_mpc(scenario) if controller == "mpc" else None
    try:
        experiment = _core.Experiment(cfg)
    except _core.ParameterError as exc:
        raise scenario_error(exc) from None
    raw = experiment.run(mpc)
    arrays = {k: np.asarray(v) for k, v in raw.items() if isinstance(v, np.ndarray)}
    tolerance = float(scenario["controller.tolerance_deg"])
    moves = tuple(move_rows(raw["moves"], mode, tolerance)) if scenario["motion.moves"] > 1 else ()
    # A sequence: the run's metrics are its last move's, in time from that move's start.
    last = raw["moves"][-1]
    rows = slice(last["first_sample"], last["first_sample"] + last["samples"])
    t0 = float(last["start_time_s"])
    ramp_start = float(raw["ramp_start_time_s"]) - t0
    command_time = ramp_start if math.isfinite(ramp_start) else float(raw["brake_fire_time_s"]) - t0
    ramp_mask = None
    if math.isfinite(ramp_start):
        # The ramp: from its start while the controller commands a speed reference (Fig. 2–3).
        ramp_mask = ((arrays["t_s"][rows] - t0 >= ramp_start)
                     & (arrays["command_kind"][rows] == int(_core.CommandKind.SPEED_REFERENCE)))
    target_rad = float(last["target_rad"])
    metrics = compute_metrics(
        arrays["t_s"][rows] - t0, arrays["theta_rad"][rows], arrays["omega_rad_s"][rows], target_rad,
        float(raw["overshoot_rad"]),
        command_time_s=command_time, speed_reference_rad_s=arrays["speed_reference_rad_s"][rows],
        ramp_mask=ramp_mask, rest_window_s=scenario["simulation.settle_s"],
        cycle_time_s=float(last["stop_time_s"]),
    )
    extras: dict[str, Any] = {"cvode_steps": int(raw["cvode_steps"])}
    if mpc is not None:
        times = np.asarray(mpc.solve_times_s)
        extras["mpc_solves"] = int(times.size)
        extras["mpc_solve_time_median_s"] = float(np.median(times)) if times.size else math.nan
        extras["mpc_solve_time_p99_s"] = float(np.percentile(times, 99)) if times.size else math.nan
        extras["mpc_failures"] = mpc.failures
    fault_time = float(raw["fault_time_s"])
    status = run_status(metrics.at_rest, fault_time, int(raw["fault_decoder_flags"]), raw["fault_status"])
    band, missed = judge_reach(scenario, raw["moves"], arrays["theta_rad"], metrics.final_error_deg * RAD)
    if status == STOPPED and missed:
        status = FOLLOWING_ERROR
    landing = landing_fields(last, mode, tolerance, _finite(metrics.final_error_deg), metrics.at_rest)
    if moves:  # a sequence meets its tolerance when every move does
        verdicts = [m["tolerance_met"] for m in moves]
        landing["tolerance_met"] = None if tolerance <= 0.0 else all(verdicts)
    warning = tolerance_warning(raw["moves"], tolerance)
    return RunResult(scenario.name, controller, mode if controller == "predictive" else "-",
                     target_rad, arrays, metrics, extras, status=status, fault_time_s=fault_time,
                     brake_suspect_time_s=float(raw["brake_suspect_time_s"]),
                     brake_fault_time_s=float(raw["brake_fault_time_s"]), moves=moves,
                     target_band_deg=(band[0] / RAD, band[1] / RAD), following_error_moves=missed,
                     predicted_error_std_deg=float(raw["predicted_error_std_rad"]) / RAD,
                     landing=landing, warnings=(warning,) if warning else ())


def judge_reach(scenario: Scenario, moves: Sequence[Mapping[str, Any]], theta_rad: np.ndarray,
                last_final_error_rad: float) -> tuple[tuple[float, float], tuple[int, ...]]:
    """The last move's target neighbourhood (short, past) [rad] and the moves (1-based) whose
    shaft came to rest outside their own (predstop.reach), from the engine's per-move results
    (the last move's final error is the run's, `last_final_error_rad`, NaN when not at rest)."""
    band = (math.nan, math.nan)
    missed = []
    for n, m in enumerate(moves):
        error = last_final_error_rad if n == len(moves) - 1 else float(m["final_error_rad"])
        target = float(m["target_rad"])
        distance = target - float(theta_rad[int(m["first_sample"])])
        band = target_band_rad(scenario, float(m["cruise_speed_rad_s"]), distance)
        direction = math.copysign(1.0, distance if distance != 0.0 else float(m["cruise_speed_rad_s"]))
        if math.isfinite(error) and not reached(error, direction, band):
            missed.append(n + 1)
    return band, tuple(missed)


def _finite(x: float, scale: float = 1.0) -> float | None:
    return float(x) * scale if math.isfinite(x) else None


def move_rows(moves: Sequence[Mapping[str, Any]], mode: str = "brake",
              tolerance_deg: float = 0.0) -> list[dict[str, Any]]:
    """The engine's per-move results in scenario units (deg, s; NaN → None): move, target_deg,
    final_error_deg, predicted_error_std_deg (the band the stop predicted at its command, 1σ),
    landing, landing_reason, tolerance_met, creep_speed_dps and creep_settled (landing.py, against
    `tolerance_deg` in `mode`),
    overshoot_deg, at_rest, command_time_s, stop_time_s and cycle_time_s (from the move's start;
    cycle_time_s = stop_time_s, the move's whole time), the true brake torque and load of the move (drift), the true actuation of its stop
    (plant_dead_time_s, plant_brake_lag_s, plant_stop_brake_torque_nm, lining_temperature_rise_k:
    the actuation scatter), the brake monitor's suspicion and confirmed fault in the move's stop
    (brake_suspect_time_s, brake_fault_time_s, from the run start), and the braking model: the belief
    the stop used (model_*) and the learner's estimate after the move with its σ (estimate_*)."""
    deg = 180.0 / math.pi
    out = []
    for m in moves:
        b, e, sd = m["belief"], m["estimate"], m["estimate_std"]
        out.append({
            "move": int(m["move"]),
            "target_deg": float(m["target_rad"]) * deg,
            "final_error_deg": _finite(m["final_error_rad"], deg),
            "predicted_error_std_deg": _finite(m["predicted_error_std_rad"], deg),
            **landing_fields(m, mode, tolerance_deg, _finite(m["final_error_rad"], deg), bool(m["at_rest"])),
            "overshoot_deg": float(m["overshoot_rad"]) * deg,
            "at_rest": bool(m["at_rest"]),
            "command_time_s": _finite(m["command_time_s"]),
            "stop_time_s": _finite(m["stop_time_s"]),
            "cycle_time_s": _finite(m["stop_time_s"]),
            "start_time_s": float(m["start_time_s"]),
            "first_sample": int(m["first_sample"]),
            "samples": int(m["samples"]),
            "cruise_speed_dps": float(m["cruise_speed_rad_s"]) * deg,
            "plant_brake_torque_nm": float(m["plant_brake_torque_nm"]),
            "plant_load_torque_nm": float(m["plant_load_torque_nm"]),
            "plant_dead_time_s": _finite(m["plant_dead_time_s"]),
            "plant_brake_lag_s": _finite(m["plant_brake_lag_s"]),
            "plant_stop_brake_torque_nm": _finite(m["plant_stop_brake_torque_nm"]),
            "lining_temperature_rise_k": _finite(m["lining_temperature_rise_k"]),
            "fault_time_s": _finite(m["fault_time_s"]),
            "brake_suspect_time_s": _finite(m["brake_suspect_time_s"]),
            "brake_fault_time_s": _finite(m["brake_fault_time_s"]),
            "aim_offset_deg": float(m["aim_offset_rad"]) * deg,
            "model_deceleration_rad_s2": float(b.deceleration),
            "model_dead_time_s": float(b.dead_time),
            "model_brake_lag_s": float(b.brake_lag),
            "adaptation_status": m["adaptation_status"].name.lower(),
            "estimate_deceleration_rad_s2": float(e.deceleration),
            "estimate_dead_time_s": float(e.dead_time),
            "estimate_brake_lag_s": float(e.brake_lag),
            "estimate_deceleration_std_rad_s2": float(sd.deceleration),
            "estimate_dead_time_std_s": float(sd.dead_time),
            "estimate_brake_lag_std_s": float(sd.brake_lag),
            "estimate_deceleration_trend_rad_s2_per_stop": float(m["estimate_trend"]),
            "model_inertia_kgm2": float(m["model_inertia_kgm2"]),
            "model_load_torque_nm": float(m["model_load_torque_nm"]),
            "identified_inertia_kgm2": _finite(m["identified_inertia_kgm2"]),
            "identified_resisting_torque_nm": _finite(m["identified_resisting_torque_nm"]),
            "identified_inertia_std_kgm2": _finite(m["identified_inertia_std_kgm2"]),
            "identified_resisting_torque_std_nm": _finite(m["identified_resisting_torque_std_nm"]),
        })
    return out


def late_moves(count: int) -> range:
    """The moves a sequence is judged on once learned: the second half (6–10 of 10), 1-based."""
    return range(count // 2 + 1, count + 1)


def sequence_summary(moves: Sequence[Mapping[str, Any]]) -> dict[str, Any]:
    """One sweep row's view of a sequence: move count, the first move's error, and max |final
    error| over the late moves (late_moves(); None if one of them did not rest)."""
    late = [m for m in moves if m["move"] in late_moves(len(moves))]
    errors = [m["final_error_deg"] for m in late]
    return {
        "moves_run": len(moves),
        "first_move_final_error_deg": moves[0]["final_error_deg"],
        "late_moves_max_abs_error_deg": (max(abs(e) for e in errors)
                                          if errors and all(e is not None for e in errors) else None),
    }


def write_moves_csv(path: Path, result: RunResult) -> None:
    """One row per move (move_rows), atomically."""
    write_rows_csv(path, [dict(m) for m in result.moves])


STOPPED, NOT_STOPPED, BRAKE_FAULT = "stopped", "not_stopped", "brake_fault"


def fault_reason(decoder_flags: int, controller_status: "_core.Status") -> str:
    """Why a run faulted: the decoder's flags at the faulted sample (field_low, field_high,
    non_finite, out_of_range, not_configured; joined by "+"), else the controller's latched
    reason (e.g. non_finite_measurement), else "fault"."""
    names = [name.lower() for name, flag in _core.DecoderFlag.__members__.items() if decoder_flags & int(flag)]
    if names:
        return "+".join(names)
    if controller_status not in (_core.Status.OK, _core.Status.FAULT):
        return controller_status.name.lower()
    return "fault"


def run_status(at_rest: bool, fault_time_s: float, decoder_flags: int, controller_status: "_core.Status") -> str:
    """`fault:<reason>` (or `brake_fault`) after a fault, whether or not the shaft then rested;
    otherwise `stopped` when at rest at the end, `not_stopped` when still moving."""
    if math.isfinite(fault_time_s) or controller_status != _core.Status.OK:
        reason = fault_reason(decoder_flags, controller_status)
        return BRAKE_FAULT if reason == BRAKE_FAULT else f"fault:{reason}"
    return STOPPED if at_rest else NOT_STOPPED


def compare(scenario: Scenario, controllers: Sequence[str], mode: str | None = None) -> list[RunResult]:
    """Each controller on the same scenario and seed."""
    return [run(scenario, c, mode) for c in controllers]


RESULT_KEYS = ("controller", "overshoot_deg", "final_error_deg", "predicted_error_std_deg", "landing",
               "landing_reason", "tolerance_met", "creep_speed_dps", "creep_settled", "settle_time_s", "command_time_s", "stop_time_s", "cycle_time_s",
               "speed_tracking_error_pct")


def comparison_json(scenario: Scenario, results: Sequence[RunResult]) -> dict[str, Any]:
    """{"scenario": name, "results": [{controller, overshoot_deg, …}, …]} (NaN → null)."""
    rows = []
    for r in results:
        summary = r.summary()
        row = {k: summary[k] for k in RESULT_KEYS}
        row["mode"] = r.mode
        row["at_rest"] = summary["at_rest"]
        row["status"] = summary["status"]
        row["fault_time_s"] = summary["fault_time_s"]
        row.update(r.brake_json())
        row.update(r.reach_json())
        if r.moves:  # a sequence: its first and late moves, and every move
            row.update(sequence_summary(r.moves))
            row["moves"] = [dict(m) for m in r.moves]
        rows.append(row)
    return {"scenario": scenario.name, "seed": scenario["simulation.seed"], "results": rows}


def write_comparison(out_dir: Path, results: Sequence[RunResult]) -> list[Path]:
    """One trajectory CSV per controller and summary.csv in `out_dir` (created if needed)."""
    out_dir.mkdir(parents=True, exist_ok=True)
    written = []
    for r in results:
        path = out_dir / f"{r.controller}.csv"
        write_columns_csv(path, r.columns())
        written.append(path)
    summary = out_dir / "summary.csv"
    write_rows_csv(summary, [r.summary() for r in results])
    written.append(summary)
    return written


def _cell(value: Any, fmt: str) -> str:
    """`value` formatted with `fmt` (e.g. "9.3f"); a missing value is a right-aligned dash. A
    value wider than its column keeps one space before it, so columns never run together."""
    width = int(fmt.split(".")[0]) if fmt[0].isdigit() else 0
    if value is None or (isinstance(value, float) and math.isnan(value)):
        return "-".rjust(width)
    text = format(value, fmt)
    return text if text.startswith(" ") else " " + text


def format_moves_table(result: RunResult) -> str:
    """Plain-text table of a sequence, one row per move: error, overshoot, times, learned model."""
    head = (f"{'move':>5}{'target':>9}{'final err':>11}{'overshoot':>11}{'command':>9}{'stop':>9}"
            f"{'decel':>9}{'±':>7}{'τ_d':>8}{'±':>7}  rest")
    units = f"{'':>5}{'[deg]':>9}{'[deg]':>11}{'[deg]':>11}{'[s]':>9}{'[s]':>9}{'[rad/s²]':>9}{'':>7}{'[ms]':>8}{'[ms]':>7}"
    lines = [head, units]
    for m in result.moves:
        lines.append(
            f"{m['move']:>5}{_cell(m['target_deg'], '9.2f')}{_cell(m['final_error_deg'], '11.3f')}"
            f"{_cell(m['overshoot_deg'], '11.3f')}{_cell(m['command_time_s'], '9.4f')}{_cell(m['stop_time_s'], '9.3f')}"
            f"{_cell(m['estimate_deceleration_rad_s2'], '9.2f')}{_cell(m['estimate_deceleration_std_rad_s2'], '7.2f')}"
            f"{_cell(1e3 * m['estimate_dead_time_s'], '8.2f')}{_cell(1e3 * m['estimate_dead_time_std_s'], '7.2f')}"
            f"  {'yes' if m['at_rest'] else 'no'}")
    return "\n".join(lines)


def format_table(results: Sequence[RunResult]) -> str:
    """Plain-text metrics table, one row per run."""
    head = (f"{'controller':<12}{'mode':<6}{'overshoot':>11}{'final err':>11}{'settle':>9}"
            f"{'command':>9}{'stop':>9}{'track':>8}  status")
    units = f"{'':<18}{'[deg]':>11}{'[deg]':>11}{'[s]':>9}{'[s]':>9}{'[s]':>9}{'[%]':>8}"
    lines = [head, units]
    for r in results:
        m = r.metrics
        lines.append(
            f"{r.controller:<12}{r.mode:<6}{_cell(m.overshoot_deg, '11.3f')}{_cell(m.final_error_deg, '11.3f')}"
            f"{_cell(m.settle_time_s, '9.3f')}{_cell(m.command_time_s, '9.4f')}{_cell(m.stop_time_s, '9.3f')}"
            f"{_cell(m.speed_tracking_error_pct, '8.2f')}  {r.status}"
            + (f" at {r.fault_time_s:.4f} s" if math.isfinite(r.fault_time_s) else "")
        )
    return "\n".join(lines)
