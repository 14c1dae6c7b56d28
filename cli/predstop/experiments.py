"""Experiments: a scenario → the compiled engine's configuration → one closed-loop run → trajectory
and metrics. The loop itself runs in C++ (predstop._core.Experiment); only a Python controller
(the MPC baseline) is called back per sample."""

from __future__ import annotations

import functools
import math
from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from predstop import _core
from predstop.metrics import StopMetrics, compute_metrics
from predstop.mpc import MpcController, MpcParams
from predstop.output import write_columns_csv, write_rows_csv
from predstop.reach import FOLLOWING_ERROR, reached, target_band_rad
from predstop.scenario import AUTO, CONTROLLERS, MODES, Scenario

RAD = math.pi / 180.0

_LOAD_KINDS = {
    "none": "CONSTANT",
    "time": "STEP_AT_TIME",
    "angle": "STEP_AT_ANGLE",
}


def build_config(scenario: Scenario, controller: str, mode: str) -> "_core.ExperimentConfig":
    """Translate a validated scenario (units in key names) into the engine's SI configuration."""
    if controller not in CONTROLLERS:
        raise _core.ParameterError(f"controller: unknown {controller!r} (choose from {', '.join(CONTROLLERS)})")
    if mode not in MODES:
        raise _core.ParameterError(f"mode: unknown {mode!r} (choose from {', '.join(MODES)})")
    s = scenario
    cfg = _core.ExperimentConfig()
    cfg.target_rad = s["motion.target_deg"] * RAD

    plant = cfg.plant
    plant.inertia_kgm2 = s["plant.inertia_kgm2"]
    plant.viscous_nm_s_per_rad = s["plant.viscous_nms_per_rad"]
    plant.coulomb_torque_nm = s["plant.coulomb_torque_nm"]
    plant.static_torque_nm = s["plant.static_torque_nm"]
    plant.stribeck_speed_rad_s = s["plant.stribeck_speed_dps"] * RAD
    plant.bristle_stiffness_nm_per_rad = s["plant.bristle_stiffness_nm_per_rad"]
    plant.bristle_damping_nm_s_per_rad = s["plant.bristle_damping_nms_per_rad"]
    plant.resistance_ohm = s["motor.resistance_ohm"]
    plant.inductance_h = s["motor.inductance_h"]
    plant.torque_constant_nm_per_a = s["motor.torque_constant_nm_per_a"]
    plant.back_emf_v_s_per_rad = s["motor.back_emf_v_s_per_rad"]
    plant.brake_torque_nm = s["brake.torque_nm"]
    plant.brake_lag_s = s["brake.lag_s"]
    plant.brake_delivered_fraction = s["brake.delivered_pct"] / 100.0
    load = plant.load
    load.torque_nm = s["load.torque_nm"]
    load.step_torque_nm = s["load.torque_nm"] + s["load.step_torque_nm"]
    load.step_time_s = s["load.step_time_s"]
    load.step_angle_rad = s["load.step_angle_deg"] * RAD
    load.spring_nm_per_rad = s["load.spring_nm_per_rad"]
    load.spring_rest_angle_rad = s["load.spring_zero_deg"] * RAD
    kind = "SPRING" if s["load.spring_nm_per_rad"] > 0 else _LOAD_KINDS[s["load.step_by"]]
    load.kind = getattr(_core.LoadKind, kind)
    plant.load = load
    cfg.plant = plant

    drive = cfg.drive
    drive.cruise_speed_rad_s = s["motion.speed_dps"] * RAD
    drive.start_acceleration_rad_s2 = s["motion.acceleration_dps2"] * RAD
    drive.speed_kp_v_s_per_rad = s["drive.speed_kp_v_s_per_rad"]
    drive.speed_ki_v_per_rad = s["drive.speed_ki_v_per_rad"]
    drive.supply_voltage_v = s["motor.supply_v"]
    drive.dead_time_s = s["brake.dead_time_s"]
    cfg.drive = drive

    sensor = cfg.sensor
    sensor.latency_s = s["sensor.latency_s"]
    sensor.white_noise_rms_rad = s["sensor.noise_deg_rms"] * RAD
    sensor.colored_noise_rms_rad = s["sensor.colored_noise_deg_rms"] * RAD
    sensor.colored_noise_time_s = s["sensor.colored_noise_time_s"]
    sensor.spike_probability = s["sensor.spike_probability"]
    sensor.spike_amplitude_rad = s["sensor.spike_deg"] * RAD
    sensor.resolution_bits = s["sensor.bits"]
    _configure_magnet(sensor, s)
    cfg.sensor = sensor

    current = cfg.current_sensor
    current.white_noise_rms_a = s["sensor.current_noise_rms_a"]
    current.offset_a = s["sensor.current_offset_a"]
    current.adc_bits = s["sensor.current_adc_bits"]
    current.full_scale_a = s["sensor.current_full_scale_a"]
    cfg.current_sensor = current

    obs = cfg.observer
    obs.bandwidth = s["observer.bandwidth_rad_s"]
    obs.latency = s["sensor.latency_s"]
    obs.outlier_gate = s["observer.outlier_gate_deg"] * RAD
    obs.acceleration_filter_time = s["observer.acceleration_filter_s"]
    cfg.observer = obs

    # The Kalman gate is on the normalized innovation |y|/√S; √S ≥ σ (= √r) and stays close to it
    # once converged, so outlier_gate_deg / σ keeps about the same gate in degrees as the tracking
    # observer's.
    kal = cfg.kalman
    noise = s["observer.kalman_noise_deg_rms"]
    kal.process_noise = s["observer.kalman_jerk_psd_rad2_s5"]
    kal.measurement_noise = (noise * RAD) ** 2
    kal.latency = s["sensor.latency_s"]
    kal.outlier_gate = s["observer.outlier_gate_deg"] / noise
    cfg.kalman = kal
    # The current observer's motor model is the controller's belief of the mechanics and the
    # motor's nameplate torque constant; its gate is the tracking observer's, in degrees.
    cur = cfg.current_observer
    cur.bandwidth = s["observer.current_bandwidth_rad_s"]
    cur.cruise_bandwidth = s["observer.current_cruise_bandwidth_rad_s"]
    cur.narrowing_time = s["observer.current_narrowing_time_s"]
    cur.disturbance_bandwidth = s["observer.current_disturbance_bandwidth_rad_s"]
    cur.disturbance_gate = s["observer.current_disturbance_gate_sigma"]
    cur.disturbance_hold_speed = s["observer.current_disturbance_hold_speed_dps"] * RAD
    cur.disturbance_hold_time = s["observer.current_disturbance_hold_time_s"]
    cur.latency = s["sensor.latency_s"]
    cur.outlier_gate = s["observer.outlier_gate_deg"] * RAD
    cur.inertia = s["controller.model_inertia_kgm2"]
    cur.torque_constant = s["motor.torque_constant_nm_per_a"]
    cur.coulomb_torque = s["controller.model_coulomb_torque_nm"]
    cur.viscous_coefficient = s["controller.model_viscous_nms_per_rad"]
    cur.static_torque = s["controller.model_static_torque_nm"]
    cur.stribeck_speed = s["controller.model_stribeck_speed_dps"] * RAD
    cur.electrical_time_constant = s["motor.inductance_h"] / s["motor.resistance_ohm"]  # nameplate L/R
    cur.resistance = s["motor.resistance_ohm"]
    cur.back_emf = s["motor.back_emf_v_s_per_rad"]
    cur.current_correction_bandwidth = s["observer.current_correction_bandwidth_rad_s"]
    cfg.current_observer = cur
    cfg.observer_kind = {
        "tracking": _core.ObserverKind.TRACKING,
        "kalman": _core.ObserverKind.KALMAN,
        "current": _core.ObserverKind.CURRENT,
    }[s["observer.kind"]]

    pred = cfg.predictive
    pred.inertia = s["controller.model_inertia_kgm2"]
    pred.brake_torque = s["controller.model_brake_torque_nm"]
    pred.dead_time = s["controller.model_dead_time_s"]
    pred.brake_lag = s["controller.model_brake_lag_s"]
    pred.coulomb_torque = s["controller.model_coulomb_torque_nm"]
    pred.viscous_coefficient = s["controller.model_viscous_nms_per_rad"]
    pred.load_torque = 0.0
    pred.use_acceleration = s["controller.use_acceleration"]
    pred.fire_time_filter = s["controller.fire_time_filter_s"]
    pred.rest_compliance = s["controller.model_rest_compliance_rad_per_nm"]
    cfg.predictive = pred
    cfg.predictor = {"drive": _core.PredictorKind.DRIVE_MODEL,
                     "constant_speed": _core.PredictorKind.CONSTANT_SPEED}[s["controller.predictor"]]
    cfg.prediction_horizon_s = s["controller.prediction_horizon_s"]
    cfg.fire_time_average_delay_s = s["controller.fire_time_average_delay_s"]
    # The drive-aware stop's motor belief: the nameplate (R, L, K_t, K_e); the drive's own
    # settings and the mechanics are copied in by the engine.
    model = cfg.drive_model
    model.resistance = s["motor.resistance_ohm"]
    model.inductance = s["motor.inductance_h"]
    model.torque_constant = s["motor.torque_constant_nm_per_a"]
    model.back_emf = s["motor.back_emf_v_s_per_rad"]
    cfg.drive_model = model

    pid = cfg.pid
    pid.kp = s["controller.pid_kp_per_s"]
    pid.ki = s["controller.pid_ki_per_s2"]
    pid.kd = s["controller.pid_kd"]
    pid.derivative_filter_time = s["controller.pid_filter_s"]
    pid.output_limit = abs(s["motion.speed_dps"]) * RAD
    cfg.pid = pid

    sim = cfg.simulation
    sim.duration_s = run_duration_s(s)
    sim.sample_period_s = 1.0 / s["simulation.sample_rate_hz"]
    sim.rtol = s["simulation.rtol"]
    sim.atol = s["simulation.atol"]
    sim.max_steps = s["simulation.max_steps"]
    sim.seed = s["simulation.seed"]
    sim.settle_time_s = s["simulation.settle_s"]
    cfg.simulation = sim

    ramp = cfg.ramp
    ramp.deceleration = s["controller.ramp_deceleration_dps2"] * RAD
    ramp.final_band = s["controller.ramp_final_band_deg"] * RAD
    ramp.inertia = s["controller.model_inertia_kgm2"]
    cfg.ramp = ramp

    # The drive's brake monitor: its own speed estimate (its outlier gate is the engine's, 1°).
    monitor = cfg.brake_monitor
    monitor.monitor = s["brake.monitor"] == "on"
    monitor.fraction = s["brake.monitor_fraction"]
    monitor.window_s = s["brake.monitor_window_s"]
    monitor.history_s = s["brake.monitor_history_s"]
    monitor.bandwidth_rad_s = s["brake.monitor_bandwidth_rad_s"]
    monitor.motor_braking_nm = s["brake.motor_braking_nm"]
    cfg.brake_monitor = monitor
    _configure_sequence(cfg, s)

    blend = cfg.blend
    blend.enabled = controller == "predictive" and mode == "blend"
    blend.landing.torque_limit = s["controller.blend_torque_limit_nm"]
    blend.landing.final_band = s["controller.blend_final_band_deg"] * RAD
    blend.landing.taper_speed = s["controller.blend_taper_speed_dps"] * RAD
    blend.landing.filter_time = s["controller.blend_filter_s"]
    blend.landing.rest_speed = cfg.predictive.rest_speed
    blend.observer_bandwidth_rad_s = s["controller.blend_observer_bandwidth_rad_s"]
    cfg.blend = blend

    if controller == "predictive" and mode == "ramp":
        cfg.controller = _core.ControllerKind.RAMP
    else:
        cfg.controller = {
            "predictive": _core.ControllerKind.PREDICTIVE,
            "reactive": _core.ControllerKind.REACTIVE,
            "pid": _core.ControllerKind.PID,
            "mpc": _core.ControllerKind.CALLBACK,
        }[controller]
    return cfg


