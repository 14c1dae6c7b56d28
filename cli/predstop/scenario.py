"""Scenarios: TOML files whose keys carry their units, validated against one schema.

A scenario is a set of sections (motion, plant, motor, drive, brake, load, sensor, observer,
controller, simulation). Built-ins ship in ``predstop/scenarios``; a built-in may start with
``extends = "paper"`` and list only what differs. ``--set section.key=value`` overrides apply last.
"""

from __future__ import annotations

import difflib
import math
import reprlib
import tomllib
from collections.abc import Iterable, Mapping
from dataclasses import dataclass
from importlib import resources
from pathlib import Path
from typing import Any

from predstop.errors import ScenarioError

DEFAULT_SCENARIO = "paper"
CONTROLLERS: tuple[str, ...] = ("reactive", "predictive", "pid", "mpc")
MODES: tuple[str, ...] = ("brake", "ramp", "blend")
OBSERVERS: tuple[str, ...] = ("tracking", "kalman", "current")
PREDICTORS: tuple[str, ...] = ("drive", "constant_speed")
AUTO = "auto"  # a key declared with auto=True takes this string: predstop derives the value
INT_LIMIT = 2**63 - 1  # integer keys without their own maximum stay within a signed 64-bit int
MAX_SCENARIO_BYTES = 1 << 20  # a scenario file is a page of TOML; refuse anything over 1 MiB

_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxstring, _REPR.maxother = 3, 6, 60, 60


def _show(value: Any) -> str:
    """A short repr for error messages: deep or huge values are abbreviated."""
    return _REPR.repr(value)


@dataclass(frozen=True)
class Key:
    """One scenario key: its type, unit, allowed range and meaning."""

    section: str
    name: str
    kind: type
    unit: str
    help: str
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] | None = None
    auto: bool = False  # also accepts the string "auto" (AUTO): derived where it is used

    @property
    def path(self) -> str:
        return f"{self.section}.{self.name}"

    def check(self, value: Any) -> Any:
        """Return the value converted to this key's type, or raise ScenarioError naming it."""
        if self.auto and value == AUTO:
            return AUTO
        if self.kind is bool:
            if not isinstance(value, bool):
                raise ScenarioError(self.path, f"expected true or false, got {_show(value)}")
            return value
        if self.kind is str:
            if not isinstance(value, str):
                raise ScenarioError(self.path, f"expected a string, got {_show(value)}")
            if self.choices is not None and value not in self.choices:
                raise ScenarioError(self.path, f"must be one of {', '.join(self.choices)} (got {_show(value)})")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(self.path, f"expected a number [{self.unit}], got {_show(value)}")
        if self.kind is int:
            if isinstance(value, float) and not value.is_integer():
                raise ScenarioError(self.path, f"expected an integer, got {_show(value)}")
            value = int(value)
            if self.maximum is None and abs(value) > INT_LIMIT:
                raise ScenarioError(self.path, f"must be an integer of magnitude <= {INT_LIMIT} (got {_show(value)})")
        else:
            value = float(value)
            if not math.isfinite(value):
                raise ScenarioError(self.path, f"must be finite (got {_show(value)})")
        if self.minimum is not None:
            if self.exclusive_minimum and not value > self.minimum:
                raise ScenarioError(self.path, f"must be > {self.minimum:g} [{self.unit}] (got {_show(value)})")
            if not self.exclusive_minimum and not value >= self.minimum:
                raise ScenarioError(self.path, f"must be >= {self.minimum:g} [{self.unit}] (got {_show(value)})")
        if self.maximum is not None and not value <= self.maximum:
            raise ScenarioError(self.path, f"must be <= {self.maximum:g} [{self.unit}] (got {_show(value)})")
        return value


def _k(section: str, name: str, kind: type, unit: str, help: str, **limits: Any) -> Key:
    return Key(section, name, kind, unit, help, **limits)


