"""`predstop identify`: three stops recorded through the CLI with a plant the tool has not seen
(controller model nominal) give back its deceleration, dead time and brake lag, and a run with the
written fragment stops on target; the bindings of the core learner; bad input → one line, exit 2."""

import csv
import json
import math
import tomllib

import numpy as np
import pytest
from click.testing import CliRunner

from predstop import _core
from predstop.cli import main
from predstop.identify import identify, read_stops
from predstop.scenario import load_scenario

# The unseen plant: J +30 %, brake torque −25 %, dead time +35 %, a slower brake, a load.
PLANT = {
    "plant.inertia_kgm2": 6.5e-4,
    "brake.torque_nm": 0.015,
    "brake.dead_time_s": 0.027,
    "brake.lag_s": 0.008,
    "load.torque_nm": 0.001,
    # Its brake decelerates at 63 % of what the controller believes, near the brake monitor's
    # threshold (50 %); recording stops for identification here, not testing the monitor.
    "brake.monitor": "off",
}
SETS = [arg for key, value in PLANT.items() for arg in ("--set", f"{key}={value}")]
SPEEDS_DPS = (90.0, 160.0, 240.0)
# True braking deceleration once the brake has risen: (T_b + T_c + T_L)/J (viscous left out).
TRUE_DECEL = (0.015 + 2e-3 + 0.001) / 6.5e-4


def invoke(runner, args):
    return runner.invoke(main, args, catch_exceptions=False)


@pytest.fixture(scope="module")
def logs(tmp_path_factory):
    folder = tmp_path_factory.mktemp("logs")
    runner = CliRunner()
    paths = []
    for k, speed in enumerate(SPEEDS_DPS):
        path = folder / f"stop{k + 1}.csv"
        result = invoke(runner, ["run", *SETS, "--set", f"motion.speed_dps={speed}", "--seed", str(k + 1),
                                 "--csv", str(path)])
        assert result.exit_code == 0, result.output
        paths.append(path)
    return paths


def angle_only_copy(src, dst):
    """The log a drive without a current sensor would record: time, measured angle, command."""
    with src.open(newline="") as f:
        rows = list(csv.DictReader(f))
    with dst.open("w", newline="") as f:
        w = csv.writer(f)
        w.writerow(["time_s", "angle_meas_deg", "command", "command_time_s"])
        for r in rows:
            w.writerow([r["time_s"], r["angle_meas_deg"], r["command"], r["command_time_s"]])


