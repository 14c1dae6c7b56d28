"""The sweep's fast path (no varied keys: the case is not validated again and each controller's
engine configuration is built once, only its seed changed per run) gives the rows of the plain
path (draw_case + experiments.run) exactly."""

from predstop import experiments
from predstop.sweep import _run_chunk, draw_case
from predstop.scenario import load_scenario


def test_fast_path_rows_equal_the_plain_runs():
    scenario = load_scenario("paper")
    controllers = ("predictive", "reactive")
    fast = _run_chunk((scenario, 3, 7, {}, controllers, None))
    plain = []
    for index in range(3, 7):
        case, _ = draw_case(scenario, index, {})
        for name in controllers:
            row = {"run": index, "seed": case["simulation.seed"], "controller": name}
            row.update(experiments.run(case, controller=name).summary())
            plain.append(row)
    assert fast == plain
    assert len({r["seed"] for r in fast}) == 4  # every run has its own seed