SPEED_DRAW_STREAM = 0x6D6F766573  # the per-move speed draw's own stream of simulation.seed
_ADAPTATION = {"off": "OFF", "on": "BRAKING", "terminal": "TERMINAL"}


def move_speeds_dps(s: Scenario) -> np.ndarray | None:
    """|cruise speed| of each move [deg/s] when motion.speed_random_max_dps > 0: uniform in
    [speed_random_min_dps, speed_random_max_dps], drawn from simulation.seed (same seed, same
    speeds); None otherwise (every move at motion.speed_dps)."""
    hi = s["motion.speed_random_max_dps"]
    if hi <= 0.0:
        return None
    rng = np.random.default_rng([s["simulation.seed"], SPEED_DRAW_STREAM])
    return rng.uniform(s["motion.speed_random_min_dps"], hi, s["motion.moves"])


def _configure_sequence(cfg: "_core.ExperimentConfig", s: Scenario) -> None:
    """Move sequence (motion.moves, step, per-move speeds, drift) and learning across stops."""
    seq = cfg.sequence
    seq.moves = s["motion.moves"]
    seq.step_rad = 0.0 if s["motion.step_deg"] == AUTO else s["motion.step_deg"] * RAD
    speeds = move_speeds_dps(s)
    if speeds is not None:
        seq.cruise_speeds_rad_s = speeds * RAD
    seq.brake_fade_per_move = s["brake.fade_per_move_pct"] / 100.0
    seq.load_change_nm_per_move = s["load.change_per_move_nm"]
    cfg.sequence = seq
    adaptation = cfg.adaptation
    adaptation.kind = getattr(_core.AdaptationKind, _ADAPTATION[s["controller.adaptation"]])
    adaptation.identify_drive = s["controller.adaptation_identify_drive"]
    adaptation.identifier_memory_s = s["controller.adaptation_drive_memory_s"]
    cfg.adaptation = adaptation


