"""Hostile CLI input: every case gets one line naming the key, value or file and exit code 2 —
never a traceback — and output errors name the user's path, not a temporary file. Also the
bounded sweep (streamed tasks, refused absurd --runs), the decode health flags and tables whose
columns never run together."""

import csv
import json
import math
import os
import signal
import subprocess
import sys
import time
from pathlib import Path

import numpy as np
import pytest
from cli_errors import one_line_error

from predstop import engine_config, experiments
from predstop.calibration import Calibration
from predstop.cli import main
from predstop.metrics import StopMetrics
from predstop.sweep import MAX_RUNS, format_summary


# --- scenario values -------------------------------------------------------------------------

def test_deeply_nested_toml_array_via_set(runner):
    deep = "[" * 5000 + "]" * 5000
    one_line_error(runner.invoke(main, ["run", "--set", f"motion.target_deg={deep}"]), "motion.target_deg")
    nested = "[" * 50 + "1" + "]" * 50
    one_line_error(runner.invoke(main, ["run", "--set", f"motion.target_deg={nested}"]), "motion.target_deg",
                   "expected a number")


def test_huge_value_via_set_is_abbreviated(runner):
    values = ",".join(["1"] * 100_000)
    one_line_error(runner.invoke(main, ["run", "--set", f"motion.target_deg=[{values}]"]), "motion.target_deg")


@pytest.mark.parametrize(("args", "key"), [
    (["--seed", "1000000000000000000000000000000"], "simulation.seed"),
    (["--set", "simulation.seed=1e30"], "simulation.seed"),
    (["--set", "simulation.seed=18446744073709551616"], "simulation.seed"),
    (["--set", "simulation.max_steps=1e30"], "simulation.max_steps"),
])
def test_huge_integers(runner, args, key):
    one_line_error(runner.invoke(main, ["run", *args]), key)


def test_observer_bandwidth_error_names_the_scenario_key(runner):
    tracking = ["--set", "observer.kind=tracking"]
    line = one_line_error(runner.invoke(main, ["run", *tracking, "--set", "observer.bandwidth_rad_s=600"]),
                          "observer.bandwidth_rad_s", "simulation.sample_rate_hz")
    assert not line.split(": ")[2].startswith("observer.bandwidth:")
    one_line_error(runner.invoke(main, ["run", *tracking, "--set", "observer.acceleration_filter_s=0.001"]),
                   "observer.acceleration_filter_s")
    one_line_error(runner.invoke(main, ["run", "--set", "observer.current_bandwidth_rad_s=600"]),
                   "observer.current_bandwidth_rad_s", "simulation.sample_rate_hz")
    one_line_error(runner.invoke(main, ["run", "--set", "observer.current_disturbance_bandwidth_rad_s=600"]),
                   "observer.current_disturbance_bandwidth_rad_s")
    one_line_error(runner.invoke(main, ["run", "--set", "controller.model_stribeck_speed_dps=0"]),
                   "controller.model_stribeck_speed_dps")
    one_line_error(runner.invoke(main, ["run", "--set", "controller.model_static_torque_nm=-1"]),
                   "controller.model_static_torque_nm")
    # The engine's bound (a spring-back of at most 0.1 rad), under the scenario key that sets it.
    line = one_line_error(runner.invoke(main, ["run", "--set", "controller.model_rest_compliance_rad_per_nm=10"]),
                          "controller.model_rest_compliance_rad_per_nm", "0.1 rad")
    assert "predictive.rest_compliance" not in line


# --- scenario files --------------------------------------------------------------------------

@pytest.mark.parametrize(("content", "named"), [
    (b"[plant\ninertia_kgm2 = 1\n", "malformed TOML"),
    (b"[motion]\ntarget_deg = " + b"[" * 5000 + b"]" * 5000 + b"\n", "nested too deeply"),
    (b"[motion]\ntarget_deg = 90.0 # \xff\xfe caf\xe9\n", "not UTF-8"),
    (b"\x00\x01\x02\xff" * 100, "not UTF-8"),
    (b"# " + b"x" * (1 << 20) + b"\n", "larger than"),
    (b"extends = 5\n", "extends"),
    (b"motion = 3\n", "motion"),
])
def test_hostile_scenario_files(runner, tmp_path, content, named):
    path = tmp_path / "hostile.toml"
    path.write_bytes(content)
    one_line_error(runner.invoke(main, ["run", "--scenario", str(path)]), str(path) if named != "extends" else "", named)


def test_scenario_that_is_a_folder(runner, tmp_path):
    one_line_error(runner.invoke(main, ["run", "--scenario", str(tmp_path)]), str(tmp_path))


# --- optional packages -----------------------------------------------------------------------

