"""Where a league's parallel speed goes, measured in CPU time (which a loaded machine does not
distort as it does wall time): each task's CPU seconds in its worker, the coordinator's own CPU
seconds (planning, applying results, committing: serial), and the pickling of the tasks'
payloads.  From the 1-worker run's task times, the speed-up 2 workers would give on an idle
machine: the coordinator's time plus the tasks dealt out in order to the first free worker,
as the pool does (list scheduling), against the coordinator's time plus all the tasks.
``benchmarks/league_speed.py`` prints it.
"""

from __future__ import annotations

import functools
import pickle
import time
from collections.abc import Callable, Sequence
from typing import Any


def _timed_call(fn: Callable[[Any], Any], task: Any) -> tuple[Any, float]:
    """``fn(task)`` and the CPU seconds it took in the worker."""
    t0 = time.process_time()
    result = fn(task)
    return result, time.process_time() - t0


class TimedBackend:
    """A backend that notes, for every generation's batch of tasks, each task's id, CPU
    seconds in its worker and pickled size, and the CPU seconds pickling them took here."""

    def __init__(self, inner: Any) -> None:
        self.inner = inner
        self.name = inner.name
        self.workers = inner.workers
        self.batches: list[list[tuple[str, float, int]]] = []
        self.pickle_cpu = 0.0

    def map(self, fn: Callable[[Any], Any], tasks: Sequence[Any]) -> list[Any]:
        t0 = time.process_time()
        sizes = [len(pickle.dumps(t, protocol=pickle.HIGHEST_PROTOCOL)) for t in tasks]
        self.pickle_cpu += time.process_time() - t0
        out = self.inner.map(functools.partial(_timed_call, fn), tasks)
        self.batches.append([(t.task_id, cpu, size)
                             for t, (_, cpu), size in zip(tasks, out, sizes, strict=True)])
        return [result for result, _ in out]

    def close(self) -> None:
        return None


def makespan(times: Sequence[float], workers: int) -> float:
    """The time ``times`` take dealt out in order, each to the first free of ``workers``."""
    free = [0.0] * workers
    for t in times:
        i = free.index(min(free))
        free[i] += t
    return max(free)


def task_profile(batches: list[list[tuple[str, float, int]]], coordinator_cpu: float,
                 workers: int = 2) -> dict[str, float]:
    """The idle-machine speed-up of ``workers`` over one from the tasks' CPU times, and what
    bounds it: the biggest task of each batch, the serial coordinator."""
    total = sum(cpu for b in batches for _, cpu, _ in b)
    spans = sum(makespan([cpu for _, cpu, _ in b], workers) for b in batches)
    biggest = sum(max(cpu for _, cpu, _ in b) for b in batches if b)
    balanced = sum(max(max(cpu for _, cpu, _ in b), sum(cpu for _, cpu, _ in b) / workers)
                   for b in batches if b)
    return {"task_cpu": total, "coordinator_cpu": coordinator_cpu,
            "predicted_speedup": (coordinator_cpu + total) / (coordinator_cpu + spans),
            "bound_speedup": (coordinator_cpu + total) / (coordinator_cpu + balanced),
            "biggest_task_share": biggest / total if total else 0.0,
            "payload_mb": sum(s for b in batches for _, _, s in b) / 1e6}


def biggest_tasks(batches: list[list[tuple[str, float, int]]], n: int = 3
                  ) -> list[tuple[str, float, int]]:
    """The ``n`` tasks that took the most CPU time."""
    return sorted((t for b in batches for t in b), key=lambda t: -t[1])[:n]
