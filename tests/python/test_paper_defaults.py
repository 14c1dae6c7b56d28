"""The key table (keys.py) and the engine: `paper` is the table's defaults, and those are the C++
defaults (paper.hpp) in every field of the engine configuration; every key reaches the engine."""

import math

import numpy as np
import pytest

from predstop import _core
from predstop.engine_config import DERIVED, ENGINE_KEYS, build_config
from predstop.keys import KEYS, SCHEMA, Choice
from predstop.scenario import load_scenario, validate

# The run length is "auto" in the table (derived from the move: test_run_status checks it) and 2 s in C++.
EXPECTED_DIFFERENCES = {"simulation.duration_s"}
# Keys the engine never sees: the run's choices (passed to build_config as arguments) and the Python
# MPC baseline's own settings.
PYTHON_ONLY = {"controller.kind", "controller.mode", "controller.mpc_horizon", "controller.mpc_step_s",
               "controller.mpc_torque_limit_nm"}
# Keys that act only in a setting other than paper's: the base overrides under which they are perturbed.
CONTEXT = {
    "motion.speed_random_min_dps": ["motion.moves=3", "motion.speed_random_max_dps=300", "motion.speed_random_min_dps=30"],
    "motion.speed_random_max_dps": ["motion.moves=3", "motion.speed_random_min_dps=30"],
    "motion.step_deg": ["motion.moves=3"],
    "magnet.model": [],
    **{f"magnet.{name}": ["magnet.model=magpylib"]
       for name in ("diameter_mm", "height_mm", "polarization_t", "air_gap_mm", "radial_offset_mm")},
}


def _is_enum(value) -> bool:
    return hasattr(type(value), "__members__")


def _leaves(obj, prefix=""):
    """Every leaf field of a bound engine struct, recursively: dotted path → value."""
    out = {}
    for name in dir(obj):
        if name.startswith("_"):
            continue
        value = getattr(obj, name)
        if callable(value) and not _is_enum(value):
            continue
        path = prefix + name
        if isinstance(value, (bool, int, float, str)) or _is_enum(value):
            out[path] = value
        elif isinstance(value, (list, tuple, np.ndarray)):
            out[path] = [float(x) for x in np.asarray(value).ravel()]
        else:
            out.update(_leaves(value, path + "."))
    return out


def _same(a, b) -> bool:
    if isinstance(a, list):
        return len(a) == len(b) and all(_same(x, y) for x, y in zip(a, b))
    if isinstance(a, float) or isinstance(b, float):
        return a == pytest.approx(b, rel=1e-12, abs=1e-15) or (math.isnan(a) and math.isnan(b))
    return a == b


def test_every_engine_field_of_paper_equals_the_cpp_default():
    built = _leaves(build_config(load_scenario("paper"), "predictive", "brake"))
    default = _leaves(_core.ExperimentConfig())
    assert built.keys() == default.keys()
    assert len(default) > 200  # the walk reaches into every nested struct
    wrong = [f"{p}: table {built[p]!r} vs C++ {default[p]!r}" for p in default
             if p not in EXPECTED_DIFFERENCES and not _same(built[p], default[p])]
    assert not wrong, "\n".join(wrong)


def test_every_engine_path_of_the_table_names_a_field():
    fields = _leaves(_core.ExperimentConfig())
    for key in SCHEMA:
        for path in key.engine:
            assert path in fields, f"{key.path}: no engine field {path}"
    for rule in DERIVED:
        assert rule.engine in fields, f"derived: no engine field {rule.engine}"
        assert rule.blame in KEYS
    assert set(ENGINE_KEYS.values()) <= set(KEYS)


def test_every_default_passes_its_own_check():
    for key in SCHEMA:
        assert key.check(key.default) == key.default, key.path
        if isinstance(key.si, Choice):
            assert {name for name, _ in key.si.members} == set(key.choices), key.path


def _other_values(key):
    """Candidate values different from the default, valid for the key itself."""
    if key.choices is not None:
        return [c for c in key.choices if c != key.default]
    if key.kind is bool:
        return [not key.default]
    base = 1.0 if key.default in (0, 0.0, "auto") else key.default
    raw = [base * 1.25, base * 0.8, base + 1, base - 1, 0.5, 2, 1e-3, -1e-3, base * 100]
    out = []
    for value in raw:
        value = int(round(value)) if key.kind is int else float(value)
        try:
            if key.check(value) != key.default:
                out.append(value)
        except ValueError:
            pass
    return out


@pytest.mark.parametrize("path", [k.path for k in SCHEMA if k.path not in PYTHON_ONLY])
def test_every_key_reaches_the_engine(path):
    key = KEYS[path]
    base = load_scenario("paper", CONTEXT.get(path, []))
    before = _leaves(build_config(base, "predictive", "brake"))
    for value in _other_values(key):
        try:
            changed = validate("perturbed", {**base.values, path: value})
        except ValueError:
            continue
        after = _leaves(build_config(changed, "predictive", "brake"))
        assert any(not _same(after[p], before[p]) for p in before), f"{path} = {value!r} changes no engine field"
        return
    pytest.fail(f"{path}: no valid other value to try")
