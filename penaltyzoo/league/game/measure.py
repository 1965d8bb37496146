"""Measuring players against each other through league tasks on a backend: the counts of many
(keeper, kicker) cells, and a keeper trained against one opponent.

The worker functions here wrap :func:`penaltyzoo.league.workers.tasks.run_task` and send back only
counts (not every trial's record), so that a measurement of a million trials moves a few
numbers between processes.  Tasks stay pure functions of their inputs, so the counts are the same
on any backend with any number of workers.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, replace
from typing import Any

from penaltyzoo.core.outcomes import MISSES
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.league.workers.backends import Backend, SerialBackend
from penaltyzoo.league.workers.tasks import (
    BATCH,
    ENGINES,
    AgentPayload,
    MatchPlan,
    Task,
    TaskResult,
    plays_batched,
    run_evaluations,
    run_task,
)

# measurements play their frozen matches on the batched engine unless told otherwise: the same
# outcomes as the AEC env for scripted players (penaltyzoo.play.batch_match), ~10x sooner
DEFAULT_ENGINE = "batched"


@dataclass(frozen=True)
class Cell:
    """Trials of one keeper against one kicker, with the seed of their match."""

    keeper: AgentPayload
    kicker: AgentPayload
    trials: int
    seed: int


@dataclass(frozen=True)
class Counts:
    trials: int
    saves: int         # non-goals: every shot that does not go in counts for the keeper
    misses: int        # wide, over the line outside the posts, or off a post


def _counts(result: TaskResult) -> list[Counts]:
    out = []
    for match in sorted(result.matches, key=lambda m: m.index):
        rows = match.rows
        out.append(Counts(len(rows), sum(r["outcome"] != "goal" for r in rows),
                          sum(r["outcome"] in MISSES for r in rows)))
    return out


def count_task(task: Task) -> list[Counts]:
    """A worker: the task's matches as counts, in match order."""
    return _counts(run_task(task))


def count_tasks(tasks: Sequence[Task]) -> list[Counts]:
    """A worker: evaluation tasks played together on the batched engine
    (:func:`~penaltyzoo.league.workers.tasks.run_evaluations`), as counts, task after task."""
    return [c for result in run_evaluations(tasks) for c in _counts(result)]


CELLS_PER_WORKER = 4   # tasks a worker takes between two progress updates


def _chunks(items: Sequence[Any], size: int) -> list[Sequence[Any]]:
    return [items[i:i + size] for i in range(0, len(items), size)]


def play_cells(env_kwargs: Mapping[str, Any], cells: Sequence[Cell], backend: Backend | None,
               tick: Callable[[int], None] | None = None, engine: str = DEFAULT_ENGINE
               ) -> list[Counts]:
    """Every cell's counts, in the order of ``cells``: one evaluation task a cell, on
    ``backend`` (serial when None), its matches played on ``engine`` (one of
    :data:`~penaltyzoo.league.workers.tasks.ENGINES`).  ``tick(trials)`` after each batch of
    tasks (a progress bar's update).

    A task a cell, not a task a keeper with all its cells: a keeper's row of 15-26 cells was one
    long task, and the last batch left a worker idle behind it.  The counts are the same either
    way: a frozen keeper is reseeded for every match from the match's seed."""
    if engine not in ENGINES:
        raise ValueError(f"unknown engine {engine!r}; valid engines: {', '.join(ENGINES)}")
    backend = backend or SerialBackend()
    tasks = [Task(f"measure/{cell.keeper.label}/{cell.kicker.label}", dict(env_kwargs), "keeper",
                  cell.keeper, False, (MatchPlan(0, cell.kicker, cell.seed, cell.trials),),
                  engine=engine) for cell in cells]
    if tasks and all(plays_batched(t) for t in tasks):
        return _play_grouped(tasks, backend, tick)
    out: list[Counts] = []
    # batches of a few tasks per worker, so that progress shows and the workers stay busy
    for batch in _chunks(tasks, max(1, CELLS_PER_WORKER * backend.workers)):
        for counts in backend.map(count_task, batch):
            out.extend(counts)
            if tick is not None:
                tick(sum(c.trials for c in counts))
    return out


