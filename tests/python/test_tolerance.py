"""controller.tolerance_deg, mode auto and drive.can_trim (landing.py, Experiment::choose_landing):
per move the fastest landing whose predicted 99 % band fits; the verdict tolerance_met; the
warning when nothing can fit; cycle_time_s in every result."""

from __future__ import annotations

import csv
import json

import pytest
from click.testing import CliRunner

import predstop
from predstop import api
from predstop.cli import main
from predstop.landing import Z

# `field` at 400 °/s: the brake alone's 99 % band (±2.576σ) is ≈ 0.5° (dead-time σ 0.5 ms × 400 °/s
# alone is 0.2° at 1σ); at 30 °/s it is a few hundredths of a degree
FAST = ["motion.speed_dps=400", "motion.target_deg=360"]
SLOW = ["motion.speed_dps=30", "motion.target_deg=30"]


def _run(overrides, mode="auto"):
    return api.run("field", mode=mode, overrides=overrides).summary()


def test_auto_takes_the_brake_alone_where_its_band_fits_and_the_trim_where_not():
    fast = _run(FAST + ["controller.tolerance_deg=0.1"])
    slow = _run(SLOW + ["controller.tolerance_deg=0.3"])
    assert fast["landing"] == "blend" and "exceeds ±0.1°" in fast["landing_reason"]
    assert fast["predicted_error_std_deg"] is None  # the trim's landing: no band of the stop's
    assert slow["landing"] == "brake" and "fits ±0.3°" in slow["landing_reason"]
    assert Z * slow["predicted_error_std_deg"] <= 0.3
    for r in (fast, slow):
        assert r["status"] == "stopped"
        assert r["tolerance_met"] is (abs(r["final_error_deg"]) <= float(r["landing_reason"].split("±")[-1].split("°")[0]))


def test_the_choice_follows_the_band_against_the_tolerance():
    # the same move: a tolerance above the brake's band keeps the brake, one below it trims
    brake = api.run("field", mode="brake", overrides=FAST).to_json()
    band99 = Z * brake["predicted_error_std_deg"]
    loose = _run(FAST + [f"controller.tolerance_deg={1.05 * band99}"])
    tight = _run(FAST + [f"controller.tolerance_deg={0.95 * band99}"])
    assert loose["landing"] == "brake"
    assert tight["landing"] == "blend"
    # the brake landing is the brake mode's, to the byte of its final error
    assert loose["final_error_deg"] == brake["final_error_deg"]


def test_a_drive_that_cannot_trim_creeps_and_says_when_it_does_not_fit():
    r = CliRunner().invoke(
        main, ["run", "--scenario", "field", "--mode", "auto", "--json", "--set", "drive.can_trim=false",
               "--set", "controller.tolerance_deg=0.001", *sum((["--set", o] for o in FAST), [])])
    assert r.exit_code == 0, r.output + r.stderr
    out = json.loads(r.stdout)
    assert out["landing"] == "creep" and out["creep_speed_dps"] > 0.0  # the slowest creep: best effort
    assert out["tolerance_met"] is False
    assert out["landing_reason"].endswith("best effort")
    warning = [line for line in r.stderr.splitlines() if line.startswith("warning:")]
    assert len(warning) == 1 and "controller.tolerance_deg" in warning[0]


def test_a_tolerance_below_the_sensor_floor_warns_once_for_a_sequence_and_runs():
    r = CliRunner().invoke(
        main, ["run", "--mode", "auto", "--json", "--set", "controller.tolerance_deg=0.0001",
               "--set", "motion.moves=3"])
    assert r.exit_code == 0, r.output + r.stderr
    out = json.loads(r.stdout)
    assert [m["tolerance_met"] for m in out["moves"]] == [False, False, False]
    assert out["tolerance_met"] is False
    assert sum(line.startswith("warning:") for line in r.stderr.splitlines()) == 1


