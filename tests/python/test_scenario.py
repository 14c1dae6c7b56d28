"""Scenarios: built-ins load and validate, overrides apply, bad input raises ScenarioError naming the key."""

import math

import pytest

from predstop import ScenarioError
from predstop.scenario import KEYS, builtin_names, load_scenario, parse_override

REQUIRED_BUILTINS = {"paper", "paper-fast", "heavy", "noisy", "reverse", "load-step", "magnet", "magpylib"}


def test_builtins_present_and_complete():
    names = set(builtin_names())
    assert REQUIRED_BUILTINS <= names
    for name in names:
        s = load_scenario(name)
        assert set(s.values) == set(KEYS)


def test_every_key_has_unit_in_name_or_is_dimensionless():
    unit_suffixes = ("_deg", "_dps", "_dps2", "_kgm2", "_nm", "_rad", "_s", "_hz", "_ohm", "_h", "_v",
                     "_per_rad", "_per_a", "_per_s", "_per_s2", "_rad_s", "_deg_rms", "_pct", "_mt", "_mt_rms",
                     "_mm", "_t", "_rad2_s5", "_a", "_per_k")
    for key in KEYS.values():
        if key.unit in ("", "1", "bit"):
            continue
        assert key.name.endswith(unit_suffixes), key.path


def test_reverse_and_derived_scenarios():
    rev = load_scenario("reverse")
    assert rev["motion.speed_dps"] < 0 and rev["motion.target_deg"] < 0
    heavy = load_scenario("heavy")
    assert heavy["plant.inertia_kgm2"] == pytest.approx(4 * load_scenario("paper")["plant.inertia_kgm2"])


def test_overrides_and_seed():
    s = load_scenario("paper", ["plant.inertia_kgm2=1e-3", "controller.mode=ramp", "sensor.bits=14"], seed=7)
    assert s["plant.inertia_kgm2"] == 1e-3
    assert s["controller.mode"] == "ramp"
    assert s["sensor.bits"] == 14
    assert s["simulation.seed"] == 7


@pytest.mark.parametrize(
    ("override", "key"),
    [
        ("plant.inertia_kgm2=-1", "plant.inertia_kgm2"),
        ("plant.inertia_kgm2=0", "plant.inertia_kgm2"),
        ("plant.inertia=1", "plant.inertia"),
        ("sensor.bits=12.5", "sensor.bits"),
        ("sensor.bits=\"twelve\"", "sensor.bits"),
        ("controller.kind=magic", "controller.kind"),
        ("controller.use_acceleration=1", "controller.use_acceleration"),
        ("controller.fire_time_filter_s=-0.01", "controller.fire_time_filter_s"),
        ("brake.dead_time_s=nan", "brake.dead_time_s"),
        ("plant.static_torque_nm=1e-4", "plant.static_torque_nm"),
        ("motion.target_deg=-10", "motion.target_deg"),
        ("noequals", "noequals"),
    ],
)
def test_bad_overrides_name_the_key(override, key):
    with pytest.raises(ScenarioError) as info:
        load_scenario("paper", [override])
    assert info.value.key == key
    assert str(info.value).startswith(key)
    assert isinstance(info.value, ValueError)


def test_unknown_key_suggests_the_right_one():
    with pytest.raises(ScenarioError, match="did you mean plant.inertia_kgm2"):
        parse_override("plant.inertia_kgm=1")


