"""What a worker does: play one agent's matches, as a pure function of its inputs.

A :class:`Task` names an agent (spec, arguments, checkpoint bytes) and the matches it plays, in
order, each against a frozen opponent with its own seed.  A learning task plays its matches
learning as it goes and returns its agent's new checkpoint (and its weights alone, for a
snapshot, if the agent can save them: ``checkpoint_bytes.frozen_bytes``); an evaluation task
plays with learning off.  Nothing here reads the league's state or the clock, and every random
draw comes from the seeds in the task, so running a task again (on another worker, another
backend, after a worker died) gives the same result.  That is what makes a league deterministic.

A learner that trains on batched games (``learn_against(env_kwargs, opponent, trials, seed)``,
the deep learners of ``penaltyzoo.agents.deep_br``) plays its learning matches there instead:
the same trials (trial ``t`` seeded ``trial_seed(seed, t)``), their records returned alike.

Checkpoints travel as bytes, not paths, so a worker on another machine (Ray) needs no shared
file system.  A checkpoint may have side files (the DQN keeper's replay segments): they travel
with it (``AgentPayload.files``), and a learning task saves its agent incrementally
(:func:`penaltyzoo.train.agent_checkpoint.save_agent`) as ``Task.save_as`` into the folder it
loaded it from, so it hands back only the side files it wrote (``TaskResult.files``, each with
its SHA-256 in ``TaskResult.side``): a learner's checkpoint costs what it learned, not all it
holds.  A failure inside a task (a plug-in that raises, a checkpoint that does not load)
is raised as a :class:`TaskError` that names the task, the player at fault (its spec and league
member), the match and the trial, and the league's own name of the checkpoint.
"""

from __future__ import annotations

import copy
import traceback
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.league.workers.checkpoint_bytes import (
    frozen_bytes,
    learner_folder,
    load_bytes,
    saved_learner,
)
from penaltyzoo.play.action_check import check_kicker_action
from penaltyzoo.play.agent import Agent, Factories, agent_context, build_agent, instantiate
from penaltyzoo.play.batch_acting import ENGINES
from penaltyzoo.play.batch_match import BATCH, Pairing, PerGameCopies, batch_player, play_matches
from penaltyzoo.play.match import Match


@dataclass(frozen=True)
class AgentPayload:
    """An agent as a worker builds it: ``label`` is its name in the trial records."""

    label: str
    spec: str
    args: Mapping[str, Any] = field(default_factory=dict)
    checkpoint: bytes | None = None
    setup_seed: int = 0
    member: str = ""               # the league member it comes from (for errors)
    checkpoint_name: str = ""      # the league's file of ``checkpoint`` (for errors)
    files: Mapping[str, bytes] = field(default_factory=dict)    # its side files, by name

    def describe(self, role: str) -> str:
        member = f", league member {self.member!r}" if self.member else ""
        return f"{role} {self.label!r} (spec {self.spec!r}{member})"


@dataclass(frozen=True)
class MatchPlan:
    index: int                 # the match's position in its generation: results apply in it
    opponent: AgentPayload
    seed: int
    trials: int


@dataclass(frozen=True)
class Task:
    task_id: str
    env: Mapping[str, Any]
    role: str                  # the task agent's role: "keeper" or "kicker"
    agent: AgentPayload
    learn: bool
    matches: tuple[MatchPlan, ...]
    save_as: str = ""          # a learning task's name for its agent's new checkpoint
    engine: str = "scalar"     # one of ENGINES; a learning task plays on the scalar path

    def describe(self) -> str:
        """The task and its players, for errors."""
        other = "kicker" if self.role == "keeper" else "keeper"
        rivals = "; ".join(dict.fromkeys(m.opponent.describe(other) for m in self.matches))
        return f"league task {self.task_id}: {self.agent.describe(self.role)} against {rivals}"


class TaskError(RuntimeError):
    """A league task failed; the message names where."""


@dataclass
class MatchResult:
    index: int
    keeper: str
    kicker: str
    rows: list[dict[str, Any]]      # the env's trial records, each with its seed