POS = {"minimum": 0.0, "exclusive_minimum": True}
NONNEG = {"minimum": 0.0}

SCHEMA: tuple[Key, ...] = (
    _k("motion", "target_deg", float, "deg", "target angle θ_ref; every move starts at rest at 0°"),
    _k("motion", "speed_dps", float, "deg/s", "cruise speed; its sign is the direction of motion"),
    _k("motion", "acceleration_dps2", float, "deg/s²", "start-up ramp of the speed reference", **POS),
    _k("motion", "moves", int, "1", "consecutive moves of one run, each from rest where the last ended", minimum=1, maximum=10000),
    _k("motion", "step_deg", float, "deg", "target step per move (target_m = target_deg + (m−1)·step); \"auto\": target_deg",
       auto=True),
    _k("motion", "speed_random_min_dps", float, "deg/s", "moves > 1: |cruise speed| per move drawn in [min, max] (seeded)", **NONNEG),
    _k("motion", "speed_random_max_dps", float, "deg/s", "upper end of the per-move speed draw; 0: every move at speed_dps", **NONNEG),
    _k("plant", "inertia_kgm2", float, "kg·m²", "rotor + load inertia J", **POS),
    _k("plant", "viscous_nms_per_rad", float, "N·m·s/rad", "viscous friction B", **NONNEG),
    _k("plant", "coulomb_torque_nm", float, "N·m", "LuGre Coulomb friction T_c", **NONNEG),
    _k("plant", "static_torque_nm", float, "N·m", "LuGre static (breakaway) friction T_s >= T_c", **NONNEG),
    _k("plant", "stribeck_speed_dps", float, "deg/s", "LuGre Stribeck speed ω_s", **POS),
    _k("plant", "bristle_stiffness_nm_per_rad", float, "N·m/rad", "LuGre bristle stiffness σ0", **POS),
    _k("plant", "bristle_damping_nms_per_rad", float, "N·m·s/rad", "LuGre bristle damping σ1", **NONNEG),
    _k("motor", "resistance_ohm", float, "Ω", "winding resistance R", **POS),
    _k("motor", "inductance_h", float, "H", "winding inductance L", **POS),
    _k("motor", "torque_constant_nm_per_a", float, "N·m/A", "torque constant K_t", **POS),
    _k("motor", "back_emf_v_s_per_rad", float, "V·s/rad", "back-EMF constant K_e", **POS),
    _k("motor", "supply_v", float, "V", "drive supply; the voltage saturates at ±supply", **POS),
    _k("drive", "speed_kp_v_s_per_rad", float, "V·s/rad", "PI speed loop proportional gain", **NONNEG),
    _k("drive", "speed_ki_v_per_rad", float, "V/rad", "PI speed loop integral gain", **NONNEG),
    _k("brake", "torque_nm", float, "N·m", "full brake torque T_b", **POS),
    _k("brake", "lag_s", float, "s", "first-order brake torque lag τ_b", **NONNEG),
    _k("brake", "dead_time_s", float, "s", "command-to-actuation dead time τ_d", **NONNEG),
    _k("brake", "delivered_pct", float, "%", "share of its torque the true brake delivers (fault injection; 100 = healthy)",
       minimum=0.0, maximum=1000.0),
    _k("brake", "monitor", str, "", "deceleration monitoring of the stop (IEC 61800-5-2 SS1): BrakeFault when the "
       "measured deceleration is below monitor_fraction of the expected one", choices=("on", "off")),
    _k("brake", "monitor_fraction", float, "1", "required share of the expected deceleration (T_b + T_c)/J",
       minimum=0.0, exclusive_minimum=True, maximum=1.0),
    _k("brake", "monitor_window_s", float, "s",
       "how long the brake acts at full torque before the monitor's first judgement", **POS),
    _k("brake", "monitor_history_s", float, "s",
       "how far before the actuation the monitor's least-squares fit of the angle reaches back", **NONNEG),
    _k("brake", "monitor_bandwidth_rad_s", float, "rad/s",
       "bandwidth of the monitor's own speed estimate (a tracking observer for direction, rest and its "
       "outlier gate; bw·Ts <= 0.5)", **POS),
    _k("brake", "motor_braking_nm", float, "N·m",
       "on a BrakeFault the drive brakes with this motor torque until at rest (0 = off)", **NONNEG),
    _k("brake", "fade_per_move_pct", float, "%", "true brake torque × (1 − fade/100)^(m−1) in move m", minimum=-50.0, maximum=50.0),
    _k("load", "torque_nm", float, "N·m", "constant load torque T_L (along +θ)"),
    _k("load", "step_torque_nm", float, "N·m", "extra load torque applied by the step"),
    _k("load", "step_time_s", float, "s", "instant of the load step (negative: no time step)"),
    _k("load", "step_angle_deg", float, "deg", "angle that triggers the load step (used when step_by = angle)"),
    _k("load", "step_by", str, "", "what triggers the load step", choices=("none", "time", "angle")),
    _k("load", "spring_nm_per_rad", float, "N·m/rad", "spring load k·(θ − θ0)", **NONNEG),
    _k("load", "spring_zero_deg", float, "deg", "spring rest angle θ0"),
    _k("load", "change_per_move_nm", float, "N·m", "true constant load + (m−1)·change in move m"),
    _k("sensor", "bits", int, "bit", "angle quantization per revolution", minimum=4, maximum=24),
    _k("sensor", "noise_deg_rms", float, "deg", "white measurement noise", **NONNEG),
    _k("sensor", "colored_noise_deg_rms", float, "deg", "first-order Gauss–Markov noise", **NONNEG),
    _k("sensor", "colored_noise_time_s", float, "s", "correlation time of the colored noise", **POS),
    _k("sensor", "spike_probability", float, "1", "chance per sample of a non-periodic spike", minimum=0.0, maximum=1.0),
    _k("sensor", "spike_deg", float, "deg", "spike amplitude", **NONNEG),
    _k("sensor", "latency_s", float, "s", "age of a measurement when it reaches the controller", **NONNEG),
    _k("sensor", "current_noise_rms_a", float, "A", "white noise of the drive's motor-current measurement", **NONNEG),
    _k("sensor", "current_offset_a", float, "A", "offset of the motor-current measurement"),
    _k("sensor", "current_adc_bits", int, "bit", "ADC resolution of the current measurement (0 = no ADC)",
       minimum=0, maximum=24),
    _k("sensor", "current_full_scale_a", float, "A", "current ADC range ±full scale", **POS),
    _k("magnet", "model", str, "", "angle source: ideal (angle + noise), harmonic field model, or a magpylib field table",
       choices=("ideal", "harmonic", "magpylib")),
    _k("magnet", "channels", int, "1", "field channels: 2 (Bx, By → atan2) or 1 (eq. 11, asin)", minimum=1, maximum=2),
    _k("magnet", "calibration", str, "", "decoder calibration: none, or fit on a simulated slow turn",
       choices=("none", "fit")),
    _k("magnet", "amplitude_mt", float, "mT", "field amplitude B0 at the sensor (harmonic model)", **POS),
    _k("magnet", "offset_x_pct", float, "%", "x-channel offset, percent of B0"),
    _k("magnet", "offset_y_pct", float, "%", "y-channel offset, percent of B0"),
    _k("magnet", "gain_mismatch_pct", float, "%", "y/x gain mismatch, percent"),
    _k("magnet", "phase_error_deg", float, "deg", "non-orthogonality of the channels"),
    _k("magnet", "harmonic2_pct", float, "%", "2nd signal harmonic, percent of B0"),
    _k("magnet", "harmonic3_pct", float, "%", "3rd signal harmonic, percent of B0"),
    _k("magnet", "harmonic4_pct", float, "%", "4th signal harmonic, percent of B0"),
    _k("magnet", "field_noise_mt_rms", float, "mT", "white noise on each field channel", **NONNEG),
    _k("magnet", "adc_bits", int, "bit", "ADC resolution of each channel (0 = no ADC)", minimum=0, maximum=24),
    _k("magnet", "adc_full_scale_mt", float, "mT", "ADC input range ±full scale", **POS),
    _k("magnet", "skew_s", float, "s", "By sampled this long after Bx", **NONNEG),
    _k("magnet", "field_loss_time_s", float, "s", "the magnet is lost from this instant on (negative: never)"),
    _k("magnet", "diameter_mm", float, "mm", "magpylib: cylinder magnet diameter", **POS),
    _k("magnet", "height_mm", float, "mm", "magpylib: cylinder magnet height", **POS),
    _k("magnet", "polarization_t", float, "T", "magpylib: diametric polarization", **POS),
    _k("magnet", "air_gap_mm", float, "mm", "magpylib: magnet face to sensor", **POS),
    _k("magnet", "radial_offset_mm", float, "mm", "magpylib: sensor offset from the shaft axis", **NONNEG),
    _k("observer", "kind", str, "", "velocity observer: type-II tracking loop, Kalman filter on (θ, ω, α), or "
       "current-input observer on (θ, ω, d) driven by the measured motor current", choices=OBSERVERS),
    _k("observer", "current_bandwidth_rad_s", float, "rad/s",
       "current observer: angle/speed error poles (and the disturbance's, unless "
       "current_disturbance_bandwidth_rad_s) at e^(−bw·Ts) (bw·Ts <= 0.5)", **POS),
    _k("observer", "current_cruise_bandwidth_rad_s", float, "rad/s",
       "current observer: the pole narrows to this while the shaft keeps moving, "
       "bw_c + (bw − bw_c)·e^(−t/current_narrowing_time_s), wide again with the disturbance gate "
       "(0 = off; <= current_bandwidth_rad_s)", **NONNEG),
    _k("observer", "current_narrowing_time_s", float, "s",
       "current observer: time constant of that narrowing, from the start of the motion", **NONNEG),
    _k("observer", "current_disturbance_bandwidth_rad_s", float, "rad/s",
       "current observer: the disturbance state's own error pole at e^(−bw_d·Ts), fixed while the "
       "angle/speed pole narrows (0 = the triple pole at current_bandwidth_rad_s; bw_d·Ts <= 0.5)", **NONNEG),
    _k("observer", "current_disturbance_gate_sigma", float, "1",
       "current observer: the disturbance pole widens towards current_bandwidth_rad_s while the innovations' "
       "mean stands more than this many of its σ from zero (a load or inertia the model misses), fully at "
       "twice it (0 = never)", **NONNEG),
    _k("observer", "current_disturbance_hold_speed_dps", float, "deg/s",
       "current observer: from the breakaway until |ω̂| reaches this, the disturbance state is held "
       "(the start's presliding and dynamic friction are no load; 0 = never)", **NONNEG),
    _k("observer", "current_disturbance_hold_time_s", float, "s",
       "current observer: the disturbance state is also held for this long from the breakaway, however "
       "fast the shaft already is (the start's error in θ̂, ω̂ outlasts a fast ramp's pass through "
       "current_disturbance_hold_speed_dps; 0 = by speed alone)", **NONNEG),
    _k("observer", "current_correction_bandwidth_rad_s", float, "rad/s",
       "current observer: the current is the motor's voltage model (V − K_e·ω̂)/R, corrected by the "
       "measured current through a first-order filter at this (0 = the measured current alone; "
       "·Ts <= 0.5)", **NONNEG),
    _k("observer", "bandwidth_rad_s", float, "rad/s", "tracking observer bandwidth (kp = 2·bw, ki = bw²)", **POS),
    _k("observer", "outlier_gate_deg", float, "deg",
       "innovations above this are skipped (0 = off); kalman: gate of outlier_gate_deg / kalman_noise_deg_rms σ "
       "on the normalized innovation", **NONNEG),
    _k("observer", "acceleration_filter_s", float, "s", "tracking: low-pass time constant of the acceleration estimate",
       **NONNEG),
    _k("observer", "kalman_jerk_psd_rad2_s5", float, "rad²/s⁵", "kalman: white-jerk spectral density q", **POS),
    _k("observer", "kalman_noise_deg_rms", float, "deg", "kalman: measurement noise σ (r = σ² in rad²)", **POS),
    _k("controller", "kind", str, "", "controller of `predstop run`", choices=CONTROLLERS),
    _k("controller", "mode", str, "", "predictive stop: open-loop brake, closed-loop ramp, or blend (brake + the motor's trim of the landing)",
       choices=MODES),
    _k("controller", "predictor", str, "",
       "predictive stop: drive (the drive's own loop through the dead time) or constant_speed (eq. 15–16)",
       choices=PREDICTORS),
    _k("controller", "prediction_horizon_s", float, "s",
       "drive predictor: look-ahead of the averaged command instant beyond the next sample", **NONNEG),
    _k("controller", "fire_time_average_delay_s", float, "s",
       "drive predictor: the averaged command instant starts this long after the move's first prediction "
       "(before, each sample's own instant: the observer's start transient)", **NONNEG),
    _k("controller", "model_inertia_kgm2", float, "kg·m²", "controller's belief of J", **POS),
    _k("controller", "model_brake_torque_nm", float, "N·m", "controller's belief of T_b", **POS),
    _k("controller", "model_dead_time_s", float, "s", "controller's belief of τ_d", **NONNEG),
    _k("controller", "model_brake_lag_s", float, "s", "controller's belief of τ_b", **NONNEG),
    _k("controller", "model_coulomb_torque_nm", float, "N·m", "controller's belief of T_c", **NONNEG),
    _k("controller", "model_static_torque_nm", float, "N·m",
       "controller's belief of the breakaway torque T_s (current observer's Stribeck curve; <= T_c: Coulomb only)", **NONNEG),
    _k("controller", "model_stribeck_speed_dps", float, "deg/s",
       "controller's belief of the Stribeck speed ω_s (current observer)", **POS),
    _k("controller", "model_viscous_nms_per_rad", float, "N·m·s/rad", "controller's belief of B", **NONNEG),
    _k("controller", "model_rest_compliance_rad_per_nm", float, "rad/(N·m)",
       "controller's belief of the spring-back at rest per braking torque (the stop aims C·J·a past the target; 0: none)",
       **NONNEG),
    _k("controller", "ramp_deceleration_dps2", float, "deg/s²", "ramp mode: deceleration of the speed reference", **POS),
    _k("controller", "ramp_final_band_deg", float, "deg", "ramp mode: linear final approach within this distance", **POS),
    _k("controller", "blend_torque_limit_nm", float, "N·m", "blend mode: |motor torque| the landing's trim may apply", **POS),
    _k("controller", "blend_final_band_deg", float, "deg",
       "blend mode: remaining distance below which the required deceleration is held", **POS),
    _k("controller", "blend_taper_speed_dps", float, "deg/s", "blend mode: the trim fades out below this speed", **POS),
    _k("controller", "blend_filter_s", float, "s", "blend mode: low-pass time constant of the observed disturbance in the trim (0 = none)", **NONNEG),
    _k("controller", "blend_observer_bandwidth_rad_s", float, "rad/s",
       "blend mode: bandwidth of the landing's own current-input observer (at most 0.5 × sample rate)", **POS),
    _k("controller", "use_acceleration", bool, "", "predict with the estimated acceleration (eq. 8)"),
    _k("controller", "fire_time_filter_s", float, "s",
       "time constant of the averaged predicted command instant (0 = off)", **NONNEG),
    _k("controller", "pid_kp_per_s", float, "1/s", "PID position gain (output: speed reference)", **NONNEG),
    _k("controller", "pid_ki_per_s2", float, "1/s²", "PID integral gain", **NONNEG),
    _k("controller", "pid_kd", float, "1", "PID derivative gain (on the measurement)", **NONNEG),
    _k("controller", "pid_filter_s", float, "s", "PID derivative filter time constant", **NONNEG),
    _k("controller", "mpc_horizon", int, "1", "MPC horizon N (model steps)", minimum=2, maximum=500),
    _k("controller", "mpc_step_s", float, "s", "MPC model step h", **POS),
    _k("controller", "mpc_torque_limit_nm", float, "N·m", "MPC bound on the motor torque |u|", **POS),
    _k("controller", "adaptation", str, "",
       "learning across stops (predictive): braking learner on, off, or the terminal-error baseline",
       choices=("off", "on", "terminal")),
    _k("controller", "adaptation_identify_drive", bool, "",
       "adaptation on: also identify J and the load while driving (eq. 1) for the next moves"),
    _k("controller", "adaptation_drive_memory_s", float, "s",
       "memory of that identification (forgetting λ = exp(−Ts/memory))", **POS),
    _k("simulation", "sample_rate_hz", float, "Hz", "control and sensor sample rate 1/Ts", **POS),
    _k("simulation", "duration_s", float, "s",
       "maximum simulated time; \"auto\": derived from the move so that every feasible stop finishes",
       auto=True, **POS),
    _k("simulation", "settle_s", float, "s", "end the run once at rest this long after the stop", **POS),
    _k("simulation", "rtol", float, "1", "CVODE relative tolerance", **POS),
    _k("simulation", "atol", float, "1", "CVODE absolute tolerance", **POS),
    _k("simulation", "max_steps", int, "1", "CVODE step limit per sample interval", minimum=1),
    _k("simulation", "seed", int, "1", "noise seed", minimum=0),
)