def _groups(tasks: Sequence[Task], workers: int) -> list[list[Task]]:
    """Consecutive tasks packed into groups of at most a batch's trials (and at least as many
    groups as workers, where the tasks allow)."""
    total = sum(t.matches[0].trials for t in tasks)
    # big enough to fill the engine's batch, small enough that progress shows and the
    # workers share the work
    size = min(BATCH, max(BATCH // 2, -(-total // (CELLS_PER_WORKER * workers))))
    groups: list[list[Task]] = [[]]
    fill = 0
    for task in tasks:
        if groups[-1] and fill + task.matches[0].trials > size:
            groups.append([])
            fill = 0
        groups[-1].append(task)
        fill += task.matches[0].trials
    return groups


def _play_grouped(tasks: Sequence[Task], backend: Backend,
                  tick: Callable[[int], None] | None) -> list[Counts]:
    """:func:`play_cells` on the batched engine: the cells in groups of a batch's trials."""
    out: list[Counts] = []
    groups = _groups(tasks, backend.workers)
    for batch in _chunks(groups, max(1, backend.workers)):
        for counts in backend.map(count_tasks, batch):
            out.extend(counts)
            if tick is not None:
                tick(sum(c.trials for c in counts))
    return out


@dataclass(frozen=True)
class Trained:
    """A keeper trained against one opponent: its checkpoint and its save rate in each stretch
    of its training (a learning curve)."""

    checkpoint: bytes
    curve: list[Counts]
    stats: dict[str, Any]


def train_task(task: Task) -> Trained:
    """A worker: the learning task's checkpoint and counts, without its records."""
    result = run_task(task)
    curve = [Counts(len(m.rows), sum(r["outcome"] != "goal" for r in m.rows),
                    sum(r["outcome"] in MISSES for r in m.rows))
             for m in sorted(result.matches, key=lambda m: m.index)]
    return Trained(result.checkpoint, curve, result.stats)


def train_keeper(env_kwargs: Mapping[str, Any], keeper: AgentPayload, opponent: AgentPayload,
                 trials: int, seeds: Callable[[int], int], backend: Backend | None,
                 stretch: int = 5000, role: str = "keeper") -> Trained:
    """Train ``keeper`` (an agent of ``role``: a keeper unless told) from its payload against
    ``opponent`` for ``trials`` trials, in stretches of ``stretch`` trials whose seeds are
    ``seeds(k)``; one task, on one worker.  A learning kicker's curve counts the keeper's
    saves all the same."""
    if trials < 1:
        raise ValueError(f"training trials must be at least 1, got {trials!r}")
    sizes = [min(stretch, trials - s) for s in range(0, trials, stretch)]
    plans = tuple(MatchPlan(k, opponent, seeds(k), n) for k, n in enumerate(sizes))
    task = Task(f"train/{keeper.label}", dict(env_kwargs), role, keeper, True, plans)
    return (backend or SerialBackend()).map(train_task, [task])[0]


def learned_response(env_kwargs: Mapping[str, Any], keeper: AgentPayload,
                     opponent: AgentPayload, train_trials: int, eval_trials: int, seed: int,
                     backend: Backend | None, fresh_eval_trials: int = 0) -> dict[str, Any]:
    """A keeper trained from its payload against ``opponent`` for ``train_trials`` trials, then
    evaluated frozen against it for ``eval_trials``: the counts of both, as plain data.  Seeds
    derive from ``seed`` by name.  With ``fresh_eval_trials``, a second evaluation on other
    trials (``fresh_eval``): what to report if this keeper is chosen on its first one."""
    trained = train_keeper(env_kwargs, keeper, opponent, train_trials,
                           lambda k: derive_seed(seed, "train", k), backend)
    frozen = replace(keeper, label=f"{keeper.label}-trained", checkpoint=trained.checkpoint)
    cells = [Cell(frozen, opponent, eval_trials, derive_seed(seed, "eval"))]
    if fresh_eval_trials:
        cells.append(Cell(frozen, opponent, fresh_eval_trials, derive_seed(seed, "fresh eval")))
    counts = play_cells(env_kwargs, cells, backend)
    out = {"keeper": keeper.spec, "args": dict(keeper.args), "opponent": opponent.label,
           "train_trials": train_trials, "seed": seed,
           "curve": [[c.trials, c.saves] for c in trained.curve],
           "eval": _plain(counts[0]), "stats": trained.stats}
    if fresh_eval_trials:
        out["fresh_eval"] = _plain(counts[1])
    return out


def _plain(counts: Counts) -> dict[str, int]:
    return {"trials": counts.trials, "saves": counts.saves, "misses": counts.misses}