@dataclass
class TaskResult:
    task_id: str
    matches: list[MatchResult]
    checkpoint: bytes | None = None
    stats: dict[str, Any] = field(default_factory=dict)
    frozen: bytes | None = None     # the learner's weights only, for a snapshot (or None)
    side: dict[str, str] = field(default_factory=dict)      # every side file it needs: SHA-256
    files: dict[str, bytes] = field(default_factory=dict)   # those of them this task wrote


def reseed(agent: Agent, seed: int) -> None:
    """Fresh randomness for a frozen agent: a checkpoint restores its generator too, and two
    matches against one snapshot must not replay the same draws.  In place, because an agent's
    parts may share its generator (the DQN keeper's replay does)."""
    rng = getattr(agent, "rng", None)
    if isinstance(rng, np.random.Generator):
        rng.bit_generator.state = np.random.default_rng(seed).bit_generator.state


def build(payload: AgentPayload, role: str, env: raw_env, frozen: bool,
          seed: int | None = None, folder: Path | None = None,
          factories: Factories | None = None) -> Agent:
    """The agent a payload describes, set up against ``env``, its checkpoint loaded; a frozen
    agent is put in evaluation mode and, with ``seed``, reseeded.  A frozen agent without a
    checkpoint (a scripted entry) is set up with ``seed`` itself, so generators it keeps inside
    (a mixture kicker's members) are fresh for every match too.  ``folder``: where to load
    the checkpoint (a learner's, kept for its incremental save; else a temporary one)."""
    setup_seed = seed if frozen and seed is not None and payload.checkpoint is None else (
        payload.setup_seed)
    if factories is None:
        agent = build_agent(payload.spec, role, env, setup_seed, **dict(payload.args))
    else:                      # the same agent, its spec resolved once for the whole job
        agent = instantiate(factories(payload.spec, role), payload.spec, role, payload.args)
        agent.setup(agent_context(env, role, setup_seed))
    if payload.checkpoint is not None:
        load_bytes(agent, payload.checkpoint, payload.checkpoint_name, payload.files, folder)
    agent.train(not frozen)
    if frozen and seed is not None:
        reseed(agent, seed)
    return agent


class _Where:
    """Where a task is, for its error: who is being built or playing, and which trial."""

    def __init__(self, task: Task) -> None:
        self.task = task
        self.doing = "setting up"
        self.players: dict[int, str] = {}     # id(agent) -> its description

    def player(self, agent: Agent, payload: AgentPayload, role: str) -> None:
        self.players[id(agent)] = payload.describe(role)

    def error(self, err: Exception) -> TaskError:
        """``err`` as a TaskError that names the player whose code raised it (the innermost
        frame of one of the task's agents), the task and the trial."""
        culprit = None
        for frame, _ in traceback.walk_tb(err.__traceback__):
            owner = frame.f_locals.get("self")
            if owner is not None and id(owner) in self.players:
                culprit = self.players[id(owner)]
        by = f"{culprit} raised" if culprit else "raised"
        return TaskError(f"{self.task.describe()}: {by} {type(err).__name__}: {err} "
                         f"({self.doing})")


def _check_first_shot(payload: AgentPayload, env: raw_env, where: _Where,
                      factories: Factories | None = None) -> None:
    """A kicker's first shot against the env's action set, before any trial counts, on a copy
    (the kicker that plays keeps its draws).  Here in the worker, not at config load: a
    plug-in's code runs only where its hang, exit or exception is contained and named."""
    where.doing = f"checking the first shot of {payload.describe('kicker')}, before trial 0"
    copy = build(payload, "kicker", env, frozen=True, seed=0, factories=factories)
    where.player(copy, payload, "kicker")
    check_kicker_action(copy, env)


def run_task(task: Task) -> TaskResult:
    """Play the task's matches in order; the worker's entry point.  An evaluation task with
    ``engine = "batched"`` plays on the batched engine (:func:`plays_batched`), any other on
    the AEC env."""
    if task.engine not in ENGINES:
        raise ValueError(f"unknown engine {task.engine!r}; valid engines: {', '.join(ENGINES)}")
    if plays_batched(task):
        return run_evaluations([task])[0]
    where = _Where(task)
    try:
        with learner_folder(task.learn) as folder:
            return _play_task(task, where, folder)
    except Exception as err:
        raise where.error(err) from err


