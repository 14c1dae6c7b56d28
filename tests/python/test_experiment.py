"""The closed-loop engine through the bindings: the paper's headline numbers, Python callback
controllers, determinism, configuration errors and CVODE failures."""

import math

import numpy as np
import pytest

import predstop
from predstop import _core
from predstop.experiments import build_config
from predstop.scenario import load_scenario

ARRAYS = ("t_s", "theta_rad", "omega_rad_s", "current_a", "brake_torque_nm", "voltage_v",
          "theta_meas_rad", "theta_est_rad", "omega_est_rad_s", "fire_time_s",
          "speed_reference_rad_s", "phase", "command_kind", "decoder_flags")


def run(controller, seed=1, **callback):
    config = _core.ExperimentConfig()
    config.controller = controller
    config.simulation.seed = seed
    return _core.Experiment(config).run(**callback)


def test_default_config_is_the_paper_scenario():
    c = _core.ExperimentConfig()
    assert c.plant.inertia_kgm2 == pytest.approx(5e-4)
    assert c.plant.brake_torque_nm == pytest.approx(0.02)
    assert c.plant.brake_lag_s == pytest.approx(5e-3)
    assert c.drive.dead_time_s == pytest.approx(0.02)
    assert c.simulation.sample_period_s == pytest.approx(1e-3)
    assert c.sensor.resolution_bits == 12
    assert math.degrees(c.sensor.white_noise_rms_rad) == pytest.approx(0.05)
    assert math.degrees(c.target_rad) == pytest.approx(90.0)
    assert c.controller == _core.ControllerKind.PREDICTIVE
    # The controller believes the true brake, delays and Coulomb friction; the engine's
    # components take their models from that belief.
    assert c.belief.brake_torque_nm == c.plant.brake_torque_nm
    assert c.belief.dead_time_s == c.drive.dead_time_s
    assert c.belief.brake_lag_s == c.plant.brake_lag_s
    assert c.belief.coulomb_torque_nm == c.plant.coulomb_torque_nm
    c.belief.inertia_kgm2 = 6e-4
    c.belief.inductance_h = 1e-3
    p = _core.prepared(c)
    assert p.predictive.inertia == p.current_observer.inertia == p.ramp.inertia == 6e-4
    assert p.drive_model.inductance == 1e-3
    assert p.current_observer.electrical_time_constant == pytest.approx(1e-3 / c.belief.resistance_ohm)
    assert _core.Experiment(c).config.predictive.inertia == 6e-4


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_reactive_overshoots_6_to_8_degrees_and_predictive_at_most_15_percent(seed):
    reactive = run(_core.ControllerKind.REACTIVE, seed)
    predictive = run(_core.ControllerKind.PREDICTIVE, seed)
    assert 6.0 <= math.degrees(reactive["overshoot_rad"]) <= 8.0
    assert predictive["overshoot_rad"] <= 0.15 * reactive["overshoot_rad"]
    assert abs(math.degrees(predictive["final_error_rad"])) < 0.5
    assert reactive["settled"] and predictive["settled"]


def ramp_tracking_error(r):
    """Mean |ω − ω_ref| / ω_c over the ramp (from ramp_start_time_s while the command is a speed
    reference), ω_c = |ω| at the ramp start; and the index of the first sample after the ramp."""
    start = int(np.searchsorted(r["t_s"], r["ramp_start_time_s"]))
    ramp = r["command_kind"][start:] == int(_core.CommandKind.SPEED_REFERENCE)
    end = start + int(np.argmin(ramp))
    w, ref = r["omega_rad_s"][start:end], r["speed_reference_rad_s"][start:end]
    return float(np.mean(np.abs(w - ref))) / abs(r["omega_rad_s"][start]), end


@pytest.mark.parametrize("seed", [1, 2, 3])
def test_ramp_mode_tracks_the_ramp_and_ends_on_target(seed):
    r = run(_core.ControllerKind.RAMP, seed)
    assert r["settled"]
    assert math.isfinite(r["ramp_start_time_s"])
    assert abs(math.degrees(r["final_error_rad"])) < 0.5
    assert math.degrees(r["overshoot_rad"]) < 0.1
    tracking, hold = ramp_tracking_error(r)
    assert tracking <= 0.05
    # The stop latches at the first HOLD: bridge off and brake on τ_d later, at rest.
    assert r["command_kind"][hold] == int(_core.CommandKind.HOLD)
    assert r["brake_fire_time_s"] == r["t_s"][hold]
    assert r["actuation_time_s"] == pytest.approx(r["t_s"][hold] + 0.02)
    assert r["phase"][-1] == int(_core.StopPhase.STOPPED)
    assert abs(r["omega_rad_s"][-1]) < 1e-3