def test_files_malformed_missing_unknown_section(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text("[plant\ninertia_kgm2 = 1\n")
    with pytest.raises(ScenarioError, match="malformed TOML"):
        load_scenario(str(bad))
    with pytest.raises(ScenarioError, match="no such scenario"):
        load_scenario(str(tmp_path / "missing.toml"))
    partial = tmp_path / "partial.toml"
    partial.write_text("[plant]\ninertia_kgm2 = 1e-3\n")
    with pytest.raises(ScenarioError, match="missing"):
        load_scenario(str(partial))
    derived = tmp_path / "mine.toml"
    derived.write_text('extends = "paper"\n[plant]\ninertia_kgm2 = 1e-3\n[brake]\ntorque_nm = 0.03\n')
    s = load_scenario(str(derived))
    assert s.name == "mine" and s["brake.torque_nm"] == 0.03
    wrong = tmp_path / "wrong.toml"
    wrong.write_text('extends = "paper"\n[plant]\ninertia_kgm2 = "heavy"\n')
    with pytest.raises(ScenarioError, match=r"^plant\.inertia_kgm2"):
        load_scenario(str(wrong))


def test_to_toml_round_trips(tmp_path):
    s = load_scenario("noisy")
    text = s.to_toml()
    assert "# white measurement noise [deg]" in text
    path = tmp_path / "copy.toml"
    path.write_text(text)
    again = load_scenario(str(path))
    assert again.values == s.values
    assert math.isclose(again["sensor.noise_deg_rms"], 0.15)


def test_observer_kind_and_kalman_keys_reach_the_engine():
    import math

    from predstop import _core
    from predstop.experiments import build_config
    from predstop.scenario import load_scenario

    sc = load_scenario("paper", ["observer.kind=kalman", "observer.kalman_jerk_psd_rad2_s5=2e4",
                                 "observer.kalman_noise_deg_rms=0.1", "observer.outlier_gate_deg=2.0"])
    cfg = build_config(sc, "predictive", "brake")
    assert cfg.observer_kind == _core.ObserverKind.KALMAN
    assert cfg.kalman.process_noise == 2e4
    assert math.isclose(cfg.kalman.measurement_noise, math.radians(0.1) ** 2)
    assert math.isclose(cfg.kalman.outlier_gate, 20.0)  # 2° / 0.1° in σ
    assert cfg.kalman.latency == sc["sensor.latency_s"]
    e = _core.Experiment(cfg)
    assert e.config.observer_kind == _core.ObserverKind.KALMAN
    r = e.run()
    assert r["settled"] and abs(math.degrees(r["final_error_rad"])) < 0.5
    # The estimate differs from the tracking observer's on the same seed.
    t = build_config(load_scenario("paper", ["observer.kind=tracking"]), "predictive", "brake")
    assert t.observer_kind == _core.ObserverKind.TRACKING
    assert r["omega_est_rad_s"][300] != _core.Experiment(t).run()["omega_est_rad_s"][300]


def test_observer_kind_rejects_unknown():
    import pytest

    from predstop.errors import ScenarioError
    from predstop.scenario import load_scenario

    with pytest.raises(ScenarioError, match="observer.kind"):
        load_scenario("paper", ["observer.kind=luenberger"])


def test_current_observer_drive_predictor_and_current_sensor_keys_reach_the_engine():
    import math

    from predstop import _core
    from predstop.experiments import build_config
    from predstop.scenario import load_scenario

    sc = load_scenario("paper", ["observer.current_bandwidth_rad_s=45", "sensor.current_noise_rms_a=0.01",
                                 "sensor.current_offset_a=-0.001", "sensor.current_adc_bits=10",
                                 "sensor.current_full_scale_a=3.0", "controller.prediction_horizon_s=0.05",
                                 "plant.inertia_kgm2=6e-4", "controller.model_inertia_kgm2=5.5e-4"])
    cfg = build_config(sc, "predictive", "brake")
    assert cfg.observer_kind == _core.ObserverKind.CURRENT
    assert cfg.predictor == _core.PredictorKind.DRIVE_MODEL
    assert cfg.current_observer.bandwidth == 45.0
    assert cfg.belief.inertia_kgm2 == 5.5e-4  # the controller's belief, not the plant
    run_as = _core.prepared(cfg)  # the engine's components take their models from it
    assert run_as.current_observer.inertia == run_as.predictive.inertia == 5.5e-4
    assert run_as.current_observer.torque_constant == sc["motor.torque_constant_nm_per_a"]
    assert math.isclose(cfg.current_observer.latency, sc["sensor.latency_s"])
    assert (cfg.current_sensor.white_noise_rms_a, cfg.current_sensor.offset_a) == (0.01, -0.001)
    assert (cfg.current_sensor.adc_bits, cfg.current_sensor.full_scale_a) == (10, 3.0)
    assert cfg.prediction_horizon_s == 0.05
    assert run_as.drive_model.resistance == sc["motor.resistance_ohm"]
    r = _core.Experiment(cfg).run()
    assert r["settled"]
    # The measured current carries the offset and the noise of the sensor.
    k = int(0.3 / cfg.simulation.sample_period_s)
    assert r["current_meas_a"][k] != r["current_a"][k]
    assert abs(r["current_meas_a"][k] - r["current_a"][k]) < 0.05
    c = build_config(load_scenario("paper", ["controller.predictor=constant_speed"]), "predictive", "brake")
    assert c.predictor == _core.PredictorKind.CONSTANT_SPEED
