"""The `predstop` CLI: the headline comparison, JSON, CSV determinism, sweeps, plots, calibration,
and bad input → one line, exit code 2, no output file."""

import csv
import json
import math

import numpy as np
import pytest

from predstop.cli import main



def invoke(runner, args):
    result = runner.invoke(main, args, catch_exceptions=False)
    return result


def test_compare_default_is_paper_and_meets_the_headline(runner):
    result = invoke(runner, ["compare", "--json"])
    assert result.exit_code == 0, result.output
    data = json.loads(result.output)
    assert data["scenario"] == "paper"
    rows = {r["controller"]: r for r in data["results"]}
    assert set(rows) == {"reactive", "predictive", "pid"}
    for r in rows.values():
        assert {"controller", "overshoot_deg", "final_error_deg", "settle_time_s", "command_time_s",
                "stop_time_s", "speed_tracking_error_pct"} <= set(r)
    reactive, predictive = rows["reactive"]["overshoot_deg"], rows["predictive"]["overshoot_deg"]
    assert 6.0 <= reactive <= 8.0
    assert predictive <= 0.15 * reactive
    assert abs(rows["predictive"]["final_error_deg"]) <= 0.5
    table = invoke(runner, ["compare"])
    assert table.exit_code == 0
    assert "reactive" in table.output and "[deg]" in table.output


def test_compare_out_writes_one_csv_per_controller(runner, tmp_path):
    out = tmp_path / "cmp"
    result = invoke(runner, ["compare", "--out", str(out), "--controllers", "reactive,predictive"])
    assert result.exit_code == 0, result.output
    assert sorted(p.name for p in out.iterdir()) == ["predictive.csv", "reactive.csv", "summary.csv"]
    with (out / "predictive.csv").open() as f:
        header = next(csv.reader(f))
    assert header[0] == "time_s"
    assert {"angle_deg", "speed_dps", "speed_ref_dps", "target_deg", "brake_torque_nm"} <= set(header)


def test_run_csv_is_byte_identical_for_the_same_seed(runner, tmp_path):
    a, b, c = tmp_path / "a.csv", tmp_path / "b.csv", tmp_path / "c.csv"
    for path, seed in ((a, "5"), (b, "5"), (c, "6")):
        result = invoke(runner, ["run", "--seed", seed, "--csv", str(path)])
        assert result.exit_code == 0, result.output
    assert a.read_bytes() == b.read_bytes()
    assert a.read_bytes() != c.read_bytes()
    assert not list(tmp_path.glob(".*.tmp"))  # no temporary files left behind


def test_run_json_and_overrides(runner):
    result = invoke(runner, ["run", "--controller", "reactive", "--json", "--set", "brake.dead_time_s=0.03"])
    assert result.exit_code == 0
    slower = json.loads(result.output)["overshoot_deg"]
    base = json.loads(invoke(runner, ["run", "--controller", "reactive", "--json"]).output)["overshoot_deg"]
    # 10 ms more dead time at 2.4 rad/s ≈ 1.4° more reactive overshoot (ω·Δτ_d).
    assert slower - base == pytest.approx(math.degrees(2.4 * 0.01), abs=0.3)


def test_sweep_progress_csv_and_determinism(runner, tmp_path):
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    args = ["sweep", "--runs", "200", "--jobs", "2", "--seed", "11", "--controllers", "reactive,predictive",
            "--vary", "plant.inertia_kgm2=4.5e-4:5.5e-4"]
    first = runner.invoke(main, [*args, "--csv", str(a)])
    assert first.exit_code == 0, first.output
    assert "sweep" in first.output  # the progress bar's label (stderr is mixed into output)
    assert "p99" in first.output
    second = runner.invoke(main, [*args, "--csv", str(b), "--json"])
    assert second.exit_code == 0
    assert a.read_bytes() == b.read_bytes()
    with a.open() as f:
        rows = list(csv.DictReader(f))
    assert len(rows) == 400
    inertia = np.array([float(r["plant.inertia_kgm2"]) for r in rows])
    assert inertia.min() >= 4.5e-4 and inertia.max() <= 5.5e-4 and inertia.std() > 0


def test_plot_writes_png_from_compare_output(runner, tmp_path):
    out = tmp_path / "cmp"
    assert invoke(runner, ["compare", "--out", str(out)]).exit_code == 0
    png = tmp_path / "fig.png"
    result = invoke(runner, ["plot", str(out / "reactive.csv"), str(out / "predictive.csv"), "--out", str(png)])
    assert result.exit_code == 0, result.output
    assert png.read_bytes()[:8] == b"\x89PNG\r\n\x1a\n"
    assert png.stat().st_size > 20_000


