"""Where the episodes of a sweep run (:mod:`fuzzyavoid.sweep`): in this process or a pool of
local processes (``backend="local"``), or as Ray tasks (``backend="ray"``: a local Ray started
for the sweep, or an existing cluster at ``address``). Each backend yields ``(i, row)`` as the
episodes finish (``i``: the episode's position in the list given); closing the generator (or
an exception, Ctrl-C included, in the loop that reads it) stops the episodes still running and
drops those not started.

Ray is optional (``pip install 'fuzzyavoid[ray]'``) and imported only here, only when asked for.
"""

from __future__ import annotations

import importlib
import multiprocessing
import signal
import socket
import threading
import time as _time
from collections.abc import Generator, Sequence
from typing import Any

from fuzzyavoid.sweep import Episode, MissingExtraError, run_episode

__all__ = [
    "RAY_CONNECT_TIMEOUT",
    "RAY_INSTALL_HINT",
    "import_ray",
    "require",
    "run_local",
    "run_ray",
    "start_ray",
]

RAY_INSTALL_HINT = "pip install 'fuzzyavoid[ray]'"
#: Seconds within which an ``address`` must answer (a TCP connection, then ``ray.init``).
RAY_CONNECT_TIMEOUT = 25.0
#: Seconds the TCP check of an address may take.
_TCP_TIMEOUT = 5.0


def require(module: str, message: str) -> Any:
    """Import ``module``, or raise :class:`MissingExtraError` with ``message`` (one line)."""
    try:
        return importlib.import_module(module)
    except ImportError:
        raise MissingExtraError(message) from None


def import_ray() -> Any:
    """The ``ray`` module, or :class:`MissingExtraError` naming the extra."""
    return require("ray", f"backend 'ray' needs Ray: {RAY_INSTALL_HINT}")


# --------------------------------------------------------------------------------------------
# Local


def _indexed(task: tuple[int, Episode]) -> tuple[int, dict[str, Any]]:
    """:func:`run_episode` of ``(i, episode)``, with ``i``."""
    return task[0], run_episode(task[1])


def _ignore_sigint() -> None:
    """In a worker: leave Ctrl-C to the parent, which stops the pool."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)


def run_local(
    episodes: Sequence[Episode], jobs: int
) -> Generator[tuple[int, dict[str, Any]], None, None]:
    """``(i, row)`` of ``episodes`` as they finish: in this process for ``jobs`` 1 (or one
    episode), else in a pool of ``jobs`` processes, one episode per task."""
    jobs = max(1, min(jobs, len(episodes)))
    if jobs == 1:
        for i, ep in enumerate(episodes):
            yield i, run_episode(ep)
        return
    pool = multiprocessing.get_context().Pool(jobs, initializer=_ignore_sigint)
    try:
        yield from pool.imap_unordered(_indexed, enumerate(episodes), chunksize=1)
        pool.close()
    finally:
        pool.terminate()  # at once: after close() the workers have ended already
        pool.join()


# --------------------------------------------------------------------------------------------
# Ray


def _host_port(address: str) -> tuple[str, int] | None:
    """``(host, port)`` of ``HOST:PORT`` or ``ray://HOST:PORT``; None for ``auto`` / ``local``.
    Raises ``ValueError`` starting with ``address`` for another form."""
    a = address.strip()
    if a in ("auto", "local"):
        return None
    bare = a[len("ray://") :] if a.startswith("ray://") else a
    host, sep, port = bare.rpartition(":")
    if not sep or not host or not port.isdigit() or not 0 < int(port) < 65536:
        raise ValueError(f"address: expected HOST:PORT, ray://HOST:PORT or auto, got {address!r}")
    return host.strip("[]"), int(port)


def _connect(ray: Any, address: str) -> None:
    """``ray.init(address=...)`` within :data:`RAY_CONNECT_TIMEOUT`, else ``ValueError``."""
    t0 = _time.monotonic()
    hp = _host_port(address)
    if hp is not None:
        try:
            socket.create_connection(hp, timeout=_TCP_TIMEOUT).close()
        except OSError as e:
            reason = e.strerror or type(e).__name__
            raise ValueError(f"address: no Ray cluster reachable at {address}: {reason}") from None
    outcome: list[BaseException | None] = []

    def init() -> None:
        try:
            ray.init(address=address, log_to_driver=False, logging_level="ERROR")
        except BaseException as e:  # noqa: BLE001 - handed to the caller
            outcome.append(e)
        else:
            outcome.append(None)

    thread = threading.Thread(target=init, name="ray-init", daemon=True)
    thread.start()
    thread.join(max(1.0, RAY_CONNECT_TIMEOUT - (_time.monotonic() - t0)))
    if not outcome:
        raise ValueError(
            f"address: no Ray cluster answered at {address} within {RAY_CONNECT_TIMEOUT:g} s"
        )
    failure = outcome[0]
    if failure is not None:
        first = (str(failure).strip().splitlines() or [type(failure).__name__])[0]
        raise ValueError(f"address: cannot connect to Ray at {address}: {first}") from None


def start_ray(ray: Any, jobs: int | None, address: str | None) -> bool:
    """Make Ray ready: nothing when it is initialised already, else connect to the cluster at
    ``address`` (within :data:`RAY_CONNECT_TIMEOUT`) or start a local Ray of ``jobs`` CPUs
    (None: every core). Returns whether this call initialised Ray (the caller shuts it down).
    Raises ``ValueError`` starting with ``address`` for a cluster that does not answer."""
    if ray.is_initialized():
        return False
    if address is not None:
        _connect(ray, address)
    else:
        ray.init(num_cpus=jobs, include_dashboard=False, log_to_driver=False, logging_level="ERROR")
    return True


def run_ray(
    episodes: Sequence[Episode], jobs: int | None, ray: Any, *, shutdown: bool = False
) -> Generator[tuple[int, dict[str, Any]], None, None]:
    """``(i, row)`` of ``episodes`` as Ray tasks finish (Ray initialised: :func:`start_ray`), at
    most ``2 * jobs`` in flight (``jobs`` None: the cluster's CPUs); at the end, or when the
    generator is closed, the tasks still pending are cancelled and, with ``shutdown``, Ray
    is shut down."""
    pending: list[Any] = []
    try:
        if not episodes:
            return
        cpus = int(ray.cluster_resources().get("CPU", 1)) or 1
        window = 2 * (jobs or cpus)
        remote = ray.remote(num_cpus=1, max_retries=0)(_indexed)
        queue = iter(enumerate(episodes))
        for task in queue:
            pending.append(remote.remote(task))
            if len(pending) >= window:
                break
        while pending:
            ready, pending = ray.wait(pending, num_returns=1)
            for ref in ready:
                yield ray.get(ref)
            nxt = next(queue, None)
            if nxt is not None:
                pending.append(remote.remote(nxt))
    finally:
        for ref in pending:
            try:
                ray.cancel(ref, force=True)
            except Exception:  # noqa: BLE001, S110 - a task that ended meanwhile
                pass
        if shutdown:
            ray.shutdown()
