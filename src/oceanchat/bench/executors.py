"""Where bench runs execute: in this process, in local worker processes, or on a Ray cluster.

Every executor has the same small interface (:class:`Executor`): ``map_unordered(fn, items)`` yields
``fn(item)`` for every item as each finishes (in completion order, so the caller can save each result
at once), and ``close()``. ``fn`` and the items must be picklable (a module-level function, or a
``functools.partial`` of one, and plain dataclasses). The result of a run does not depend on where it
ran: each run builds its own world from (scenario, seed) and owns its random generators.

* :class:`LocalExecutor` - ``workers`` processes (``concurrent.futures.ProcessPoolExecutor``; default
  ``os.cpu_count()``); ``workers=1`` runs in this process, one item after another (no pickling).
* :class:`RayExecutor` - Ray tasks (one CPU each) on the cluster at ``address`` (``"auto"``, or
  ``"ray://host:10001"``), or on a local Ray instance with ``num_cpus`` CPUs when ``address`` is None.
  Ray is the optional extra ``ray`` (``pip install 'oceanchat[ray]'``), imported only here, lazily.
"""

from __future__ import annotations

import os
from collections.abc import Callable, Iterator, Sequence
from concurrent.futures import FIRST_COMPLETED, Future, ProcessPoolExecutor, wait
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol, TypeVar

from oceanchat.core.errors import ConfigError, OceanChatError, check_range

T = TypeVar("T")
R = TypeVar("R")

EXECUTORS = ("local", "ray")


class ExecutorUnavailableError(OceanChatError):
    """The chosen executor cannot be used here (e.g. Ray is not installed or the cluster is unreachable)."""


class Executor(Protocol):
    """What the bench runner needs from an executor."""

    name: str
    workers: int

    def map_unordered(
        self,
        fn: Callable[[T], R],
        items: Sequence[T],
        on_worker_death: Callable[[T, BaseException], R] | None = None,
    ) -> Iterator[R]: ...

    def close(self) -> None: ...


class LocalExecutor:
    """Local worker processes (``workers`` > 1) or this process (``workers`` == 1).

    When the consumer stops early (an exception, Ctrl-C, or closing the generator), queued items are
    cancelled and the pool is shut down without waiting for the runs still in flight.
    """

    name = "local"

    def __init__(self, workers: int | None = None) -> None:
        n = (os.cpu_count() or 1) if workers is None else workers
        check_range("workers", n, 1, 1024)
        self.workers = int(n)

    def map_unordered(
        self,
        fn: Callable[[T], R],
        items: Sequence[T],
        on_worker_death: Callable[[T, BaseException], R] | None = None,
    ) -> Iterator[R]:
        """Yield ``fn(item)`` for every item, in completion order.

        A worker process that dies (killed by the OOM killer, a segfault) breaks the pool; the items
        that were in flight are then re-run one at a time, each in a fresh process of its own: one that
        kills its own process again yields ``on_worker_death(item, exc)`` (without a handler the
        ``BrokenProcessPool`` error propagates); the others carry on in a new pool.
        """
        if self.workers == 1 or len(items) <= 1:
            for it in items:
                yield fn(it)
            return
        remaining: dict[int, T] = dict(enumerate(items))
        suspects: list[int] = []
        while remaining:
            for i in suspects:  # isolate the runs that were in flight when a worker died
                single = ProcessPoolExecutor(max_workers=1)
                try:
                    r = single.submit(fn, remaining[i]).result()
                except BrokenProcessPool as exc:
                    if on_worker_death is None:
                        raise
                    r = on_worker_death(remaining[i], exc)
                finally:
                    single.shutdown(wait=True, cancel_futures=True)
                del remaining[i]
                yield r
            suspects = []
            if not remaining:
                break
            pool = ProcessPoolExecutor(max_workers=min(self.workers, len(remaining)))
            finished = False
            try:
                futs: dict[Future[R], int] = {pool.submit(fn, it): i for i, it in remaining.items()}
                pending = set(futs)
                started: set[int] = set()
                broken = False
                while pending and not broken:
                    started |= {futs[f] for f in pending if f.running()}
                    done, pending = wait(pending, timeout=0.5, return_when=FIRST_COMPLETED)
                    for f in done:
                        i = futs[f]
                        try:
                            r = f.result()
                        except BrokenProcessPool:
                            broken = True
                            continue
                        del remaining[i]
                        yield r
                if broken:
                    suspects = sorted(i for i in started if i in remaining) or sorted(remaining)[:1]
                finished = not broken
            finally:
                pool.shutdown(wait=finished, cancel_futures=True)

    def close(self) -> None:
        return None