def test_without_a_tolerance_nothing_is_judged_and_brake_mode_reports_its_landing():
    r = api.run("paper").to_json()
    assert r["landing"] == "brake" and r["landing_reason"] == "mode brake"
    assert r["tolerance_met"] is None
    pid = api.run("paper", controller="pid").summary()
    assert pid["landing"] is None and pid["landing_reason"] is None


def test_a_tolerance_in_brake_mode_judges_the_move():
    r = api.run("paper", overrides=["controller.tolerance_deg=0.5"]).summary()
    assert r["landing"] == "brake" and r["tolerance_met"] is True
    tight = api.run("paper", overrides=["controller.tolerance_deg=0.0001"]).summary()
    assert tight["tolerance_met"] is False


def test_cycle_time_in_every_result_for_every_controller():
    for controller in ("predictive", "reactive", "pid"):
        s = api.run("paper", controller=controller).summary()
        assert 0.0 < s["cycle_time_s"] < 5.0, controller
    s = api.run("paper").summary()
    # the engine's final rest (|ω| <= 0.057 °/s) comes at or after the metric's
    # stop time (|ω| < 1 °/s), within the last few creeping hundredths of a second
    assert s["stop_time_s"] <= s["cycle_time_s"] < s["stop_time_s"] + 0.05
    moves = api.run("paper", overrides=["motion.moves=2"]).to_json()["moves"]
    assert all(m["cycle_time_s"] == m["stop_time_s"] for m in moves)


@pytest.mark.parametrize("args,key", [
    (["--mode", "auto"], "controller.tolerance_deg"),  # auto needs a tolerance
    (["--mode", "blend", "--set", "drive.can_trim=false"], "drive.can_trim"),
    (["--set", "controller.tolerance_deg=-0.1"], "controller.tolerance_deg"),
])
def test_bad_landing_settings_are_one_line_exit_2(args, key):
    r = CliRunner().invoke(main, ["run", *args])
    assert r.exit_code == 2
    lines = [line for line in r.stderr.splitlines() if line.strip()]
    assert len(lines) == 1 and key in lines[0], r.stderr


def test_the_api_raises_a_typed_error_naming_the_key():
    with pytest.raises(predstop.ParameterError, match=r"controller\.tolerance_deg"):
        api.run("paper", mode="auto")


def test_without_the_trim_auto_creeps_at_the_speed_the_tolerance_allows():
    # field at 400 °/s: the brake alone's band does not fit ±0.1°; the creep's speed is the highest
    # whose band does, and the band predicted at the command (from the creep) fits
    r = _run(FAST + ["controller.tolerance_deg=0.1", "drive.can_trim=false"])
    assert r["landing"] == "creep" and 5.0 < r["creep_speed_dps"] < 400.0
    assert r["creep_settled"] is True
    assert Z * r["predicted_error_std_deg"] <= 0.1 * 1.02  # the command's band, at the settled creep
    assert r["status"] == "stopped"
    # a looser tolerance creeps faster; one the brake alone fits does not creep
    loose = _run(FAST + ["controller.tolerance_deg=0.3", "drive.can_trim=false"])
    assert loose["creep_speed_dps"] > r["creep_speed_dps"]
    none = _run(SLOW + ["controller.tolerance_deg=0.3", "drive.can_trim=false"])
    assert none["landing"] == "brake" and none["creep_speed_dps"] == 0.0


def test_the_creep_chosen_falls_as_the_believed_scatter_grows():
    speeds = [_run(FAST + ["controller.tolerance_deg=0.1", "drive.can_trim=false",
                           f"controller.model_dead_time_std_s={sigma}"])["creep_speed_dps"]
              for sigma in (2e-4, 5e-4, 1e-3)]
    assert speeds[0] > speeds[1] > speeds[2] > 0.0


