"""Run status in every result (issue: results that look valid but are not): `at_rest`, `status`
(stopped, not_stopped, fault:<reason>) and `fault_time_s` in the table, JSON and CSV; a final
error only when at rest; sweep percentiles over the stopped runs; exit code 3 from run/compare
when a run did not stop; a default run length that lets every feasible move finish; loads the
brake cannot hold rejected."""

import csv
import json
import math

import numpy as np
import pytest

from predstop import _core, experiments
from predstop.cli import EXIT_NOT_STOPPED, main
from predstop.errors import ScenarioError
from predstop.metrics import compute_metrics
from predstop.scenario import builtin_names, load_scenario

PID_SPIKES = ["--controller", "pid", "--set", "sensor.spike_probability=0.05", "--set", "sensor.spike_deg=10"]
FIELD_LOSS = ["--set", "magnet.model=harmonic", "--set", "magnet.field_loss_time_s=0.3"]
# The brake monitor off: it would (rightly) call this brake a brake_fault; these tests are about
# a shaft that has or has not come to rest (test_brake_monitor.py has the monitor's verdicts).
WEAK_BRAKE = ["--set", "brake.torque_nm=1e-6", "--set", "plant.coulomb_torque_nm=0",
              "--set", "plant.static_torque_nm=0", "--set", "brake.monitor=off"]



def _json(result):
    return json.loads(result.stdout)


def test_exit_code_for_a_run_that_did_not_stop_is_3_not_usage():
    assert EXIT_NOT_STOPPED == 3


def test_pid_with_spikes_still_moving_is_not_stopped(runner):
    table = runner.invoke(main, ["run", *PID_SPIKES])
    assert table.exit_code == EXIT_NOT_STOPPED, table.output
    head, _units, row = table.stdout.splitlines()
    assert head.split()[-1] == "status"
    cells = row.split()
    assert cells[0] == "pid" and cells[-1] == "not_stopped"
    assert cells[3] == "-"  # the final error column: no final error while moving
    data = _json(runner.invoke(main, ["run", *PID_SPIKES, "--json"]))
    assert data["status"] == "not_stopped"
    assert data["at_rest"] is False
    assert data["final_error_deg"] is None
    assert data["fault_time_s"] is None


def test_explicit_short_duration_wins_and_a_moving_shaft_has_no_final_error(runner):
    # The weak brake of the issue cut off at 2 s: still turning, so no "final error 180°".
    data = _json(runner.invoke(main, ["run", *WEAK_BRAKE, "--set", "simulation.duration_s=2", "--json"]))
    assert data["status"] == "not_stopped" and data["at_rest"] is False
    assert data["final_error_deg"] is None
    result = runner.invoke(main, ["run", *WEAK_BRAKE, "--set", "simulation.duration_s=2"])
    assert result.exit_code == EXIT_NOT_STOPPED


def test_weak_brake_runs_until_at_rest_by_default(runner):
    result = runner.invoke(main, ["run", *WEAK_BRAKE, "--json"])
    assert result.exit_code == EXIT_NOT_STOPPED, result.output
    data = _json(result)
    # At rest, but far outside the target's neighbourhood: a following error, not a stop.
    assert data["status"] == "following_error" and data["at_rest"] is True
    assert data["final_error_deg"] > data["target_band_deg"][1]
    # It stops by viscous friction alone, far past the target: the overshoot is the final error.
    assert data["final_error_deg"] > 1000.0
    assert data["final_error_deg"] == pytest.approx(data["overshoot_deg"], abs=0.1)


def test_long_move_with_the_default_duration_ends_at_rest_on_target(runner):
    result = runner.invoke(main, ["run", "--set", "motion.target_deg=720", "--set", "motion.speed_dps=30", "--json"])
    assert result.exit_code == 0, result.output
    data = _json(result)
    assert data["status"] == "stopped"
    assert abs(data["final_error_deg"]) < 0.5
    short = _json(runner.invoke(main, ["run", "--set", "motion.target_deg=720", "--set", "motion.speed_dps=30",
                                       "--set", "simulation.duration_s=2", "--json"]))
    assert short["status"] == "not_stopped" and short["final_error_deg"] is None