KEYS: dict[str, Key] = {k.path: k for k in SCHEMA}
SECTIONS: tuple[str, ...] = tuple(dict.fromkeys(k.section for k in SCHEMA))


@dataclass(frozen=True)
class Scenario:
    """A complete, validated scenario: every schema key has a value."""

    name: str
    values: Mapping[str, Any]  # "section.key" → value

    def __getitem__(self, path: str) -> Any:
        return self.values[path]

    def section(self, name: str) -> dict[str, Any]:
        prefix = name + "."
        return {p[len(prefix):]: v for p, v in self.values.items() if p.startswith(prefix)}

    def to_toml(self, comments: bool = True) -> str:
        """Render as TOML, one comment per key (meaning and unit)."""
        lines = [f"# predstop scenario {self.name!r}"]
        for section in SECTIONS:
            lines.append("")
            lines.append(f"[{section}]")
            for key in SCHEMA:
                if key.section != section:
                    continue
                text = f"{key.name} = {_toml_value(self.values[key.path])}"
                if comments:
                    unit = f" [{key.unit}]" if key.unit else ""
                    text = f"{text:<40} # {key.help}{unit}"
                lines.append(text)
        return "\n".join(lines) + "\n"


def _toml_value(value: Any) -> str:
    if isinstance(value, bool):
        return "true" if value else "false"
    if isinstance(value, str):
        return '"' + value.replace("\\", "\\\\").replace('"', '\\"') + '"'
    if isinstance(value, float):
        return repr(value)
    return str(value)


