"""Monte Carlo sweeps: many seeded runs, optionally drawing scenario keys from ranges, in parallel
worker processes. Results are ordered by run index, so the same seed gives the same rows for any
number of jobs. Tasks are streamed to the workers with a bounded amount of work in flight, rows are
handed to the caller as they arrive (e.g. written to CSV) and the summary is accumulated, so the
memory of a sweep does not grow with its rows (only with the stopped runs' two metrics, 16 bytes
each)."""

from __future__ import annotations

import math
import multiprocessing
from array import array
from collections import Counter, deque
from collections.abc import Callable, Iterable, Iterator, Mapping, Sequence
from concurrent.futures import Future, ProcessPoolExecutor
from concurrent.futures.process import BrokenProcessPool
from dataclasses import dataclass
from typing import Any

import numpy as np

from predstop import _core
from predstop.errors import PredstopError, ScenarioError, SweepCaseError
from predstop.scenario import KEYS, Scenario, validate

PERCENTILES = (50, 95, 99)
MAX_RUNS = 10_000_000  # --runs above this is refused (a sweep that could never finish)
MAX_JOBS = 64  # worker processes
UPFRONT_RUNS = 10_000  # drawn cases validated before any work starts (~1 s); later ones before submission
CHUNK_RUNS = 32  # most runs per task sent to a worker
IN_FLIGHT_PER_JOB = 4  # tasks queued or running per worker
STOPPED = "stopped"


@dataclass(frozen=True)
class SweepResult:
    """A sweep's rows (one dict per run and controller, in run order; empty with keep_rows=False)
    and its summary (one dict per controller: runs, stopped, excluded, statuses, p50/p95/p99 of
    |final error| and of the overshoot over the stopped runs, means)."""

    rows: list[dict[str, Any]]  # one per (run, controller)
    summary: list[dict[str, Any]]  # one per controller


def parse_vary(items: Iterable[str]) -> dict[str, tuple[float, float]]:
    """Parse ``section.key=lo:hi`` items into ranges of numeric scenario keys."""
    ranges: dict[str, tuple[float, float]] = {}
    for text in items:
        path, sep, span = text.partition("=")
        path = path.strip()
        if not sep or ":" not in span:
            raise ScenarioError(text, "expected SECTION.KEY=LO:HI")
        if path not in KEYS:
            raise ScenarioError(path, "unknown key")
        if KEYS[path].kind is not float:
            raise ScenarioError(path, "only real-valued keys can be varied")
        lo_text, _, hi_text = span.partition(":")
        try:
            lo, hi = float(lo_text), float(hi_text)
        except ValueError:
            raise ScenarioError(path, f"range {span!r} is not LO:HI with numbers") from None
        if not (math.isfinite(lo) and math.isfinite(hi)) or lo > hi:
            raise ScenarioError(path, f"range {span!r} must have finite LO <= HI")
        KEYS[path].check(lo)
        KEYS[path].check(hi)
        ranges[path] = (lo, hi)
    return ranges


def _draw(scenario: Scenario, index: int, vary: Mapping[str, tuple[float, float]]) -> tuple[dict[str, Any], dict[str, float]]:
    base_seed = int(scenario["simulation.seed"])
    rng = np.random.default_rng([base_seed, index])
    values = dict(scenario.values)
    drawn: dict[str, float] = {}
    for path in sorted(vary):
        lo, hi = vary[path]
        drawn[path] = float(rng.uniform(lo, hi)) if hi > lo else lo
        values[path] = drawn[path]
    values["simulation.seed"] = int(rng.integers(0, 2**31 - 1))
    return values, drawn


def draw_case(scenario: Scenario, index: int, vary: Mapping[str, tuple[float, float]]) -> tuple[Scenario, dict[str, float]]:
    """Scenario of run `index`: its own seed and the varied keys, drawn from a per-run stream.
    An invalid drawn case raises SweepCaseError naming the run index, the key and the drawn values."""
    values, drawn = _draw(scenario, index, vary)
    try:
        return validate(scenario.name, values), drawn
    except ScenarioError as exc:
        shown = ", ".join(f"{k}={v:.6g}" for k, v in drawn.items())
        raise SweepCaseError(index, exc.key, f"{exc.reason} (drawn: {shown})" if shown else exc.reason) from None


def check_cases(scenario: Scenario, vary: Mapping[str, tuple[float, float]], start: int, stop: int) -> None:
    """Validate the drawn cases of runs [start, stop) (SweepCaseError for the first invalid one).
    Without varied keys only the seed differs, so run 0 stands for every run."""
    if not vary:
        stop = min(stop, 1)
    for index in range(start, stop):
        draw_case(scenario, index, vary)


