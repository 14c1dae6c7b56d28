"""predstop: predictive angular stopping of small drives.

The compiled core (``predstop._core``) holds the controllers, the event-time estimator and the
plant simulator; this package adds scenarios, experiments, metrics, output and the CLI.

The front door (``predstop.api``)::

    import predstop
    scenario = predstop.load_scenario("paper", ["brake.dead_time_s=0.03"], seed=3)
    result = predstop.run(scenario, controller="predictive")          # a RunResult
    results = predstop.compare(scenario, ["reactive", "predictive"])  # [RunResult, …]
    summary = predstop.sweep(scenario, runs=20, controllers=["predictive"]).summary

``predstop.sweep`` is the function: the module of the same name is reached with
``from predstop.sweep import …``.
"""

from importlib.metadata import PackageNotFoundError, version as _dist_version

from predstop import _core
from predstop.errors import ParameterError, PredstopError, ScenarioError, SimulationError

try:
    __version__ = _dist_version("predstop")
except PackageNotFoundError:  # running from a build tree
    __version__ = _core.__version__

# After the submodules they import: the function `sweep` replaces the attribute that importing the
# module predstop.sweep set on this package.
from predstop.api import Scenario, SweepResult, compare, load_scenario, run, sweep  # noqa: E402


def __getattr__(name: str):
    if name == "RunResult":  # from predstop.experiments, imported on first use (as predstop.run does)
        from predstop.experiments import RunResult

        return RunResult
    raise AttributeError(f"module 'predstop' has no attribute {name!r}")

__all__ = [
    "ParameterError", "PredstopError", "RunResult", "Scenario", "ScenarioError", "SimulationError",
    "SweepResult", "__version__", "_core", "compare", "load_scenario", "run", "sweep",
]
