"""A league's tasks in groups for the workers: a learning task alone, the evaluations that play
on the batched engine packed together (:func:`~penaltyzoo.league.workers.tasks.run_evaluations`),
so that a generation's many small evaluation matches fill a few large batches.  The results are
those of ``backend.map(run_task, tasks)``, in task order: a match's trials draw the same
whatever it is grouped with."""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

from penaltyzoo.league.workers.tasks import (
    BATCH,
    Task,
    TaskResult,
    plays_batched,
    run_evaluations,
    run_task,
)


@dataclass(frozen=True)
class TaskGroup:
    """Tasks a worker plays as one: a learning task alone, or evaluation tasks together on the
    batched engine (:func:`run_evaluations`)."""

    tasks: tuple[Task, ...]

    @property
    def task_id(self) -> str:
        return "+".join(t.task_id for t in self.tasks)

    def describe(self) -> str:
        return "; ".join(t.describe() for t in self.tasks)


def run_group(group: TaskGroup) -> list[TaskResult]:
    """A worker: a group's results, in its order."""
    if len(group.tasks) == 1 and not plays_batched(group.tasks[0]):
        return [run_task(group.tasks[0])]
    return run_evaluations(group.tasks)


def task_groups(tasks: Sequence[Task], workers: int) -> list[TaskGroup]:
    """``tasks`` as groups: each task alone, but the evaluations that play on the batched
    engine, packed in order into groups of at most :data:`BATCH` trials (as many groups as
    ``workers`` where they fit in fewer)."""
    batched = [t for t in tasks if plays_batched(t)]
    total = sum(m.trials for t in batched for m in t.matches)
    size = max(1, min(BATCH, -(-total // max(1, workers))))
    groups: list[list[Task]] = []
    fill = size
    for task in tasks:
        trials = sum(m.trials for m in task.matches)
        if not plays_batched(task):
            groups.append([task])
            continue
        if fill + trials > size or not plays_batched(groups[-1][0]) or (
                task.env != groups[-1][0].env):
            groups.append([])
            fill = 0
        groups[-1].append(task)
        fill += trials
    return [TaskGroup(tuple(g)) for g in groups]


def map_tasks(backend: Any, tasks: Sequence[Task]) -> list[TaskResult]:
    """``backend.map(run_task, tasks)``, with the batched evaluations played in groups
    (:func:`task_groups`): the same results, in task order."""
    groups = task_groups(tasks, getattr(backend, "workers", 1))
    return [r for results in backend.map(run_group, groups) for r in results]