def test_ramp_config_defaults_and_validation():
    c = _core.ExperimentConfig()
    assert _core.prepared(c).ramp.inertia == c.belief.inertia_kgm2 == c.plant.inertia_kgm2
    assert c.ramp.rest_speed == c.predictive.rest_speed
    assert c.ramp.deceleration == pytest.approx(7.0)
    assert c.ramp.final_band == pytest.approx(0.1)
    assert c.ramp.hold_band == pytest.approx(0.002)
    assert math.isnan(run(_core.ControllerKind.PREDICTIVE)["ramp_start_time_s"])
    c.controller = _core.ControllerKind.RAMP
    c.ramp.deceleration = 0.0
    with pytest.raises(_core.ParameterError, match=r"^ramp\.deceleration: "):
        _core.Experiment(c)


def test_result_layout():
    r = run(_core.ControllerKind.PREDICTIVE)
    n = len(r["t_s"])
    for key in ARRAYS:
        assert isinstance(r[key], np.ndarray), key
        assert r[key].shape == (n,), key
    assert r["theta_rad"].dtype == np.float64
    assert r["phase"].dtype == np.uint8
    assert r["decoder_flags"].dtype == np.uint32
    assert not r["decoder_flags"].any()  # the ideal sensor
    assert r["command_kind"][-1] == int(_core.CommandKind.HOLD)
    assert r["phase"][-1] == int(_core.StopPhase.STOPPED)
    fired = ~np.isnan(r["fire_time_s"])
    assert fired.any() and r["fire_time_s"][fired][0] == r["brake_fire_time_s"]
    assert r["actuation_time_s"] == pytest.approx(r["brake_fire_time_s"] + 0.02)
    for key in ("cvode_steps", "cvode_rhs_evals", "cvode_jac_evals"):
        assert r[key] > 0
    # Overshoot is measured on the true angle: largest excursion past the target, >= 0.
    target = _core.ExperimentConfig().target_rad
    assert r["overshoot_rad"] == pytest.approx(max(0.0, np.max(r["theta_rad"] - target)))
    assert r["final_error_rad"] == pytest.approx(r["theta_rad"][-1] - target)


def test_python_callback_controller_reproduces_the_builtin_reactive_stop():
    config = _core.ExperimentConfig()
    config.sensor.white_noise_rms_rad = 0.0
    config.sensor.colored_noise_rms_rad = 0.0
    config.drive.stop_arm_speed_rad_s = 0.0
    config.controller = _core.ControllerKind.REACTIVE
    builtin = _core.Experiment(config).run()

    params = _core.ReactiveStopParams()
    params.target = config.target_rad
    params.rest_speed = config.reactive.rest_speed
    reactive = _core.ReactiveStop(params)
    seen = []

    def controller(estimate):
        seen.append(estimate.time)
        return reactive.step(estimate)

    config.controller = _core.ControllerKind.CALLBACK
    mine = _core.Experiment(config).run(controller)
    assert len(seen) == len(mine["t_s"])
    np.testing.assert_array_equal(mine["theta_rad"], builtin["theta_rad"])
    assert mine["brake_fire_time_s"] == builtin["brake_fire_time_s"]


def test_python_callback_can_fire_between_samples():
    config = _core.ExperimentConfig()
    config.controller = _core.ControllerKind.CALLBACK

    def controller(estimate):
        if estimate.angle < 1.0:
            return _core.Command(kind=_core.CommandKind.DRIVE)
        return _core.Command(kind=_core.CommandKind.BRAKE, fire_time=estimate.time + 4.5e-4)

    r = _core.Experiment(config).run(callback=controller)
    assert r["brake_fire_time_s"] % 1e-3 == pytest.approx(4.5e-4, abs=1e-12)
    assert r["settled"]
    assert r["theta_rad"][-1] > 1.0


def test_python_callback_errors_propagate():
    config = _core.ExperimentConfig()
    config.controller = _core.ControllerKind.CALLBACK

    def broken(estimate):
        if estimate.time > 0.05:
            raise KeyError("controller failed")
        return _core.Command()

    with pytest.raises(KeyError, match="controller failed"):
        _core.Experiment(config).run(broken)
    with pytest.raises(TypeError, match="^callback: must return a Command, got str"):
        _core.Experiment(config).run(lambda estimate: "not a command")
    with pytest.raises(TypeError, match="^callback: must be callable"):
        _core.Experiment(config).run(42)


def test_callback_and_controller_selection_must_agree():
    with pytest.raises(_core.ParameterError, match="^controller: "):
        _core.Experiment().run(lambda e: _core.Command())
    config = _core.ExperimentConfig()
    config.controller = _core.ControllerKind.CALLBACK
    with pytest.raises(_core.ParameterError, match="^controller: "):
        _core.Experiment(config).run()


def test_same_seed_identical_different_seed_different():
    a = run(_core.ControllerKind.PREDICTIVE, seed=7)
    b = run(_core.ControllerKind.PREDICTIVE, seed=7)
    c = run(_core.ControllerKind.PREDICTIVE, seed=8)
    for key in ARRAYS:
        assert a[key].tobytes() == b[key].tobytes(), key
    assert not np.array_equal(a["theta_meas_rad"], c["theta_meas_rad"][: len(a["t_s"])])
    assert a["brake_fire_time_s"] != c["brake_fire_time_s"]