AUTO_MARGIN = 1.5  # simulation.duration_s = "auto": this many times the predicted move + stop
AUTO_EXTRA_S = 0.5  # … plus settle_s plus this [s]
AUTO_MAX_S = 600.0  # … bounded to this simulated time [s]
AUTO_MAX_SAMPLES = 1_000_000  # … and to this many samples (the run's buffers: ~0.1 GB)


def auto_duration_s(s: Scenario) -> float:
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


def run_duration_s(s: Scenario) -> float:
    """simulation.duration_s, or auto_duration_s when it is "auto" [s]."""
    value = s["simulation.duration_s"]
    return auto_duration_s(s) if value == AUTO else float(value)


# Engine fields (as the engine's ParameterError names them) → the scenario key that sets them.
ENGINE_KEYS = {
    "observer.bandwidth": "observer.bandwidth_rad_s",
    "observer.acceleration_filter_time": "observer.acceleration_filter_s",
    "observer.outlier_gate": "observer.outlier_gate_deg",
    "observer.latency": "sensor.latency_s",
    "kalman.process_noise": "observer.kalman_jerk_psd_rad2_s5",
    "kalman.measurement_noise": "observer.kalman_noise_deg_rms",
    "kalman.outlier_gate": "observer.outlier_gate_deg",
    "kalman.latency": "sensor.latency_s",
    "current_observer.bandwidth": "observer.current_bandwidth_rad_s",
    "current_observer.cruise_bandwidth": "observer.current_cruise_bandwidth_rad_s",
    "current_observer.disturbance_bandwidth": "observer.current_disturbance_bandwidth_rad_s",
    "current_observer.disturbance_hold_speed": "observer.current_disturbance_hold_speed_dps",
    "current_observer.disturbance_hold_time": "observer.current_disturbance_hold_time_s",
    "current_observer.current_correction_bandwidth": "observer.current_correction_bandwidth_rad_s",
    "current_observer.resistance": "motor.resistance_ohm",
    "current_observer.back_emf": "motor.back_emf_v_s_per_rad",
    "current_observer.static_torque": "controller.model_static_torque_nm",
    "current_observer.latency": "sensor.latency_s",
    "current_observer.outlier_gate": "observer.outlier_gate_deg",
    "drive_model.horizon": "controller.prediction_horizon_s",
    "drive_model.average_delay": "controller.fire_time_average_delay_s",
    "current_sensor.white_noise_rms_a": "sensor.current_noise_rms_a",
    "current_sensor.offset_a": "sensor.current_offset_a",
    "current_sensor.adc_bits": "sensor.current_adc_bits",
    "current_sensor.full_scale_a": "sensor.current_full_scale_a",
    "predictive.fire_time_filter": "controller.fire_time_filter_s",
    "predictive.rest_compliance": "controller.model_rest_compliance_rad_per_nm",
    "pid.output_limit": "motion.speed_dps",
    "ramp.deceleration": "controller.ramp_deceleration_dps2",
    "ramp.final_band": "controller.ramp_final_band_deg",
    "blend.torque_limit": "controller.blend_torque_limit_nm",
    "blend.final_band": "controller.blend_final_band_deg",
    "blend.taper_speed": "controller.blend_taper_speed_dps",
    "blend.filter_time": "controller.blend_filter_s",
    "blend.observer_bandwidth_rad_s": "controller.blend_observer_bandwidth_rad_s",
    "blend.observer.bandwidth": "controller.blend_observer_bandwidth_rad_s",
    "simulation.sample_period_s": "simulation.sample_rate_hz",
    "brake_monitor.bandwidth_rad_s": "brake.monitor_bandwidth_rad_s",
    "brake_monitor.expected_deceleration": "controller.model_brake_torque_nm",
    "sequence.moves": "motion.moves",
    "adaptation.identifier_memory_s": "controller.adaptation_drive_memory_s",
    "sequence.cruise_speeds_rad_s": "motion.speed_random_min_dps",
    "sequence.brake_fade_per_move": "brake.fade_per_move_pct",
    "sequence.load_change_nm_per_move": "load.change_per_move_nm",
}


