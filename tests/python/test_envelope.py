"""`predstop envelope`: the speed × distance map, its CSV and heat map, and its bad input."""

import csv
import json

import pytest
from click.testing import CliRunner

from predstop import envelope
from predstop.cli import main
from predstop.errors import ScenarioError
from predstop.scenario import load_scenario

SHORT = ["--set", "simulation.duration_s=6"]


def test_grid_rows_are_ordered_and_independent_of_jobs():
    sc = load_scenario("paper", ["simulation.duration_s=6"])
    one = envelope.run_envelope(sc, [60.0, 300.0], [10.0, 90.0], seeds=2, controllers=("predictive", "reactive"))
    two = envelope.run_envelope(sc, [60.0, 300.0], [10.0, 90.0], seeds=2, controllers=("predictive", "reactive"),
                                jobs=2)
    assert one == two
    assert [(r["speed_dps"], r["target_deg"], r["controller"]) for r in one][:3] == [
        (60.0, 10.0, "predictive"), (60.0, 10.0, "reactive"), (60.0, 90.0, "predictive")]
    predictive = [r for r in one if r["controller"] == "predictive"]
    reactive = [r for r in one if r["controller"] == "reactive"]
    assert all(r["not_stopped"] == 0 for r in one)
    # The map tells the two apart: the reactive stop overshoots by degrees at 300 °/s.
    assert max(r["abs_final_error_deg_p99"] for r in predictive) < 0.3
    assert max(r["overshoot_deg_p99"] for r in reactive) > 5.0


def test_cli_writes_csv_png_and_json(tmp_path):
    out_csv, out_png = tmp_path / "env.csv", tmp_path / "env.png"
    result = CliRunner().invoke(main, ["envelope", "--speeds", "60:120:2", "--targets", "20:40:2", "--seeds", "1",
                                       "--csv", str(out_csv), "--png", str(out_png), "--json", *SHORT])
    assert result.exit_code == 0, result.output
    data = json.loads(result.stdout)
    assert len(data["cells"]) == 4 and data["worst"][0]["controller"] == "predictive"
    with out_csv.open(encoding="utf-8") as handle:
        rows = list(csv.DictReader(handle))
    assert [r["speed_dps"] for r in rows] == ["60", "60", "120", "120"]
    assert out_png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"


@pytest.mark.parametrize("args,needle", [
    (["--speeds", "30:400"], "--speeds"),
    (["--targets", "5:x:3"], "--targets"),
    (["--speeds", "30:400:1000"], "--speeds"),
    (["--speeds", "-100:-50:2"], "motion.target_deg"),  # reverse speeds need negative targets
])
def test_bad_axes_are_one_line_and_exit_2(args, needle):
    result = CliRunner().invoke(main, ["envelope", "--seeds", "1", *args, *SHORT])
    assert result.exit_code == 2, result.output
    assert needle in result.output
    assert "Traceback" not in result.output


def test_parse_axis():
    assert envelope.parse_axis("1:3:3", "x") == [1.0, 2.0, 3.0]
    with pytest.raises(ScenarioError):
        envelope.parse_axis("1:inf:3", "x")


def test_cell_row_counts_runs_not_at_rest_and_takes_the_p99_of_the_rest():
    rested = [{"at_rest": True, "final_error_deg": e, "overshoot_deg": max(e, 0.0)} for e in (-0.2, 0.1)]
    moving = {"at_rest": False, "final_error_deg": None, "overshoot_deg": 0.0}
    row = envelope.cell_row("predictive", 100.0, 90.0, [*rested, moving])
    assert (row["runs"], row["not_stopped"]) == (3, 1)
    assert row["abs_final_error_deg_max"] == pytest.approx(0.2)
    assert 0.1 < row["abs_final_error_deg_p99"] < 0.2  # interpolated between the two at rest
    assert envelope.cell_row("predictive", 100.0, 90.0, [moving])["abs_final_error_deg_p99"] is None
