"""Move sequences through the scenario, the API and the CLI: per-move results (JSON contract,
table, CSV), the drift keys, the per-move speed draw, learning across stops on the mismatch case,
and the per-move plot."""

import csv
import json
import math

import pytest
from click.testing import CliRunner

from predstop import experiments
from predstop.cli import main
from predstop.errors import ScenarioError
from predstop.scenario import load_scenario

MISMATCH = ["plant.inertia_kgm2=6.5e-4", "brake.torque_nm=0.015", "brake.dead_time_s=0.027", "load.torque_nm=-0.002",
            "brake.monitor=off"]  # 52 % of the believed deceleration: at the monitor threshold


def test_run_moves_json_contract():
    result = CliRunner().invoke(main, ["run", "--moves", "3", "--json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    moves = data["moves"]
    assert [m["move"] for m in moves] == [1, 2, 3]
    for m in moves:
        assert {"move", "final_error_deg", "overshoot_deg", "at_rest", "command_time_s", "stop_time_s",
                "estimate_deceleration_rad_s2", "estimate_deceleration_std_rad_s2", "estimate_dead_time_s",
                "estimate_brake_lag_s", "target_deg"} <= set(m)
        assert m["at_rest"] is True
        assert abs(m["final_error_deg"]) < 0.5
    assert [m["target_deg"] for m in moves] == pytest.approx([90.0, 180.0, 270.0])
    # The run's own metrics are the last move's.
    assert data["final_error_deg"] == pytest.approx(moves[-1]["final_error_deg"])
    assert data["moves_run"] == 3
    table = CliRunner().invoke(main, ["run", "--moves", "3"], catch_exceptions=False)
    assert table.exit_code == 0
    assert "move" in table.output and len(table.output.splitlines()) >= 2 + 1 + 2 + 3


def test_one_move_is_unchanged():
    single = experiments.run(load_scenario("paper"))
    assert single.moves == ()
    assert "moves" not in single.to_json()


def test_csv_per_move_and_trajectory_move_column(tmp_path):
    traj, per_move = tmp_path / "run.csv", tmp_path / "moves.csv"
    args = ["run", "--moves", "2", "--csv", str(traj), "--moves-csv", str(per_move)]
    assert CliRunner().invoke(main, args, catch_exceptions=False).exit_code == 0
    with per_move.open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["move"]) for r in rows] == [1, 2]
    with traj.open() as f:
        moves = {int(r["move"]) for r in csv.DictReader(f)}
    assert moves == {1, 2}
    out = tmp_path / "moves.png"
    plotted = CliRunner().invoke(main, ["plot", str(per_move), "--out", str(out)], catch_exceptions=False)
    assert plotted.exit_code == 0, plotted.output
    assert out.stat().st_size > 1000


def test_drift_keys_reach_the_plant():
    s = load_scenario("paper", ["motion.moves=4", "brake.fade_per_move_pct=2", "load.change_per_move_nm=-0.0005"])
    r = experiments.run(s)
    for m in r.moves:
        k = m["move"] - 1
        assert m["plant_brake_torque_nm"] == pytest.approx(0.02 * 0.98**k)
        assert m["plant_load_torque_nm"] == pytest.approx(-0.0005 * k)


def test_random_speeds_are_seeded_and_in_range():
    keys = ["motion.moves=5", "motion.speed_random_min_dps=60", "motion.speed_random_max_dps=300"]
    a = experiments.run(load_scenario("paper", keys, seed=4))
    b = experiments.run(load_scenario("paper", keys, seed=4))
    speeds = [m["cruise_speed_dps"] for m in a.moves]
    assert speeds == [m["cruise_speed_dps"] for m in b.moves]
    assert all(60.0 <= v <= 300.0 for v in speeds)
    assert len(set(speeds)) == 5


def test_bad_sequence_keys_name_the_key():
    with pytest.raises(ScenarioError, match="motion.moves"):
        load_scenario("paper", ["motion.moves=0"])
    with pytest.raises(ScenarioError, match="motion.step_deg"):
        load_scenario("paper", ["motion.step_deg=0"])
    with pytest.raises(ScenarioError, match="motion.speed_random_min_dps"):
        load_scenario("paper", ["motion.speed_random_max_dps=100"])
    with pytest.raises(ScenarioError, match="controller.adaptation"):
        load_scenario("paper", ["controller.adaptation=maybe"])
    bad = CliRunner().invoke(main, ["run", "--moves", "2", "--controller", "mpc"])
    assert bad.exit_code == 2
    assert "motion.moves" in bad.output


