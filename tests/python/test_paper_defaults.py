"""The built-in `paper` scenario (TOML) and the C++ defaults (paper.hpp) describe the same drive."""

import math

import pytest

from predstop import _core
from predstop.experiments import build_config
from predstop.scenario import load_scenario


def _fields(obj):
    for name in dir(obj):
        if name.startswith("_"):
            continue
        value = getattr(obj, name)
        if isinstance(value, (bool, int, float)) and not callable(value):
            yield name, value


@pytest.mark.parametrize("section", ["plant", "drive", "sensor", "observer", "kalman", "predictive", "ramp", "simulation", "brake_monitor",
                                     "actuation_scatter"])
def test_paper_toml_equals_cpp_defaults(section):
    from_toml = getattr(build_config(load_scenario("paper"), "predictive", "ramp"), section)
    default = getattr(_core.ExperimentConfig(), section)
    compared = 0
    for name, value in _fields(default):
        if section == "simulation" and name == "duration_s":
            continue  # "auto" in the TOML (derived from the move; test_run_status checks it), 2 s in C++
        other = getattr(from_toml, name)
        assert other == pytest.approx(value, rel=1e-12, abs=1e-15), f"{section}.{name}: toml {other} vs C++ {value}"
        compared += 1
    assert compared >= 3


def test_observer_kind_matches():
    cfg = build_config(load_scenario("paper"), "predictive", "brake")
    assert cfg.observer_kind == _core.ExperimentConfig().observer_kind


def test_target_matches():
    cfg = build_config(load_scenario("paper"), "predictive", "brake")
    assert cfg.controller == _core.ControllerKind.PREDICTIVE
    assert build_config(load_scenario("paper"), "predictive", "ramp").controller == _core.ControllerKind.RAMP
    assert cfg.target_rad == pytest.approx(_core.ExperimentConfig().target_rad)
    assert math.degrees(cfg.target_rad) == pytest.approx(90.0)
