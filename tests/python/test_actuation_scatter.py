"""Per-stop actuation scatter from the scenario: the brake.* keys reach the engine, zero scatter
leaves `paper`'s CSV as it was, bad values are refused naming the key (Python and engine), each
move of a sequence gets its own draw with the configured σ, and the built-in `field` scenario."""

import hashlib
import math

import numpy as np
import pytest
from click.testing import CliRunner

from predstop import _core, engine_config, experiments
from predstop.cli import main
from predstop.errors import ScenarioError
from predstop.scenario import builtin_names, load_scenario

SCATTER_KEYS = ("brake.dead_time_std_s", "brake.lag_std_s", "brake.torque_std_pct", "brake.asymmetry_pct",
                "brake.thermal_capacity_j_per_k", "brake.thermal_time_s", "brake.torque_loss_pct_per_k")

# sha256 of `predstop run --csv` on `paper` (seed 1) without scatter: zero scatter must keep
# these bytes. A deliberate change of `paper`'s behaviour updates it (last: the current observer's
# input delayed by the angle's 0.1 ms latency; the battery's run_paper.csv; blend's: its trim
# engages only where it is expected to land closer than the brake alone; d̂ over 15 ms at 120 rad/s).
PAPER_CSV_SHA256 = "4690cadc7df044c61c60c1419f39959f0367266d99f3bc4121e7564947847347"
PAPER_BLEND_CSV_SHA256 = "c1f10a8a986edea2fa6bc736e63ebd8cc34a740510a617051e21ab0a08a97768"
# The same runs integrated as before the voltage response (a CVODE restart at each voltage step,
# rtol 1e-6): the bytes `paper` had then, kept by that setting.
RESTART_INTEGRATION = ["--set", "simulation.voltage_response=false", "--set", "simulation.rtol=1e-6"]
PAPER_RESTART_CSV_SHA256 = "c7dc9e8349015d55ba812a17b0e767b198d704173d7290bafe82359d7eaa743b"
PAPER_RESTART_BLEND_CSV_SHA256 = "2dbe10cffe65351c223b4693f35c66e5232012dab9f143a12766c1a7c42fdbcb"


def _csv_sha256(tmp_path, *args):
    path = tmp_path / "run.csv"
    result = CliRunner().invoke(main, ["run", "--csv", str(path), *args], catch_exceptions=False)
    assert result.exit_code == 0, result.output
    return hashlib.sha256(path.read_bytes()).hexdigest()


def test_zero_scatter_keeps_papers_csv_bytes(tmp_path):
    assert _csv_sha256(tmp_path) == PAPER_CSV_SHA256
    assert _csv_sha256(tmp_path, "--mode", "blend") == PAPER_BLEND_CSV_SHA256
    # ... and so do the keys set to zero explicitly, a lining that heats but loses no torque included.
    zeros = [f"--set={k}=0" for k in SCATTER_KEYS if k != "brake.thermal_time_s"]
    assert _csv_sha256(tmp_path, *zeros, "--set", "brake.thermal_capacity_j_per_k=0.001") == PAPER_CSV_SHA256
    # A scatter changes them (the test can tell).
    assert _csv_sha256(tmp_path, "--set", "brake.dead_time_std_s=5e-4") != PAPER_CSV_SHA256


def test_the_restart_integration_keeps_the_bytes_paper_had_before_the_voltage_response(tmp_path):
    assert _csv_sha256(tmp_path, *RESTART_INTEGRATION) == PAPER_RESTART_CSV_SHA256
    assert _csv_sha256(tmp_path, "--mode", "blend", *RESTART_INTEGRATION) == PAPER_RESTART_BLEND_CSV_SHA256


def test_the_keys_reach_the_engine_in_si_units():
    s = load_scenario("paper", ["brake.dead_time_std_s=5e-4", "brake.lag_std_s=1e-3", "brake.torque_std_pct=3",
                                "brake.asymmetry_pct=-5", "brake.thermal_capacity_j_per_k=2",
                                "brake.thermal_time_s=90", "brake.torque_loss_pct_per_k=0.1"])
    a = experiments.build_config(s, "predictive", "brake").actuation_scatter
    assert (a.dead_time_std_s, a.brake_lag_std_s) == (5e-4, 1e-3)
    assert a.brake_torque_std == pytest.approx(0.03) and a.brake_asymmetry == pytest.approx(-0.05)
    assert (a.thermal_capacity_j_per_k, a.thermal_time_s) == (2.0, 90.0)
    assert a.torque_per_kelvin == pytest.approx(1e-3)
    none = experiments.build_config(load_scenario("paper"), "predictive", "brake").actuation_scatter
    assert none.dead_time_std_s == none.brake_lag_std_s == none.brake_torque_std == none.brake_asymmetry == 0.0