def _import_ray() -> Any:
    try:
        import ray
    except ImportError as exc:
        raise ExecutorUnavailableError(
            f"--executor ray needs Ray, which is not installed ({exc}); install it with "
            "pip install 'oceanchat[ray]' (or pip install ray)"
        ) from None
    return ray


def _ray_call(fn: Callable[[Any], Any], item: Any) -> Any:
    return fn(item)


class RayExecutor:
    """Ray tasks, one CPU each.

    ``address``: an existing cluster (``"auto"`` or ``"ray://host:port"``); None starts a local Ray
    instance with ``num_cpus`` CPUs (default ``os.cpu_count()``), which :meth:`close` shuts down again.
    If Ray is already initialised in this process it is used as it is (and left running).
    """

    name = "ray"

    def __init__(self, address: str | None = None, num_cpus: int | None = None) -> None:
        ray = _import_ray()
        self._ray = ray
        self._owns = False
        if num_cpus is not None:
            check_range("workers", num_cpus, 1, 100_000)
        if not ray.is_initialized():
            kwargs: dict[str, Any] = {
                "include_dashboard": False,
                "log_to_driver": False,
                "configure_logging": False,
            }
            if address:
                kwargs["address"] = address
            else:
                kwargs["num_cpus"] = int(num_cpus) if num_cpus is not None else (os.cpu_count() or 1)
            try:
                ray.init(**kwargs)
            except (ConnectionError, RuntimeError, ValueError) as exc:
                raise ExecutorUnavailableError(
                    f"--address: could not start or reach Ray at {address or 'a local instance'}: {exc}"
                ) from None
            self._owns = True
        self.workers = int(ray.cluster_resources().get("CPU", 1))
        self._remote = ray.remote(num_cpus=1, max_retries=0)(_ray_call)

    def map_unordered(
        self,
        fn: Callable[[T], R],
        items: Sequence[T],
        on_worker_death: Callable[[T, BaseException], R] | None = None,
    ) -> Iterator[R]:
        """Yield ``fn(item)`` per item in completion order; a task whose worker died (Ray's OOM killer,
        a crash) yields ``on_worker_death(item, exc)`` when given, else the Ray error propagates."""
        ray = self._ray
        if not items:
            return
        from ray.exceptions import RayError, RayTaskError

        fn_ref = ray.put(fn)
        item_of = {}
        for it in items:
            item_of[self._remote.remote(fn_ref, it)] = it
        pending = list(item_of)
        finished = False
        try:
            while pending:
                done, pending = ray.wait(pending, num_returns=1)
                for ref in done:
                    try:
                        r = ray.get(ref)
                    except RayTaskError as exc:  # fn itself raised: re-raise its own exception
                        raise exc.as_instanceof_cause() from None
                    except RayError as exc:
                        if on_worker_death is None:
                            raise
                        r = on_worker_death(item_of[ref], exc)
                    yield r
            finished = True
        finally:
            if not finished:
                for ref in pending:
                    ray.cancel(ref, force=True)

    def close(self) -> None:
        if self._owns and self._ray.is_initialized():
            self._ray.shutdown()
        self._owns = False


def make_executor(kind: str, workers: int | None = None, address: str | None = None) -> Executor:
    """``kind`` "local" or "ray" (see the module docstring). ``address`` is only meaningful for Ray."""
    if kind == "local":
        if address:
            raise ConfigError("--address", "only used with --executor ray")
        return LocalExecutor(workers)
    if kind == "ray":
        return RayExecutor(address, None if address else workers)
    raise ConfigError("--executor", f"unknown executor {kind!r}; known: {', '.join(EXECUTORS)}")