def builtin_names() -> list[str]:
    """Names of the scenarios shipped with predstop."""
    folder = resources.files("predstop") / "scenarios"
    return sorted(p.name[: -len(".toml")] for p in folder.iterdir() if p.name.endswith(".toml"))


def _read_toml(source: str) -> tuple[str, dict[str, Any]]:
    """Parse a built-in name or a TOML file path → (name, raw tables)."""
    if source in builtin_names():
        text = (resources.files("predstop") / "scenarios" / f"{source}.toml").read_text(encoding="utf-8")
        name = source
    else:
        path = Path(source)
        if not path.is_file():
            raise ScenarioError(source, f"no such scenario file or built-in (built-ins: {', '.join(builtin_names())})")
        try:
            if path.stat().st_size > MAX_SCENARIO_BYTES:
                raise ScenarioError(source, f"larger than {MAX_SCENARIO_BYTES} bytes: not a scenario file")
            text = path.read_text(encoding="utf-8")
        except UnicodeDecodeError as exc:
            raise ScenarioError(source, f"not UTF-8 text (byte {exc.start}): not a TOML scenario") from None
        except OSError as exc:
            raise ScenarioError(source, f"cannot read: {exc.strerror or exc}") from None
        name = path.stem
    try:
        return name, tomllib.loads(text)
    except tomllib.TOMLDecodeError as exc:
        raise ScenarioError(source, f"malformed TOML: {exc}") from None
    except RecursionError:
        raise ScenarioError(source, "malformed TOML: arrays or tables nested too deeply") from None