@pytest.mark.parametrize("override, key", [
    ("brake.dead_time_std_s=-1e-3", "brake.dead_time_std_s"),   # negative σ
    ("brake.dead_time_std_s=0.03", "brake.dead_time_std_s"),    # σ larger than the mean 20 ms
    ("brake.lag_std_s=-1e-4", "brake.lag_std_s"),
    ("brake.lag_std_s=0.006", "brake.lag_std_s"),               # σ larger than the mean 5 ms
    ("brake.torque_std_pct=-1", "brake.torque_std_pct"),
    ("brake.torque_std_pct=150", "brake.torque_std_pct"),       # σ larger than the mean torque
    ("brake.asymmetry_pct=120", "brake.asymmetry_pct"),
    ("brake.thermal_capacity_j_per_k=-2", "brake.thermal_capacity_j_per_k"),
    ("brake.thermal_time_s=0", "brake.thermal_time_s"),
    ("brake.torque_loss_pct_per_k=-0.1", "brake.torque_loss_pct_per_k"),
])
def test_bad_values_are_refused_naming_the_key(override, key):
    with pytest.raises(ScenarioError, match=key.replace(".", r"\.")):
        load_scenario("paper", [override])
    result = CliRunner().invoke(main, ["run", "--set", override])
    assert result.exit_code == 2
    lines = result.output.strip().splitlines()
    assert len(lines) == 1 and key in lines[0], result.output


def test_the_engine_refuses_them_too_and_the_cli_names_the_scenario_key():
    cfg = _core.ExperimentConfig()
    cfg.actuation_scatter.dead_time_std_s = 2.0 * cfg.drive.dead_time_s
    with pytest.raises(_core.ParameterError, match=r"actuation_scatter\.dead_time_std_s"):
        _core.Experiment(cfg)
    cfg = _core.ExperimentConfig()
    cfg.actuation_scatter.brake_torque_std = -0.1
    try:
        _core.Experiment(cfg)
    except _core.ParameterError as exc:
        renamed = str(engine_config.scenario_error(exc))
    assert renamed.startswith("brake.torque_std_pct: ")


def test_each_move_gets_its_own_draw_with_the_configured_sigma():
    # 40 alternating moves: the recorded dead times scatter with σ 0.5 ms around 20 ms; the
    # tolerance is 4 standard errors of the estimate (σ/√n for the mean, σ·√((κ+2)/4n) for σ,
    # κ = −0.186 the truncated normal's excess kurtosis), the bound ±3σ holds.
    n, sigma = 40, 5e-4
    s = load_scenario("paper", [f"motion.moves={n}", f"brake.dead_time_std_s={sigma}", "brake.torque_std_pct=3",
                                "brake.asymmetry_pct=5", "controller.adaptation=off"])
    # Both directions alternating: 90°, 0°, 90°, …
    cfg = experiments.build_config(s, "predictive", "brake")
    seq = cfg.sequence
    seq.targets_rad = [(math.pi / 2 if m % 2 == 0 else 0.0) for m in range(n)]
    cfg.sequence = seq
    raw = _core.Experiment(cfg).run()
    moves = raw["moves"]
    assert len(moves) == n and all(m["at_rest"] for m in moves)
    dead = np.array([m["plant_dead_time_s"] for m in moves])
    se_mean, se_std = sigma / math.sqrt(n), sigma * math.sqrt((2.0 - 0.186) / (4 * n))
    assert abs(dead.mean() - 0.02) <= 4 * se_mean
    assert abs(dead.std(ddof=1) - sigma) <= 4 * se_std
    assert np.all(np.abs(dead - 0.02) <= 3 * sigma + 1e-15)
    assert len(set(dead)) == n  # a draw per stop, not per run
    # The torque: per stop around T_b·(1 ± 2.5 %) by direction.
    torque = np.array([m["plant_stop_brake_torque_nm"] for m in moves])
    up, down = torque[0::2] / 1.025, torque[1::2] / 0.975
    both = np.concatenate([up, down]) / 0.02
    assert abs(both.mean() - 1.0) <= 4 * 0.03 / math.sqrt(n)
    # The same seed gives the same draws.
    again = _core.Experiment(cfg).run()["moves"]
    assert [m["plant_dead_time_s"] for m in again] == list(dead)


def test_field_is_listed_shown_and_scatters():
    assert "field" in builtin_names()
    runner = CliRunner()
    listing = runner.invoke(main, ["scenarios"], catch_exceptions=False)
    assert listing.exit_code == 0 and "field" in listing.output
    shown = runner.invoke(main, ["scenario", "show", "field"], catch_exceptions=False)
    assert shown.exit_code == 0
    for line in ("dead_time_std_s = 0.0005", "torque_std_pct = 3.0", "asymmetry_pct = 5.0", 'model = "harmonic"',
                 'calibration = "fit"', "latency_s = 0.001", "current_offset_a = 0.01"):
        assert line in shown.output, line
    paper = runner.invoke(main, ["scenario", "show", "paper"], catch_exceptions=False).output
    assert "dead_time_std_s = 0.0" in paper and "torque_std_pct = 0.0" in paper
    result = experiments.run(load_scenario("field"), "predictive", "brake")
    assert result.status == "stopped"
    assert abs(result.metrics.final_error_deg) < 1.0
