"""The scenario keys: each declared once, with its section, name, type, unit, range, meaning,
default (the reference scenario `paper`) and the engine configuration field(s) it sets.

Everything else derives from this table: the scenarios' validation and TOML (scenario.py), the
engine's configuration and the engine-error → key mapping (engine_config.py), the docs' key table.
A key's value is in the unit its name carries; ``si`` converts it to the engine's SI value.
The built-in `paper` scenario is the table's defaults; they equal the C++ defaults
(cpp/sim/include/predstop/sim/paper.hpp), which tests/python/test_paper_defaults.py checks field by
field over the whole engine configuration.
"""

from __future__ import annotations

import math
import reprlib
from collections.abc import Callable, Mapping
from dataclasses import dataclass
from typing import Any

from predstop.errors import ScenarioError

RAD = math.pi / 180.0
CONTROLLERS: tuple[str, ...] = ("reactive", "predictive", "pid", "mpc")
MODES: tuple[str, ...] = ("brake", "ramp", "blend", "auto")
OBSERVERS: tuple[str, ...] = ("tracking", "kalman", "current")
PREDICTORS: tuple[str, ...] = ("drive", "constant_speed")
AUTO = "auto"  # a key declared with auto=True takes this string: predstop derives the value
INT_LIMIT = 2**63 - 1  # integer keys without their own maximum stay within a signed 64-bit int


_REPR = reprlib.Repr()
_REPR.maxlevel, _REPR.maxlist, _REPR.maxstring, _REPR.maxother = 3, 6, 60, 60


def show(value: Any) -> str:
    """A short repr for error messages: deep or huge values are abbreviated."""
    return _REPR.repr(value)


@dataclass(frozen=True)
class Scale:
    """How a key's value becomes the engine's SI value: ``to_si(value)``; ``text`` says how."""

    text: str
    to_si: Callable[[Any], Any]


@dataclass(frozen=True)
class Choice:
    """A string key whose choices select an engine enum member (``enum`` names the predstop._core
    enum type) or, with ``enum = ""``, a plain engine value."""

    enum: str
    members: tuple[tuple[str, Any], ...]

    @property
    def text(self) -> str:
        target = f"{self.enum}." if self.enum else ""
        return ", ".join(f"{name} → {target}{member}" for name, member in self.members)

    def to_si(self, value: str) -> Any:
        return dict(self.members)[value]


SAME = Scale("as is", lambda v: v)
DEG = Scale("× π/180 (deg → rad)", lambda v: v * RAD)
PCT = Scale("÷ 100 (% → fraction)", lambda v: v / 100.0)
MILLI = Scale("× 1e-3 (mT → T)", lambda v: v * 1e-3)
ON_OFF = Choice("", (("on", True), ("off", False)))
OBSERVER = Choice("ObserverKind", (("tracking", "TRACKING"), ("kalman", "KALMAN"), ("current", "CURRENT")))
PREDICTOR = Choice("PredictorKind", (("drive", "DRIVE_MODEL"), ("constant_speed", "CONSTANT_SPEED")))
ADAPTATION = Choice("AdaptationKind", (("off", "OFF"), ("on", "BRAKING"), ("terminal", "TERMINAL")))
CALIBRATION = Choice("CalibrationSource", (("none", "NONE"), ("fit", "FIT")))


@dataclass(frozen=True)
class Key:
    """One scenario key: its type, unit, default, allowed range, meaning and engine field(s)."""

    section: str
    name: str
    kind: type
    unit: str
    help: str
    default: Any  # its value in the reference scenario `paper`
    minimum: float | None = None
    maximum: float | None = None
    exclusive_minimum: bool = False
    choices: tuple[str, ...] | None = None
    auto: bool = False  # also accepts the string "auto" (AUTO): derived where it is used
    engine: tuple[str, ...] = ()  # the ExperimentConfig fields it sets (dotted paths); () = derived
    si: Scale | Choice = SAME  # key unit → the engine's SI value
    errors: tuple[str, ...] = ()  # further names the engine's errors use for a field it sets

    @property
    def path(self) -> str:
        return f"{self.section}.{self.name}"

    def check(self, value: Any) -> Any:
        """Return the value converted to this key's type, or raise ScenarioError naming it."""
        if self.auto and value == AUTO:
            return AUTO
        if self.kind is bool:
            if not isinstance(value, bool):
                raise ScenarioError(self.path, f"expected true or false, got {show(value)}")
            return value
        if self.kind is str:
            if not isinstance(value, str):
                raise ScenarioError(self.path, f"expected a string, got {show(value)}")
            if self.choices is not None and value not in self.choices:
                raise ScenarioError(self.path, f"must be one of {', '.join(self.choices)} (got {show(value)})")
            return value
        if isinstance(value, bool) or not isinstance(value, (int, float)):
            raise ScenarioError(self.path, f"expected a number [{self.unit}], got {show(value)}")
        if self.kind is int:
            if isinstance(value, float) and not value.is_integer():
                raise ScenarioError(self.path, f"expected an integer, got {show(value)}")
            value = int(value)
            if self.maximum is None and abs(value) > INT_LIMIT:
                raise ScenarioError(self.path, f"must be an integer of magnitude <= {INT_LIMIT} (got {show(value)})")
        else:
            value = float(value)
            if not math.isfinite(value):
                raise ScenarioError(self.path, f"must be finite (got {show(value)})")
        if self.minimum is not None:
            if self.exclusive_minimum and not value > self.minimum:
                raise ScenarioError(self.path, f"must be > {self.minimum:g} [{self.unit}] (got {show(value)})")
            if not self.exclusive_minimum and not value >= self.minimum:
                raise ScenarioError(self.path, f"must be >= {self.minimum:g} [{self.unit}] (got {show(value)})")
        if self.maximum is not None and not value <= self.maximum:
            raise ScenarioError(self.path, f"must be <= {self.maximum:g} [{self.unit}] (got {show(value)})")
        return value