def test_scenarios_and_scenario_show(runner):
    listing = invoke(runner, ["scenarios"])
    assert listing.exit_code == 0
    for name in ("paper", "paper-fast", "heavy", "noisy", "reverse", "load-step"):
        assert name in listing.output
    shown = invoke(runner, ["scenario", "show", "heavy"])
    assert shown.exit_code == 0
    assert "inertia_kgm2 = 0.002" in shown.output and "# rotor + load inertia J [kg·m²]" in shown.output


def test_calibrate_and_decode_round_trip(runner, tmp_path):
    rng = np.random.default_rng(0)
    theta = np.linspace(0, 2 * 2 * np.pi, 4000, endpoint=False)
    bx = 0.01 + np.cos(theta) + 1e-4 * rng.standard_normal(theta.size)
    by = -0.01 + 1.02 * np.sin(theta + np.radians(1.0)) + 1e-4 * rng.standard_normal(theta.size)
    raw = tmp_path / "raw.csv"
    with raw.open("w") as f:
        f.write("bx,by,angle_ref_deg\n")
        for x, y, a in zip(bx, by, np.degrees(theta)):
            f.write(f"{float(x)!r},{float(y)!r},{float(a)!r}\n")
    cal, out = tmp_path / "cal.json", tmp_path / "out.csv"
    assert invoke(runner, ["calibrate", "--input", str(raw), "--output", str(cal)]).exit_code == 0
    assert "gain_ratio" in cal.read_text()
    assert invoke(runner, ["decode", "--calibration", str(cal), "--input", str(raw), "--csv", str(out)]).exit_code == 0
    with out.open() as f:
        angle = np.array([float(r["angle_deg"]) for r in csv.DictReader(f)])
    assert np.max(np.abs(angle - np.degrees(theta))) < 0.05


BAD_INPUTS = [
    (["run", "--set", "plant.inertia=1"], "plant.inertia"),  # unknown key
    (["run", "--set", "plant.inertia_kgm2=heavy"], "plant.inertia_kgm2"),  # wrong type
    (["run", "--set", "plant.inertia_kgm2=-5e-4"], "plant.inertia_kgm2"),  # out of range
    (["run", "--scenario", "{malformed}"], "malformed TOML"),
    (["run", "--scenario", "does-not-exist.toml"], "does-not-exist.toml"),  # missing file
    (["run", "--controller", "magic"], "--controller"),  # unknown controller
    (["compare", "--controllers", "reactive,magic"], "magic"),
    (["sweep", "--runs", "3", "--vary", "plant.inertia_kgm2=1:x"], "plant.inertia_kgm2"),
    (["decode", "--calibration", "missing.json", "--input", "raw.csv", "--csv", "OUT"], "missing.json"),
    (["run", "--set", "simulation.max_steps=1"], "CV_TOO_MUCH_WORK"),  # the integrator gives up
]


@pytest.mark.parametrize(("args", "named"), BAD_INPUTS)
def test_bad_input_is_one_line_exit_2_and_no_file(runner, tmp_path, monkeypatch, args, named):
    monkeypatch.chdir(tmp_path)
    if "{malformed}" in args:
        (tmp_path / "bad.toml").write_text("[plant\ninertia_kgm2 = 1\n")
        args = [a.replace("{malformed}", "bad.toml") for a in args]
    out_args = {"run": ["--csv", "OUT"], "sweep": ["--csv", "OUT"], "compare": ["--out", "OUTDIR"]}
    result = runner.invoke(main, [*args, *out_args.get(args[0], [])])
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1, result.output
    assert named in lines[0]
    assert "Traceback" not in result.output
    assert sorted(p.name for p in tmp_path.iterdir()) == (["bad.toml"] if "bad.toml" in args else [])


def _all_commands(group, prefix=()):
    import click

    for name, cmd in group.commands.items():
        yield (*prefix, name), cmd
        if isinstance(cmd, click.Group):
            yield from _all_commands(cmd, (*prefix, name))


def test_every_option_of_every_command_has_help():
    import click

    missing = []
    for path, cmd in [((), main), *_all_commands(main)]:
        assert cmd.help, f"command {' '.join(path) or 'predstop'} has no help"
        for param in cmd.params:
            if isinstance(param, click.Option) and not param.help:
                missing.append(f"{' '.join(path)} {param.opts[0]}")
    assert not missing, missing


def test_compare_ramp_mode_tracks_within_5_pct(runner):
    result = invoke(runner, ["compare", "--mode", "ramp", "--controllers", "predictive", "--json"])
    assert result.exit_code == 0, result.output
    row = json.loads(result.output)["results"][0]
    assert row["mode"] == "ramp"
    assert 0.0 < row["speed_tracking_error_pct"] <= 5.0
    assert abs(row["final_error_deg"]) <= 0.5