def test_auto_duration_covers_the_move_and_is_bounded():
    paper = load_scenario("paper")
    assert paper["simulation.duration_s"] == "auto"
    assert 2.0 <= experiments.auto_duration_s(paper) <= 4.0
    long = load_scenario("paper", ["motion.target_deg=720", "motion.speed_dps=30"])
    assert experiments.auto_duration_s(long) > 720 / 30
    crawl = load_scenario("paper", ["motion.target_deg=1e6", "motion.speed_dps=1"])
    assert experiments.auto_duration_s(crawl) == experiments.AUTO_MAX_S
    fast = load_scenario("paper", ["simulation.sample_rate_hz=1e5", "motion.target_deg=1e6", "motion.speed_dps=1",
                                   "observer.bandwidth_rad_s=1000"])
    assert experiments.auto_duration_s(fast) == pytest.approx(experiments.AUTO_MAX_SAMPLES / 1e5)
    fixed = load_scenario("paper", ["simulation.duration_s=1.5"])
    assert experiments.run_duration_s(fixed) == 1.5
    assert experiments.build_config(fixed, "predictive", "brake").simulation.duration_s == 1.5


@pytest.mark.parametrize("name", builtin_names())
def test_every_builtin_scenario_stops_with_the_default_duration(name):
    scenario = load_scenario(name)
    for controller, mode in (("reactive", "brake"), ("predictive", "brake"), ("predictive", "ramp")):
        result = experiments.run(scenario, controller, mode)
        assert result.status == "stopped", (name, controller, mode)
        assert result.metrics.at_rest and math.isfinite(result.metrics.final_error_deg)


