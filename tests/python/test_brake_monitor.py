"""Deceleration monitoring of the brake stop (IEC 61800-5-2 SS1) through the scenario keys, the
Python API and the CLI: a brake at 30 % of its torque is suspected (acted upon) within dead time +
lag + 20 ms of the fire instant and then `brake_fault`, each with its own time in the results
(run and compare JSON, moves[], sweep CSV); a suspicion that is not confirmed leaves the run
`stopped`; motor braking still stops the shaft, a brake that does not engage ends `brake_fault`
(exit code 3), and the nominal `paper` runs never trip the monitor."""

import csv
import json
import math

import pytest
from click.testing import CliRunner

from predstop import experiments
from predstop.cli import EXIT_NOT_STOPPED, main
from predstop.errors import ScenarioError
from predstop.scenario import builtin_names, load_scenario
from predstop.sweep import run_sweep

# Dead time + brake lag + 20 ms on `paper` [s].
BOUND_S = 0.02 + 0.005 + 0.020
WEAK = ["brake.delivered_pct=30"]
MOTOR = ["brake.motor_braking_nm=0.02"]


def _run(overrides, seed=1, controller=None):
    return experiments.run(load_scenario("paper", overrides, seed=seed), controller)


def test_a_thirty_percent_brake_is_suspected_within_dead_time_lag_and_20ms_then_a_brake_fault():
    for seed in range(1, 11):
        r = _run(WEAK, seed)
        assert r.status == "brake_fault", seed
        fire = r.metrics.command_time_s
        assert r.brake_suspect_time_s - fire <= BOUND_S + 1e-9, seed
        # Confirmed once the fit is sure: a few samples later.
        assert r.brake_suspect_time_s <= r.brake_fault_time_s <= fire + BOUND_S + 0.015, seed
        assert r.fault_time_s == r.brake_fault_time_s


def test_the_suspicion_and_the_fault_have_their_own_times_in_the_run_json():
    runner = CliRunner()
    weak = json.loads(runner.invoke(main, ["run", "--set", WEAK[0], "--json"]).stdout)
    assert weak["status"] == "brake_fault"
    assert weak["brake_suspect_time_s"] <= weak["brake_fault_time_s"] == weak["fault_time_s"]
    assert weak["brake_suspect_time_s"] - weak["command_time_s"] <= BOUND_S + 1e-9
    healthy = json.loads(runner.invoke(main, ["run", "--json"]).stdout)
    assert healthy["status"] == "stopped"
    assert healthy["brake_suspect_time_s"] is None and healthy["brake_fault_time_s"] is None
    compared = json.loads(runner.invoke(main, ["compare", "--set", WEAK[0], "--controllers",
                                               "predictive", "--json"]).stdout)
    row = compared["results"][0]
    assert row["brake_suspect_time_s"] == weak["brake_suspect_time_s"]
    assert row["brake_fault_time_s"] == weak["brake_fault_time_s"]


def test_a_suspicion_that_is_not_confirmed_leaves_the_run_stopped():
    # At 250 Hz the fit at dead time + lag + 20 ms suspects about a third of healthy stops.
    suspected = []
    for seed in range(1, 13):
        r = _run(["simulation.sample_rate_hz=250"], seed)
        assert r.status == "stopped" and math.isnan(r.brake_fault_time_s), seed
        if math.isfinite(r.brake_suspect_time_s):
            suspected.append(seed)
            assert r.summary()["brake_suspect_time_s"] == r.brake_suspect_time_s
            assert r.summary()["brake_fault_time_s"] is None
    assert suspected, "no suspicion in 12 seeds at 250 Hz"


def test_moves_and_sweep_rows_carry_both_times(tmp_path):
    r = _run(["simulation.sample_rate_hz=250", "motion.moves=3"], seed=2)
    assert len(r.moves) == 3
    for m in r.moves:
        assert m["brake_fault_time_s"] is None
        suspect = m["brake_suspect_time_s"]
        assert suspect is None or m["start_time_s"] <= suspect
    assert r.summary()["brake_suspect_time_s"] == next(
        (m["brake_suspect_time_s"] for m in r.moves if m["brake_suspect_time_s"] is not None), None)
    path = tmp_path / "sweep.csv"
    result = CliRunner().invoke(main, ["sweep", "--runs", "6", "--jobs", "1", "--controllers", "predictive",
                                       "--set", WEAK[0], "--csv", str(path), "--json"])
    assert result.exit_code == 0, result.output
    with path.open() as f:
        rows = list(csv.DictReader(f))
    assert all(float(x["brake_suspect_time_s"]) <= float(x["brake_fault_time_s"]) for x in rows)
    summary = json.loads(result.stdout)["summary"][0]
    assert summary["brake_suspected"] == 6 and summary["statuses"] == {"brake_fault": 6}


def test_monitor_off_reports_no_brake_fault():
    r = _run([*WEAK, "brake.monitor=off"])
    assert r.status == "stopped" and math.isnan(r.fault_time_s)