def plays_batched(task: Task) -> bool:
    """Whether ``task`` plays on the batched engine: an evaluation (nobody learns) asked to, in
    a game the batched engine plays (a kicker that may wait plays on the AEC env)."""
    return (task.engine == "batched" and not task.learn
            and not task.env.get("kicker_may_wait", False))


class _Frozen:
    """The frozen players of one :func:`run_evaluations`: a player with a checkpoint is built
    (and loaded) once, and each match or game plays a shallow copy of it with a generator of
    its own (what :func:`build` and :func:`reseed` give it, without loading it again); a
    scripted player is built afresh, its setup seeded."""

    def __init__(self, env: raw_env) -> None:
        self.env, self.factories = env, Factories()
        self.loaded: dict[tuple[Any, ...], Agent] = {}

    def __call__(self, payload: AgentPayload, role: str, seed: int | None) -> Agent:
        if payload.checkpoint is None:
            return build(payload, role, self.env, True, seed, factories=self.factories)
        key = (role, payload.label, payload.spec, repr(sorted(payload.args.items())),
               payload.checkpoint)
        if key not in self.loaded:
            self.loaded[key] = build(payload, role, self.env, True, None, factories=self.factories)
        clone = copy.copy(self.loaded[key])
        if seed is not None:
            clone.rng = np.random.default_rng(seed)
        return clone

    def copies(self, payload: AgentPayload, role: str, seed: int) -> Callable[[int], Agent]:
        """The maker of per-game copies of a player that cannot act in batch
        (:class:`~penaltyzoo.play.batch_match.PerGameCopies`), each with a seed of its own."""
        return lambda j: self(payload, role, derive_seed(seed, "copy", role, j))


def _pairings(task: Task, frozen: _Frozen, where: _Where) -> list[tuple[Pairing, MatchResult]]:
    """The task's matches as the batched engine plays them (the players of
    :func:`_play_task`, the task's agent reseeded for every match), each with its result,
    whose rows are still to come."""
    other = "kicker" if task.role == "keeper" else "keeper"
    kickers = [task.agent] if task.role == "kicker" else [m.opponent for m in task.matches]
    for payload in {p.label: p for p in kickers}.values():
        _check_first_shot(payload, frozen.env, where, frozen.factories)
    out = []
    for plan in task.matches:
        where.doing = f"building the players of match {plan.index}"
        seed = derive_seed(plan.seed, "agent")
        agent = frozen(task.agent, task.role, seed if task.agent.checkpoint else None)
        if task.agent.checkpoint is None:         # set up from its own seed, then reseeded
            reseed(agent, seed)
        opponent = frozen(plan.opponent, other, plan.seed)
        players = {task.role: (agent, task.agent), other: (opponent, plan.opponent)}
        for role, (player, payload) in players.items():
            where.player(player, payload, role)
        keeper, kicker = (batch_player(players[r][0],
                                       frozen.copies(players[r][1], r, plan.seed), r)
                          for r in ("keeper", "kicker"))
        seeds = [trial_seed(plan.seed, t) for t in range(plan.trials)]
        out.append((Pairing(keeper, kicker, seeds),
                    MatchResult(plan.index, players["keeper"][1].label,
                                players["kicker"][1].label, [])))
    return out


def run_evaluations(tasks: Sequence[Task]) -> list[TaskResult]:
    """Evaluation tasks of one game (:func:`plays_batched`) played together on the batched
    engine, their trials packed into one batch (:func:`~penaltyzoo.play.batch_match.
    play_matches`): each task's result, as :func:`run_task` gives it, in task order.  A worker's
    entry point: a league's evaluations in a few large batches rather than many small ones.

    A task with a player that cannot act in batch plays on the AEC env instead, trial by trial:
    the records the scalar path writes, at its speed (per-game copies of a player whose
    construction reads a folder, such as a league's Nash mixture, would cost more)."""
    if not tasks or any(not plays_batched(t) or t.env != tasks[0].env for t in tasks):
        raise ValueError("run_evaluations takes evaluation tasks with engine 'batched', all in "
                         "one game")
    total = sum(m.trials for t in tasks for m in t.matches)
    games = BatchedPenalty(max(1, min(BATCH, total)), **dict(tasks[0].env))
    frozen = _Frozen(games.game)
    results: list[TaskResult | list[tuple[Pairing, MatchResult]]] = []
    batched: list[int] = []
    for i, task in enumerate(tasks):
        where = _Where(task)
        try:
            pairs = _pairings(task, frozen, where)
            if any(isinstance(p, PerGameCopies) for pair, _ in pairs
                   for p in (pair.keeper, pair.kicker)):
                results.append(_play_task(task, where))
                continue
        except Exception as err:
            raise where.error(err) from err
        results.append(pairs)
        batched.append(i)
    _play_pairings(games, [tasks[i] for i in batched], [results[i] for i in batched])
    games.game.close()
    return [r if isinstance(r, TaskResult) else TaskResult(t.task_id, [m for _, m in r])
            for t, r in zip(tasks, results, strict=True)]