def _one_run(scenario: Scenario, index: int, vary: Mapping[str, tuple[float, float]], controllers: Sequence[str],
             mode: str | None, configs: dict[str, Any] | None = None) -> list[dict[str, Any]]:
    """The rows of run `index`. Without varied keys only the seed differs from the (validated)
    scenario: the case is not validated again, and the engine configuration of each controller is
    built once (kept in `configs`) with only its seed changed per run."""
    from predstop import experiments

    if vary or configs is None:
        case, drawn = draw_case(scenario, index, vary)
    else:
        values, drawn = _draw(scenario, index, vary)
        case = Scenario(scenario.name, values)
    rows = []
    for name in controllers:
        run_mode = mode or case["controller.mode"]
        try:
            if vary or configs is None:
                cfg = experiments.build_config(case, name, run_mode)
            else:
                cfg = configs.get(name) or configs.setdefault(name, experiments.build_config(case, name, run_mode))
                sim = cfg.simulation
                sim.seed = case["simulation.seed"]
                cfg.simulation = sim
            result = experiments.run_config(case, cfg, name, run_mode)
        except (_core.ParameterError, _core.SimulationError) as exc:
            raise type(exc)(f"run {index}, {name}: {exc}") from None
        row: dict[str, Any] = {"run": index, "seed": case["simulation.seed"], "controller": name}
        row.update(drawn)
        row.update(result.summary())
        rows.append(row)
    return rows


def _run_chunk(args: tuple[Scenario, int, int, Mapping[str, tuple[float, float]], Sequence[str], str | None]) -> list[dict[str, Any]]:
    scenario, start, stop, vary, controllers, mode = args
    rows: list[dict[str, Any]] = []
    configs: dict[str, Any] = {}
    for index in range(start, stop):
        rows.extend(_one_run(scenario, index, vary, controllers, mode, configs))
    return rows