def _scenario_error(exc: Exception) -> Exception:
    """A ParameterError of the engine with its field renamed to the scenario key that sets it."""
    text = str(exc)
    field, sep, rest = text.partition(": ")
    if sep and field in ENGINE_KEYS:
        note = " (sample_period = 1 / simulation.sample_rate_hz)" if "sample_period" in rest else ""
        return _core.ParameterError(f"{ENGINE_KEYS[field]}: {rest}{note}")
    return exc


@functools.lru_cache(maxsize=8)
def _magpylib_table(diameter_mm: float, height_mm: float, polarization_t: float, air_gap_mm: float,
                    radial_offset_mm: float) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    from predstop.magnet_field import cylinder_field_table

    return cylinder_field_table(diameter_mm, height_mm, polarization_t, air_gap_mm, radial_offset_mm, samples=720)


def _configure_magnet(sensor: "_core.SensorParams", s: Scenario) -> None:
    """The [magnet] section: which angle source, the field model, the front end, the calibration."""
    kind = s["magnet.model"]
    if kind == "ideal":
        sensor.model = _core.SensorModel.IDEAL
        return
    m = sensor.magnet
    m.channels = s["magnet.channels"]
    m.amplitude_t = s["magnet.amplitude_mt"] * 1e-3
    m.offset_x_rel = s["magnet.offset_x_pct"] / 100.0
    m.offset_y_rel = s["magnet.offset_y_pct"] / 100.0
    m.gain_mismatch_rel = s["magnet.gain_mismatch_pct"] / 100.0
    m.phase_error_rad = s["magnet.phase_error_deg"] * RAD
    m.harmonic2_rel = s["magnet.harmonic2_pct"] / 100.0
    m.harmonic3_rel = s["magnet.harmonic3_pct"] / 100.0
    m.harmonic4_rel = s["magnet.harmonic4_pct"] / 100.0
    m.field_noise_rms_t = s["magnet.field_noise_mt_rms"] * 1e-3
    m.adc_bits = s["magnet.adc_bits"]
    m.adc_full_scale_t = s["magnet.adc_full_scale_mt"] * 1e-3
    m.skew_s = s["magnet.skew_s"]
    m.field_loss_time_s = s["magnet.field_loss_time_s"]
    m.calibration_source = {"none": _core.CalibrationSource.NONE, "fit": _core.CalibrationSource.FIT}[
        s["magnet.calibration"]]
    if kind == "magpylib":
        angle, bx, by = _magpylib_table(s["magnet.diameter_mm"], s["magnet.height_mm"], s["magnet.polarization_t"],
                                        s["magnet.air_gap_mm"], s["magnet.radial_offset_mm"])
        m.table_angle_rad, m.table_bx_t, m.table_by_t = angle, bx, by
        m.amplitude_t = float(np.median(np.hypot(bx, by)))
        sensor.model = _core.SensorModel.TABLE
    else:
        sensor.model = _core.SensorModel.HARMONIC
    sensor.magnet = m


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
    moves: Sequence[Mapping[str, Any]] = ()  # per-move rows (move_rows) when motion.moves > 1
    # The last move's target neighbourhood (short, past) [deg] (predstop.reach), and the moves
    # (1-based) that came to rest outside their own
    target_band_deg: tuple[float, float] = (math.nan, math.nan)
    following_error_moves: tuple[int, ...] = ()

    def summary(self) -> dict[str, Any]:
        """Flat metrics dict (JSON-ready)."""
        out: dict[str, Any] = {"controller": self.controller, "mode": self.mode}
        out.update(self.metrics.as_dict())
        out["status"] = self.status
        out["fault_time_s"] = self.fault_time_s if math.isfinite(self.fault_time_s) else None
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
        raise _scenario_error(exc) from None
    raw = experiment.run(mpc)
    arrays = {k: np.asarray(v) for k, v in raw.items() if isinstance(v, np.ndarray)}
    moves = tuple(move_rows(raw["moves"])) if scenario["motion.moves"] > 1 else ()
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
    return RunResult(scenario.name, controller, mode if controller == "predictive" else "-",
                     target_rad, arrays, metrics, extras, status=status, fault_time_s=fault_time, moves=moves,
                     target_band_deg=(band[0] / RAD, band[1] / RAD), following_error_moves=missed)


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