def _play_pairings(games: BatchedPenalty, tasks: Sequence[Task],
                   pairs: Sequence[list[tuple[Pairing, MatchResult]]]) -> None:
    """Every task's matches in one batch; each result gets its rows."""
    flat = [pair for task_pairs in pairs for pair in task_pairs]
    if not flat:
        return
    try:
        rows = play_matches(games, [pairing for pairing, _ in flat])
    except Exception as err:
        where = _Where(tasks[0])
        where.doing = (f"playing {len(tasks)} evaluation tasks on the batched engine "
                       f"({', '.join(t.task_id for t in tasks[:3])}...)")
        raise where.error(err) from err
    for (_, result), match_rows in zip(flat, rows, strict=True):
        result.rows = match_rows


def _play_match(task: Task, plan: MatchPlan, match: Match, where: _Where
                ) -> list[dict[str, Any]]:
    """A match's trials through the trial loop, each record with its seed."""
    rows = []
    for t in range(plan.trials):
        where.doing = f"match {plan.index}, trial {t} of {plan.trials}"
        seed = trial_seed(plan.seed, t)
        record = match.play(seed, learn=task.learn and task.role == "keeper",
                            learn_kicker=task.learn and task.role == "kicker")
        rows.append({"seed": seed, **record})
    return rows


def _play_task(task: Task, where: _Where, folder: Path | None = None
               ) -> TaskResult:
    env = raw_env(**dict(task.env))
    other = "kicker" if task.role == "keeper" else "keeper"
    where.doing = f"building {task.agent.describe(task.role)}"
    agent = build(task.agent, task.role, env, frozen=not task.learn, folder=folder)
    where.player(agent, task.agent, task.role)
    kickers = [task.agent] if task.role == "kicker" else [m.opponent for m in task.matches]
    for payload in {p.label: p for p in kickers}.values():
        _check_first_shot(payload, env, where)
    results = []
    for plan in task.matches:
        where.doing = f"building {plan.opponent.describe(other)} for match {plan.index}"
        opponent = build(plan.opponent, other, env, frozen=True, seed=plan.seed)
        where.player(opponent, plan.opponent, other)
        if not task.learn:
            reseed(agent, derive_seed(plan.seed, "agent"))
        keeper, kicker = (agent, opponent) if task.role == "keeper" else (opponent, agent)
        labels = ((task.agent.label, plan.opponent.label) if task.role == "keeper"
                  else (plan.opponent.label, task.agent.label))
        if task.learn and callable(getattr(agent, "learn_against", None)):
            where.doing = f"match {plan.index}, {plan.trials} trials on batched games"
            rows = list(agent.learn_against(task.env, opponent, plan.trials, plan.seed))
        else:
            rows = _play_match(task, plan, Match(env, keeper, kicker), where)
        results.append(MatchResult(plan.index, labels[0], labels[1], rows))
    where.doing = "saving the learner's checkpoint"
    stats = {}
    if task.learn and callable(getattr(agent, "stats", None)):
        stats = {k: v for k, v in agent.stats().items()
                 if v is None or isinstance(v, (int, float, str, bool))}
    saved = ({"checkpoint": None} if folder is None
             else saved_learner(agent, task.save_as, task.agent.files, folder))
    frozen = frozen_bytes(agent) if task.learn else None
    env.close()
    return TaskResult(task.task_id, results, stats=stats, frozen=frozen, **saved)
