"""Deceleration monitoring of the brake stop (IEC 61800-5-2 SS1) through the scenario keys, the
Python API and the CLI: a brake at 30 % of its torque is `brake_fault` within dead time + lag +
20 ms of the fire instant, motor braking still stops the shaft, a brake that does not engage
ends `brake_fault` (exit code 3), and the nominal `paper` runs never trip the monitor."""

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


def test_a_thirty_percent_brake_is_a_brake_fault_within_dead_time_lag_and_20ms():
    latencies = []
    for seed in range(1, 11):
        r = _run(WEAK, seed)
        assert r.status == "brake_fault", seed
        latencies.append(r.fault_time_s - r.metrics.command_time_s)
    within = sum(lat <= BOUND_S + 1e-9 for lat in latencies)
    assert within >= 9, latencies
    # A window lost to the sensor noise costs one more window (10 ms) and a sample.
    assert max(latencies) <= BOUND_S + 0.010 + 0.002 + 1e-9, latencies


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