@pytest.mark.parametrize("path,value,field", [
    ("plant.inertia_kgm2", 0.0, "plant.inertia_kgm2"),
    ("plant.static_torque_nm", 1e-3, "plant.static_torque_nm"),
    ("plant.load.torque_nm", math.nan, "plant.load.torque_nm"),
    ("drive.speed_kp_v_s_per_rad", -1.0, "drive.speed_kp_v_s_per_rad"),
    ("sensor.resolution_bits", 64, "sensor.resolution_bits"),
    ("simulation.sample_period_s", 0.0, "simulation.sample_period_s"),
    ("simulation.max_steps", 0, "simulation.max_steps"),
    ("current_observer.bandwidth", 1e4, "current_observer.bandwidth"),
    ("belief.inductance_h", 0.0, "belief.inductance_h"),
    ("current_sensor.offset_a", math.inf, "current_sensor.offset_a"),
    ("belief.dead_time_s", -0.1, "belief.dead_time_s"),
    ("predictive.rest_speed", -0.1, "predictive.rest_speed"),
    ("target_rad", math.inf, "config.target_rad"),
])
def test_bad_config_raises_parameter_error_naming_the_field(path, value, field):
    config = _core.ExperimentConfig()
    *parents, leaf = path.split(".")
    obj = config
    for name in parents:
        obj = getattr(obj, name)
    setattr(obj, leaf, value)
    with pytest.raises(_core.ParameterError) as info:
        _core.Experiment(config)
    assert str(info.value).startswith(field + ": ")
    assert isinstance(info.value, ValueError)
    # The field and the rule come apart without parsing the message.
    assert info.value.field == field
    assert str(info.value) == f"{info.value.field}: {info.value.reason}"


@pytest.mark.parametrize("path,value,field,reason,message", [
    # A core status of a component: the component's path and the status's field.
    ("current_observer.disturbance_hold_time", -1.0, "current_observer.disturbance_hold_time",
     "must be finite and >= 0 [s]", None),
    ("adaptation.learner.brake_share", 2.0, "adaptation.learner.brake_share", "must be in [0, 1]",
     None),
    ("adaptation.learner.iterations", 0, "adaptation.learner.iterations", "must be in [1, 100]",
     None),
    # A core message naming two fields: .field is the first, the message is unchanged.
    ("ramp.hold_band", -1.0, "ramp.final_band", "must be finite and > 0 [rad]",
     "ramp.final_band/hold_band: must be finite and > 0 [rad]"),
    # A rule joining several belief fields: the belief field, the component's rule.
    ("belief.load_torque_nm", 0.05, "belief.load_torque_nm",
     "must be finite with |load_torque| < brake_torque + coulomb_torque (the brake must hold the load) [N*m]",
     None),
])
def test_engine_error_carries_the_engine_field_and_the_reason(path, value, field, reason, message):
    config = _core.ExperimentConfig()
    if path.startswith("ramp."):
        config.controller = _core.ControllerKind.RAMP
    *parents, leaf = path.split(".")
    obj = config
    for name in parents:
        obj = getattr(obj, name)
    setattr(obj, leaf, value)
    with pytest.raises(_core.ParameterError) as info:
        _core.Experiment(config)
    assert info.value.field == field
    assert info.value.reason == reason
    assert str(info.value) == (message or f"{field}: {reason}")


def test_cvode_failure_raises_simulation_error_with_the_flag():
    config = _core.ExperimentConfig()
    config.simulation.max_steps = 2
    with pytest.raises(_core.SimulationError, match=r"CV_TOO_MUCH_WORK \(-1\)") as info:
        _core.Experiment(config).run()
    assert isinstance(info.value, RuntimeError)
    assert isinstance(info.value, predstop.SimulationError)
    assert "mxstep" in str(info.value)


def test_open_loop_plant_errors():
    with pytest.raises(_core.ParameterError, match=r"^times_s\[1\]: "):
        _core.simulate_plant(_core.PlantParams(), [0.2, 0.1])
    with pytest.raises(_core.SimulationError, match="CV_TOO_MUCH_WORK"):
        _core.simulate_plant(_core.PlantParams(), [1.0], voltage_v=3.0, max_steps=3)
    result = _core.simulate_plant(_core.PlantParams(), [0.0, 0.1], voltage_v=3.0)
    assert result["states"].shape == (2, len(_core.PLANT_STATE_NAMES))
    assert result["omega_rad_s"][1] > 0.0


def test_fire_time_filter_reaches_the_engine_and_zero_turns_it_off():
    on = build_config(load_scenario("paper"), "predictive", "brake")
    assert on.predictive.fire_time_filter == pytest.approx(0.06)
    off = build_config(load_scenario("paper", ["controller.fire_time_filter_s=0"]), "predictive", "brake")
    assert off.predictive.fire_time_filter == 0.0
