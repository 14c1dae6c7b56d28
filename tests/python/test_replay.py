"""`predstop replay`: a log written by `predstop run --csv` (its measured columns only) replayed
through the core's pipeline gives the engine's own command instant (within one sample) and a
predicted rest angle within 0.1° of the simulated one; field samples go through the decoder; bad
input is one line, exit code 2, no output file; the replay CSV plots."""

import csv
import json
import math

import numpy as np
import pytest

from predstop.calibration import Calibration
from predstop.cli import main

SAMPLE_S = 1e-3  # paper's Ts [s]



def invoke(runner, args):
    return runner.invoke(main, args, catch_exceptions=False)


def read(path):
    with open(path, newline="") as f:
        rows = list(csv.DictReader(f))
    return {k: [r[k] for r in rows] for k in rows[0]}


def write(path, columns):
    names = list(columns)
    with open(path, "w", newline="") as f:
        w = csv.writer(f)
        w.writerow(names)
        for row in zip(*(columns[n] for n in names)):
            w.writerow(row)


def recorded_run(runner, tmp_path, extra=(), keep=("time_s", "angle_meas_deg", "current_meas_a", "speed_ref_dps",
                                                    "command", "command_time_s")):
    """(log path with the measured columns only, the run's full columns)."""
    full = tmp_path / "run.csv"
    result = invoke(runner, ["run", "--csv", str(full), *extra])
    assert result.exit_code == 0, result.output
    cols = read(full)
    log = tmp_path / "log.csv"
    write(log, {k: cols[k] for k in keep})
    return log, cols


def replay_json(runner, log, out, extra=(), exit_code=0):
    result = invoke(runner, ["replay", "--input", str(log), "--csv", str(out), "--json", *extra])
    assert result.exit_code == exit_code, result.output
    return json.loads(result.output)


@pytest.mark.parametrize("extra", [
    (),  # paper: current observer, drive-aware stop
    ("--seed", "7"),
    ("--set", "motion.target_deg=200", "--set", "motion.speed_dps=120"),
    ("--set", "controller.predictor=constant_speed", "--set", "observer.kind=tracking"),
    ("--set", "controller.predictor=constant_speed"),
])
def test_replay_of_a_run_log_matches_the_engine(runner, tmp_path, extra):
    log, cols = recorded_run(runner, tmp_path, extra)
    out = tmp_path / "replay.csv"
    s = replay_json(runner, log, out, extra)
    engine_command = float(cols["command_time_s"][0])
    simulated_rest = float(cols["angle_deg"][-1])
    assert s["status"] == "ok"
    assert abs(s["command_time_s"] - engine_command) <= SAMPLE_S
    if "controller.predictor=constant_speed" in extra:
        # The paper's constant-speed stop misses by its own model error (about 0.16° here: the
        # drive keeps ramping through τ_d); the replay predicts what the engine's stop predicted.
        assert s["rest_angle_deg"] == pytest.approx(float(cols["target_deg"][0]), abs=1e-9)
        assert abs(s["rest_angle_deg"] - simulated_rest) <= 0.3
    else:
        assert abs(s["rest_angle_deg"] - simulated_rest) <= 0.1
    # The comparison with the recorded stop is reported.
    assert s["recorded_command_time_s"] == pytest.approx(engine_command, abs=1e-12)
    assert abs(s["command_time_difference_samples"]) <= 1.0
    rep = read(out)
    assert list(rep)[:2] == ["time_s", "angle_meas_deg"]
    assert {"angle_est_deg", "speed_est_dps", "accel_est_dps2", "event_time_s", "fire_time_s",
            "rest_angle_deg"} <= set(rep)
    # θ̂ and ω̂ are the engine's own estimates (same observer on the same measured samples).
    est = np.array([float(v) for v in rep["angle_est_deg"]])
    assert np.max(np.abs(est - np.array([float(v) for v in cols["angle_est_deg"]]))) < 1e-6
    fire = [float(v) for v in rep["fire_time_s"] if v]
    assert fire and abs(fire[-1] - engine_command) <= SAMPLE_S


def test_replay_without_the_reference_rebuilds_the_drive_ramp(runner, tmp_path):
    log, cols = recorded_run(runner, tmp_path, keep=("time_s", "angle_meas_deg", "current_meas_a"))
    s = replay_json(runner, log, tmp_path / "replay.csv")
    assert abs(s["command_time_s"] - float(cols["command_time_s"][0])) <= SAMPLE_S
    assert abs(s["rest_angle_deg"] - float(cols["angle_deg"][-1])) <= 0.1
    assert "recorded_command_time_s" not in s  # no command column: nothing to compare


