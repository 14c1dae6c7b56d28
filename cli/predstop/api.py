"""The front door of the Python API: the few calls a script wants, with typed results.

``import predstop`` re-exports them as ``predstop.load_scenario``, ``predstop.run``,
``predstop.compare`` and ``predstop.sweep``. Each takes a scenario (a loaded ``Scenario``, or the
name of a built-in or the path of a TOML file) plus ``section.key=value`` overrides and a seed,
exactly as the CLI's ``--scenario``, ``--set`` and ``--seed`` do, and returns the types of the
modules it wraps: ``RunResult`` (predstop.experiments) and ``SweepResult`` (predstop.sweep). Bad
input raises ``ScenarioError`` naming the key.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping, Sequence
from pathlib import Path
from typing import TYPE_CHECKING

from predstop import scenario as _scenario
from predstop.errors import ScenarioError
from predstop.scenario import CONTROLLERS, DEFAULT_SCENARIO, MODES, Scenario
from predstop.sweep import SweepResult, parse_vary, run_sweep

if TYPE_CHECKING:  # predstop.experiments is imported on the first run (it is most of the import time)
    from predstop.experiments import RunResult

#: What a scenario argument may be: a loaded Scenario, a built-in's name or a TOML file.
ScenarioLike = Scenario | str | Path

#: The controllers compare and sweep run when none are given (as the CLI's --controllers).
DEFAULT_CONTROLLERS: tuple[str, ...] = ("reactive", "predictive", "pid")


def load_scenario(source: str | Path = DEFAULT_SCENARIO, overrides: Iterable[str] = (),
                  seed: int | None = None) -> Scenario:
    """Load a scenario: a built-in (``"paper"``, ``"heavy"``, …) or a TOML file.

    Args:
        source: A built-in's name or the path of a TOML scenario file (which may ``extends``
            a built-in).
        overrides: ``"section.key=value"`` strings applied last, as ``--set`` does.
        seed: The noise seed (``simulation.seed``); None keeps the scenario's.

    Returns:
        The validated scenario: every key of the table has a value.

    Raises:
        ScenarioError: A key is unknown, has the wrong type or is out of range (``key`` names it).
    """
    return _scenario.load_scenario(str(source), overrides, seed)


def _scenario_of(scenario: ScenarioLike, overrides: Iterable[str], seed: int | None) -> Scenario:
    """A Scenario from a Scenario or a name/file, with the overrides and the seed applied."""
    overrides = tuple(overrides)
    if not isinstance(scenario, Scenario):
        return load_scenario(scenario, overrides, seed)
    if not overrides and seed is None:
        return scenario
    flat = dict(scenario.values)
    for text in overrides:
        path, value = _scenario.parse_override(text)
        flat[path] = value
    if seed is not None:
        flat["simulation.seed"] = seed
    return _scenario.validate(scenario.name, flat)


def _check_controllers(names: Iterable[str]) -> tuple[str, ...]:
    names = tuple(names)
    if not names:
        raise ScenarioError("controllers", "no controller given")
    for name in names:
        if name not in CONTROLLERS:
            raise ScenarioError("controllers", f"unknown controller {name!r} (choose from {', '.join(CONTROLLERS)})")
    return names


def _check_mode(mode: str | None) -> str | None:
    if mode is not None and mode not in MODES:
        raise ScenarioError("mode", f"unknown mode {mode!r} (choose from {', '.join(MODES)})")
    return mode


def run(scenario: ScenarioLike = DEFAULT_SCENARIO, controller: str | None = None,
        mode: str | None = None, *, overrides: Iterable[str] = (), seed: int | None = None) -> RunResult:
    """Run one closed-loop simulation, as ``predstop run`` does.

    Args:
        scenario: A Scenario, a built-in's name or a TOML file.
        controller: ``"reactive"``, ``"predictive"``, ``"pid"`` or ``"mpc"``; None: the
            scenario's ``controller.kind``.
        mode: The predictive stop's mode, ``"brake"``, ``"ramp"`` or ``"blend"``; None: the
            scenario's ``controller.mode``.
        overrides: ``"section.key=value"`` strings applied to the scenario.
        seed: The noise seed; None keeps the scenario's.

    Returns:
        The run: ``status`` (``stopped``, ``not_stopped``, ``fault:<reason>``, ``brake_fault``),
        ``metrics`` (overshoot, final error, settle, command and stop times), ``columns()``
        (the trajectory as numpy arrays, units in the names) and ``moves`` for a sequence.

    Raises:
        ScenarioError: A bad key, controller or mode (``key`` names it).
    """
    from predstop import experiments

    if controller is not None:
        _check_controllers((controller,))
    return experiments.run(_scenario_of(scenario, overrides, seed), controller, _check_mode(mode))


def compare(scenario: ScenarioLike = DEFAULT_SCENARIO,
            controllers: Sequence[str] = DEFAULT_CONTROLLERS, mode: str | None = None, *,
            overrides: Iterable[str] = (), seed: int | None = None) -> list[RunResult]:
    """Run each controller on the same scenario and seed, as ``predstop compare`` does.

    Args:
        scenario: A Scenario, a built-in's name or a TOML file.
        controllers: The controllers, in the order of the results.
        mode: The predictive stop's mode; None: the scenario's.
        overrides: ``"section.key=value"`` strings applied to the scenario.
        seed: The noise seed; None keeps the scenario's.

    Returns:
        One RunResult per controller, in the order given.

    Raises:
        ScenarioError: A bad key, controller or mode (``key`` names it).
    """
    from predstop import experiments

    names = _check_controllers(controllers)
    return experiments.compare(_scenario_of(scenario, overrides, seed), names, _check_mode(mode))


def sweep(scenario: ScenarioLike = DEFAULT_SCENARIO, runs: int = 100, jobs: int = 1,
          vary: Mapping[str, tuple[float, float]] | Iterable[str] = (),
          controllers: Sequence[str] = DEFAULT_CONTROLLERS, mode: str | None = None, *,
          overrides: Iterable[str] = (), seed: int | None = None, scheduler: str | None = None,
          keep_rows: bool = True) -> SweepResult:
    """Monte Carlo over seeds and drawn keys, as ``predstop sweep`` does.

    Each run draws its own seed (and each varied key uniformly in its range) from a stream keyed
    by the scenario's seed and the run index, so the rows do not depend on ``jobs``. With
    ``jobs > 1`` the runs go to worker processes started with ``spawn``: call it under
    ``if __name__ == "__main__":`` in a script.

    Args:
        scenario: A Scenario, a built-in's name or a TOML file.
        runs: Number of runs (1 to 10⁷).
        jobs: Worker processes (1: in this process).
        vary: Keys to draw per run: ``{"motion.speed_dps": (30.0, 400.0)}`` or
            ``["motion.speed_dps=30:400"]`` (as ``--vary``).
        controllers: The controllers, each run on every drawn case.
        mode: The predictive stop's mode; None: the scenario's.
        overrides: ``"section.key=value"`` strings applied to the scenario.
        seed: The seed of the sweep's stream; None keeps the scenario's.
        scheduler: The address of a Dask scheduler (``"tcp://HOST:8786"``) to run on instead of
            local processes (needs ``pip install 'predstop[distributed]'``).
        keep_rows: False keeps no rows (``rows`` is empty): memory stays bounded for any ``runs``.

    Returns:
        ``rows``: one dict per run and controller (metrics, ``status``, the drawn keys), in run
        order; ``summary``: per controller, p50/p95/p99 of |final error| and of the overshoot over
        the runs whose status is ``stopped``, and a count of each status.

    Raises:
        ScenarioError: A bad key, range, controller or mode; SweepCaseError (a ScenarioError)
            names the run and the key of an invalid drawn case.
    """
    names = _check_controllers(controllers)
    if isinstance(vary, Mapping):
        items = [f"{path}={float(lo)!r}:{float(hi)!r}" for path, (lo, hi) in vary.items()]
    else:
        items = list(vary)
    ranges = parse_vary(items)
    return run_sweep(_scenario_of(scenario, overrides, seed), runs, jobs, ranges, names,
                     _check_mode(mode), keep_rows=keep_rows, scheduler=scheduler)


__all__ = ["DEFAULT_CONTROLLERS", "Scenario", "ScenarioLike", "SweepResult", "compare", "load_scenario", "run",
           "sweep"]
