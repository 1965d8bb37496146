"""Where a league's tasks run: in this process, in local worker processes, or on Ray.

Every backend has one method that matters, ``map(fn, tasks) -> results``, and returns the
results in the order of ``tasks`` whatever order the workers finish in.  Together with tasks
that are pure functions of their inputs (:mod:`penaltyzoo.league.tasks`), that makes a league's
results independent of the backend and of the number of workers.

A worker that dies (killed, out of memory) takes its task with it; the task is run again, on a
fresh worker, up to ``max_retries`` times.  A result is handed back once per task, so nothing is
lost and nothing is counted twice.  A task that raises an ordinary exception is not retried: the
error is in the task, not in the worker, and it is raised here.

* ``serial``: in this process, one task after another (tests; no start-up cost);
* ``local``: a pool of ``workers`` processes on this machine (the default);
* ``ray``: a Ray cluster: a local one with ``workers`` CPUs, or the one at ``address``
  (``pip install "penaltyzoo[ray]"``).
"""

from __future__ import annotations

import os
import sys
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor, as_completed
from concurrent.futures.process import BrokenProcessPool
from typing import Any, Protocol, TypeVar

from penaltyzoo.core.pool import coordinated_worker, process_pool, single_threaded

T = TypeVar("T")
R = TypeVar("R")

BACKENDS = ("serial", "local", "ray")


class Backend(Protocol):
    name: str
    workers: int

    def map(self, fn: Callable[[T], R], tasks: Sequence[T]) -> list[R]: ...

    def close(self) -> None: ...


def _label(task: Any) -> str:
    return str(getattr(task, "task_id", task))


class SerialBackend:
    """Tasks in this process, in order."""

    name = "serial"

    def __init__(self) -> None:
        self.workers = 1

    def map(self, fn: Callable[[T], R], tasks: Sequence[T]) -> list[R]:
        return [fn(task) for task in tasks]

    def close(self) -> None:
        return None

    def __enter__(self) -> SerialBackend:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class LocalBackend:
    """A pool of worker processes (spawned: no forked torch or pymunk state), kept for the run.
    Ctrl-C is for the coordinator, which stops at the next generation; a worker finishes its
    task (:func:`penaltyzoo.core.pool.coordinated_worker`)."""

    name = "local"

    def __init__(self, workers: int = 2, max_retries: int = 3) -> None:
        if isinstance(workers, bool) or not isinstance(workers, int) or workers < 1:
            raise ValueError(f"workers must be a positive integer, got {workers!r}")
        self.workers = workers
        self.max_retries = int(max_retries)
        self.restarts = 0            # pools replaced after a worker died
        self._pool: ProcessPoolExecutor | None = None

    def _ensure_pool(self) -> ProcessPoolExecutor:
        if self._pool is None:
            self._pool = process_pool(self.workers, coordinated_worker)
        return self._pool

    def map(self, fn: Callable[[T], R], tasks: Sequence[T]) -> list[R]:
        results: list[Any] = [None] * len(tasks)
        attempts = [0] * len(tasks)
        todo = list(range(len(tasks)))
        while todo:
            pool = self._ensure_pool()
            futures = {pool.submit(fn, tasks[i]): i for i in todo}
            lost = []
            for future in as_completed(futures):
                i = futures[future]
                try:
                    results[i] = future.result()
                except BrokenProcessPool:
                    lost.append(i)      # its worker died, or another did and took the pool
            if lost:
                self._replace_pool()
                for i in lost:
                    attempts[i] += 1
                    if attempts[i] > self.max_retries:
                        raise RuntimeError(
                            f"task {_label(tasks[i])} lost its worker {attempts[i]} times "
                            f"(max_retries = {self.max_retries}); giving up")
            todo = sorted(lost)
        return results

    def _replace_pool(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
        self._pool = None
        self.restarts += 1

    def close(self) -> None:
        if self._pool is not None:
            self._pool.shutdown(wait=True, cancel_futures=True)
            self._pool = None

    def __enter__(self) -> LocalBackend:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


class RayBackend:
    """Tasks as Ray remote functions; Ray re-runs a task whose worker died (``max_retries``)."""

    name = "ray"

    def __init__(self, workers: int = 2, address: str | None = None, max_retries: int = 3
                 ) -> None:
        try:
            import ray
        except ImportError:
            raise RuntimeError("backend 'ray' needs Ray: pip install 'penaltyzoo[ray]'") from None
        self.ray = ray
        self.workers = int(workers)
        self.max_retries = int(max_retries)
        self._owns = False
        if not ray.is_initialized():
            # Workers import what this process imports: give them its sys.path (plug-ins from
            # a folder of the user's) and the same single torch thread.
            env_vars = {"PYTHONPATH": os.pathsep.join(p for p in sys.path if p),
                        "OMP_NUM_THREADS": "1"}
            ray.init(address=address, num_cpus=None if address else self.workers,
                     include_dashboard=False, log_to_driver=False,
                     runtime_env={"env_vars": env_vars})
            self._owns = True
        self._remotes: dict[Callable, Any] = {}

    def map(self, fn: Callable[[T], R], tasks: Sequence[T]) -> list[R]:
        ray = self.ray
        if fn not in self._remotes:
            self._remotes[fn] = ray.remote(num_cpus=1, max_retries=self.max_retries)(_ray_call)
        remote = self._remotes[fn]
        refs = [remote.remote(fn, task) for task in tasks]
        try:
            return ray.get(refs)
        except ray.exceptions.WorkerCrashedError as err:
            raise RuntimeError(f"a Ray task lost its worker more than max_retries = "
                               f"{self.max_retries} times: {err}") from None
        except ray.exceptions.RayTaskError as err:
            raise err.as_instanceof_cause() from None

    def close(self) -> None:
        if self._owns and self.ray.is_initialized():
            self.ray.shutdown()
        self._owns = False

    def __enter__(self) -> RayBackend:
        return self

    def __exit__(self, *exc: Any) -> None:
        self.close()


def _ray_call(fn: Callable[[T], R], task: T) -> R:
    _worker_once()
    return fn(task)


_initialised = False


def _worker_once() -> None:
    global _initialised
    if not _initialised:
        single_threaded()
        _initialised = True


def make_backend(name: str, workers: int = 2, address: str | None = None,
                 max_retries: int = 3) -> Backend:
    """The backend called ``name`` (one of :data:`BACKENDS`)."""
    if name == "serial":
        return SerialBackend()
    if name == "local":
        return LocalBackend(workers, max_retries)
    if name == "ray":
        return RayBackend(workers, address, max_retries)
    raise ValueError(f"unknown backend {name!r}; valid backends: {', '.join(BACKENDS)}")