def test_replay_of_field_samples_goes_through_the_decoder(runner, tmp_path):
    log, cols = recorded_run(runner, tmp_path)
    theta = np.deg2rad([float(v) for v in cols["angle_meas_deg"]])
    cal = Calibration(offset_x=0.01, amplitude=0.5)
    field = tmp_path / "field.csv"
    write(field, {"time_s": cols["time_s"], "bx": [repr(0.01 + 0.5 * math.cos(a)) for a in theta],
                  "by": [repr(0.5 * math.sin(a)) for a in theta], "current_meas_a": cols["current_meas_a"],
                  "speed_ref_dps": cols["speed_ref_dps"]})
    cal_path = tmp_path / "cal.json"
    cal_path.write_text(cal.to_json())
    by_angle = replay_json(runner, log, tmp_path / "a.csv")
    by_field = replay_json(runner, field, tmp_path / "b.csv", ("--calibration", str(cal_path)))
    assert by_field["command_time_s"] == pytest.approx(by_angle["command_time_s"], abs=1e-9)
    assert by_field["rest_angle_deg"] == pytest.approx(by_angle["rest_angle_deg"], abs=1e-9)


def test_replay_csv_is_deterministic_and_plots(runner, tmp_path):
    log, _ = recorded_run(runner, tmp_path)
    a, b = tmp_path / "a.csv", tmp_path / "b.csv"
    replay_json(runner, log, a)
    replay_json(runner, log, b)
    assert a.read_bytes() == b.read_bytes()
    result = invoke(runner, ["plot", str(a)])
    assert result.exit_code == 0, result.output
    assert (tmp_path / "a.png").stat().st_size > 10_000


def test_a_nan_sample_faults_and_brakes(runner, tmp_path):
    log, cols = recorded_run(runner, tmp_path)
    data = read(log)
    data["angle_meas_deg"][300] = ""
    write(log, data)
    s = replay_json(runner, log, tmp_path / "r.csv", exit_code=3)  # a fault, as `run` says
    assert s["status"] != "ok"
    assert s["fault_time_s"] == pytest.approx(0.3, abs=1e-9)  # braked at the faulted sample
    assert s["command_time_s"] is None  # not a predicted command instant
    flags = read(tmp_path / "r.csv")["flags"]
    assert flags[300] != "0" and flags[299] == "0"


def bad(runner, tmp_path, args):
    out = tmp_path / "out.csv"
    result = runner.invoke(main, ["replay", *args, "--csv", str(out)])
    assert result.exit_code == 2, result.output
    lines = [line for line in result.output.splitlines() if line.strip()]
    assert len(lines) == 1 and lines[0].startswith("predstop: error:"), result.output
    assert not out.exists()
    return lines[0]


def test_bad_input_is_one_line_and_no_file(runner, tmp_path):
    log, cols = recorded_run(runner, tmp_path)
    assert "no such file" in bad(runner, tmp_path, ["--input", str(tmp_path / "none.csv")])
    data = read(log)
    no_current = tmp_path / "nocur.csv"
    write(no_current, {k: v for k, v in data.items() if k != "current_meas_a"})
    assert "current_meas_a" in bad(runner, tmp_path, ["--input", str(no_current)])
    uneven = dict(data)
    uneven["time_s"] = list(data["time_s"])
    uneven["time_s"][10] = "0.0105"
    path = tmp_path / "uneven.csv"
    write(path, uneven)
    assert "time_s" in bad(runner, tmp_path, ["--input", str(path)])
    text = dict(data)
    text["angle_meas_deg"] = list(data["angle_meas_deg"])
    text["angle_meas_deg"][4] = "abc"
    path = tmp_path / "text.csv"
    write(path, text)
    assert "row 6" in bad(runner, tmp_path, ["--input", str(path)])
    field = tmp_path / "field.csv"
    write(field, {"time_s": data["time_s"], "bx": data["angle_meas_deg"], "by": data["angle_meas_deg"],
                  "current_meas_a": data["current_meas_a"]})
    assert "--calibration" in bad(runner, tmp_path, ["--input", str(field)])
    assert "calibration" in bad(runner, tmp_path, ["--input", str(field), "--calibration", str(tmp_path / "no.json")])
    empty = tmp_path / "empty.csv"
    empty.write_text("time_s,angle_meas_deg,current_meas_a\n")
    assert "no data rows" in bad(runner, tmp_path, ["--input", str(empty)])
    assert "ramp" in bad(runner, tmp_path, ["--input", str(log), "--set", "controller.mode=ramp"])
