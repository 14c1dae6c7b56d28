"""Offline identification of the braking model from recorded stops — the work behind
``predstop identify``.

A log is a CSV with ``time_s``, an angle column (``angle_meas_deg``, the measured angle of
``predstop run --csv``; else ``angle_deg``), the ``command`` column (CommandKind codes; a stop
starts where it turns to BRAKE or HOLD) and optionally ``command_time_s`` (the exact command
instant between samples) and ``current_a`` (the bridge's cut-off in the measured current,
``current_meas_a`` in predstop's own logs, dates each stop's dead time, as the engine's learner
does with BridgeCutoff). Each stop's braking phase goes through the core's
BrakingLearner (the lagged-brake transient of kinematics.hpp, fitted by robust Gauss–Newton), the
stops one after the other from the base scenario's belief, so the physics is the core's. With a
current column the cruise current gives the resisting torque (Coulomb + load, and viscous when the
stops span several speeds) and the start ramp the inertia (the core's DriveIdentifier on
K_t·i − T_resist = J·α). The result is a scenario file that ``extends`` the base with the
identified ``controller.model_*`` keys.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np
import tomli_w

from predstop import _core
from predstop.experiments import build_config
from predstop.output import atomic_writer
from predstop.scenario import DEFAULT_SCENARIO, Scenario, load_scenario
from predstop.tables import InputError, numeric_column, read_text_columns

DEG = 180.0 / math.pi
Z95 = 1.959963984540054  # two-sided 95 % quantile of the normal distribution
_STOP_KINDS = (int(_core.CommandKind.BRAKE), int(_core.CommandKind.HOLD))
_CRUISE_WINDOW_S = 0.06  # s of samples before the command that fix the cruise speed and noise
_REST_SAMPLES = 50       # samples at the end of a stop averaged into its rest angle
_CUTOFF_LEAD_SAMPLES = 10  # current samples before the command: the driven current the cut ends
# s: half window of the zero-phase smoothing of θ and i for α. α is θ differentiated twice: its
# noise (errors in the regressor) biases Ĵ low by 1/(1 + σ_α²/var α); at ±40 ms σ_α ≈ 0.4 rad/s²
# on `paper` (±15 ms: 4 rad/s², Ĵ −25 %).
_SG_HALF_WIDTH_S = 0.04


@dataclass(frozen=True)
class Quantity:
    """An identified value with its standard deviation and unit."""

    value: float
    std: float
    unit: str

    @property
    def ci95(self) -> tuple[float, float]:
        """Two-sided 95 % confidence interval (normal approximation)."""
        return (self.value - Z95 * self.std, self.value + Z95 * self.std)

    def to_dict(self) -> dict[str, Any]:
        low, high = self.ci95
        return {"value": self.value, "std": self.std, "ci95": [low, high], "unit": self.unit}


@dataclass(frozen=True)
class StopLog:
    """One stop read from a log (SI units)."""

    source: str
    command_time_s: float
    command_angle_rad: float
    command_speed_rad_s: float  # signed: its sign is the direction of the move
    noise_rad: float            # rms of the angle about the cruise line
    time_s: np.ndarray          # braking phase: from the command to the end of the stop
    angle_rad: np.ndarray
    rest_angle_rad: float       # NaN when the log ends before rest
    rest_samples: int
    cruise_current_a: float | None
    start_time_s: np.ndarray | None = None  # the move before the command, for the inertia
    start_angle_rad: np.ndarray | None = None
    start_current_a: np.ndarray | None = None
    # The measured current around the command, for the bridge's cut-off (the dead time).
    cutoff_time_s: np.ndarray | None = None
    cutoff_current_a: np.ndarray | None = None

    @property
    def direction(self) -> float:
        return 1.0 if self.command_speed_rad_s >= 0.0 else -1.0


@dataclass(frozen=True)
class StopFit:
    """What one stop told the learner."""

    source: str
    speed_dps: float
    samples: int
    residual_rms_deg: float
    noise_ratio: float
    alone_std: dict[str, float]  # σ of a, τ_d, τ_b from this stop alone
    rest_error_deg: float        # measured − fitted rest angle
    cutoff_dead_time_s: float = math.nan  # τ_d seen in the bridge's cut-off (NaN: not seen)


@dataclass(frozen=True)
class Identification:
    """The identified braking model, its uncertainty and the scenario keys it gives."""

    base: str
    sources: tuple[str, ...]
    deceleration: Quantity
    dead_time: Quantity
    brake_lag: Quantity
    brake_share: float
    stops: tuple[StopFit, ...]
    model_keys: dict[str, float]
    inertia: Quantity | None = None
    resisting_torque: Quantity | None = None
    viscous: Quantity | None = None
    notes: tuple[str, ...] = field(default_factory=tuple)

    def summary(self) -> dict[str, Any]:
        """JSON-ready summary (SI units, 95 % intervals)."""
        out: dict[str, Any] = {
            "base": self.base,
            "sources": list(self.sources),
            "deceleration_rad_s2": self.deceleration.to_dict(),
            "dead_time_s": self.dead_time.to_dict(),
            "brake_lag_s": self.brake_lag.to_dict(),
            "brake_share": self.brake_share,
            "stops": [
                {"source": s.source, "speed_dps": s.speed_dps, "samples": s.samples,
                 "residual_rms_deg": s.residual_rms_deg, "noise_ratio": s.noise_ratio,
                 "alone_std": s.alone_std, "rest_error_deg": s.rest_error_deg,
                 "cutoff_dead_time_s": None if math.isnan(s.cutoff_dead_time_s) else s.cutoff_dead_time_s}
                for s in self.stops
            ],
            "model_keys": {f"controller.{k}": v for k, v in self.model_keys.items()},
            "notes": list(self.notes),
        }
        for name, q in (("inertia_kgm2", self.inertia), ("resisting_torque_nm", self.resisting_torque),
                        ("viscous_nms_per_rad", self.viscous)):
            if q is not None:
                out[name] = q.to_dict()
        return out

    def to_toml(self) -> str:
        """A scenario file: ``extends`` the base, then the identified controller.model_* keys."""
        lines = [
            f"# predstop identify: braking model fitted from {len(self.stops)} stop(s) of "
            + ", ".join(Path(s).name for s in self.sources),
            f"# deceleration {_pm(self.deceleration, '.4g')} rad/s^2, dead time "
            f"{_pm(self.dead_time, '.4g', 1e3)} ms, brake lag {_pm(self.brake_lag, '.4g', 1e3)} ms "
            "(value ± 95 % half-width)",
        ]
        for note in self.notes:
            lines.append(f"# {note}")
        body = tomli_w.dumps({"extends": self.base, "controller": {k: float(v) for k, v in self.model_keys.items()}})
        return "\n".join(lines) + "\n\n" + body

    def format_table(self) -> str:
        """Human-readable report."""
        rows = [("deceleration", self.deceleration, "rad/s²", 1.0),
                ("dead time", self.dead_time, "ms", 1e3),
                ("brake lag", self.brake_lag, "ms", 1e3)]
        if self.inertia is not None:
            rows.append(("inertia", self.inertia, "kg·m²", 1.0))
        if self.resisting_torque is not None:
            rows.append(("T_c + T_L", self.resisting_torque, "N·m", 1.0))
        if self.viscous is not None:
            rows.append(("viscous B", self.viscous, "N·m·s/rad", 1.0))
        out = [f"{'quantity':<14}{'value':>12}{'95 % interval':>28}  unit"]
        for name, q, unit, scale in rows:
            low, high = q.ci95
            out.append(f"{name:<14}{q.value * scale:>12.5g}{f'[{low * scale:.5g}, {high * scale:.5g}]':>28}  {unit}")
        out.append("")
        out.append(f"{'stop':<28}{'speed °/s':>10}{'samples':>9}{'rms °':>9}{'rest err °':>11}{'σ τ_d ms':>10}")
        for s in self.stops:
            out.append(f"{Path(s.source).name[:27]:<28}{s.speed_dps:>10.1f}{s.samples:>9d}"
                       f"{s.residual_rms_deg:>9.4f}{s.rest_error_deg:>11.4f}{s.alone_std['dead_time_s'] * 1e3:>10.2f}")
        for note in self.notes:
            out.append(f"note: {note}")
        return "\n".join(out)


def _pm(q: Quantity, fmt: str, scale: float = 1.0) -> str:
    return f"{q.value * scale:{fmt}} ± {Z95 * q.std * scale:.2g}"


def read_stops(path: Path) -> list[StopLog]:
    """Every stop in a log (InputError naming the file and column when it cannot be read)."""
    path = Path(path)
    columns = read_text_columns(path)
    if not next(iter(columns.values()), []):
        raise InputError(f"{path}: no data rows")
    time = numeric_column(columns, "time_s", path)
    angle_name = "angle_meas_deg" if "angle_meas_deg" in columns else "angle_deg"
    if angle_name not in columns:
        raise InputError(f"{path}: missing column 'angle_meas_deg' (or 'angle_deg') (has {', '.join(columns)})")
    angle = numeric_column(columns, angle_name, path) / DEG
    command = numeric_column(columns, "command", path)
    command_time = numeric_column(columns, "command_time_s", path) if "command_time_s" in columns else None
    current = numeric_column(columns, "current_a", path) if "current_a" in columns else None
    # The cut-off is read in the drive's measured current (predstop's own logs have it apart from
    # the plant's current_a); a drive's log names its measured current current_a.
    cut_name = "current_meas_a" if "current_meas_a" in columns else "current_a"
    cut_current = numeric_column(columns, cut_name, path) if cut_name in columns else None
    if not np.all(np.isfinite(time)) or np.any(np.diff(time) <= 0.0):
        raise InputError(f"{path}: column 'time_s' must be finite and increasing")
    if not np.all(np.isfinite(command)):
        raise InputError(f"{path}: column 'command' has empty or non-finite cells")
    ts = float(np.median(np.diff(time))) if len(time) > 1 else 0.0
    is_stop = np.isin(command.astype(int), _STOP_KINDS)
    edges = [k for k in range(len(time)) if is_stop[k] and (k == 0 or not is_stop[k - 1])]
    if not edges:
        raise InputError(f"{path}: column 'command' never turns to a brake command "
                         f"({int(_core.CommandKind.BRAKE)} or {int(_core.CommandKind.HOLD)}): no stop to fit")
    stops = []
    for n, k in enumerate(edges):
        end = edges[n + 1] if n + 1 < len(edges) else len(time)
        # the stop lasts while the command stays a brake/hold command
        stay = np.nonzero(~is_stop[k:end])[0]
        if len(stay):
            end = k + int(stay[0])
        t_edge = float(time[k])
        if k > 0 and int(command[k - 1]) != int(_core.CommandKind.DRIVE):
            raise InputError(f"{path}: stop at t = {t_edge:.4f} s follows command {int(command[k - 1])}, not DRIVE "
                             f"({int(_core.CommandKind.DRIVE)}): only open-loop brake stops can be fitted")
        tc = t_edge
        if command_time is not None and math.isfinite(command_time[k]) and \
                t_edge - 1.5 * ts <= command_time[k] <= t_edge + 1.5 * ts:
            tc = float(command_time[k])  # the fire time between samples
        # The move starts where the stop before it ended (its first DRIVE sample), not at that
        # stop's command: its braking (K_t i = 0 at −44 rad/s²) read as the start ramp halved Ĵ.
        begin = 0
        if n > 0:
            after = np.nonzero(~is_stop[edges[n - 1]:k])[0]
            begin = edges[n - 1] + int(after[0]) if len(after) else k
        cruise = (time >= tc - _CRUISE_WINDOW_S) & (time < tc) & np.isfinite(angle)
        cruise[:begin] = False
        if np.count_nonzero(cruise) < 10:
            raise InputError(f"{path}: stop at t = {tc:.4f} s: fewer than 10 angle samples in the "
                             f"{_CRUISE_WINDOW_S * 1e3:.0f} ms before the command")
        tt, aa = time[cruise] - tc, angle[cruise]
        slope, intercept = np.polyfit(tt, aa, 1)
        resid = aa - (intercept + slope * tt)
        noise = max(float(np.sqrt(np.mean(resid**2))), 1e-6)
        if abs(slope) < 1e-3:
            raise InputError(f"{path}: stop at t = {tc:.4f} s: the shaft is not moving before the command")
        window = slice(k, end)
        bt, ba = time[window], angle[window]
        good = np.isfinite(ba)
        bt, ba = bt[good], ba[good]
        rest, rest_n = math.nan, 0
        tail = ba[-_REST_SAMPLES:]
        if len(ba) >= 2 * _REST_SAMPLES and float(np.ptp(tail)) < 10.0 * noise + 1e-9 and \
                abs(float(np.polyfit(np.arange(len(tail)), tail, 1)[0])) * len(tail) < 3.0 * noise:
            rest, rest_n = float(np.mean(tail)), len(tail)
        cruise_current = None
        start_t = start_a = start_i = None
        if current is not None:
            ci = current[cruise]
            if np.all(np.isfinite(ci)):
                cruise_current = float(np.mean(ci))
            move = slice(begin, k)
            if np.all(np.isfinite(current[move])) and np.all(np.isfinite(angle[move])):
                start_t, start_a, start_i = time[move], angle[move], current[move]
        cut_t = cut_i = None
        if cut_current is not None:
            around = slice(max(begin, k - _CUTOFF_LEAD_SAMPLES), end)
            ok = np.isfinite(cut_current[around])
            cut_t, cut_i = time[around][ok], cut_current[around][ok]
        stops.append(StopLog(
            source=str(path), command_time_s=tc, command_angle_rad=float(intercept),
            command_speed_rad_s=float(slope), noise_rad=noise, time_s=bt, angle_rad=ba,
            rest_angle_rad=rest, rest_samples=rest_n, cruise_current_a=cruise_current,
            start_time_s=start_t, start_angle_rad=start_a, start_current_a=start_i,
            cutoff_time_s=cut_t, cutoff_current_a=cut_i,
        ))
    return stops


def _learner_params(prior: "_core.BrakingModel", share: float) -> "_core.BrakingLearnerParams":
    p = _core.BrakingLearnerParams()
    p.prior = _core.BrakingModel(prior.deceleration, prior.dead_time, prior.brake_lag)
    # A broad belief: the base is a guess, the log decides.
    p.prior_std = _core.BrakingModel(0.5 * prior.deceleration, 0.02, 0.01)
    p.lower = _core.BrakingModel(0.05 * prior.deceleration, 0.0, 0.0)
    p.upper = _core.BrakingModel(20.0 * prior.deceleration, max(0.2, 2 * prior.dead_time),
                                 max(0.1, 2 * prior.brake_lag))
    p.drift_std = _core.BrakingModel(0.0, 0.0, 0.0)  # one plant over the whole log
    p.trend_prior_std = 0.0
    p.trend_drift_std = 0.0
    p.brake_share = min(max(share, 0.0), 1.0)
    return p


def _cutoff_params(config: "_core.ExperimentConfig", stops: Sequence[StopLog]) -> "_core.BridgeCutoffParams | None":
    """The cut-off detector for these logs: the engine's learner's settings for the base scenario
    (τ_e = L/R, the current sensor's noise and offset), Ts from the logs; None when a log has no
    current."""
    if any(s.cutoff_time_s is None or len(s.cutoff_time_s) < 2 for s in stops):
        return None
    p = _core.bridge_cutoff_params(config)
    p.sample_period = float(np.median(np.concatenate([np.diff(s.cutoff_time_s) for s in stops])))
    return p


def _observed_dead_time(stop: StopLog, params: "_core.BridgeCutoffParams") -> tuple[float, float] | None:
    """τ_d and its σ from the instant the bridge switched off in the stop's current, if seen."""
    cutoff = _core.BridgeCutoff(params)
    cutoff.arm(stop.command_time_s)
    for t, i in zip(stop.cutoff_time_s, stop.cutoff_current_a):
        cutoff.update(float(t), float(i))
        if cutoff.detected:
            return cutoff.dead_time, cutoff.cutoff_std
    return None


def _fit_braking(stops: Sequence[StopLog], prior: "_core.BrakingModel", share: float,
                 cutoff: "_core.BridgeCutoffParams | None" = None) -> tuple[Any, list[StopFit]]:
    p = _learner_params(prior, share)
    # The angle and speed at the command are fitted too; their priors only need to be generous.
    p.angle_prior_std = 0.01 + 10 * max(s.noise_rad for s in stops)
    p.speed_prior_std = 0.2 * max(abs(s.command_speed_rad_s) for s in stops) + 0.05
    learner = _core.BrakingLearner(p)
    fits = []
    for stop in stops:
        # The learner's noise model is the log's own: the scatter about the cruise line.
        rest_std = stop.noise_rad / math.sqrt(stop.rest_samples) if stop.rest_samples else 0.0
        learner.set_measurement_noise(stop.noise_rad, rest_std)
        status = learner.begin_stop(stop.command_time_s, stop.command_angle_rad, stop.command_speed_rad_s)
        if status != _core.Status.OK:
            raise InputError(f"{stop.source}: stop at t = {stop.command_time_s:.4f} s: {_core.status_message(status)}")
        # One dead time for bridge and brake (eq. 16): the cut dates the actuation, so the angle
        # samples are left to the lag and the deceleration (as the engine's learner does).
        observed = _observed_dead_time(stop, cutoff) if cutoff is not None else None
        if observed is not None:
            learner.observe_dead_time(*observed)
        learner.add_samples(stop.time_s, stop.angle_rad)
        status = learner.finish_stop(stop.rest_angle_rad)
        if status != _core.Status.OK:
            raise InputError(f"{stop.source}: stop at t = {stop.command_time_s:.4f} s: "
                             f"braking phase not usable ({_core.status_message(status)})")
        f = learner.last_fit()
        fits.append(StopFit(
            source=stop.source, speed_dps=stop.command_speed_rad_s * DEG, samples=f.samples,
            residual_rms_deg=f.residual_rms * DEG, noise_ratio=f.noise_ratio,
            alone_std={"deceleration_rad_s2": f.alone_std.deceleration, "dead_time_s": f.alone_std.dead_time,
                       "brake_lag_s": f.alone_std.brake_lag},
            rest_error_deg=(stop.rest_angle_rad - f.predicted_rest) * DEG if stop.rest_samples else math.nan,
            cutoff_dead_time_s=observed[0] if observed is not None else math.nan,
        ))
    return learner, fits


def _smooth(values: np.ndarray, half: int, derivative: int, ts: float) -> np.ndarray:
    """Zero-phase Savitzky–Golay (quadratic) smoothing or 2nd derivative over ±half samples."""
    x = np.arange(-half, half + 1, dtype=float)
    basis = np.vander(x, 3, increasing=True)  # 1, x, x²
    coeffs = np.linalg.pinv(basis)  # rows: c0, c1, c2
    kernel = coeffs[0] if derivative == 0 else 2.0 * coeffs[2] / ts**2
    out = np.convolve(values, kernel[::-1], mode="same")
    out[:half] = np.nan
    out[-half:] = np.nan
    return out


def _identify_drive(stops: Sequence[StopLog], scenario: Scenario, pred: Any) -> tuple[Quantity, Quantity, Quantity | None, list[str]]:
    """J from the start ramps (DriveIdentifier), T_c + T_L and B from the cruise currents."""
    notes = []
    kt = scenario["motor.torque_constant_nm_per_a"]
    speeds = np.array([abs(s.command_speed_rad_s) for s in stops])
    torques = np.array([kt * s.cruise_current_a * s.direction for s in stops])
    viscous: Quantity | None = None
    if len(stops) >= 2 and speeds.max() > 1.3 * speeds.min():
        design = np.column_stack([np.ones_like(speeds), speeds])
        coef, *_ = np.linalg.lstsq(design, torques, rcond=None)
        dof = max(len(stops) - 2, 1)
        resid = torques - design @ coef
        sigma2 = max(float(resid @ resid) / dof, (1e-3 * float(np.mean(np.abs(torques))) + 1e-9) ** 2)
        cov = sigma2 * np.linalg.inv(design.T @ design)
        t0, b = float(coef[0]), float(coef[1])
        if b < 0.0:
            notes.append(f"viscous fit negative ({b:.3g} N·m·s/rad): kept the base's")
            b = pred.viscous_coefficient
            t0 = float(np.mean(torques - b * speeds))
            viscous = None
        else:
            viscous = Quantity(b, math.sqrt(cov[1, 1]), "N·m·s/rad")
        resist = Quantity(t0, math.sqrt(cov[0, 0]), "N·m")
    else:
        b = pred.viscous_coefficient
        t0 = float(np.mean(torques - b * speeds))
        spread = float(np.std(torques)) / math.sqrt(len(torques)) if len(torques) > 1 else 0.0
        resist = Quantity(t0, max(spread, 1e-3 * abs(t0) + 1e-9), "N·m")
        notes.append("viscous friction not identifiable (stops at one speed): kept the base's")
    # Inertia: eq. 1 over each move's start ramp, α and i smoothed by the same zero-phase filter.
    estimates = []
    for stop in stops:
        if stop.start_time_s is None or len(stop.start_time_s) < 60:
            continue
        ts = float(np.median(np.diff(stop.start_time_s)))
        half = max(int(round(_SG_HALF_WIDTH_S / ts)), 3)
        alpha = _smooth(stop.start_angle_rad, half, 2, ts)
        speed = np.gradient(_smooth(stop.start_angle_rad, half, 0, ts), ts)
        current = _smooth(stop.start_current_a, half, 0, ts)
        # Eq. 1 holds once the shaft has broken away (stiction before): keep the samples whose
        # whole smoothing window lies in motion, so θ, i and sign ω see the same filter.
        moving = np.abs(stop.start_angle_rad - stop.start_angle_rad[0]) > 5.0 * stop.noise_rad
        in_motion = _smooth(moving.astype(float), half, 0, ts) > 0.999
        keep = np.isfinite(alpha) & np.isfinite(current) & np.isfinite(speed) & in_motion
        p = _core.DriveIdentifierParams()
        p.torque_constant = kt
        p.inertia_prior = pred.inertia
        p.inertia_prior_std = pred.inertia
        p.inertia_min = 0.1 * pred.inertia
        p.inertia_max = 10.0 * pred.inertia
        p.resisting_prior = min(max(t0, -0.5 * pred.brake_torque), 0.5 * pred.brake_torque)
        p.resisting_prior_std = abs(t0) + pred.brake_torque
        p.resisting_min = -pred.brake_torque
        p.resisting_max = pred.brake_torque
        p.forgetting = 1.0
        p.current_filter_time = 0.0
        p.sample_period = ts
        p.min_speed = 0.0
        p.outlier_gate = 0.0
        resid_noise = float(np.nanstd(np.diff(current[keep]))) / math.sqrt(2) if np.count_nonzero(keep) > 3 else 0.01
        p.current_noise_std = max(resid_noise, 1e-4)
        ident = _core.DriveIdentifier(p)
        ident.update_many(stop.start_time_s[keep], speed[keep], alpha[keep], current[keep])
        if ident.updates > 20:
            estimates.append((ident.inertia, ident.inertia_std))
    if not estimates:
        notes.append("inertia not identifiable (no start ramp with current in the log): kept the base's")
        inertia = Quantity(pred.inertia, 0.0, "kg·m²")
    else:
        values = np.array([e[0] for e in estimates])
        stds = np.array([max(e[1], 1e-12) for e in estimates])
        w = 1.0 / stds**2
        mean = float(np.sum(w * values) / np.sum(w))
        spread = float(np.std(values)) / math.sqrt(len(values)) if len(values) > 1 else 0.0
        inertia = Quantity(mean, max(math.sqrt(1.0 / float(np.sum(w))), spread), "kg·m²")
    return inertia, resist, viscous, notes


def identify(inputs: Sequence[Path | str], base: str = DEFAULT_SCENARIO) -> Identification:
    """Fit the braking model (and, with current, J, T_c + T_L, B) from the stops in `inputs`."""
    if not inputs:
        raise InputError("identify: no input log given")
    scenario = load_scenario(base)
    config = build_config(scenario, "predictive", "brake")
    pred = _core.prepared(config).predictive  # the belief's braking model
    stops: list[StopLog] = []
    for path in inputs:
        stops.extend(read_stops(Path(path)))
    directions = {s.direction for s in stops}
    dir0 = stops[0].direction
    prior = _core.braking_model_of(pred, dir0)
    notes: list[str] = []
    have_current = all(s.cruise_current_a is not None for s in stops)
    inertia = resist = viscous = None
    share = _core.brake_share_of(pred, dir0)
    cutoff = _cutoff_params(config, stops)
    learner, fits = _fit_braking(stops, prior, share, cutoff)
    if have_current:
        inertia, resist, viscous, drive_notes = _identify_drive(stops, scenario, pred)
        notes += drive_notes
        # The share of the deceleration that lags follows from T_b = J·a − T_resist: refit with it.
        b = viscous.value if viscous is not None else pred.viscous_coefficient
        mean_speed = float(np.mean([abs(s.command_speed_rad_s) for s in stops]))
        a = learner.model().deceleration
        tb = inertia.value * a - resist.value - b * mean_speed
        if tb > 0.0:
            share = tb / (inertia.value * a)
            learner, fits = _fit_braking(stops, prior, share, cutoff)
    else:
        notes.append("no current_a column: inertia, Coulomb and viscous kept from the base "
                     "(only their ratio to the brake torque matters for the stop)")
    seen = sum(not math.isnan(f.cutoff_dead_time_s) for f in fits)
    if cutoff is not None:
        notes.append(f"dead time dated by the bridge's cut-off in the measured current in {seen} of "
                     f"{len(fits)} stop(s)")
    if len(directions) > 1:
        notes.append("stops in both directions: one model for both (a load along θ is folded into T_c)")
    model = learner.model()
    sd = learner.std_dev()
    keys: dict[str, float] = {}
    if have_current and inertia is not None and resist is not None:
        b = viscous.value if viscous is not None else pred.viscous_coefficient
        mean_speed = float(np.mean([abs(s.command_speed_rad_s) for s in stops]))
        tb = inertia.value * model.deceleration - resist.value - b * mean_speed
        coulomb = max(resist.value, 0.0)
        if resist.value < 0.0:
            notes.append(f"T_c + T_L = {resist.value:.3g} N·m < 0 (the load drives): model Coulomb set to 0")
        keys["model_inertia_kgm2"] = inertia.value
        keys["model_brake_torque_nm"] = max(tb + (resist.value - coulomb), 1e-9)
        keys["model_coulomb_torque_nm"] = coulomb
        keys["model_viscous_nms_per_rad"] = b
    else:
        adapted = _core.with_braking_model(pred, model, dir0)
        keys["model_brake_torque_nm"] = adapted.brake_torque
    keys["model_dead_time_s"] = model.dead_time
    keys["model_brake_lag_s"] = model.brake_lag
    return Identification(
        base=base, sources=tuple(str(p) for p in inputs),
        deceleration=Quantity(model.deceleration, sd.deceleration, "rad/s²"),
        dead_time=Quantity(model.dead_time, sd.dead_time, "s"),
        brake_lag=Quantity(model.brake_lag, sd.brake_lag, "s"),
        brake_share=share, stops=tuple(fits), model_keys=keys,
        inertia=inertia, resisting_torque=resist, viscous=viscous, notes=tuple(notes),
    )


def identify_to_file(inputs: Sequence[Path | str], output: Path, base: str = DEFAULT_SCENARIO) -> Identification:
    """identify() and write the scenario file atomically; the file is checked to load."""
    result = identify(inputs, base)
    # The fragment must load as a scenario: check its keys on the base before anything is written.
    load_scenario(base, [f"controller.{k}={v!r}" for k, v in result.model_keys.items()])
    with atomic_writer(output) as out:
        out.write(result.to_toml())
    return result