def test_plot_without_matplotlib_names_the_extra(runner, tmp_path, monkeypatch):
    out = tmp_path / "cmp"
    assert runner.invoke(main, ["compare", "--controllers", "predictive", "--out", str(out)]).exit_code == 0
    monkeypatch.setitem(sys.modules, "matplotlib", None)
    monkeypatch.setitem(sys.modules, "matplotlib.pyplot", None)
    one_line_error(runner.invoke(main, ["plot", str(out / "predictive.csv")]), "matplotlib",
                   "pip install 'predstop[plot]'")


def test_magpylib_model_without_magpylib_names_the_extra(runner, monkeypatch):
    engine_config._magpylib_table.cache_clear()
    monkeypatch.setitem(sys.modules, "magpylib", None)
    one_line_error(runner.invoke(main, ["run", "--set", "magnet.model=magpylib"]), "magpylib",
                   "pip install 'predstop[magnet]'")
    engine_config._magpylib_table.cache_clear()


def test_mpc_without_osqp_names_the_extra(runner, monkeypatch):
    monkeypatch.setitem(sys.modules, "osqp", None)
    one_line_error(runner.invoke(main, ["run", "--controller", "mpc"]), "osqp", "pip install 'predstop[mpc]'")


# --- CSV inputs ------------------------------------------------------------------------------

def _calibration(tmp_path):
    path = tmp_path / "cal.json"
    path.write_text(Calibration().to_json())
    return path


@pytest.mark.parametrize(("content", "named"), [
    (b"bx,by\n1.0,0.0\n0.0,1.0,7\n", "line 3 has 3 cells, the header has 2"),
    (b"bx,by\n1.0,0.0\n0.5\n", "line 3 has 1 cells, the header has 2"),
    (b"bx,by\n1.0,0.0\n\xff\xfe,1\n", "not a readable CSV"),
    (b"", "empty CSV"),
    (b"bx,by\n", "no data rows"),
    (b"bx,bz\n1,2\n", "missing column 'by'"),
    (b"bx,by\n1,x\n", "row 2: not a number"),
])
def test_hostile_csv_inputs(runner, tmp_path, content, named):
    raw = tmp_path / "raw.csv"
    raw.write_bytes(content)
    cal = _calibration(tmp_path)
    out = tmp_path / "out.csv"
    one_line_error(runner.invoke(main, ["decode", "--calibration", str(cal), "--input", str(raw), "--csv", str(out)]),
                   str(raw), named)
    one_line_error(runner.invoke(main, ["calibrate", "--input", str(raw), "--output", str(tmp_path / "c.json")]),
                   str(raw), named)
    assert not out.exists() and not (tmp_path / "c.json").exists()


def test_hostile_calibration_json(runner, tmp_path):
    raw = tmp_path / "raw.csv"
    raw.write_text("bx,by\n1,0\n")
    for content, named in ((b"\xff\xfe{", "cannot read calibration"), (b"[1, 2]", "must be an object"),
                           (b"{" * 100_000, "calibration JSON")):
        cal = tmp_path / "cal.json"
        cal.write_bytes(content)
        one_line_error(runner.invoke(main, ["decode", "--calibration", str(cal), "--input", str(raw),
                                            "--csv", str(tmp_path / "o.csv")]), named)


# --- decode keeps the decoder's health flags ------------------------------------------------

def test_decode_keeps_health_flags_and_leaves_unmeasured_samples_empty(runner, tmp_path):
    raw = tmp_path / "raw.csv"
    angles = np.radians([10.0, 20.0, 30.0])
    rows = ["bx,by", "0,0", "0,0"]  # no field before the first good sample
    rows += [f"{math.cos(a)!r},{math.sin(a)!r}" for a in angles]
    rows += ["0.01,0.01", ",", f"{math.cos(0.7)!r},{math.sin(0.7)!r}"]  # field lost, empty cells, good again
    raw.write_text("\n".join(rows) + "\n")
    out = tmp_path / "out.csv"
    result = runner.invoke(main, ["decode", "--calibration", str(_calibration(tmp_path)), "--input", str(raw),
                                  "--csv", str(out)])
    assert result.exit_code == 0, result.output
    with out.open() as f:
        decoded = list(csv.DictReader(f))
    assert [r["health"] for r in decoded] == ["field_low", "field_low", "ok", "ok", "ok", "field_low", "non_finite",
                                              "ok"]
    assert [int(r["flags"]) != 0 for r in decoded] == [True, True, False, False, False, True, True, False]
    assert [r["angle_deg"] for r in decoded if r["health"] != "ok"] == [""] * 4  # never 0° or a repeated angle
    good = [float(r["angle_deg"]) for r in decoded if r["health"] == "ok"]
    assert good == pytest.approx([10.0, 20.0, 30.0, math.degrees(0.7)], abs=1e-9)


# --- outputs ---------------------------------------------------------------------------------