def _chunk_runs(runs: int, jobs: int) -> int:
    """Runs per task: small enough that progress moves and every worker has work."""
    return max(1, min(CHUNK_RUNS, runs // (IN_FLIGHT_PER_JOB * jobs)))


def iter_sweep(
    scenario: Scenario,
    runs: int,
    jobs: int = 1,
    vary: Mapping[str, tuple[float, float]] | None = None,
    controllers: Sequence[str] = ("reactive", "predictive", "pid"),
    mode: str | None = None,
    scheduler: str | None = None,
) -> Iterator[list[dict[str, Any]]]:
    """The rows of `runs` cases × `controllers`, in run order, a batch at a time. The arguments and
    the first UPFRONT_RUNS drawn cases are validated here, before any work starts (SweepCaseError
    names the run and the key); every later case before it is submitted. At most
    IN_FLIGHT_PER_JOB × jobs tasks are queued or running at any time. With `scheduler` (the
    address of a Dask distributed scheduler, e.g. "tcp://10.0.0.5:8786") the tasks run on that
    cluster instead of local processes (predstop.distributed): same tasks, same rows, same order."""
    if not 1 <= runs <= MAX_RUNS:
        raise ScenarioError("runs", f"must be between 1 and {MAX_RUNS} (got {runs})")
    if not 1 <= jobs <= MAX_JOBS:
        raise ScenarioError("jobs", f"must be between 1 and {MAX_JOBS} (got {jobs})")
    vary = dict(vary or {})
    controllers = tuple(controllers)
    checked = min(runs, UPFRONT_RUNS)
    if scheduler is not None:
        from predstop.distributed import connect

        client = connect(scheduler)  # before any case is checked: a missing extra is one line
        try:
            check_cases(scenario, vary, 0, checked)
        except BaseException:
            client.close()
            raise
        return _stream(scenario, runs, jobs, vary, controllers, mode, checked, client)
    check_cases(scenario, vary, 0, checked)
    return _stream(scenario, runs, jobs, vary, controllers, mode, checked)


def _stream(scenario: Scenario, runs: int, jobs: int, vary: dict[str, tuple[float, float]],
            controllers: tuple[str, ...], mode: str | None, checked: int,
            client: Any = None) -> Iterator[list[dict[str, Any]]]:
    if client is not None:
        from predstop.distributed import cluster_slots, stream_on_cluster

        jobs = cluster_slots(client)
    chunk = _chunk_runs(runs, jobs)

    def task(start: int) -> tuple[Scenario, int, int, dict[str, tuple[float, float]], tuple[str, ...], str | None]:
        stop = min(runs, start + chunk)
        if stop > checked:
            check_cases(scenario, vary, max(start, checked), stop)
        return (scenario, start, stop, vary, controllers, mode)

    if client is not None:
        yield from stream_on_cluster(client, _run_chunk, task, range(0, runs, chunk), IN_FLIGHT_PER_JOB * jobs)
        return
    if jobs == 1:
        for start in range(0, runs, chunk):
            yield _run_chunk(task(start))
        return
    # spawn: no state inherited from the parent (threads, open files); results stay ordered.
    pool = ProcessPoolExecutor(max_workers=jobs, mp_context=multiprocessing.get_context("spawn"))
    pending: deque[Future[list[dict[str, Any]]]] = deque()
    try:
        starts = iter(range(0, runs, chunk))
        for start in starts:
            pending.append(pool.submit(_run_chunk, task(start)))
            if len(pending) >= IN_FLIGHT_PER_JOB * jobs:
                break
        while pending:
            try:
                rows = pending.popleft().result()
            except BrokenProcessPool:
                raise PredstopError("sweep: a worker process ended abruptly (killed, or out of memory)") from None
            start = next(starts, None)
            if start is not None:
                pending.append(pool.submit(_run_chunk, task(start)))
            yield rows
    finally:
        for future in pending:
            future.cancel()
        pool.shutdown(wait=True, cancel_futures=True)


class SweepSummary:
    """Per-controller summary of sweep rows, accumulated as they arrive: each status counted,
    percentiles and means over the runs whose status is `stopped` (the others are excluded)."""

    def __init__(self, controllers: Sequence[str]) -> None:
        self.controllers = tuple(controllers)
        self._runs = Counter[str]()
        self._at_rest = Counter[str]()
        self._suspected = Counter[str]()  # runs in which the brake monitor suspected the brake
        # controller.tolerance_deg: runs judged (tolerance_met not None) and met
        self._judged = Counter[str]()
        self._met = Counter[str]()
        self._cycle: dict[str, array] = {c: array("d") for c in self.controllers}
        self._statuses: dict[str, Counter[str]] = {c: Counter() for c in self.controllers}
        self._err: dict[str, array] = {c: array("d") for c in self.controllers}
        self._over: dict[str, array] = {c: array("d") for c in self.controllers}
        # Move sequences: each run's max |final error| over its late moves (sequence_summary).
        self._late: dict[str, array] = {c: array("d") for c in self.controllers}

    def add(self, rows: Iterable[Mapping[str, Any]]) -> None:
        for r in rows:
            name = r["controller"]
            self._runs[name] += 1
            self._at_rest[name] += bool(r["at_rest"])
            self._suspected[name] += r.get("brake_suspect_time_s") is not None
            if r.get("tolerance_met") is not None:
                self._judged[name] += 1
                self._met[name] += bool(r["tolerance_met"])
            status = r.get("status", STOPPED)
            self._statuses[name][status] += 1
            if status == STOPPED and r["final_error_deg"] is not None:
                self._err[name].append(float(r["final_error_deg"]))
                self._over[name].append(float(r["overshoot_deg"]))
                if r.get("cycle_time_s") is not None:
                    self._cycle[name].append(float(r["cycle_time_s"]))
            if status == STOPPED and r.get("late_moves_max_abs_error_deg") is not None:
                self._late[name].append(float(r["late_moves_max_abs_error_deg"]))

    def summary(self) -> list[dict[str, Any]]:
        """p50/p95/p99 of |final error| and of overshoot, mean overshoot and mean signed final
        error (the bias) per controller [deg], over the stopped runs (None when none stopped);
        `stopped`, `excluded` and `statuses` (count per status) over all runs, and
        `brake_suspected`: the runs whose brake the monitor suspected (a suspicion is no fault:
        such a run can be `stopped`); `cycle_time_s_mean` over the stopped runs [s]; with
        controller.tolerance_deg, `tolerance_met`: the runs that met it."""
        out = []
        for name in self.controllers:
            err = np.frombuffer(self._err[name], dtype=float) if len(self._err[name]) else np.empty(0)
            over = np.frombuffer(self._over[name], dtype=float) if len(self._over[name]) else np.empty(0)
            runs = self._runs[name]
            entry: dict[str, Any] = {"controller": name, "runs": runs, "stopped": int(err.size),
                                     "excluded": runs - int(err.size),
                                     "statuses": dict(sorted(self._statuses[name].items()))}
            for p in PERCENTILES:
                entry[f"abs_final_error_deg_p{p}"] = float(np.percentile(np.abs(err), p)) if err.size else None
            for p in PERCENTILES:
                entry[f"overshoot_deg_p{p}"] = float(np.percentile(over, p)) if over.size else None
            entry["overshoot_deg_mean"] = float(np.mean(over)) if over.size else None
            entry["final_error_deg_mean"] = float(np.mean(err)) if err.size else None
            entry["at_rest_fraction"] = self._at_rest[name] / runs if runs else None
            entry["brake_suspected"] = self._suspected[name]
            cycle = self._cycle[name]
            entry["cycle_time_s_mean"] = float(np.mean(np.frombuffer(cycle, dtype=float))) if len(cycle) else None
            if self._judged[name]:
                entry["tolerance_met"] = self._met[name]
            if len(self._late[name]):  # a sweep over sequences (motion.moves > 1)
                late = np.frombuffer(self._late[name], dtype=float)
                for p in PERCENTILES:
                    entry[f"late_moves_max_abs_error_deg_p{p}"] = float(np.percentile(late, p))
            out.append(entry)
        return out


def summarize(rows: Sequence[Mapping[str, Any]], controllers: Sequence[str]) -> list[dict[str, Any]]:
    """SweepSummary.summary() of a list of rows."""
    acc = SweepSummary(controllers)
    acc.add(rows)
    return acc.summary()


def run_sweep(
    scenario: Scenario,
    runs: int,
    jobs: int = 1,
    vary: Mapping[str, tuple[float, float]] | None = None,
    controllers: Sequence[str] = ("reactive", "predictive", "pid"),
    mode: str | None = None,
    progress: Callable[[int], Any] | None = None,
    on_rows: Callable[[list[dict[str, Any]]], Any] | None = None,
    keep_rows: bool = True,
    scheduler: str | None = None,
) -> SweepResult:
    """Run `runs` cases × `controllers` (see collect; `scheduler`: see iter_sweep)."""
    batches = iter_sweep(scenario, runs, jobs, vary, controllers, mode, scheduler)
    return collect(batches, controllers, progress=progress, on_rows=on_rows, keep_rows=keep_rows)


def collect(
    batches: Iterable[list[dict[str, Any]]],
    controllers: Sequence[str],
    progress: Callable[[int], Any] | None = None,
    on_rows: Callable[[list[dict[str, Any]]], Any] | None = None,
    keep_rows: bool = True,
) -> SweepResult:
    """Summarize the batches of iter_sweep; `progress(n)` is called with the number of rows as
    they finish, `on_rows(rows)` with each batch in run order. keep_rows=False keeps no rows
    (SweepResult.rows is empty): the memory stays bounded for any number of runs."""
    acc = SweepSummary(controllers)
    kept: list[dict[str, Any]] = []
    for rows in batches:
        acc.add(rows)
        if on_rows:
            on_rows(rows)
        if keep_rows:
            kept.extend(rows)
        if progress:
            progress(len(rows))
    return SweepResult(rows=kept, summary=acc.summary())


def _fit(value: Any, width: int, fmt: str = ".4f") -> str:
    """Right-aligned in `width`, "-" when missing, always one space before a value that is wider."""
    text = "-" if value is None else format(value, fmt) if isinstance(value, float) else str(value)
    text = text.rjust(width)
    return text if text.startswith(" ") else " " + text


def format_summary(summary: Sequence[Mapping[str, Any]]) -> str:
    """Plain-text table of a sweep summary; percentiles over the stopped runs, then one line per
    controller with excluded runs, counting each status."""
    head = (f"{'controller':<12}{'runs':>8}{'stopped':>8}{'|err| p50':>11}{'p95':>9}{'p99':>9}"
            f"{'over p50':>10}{'p95':>9}{'p99':>9}  [deg]")
    lines = [head]
    for s in summary:
        lines.append(
            f"{s['controller']:<12}{_fit(s['runs'], 8)}{_fit(s['stopped'], 8)}"
            f"{_fit(s['abs_final_error_deg_p50'], 11)}{_fit(s['abs_final_error_deg_p95'], 9)}"
            f"{_fit(s['abs_final_error_deg_p99'], 9)}"
            f"{_fit(s['overshoot_deg_p50'], 10)}{_fit(s['overshoot_deg_p95'], 9)}{_fit(s['overshoot_deg_p99'], 9)}"
        )
    for s in summary:
        if s["excluded"]:
            counts = ", ".join(f"{status} {n}" for status, n in s["statuses"].items() if status != STOPPED)
            lines.append(f"{s['controller']}: {s['excluded']} of {s['runs']} runs excluded from the percentiles "
                         f"({counts})")
    return "\n".join(lines)
