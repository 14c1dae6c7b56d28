"""The per-stop confidence band predicted_error_std_deg: in every result, null where the controller
makes no prediction, zero scatter believed on `paper`, and calibrated on `field` (the full check over
>= 1000 stops is bench/band_calibration.py; this one is a fast sample of it)."""

from __future__ import annotations

import math

import pytest

import predstop
from predstop import api

Z99 = 2.576


def binomial_tail(n: int, p: float, k: int) -> float:
    """P(X > k) for X ~ Binomial(n, p)."""
    return 1.0 - sum(math.comb(n, i) * p**i * (1 - p) ** (n - i) for i in range(k + 1))


def test_band_in_every_result_and_null_without_a_prediction():
    results = api.compare("field", controllers=["reactive", "predictive", "pid"])
    by_name = {r.controller: r.summary() for r in results}
    assert by_name["reactive"]["predicted_error_std_deg"] is None
    assert by_name["pid"]["predicted_error_std_deg"] is None
    band = by_name["predictive"]["predicted_error_std_deg"]
    assert band is not None and band > 0.0
    keys = list(by_name["predictive"])
    assert keys.index("predicted_error_std_deg") == keys.index("final_error_deg") + 1
    ramp = api.run("field", mode="ramp").summary()
    assert ramp["predicted_error_std_deg"] is None
    moves = api.run("field", overrides=["motion.moves=2"]).to_json()["moves"]
    assert all(m["predicted_error_std_deg"] > 0.0 for m in moves)


def test_paper_believes_no_scatter_and_its_band_is_the_estimate_alone():
    # paper's brake repeats itself: the band is the observer's share, a few thousandths of a degree
    paper = api.run("paper").summary()["predicted_error_std_deg"]
    scattered = api.run("paper", overrides=["controller.model_dead_time_std_s=1e-3"]).summary()
    assert 0.0 < paper < 0.02
    # 1 ms of dead-time spread at the paper's 143 °/s alone is 0.143°
    assert scattered["predicted_error_std_deg"] == pytest.approx(math.hypot(paper, 0.1432), rel=0.05)


@pytest.mark.parametrize("key,value", [("controller.model_dead_time_std_s", -1e-3),
                                       ("controller.model_dead_time_std_s", 0.025),
                                       ("controller.model_brake_torque_std_pct", 150.0),
                                       ("controller.model_brake_lag_std_s", 0.006)])
def test_bad_scatter_belief_names_its_key(key, value):
    with pytest.raises((predstop.ScenarioError, predstop.ParameterError), match=key.replace(".", r"\.")):
        api.run("paper", overrides=[f"{key}={value}"])


def test_band_is_calibrated_on_field():
    """About 100 stops of the envelope (both directions, brake mode). A calibrated band leaves
    1 % of the stops outside ±2.576σ; the test fails when more are outside than a 1 % rate gives
    with probability 1e-3 at this sample size, or when the band is so wide that the rms of
    error/σ falls below 1 by 6σ of its sampling spread (√(1/2n) on the rms of n unit normals)."""
    rows = []
    for speeds, targets, seed in (("30:400", "20:200", 1), ("-400:-30", "-200:-20", 2)):
        result = api.sweep("field", runs=50, jobs=1, controllers=["predictive"], mode="brake", seed=seed,
                           vary=[f"motion.speed_dps={speeds}", f"motion.target_deg={targets}"])
        rows += [r for r in result.rows if r["status"] == "stopped"]
    n = len(rows)
    assert n >= 95
    outside = sum(abs(r["final_error_deg"]) > Z99 * r["predicted_error_std_deg"] for r in rows)
    allowed = next(k for k in range(n) if binomial_tail(n, 0.01, k) < 1e-3)
    assert outside <= allowed, f"{outside} of {n} stops outside ±2.576σ (at most {allowed})"
    rms_z = math.sqrt(sum((r["final_error_deg"] / r["predicted_error_std_deg"]) ** 2 for r in rows) / n)
    assert rms_z >= 1.0 - 6.0 * math.sqrt(1.0 / (2 * n)), f"rms error/σ {rms_z:.2f}: the band is too wide"