def test_field_loss_fault_is_reported_with_its_time(runner, tmp_path):
    result = runner.invoke(main, ["run", *FIELD_LOSS])
    assert result.exit_code == EXIT_NOT_STOPPED, result.output
    row = result.stdout.splitlines()[-1]
    assert "fault:field_low at 0.3010 s" in row
    data = _json(runner.invoke(main, ["run", *FIELD_LOSS, "--json"]))
    assert data["status"] == "fault:field_low"
    assert 0.3 <= data["fault_time_s"] <= 0.302
    # It braked and rests 51° short: at rest, so the final error is reported — with the status.
    assert data["at_rest"] is True and data["final_error_deg"] == pytest.approx(-51.4, abs=1.0)
    out = tmp_path / "cmp"
    cmp = runner.invoke(main, ["compare", *FIELD_LOSS, "--controllers", "reactive,predictive", "--out", str(out),
                               "--json"])
    assert cmp.exit_code == EXIT_NOT_STOPPED
    assert {r["status"] for r in _json(cmp)["results"]} == {"fault:field_low"}
    with (out / "summary.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["fault:field_low"] * 2
    assert all(0.3 <= float(r["fault_time_s"]) <= 0.302 for r in rows)


def test_engine_result_carries_the_fault_time_and_reasons():
    ok = _core.Experiment(experiments.build_config(load_scenario("paper"), "predictive", "brake")).run()
    assert math.isnan(ok["fault_time_s"]) and ok["fault_decoder_flags"] == 0
    assert ok["fault_status"] == _core.Status.OK
    lost = load_scenario("paper", ["magnet.model=harmonic", "magnet.field_loss_time_s=0.3"])
    r = _core.Experiment(experiments.build_config(lost, "predictive", "brake")).run()
    assert 0.3 <= r["fault_time_s"] <= 0.302
    assert r["fault_decoder_flags"] == int(_core.DecoderFlag.FIELD_LOW)
    assert r["fault_status"] == _core.Status.NON_FINITE_MEASUREMENT
    # The fault time is the first sample whose phase is Fault.
    first = r["t_s"][np.argmax(r["phase"] == int(_core.StopPhase.FAULT))]
    assert r["fault_time_s"] == first


def test_run_status_names():
    assert experiments.run_status(True, math.nan, 0, _core.Status.OK) == "stopped"
    assert experiments.run_status(False, math.nan, 0, _core.Status.OK) == "not_stopped"
    assert experiments.run_status(True, 0.3, 1, _core.Status.NON_FINITE_MEASUREMENT) == "fault:field_low"
    assert experiments.run_status(False, 0.3, 0, _core.Status.NON_FINITE_MEASUREMENT) == \
        "fault:non_finite_measurement"
    both = int(_core.DecoderFlag.FIELD_LOW) | int(_core.DecoderFlag.NON_FINITE)
    assert experiments.run_status(True, 0.3, both, _core.Status.FAULT) == "fault:field_low+non_finite"
    assert experiments.run_status(True, 0.3, 0, _core.Status.FAULT) == "fault:fault"


def test_metrics_final_error_only_at_rest_over_the_window():
    t = np.linspace(0.0, 1.0, 1001)
    theta = np.full_like(t, 1.0)
    still = np.zeros_like(t)
    m = compute_metrics(t, theta, still, 1.0, 0.0, rest_window_s=0.1)
    assert m.at_rest and m.final_error_deg == 0.0
    moving = np.full_like(t, 0.5)
    m = compute_metrics(t, theta, moving, 1.0, 0.0, rest_window_s=0.1)
    assert not m.at_rest and math.isnan(m.final_error_deg)
    # Passing through zero speed at the last sample is not rest.
    swinging = 0.5 * np.cos(2 * np.pi * 0.25 * t * 4)
    swinging[-1] = 0.0
    m = compute_metrics(t, theta, swinging, 1.0, 0.0, rest_window_s=0.1)
    assert not m.at_rest and math.isnan(m.final_error_deg)


def test_sweep_counts_statuses_and_excludes_runs_that_did_not_stop(runner, tmp_path):
    path = tmp_path / "sweep.csv"
    args = ["sweep", "--runs", "4", "--controllers", "predictive,pid", "--set", "sensor.spike_probability=0.05",
            "--set", "sensor.spike_deg=10"]
    text = runner.invoke(main, [*args, "--csv", str(path)])
    assert text.exit_code == 0, text.output
    assert "pid: 4 of 4 runs excluded from the percentiles (not_stopped 4)" in text.stdout
    pid_line = next(line for line in text.stdout.splitlines() if line.startswith("pid "))
    assert pid_line.split()[1:3] == ["4", "0"] and set(pid_line.split()[3:]) == {"-"}
    summary = {s["controller"]: s for s in _json(runner.invoke(main, [*args, "--json"]))["summary"]}
    assert summary["pid"]["stopped"] == 0 and summary["pid"]["excluded"] == 4
    assert summary["pid"]["statuses"] == {"not_stopped": 4}
    assert summary["pid"]["abs_final_error_deg_p99"] is None
    assert summary["predictive"]["statuses"] == {"stopped": 4}
    assert summary["predictive"]["stopped"] == 4 and summary["predictive"]["abs_final_error_deg_p99"] >= 0.0
    with path.open() as f:
        rows = list(csv.DictReader(f))
    pid_rows = [r for r in rows if r["controller"] == "pid"]
    assert [r["status"] for r in pid_rows] == ["not_stopped"] * 4
    assert [r["final_error_deg"] for r in pid_rows] == [""] * 4
    assert all(r["at_rest"] == "0" for r in pid_rows)


def test_sweep_percentiles_are_over_the_stopped_runs_only():
    from predstop.sweep import summarize

    rows = [{"controller": "c", "at_rest": True, "status": "stopped", "final_error_deg": e, "overshoot_deg": 0.0}
            for e in (0.1, -0.2, 0.3)]
    rows.append({"controller": "c", "at_rest": True, "status": "fault:field_low", "final_error_deg": -51.0,
                 "overshoot_deg": 0.0})
    rows.append({"controller": "c", "at_rest": False, "status": "not_stopped", "final_error_deg": None,
                 "overshoot_deg": 9.0})
    (s,) = summarize(rows, ["c"])
    assert s["runs"] == 5 and s["stopped"] == 3 and s["excluded"] == 2
    assert s["statuses"] == {"fault:field_low": 1, "not_stopped": 1, "stopped": 3}
    assert s["abs_final_error_deg_p99"] == pytest.approx(np.percentile([0.1, 0.2, 0.3], 99))
    assert s["overshoot_deg_p99"] == 0.0
    assert s["final_error_deg_mean"] == pytest.approx(0.2 / 3)


@pytest.mark.parametrize(("overrides", "key"), [
    (["load.torque_nm=0.05"], "load.torque_nm"),
    (["load.torque_nm=-0.05"], "load.torque_nm"),
    (["load.step_by=angle", "load.step_angle_deg=45", "load.step_torque_nm=0.03"], "load.step_torque_nm"),
    (["load.spring_nm_per_rad=0.1"], "load.spring_nm_per_rad"),
])
def test_load_the_brake_cannot_hold_is_rejected(runner, overrides, key):
    with pytest.raises(ScenarioError) as info:
        load_scenario("paper", overrides)
    assert info.value.key == key
    result = runner.invoke(main, ["run", *[a for o in overrides for a in ("--set", o)]])
    assert result.exit_code == 2
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and key in lines[0] and "brake" in lines[0]


def test_load_the_brake_can_hold_still_runs():
    result = experiments.run(load_scenario("paper", ["load.torque_nm=0.005"]), "predictive")
    assert result.status == "stopped"


def test_exit_codes_are_documented_in_help(runner):
    text = " ".join(runner.invoke(main, ["--help"]).output.split())
    assert "3 `run`/`compare`: a run did not end in a clean stop" in text
    for command in ("run", "compare"):
        text = " ".join(runner.invoke(main, [command, "--help"]).output.split())
        assert "Exit code 3 when" in text