def _k(section: str, name: str, kind: type, unit: str, help: str, default: Any, **options: Any) -> Key:
    return Key(section, name, kind, unit, help, default, **options)


POS = {"minimum": 0.0, "exclusive_minimum": True}
NONNEG = {"minimum": 0.0}

SCHEMA: tuple[Key, ...] = (
    # [motion]
    _k('motion', 'target_deg', float, 'deg',
       'target angle θ_ref; every move starts at rest at 0°',
       90.0, engine=('target_rad',), si=DEG),
    _k('motion', 'speed_dps', float, 'deg/s',
       'cruise speed; its sign is the direction of motion',
       137.50987083139756, engine=('drive.cruise_speed_rad_s',), si=DEG),
    _k('motion', 'acceleration_dps2', float, 'deg/s²',
       'start-up ramp of the speed reference',
       1432.394487827058, engine=('drive.start_acceleration_rad_s2',), si=DEG, **POS),
    _k('motion', 'moves', int, '1',
       'consecutive moves of one run, each from rest where the last ended',
       1, engine=('sequence.moves',), minimum=1, maximum=10000),
    _k('motion', 'step_deg', float, 'deg',
       'target step per move (target_m = target_deg + (m−1)·step); "auto": target_deg',
       'auto', auto=True),
    _k('motion', 'speed_random_min_dps', float, 'deg/s',
       'moves > 1: |cruise speed| per move drawn in [min, max] (seeded)',
       0.0, **NONNEG),
    _k('motion', 'speed_random_max_dps', float, 'deg/s',
       'upper end of the per-move speed draw; 0: every move at speed_dps',
       0.0, **NONNEG),
    # [plant]
    _k('plant', 'inertia_kgm2', float, 'kg·m²',
       'rotor + load inertia J',
       0.0005, engine=('plant.inertia_kgm2',), **POS),
    _k('plant', 'viscous_nms_per_rad', float, 'N·m·s/rad',
       'viscous friction B',
       1e-05, engine=('plant.viscous_nm_s_per_rad',), **NONNEG),
    _k('plant', 'coulomb_torque_nm', float, 'N·m',
       'LuGre Coulomb friction T_c',
       0.002, engine=('plant.coulomb_torque_nm',), **NONNEG),
    _k('plant', 'static_torque_nm', float, 'N·m',
       'LuGre static (breakaway) friction T_s >= T_c',
       0.003, engine=('plant.static_torque_nm',), **NONNEG),
    _k('plant', 'stribeck_speed_dps', float, 'deg/s',
       'LuGre Stribeck speed ω_s',
       5.729577951308232, engine=('plant.stribeck_speed_rad_s',), si=DEG, **POS),
    _k('plant', 'bristle_stiffness_nm_per_rad', float, 'N·m/rad',
       'LuGre bristle stiffness σ0',
       30.0, engine=('plant.bristle_stiffness_nm_per_rad',), **POS),
    _k('plant', 'bristle_damping_nms_per_rad', float, 'N·m·s/rad',
       'LuGre bristle damping σ1',
       0.12, engine=('plant.bristle_damping_nm_s_per_rad',), **NONNEG),
    # [motor]
    _k('motor', 'resistance_ohm', float, 'Ω',
       'winding resistance R',
       2.0, engine=('plant.resistance_ohm', 'belief.resistance_ohm'), **POS),
    _k('motor', 'inductance_h', float, 'H',
       'winding inductance L',
       0.0005, engine=('plant.inductance_h', 'belief.inductance_h'), **POS),
    _k('motor', 'torque_constant_nm_per_a', float, 'N·m/A',
       'torque constant K_t',
       0.02, engine=('plant.torque_constant_nm_per_a', 'belief.torque_constant_nm_per_a'), **POS),
    _k('motor', 'back_emf_v_s_per_rad', float, 'V·s/rad',
       'back-EMF constant K_e',
       0.02, engine=('plant.back_emf_v_s_per_rad', 'belief.back_emf_v_s_per_rad'), **POS),
    _k('motor', 'supply_v', float, 'V',
       'drive supply; the voltage saturates at ±supply',
       12.0, engine=('drive.supply_voltage_v',), **POS),
    # [drive]
    _k('drive', 'speed_kp_v_s_per_rad', float, 'V·s/rad',
       'PI speed loop proportional gain',
       1.0, engine=('drive.speed_kp_v_s_per_rad',), **NONNEG),
    _k('drive', 'speed_ki_v_per_rad', float, 'V/rad',
       'PI speed loop integral gain',
       5.0, engine=('drive.speed_ki_v_per_rad',), **NONNEG),
    _k('drive', 'can_trim', bool, '',
       "the drive's bridge may stay on while the brake acts (the motor's trim of mode blend / auto)",
       True, engine=('landing.can_trim',)),
    # [brake]
    _k('brake', 'torque_nm', float, 'N·m',
       'full brake torque T_b',
       0.02, engine=('plant.brake_torque_nm',), **POS),
    _k('brake', 'lag_s', float, 's',
       'first-order brake torque lag τ_b',
       0.005, engine=('plant.brake_lag_s',), **NONNEG),
    _k('brake', 'dead_time_s', float, 's',
       'command-to-actuation dead time τ_d',
       0.02, engine=('drive.dead_time_s',), **NONNEG),
    _k('brake', 'delivered_pct', float, '%',
       'share of its torque the true brake delivers (fault injection; 100 = healthy)',
       100.0, engine=('plant.brake_delivered_fraction',), si=PCT, minimum=0.0, maximum=1000.0),
    _k('brake', 'monitor', str, '',
       'deceleration monitoring of the stop (IEC 61800-5-2 SS1): BrakeFault when the measured deceleration is below monitor_fraction of the expected one',
       'on', engine=('brake_monitor.monitor',), si=ON_OFF, choices=('on', 'off')),
    _k('brake', 'monitor_fraction', float, '1',
       'required share of the expected deceleration (T_b + T_c)/J',
       0.68, engine=('brake_monitor.fraction',), minimum=0.0, exclusive_minimum=True, maximum=1.0),
    _k('brake', 'monitor_window_s', float, 's',
       "the monitor's first judgement (its suspicion) is at the last sample at or before the actuation + brake lag + this",
       0.02, engine=('brake_monitor.window_s',), **POS),
    _k('brake', 'monitor_history_s', float, 's',
       "how far before the actuation the monitor's least-squares fit of the angle reaches back",
       0.06, engine=('brake_monitor.history_s',), **NONNEG),
    _k('brake', 'monitor_bandwidth_rad_s', float, 'rad/s',
       "bandwidth of the monitor's own speed estimate (a tracking observer for direction, rest and its outlier gate; bw·Ts <= 0.5)",
       150.0, engine=('brake_monitor.bandwidth_rad_s',), **POS),
    _k('brake', 'motor_braking_nm', float, 'N·m',
       'on a BrakeFault the drive brakes with this motor torque until at rest (0 = off)',
       0.0, engine=('brake_monitor.motor_braking_nm',), **NONNEG),
    _k('brake', 'fade_per_move_pct', float, '%',
       'true brake torque × (1 − fade/100)^(m−1) in move m',
       0.0, engine=('sequence.brake_fade_per_move',), si=PCT, minimum=-50.0, maximum=50.0),
    # per-stop actuation scatter of the true brake (actuation_scatter.hpp): drawn at each stop on
    # its own random stream; zero scatter is the brake that repeats itself
    _k('brake', 'dead_time_std_s', float, 's',
       "σ of each stop's dead time (normal truncated at ±3σ, never < 0), <= dead_time_s",
       0.0, engine=('actuation_scatter.dead_time_std_s',), **NONNEG),
    _k('brake', 'lag_std_s', float, 's',
       "σ of each stop's brake lag (truncated at ±3σ), <= lag_s",
       0.0, engine=('actuation_scatter.brake_lag_std_s',), **NONNEG),
    _k('brake', 'torque_std_pct', float, '%',
       "σ of each stop's brake torque, relative to torque_nm (truncated at ±3σ)",
       0.0, engine=('actuation_scatter.brake_torque_std',), si=PCT, minimum=0.0, maximum=100.0),
    _k('brake', 'asymmetry_pct', float, '%',
       'direction asymmetry a: torque × (1 ± a/200) stopping a motion along ±θ',
       0.0, engine=('actuation_scatter.brake_asymmetry',), si=PCT, minimum=-100.0, maximum=100.0),
    _k('brake', 'thermal_capacity_j_per_k', float, 'J/K',
       "heat capacity of the lining, heated by each stop's ∫T_b·|ω|dt (0 = no heating)",
       0.0, engine=('actuation_scatter.thermal_capacity_j_per_k',), **NONNEG),
    _k('brake', 'thermal_time_s', float, 's',
       'cooling time constant of the lining towards ambient',
       60.0, engine=('actuation_scatter.thermal_time_s',), **POS),
    _k('brake', 'torque_loss_pct_per_k', float, '%/K',
       "brake torque lost per kelvin of the lining's temperature rise",
       0.0, engine=('actuation_scatter.torque_per_kelvin',), si=PCT, minimum=0.0, maximum=100.0),
    # [load]
    _k('load', 'torque_nm', float, 'N·m',
       'constant load torque T_L (along +θ)',
       0.0, engine=('plant.load.torque_nm',)),
    _k('load', 'step_torque_nm', float, 'N·m',
       'extra load torque applied by the step',
       0.0),
    _k('load', 'step_time_s', float, 's',
       'instant of the load step (negative: no time step)',
       0.0, engine=('plant.load.step_time_s',)),
    _k('load', 'step_angle_deg', float, 'deg',
       'angle that triggers the load step (used when step_by = angle)',
       0.0, engine=('plant.load.step_angle_rad',), si=DEG),
    _k('load', 'step_by', str, '',
       'what triggers the load step',
       'none', choices=('none', 'time', 'angle')),
    _k('load', 'spring_nm_per_rad', float, 'N·m/rad',
       'spring load k·(θ − θ0)',
       0.0, engine=('plant.load.spring_nm_per_rad',), **NONNEG),
    _k('load', 'spring_zero_deg', float, 'deg',
       'spring rest angle θ0',
       0.0, engine=('plant.load.spring_rest_angle_rad',), si=DEG),
    _k('load', 'change_per_move_nm', float, 'N·m',
       'true constant load + (m−1)·change in move m',
       0.0, engine=('sequence.load_change_nm_per_move',)),
    # [sensor]
    _k('sensor', 'bits', int, 'bit',
       'angle quantization per revolution',
       12, engine=('sensor.resolution_bits',), minimum=4, maximum=24),
    _k('sensor', 'noise_deg_rms', float, 'deg',
       'white measurement noise',
       0.05, engine=('sensor.white_noise_rms_rad',), si=DEG, **NONNEG),
    _k('sensor', 'colored_noise_deg_rms', float, 'deg',
       'first-order Gauss–Markov noise',
       0.01, engine=('sensor.colored_noise_rms_rad',), si=DEG, **NONNEG),
    _k('sensor', 'colored_noise_time_s', float, 's',
       'correlation time of the colored noise',
       0.02, engine=('sensor.colored_noise_time_s',), **POS),
    _k('sensor', 'spike_probability', float, '1',
       'chance per sample of a non-periodic spike',
       0.0, engine=('sensor.spike_probability',), minimum=0.0, maximum=1.0),
    _k('sensor', 'spike_deg', float, 'deg',
       'spike amplitude',
       1.0, engine=('sensor.spike_amplitude_rad',), si=DEG, **NONNEG),
    _k('sensor', 'latency_s', float, 's',
       'age of a measurement when it reaches the controller',
       0.0001, engine=('sensor.latency_s', 'observer.latency', 'kalman.latency', 'current_observer.latency'), **NONNEG),
    _k('sensor', 'current_noise_rms_a', float, 'A',
       "white noise of the drive's motor-current measurement",
       0.005, engine=('current_sensor.white_noise_rms_a',), **NONNEG),
    _k('sensor', 'current_offset_a', float, 'A',
       'offset of the motor-current measurement',
       0.0005, engine=('current_sensor.offset_a',)),
    _k('sensor', 'current_calibration_s', float, 's',
       "the drive's offset calibration: time at rest with the bridge off before the first move over which it averages the current reading, refined whenever the bridge is off; subtracted from every reading (0 = uncalibrated)",
       0.0, engine=('current_sensor.calibration_s',), minimum=0.0, maximum=3600.0),
    _k('sensor', 'current_adc_bits', int, 'bit',
       'ADC resolution of the current measurement (0 = no ADC)',
       12, engine=('current_sensor.adc_bits',), minimum=0, maximum=24),
    _k('sensor', 'current_full_scale_a', float, 'A',
       'current ADC range ±full scale',
       2.5, engine=('current_sensor.full_scale_a',), **POS),
    # [magnet]
    _k('magnet', 'model', str, '',
       'angle source: ideal (angle + noise), harmonic field model, or a magpylib field table',
       'ideal', choices=('ideal', 'harmonic', 'magpylib')),
    _k('magnet', 'channels', int, '1',
       'field channels: 2 (Bx, By → atan2) or 1 (eq. 11, asin)',
       2, engine=('sensor.magnet.channels',), minimum=1, maximum=2),
    _k('magnet', 'calibration', str, '',
       'decoder calibration: none, or fit on a simulated slow turn',
       'none', engine=('sensor.magnet.calibration_source',), si=CALIBRATION, choices=('none', 'fit')),
    _k('magnet', 'amplitude_mt', float, 'mT',
       'field amplitude B0 at the sensor (harmonic model)',
       82.0, engine=('sensor.magnet.amplitude_t',), si=MILLI, **POS),
    _k('magnet', 'offset_x_pct', float, '%',
       'x-channel offset, percent of B0',
       0.0, engine=('sensor.magnet.offset_x_rel',), si=PCT),
    _k('magnet', 'offset_y_pct', float, '%',
       'y-channel offset, percent of B0',
       0.0, engine=('sensor.magnet.offset_y_rel',), si=PCT),
    _k('magnet', 'gain_mismatch_pct', float, '%',
       'y/x gain mismatch, percent',
       0.0, engine=('sensor.magnet.gain_mismatch_rel',), si=PCT),
    _k('magnet', 'phase_error_deg', float, 'deg',
       'non-orthogonality of the channels',
       0.0, engine=('sensor.magnet.phase_error_rad',), si=DEG),
    _k('magnet', 'harmonic2_pct', float, '%',
       '2nd signal harmonic, percent of B0',
       0.0, engine=('sensor.magnet.harmonic2_rel',), si=PCT),
    _k('magnet', 'harmonic3_pct', float, '%',
       '3rd signal harmonic, percent of B0',
       0.0, engine=('sensor.magnet.harmonic3_rel',), si=PCT),
    _k('magnet', 'harmonic4_pct', float, '%',
       '4th signal harmonic, percent of B0',
       0.0, engine=('sensor.magnet.harmonic4_rel',), si=PCT),
    _k('magnet', 'field_noise_mt_rms', float, 'mT',
       'white noise on each field channel',
       0.07, engine=('sensor.magnet.field_noise_rms_t',), si=MILLI, **NONNEG),
    _k('magnet', 'adc_bits', int, 'bit',
       'ADC resolution of each channel (0 = no ADC)',
       12, engine=('sensor.magnet.adc_bits',), minimum=0, maximum=24),
    _k('magnet', 'adc_full_scale_mt', float, 'mT',
       'ADC input range ±full scale',
       200.0, engine=('sensor.magnet.adc_full_scale_t',), si=MILLI, **POS),
    _k('magnet', 'skew_s', float, 's',
       'By sampled this long after Bx',
       0.0, engine=('sensor.magnet.skew_s',), **NONNEG),
    _k('magnet', 'field_loss_time_s', float, 's',
       'the magnet is lost from this instant on (negative: never)',
       -1.0, engine=('sensor.magnet.field_loss_time_s',)),
    _k('magnet', 'diameter_mm', float, 'mm',
       'magpylib: cylinder magnet diameter',
       6.0, **POS),
    _k('magnet', 'height_mm', float, 'mm',
       'magpylib: cylinder magnet height',
       2.5, **POS),
    _k('magnet', 'polarization_t', float, 'T',
       'magpylib: diametric polarization',
       1.2, **POS),
    _k('magnet', 'air_gap_mm', float, 'mm',
       'magpylib: magnet face to sensor',
       2.0, **POS),
    _k('magnet', 'radial_offset_mm', float, 'mm',
       'magpylib: sensor offset from the shaft axis',
       0.5, **NONNEG),
    # [observer]
    _k('observer', 'kind', str, '',
       'velocity observer: type-II tracking loop, Kalman filter on (θ, ω, α), or current-input observer on (θ, ω, d) driven by the measured motor current',
       'current', engine=('observer_kind',), si=OBSERVER, choices=OBSERVERS),
    _k('observer', 'current_bandwidth_rad_s', float, 'rad/s',
       "current observer: angle/speed error poles (and the disturbance's, unless current_disturbance_bandwidth_rad_s) at e^(−bw·Ts) (bw·Ts <= 0.5)",
       30.0, engine=('current_observer.bandwidth',), **POS),
    _k('observer', 'current_cruise_bandwidth_rad_s', float, 'rad/s',
       'current observer: the pole narrows to this while the shaft keeps moving, bw_c + (bw − bw_c)·e^(−t/current_narrowing_time_s), wide again with the disturbance gate (0 = off; <= current_bandwidth_rad_s)',
       15.0, engine=('current_observer.cruise_bandwidth',), **NONNEG),
    _k('observer', 'current_narrowing_time_s', float, 's',
       'current observer: time constant of that narrowing, from the start of the motion',
       0.3, engine=('current_observer.narrowing_time',), **NONNEG),
    _k('observer', 'current_disturbance_bandwidth_rad_s', float, 'rad/s',
       "current observer: the disturbance state's own error pole at e^(−bw_d·Ts), fixed while the angle/speed pole narrows (0 = the triple pole at current_bandwidth_rad_s; bw_d·Ts <= 0.5)",
       2.0, engine=('current_observer.disturbance_bandwidth',), **NONNEG),
    _k('observer', 'current_disturbance_gate_sigma', float, '1',
       "current observer: the disturbance pole widens towards current_bandwidth_rad_s while the innovations' mean stands more than this many of its σ from zero (a load or inertia the model misses), fully at twice it (0 = never)",
       4.5, engine=('current_observer.disturbance_gate',), **NONNEG),
    _k('observer', 'current_disturbance_hold_speed_dps', float, 'deg/s',
       "current observer: from the breakaway until |ω̂| reaches this, the disturbance state is held (the start's presliding and dynamic friction are no load; 0 = never)",
       28.64788975654116, engine=('current_observer.disturbance_hold_speed',), si=DEG, **NONNEG),
    _k('observer', 'current_disturbance_hold_time_s', float, 's',
       "current observer: the disturbance state is also held for this long from the breakaway, however fast the shaft already is (the start's error in θ̂, ω̂ outlasts a fast ramp's pass through current_disturbance_hold_speed_dps; 0 = by speed alone)",
       0.2, engine=('current_observer.disturbance_hold_time',), **NONNEG),
    _k('observer', 'current_correction_bandwidth_rad_s', float, 'rad/s',
       "current observer: the current is the motor's voltage model (V − K_e·ω̂)/R, corrected by the measured current through a first-order filter at this (0 = the measured current alone; ·Ts <= 0.5)",
       0.5, engine=('current_observer.current_correction_bandwidth',), **NONNEG),
    _k('observer', 'bandwidth_rad_s', float, 'rad/s',
       'tracking observer bandwidth (kp = 2·bw, ki = bw²)',
       100.0, engine=('observer.bandwidth',), **POS),
    _k('observer', 'outlier_gate_deg', float, 'deg',
       'innovations above this are skipped (0 = off); kalman: gate of outlier_gate_deg / kalman_noise_deg_rms σ on the normalized innovation',
       0.0, engine=('observer.outlier_gate', 'current_observer.outlier_gate'), si=DEG, **NONNEG),
    _k('observer', 'acceleration_filter_s', float, 's',
       'tracking: low-pass time constant of the acceleration estimate',
       0.1, engine=('observer.acceleration_filter_time',), **NONNEG),
    _k('observer', 'kalman_jerk_psd_rad2_s5', float, 'rad²/s⁵',
       'kalman: white-jerk spectral density q',
       10000.0, engine=('kalman.process_noise',), **POS),
    _k('observer', 'kalman_noise_deg_rms', float, 'deg',
       'kalman: measurement noise σ (r = σ² in rad²)',
       0.05, **POS),
    # [controller]
    _k('controller', 'kind', str, '',
       'controller of `predstop run`',
       'predictive', choices=CONTROLLERS),
    _k('controller', 'mode', str, '',
       "predictive stop: open-loop brake, closed-loop ramp, blend (brake + the motor's trim of the landing), "
       "or auto (per move the fastest of brake and blend whose predicted 99 % band fits controller.tolerance_deg)",
       'brake', choices=MODES),
    _k('controller', 'tolerance_deg', float, 'deg',
       "± the final angle must land within (each move's tolerance_met); mode auto chooses the landing "
       "to fit it (0 = none)",
       0.0, engine=('landing.tolerance_rad',), si=DEG, **NONNEG),
    _k('controller', 'predictor', str, '',
       "predictive stop: drive (the drive's own loop through the dead time) or constant_speed (eq. 15–16)",
       'drive', engine=('predictor',), si=PREDICTOR, choices=PREDICTORS),
    _k('controller', 'prediction_horizon_s', float, 's',
       'drive predictor: look-ahead of the averaged command instant beyond the next sample',
       0.1, errors=('drive_model.horizon',), engine=('prediction_horizon_s',), **NONNEG),
    _k('controller', 'fire_time_average_delay_s', float, 's',
       "drive predictor: the averaged command instant starts this long after the move's first prediction (before, each sample's own instant: the observer's start transient)",
       0.1, errors=('drive_model.average_delay',), engine=('fire_time_average_delay_s',), **NONNEG),
    _k('controller', 'model_inertia_kgm2', float, 'kg·m²',
       "controller's belief of J",
       0.0005, engine=('belief.inertia_kgm2',), **POS),
    _k('controller', 'model_brake_torque_nm', float, 'N·m',
       "controller's belief of T_b",
       0.02, errors=('brake_monitor.expected_deceleration',), engine=('belief.brake_torque_nm',), **POS),
    _k('controller', 'model_dead_time_s', float, 's',
       "controller's belief of τ_d",
       0.02, engine=('belief.dead_time_s',), **NONNEG),
    _k('controller', 'model_brake_lag_s', float, 's',
       "controller's belief of τ_b",
       0.005, engine=('belief.brake_lag_s',), **NONNEG),
    # the stop-to-stop scatter of the actuation the controller believes (commissioned), for the
    # predicted landing band predicted_error_std_deg (landing_band.hpp); 0: a brake that repeats itself
    _k('controller', 'model_dead_time_std_s', float, 's',
       "controller's belief of the dead time's σ from stop to stop (predicted landing band), <= model_dead_time_s",
       0.0, engine=('belief.dead_time_std_s',), **NONNEG),
    _k('controller', 'model_brake_torque_std_pct', float, '%',
       "controller's belief of the brake torque's σ from stop to stop, % of T_b (predicted landing band)",
       0.0, engine=('belief.brake_torque_std',), si=PCT, minimum=0.0, maximum=100.0),
    _k('controller', 'model_brake_lag_std_s', float, 's',
       "controller's belief of the brake lag's σ from stop to stop (predicted landing band), <= model_brake_lag_s",
       0.0, engine=('belief.brake_lag_std_s',), **NONNEG),
    _k('controller', 'model_coulomb_torque_nm', float, 'N·m',
       "controller's belief of T_c",
       0.002, engine=('belief.coulomb_torque_nm',), **NONNEG),
    _k('controller', 'model_static_torque_nm', float, 'N·m',
       "controller's belief of the breakaway torque T_s (current observer's Stribeck curve; <= T_c: Coulomb only)",
       0.003, engine=('belief.static_torque_nm',), **NONNEG),
    _k('controller', 'model_stribeck_speed_dps', float, 'deg/s',
       "controller's belief of the Stribeck speed ω_s (current observer)",
       5.729577951308232, engine=('belief.stribeck_speed_rad_s',), si=DEG, **POS),
    _k('controller', 'model_viscous_nms_per_rad', float, 'N·m·s/rad',
       "controller's belief of B",
       1e-05, engine=('belief.viscous_nm_s_per_rad',), **NONNEG),
    _k('controller', 'model_rest_compliance_rad_per_nm', float, 'rad/(N·m)',
       "controller's belief of the spring-back at rest per braking torque (the stop aims C·J·a past the target; 0: none)",
       0.0035, engine=('belief.rest_compliance_rad_per_nm',), **NONNEG),
    _k('controller', 'ramp_deceleration_dps2', float, 'deg/s²',
       'ramp mode: deceleration of the speed reference',
       401.07045659157626, engine=('ramp.deceleration',), si=DEG, **POS),
    _k('controller', 'ramp_final_band_deg', float, 'deg',
       'ramp mode: linear final approach within this distance',
       5.729577951308233, engine=('ramp.final_band',), si=DEG, **POS),
    _k('controller', 'blend_torque_limit_nm', float, 'N·m',
       "blend mode: |motor torque| the landing's trim may apply",
       0.1, errors=('blend.torque_limit',), engine=('blend.landing.torque_limit',), **POS),
    _k('controller', 'blend_final_band_deg', float, 'deg',
       'blend mode: remaining distance below which the required deceleration is held',
       0.05, errors=('blend.final_band',), engine=('blend.landing.final_band',), si=DEG, **POS),
    _k('controller', 'blend_taper_speed_dps', float, 'deg/s',
       'blend mode: the trim fades out below this speed',
       11.459155902616464, errors=('blend.taper_speed',), engine=('blend.landing.taper_speed',), si=DEG, **POS),
    _k('controller', 'blend_filter_s', float, 's',
       'blend mode: low-pass time constant of the observed disturbance in the trim (0 = none)',
       0.015, errors=('blend.filter_time',), engine=('blend.landing.filter_time',), **NONNEG),
    _k('controller', 'blend_observer_bandwidth_rad_s', float, 'rad/s',
       "blend mode: bandwidth of the landing's own current-input observer (at most 0.5 × sample rate)",
       120.0, errors=('blend.observer.bandwidth',), engine=('blend.observer_bandwidth_rad_s',), **POS),
    _k('controller', 'use_acceleration', bool, '',
       'predict with the estimated acceleration (eq. 8)',
       False, engine=('predictive.use_acceleration',)),
    _k('controller', 'fire_time_filter_s', float, 's',
       'time constant of the averaged predicted command instant (0 = off)',
       0.06, engine=('predictive.fire_time_filter',), **NONNEG),
    _k('controller', 'creep_speed_dps', float, 'deg/s',
       "predictive stop: creep approach, the speed reference drops to this speed (at the drive's start acceleration) and the brake fires from the settled creep (0 = none); more than the rest speed",
       0.0, errors=('drive_model.creep_speed',), engine=('predictive.creep_speed',), si=DEG, **NONNEG),
    _k('controller', 'pid_kp_per_s', float, '1/s',
       'PID position gain (output: speed reference)',
       20.0, engine=('pid.kp',), **NONNEG),
    _k('controller', 'pid_ki_per_s2', float, '1/s²',
       'PID integral gain',
       0.0, engine=('pid.ki',), **NONNEG),
    _k('controller', 'pid_kd', float, '1',
       'PID derivative gain (on the measurement)',
       0.0, engine=('pid.kd',), **NONNEG),
    _k('controller', 'pid_filter_s', float, 's',
       'PID derivative filter time constant',
       0.002, engine=('pid.derivative_filter_time',), **NONNEG),
    _k('controller', 'pid_deadband_deg', float, 'deg',
       'PID dead band: the P and I terms see the position error less this (0 = none)',
       0.0, engine=('pid.deadband',), si=DEG, **NONNEG),
    _k('controller', 'mpc_horizon', int, '1',
       'MPC horizon N (model steps)',
       50, minimum=2, maximum=500),
    _k('controller', 'mpc_step_s', float, 's',
       'MPC model step h',
       0.002, **POS),
    _k('controller', 'mpc_torque_limit_nm', float, 'N·m',
       'MPC bound on the motor torque |u|',
       0.02, **POS),
    _k('controller', 'adaptation', str, '',
       'learning across stops (predictive): braking learner on, off, or the terminal-error baseline',
       'on', engine=('adaptation.kind',), si=ADAPTATION, choices=('off', 'on', 'terminal')),
    _k('controller', 'adaptation_identify_drive', bool, '',
       'adaptation on: also identify J and the load while driving (eq. 1) for the next moves',
       True, engine=('adaptation.identify_drive',)),
    _k('controller', 'adaptation_drive_memory_s', float, 's',
       'memory of that identification (forgetting λ = exp(−Ts/memory))',
       10.0, engine=('adaptation.identifier_memory_s',), **POS),
    # [simulation]
    _k('simulation', 'sample_rate_hz', float, 'Hz',
       'control and sensor sample rate 1/Ts',
       1000.0, **POS),
    _k('simulation', 'duration_s', float, 's',
       'maximum simulated time; "auto": derived from the move so that every feasible stop finishes',
       'auto', **POS, auto=True),
    _k('simulation', 'settle_s', float, 's',
       'end the run once at rest this long after the stop',
       0.1, engine=('simulation.settle_time_s',), **POS),
    _k('simulation', 'rtol', float, '1',
       'CVODE relative tolerance',
       1e-07, engine=('simulation.rtol',), **POS),
    _k('simulation', 'atol', float, '1',
       'CVODE absolute tolerance',
       1e-09, engine=('simulation.atol',), **POS),
    _k('simulation', 'voltage_response', bool, '',
       "carry the motor's exact response to each voltage step analytically instead of restarting CVODE at every sample (false: the restart, ≈ 6× the steps)",
       True, engine=('simulation.voltage_response',)),
    _k('simulation', 'max_steps', int, '1',
       'CVODE step limit per sample interval',
       5000, engine=('simulation.max_steps',), minimum=1),
    _k('simulation', 'seed', int, '1',
       'noise seed',
       1, engine=('simulation.seed',), **NONNEG),

)

KEYS: Mapping[str, Key] = {k.path: k for k in SCHEMA}
SECTIONS: tuple[str, ...] = tuple(dict.fromkeys(k.section for k in SCHEMA))
DEFAULTS: Mapping[str, Any] = {k.path: k.default for k in SCHEMA}  # the scenario `paper`
