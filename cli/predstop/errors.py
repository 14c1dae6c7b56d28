"""Typed errors of the Python API. Each names the offending field, key or file."""

from predstop._core import ParameterError, SimulationError


class PredstopError(Exception):
    """Base class of predstop's own errors (other than ParameterError from the core)."""


class ScenarioError(PredstopError, ValueError):
    """A scenario key is unknown, has the wrong type, or is out of range."""

    def __init__(self, key: str, message: str) -> None:
        self.key = key
        self.reason = message
        super().__init__(f"{key}: {message}")

    def __reduce__(self):  # picklable across worker processes (a sweep under --jobs N)
        return (type(self), (self.key, self.reason))


class SweepCaseError(ScenarioError):
    """Run `run` of a sweep drew an invalid scenario; `key` names the scenario key."""

    def __init__(self, run: int, key: str, message: str) -> None:
        self.run = run
        super().__init__(key, message)
        self.args = (f"run {run}: {key}: {message}",)

    def __str__(self) -> str:
        return str(self.args[0])

    def __reduce__(self):
        return (type(self), (self.run, self.key, self.reason))


class MissingExtraError(PredstopError, ImportError):
    """An optional package is not installed; the message names the extra that provides it."""

    def __init__(self, package: str, extra: str, purpose: str) -> None:
        self.package, self.extra, self.purpose = package, extra, purpose
        super().__init__(f"{purpose} needs {package}, which is not installed: pip install 'predstop[{extra}]'")

    def __reduce__(self):
        return (type(self), (self.package, self.extra, self.purpose))


def require(module: str, extra: str, purpose: str):
    """Import and return optional `module`, or raise MissingExtraError naming `extra`."""
    import importlib

    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(module.split(".")[0], extra, purpose) from None


__all__ = ["MissingExtraError", "ParameterError", "PredstopError", "ScenarioError", "SimulationError",
           "SweepCaseError", "require"]
