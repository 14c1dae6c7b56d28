"""The creep approach (controller.creep_speed_dps): the key reaches both predictors, a bad value is
one line and exit code 2, and the run/compare JSON, moves[] and sweep rows carry creep_speed_dps
and creep_settled (0 and null without a creep), and the landing is "creep"."""

import json

import pytest

from predstop import experiments
from predstop.cli import main
from predstop.scenario import load_scenario


@pytest.mark.parametrize("predictor", ["drive", "constant_speed"])
def test_the_key_drops_the_reference_to_the_creep_before_the_brake(predictor):
    s = load_scenario("paper", ["controller.creep_speed_dps=20", f"controller.predictor={predictor}"])
    r = experiments.run(s)
    assert r.status == "stopped"
    summary = r.summary()
    assert summary["creep_speed_dps"] == pytest.approx(20.0)
    assert summary["creep_settled"] is True
    assert summary["landing"] == "creep" and summary["landing_reason"] == "mode brake, creep 20°/s"
    ref = r.arrays["speed_reference_rad_s"]
    kind = r.arrays["command_kind"]
    # the reference held at the creep before the brake command (SpeedReference samples)
    creep = ref[kind == 2]
    assert creep.size > 0 and abs(creep[-1] * 180 / 3.141592653589793 - 20.0) < 1e-9
    assert abs(r.metrics.final_error_deg) < 0.1
    plain = experiments.run(load_scenario("paper", [f"controller.predictor={predictor}"]))
    assert plain.summary()["creep_speed_dps"] == 0.0 and plain.summary()["creep_settled"] is None
    assert plain.summary()["landing"] == "brake"
    assert r.metrics.stop_time_s > plain.metrics.stop_time_s  # the creep costs time


@pytest.mark.parametrize("value", ["-1", "0.01", "nan"])
def test_a_bad_creep_speed_is_one_line_and_exit_2(runner, value):
    result = runner.invoke(main, ["run", "--set", f"controller.creep_speed_dps={value}"])
    assert result.exit_code == 2, result.output
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and "controller.creep_speed_dps" in lines[0]


def test_the_result_fields_travel_through_json_moves_and_sweep(runner, tmp_path):
    out = runner.invoke(main, ["run", "--moves", "2", "--json", "--set", "controller.creep_speed_dps=10"])
    assert out.exit_code == 0, out.output
    data = json.loads(out.output)
    assert data["creep_speed_dps"] == pytest.approx(10.0) and isinstance(data["creep_settled"], bool)
    assert all(m["creep_speed_dps"] == pytest.approx(10.0) for m in data["moves"])
    cmp = runner.invoke(main, ["compare", "--json", "--controllers", "predictive",
                               "--set", "controller.creep_speed_dps=10"])
    assert cmp.exit_code == 0, cmp.output
    assert json.loads(cmp.output)["results"][0]["creep_speed_dps"] == pytest.approx(10.0)
    csv_path = tmp_path / "sweep.csv"
    sw = runner.invoke(main, ["sweep", "--runs", "2", "--controllers", "predictive", "--csv", str(csv_path),
                              "--set", "controller.creep_speed_dps=10"])
    assert sw.exit_code == 0, sw.output
    header = csv_path.read_text().splitlines()[0].split(",")
    assert "creep_speed_dps" in header and "creep_settled" in header
    plain = json.loads(runner.invoke(main, ["run", "--json"]).output)
    assert plain["creep_speed_dps"] == 0.0 and plain["creep_settled"] is None
