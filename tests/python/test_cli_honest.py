"""Issue 31, "honest to the end": a move that never reached its target is not `stopped` (a
following error, exit 3, for every controller), a replay that faulted predicts nothing and exits
3, and hostile inputs (a malformed scheduler address, a duplicated log column, an absurd sample
rate, a log stamped in full doubles at 10⁷ s) get one line naming the right thing, or are read."""

import csv
import json
import math
import subprocess
import sys
import time
from pathlib import Path

import pytest
from click.testing import CliRunner
from cli_errors import one_line_error

from predstop import experiments, reach
from predstop.cli import main
from predstop.scenario import load_scenario

EXE = str(Path(sys.executable).with_name("predstop"))


# --- rows 1–2: a move that did not reach its target ------------------------------------------

@pytest.mark.parametrize(("controller", "mode", "sets"), [
    ("predictive", "brake", ["plant.inertia_kgm2=1e6"]),  # the shaft never leaves 0°
    ("predictive", "brake", ["plant.coulomb_torque_nm=0.5", "plant.static_torque_nm=0.5"]),
    ("predictive", "blend", ["plant.coulomb_torque_nm=0.5", "plant.static_torque_nm=0.5"]),
    ("pid", "brake", ["plant.coulomb_torque_nm=0.5", "plant.static_torque_nm=0.5"]),
    ("reactive", "brake", ["plant.coulomb_torque_nm=0.5", "plant.static_torque_nm=0.5"]),
])
def test_a_stalled_move_is_a_following_error_and_exits_3(runner, controller, mode, sets):
    args = ["run", "--controller", controller, "--mode", mode, "--json"]
    for s in sets:
        args += ["--set", s]
    result = runner.invoke(main, args)
    assert result.exit_code == 3, result.output
    out = json.loads(result.output)
    assert out["status"] == "following_error"
    assert out["at_rest"] is True
    assert abs(out["final_error_deg"]) > 80.0  # it rests short of the 90° target
    short, past = out["target_band_deg"]
    assert 0.0 < short <= 45.0 and past > 0.0


def test_a_reactive_stop_that_cannot_hold_the_inertia_is_a_following_error(runner):
    # The brake cannot stop 1e3 kg·m² near the target: at rest 355° past it after 242 s.
    result = runner.invoke(main, ["run", "--controller", "reactive", "--set", "plant.inertia_kgm2=1e3", "--json"])
    assert result.exit_code == 3, result.output
    out = json.loads(result.output)
    assert out["status"] == "following_error"
    assert out["final_error_deg"] > out["target_band_deg"][1]


def test_paper_stops_stay_stopped_within_their_band(runner):
    result = runner.invoke(main, ["compare", "--json"])
    assert result.exit_code == 0, result.output
    for row in json.loads(result.output)["results"]:
        assert row["status"] == "stopped", row
        short, past = row["target_band_deg"]
        assert -short < row["final_error_deg"] < past
        assert row["overshoot_deg"] < past


def test_the_band_is_derived_from_the_move():
    s = load_scenario("paper")
    w = math.radians(s["motion.speed_dps"])
    # d_stop = ω(τ_d + τ_b + Ts) + ω²/(2a) with the belief: 2.4·0.026 + 2.4²/88 rad ≈ 7.33°.
    d = reach.stop_distance_rad(s, w)
    assert math.degrees(d) == pytest.approx(math.degrees(2.4 * 0.026 + 2.4**2 / 88.0), rel=1e-3)
    short, past = reach.target_band_rad(s, w, math.radians(90.0))
    assert past == pytest.approx(3.0 * d) and short == pytest.approx(3.0 * d)
    short5, _ = reach.target_band_rad(s, w, math.radians(5.0))  # a short move: half of it
    assert short5 == pytest.approx(math.radians(2.5))
    band = (short, past)
    assert reach.reached(math.radians(7.3), +1.0, band) and reach.reached(math.radians(-7.3), -1.0, band)
    assert not reach.reached(math.radians(-88.8), +1.0, band)  # stalled at 0° on a 90° move
    assert not reach.reached(math.radians(-30.0), -1.0, band)  # 30° past a move in −θ
    assert not reach.reached(math.radians(30.0), -1.0, band)  # 30° short of a move in −θ


def test_a_sequence_names_the_move_that_stalled():
    s = load_scenario("paper", ["motion.moves=2", "plant.inertia_kgm2=1e6"])
    result = experiments.run(s, "predictive", "brake")
    assert result.status == "following_error"
    assert result.to_json()["following_error_moves"]


# --- row 3: a malformed scheduler address -----------------------------------------------------

@pytest.mark.parametrize("address", ["notanaddress", "tcp://", "tcp://[::1", "tcp://host:99999"])
def test_a_malformed_scheduler_address_is_one_line_at_once(address):
    pytest.importorskip("distributed")
    started = time.monotonic()
    proc = subprocess.run([EXE, "sweep", "--runs", "2", "--scheduler", address], capture_output=True, text=True,
                          check=False, timeout=120)
    elapsed = time.monotonic() - started
    assert proc.returncode == 2, proc.stderr
    lines = [line for line in (proc.stdout + proc.stderr).splitlines() if line.strip()]
    assert len(lines) == 1, proc.stdout + proc.stderr
    assert address in lines[0] and "not an address" in lines[0]
    assert elapsed < 8.0, elapsed  # no connect timeout for an address that cannot be dialled


