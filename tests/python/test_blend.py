"""Predictive mode blend (closed-loop landing): the brake fires at the predicted instant, the motor
trims the landing. From the CLI and the API: on the issue's mismatch plant the first stop lands
within 0.2° where brake mode misses by over 4°; the defaults equal the C++ ones; bad settings
name their key or field."""

import json
import math

import pytest
from click.testing import CliRunner

import predstop
from predstop import _core
from predstop.cli import main
from predstop.experiments import build_config
from predstop.scenario import load_scenario

MISMATCH = ["brake.monitor=off", "plant.inertia_kgm2=6.5e-4", "brake.torque_nm=0.015", "brake.dead_time_s=0.027",
            "load.torque_nm=-0.002"]


def _run(mode, keys):
    args = ["run", "--mode", mode, "--json"]
    for k in keys:
        args += ["--set", k]
    result = CliRunner().invoke(main, args, catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return json.loads(result.output)


def test_blend_lands_the_first_stop_on_an_unknown_plant():
    brake, blend = _run("brake", MISMATCH), _run("blend", MISMATCH)
    assert blend["mode"] == "blend"
    assert blend["status"] == "stopped"
    assert brake["final_error_deg"] > 4.0
    assert abs(blend["final_error_deg"]) <= 0.2
    # The same command instant, an earlier rest than the brake alone gives.
    assert blend["command_time_s"] == pytest.approx(brake["command_time_s"], abs=1e-12)
    assert blend["stop_time_s"] < brake["stop_time_s"]


@pytest.mark.parametrize(("speed", "target"), [(-200.0, -120.0), (280.0, 45.0), (70.0, 300.0)])
def test_blend_lands_across_speeds_distances_and_directions(speed, target):
    keys = MISMATCH + [f"motion.speed_dps={speed}", f"motion.target_deg={target}"]
    assert abs(_run("brake", keys)["final_error_deg"]) > 1.0
    assert abs(_run("blend", keys)["final_error_deg"]) <= 0.2


def test_blend_on_the_nominal_plant_stays_exact():
    assert abs(_run("blend", [])["final_error_deg"]) <= 0.12


def test_blend_is_deterministic():
    a = CliRunner().invoke(main, ["run", "--mode", "blend", "--json"], catch_exceptions=False).output
    b = CliRunner().invoke(main, ["run", "--mode", "blend", "--json"], catch_exceptions=False).output
    assert a == b


def test_blend_scenario_defaults_equal_the_cpp_defaults():
    cfg = build_config(load_scenario("paper"), "predictive", "blend")
    assert cfg.blend.enabled
    default = _core.ExperimentConfig().blend
    assert not default.enabled
    assert cfg.blend.observer_bandwidth_rad_s == pytest.approx(default.observer_bandwidth_rad_s)
    for name in ("torque_limit", "final_band", "taper_speed", "rest_speed", "filter_time"):
        assert getattr(cfg.blend.landing, name) == pytest.approx(getattr(default.landing, name), rel=1e-12), name
    assert not build_config(load_scenario("paper"), "predictive", "brake").blend.enabled
    assert not build_config(load_scenario("paper"), "reactive", "blend").blend.enabled


@pytest.mark.parametrize("key", ["controller.blend_torque_limit_nm=0", "controller.blend_taper_speed_dps=-1",
                                 "controller.blend_final_band_deg=nan"])
def test_bad_blend_settings_are_one_line_exit_2(key):
    result = CliRunner().invoke(main, ["run", "--mode", "blend", "--set", key])
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and key.split("=")[0] in lines[0], result.output


def test_an_observer_bandwidth_beyond_the_sample_rate_is_limited():
    s = load_scenario("paper", ["controller.blend_observer_bandwidth_rad_s=2000"])
    # Limited to 0.5/Ts like the other observers' bandwidths: the run still works.
    r = predstop.experiments.run(s, mode="blend")
    assert r.status == "stopped"


def test_core_blend_landing_from_python():
    p = _core.BlendLandingParams()
    p.target = 1.0
    landing = _core.BlendLanding(p)
    landing.start(0.0, 1.0)
    cmd = landing.step(_core.Estimate(0.01, 0.9, 2.0, 0.0), 0.0)
    assert cmd.kind == _core.CommandKind.TORQUE_REFERENCE
    assert abs(cmd.torque_reference) <= p.torque_limit
    carried = lag_carry(p, 0.01)
    assert landing.required_deceleration == pytest.approx((2.0 + carried) ** 2 / (2 * (0.1 + carried * p.brake_lag)),
                                                          rel=1e-9)
    assert landing.step(_core.Estimate(0.02, 0.95, math.nan, 0.0)).kind == _core.CommandKind.BRAKE
    assert landing.faulted and landing.fault_reason == _core.Status.NON_FINITE_MEASUREMENT
    p.torque_limit = 0.0
    with pytest.raises(predstop.ParameterError, match="torque_limit"):
        _core.BlendLanding(p)


def lag_carry(p, since):
    """a_l = r·τ_b·T_b/J: the speed the brake's lag still lets the shaft carry at `since` after the actuation [rad/s]."""
    return math.exp(-since / p.brake_lag) * p.brake_lag * p.brake_torque / p.inertia


def test_a_healthy_brake_passes_the_monitor_in_blend_mode():
    # Seed 2 put a trim profile into the monitor's fit that read as 29.1 of the required 29.9 rad/s²
    # while the brake alone gave 43: the monitor now judges the angle less the trim's own travel.
    for seed in (1, 2, 3):
        r = predstop.experiments.run(load_scenario("paper", seed=seed), mode="blend")
        assert r.status == "stopped", (seed, r.status)
    weak = predstop.experiments.run(load_scenario("paper", ["brake.delivered_pct=30"], seed=2), mode="blend")
    assert weak.status == "brake_fault"


def test_the_engines_blend_landing_settings_follow_the_belief_and_the_sensors():
    # What bench/embedded/make_blend_inputs.py configures the target with: the landing on the
    # first move's belief, its observer at most 0.5/Ts, and its σ of θ̂, ω̂, d̂ from the sensors.
    keys = ["controller.blend_observer_bandwidth_rad_s=2000", "simulation.sample_rate_hz=250",
            "plant.inertia_kgm2=6.5e-4", "controller.model_inertia_kgm2=6e-4"]
    cfg = build_config(load_scenario("paper", keys), "predictive", "blend")
    landing, observer = _core.blend_landing_settings(cfg)
    belief = _core.prepared(cfg).predictive
    assert landing.target == pytest.approx(math.pi / 2)
    assert (landing.inertia, landing.brake_torque, landing.brake_lag) == \
        (belief.inertia, belief.brake_torque, belief.brake_lag)
    assert landing.inertia == pytest.approx(6e-4) and observer.inertia == landing.inertia
    assert landing.sample_period == observer.sample_period == pytest.approx(0.004)
    assert observer.bandwidth == pytest.approx(125.0)  # 0.5/Ts
    assert observer.disturbance_bandwidth == 0.0  # the trim's d̂ at the landing's own pace
    quiet = _core.blend_landing_settings(
        build_config(load_scenario("paper", keys + ["sensor.noise_deg_rms=0.01"]), "predictive", "blend"))[0]
    noisy = _core.blend_landing_settings(
        build_config(load_scenario("paper", keys + ["sensor.noise_deg_rms=0.2"]), "predictive", "blend"))[0]
    for std in ("angle_std", "speed_std", "disturbance_std"):
        assert 0.0 < getattr(quiet, std) < getattr(landing, std) < getattr(noisy, std), std