def _flatten(raw: Mapping[str, Any], origin: str) -> dict[str, Any]:
    flat: dict[str, Any] = {}
    for section, table in raw.items():
        if section == "extends":
            continue
        if not isinstance(table, dict):
            raise ScenarioError(section, f"expected a [{section}] table in {origin}")
        for key, value in table.items():
            flat[f"{section}.{key}"] = value
    return flat


def _unknown(path: str) -> ScenarioError:
    near = difflib.get_close_matches(path, list(KEYS), n=1)
    hint = f" (did you mean {near[0]}?)" if near else ""
    return ScenarioError(path, f"unknown key{hint}")


def _resolve(source: str, seen: tuple[str, ...] = ()) -> tuple[str, dict[str, Any]]:
    if source in seen:
        raise ScenarioError(source, "circular 'extends'")
    name, raw = _read_toml(source)
    flat: dict[str, Any] = {}
    parent = raw.get("extends")
    if parent is not None:
        if not isinstance(parent, str):
            raise ScenarioError("extends", f"expected a scenario name, got {parent!r}")
        flat.update(_resolve(parent, (*seen, source))[1])
    flat.update(_flatten(raw, source))
    return name, flat


def parse_override(text: str) -> tuple[str, Any]:
    """Parse ``section.key=value`` (value in TOML syntax; bare words are strings)."""
    if "=" not in text:
        raise ScenarioError(text, "expected section.key=value")
    path, _, raw_value = text.partition("=")
    path, raw_value = path.strip(), raw_value.strip()
    if path not in KEYS:
        raise _unknown(path)
    try:
        value = tomllib.loads(f"v = {raw_value}")["v"]
    except tomllib.TOMLDecodeError:
        value = raw_value
    except RecursionError:
        raise ScenarioError(path, "value nested too deeply") from None
    return path, value