def test_the_creep_chosen_falls_as_the_learned_scatter_grows():
    # the same believed scatter; plants whose dead time scatters more: once a direction has
    # learned from 5 stops (moves 6 on), its learned spread sets the creep
    def creeps(dead_time_std_s):
        r = api.run("field", mode="auto", overrides=[
            "motion.speed_dps=400", "motion.target_deg=90", "motion.step_deg=90", "motion.moves=10",
            "controller.adaptation=on", "drive.can_trim=false", "controller.tolerance_deg=0.1",
            f"brake.dead_time_std_s={dead_time_std_s}"]).to_json()
        assert r["status"] == "stopped"
        return [m["creep_speed_dps"] for m in r["moves"]]

    # (1.5 ms against 0.2 ms overlapped from move 6 on once the creep plan knew the speed loop's
    # windup: 46.3–49.1 against 46.5–47.5 °/s; five stops learn a spread that noisily, so the
    # moves after the first learned one are compared on average: 3 ms against 0.2 ms gives
    # 44.5 against 47.2 °/s over moves 7–10, and the scattered plant's creep keeps falling)
    quiet, scattered = creeps(2e-4), creeps(3e-3)
    assert quiet[:5] == pytest.approx(scattered[:5], rel=0.02)  # the believed scatter alone
    assert sum(scattered[6:]) / 4 < sum(quiet[6:]) / 4 - 1.0
    assert scattered[-1] < scattered[5]


def test_a_landing_reason_with_a_comma_keeps_the_sweep_csv_aligned(tmp_path):
    # "no trim: creep at …°/s, where the brake's 99 % band …": one quoted cell, not two
    out = tmp_path / "rows.csv"
    result = CliRunner().invoke(main, [
        "sweep", "--scenario", "field", "--runs", "2", "--jobs", "1", "--controllers", "predictive",
        "--mode", "auto", "--set", "controller.tolerance_deg=0.1", "--set", "drive.can_trim=false",
        "--set", "motion.speed_dps=200", "--set", "motion.target_deg=180", "--csv", str(out)])
    assert result.exit_code == 0, result.output
    with out.open(newline="") as f:
        rows = list(csv.reader(f))
    header = rows[0]
    assert all(len(r) == len(header) for r in rows[1:])
    reasons = [dict(zip(header, r))["landing_reason"] for r in rows[1:]]
    assert any("," in reason for reason in reasons), reasons


def test_auto_creeps_where_the_trims_own_band_does_not_fit():
    # `field` at 250 Hz: the trim's own 99 % band (its last decision's noise, 4 samples before
    # rest) is ≈ 0.25°, at 1 kHz ≈ 0.07°; with ±0.1° asked, 250 Hz creeps although it could trim
    move = ["motion.speed_dps=300", "motion.target_deg=200", "controller.tolerance_deg=0.1"]
    fast = api.run("field", mode="auto", overrides=move).summary()
    slow = api.run("field", mode="auto", overrides=move + ["simulation.sample_rate_hz=250"]).summary()
    assert fast["landing"] == "blend" and "its 99 % band ±0.0" in fast["landing_reason"]
    assert slow["landing"] == "creep" and slow["creep_speed_dps"] > 0.0
    assert slow["landing_reason"].startswith("the trim's 99 % band ±0.2")
    assert slow["status"] == "stopped" and slow["creep_settled"] is True
    assert abs(slow["final_error_deg"]) <= 0.1
    # mode blend keeps the trim at 250 Hz, and then says its band does not fit
    blend = api.run("field", mode="blend", overrides=move + ["simulation.sample_rate_hz=250"]).summary()
    assert blend["landing"] == "blend" and blend["tolerance_met"] is False
    assert "not predicted to fit" in blend["landing_reason"]


def test_the_drives_current_calibration_takes_the_offset_out_of_its_reading():
    # `field`'s current sensor reads 0.01 A with no current; the drive averages it out at power-on
    # (sensor.current_calibration_s = 0.1) and keeps refining it while the bridge is off
    means = {}
    for seconds in (0.0, 0.1):
        c = api.run("field", overrides=[f"sensor.current_calibration_s={seconds}"]).columns()
        off = abs(c["current_a"]) < 1e-6  # the bridge off: the winding current has decayed
        assert off.sum() > 100
        means[seconds] = float(c["current_meas_a"][off].mean())
    assert abs(means[0.0] - 0.01) < 0.003
    assert abs(means[0.1]) < 0.003
