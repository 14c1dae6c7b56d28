"""A validated scenario → the compiled engine's SI configuration (predstop._core.ExperimentConfig),
and an engine error → the scenario key that sets the field it names.

Both come from the key table (keys.py): a key with ``engine`` paths sets those fields through its
``si`` scale; the few fields that several keys (or the run's controller and mode) decide together are
the DERIVED rules below, each naming the key an engine error about it blames.
"""

from __future__ import annotations

import functools
import math
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from predstop import _core
from predstop.keys import AUTO, CONTROLLERS, KEYS, MODES, RAD, SCHEMA, Choice

SKIP = object()  # a derived rule that leaves its field at the engine's default


@dataclass(frozen=True)
class Derived:
    """An engine field computed from several keys: ``value(s, cfg)`` (SKIP: left as it is); an
    engine error naming ``engine`` is reported against the key ``blame``."""

    engine: str
    blame: str
    value: Callable[[Any, Any], Any]


def _load_kind(s) -> str:
    if s["load.spring_nm_per_rad"] > 0:
        return "SPRING"
    return {"none": "CONSTANT", "time": "STEP_AT_TIME", "angle": "STEP_AT_ANGLE"}[s["load.step_by"]]


def _sensor_model(s) -> str:
    return {"ideal": "IDEAL", "harmonic": "HARMONIC", "magpylib": "TABLE"}[s["magnet.model"]]