def _no_temporary_name(line, folder):
    assert ".tmp" not in line and ".csv." not in line, line
    assert not list(Path(folder).glob(".*.tmp"))


def test_output_path_that_is_a_folder(runner, tmp_path):
    target = tmp_path / "adir"
    target.mkdir()
    line = one_line_error(runner.invoke(main, ["run", "--csv", str(target)]), str(target))
    _no_temporary_name(line, tmp_path)
    line = one_line_error(runner.invoke(main, ["sweep", "--runs", "2", "--csv", str(target)]), str(target))
    _no_temporary_name(line, tmp_path)


@pytest.mark.skipif(not Path("/proc").is_dir(), reason="needs /proc, a folder where no file can be created")
def test_unwritable_output_folder_names_the_users_path(runner, tmp_path):
    target = "/proc/predstop-out.csv"
    _no_temporary_name(one_line_error(runner.invoke(main, ["run", "--csv", target]), target), "/proc")
    _no_temporary_name(one_line_error(runner.invoke(main, ["sweep", "--runs", "2", "--csv", target]), target), "/proc")
    raw = tmp_path / "raw.csv"
    raw.write_text("bx,by\n1,0\n0,1\n")
    line = one_line_error(runner.invoke(main, ["decode", "--calibration", str(_calibration(tmp_path)),
                                               "--input", str(raw), "--csv", target]), target)
    _no_temporary_name(line, "/proc")


def test_output_under_a_regular_file(runner, tmp_path):
    afile = tmp_path / "afile"
    afile.write_text("x")
    one_line_error(runner.invoke(main, ["run", "--csv", str(afile / "x.csv")]), str(afile))
    one_line_error(runner.invoke(main, ["compare", "--out", str(afile / "sub")]), str(afile))


def test_plot_output_that_is_a_folder(runner, tmp_path):
    out = tmp_path / "cmp"
    assert runner.invoke(main, ["compare", "--controllers", "predictive", "--out", str(out)]).exit_code == 0
    target = tmp_path / "fig"
    target.mkdir()
    line = one_line_error(runner.invoke(main, ["plot", str(out / "predictive.csv"), "--out", str(target)]), str(target))
    _no_temporary_name(line, tmp_path)


# --- sweeps ----------------------------------------------------------------------------------

@pytest.mark.parametrize("args", [
    ["sweep", "--runs", "1000000000000"],
    ["sweep", "--runs", str(MAX_RUNS + 1)],
    ["sweep", "--runs", "10", "--jobs", "1000000"],
    ["reproduce", "--runs", "1000000000000"],
])
def test_absurd_runs_and_jobs_are_refused_at_once(runner, args):
    started = time.monotonic()
    one_line_error(runner.invoke(main, args), "--runs" if "--jobs" not in args else "--jobs")
    assert time.monotonic() - started < 5.0


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_invalid_drawn_case_names_the_run_and_the_key_once(runner, tmp_path, jobs):
    out = tmp_path / "s.csv"
    result = runner.invoke(main, ["sweep", "--runs", "20", "--jobs", jobs, "--vary", "motion.speed_dps=-400:-30",
                                  "--vary", "motion.target_deg=5:720", "--csv", str(out)])
    line = one_line_error(result, "run 0: motion.target_deg", "motion.speed_dps=")
    assert "BrokenProcessPool" not in result.output
    assert line.count("motion.target_deg:") == 1
    assert not out.exists() and not list(tmp_path.glob(".*.tmp"))


def test_invalid_drawn_case_later_in_the_sweep(runner):
    # Run 0 is valid, run 1 is not: named with its index under either number of jobs.
    args = ["sweep", "--runs", "20", "--vary", "motion.speed_dps=-100:100", "--vary", "motion.target_deg=5:720"]
    first = one_line_error(runner.invoke(main, [*args, "--jobs", "1"]), "run 1: motion.target_deg")
    assert one_line_error(runner.invoke(main, [*args, "--jobs", "2"])) == first


def test_sweep_rows_identical_for_any_jobs(runner, tmp_path):
    paths = []
    for jobs in ("1", "2", "3"):
        path = tmp_path / f"j{jobs}.csv"
        result = runner.invoke(main, ["sweep", "--runs", "13", "--jobs", jobs, "--controllers", "reactive,predictive",
                                      "--vary", "brake.dead_time_s=0.015:0.025", "--csv", str(path)])
        assert result.exit_code == 0, result.output
        paths.append(path)
    assert paths[0].read_bytes() == paths[1].read_bytes() == paths[2].read_bytes()
    with paths[0].open() as f:
        rows = list(csv.DictReader(f))
    assert [int(r["run"]) for r in rows] == [i for i in range(13) for _ in (0, 1)]


