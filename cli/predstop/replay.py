"""Replay of a recorded sensor log — the work behind ``predstop replay``. The log's samples go
through the real-time pipeline of the core (predstop._core.replay, one C++ loop): the decoder when
raw field columns ``bx``, ``by`` are given (with a calibration), else the measured angle; the
scenario's observer; the predictive stop with the scenario's controller belief. Per sample it
writes θ̂, ω̂, ε̂, the predicted event time, the command instant the stop would fire and the
predicted rest angle.

Input columns (those ``predstop run --csv`` writes, time first, units in names): ``time_s``
(evenly spaced: the sample period of the replay), ``angle_meas_deg`` (or ``angle_deg``) or
``bx``/``by``; ``current_meas_a`` (needed by the current observer and the drive-aware stop);
optionally ``speed_ref_dps`` (the drive's speed reference; without it the drive's start ramp is
rebuilt from the scenario's motion keys — the PI integrator is always rebuilt from the
reference and ω̂ by the drive's own PI), ``command`` (the recorded CommandKind codes) and
``command_time_s`` (the recorded command instant) for the comparison with the recorded stop."""

from __future__ import annotations

import math
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np

from predstop import _core
from predstop.calibration_files import read_calibration
from predstop.engine_config import build_config, scenario_error
from predstop.output import write_columns_csv
from predstop.errors import ScenarioError
from predstop.scenario import Scenario
from predstop.tables import InputError, numeric_column, read_text_columns

RAD = math.pi / 180.0
DEG = 180.0 / math.pi
UNIFORM_TOLERANCE = 1e-6  # largest |Δt − Ts| / Ts of an evenly spaced log [1]
# A step also carries the stamps' own rounding: each parsed stamp is off by up to ½ ulp, the mean
# period's difference by another, so |Δt − Ts| may reach ~2 ulp(max |t|) even for an exact log
# (1.9e-9 s at t = 1e7 s: 1.9e-6 of Ts = 1 ms); STAMP_ULPS of them are allowed on top [ulp].
STAMP_ULPS = 4.0
STOP_CODES = (int(_core.CommandKind.BRAKE), int(_core.CommandKind.HOLD))


@dataclass(frozen=True)
class ReplayResult:
    """The replayed pipeline over one log: per-sample columns and the latched stop."""

    columns: dict[str, np.ndarray]
    target_deg: float
    sample_period_s: float
    command_time_s: float  # command instant of the replayed stop, NaN without [s]
    rest_angle_deg: float  # its predicted rest angle, NaN without [deg]
    recorded_command_time_s: float  # the log's command instant, NaN without a command column [s]
    recorded_rest_angle_deg: float  # the log's last measured angle, NaN without a command column [deg]
    status: str  # "ok", or the controller's fault reason
    fault_time_s: float = math.nan  # first faulted sample, NaN without a fault [s]

    def summary(self) -> dict[str, Any]:
        """Flat dict (NaN → None): the replayed and the recorded stop and their differences."""
        def clean(v: float) -> float | None:
            return None if not math.isfinite(v) else v

        out: dict[str, Any] = {
            "samples": int(len(self.columns["time_s"])),
            "sample_period_s": self.sample_period_s,
            "target_deg": self.target_deg,
            "command_time_s": clean(self.command_time_s),
            "rest_angle_deg": clean(self.rest_angle_deg),
            "status": self.status,
            "fault_time_s": clean(self.fault_time_s),
        }
        if math.isfinite(self.recorded_command_time_s) or math.isfinite(self.recorded_rest_angle_deg):
            dt = self.command_time_s - self.recorded_command_time_s
            out["recorded_command_time_s"] = clean(self.recorded_command_time_s)
            out["recorded_rest_angle_deg"] = clean(self.recorded_rest_angle_deg)
            out["command_time_difference_s"] = clean(dt)
            out["command_time_difference_samples"] = clean(dt / self.sample_period_s)
            out["rest_angle_difference_deg"] = clean(self.rest_angle_deg - self.recorded_rest_angle_deg)
        return out

    def format(self) -> str:
        """Plain-text report of the replayed stop (and the recorded one, when known)."""
        s = self.summary()

        def num(v: float | None, fmt: str) -> str:
            return "-" if v is None else format(v, fmt)

        status = self.status if math.isnan(self.fault_time_s) else f"fault:{self.status} at {self.fault_time_s:.6f} s"
        lines = [f"replayed {s['samples']} samples (Ts {self.sample_period_s:g} s), target {self.target_deg:g} deg, "
                 f"status {status}"]
        if s["command_time_s"] is None and self.status != "ok":
            lines.append("no stop predicted before the fault (the controller braked at the fault)")
        else:
            lines.append(f"predicted command instant {num(s['command_time_s'], '.6f')} s, "
                         f"predicted rest angle {num(s['rest_angle_deg'], '.4f')} deg")
        if "recorded_command_time_s" in s:
            lines.append(f"recorded  command instant {num(s['recorded_command_time_s'], '.6f')} s, "
                         f"rest angle {num(s['recorded_rest_angle_deg'], '.4f')} deg")
            lines.append(f"difference (predicted - recorded): {num(s['command_time_difference_s'], '+.6f')} s "
                         f"({num(s['command_time_difference_samples'], '+.3f')} samples), "
                         f"{num(s['rest_angle_difference_deg'], '+.4f')} deg")
        return "\n".join(lines)