def move_rows(moves: Sequence[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """The engine's per-move results in scenario units (deg, s; NaN → None): move, target_deg,
    final_error_deg, overshoot_deg, at_rest, command_time_s and stop_time_s (from the move's
    start), the true brake torque and load of the move (drift), and the braking model: the belief
    the stop used (model_*) and the learner's estimate after the move with its σ (estimate_*)."""
    deg = 180.0 / math.pi
    out = []
    for m in moves:
        b, e, sd = m["belief"], m["estimate"], m["estimate_std"]
        out.append({
            "move": int(m["move"]),
            "target_deg": float(m["target_rad"]) * deg,
            "final_error_deg": _finite(m["final_error_rad"], deg),
            "overshoot_deg": float(m["overshoot_rad"]) * deg,
            "at_rest": bool(m["at_rest"]),
            "command_time_s": _finite(m["command_time_s"]),
            "stop_time_s": _finite(m["stop_time_s"]),
            "start_time_s": float(m["start_time_s"]),
            "first_sample": int(m["first_sample"]),
            "samples": int(m["samples"]),
            "cruise_speed_dps": float(m["cruise_speed_rad_s"]) * deg,
            "plant_brake_torque_nm": float(m["plant_brake_torque_nm"]),
            "plant_load_torque_nm": float(m["plant_load_torque_nm"]),
            "fault_time_s": _finite(m["fault_time_s"]),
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


RESULT_KEYS = ("controller", "overshoot_deg", "final_error_deg", "settle_time_s", "command_time_s",
               "stop_time_s", "speed_tracking_error_pct")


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