def load_scenario(source: str = DEFAULT_SCENARIO, overrides: Iterable[str] = (), seed: int | None = None) -> Scenario:
    """Load a built-in or a TOML file, apply ``section.key=value`` overrides and an optional seed."""
    name, flat = _resolve(source)
    for text in overrides:
        path, value = parse_override(text)
        flat[path] = value
    if seed is not None:
        flat["simulation.seed"] = seed
    return validate(name, flat)


def validate(name: str, flat: Mapping[str, Any]) -> Scenario:
    """Check every key (known, typed, in range) and the cross-key rules."""
    for path in flat:
        if path not in KEYS:
            raise _unknown(path)
    missing = [p for p in KEYS if p not in flat]
    if missing:
        raise ScenarioError(missing[0], "missing (every scenario key needs a value; use extends = \"paper\")")
    values = {p: KEYS[p].check(flat[p]) for p in KEYS}
    if values["plant.static_torque_nm"] < values["plant.coulomb_torque_nm"]:
        raise ScenarioError("plant.static_torque_nm", "must be >= plant.coulomb_torque_nm")
    if values["motion.speed_dps"] == 0.0:
        raise ScenarioError("motion.speed_dps", "must be non-zero (its sign is the direction)")
    if values["motion.target_deg"] * math.copysign(1.0, values["motion.speed_dps"]) <= 0.0:
        raise ScenarioError("motion.target_deg", "must lie ahead of 0° in the direction of motion.speed_dps")
    if values["magnet.model"] != "ideal" and values["magnet.channels"] == 1 and values["magnet.calibration"] == "fit":
        raise ScenarioError("magnet.calibration", "fit needs two channels (magnet.channels = 2)")
    if values["load.spring_nm_per_rad"] > 0.0 and values["load.step_by"] != "none":
        raise ScenarioError("load.step_by", "a load is either a spring or a step, not both")
    if values["motion.step_deg"] == 0.0:
        raise ScenarioError("motion.step_deg", "must be non-zero or \"auto\" [deg]")
    if values["motion.speed_random_max_dps"] > 0.0 and not (
            0.0 < values["motion.speed_random_min_dps"] <= values["motion.speed_random_max_dps"]):
        raise ScenarioError("motion.speed_random_min_dps", "must be > 0 and <= motion.speed_random_max_dps")
    _check_load_holdable(values)
    _check_drive_model_samples(values)
    return Scenario(name=name, values=values)