def _late_max(result):
    return max(abs(m["final_error_deg"]) for m in result.moves if m["move"] > 4)


def test_adaptation_reduces_the_error_on_the_mismatch_case():
    keys = MISMATCH + ["motion.moves=8"]
    off = experiments.run(load_scenario("paper", keys + ["controller.adaptation=off"]))
    on = experiments.run(load_scenario("paper", keys + ["controller.adaptation=on"]))
    assert off.moves[0]["final_error_deg"] == pytest.approx(on.moves[0]["final_error_deg"])
    assert _late_max(off) > 0.5
    assert _late_max(on) < 0.15
    assert all(m["adaptation_status"] == "ok" for m in on.moves)
    # σ(a) of the mean falls from the prior's 15 rad/s² to the learner's spread prior at the
    # first stop (3 % of the prior's 44 rad/s²: one stop cannot pin the mean of a brake that may
    # scatter that much, however exactly it fits its own a), then as the stops accumulate (and
    # the spread learned on this brake, which does not scatter, shrinks): below 0.35 by move 8.
    stds = [m["estimate_deceleration_std_rad_s2"] for m in on.moves]
    assert max(stds) < 1.05 * 0.03 * 44.0
    assert all(b < 1.02 * a for a, b in zip(stds, stds[1:]))
    assert stds[-1] < 0.35
    terminal = experiments.run(load_scenario("paper", keys + ["controller.adaptation=terminal"]))
    assert abs(terminal.moves[-1]["final_error_deg"]) < abs(terminal.moves[0]["final_error_deg"])


def test_drive_identification_keys_and_move_fields():
    keys = MISMATCH + ["motion.moves=3", "controller.adaptation=on"]
    on = experiments.run(load_scenario("paper", keys))
    assert on.moves[0]["model_inertia_kgm2"] == pytest.approx(5e-4)  # the nominal belief first
    for before, m in zip(on.moves, on.moves[1:]):
        assert m["model_inertia_kgm2"] == pytest.approx(before["identified_inertia_kgm2"])
    assert on.moves[-1]["identified_inertia_kgm2"] == pytest.approx(6.5e-4, rel=0.03)
    assert on.moves[-1]["identified_resisting_torque_nm"] == pytest.approx(0.0, abs=5e-4)
    off = experiments.run(load_scenario("paper", keys + ["controller.adaptation_identify_drive=false"]))
    assert off.moves[-1]["identified_inertia_kgm2"] is None
    assert off.moves[-1]["model_inertia_kgm2"] == pytest.approx(5e-4)
    with pytest.raises(ScenarioError, match="controller.adaptation_drive_memory_s"):
        load_scenario("paper", ["controller.adaptation_drive_memory_s=0"])


def test_sequence_is_deterministic(tmp_path):
    paths = [tmp_path / "a.csv", tmp_path / "b.csv"]
    for p in paths:
        args = ["run", "--moves", "3", "--moves-csv", str(p), "--set", "controller.adaptation=on"]
        assert CliRunner().invoke(main, args, catch_exceptions=False).exit_code == 0
    assert paths[0].read_bytes() == paths[1].read_bytes()
    with paths[0].open() as f:
        assert not math.isnan(float(next(csv.DictReader(f))["estimate_dead_time_s"]))


def test_compare_and_sweep_over_sequences():
    result = CliRunner().invoke(main, ["compare", "--controllers", "reactive,predictive", "--set", "motion.moves=2",
                                       "--json"], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    rows = {r["controller"]: r for r in json.loads(result.output)["results"]}
    assert [m["move"] for m in rows["predictive"]["moves"]] == [1, 2]
    assert rows["reactive"]["late_moves_max_abs_error_deg"] > rows["predictive"]["late_moves_max_abs_error_deg"]
    swept = CliRunner().invoke(main, ["sweep", "--runs", "2", "--controllers", "predictive", "--set", "motion.moves=2",
                                      "--json"], catch_exceptions=False)
    assert swept.exit_code == 0, swept.output
    assert "late_moves_max_abs_error_deg_p99" in swept.output