def _sample_period(t: np.ndarray, path: Path) -> float:
    if not np.all(np.isfinite(t)):
        row = int(np.flatnonzero(~np.isfinite(t))[0]) + 2
        raise InputError(f"{path}: column 'time_s', row {row}: not a finite time")
    if t.size < 2:
        raise InputError(f"{path}: column 'time_s': at least two samples are needed")
    steps = np.diff(t)
    if np.any(steps <= 0.0):
        row = int(np.flatnonzero(steps <= 0.0)[0]) + 3
        raise InputError(f"{path}: column 'time_s', row {row}: times must increase")
    ts = float((t[-1] - t[0]) / (t.size - 1))
    worst = int(np.argmax(np.abs(steps - ts)))
    resolution = float(np.spacing(np.max(np.abs(t))))  # ulp of the largest stamp [s]
    if abs(steps[worst] - ts) > UNIFORM_TOLERANCE * ts + STAMP_ULPS * resolution:
        raise InputError(f"{path}: column 'time_s', row {worst + 3}: not evenly spaced "
                         f"(step {steps[worst]:.9g} s, mean {ts:.9g} s)")
    return ts


def replay(scenario: Scenario, input_path: Path, calibration_path: Path | None = None) -> ReplayResult:
    """Replay the log in `input_path` with `scenario`'s observer and predictive stop (brake mode)."""
    if scenario["controller.mode"] != "brake":
        raise ScenarioError("controller.mode", "replay runs the predictive stop in brake mode (not ramp)")
    input_path = Path(input_path)
    cols = read_text_columns(input_path)
    if not next(iter(cols.values()), []):
        raise InputError(f"{input_path}: no data rows")
    t = numeric_column(cols, "time_s", input_path)
    ts = _sample_period(t, input_path)
    field = "bx" in cols or "by" in cols
    decoder = None
    angle = bx = by = None
    if field:
        bx, by = numeric_column(cols, "bx", input_path), numeric_column(cols, "by", input_path)
        if calibration_path is None:
            raise InputError(f"{input_path}: columns bx, by need --calibration (a JSON from predstop calibrate)")
        decoder = _core.MagnetDecoderParams()
        decoder.calibration = read_calibration(calibration_path)._to_core()
    else:
        if calibration_path is not None:
            raise InputError(f"{input_path}: --calibration given but the log has no bx, by columns")
        name = "angle_meas_deg" if "angle_meas_deg" in cols else "angle_deg"
        angle = numeric_column(cols, name, input_path) * RAD
    needs_current = scenario["observer.kind"] == "current" or scenario["controller.predictor"] == "drive"
    current = None
    if "current_meas_a" in cols:
        current = numeric_column(cols, "current_meas_a", input_path)
    elif needs_current:
        raise InputError(f"{input_path}: missing column 'current_meas_a' (observer.kind = "
                         f"{scenario['observer.kind']}, controller.predictor = {scenario['controller.predictor']} "
                         "use the measured current; or replay with --set observer.kind=tracking "
                         "--set controller.predictor=constant_speed)")
    reference = numeric_column(cols, "speed_ref_dps", input_path) * RAD if "speed_ref_dps" in cols else None

    cfg = build_config(scenario, "predictive", "brake")
    sim = cfg.simulation
    sim.sample_period_s = ts
    sim.duration_s = max(sim.duration_s, float(t[-1] - t[0]) + ts)
    cfg.simulation = sim
    try:
        raw = _core.replay(cfg, t, angle_rad=angle, bx=bx, by=by, current_a=current,
                           speed_reference_rad_s=reference, decoder=decoder)
    except _core.ParameterError as exc:
        raise scenario_error(exc) from None

    target_deg = cfg.target_rad * DEG
    command_time = float(raw["command_time_s"])
    rest_angle = float(raw["command_rest_angle_rad"]) * DEG
    phase = np.asarray(raw["phase"]).astype(np.int64)
    faulted = phase == int(_core.StopPhase.FAULT)
    fire_time = np.asarray(raw["fire_time_s"], dtype=float).copy()
    rest = np.asarray(raw["rest_angle_rad"], dtype=float) * DEG
    # A faulted sample brakes at once: its command instant is the fault's and its rest angle a
    # placeholder (the last angle), neither a prediction. A stop first commanded by the fault
    # (no prediction before it) reports no command instant or rest angle, only the fault's time.
    fire_time[faulted] = math.nan
    rest[faulted] = math.nan
    first = int(raw["command_sample"])
    if first >= 0 and faulted[first]:
        command_time = rest_angle = math.nan
    fed = np.asarray(raw["angle_rad"]) * DEG
    columns: dict[str, np.ndarray] = {
        "time_s": t,
        "angle_meas_deg": fed,
        "angle_est_deg": np.asarray(raw["theta_est_rad"]) * DEG,
        "speed_est_dps": np.asarray(raw["omega_est_rad_s"]) * DEG,
        "accel_est_dps2": np.asarray(raw["alpha_est_rad_s2"]) * DEG,
        "event_time_s": np.asarray(raw["event_time_s"]),
        "fire_time_s": fire_time,
        "rest_angle_deg": rest,
        "command": np.asarray(raw["command_kind"]).astype(np.int64),
        "phase": phase,
        "flags": np.asarray(raw["decoder_flags"]).astype(np.int64),
        "target_deg": np.full(t.size, target_deg),
        "command_time_s": np.full(t.size, command_time),
    }
    recorded_time = recorded_rest = math.nan
    if "command" in cols:
        codes = numeric_column(cols, "command", input_path)
        stops = np.flatnonzero(np.isin(codes, STOP_CODES))
        if "command_time_s" in cols:
            recorded_time = float(numeric_column(cols, "command_time_s", input_path)[0])
        elif stops.size:
            recorded_time = float(t[stops[0]])
        finite = fed[np.isfinite(fed)]
        recorded_rest = float(finite[-1]) if stops.size and finite.size else math.nan
    status = raw["fault_status"]
    return ReplayResult(columns=columns, target_deg=target_deg, sample_period_s=ts, command_time_s=command_time,
                        rest_angle_deg=rest_angle,
                        recorded_command_time_s=recorded_time, recorded_rest_angle_deg=recorded_rest,
                        status="ok" if status == _core.Status.OK else status.name.lower(),
                        fault_time_s=float(raw["fault_time_s"]))


def replay_csv(scenario: Scenario, input_path: Path, csv_path: Path,
               calibration_path: Path | None = None) -> ReplayResult:
    """replay() and write its per-sample columns to `csv_path` (atomically; NaN → empty cell)."""
    result = replay(scenario, input_path, calibration_path)
    write_columns_csv(csv_path, result.columns, nan_as="")
    return result