DRIVE_MODEL_MAX_SAMPLES = 1e6  # samples the drive predictor steps through per prediction (core bound)


def _check_drive_model_samples(values: Mapping[str, Any]) -> None:
    """The drive predictor steps its model sample by sample through the dead time and the
    horizon; the core bounds each to DRIVE_MODEL_MAX_SAMPLES samples (τ·f_s <= 10⁶), so the sample
    rate's bound is 10⁶ / the longer of the two."""
    if values["controller.predictor"] != "drive":
        return
    span_key = max(("controller.model_dead_time_s", "controller.prediction_horizon_s"), key=lambda k: values[k])
    span = values[span_key]
    rate = values["simulation.sample_rate_hz"]
    # As the core counts them: τ / Ts with Ts = 1/f_s (0.1 s at 1e7 Hz is 1e6 + 1e-10 samples).
    if span > 0.0 and span / (1.0 / rate) > DRIVE_MODEL_MAX_SAMPLES:
        raise ScenarioError("simulation.sample_rate_hz",
                            f"must be < {DRIVE_MODEL_MAX_SAMPLES / span:.6g} Hz with controller.predictor = drive: "
                            f"the drive model steps through {span_key} = {span:g} s sample by sample, at most "
                            f"{DRIVE_MODEL_MAX_SAMPLES:.0e} samples (or controller.predictor = constant_speed)")


def _check_load_holdable(values: Mapping[str, Any]) -> None:
    """The largest load torque on the way to the target must be less than what the brake and the
    Coulomb friction together oppose (|T_L| < T_b + T_c); a larger load runs away from the brake."""
    hold = values["brake.torque_nm"] + values["plant.coulomb_torque_nm"]
    base = values["load.torque_nm"]
    loads = [("load.torque_nm", abs(base))]
    if values["load.step_by"] != "none":
        loads.append(("load.step_torque_nm", abs(base + values["load.step_torque_nm"])))
    k = values["load.spring_nm_per_rad"]
    if k > 0.0:
        zero = math.radians(values["load.spring_zero_deg"])
        for angle in (0.0, math.radians(values["motion.target_deg"])):
            loads.append(("load.spring_nm_per_rad", abs(base + k * (angle - zero))))
    key, torque = max(loads, key=lambda item: item[1])
    if not torque < hold:
        raise ScenarioError(key, f"load torque {torque:g} N·m on the way to the target is more than the brake can hold "
                                 f"(brake.torque_nm + plant.coulomb_torque_nm = {hold:g} N·m)")