def test_identify_recovers_an_unseen_brake_from_the_measured_angle_alone(logs, tmp_path):
    angle_only = []
    for k, path in enumerate(logs):
        dst = tmp_path / f"angle{k}.csv"
        angle_only_copy(path, dst)
        angle_only.append(dst)
    out = tmp_path / "model.toml"
    result = invoke(CliRunner(), ["identify", *[a for p in angle_only for a in ("--input", str(p))],
                                  "--output", str(out), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    decel = data["deceleration_rad_s2"]
    assert abs(decel["value"] / TRUE_DECEL - 1.0) < 0.05
    # From the angle alone τ_d and τ_b trade against each other: over nine sets of three seeds
    # (1–3, 11–13, … 81–83) τ_d erred −2.7…+5.5 ms and τ_b −6.2…+2.5 ms, their sum −1.5…−0.1 ms
    # (the split's spread is the identifier's, and moves with the runs' noise: with d̂ held only
    # by speed at the start, τ_d −4.4…+2.7 ms). The 2 ms of each needs the current (next test);
    # the angle alone pins their sum.
    dead, lag = data["dead_time_s"]["value"], data["brake_lag_s"]["value"]
    assert abs(dead + lag - (0.027 + 0.008)) < 2e-3
    assert abs(dead - 0.027) < 7e-3 and abs(lag - 0.008) < 7e-3
    assert all(s["cutoff_dead_time_s"] is None for s in data["stops"])
    low, high = decel["ci95"]
    assert low < decel["value"] < high
    assert len(data["stops"]) == 3
    assert all(s["residual_rms_deg"] < 0.1 for s in data["stops"])
    assert "controller.model_inertia_kgm2" not in data["model_keys"]  # no current: J stays
    text = out.read_text()
    assert 'extends = "paper"' in text
    scenario = load_scenario(str(out))
    assert scenario["controller.model_dead_time_s"] == pytest.approx(data["dead_time_s"]["value"])


def test_identify_with_current_and_the_fragment_stops_on_target(logs, tmp_path):
    out = tmp_path / "model.toml"
    result = invoke(CliRunner(), ["identify", *[a for p in logs for a in ("--input", str(p))],
                                  "--output", str(out), "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert abs(data["deceleration_rad_s2"]["value"] / TRUE_DECEL - 1.0) < 0.05
    # The bridge's cut-off in the measured current dates every stop's dead time (within 0.03 ms
    # over six seed sets; τ_b then within 0.9 ms).
    assert all(abs(s["cutoff_dead_time_s"] - 0.027) < 0.5e-3 for s in data["stops"])
    assert abs(data["dead_time_s"]["value"] - 0.027) < 2e-3
    assert abs(data["brake_lag_s"]["value"] - 0.008) < 2e-3
    assert abs(data["inertia_kgm2"]["value"] / 6.5e-4 - 1.0) < 0.1
    assert abs(data["resisting_torque_nm"]["value"] - 0.003) < 1e-3  # T_c + T_L
    runner = CliRunner()
    errors = {}
    true_model = ["--set", "controller.model_inertia_kgm2=6.5e-4", "--set", "controller.model_brake_torque_nm=0.015",
                  "--set", "controller.model_dead_time_s=0.027", "--set", "controller.model_brake_lag_s=0.008",
                  "--set", "controller.model_coulomb_torque_nm=0.003"]
    for speed, seed in ((60.0, 11), (90.0, 12), (137.50987083139756, 11)):
        common = [*SETS, "--set", f"motion.speed_dps={speed}", "--seed", str(seed), "--json"]
        run = invoke(runner, ["run", "--scenario", str(out), *common])
        assert run.exit_code == 0, run.output
        error = json.loads(run.output)["final_error_deg"]
        errors[speed] = error
        nominal = json.loads(invoke(runner, ["run", *common]).output)["final_error_deg"]
        assert abs(nominal) > 0.8  # the mismatch is real: the nominal model stops ~1–3.4° long
        known = json.loads(invoke(runner, ["run", *true_model, *common]).output)["final_error_deg"]
        # About as good as knowing the plant. At 137.5 °/s the fragment's residual errors
        # (J −2.7 %, T_c + T_L −14 %) cost 0.17° more (+0.18° against +0.01°; +0.19° against
        # +0.03° before the voltage model and the narrowing): the current observer's slow
        # disturbance pole (2 rad/s) lets an acceleration error of 0.6 rad/s² bias ω̂ for ~0.5 s
        # (with the triple pole at 30 rad/s this was within 0.1°).
        assert abs(error - known) < 0.18
    assert max(abs(e) for e in errors.values()) <= 0.2, errors


def test_a_log_of_several_moves_gives_each_stop_its_own_start(tmp_path):
    # `run --moves 3` writes the three stops into one log. Each start ramp begins where the stop
    # before it ended, not at that stop's command: its braking (no current at −44 rad/s²), read as
    # a start ramp, halved Ĵ (3.1e-4 for 5e-4 kg·m²) and the fragment's run stopped 0.31° short.
    log = tmp_path / "moves.csv"
    runner = CliRunner()
    assert invoke(runner, ["run", "--moves", "3", "--csv", str(log)]).exit_code == 0
    stops = read_stops(log)
    assert len(stops) == 3
    for before, stop in zip(stops, stops[1:]):
        assert stop.start_time_s[0] > before.time_s[-1]  # after the stop before it
    result = identify([log])
    assert abs(result.inertia.value / 5e-4 - 1.0) < 0.05
    assert abs(result.deceleration.value / 44.0 - 1.0) < 0.05
    out = tmp_path / "model.toml"
    assert invoke(runner, ["identify", "--input", str(log), "--output", str(out)]).exit_code == 0
    run = invoke(runner, ["run", "--scenario", str(out), "--json"])
    assert abs(json.loads(run.output)["final_error_deg"]) <= 0.2


def test_the_table_output_and_the_base_option(logs, tmp_path):
    out = tmp_path / "m.toml"
    result = invoke(CliRunner(), ["identify", "--input", str(logs[1]), "--output", str(out),
                                  "--scenario", "paper-fast"])
    assert result.exit_code == 0, result.output
    assert "dead time" in result.output and "95 % interval" in result.output
    assert 'extends = "paper-fast"' in out.read_text()


def test_read_stops_uses_the_exact_command_instant(logs):
    stops = read_stops(logs[0])
    assert len(stops) == 1
    stop = stops[0]
    with logs[0].open(newline="") as f:
        row = next(csv.DictReader(f))
    assert stop.command_time_s == pytest.approx(float(row["command_time_s"]))
    assert stop.command_speed_rad_s == pytest.approx(math.radians(SPEEDS_DPS[0]), rel=0.02)
    assert stop.noise_rad < math.radians(0.1)
    assert math.isfinite(stop.rest_angle_rad)


def test_the_bound_learner_is_the_core_one():
    p = _core.BrakingLearnerParams()
    p.angle_noise_std = 1e-6  # rad: the data are exact, the prior must not matter
    p.iterations = 30
    p.scatter_prior = _core.BrakingScatter(1e-9, 1e-9, 2)  # a brake that repeats itself exactly
    learner = _core.BrakingLearner(p)
    # A noiseless transient from the core's own model: the fit returns its parameters.
    a, td, tb, w0 = 30.0, 0.025, 0.007, 3.0
    share = p.brake_share
    t = np.arange(0.0, 0.3, 1e-3)
    u = np.clip(t - td, 0.0, None)
    travel = np.where(t <= td, w0 * t, w0 * td + _core.brake_transient_travel(w0, share * a, a, tb, u))
    assert learner.begin_stop(0.0, 0.0, w0) == _core.Status.OK
    assert learner.add_samples(t, travel) == len(t)
    assert learner.finish_stop(float(travel[-1])) == _core.Status.OK
    m = learner.model()
    assert m.deceleration == pytest.approx(a, rel=1e-3)
    assert m.dead_time == pytest.approx(td, abs=2e-5)
    assert m.brake_lag == pytest.approx(tb, abs=5e-5)
    assert learner.covariance().shape == (3, 3)
    assert learner.stops == 1
    learner.reset()
    assert learner.model().deceleration == p.prior.deceleration
    bad = _core.BrakingLearnerParams()
    bad.prior = _core.BrakingModel(-1.0, 0.02, 0.005)
    with pytest.raises(_core.ParameterError, match="band"):
        _core.BrakingLearner(bad)


def test_the_learner_models_what_the_stop_models():
    # The fit's model carries the stop's: viscous b·ω, the current's kick at the onset and a
    # spring-back at rest (a nuisance parameter); a noiseless stop of that model fits back exactly.
    p = _core.BrakingLearnerParams()
    p.angle_noise_std = 1e-6
    p.scatter_prior = _core.BrakingScatter(1e-9, 1e-9, 2)  # a brake that repeats itself exactly
    p.viscous_rate = 0.5
    p.settle_prior_std = 3e-4
    learner = _core.BrakingLearner(p)
    a, td, tb, w0, kick, settle = 30.0, 0.025, 0.007, 3.0, 0.05, 2e-4
    share = p.brake_share
    w1 = w0 + kick
    us = _core.brake_transient_stop_time(w1, share * a, a, tb)
    t = np.arange(0.0, 0.4, 1e-3)
    u = np.clip(t - td, 0.0, None)
    loss = _core.brake_transient_viscous_loss(w1, share * a, a, tb, 0.5, u, us)
    travel = np.where(t <= td, w0 * t, w0 * td + _core.brake_transient_travel(w1, share * a, a, tb, u) - loss)
    travel = travel - np.where(u >= us, settle, 0.0)
    assert learner.begin_stop(0.0, 0.0, w0, 0.0, kick) == _core.Status.OK
    assert learner.revise_drive_motion(0.0, float("nan")) == _core.Status.NON_FINITE_SAMPLE
    assert learner.revise_drive_motion(0.0, kick) == _core.Status.OK
    assert learner.add_samples(t, travel) == len(t)
    assert learner.finish_stop(float(travel[-1])) == _core.Status.OK
    assert learner.model().deceleration == pytest.approx(a, rel=1e-3)
    assert learner.model().brake_lag == pytest.approx(tb, abs=1e-4)
    assert learner.last_fit().settle == pytest.approx(settle, rel=0.05)
    assert learner.set_viscous_rate(-1.0) == _core.Status.INVALID_FRICTION
    assert learner.set_command_prior_std(0.0, 0.01) == _core.Status.INVALID_COVARIANCE_BOUND


@pytest.mark.parametrize(
    ("content", "named"),
    [
        ("time_s,angle_meas_deg\n0,0\n0.001,0.1\n", "command"),
        ("time_s,speed_dps,command\n0,0,0\n", "angle_meas_deg"),
        ("time_s,angle_meas_deg,command\n" + "".join(f"{k * 1e-3},{k * 0.1},0\n" for k in range(100)),
         "never turns to a brake"),
        ("time_s,angle_meas_deg,command\n0,0,0\n0.001,abc,1\n", "row 3"),
        ("", "empty CSV"),
        ("time_s,angle_meas_deg,command\n" + "".join(f"{k * 1e-3},{k * 0.1},{2 if k < 80 else 4}\n"
                                                      for k in range(100)), "only open-loop brake stops"),
    ],
)
def test_bad_input_is_one_line_and_exit_2(tmp_path, content, named):
    src = tmp_path / "bad.csv"
    src.write_text(content)
    out = tmp_path / "model.toml"
    result = CliRunner().invoke(main, ["identify", "--input", str(src), "--output", str(out)])
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    assert named in lines[0]
    assert not out.exists()


def test_missing_input_file_and_bad_base(tmp_path, logs):
    out = tmp_path / "model.toml"
    result = CliRunner().invoke(main, ["identify", "--input", str(tmp_path / "nope.csv"), "--output", str(out)])
    assert result.exit_code == 2 and "no such file" in result.output
    result = CliRunner().invoke(main, ["identify", "--input", str(logs[0]), "--output", str(out),
                                       "--scenario", "no-such-base"])
    assert result.exit_code == 2 and "no-such-base" in result.output
    assert not out.exists()


def test_identify_api_without_inputs_raises_a_typed_error():
    with pytest.raises(ValueError, match="no input"):
        identify([])


def test_in_move_identification_through_the_observer(logs):
    """The core's DriveIdentifier during a recorded move, fed as a drive would feed it: the
    tracking observer's ω̂, α̂ from the measured angle and the current through the observer's
    acceleration filter (0.1 s on `paper`), stopped at the command."""
    for path in logs[:2]:
        with path.open(newline="") as f:
            rows = list(csv.DictReader(f))
        t = np.array([float(r["time_s"]) for r in rows])
        theta = np.radians([float(r["angle_meas_deg"]) for r in rows])
        current = np.array([float(r["current_a"]) for r in rows])
        k = int(np.argmax(np.array([float(r["command"]) for r in rows]) != 0))
        op = _core.TrackingObserverParams()
        op.bandwidth, op.sample_period, op.latency, op.acceleration_filter_time = 100.0, 1e-3, 1e-4, 0.1
        _, speed, accel = _core.TrackingObserver(op).update_many(t[:k], theta[:k])
        p = _core.DriveIdentifierParams()
        p.torque_constant, p.current_filter_time, p.sample_period = 0.02, 0.1, 1e-3
        p.min_speed = 0.2
        ident = _core.DriveIdentifier(p)
        assert ident.update_many(t[:k], speed, accel, current[:k]) > 200
        # Over nine sets of seeds (1–2, 11–12, … 81–82) Ĵ erred −8.0…+9.3 %: a single move's noise.
        assert ident.inertia == pytest.approx(6.5e-4, rel=0.12)
        assert ident.resisting_torque == pytest.approx(0.003, rel=0.15)
        assert p.inertia_min <= ident.inertia <= p.inertia_max


def test_the_bound_gates_carry_a_change_only_where_it_stands_out():
    """predicted_model()/carried_model() of the learner and carried_estimate() of the drive
    identification, bound: before any data both are the priors; acceleration_noise_gain is the
    core's (σ of α̂ per unit σ of white angle noise, positive for a valid observer)."""
    p = _core.BrakingLearnerParams()
    learner = _core.BrakingLearner(p)
    carried = learner.carried_model()
    assert (carried.deceleration, carried.dead_time, carried.brake_lag) == (
        p.prior.deceleration, p.prior.dead_time, p.prior.brake_lag)
    assert learner.predicted_model().deceleration == p.prior.deceleration
    dp = _core.DriveIdentifierParams()
    dp.acceleration_noise_std = 0.5
    ident = _core.DriveIdentifier(dp)
    assert ident.carried_estimate() == (dp.inertia_prior, dp.resisting_prior)
    dp.acceleration_noise_std = -1.0
    with pytest.raises(_core.ParameterError, match="noise"):
        _core.DriveIdentifier(dp)
    op = _core.TrackingObserverParams()
    op.bandwidth, op.sample_period, op.acceleration_filter_time = 100.0, 1e-3, 0.02
    assert _core.acceleration_noise_gain(op) > 0.0
    op.bandwidth = -1.0
    assert _core.acceleration_noise_gain(op) == 0.0


def test_the_written_scenario_is_toml_whatever_the_base_s_name(logs, tmp_path):
    # A base file whose path needs escaping in TOML (a quote, a backslash): the written scenario
    # parses back to the same base and the identified keys.
    folder = tmp_path / 'odd "name" \\ here'
    folder.mkdir()
    base = folder / "base.toml"
    base.write_text('extends = "paper"\n', encoding="utf-8")
    out = tmp_path / "model.toml"
    result = invoke(CliRunner(), ["identify", "--input", str(logs[1]), "--output", str(out),
                                  "--scenario", str(base), "--json"])
    assert result.exit_code == 0, result.output
    data = tomllib.loads(out.read_text(encoding="utf-8"))
    assert data["extends"] == str(base)
    assert {f"controller.{k}": v for k, v in data["controller"].items()} == json.loads(result.output)["model_keys"]