# --- row 4: a duplicated column ---------------------------------------------------------------

def test_identify_names_a_duplicated_column(runner, tmp_path):
    log = tmp_path / "f.csv"
    rows = [[f"{k * 1e-3:.3f}", f"{k * 0.1:.3f}", f"{k * 0.1:.3f}", "1"] for k in range(876)]
    with log.open("w", newline="") as handle:
        w = csv.writer(handle)
        w.writerow(["time_s", "angle_meas_deg", "angle_meas_deg", "command"])
        w.writerows(rows)
    line = one_line_error(runner.invoke(main, ["identify", "--input", str(log), "--output", str(tmp_path / "o.toml")]),
                          str(log), "angle_meas_deg", "twice")
    assert "broadcast" not in line


# --- row 5: sample_rate_hz = 1e9 --------------------------------------------------------------

def test_an_absurd_sample_rate_names_its_key_and_bound(runner):
    line = one_line_error(runner.invoke(main, ["run", "--set", "simulation.sample_rate_hz=1e9"]),
                          "simulation.sample_rate_hz", "< 1e+07 Hz", "controller.prediction_horizon_s = 0.1 s")
    assert "drive_model" not in line
    # Counted as the core counts τ/Ts: 1e7 Hz is one sample too many, just below it is not.
    one_line_error(runner.invoke(main, ["run", "--set", "simulation.sample_rate_hz=1e7"]), "simulation.sample_rate_hz")
    load_scenario("paper", ["simulation.sample_rate_hz=9.9e6"])
    # The bound is the drive predictor's: the constant-speed one has none.
    load_scenario("paper", ["simulation.sample_rate_hz=1e9", "controller.predictor=constant_speed"])


# --- rows 6–7: replay of a log with a hole, and of one stamped at 1e7 s -----------------------

@pytest.fixture(scope="module")
def paper_log(tmp_path_factory):
    path = tmp_path_factory.mktemp("log") / "paper.csv"
    result = CliRunner().invoke(main, ["run", "--csv", str(path)])
    assert result.exit_code == 0, result.output
    with path.open(newline="") as handle:
        rows = list(csv.reader(handle))
    return rows


def _write(path, rows):
    with path.open("w", newline="") as handle:
        csv.writer(handle).writerows(rows)
    return path


@pytest.mark.parametrize("cell", ["", "nan"])
def test_replay_of_a_log_with_a_hole_exits_3_and_predicts_nothing(runner, tmp_path, paper_log, cell):
    header, rows = paper_log[0], [list(r) for r in paper_log[1:]]
    rows[300][header.index("angle_meas_deg")] = cell  # t = 0.300 s, before the stop
    log = _write(tmp_path / "hole.csv", [header, *rows])
    result = runner.invoke(main, ["replay", "--input", str(log), "--csv", str(tmp_path / "r.csv")])
    assert result.exit_code == 3, result.output
    assert "predicted command instant" not in result.output
    assert "fault" in result.output and "0.300000" in result.output
    as_json = runner.invoke(main, ["replay", "--input", str(log), "--csv", str(tmp_path / "r.csv"), "--json"])
    assert as_json.exit_code == 3
    out = json.loads(as_json.output)
    assert out["command_time_s"] is None and out["rest_angle_deg"] is None
    assert out["fault_time_s"] == pytest.approx(0.3)
    with (tmp_path / "r.csv").open(newline="") as handle:
        replayed = list(csv.DictReader(handle))
    assert all(r["rest_angle_deg"] == "" for r in replayed[300:])  # no placeholder as a prediction


def test_replay_reads_a_log_stamped_at_1e7_s_in_full_doubles(runner, tmp_path, paper_log):
    header, rows = paper_log[0], [list(r) for r in paper_log[1:]]
    base = _write(tmp_path / "base.csv", [header, *rows])
    k = header.index("time_s")
    c = header.index("command_time_s")
    shifted = []
    for r in rows:
        r = list(r)
        r[k] = repr(float(r[k]) + 1e7)
        if r[c]:
            r[c] = repr(float(r[c]) + 1e7)
        shifted.append(r)
    log = _write(tmp_path / "late.csv", [header, *shifted])
    ref = runner.invoke(main, ["replay", "--input", str(base), "--csv", str(tmp_path / "a.csv"), "--json"])
    late = runner.invoke(main, ["replay", "--input", str(log), "--csv", str(tmp_path / "b.csv"), "--json"])
    assert ref.exit_code == 0, ref.output
    assert late.exit_code == 0, late.output
    a, b = json.loads(ref.output), json.loads(late.output)
    assert b["sample_period_s"] == pytest.approx(a["sample_period_s"], rel=1e-5)
    assert b["command_time_s"] - 1e7 == pytest.approx(a["command_time_s"], abs=1e-5)
    assert b["rest_angle_deg"] == pytest.approx(a["rest_angle_deg"], abs=0.05)


def test_replay_still_refuses_a_log_that_is_not_evenly_spaced(runner, tmp_path, paper_log):
    header, rows = paper_log[0], [list(r) for r in paper_log[1:]]
    k = header.index("time_s")
    rows[10][k] = repr(float(rows[10][k]) + 2e-7)  # 0.2 ‰ of Ts off
    log = _write(tmp_path / "uneven.csv", [header, *rows])
    one_line_error(runner.invoke(main, ["replay", "--input", str(log), "--csv", str(tmp_path / "c.csv")]),
                   "not evenly spaced")