@pytest.mark.parametrize("pct", [30, 0])
def test_motor_braking_still_stops_the_shaft(pct):
    r = _run([f"brake.delivered_pct={pct}", *MOTOR])
    assert r.status == "brake_fault"
    assert r.metrics.at_rest
    # Where it stops: a few degrees past the target instead of 41° (0 %, friction only).
    assert abs(r.metrics.final_error_deg) < 10.0
    assert r.fault_time_s - r.metrics.command_time_s <= BOUND_S + 0.012


# Healthy stops at 250 Hz that the monitor suspected: with motor braking on, the motor's travel
# taken off the fit came from the commanded torque, held over each 4 ms sample, and over-counted
# it enough to confirm these healthy brakes as faulty (speed [°/s], target [°], seed).
SUSPECTED_AT_250_HZ = [(147.4070760439339, 7.178496100619635, 1736134621),
                       (100.46968222442644, 652.5178998902481, 520236136),
                       (105.51569810181691, 668.3705351422145, 896758948)]


@pytest.mark.parametrize("speed,target,seed", SUSPECTED_AT_250_HZ)
def test_motor_braking_on_a_suspicion_never_confirms_a_healthy_brake(speed, target, seed):
    r = _run(["simulation.sample_rate_hz=250", "brake.motor_braking_nm=0.05", f"motion.speed_dps={speed}",
              f"motion.target_deg={target}"], seed=seed)
    assert math.isfinite(r.brake_suspect_time_s)  # suspected, so the motor braked
    assert r.status == "stopped", r.status
    weak = _run(["simulation.sample_rate_hz=250", "brake.motor_braking_nm=0.05", f"motion.speed_dps={speed}",
                 f"motion.target_deg={target}", *WEAK], seed=seed)
    assert weak.status == "brake_fault"  # and a weak brake still is one


def test_a_dead_brake_without_motor_braking_is_a_brake_fault_and_exits_3():
    runner = CliRunner()
    coasting = ["--set", "brake.delivered_pct=0", "--set", "plant.coulomb_torque_nm=0",
                "--set", "plant.static_torque_nm=0"]
    result = runner.invoke(main, ["run", *coasting, "--json"])
    assert result.exit_code == EXIT_NOT_STOPPED == 3
    data = json.loads(result.stdout)
    assert data["status"] == "brake_fault" and data["at_rest"] is False
    assert data["final_error_deg"] is None and data["fault_time_s"] is not None
    table = runner.invoke(main, ["run", "--set", "brake.delivered_pct=0"])
    assert table.exit_code == 3
    assert "brake_fault at " in table.stdout
    # With the default friction the shaft coasts to rest, far past the target: still a fault.
    data = json.loads(runner.invoke(main, ["run", "--set", "brake.delivered_pct=0", "--json"]).stdout)
    assert data["status"] == "brake_fault" and data["at_rest"] is True and data["final_error_deg"] > 20.0


def test_brake_fault_in_the_compare_csv(tmp_path):
    runner = CliRunner()
    out = tmp_path / "cmp"
    result = runner.invoke(main, ["compare", "--set", "brake.delivered_pct=30", "--controllers",
                                  "reactive,predictive", "--out", str(out)])
    assert result.exit_code == 3, result.output
    with (out / "summary.csv").open() as f:
        rows = list(csv.DictReader(f))
    assert [r["status"] for r in rows] == ["brake_fault", "brake_fault"]


def test_the_nominal_paper_sweep_never_trips_the_monitor():
    result = run_sweep(load_scenario("paper"), runs=200, jobs=2, controllers=("predictive",))
    statuses = result.summary[0]["statuses"]
    assert statuses.get("brake_fault", 0) == 0, statuses
    assert statuses == {"stopped": 200}


@pytest.mark.parametrize("name", builtin_names())
@pytest.mark.parametrize("controller", ["reactive", "predictive"])
def test_the_builtin_scenarios_never_trip_the_monitor(name, controller):
    for seed in (1, 2, 3):
        r = experiments.run(load_scenario(name, seed=seed), controller)
        assert r.status != "brake_fault", (name, controller, seed)


def test_bad_monitor_keys_name_the_key():
    with pytest.raises(ScenarioError, match="brake.monitor"):
        load_scenario("paper", ["brake.monitor=maybe"])
    with pytest.raises(ScenarioError, match="brake.monitor_fraction"):
        load_scenario("paper", ["brake.monitor_fraction=0"])
    with pytest.raises(ScenarioError, match="brake.delivered_pct"):
        load_scenario("paper", ["brake.delivered_pct=-5"])
    result = CliRunner().invoke(main, ["run", "--set", "brake.monitor_bandwidth_rad_s=0"])
    assert result.exit_code == 2 and "brake.monitor_bandwidth_rad_s" in result.output
    # Above the observer's bound 0.5/Ts the engine limits it there (500 rad/s) instead of refusing
    # it; so fast an estimate is noisy enough to trip the monitor on a healthy brake.
    assert _run(["brake.monitor_bandwidth_rad_s=600"]).status in ("stopped", "brake_fault")