@functools.lru_cache(maxsize=8)
def _magpylib_table(diameter_mm: float, height_mm: float, polarization_t: float, air_gap_mm: float,
                    radial_offset_mm: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from predstop.magnet_field import cylinder_field_table

    return cylinder_field_table(diameter_mm, height_mm, polarization_t, air_gap_mm, radial_offset_mm, samples=720)


def _magnet_table(s, column: int) -> Any:
    """The magpylib field table (angle, bx, by)[column]; SKIP unless magnet.model = magpylib."""
    if s["magnet.model"] != "magpylib":
        return SKIP
    return _magpylib_table(s["magnet.diameter_mm"], s["magnet.height_mm"], s["magnet.polarization_t"],
                           s["magnet.air_gap_mm"], s["magnet.radial_offset_mm"])[column]


def _magnet_amplitude(s) -> Any:
    """A magpylib table's median |B| replaces magnet.amplitude_mt [T]."""
    if s["magnet.model"] != "magpylib":
        return SKIP
    _, bx, by = _magnet_table(s, 0), _magnet_table(s, 1), _magnet_table(s, 2)
    return float(np.median(np.hypot(bx, by)))


SPEED_DRAW_STREAM = 0x6D6F766573  # the per-move speed draw's own stream of simulation.seed


def move_speeds_dps(s) -> np.ndarray | None:
    """|cruise speed| of each move [deg/s] when motion.speed_random_max_dps > 0: uniform in
    [speed_random_min_dps, speed_random_max_dps], drawn from simulation.seed (same seed, same
    speeds); None otherwise (every move at motion.speed_dps)."""
    hi = s["motion.speed_random_max_dps"]
    if hi <= 0.0:
        return None
    rng = np.random.default_rng([s["simulation.seed"], SPEED_DRAW_STREAM])
    return rng.uniform(s["motion.speed_random_min_dps"], hi, s["motion.moves"])


def _move_speeds_rad_s(s) -> Any:
    speeds = move_speeds_dps(s)
    return SKIP if speeds is None else speeds * RAD


AUTO_MARGIN = 1.5  # simulation.duration_s = "auto": this many times the predicted move + stop
AUTO_EXTRA_S = 0.5  # … plus settle_s plus this [s]
AUTO_MAX_S = 600.0  # … bounded to this simulated time [s]
AUTO_MAX_SAMPLES = 1_000_000  # … and to this many samples (the run's buffers: ~0.1 GB)


def auto_duration_s(s) -> float:
    """The run length of simulation.duration_s = "auto" [s]: long enough for every feasible move to
    finish. The move: the start ramp to the cruise speed (capped at the motor's top speed on the
    supply, against friction and load), the cruise to the target; the stop: the longest of the
    brake stop (τ_d + τ_b + ω/decel with decel = (T_b + T_c − |T_L|)/J), the ramp mode (ω/a_r plus
    five time constants of its final approach) and the PID (five 1/kp). Times AUTO_MARGIN, plus
    settle_s and AUTO_EXTRA_S, at most AUTO_MAX_S and AUTO_MAX_SAMPLES samples. The engine ends a
    run once at rest for settle_s, so the margin costs nothing for a run that stops."""
    step = s["motion.step_deg"]
    distance = max(abs(s["motion.target_deg"]), 0.0 if step == AUTO else abs(step)) * RAD
    speed = abs(s["motion.speed_dps"]) * RAD
    if s["motion.speed_random_max_dps"] > 0.0:  # the slowest move takes longest
        speed = s["motion.speed_random_min_dps"] * RAD
    accel = s["motion.acceleration_dps2"] * RAD
    load = abs(s["load.torque_nm"]) + abs(s["load.step_torque_nm"]) + s["load.spring_nm_per_rad"] * distance
    kt, ke, r = s["motor.torque_constant_nm_per_a"], s["motor.back_emf_v_s_per_rad"], s["motor.resistance_ohm"]
    # Top speed on the supply: K_t (V − K_e ω)/R = T_c + B ω + |T_L|.
    top = (kt * s["motor.supply_v"] / r - s["plant.coulomb_torque_nm"] - load) / (kt * ke / r + s["plant.viscous_nms_per_rad"])
    if top > 0.0:
        speed = min(speed, top)
    ramp_distance = speed * speed / (2.0 * accel)
    if distance <= ramp_distance:
        move = math.sqrt(2.0 * distance / accel)
    else:
        move = speed / accel + (distance - ramp_distance) / speed
    inertia = s["plant.inertia_kgm2"]
    moves = s["motion.moves"] - 1  # the drift of the last move is the largest
    load += abs(s["load.change_per_move_nm"]) * moves
    brake = s["brake.torque_nm"] * min(1.0, (1.0 - s["brake.fade_per_move_pct"] / 100.0) ** moves)
    decel = (brake + s["plant.coulomb_torque_nm"] - load) / inertia
    brake_stop = s["brake.dead_time_s"] + s["brake.lag_s"] + (speed / decel if decel > 0.0 else AUTO_MAX_S)
    ramp_decel = s["controller.ramp_deceleration_dps2"] * RAD
    ramp_stop = speed / ramp_decel + 5.0 * math.sqrt(s["controller.ramp_final_band_deg"] * RAD / (2.0 * ramp_decel))
    pid_stop = 5.0 / s["controller.pid_kp_per_s"] if s["controller.pid_kp_per_s"] > 0.0 else 0.0
    duration = AUTO_MARGIN * (move + max(brake_stop, ramp_stop, pid_stop)) + s["simulation.settle_s"] + AUTO_EXTRA_S
    bound = min(AUTO_MAX_S, AUTO_MAX_SAMPLES / s["simulation.sample_rate_hz"])
    return min(duration, bound)


def run_duration_s(s) -> float:
    """simulation.duration_s, or auto_duration_s when it is "auto" [s]."""
    value = s["simulation.duration_s"]
    return auto_duration_s(s) if value == AUTO else float(value)


DERIVED: tuple[Derived, ...] = (
    Derived("plant.load.step_torque_nm", "load.step_torque_nm",
            lambda s, c: s["load.torque_nm"] + s["load.step_torque_nm"]),  # the load after the step
    Derived("plant.load.kind", "load.step_by", lambda s, c: _core.LoadKind.__members__[_load_kind(s)]),
    Derived("sensor.model", "magnet.model", lambda s, c: _core.SensorModel.__members__[_sensor_model(s)]),
    Derived("sensor.magnet.table_angle_rad", "magnet.model", lambda s, c: _magnet_table(s, 0)),
    Derived("sensor.magnet.table_bx_t", "magnet.model", lambda s, c: _magnet_table(s, 1)),
    Derived("sensor.magnet.table_by_t", "magnet.model", lambda s, c: _magnet_table(s, 2)),
    Derived("sensor.magnet.amplitude_t", "magnet.amplitude_mt", lambda s, c: _magnet_amplitude(s)),
    # The Kalman gate is on the normalized innovation |y|/√S; √S ≥ σ (= √r) and stays close to it
    # once converged, so outlier_gate_deg / σ keeps about the same gate in degrees as the tracking
    # observer's.
    Derived("kalman.measurement_noise", "observer.kalman_noise_deg_rms",
            lambda s, c: (s["observer.kalman_noise_deg_rms"] * RAD) ** 2),
    Derived("kalman.outlier_gate", "observer.outlier_gate_deg",
            lambda s, c: s["observer.outlier_gate_deg"] / s["observer.kalman_noise_deg_rms"]),
    Derived("pid.output_limit", "motion.speed_dps", lambda s, c: abs(s["motion.speed_dps"]) * RAD),
    Derived("simulation.duration_s", "simulation.duration_s", lambda s, c: run_duration_s(s)),
    Derived("simulation.sample_period_s", "simulation.sample_rate_hz",
            lambda s, c: 1.0 / s["simulation.sample_rate_hz"]),
    Derived("sequence.step_rad", "motion.step_deg",
            lambda s, c: 0.0 if s["motion.step_deg"] == AUTO else s["motion.step_deg"] * RAD),
    Derived("sequence.cruise_speeds_rad_s", "motion.speed_random_min_dps", lambda s, c: _move_speeds_rad_s(s)),
    # The landing's rest speed is the stop's (an engine default, not a key).
    Derived("blend.landing.rest_speed", "controller.blend_taper_speed_dps", lambda s, c: c.predictive.rest_speed),
)


def _engine_value(key, value: Any) -> Any:
    si = key.si.to_si(value)
    if isinstance(key.si, Choice) and key.si.enum:
        return getattr(_core, key.si.enum).__members__[si]
    return si


def _apply(obj: Any, tree: Mapping[str, Any]) -> None:
    """Set `tree`'s leaves on `obj`; each nested struct is read once, changed and written back."""
    for name, value in tree.items():
        if isinstance(value, dict):
            child = getattr(obj, name)
            _apply(child, value)
            value = child
        setattr(obj, name, value)


def _put(tree: dict[str, Any], path: str, value: Any) -> None:
    *parents, leaf = path.split(".")
    for part in parents:
        tree = tree.setdefault(part, {})
    tree[leaf] = value


def _controller_kind(controller: str, mode: str) -> Any:
    if controller == "predictive" and mode == "ramp":
        return _core.ControllerKind.RAMP
    return {"predictive": _core.ControllerKind.PREDICTIVE, "reactive": _core.ControllerKind.REACTIVE,
            "pid": _core.ControllerKind.PID, "mpc": _core.ControllerKind.CALLBACK}[controller]


def build_config(scenario, controller: str, mode: str) -> "_core.ExperimentConfig":
    """Translate a validated scenario (units in key names) into the engine's SI configuration:
    every key's ``engine`` fields through its scale, then the DERIVED fields, then the run's
    controller and mode."""
    if controller not in CONTROLLERS:
        raise _core.ParameterError(f"controller: unknown {controller!r} (choose from {', '.join(CONTROLLERS)})")
    if mode not in MODES:
        raise _core.ParameterError(f"mode: unknown {mode!r} (choose from {', '.join(MODES)})")
    cfg = _core.ExperimentConfig()
    tree: dict[str, Any] = {}
    for key in SCHEMA:
        if key.engine:
            value = _engine_value(key, scenario[key.path])
            for path in key.engine:
                _put(tree, path, value)
    for rule in DERIVED:
        value = rule.value(scenario, cfg)
        if value is not SKIP:
            _put(tree, rule.engine, value)
    # mode auto: the trim is available where the drive can trim; the engine chooses per move
    _put(tree, "blend.enabled", controller == "predictive" and (
        mode == "blend" or (mode == "auto" and bool(scenario["drive.can_trim"]))))
    _put(tree, "landing.automatic", controller == "predictive" and mode == "auto")
    _put(tree, "controller", _controller_kind(controller, mode))
    _apply(cfg, tree)
    return cfg


def _engine_names() -> dict[str, str]:
    """Every name the engine's errors use for a field (its dotted config path) → the key."""
    names: dict[str, str] = {}
    for key in SCHEMA:
        for path in (*key.engine, *key.errors):
            names.setdefault(path, key.path)
    for rule in DERIVED:
        names.setdefault(rule.engine, rule.blame)
    return names


ENGINE_KEYS: Mapping[str, str] = _engine_names()


def scenario_error(exc: Exception) -> Exception:
    """A ParameterError of the engine with its field (``exc.field``, the dotted engine-config path)
    renamed to the scenario key that sets it; ``.field`` of the result is that key."""
    field, reason = getattr(exc, "field", None), getattr(exc, "reason", None)
    if field is None or reason is None:  # raised with a message only
        field, sep, reason = str(exc).partition(": ")
        if not sep:
            return exc
    key = ENGINE_KEYS.get(field)
    if key is None:
        return exc
    note = " (sample_period = 1 / simulation.sample_rate_hz)" if "sample_period" in reason else ""
    return _core.ParameterError(f"{key}: {reason}{note}", key, reason + note)


__all__ = ["DERIVED", "ENGINE_KEYS", "KEYS", "build_config", "move_speeds_dps", "scenario_error"]
