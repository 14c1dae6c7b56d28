"""`import predstop` gives the calls a script wants: predstop.load_scenario, run, compare and sweep,
thin over the modules underneath, with their typed results and errors."""

import inspect
import subprocess
import sys

import pytest

import predstop
from predstop import api, experiments
from predstop.errors import ScenarioError
from predstop.scenario import Scenario, load_scenario
from predstop.sweep import SweepResult, run_sweep

SETS = ["brake.dead_time_s=0.03"]


def test_the_package_exports_the_front_door_with_docstrings():
    for name in ("load_scenario", "run", "compare", "sweep"):
        func = getattr(predstop, name)
        assert func is getattr(api, name) and inspect.isfunction(func)
        assert "Returns:" in inspect.getdoc(func), name
        assert name in predstop.__all__
    assert predstop.RunResult is experiments.RunResult and predstop.SweepResult is SweepResult


def test_sweep_stays_the_function_after_its_module_is_imported():
    code = ("import predstop, predstop.sweep, inspect; from predstop.sweep import iter_sweep; "
            "import importlib; m = importlib.import_module('predstop.sweep'); "
            "assert inspect.isfunction(predstop.sweep) and m.iter_sweep is iter_sweep; print('ok')")
    proc = subprocess.run([sys.executable, "-c", code], capture_output=True, text=True, timeout=120)
    assert proc.returncode == 0 and proc.stdout == "ok\n", proc.stderr


def test_run_takes_a_name_or_a_scenario_and_gives_the_module_s_result():
    scenario = load_scenario("paper", SETS, seed=3)
    ref = experiments.run(scenario, "predictive")
    by_name = predstop.run("paper", "predictive", overrides=SETS, seed=3)
    by_object = predstop.run(load_scenario("paper"), "predictive", overrides=SETS, seed=3)
    for result in (by_name, by_object):
        assert isinstance(result, experiments.RunResult)
        assert result.status == ref.status
        assert result.metrics.final_error_deg == ref.metrics.final_error_deg
    assert predstop.load_scenario("paper", SETS, seed=3) == scenario
    assert isinstance(scenario, Scenario)


def test_compare_runs_each_controller_on_the_same_case():
    results = predstop.compare("paper", ["reactive", "predictive"], seed=2)
    assert [r.controller for r in results] == ["reactive", "predictive"]
    assert results[0].metrics.overshoot_deg > 5.0 > results[1].metrics.overshoot_deg


def test_sweep_takes_ranges_as_a_mapping_or_as_the_cli_s_text():
    scenario = load_scenario("paper")
    a = predstop.sweep(scenario, runs=3, vary={"motion.speed_dps": (100.0, 200.0)}, controllers=["predictive"])
    b = predstop.sweep(scenario, runs=3, vary=["motion.speed_dps=100:200"], controllers=["predictive"])
    c = run_sweep(scenario, 3, 1, {"motion.speed_dps": (100.0, 200.0)}, ["predictive"])
    assert isinstance(a, SweepResult) and a.rows == b.rows == c.rows and a.summary == c.summary


@pytest.mark.parametrize("call, key", [
    (lambda: predstop.run("paper", "bogus"), "controllers"),
    (lambda: predstop.run("paper", mode="fast"), "mode"),
    (lambda: predstop.compare("paper", []), "controllers"),
    (lambda: predstop.run("paper", overrides=["brake.torque_nm=-1"]), "brake.torque_nm"),
    (lambda: predstop.run(load_scenario("paper"), overrides=["nope.key=1"]), "nope.key"),
    (lambda: predstop.sweep("paper", runs=2, vary={"motion.moves": (1, 2)}), "motion.moves"),
    (lambda: predstop.load_scenario("no-such-scenario"), None),
])
def test_bad_input_raises_a_scenario_error_naming_the_key(call, key):
    with pytest.raises(ScenarioError) as info:
        call()
    if key is not None:
        assert info.value.key == key
