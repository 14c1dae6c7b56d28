"""Sweeps on a Dask distributed cluster (the optional extra ``pip install predstop[distributed]``).

The tasks are those of the local pool (predstop.sweep: a chunk of run indices each, every run's
case drawn from its own seeded stream), so the rows, their order and the CSV bytes are the same
as with ``--jobs``. Tasks are submitted with a bounded number in flight and collected in
submission order. A worker that dies while running a task (killed, out of memory) is replaced by
the cluster and the scheduler runs the task again elsewhere; a task's result is taken exactly
once, so no run is lost or duplicated. The workers need predstop installed (the same version)."""

from __future__ import annotations

import re
import uuid
from collections import deque
from collections.abc import Callable, Iterable, Iterator
from typing import Any

from predstop.errors import PredstopError

EXTRA = "predstop[distributed]"
CONNECT_TIMEOUT_S = 10.0  # a scheduler that does not answer within this is an error [s]
RETRIES = 3  # extra attempts of a task whose worker raised (a killed worker is rescheduled anyway)


class DistributedError(PredstopError):
    """The Dask extra is missing, or the scheduler cannot be reached."""


# [PROTOCOL://]HOST:PORT, HOST a name, an IPv4 address or a bracketed IPv6 one: what the Client's
# transports (tcp, tls, ws, wss, ucx) can dial; without a protocol Dask takes tcp.
_ADDRESS = re.compile(r"(?:(?:tcp|tls|ws|wss|ucx)://)?(?:\[[0-9A-Fa-f:.]+(?:%[\w.-]+)?\]|[\w.-]+):(\d{1,5})")


def check_address(address: str) -> None:
    """DistributedError naming `address` unless it is [PROTOCOL://]HOST:PORT with a port in
    1–65535: a malformed address is refused at once instead of after the connect timeout."""
    if not isinstance(address, str) or not address.strip():
        raise DistributedError("scheduler: empty address (e.g. tcp://HOST:8786)")
    match = _ADDRESS.fullmatch(address.strip())
    if match is None or not 1 <= int(match.group(1)) <= 65535:
        raise DistributedError(f"scheduler {address}: not an address (expected tcp://HOST:PORT, "
                               "e.g. tcp://10.0.0.5:8786, port 1-65535)")


def _client_class() -> Any:
    try:
        from dask.distributed import Client
    except ImportError:
        raise DistributedError(f"--scheduler needs dask.distributed: pip install {EXTRA}") from None
    return Client


def connect(address: str) -> Any:
    """A dask.distributed Client of the scheduler at `address` (DistributedError if dask is not
    installed or the scheduler does not answer within CONNECT_TIMEOUT_S)."""
    client_class = _client_class()
    check_address(address)
    try:
        return client_class(address, timeout=CONNECT_TIMEOUT_S, set_as_default=False)
    except (OSError, TimeoutError, ValueError) as exc:
        raise DistributedError(f"scheduler {address}: cannot connect ({exc})") from None


def cluster_slots(client: Any) -> int:
    """Worker threads of the cluster (at least 1): how many tasks run at once."""
    return max(1, sum(client.nthreads().values()))


def stream_on_cluster(client: Any, function: Callable[[Any], list[dict[str, Any]]],
                      task: Callable[[int], Any], starts: Iterable[int], in_flight: int) -> Iterator[list[dict[str, Any]]]:
    """function(task(start)) for each start on the cluster, yielded in order of `starts`, with at
    most `in_flight` tasks submitted and not yet collected. Closes `client` at the end."""
    prefix = f"predstop-sweep-{uuid.uuid4().hex}"
    pending: deque[Any] = deque()
    starts = iter(starts)

    def submit(start: int) -> None:
        # pure=False and a unique key per task: two equal tasks are never merged by the scheduler.
        pending.append(client.submit(function, task(start), key=f"{prefix}-{start}", pure=False,
                                     retries=RETRIES))

    try:
        for start in starts:
            submit(start)
            if len(pending) >= in_flight:
                break
        while pending:
            future = pending.popleft()
            try:
                rows = future.result()
            except PredstopError:
                raise
            except Exception as exc:  # KilledWorker after repeated deaths, a lost scheduler, ...
                if exc.__class__.__module__.startswith("predstop"):
                    raise
                raise DistributedError(f"sweep on the cluster: {exc.__class__.__name__}: {exc}") from None
            future.release()
            start = next(starts, None)
            if start is not None:
                submit(start)
            yield rows
    finally:
        if pending:
            client.cancel(list(pending))
        client.close()