def _tree_rss_bytes(pid):
    """Resident memory of process `pid` and its descendants [bytes] (Linux /proc)."""
    children = {}
    for entry in Path("/proc").iterdir():
        if entry.name.isdigit():
            try:
                fields = (entry / "stat").read_text().rsplit(")", 1)[1].split()
            except OSError:
                continue
            children.setdefault(int(fields[1]), []).append(int(entry.name))
    total, todo = 0, [pid]
    while todo:
        p = todo.pop()
        todo.extend(children.get(p, []))
        try:
            for line in Path(f"/proc/{p}/status").read_text().splitlines():
                if line.startswith("VmRSS:"):
                    total += int(line.split()[1]) * 1024
        except OSError:
            pass
    return total


@pytest.mark.skipif(not Path("/proc/self/status").exists(), reason="measures memory through /proc")
def test_ten_million_run_sweep_streams_in_bounded_memory(tmp_path):
    exe = Path(sys.executable).with_name("predstop")
    out = tmp_path / "big.csv"
    proc = subprocess.Popen([str(exe), "sweep", "--runs", "10000000", "--jobs", "2", "--controllers", "predictive",
                             "--csv", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        peak, sizes = 0, []
        deadline = time.monotonic() + 25.0
        while time.monotonic() < deadline and proc.poll() is None:
            time.sleep(0.5)
            peak = max(peak, _tree_rss_bytes(proc.pid))
            if peak >= 1 << 30:
                break  # fail now, before the machine runs out of memory
            temporary = list(tmp_path.glob(".big.csv.*"))
            sizes.append(temporary[0].stat().st_size if temporary else 0)
        assert proc.poll() is None, proc.stderr.read().decode()  # still running: 10⁷ runs take days
        assert peak < 1 << 30, f"peak RSS {peak / 2**20:.0f} MiB"
        # Progress moves: rows reach the (temporary) CSV while the sweep runs, and keep coming.
        assert sizes[-1] > 0 and sizes[-1] > sizes[len(sizes) // 2] > 0, sizes
    finally:
        os.killpg(proc.pid, signal.SIGTERM)
        proc.wait(timeout=30)
        proc.stderr.close()


# --- tables ----------------------------------------------------------------------------------

def _result(value):
    metrics = StopMetrics(overshoot_deg=value, final_error_deg=-value, settle_time_s=value, command_time_s=value,
                          stop_time_s=value, speed_tracking_error_pct=value, at_rest=True)
    return experiments.RunResult("paper", "predictive", "brake", 0.0, {}, metrics)


def test_table_columns_never_run_together():
    for value in (1.0, 123456789.123, -9.87654321e12, 1e300):
        lines = experiments.format_table([_result(value)]).splitlines()
        # controller, mode, six numbers, status: each its own whitespace-separated cell
        assert lines[2].split()[0] == "predictive" and len(lines[2].split()) == 9, lines
    summary = [{"controller": "predictive", "runs": 12345678, "stopped": 12345678, "excluded": 0, "statuses": {},
                **{f"abs_final_error_deg_p{p}": 1e12 for p in (50, 95, 99)},
                **{f"overshoot_deg_p{p}": -1e15 for p in (50, 95, 99)}}]
    row = format_summary(summary).splitlines()[1]
    assert len(row.split()) == 9, row


def test_json_of_a_moving_result_has_no_nan(runner):
    result = runner.invoke(main, ["run", "--controller", "pid", "--set", "sensor.spike_probability=0.05",
                                  "--set", "sensor.spike_deg=10", "--json"])
    assert "NaN" not in result.stdout
    json.loads(result.stdout)


@pytest.mark.parametrize("jobs", ["1", "2"])
def test_sigterm_leaves_no_partial_output(tmp_path, jobs):
    exe = Path(sys.executable).with_name("predstop")
    out = tmp_path / "s.csv"
    proc = subprocess.Popen([str(exe), "sweep", "--runs", "100000", "--jobs", jobs, "--controllers", "predictive",
                             "--csv", str(out)], stdout=subprocess.DEVNULL, stderr=subprocess.PIPE,
                            start_new_session=True)
    try:
        deadline = time.monotonic() + 60.0
        while time.monotonic() < deadline and not any(p.stat().st_size for p in tmp_path.glob(".s.csv.*")):
            time.sleep(0.2)
        assert list(tmp_path.glob(".s.csv.*")), "the sweep never started writing"
        proc.send_signal(signal.SIGTERM)
        _, err = proc.communicate(timeout=60)
    finally:
        if proc.poll() is None:
            os.killpg(proc.pid, signal.SIGKILL)
            proc.wait()
    text = err.decode()
    assert proc.returncode == 1, text
    assert "Traceback" not in text and "predstop: aborted" in text
    assert not out.exists() and not list(tmp_path.glob(".s.csv.*"))
