"""What a worker does: play one agent's matches, as a pure function of its inputs.

A :class:`Task` names an agent (spec, arguments, checkpoint bytes) and the matches it plays, in
order, each against a frozen opponent with its own seed.  A learning task plays its matches
learning as it goes and returns its agent's new checkpoint (and its weights alone, for a
snapshot, if the agent can save them: :func:`frozen_bytes`); an evaluation task plays with
learning off.  Nothing here reads the league's state or the clock, and every random draw comes
from the seeds in the task, so running a task again (on another worker, another backend, after a
worker died) gives the same result.  That is what makes a league deterministic.

A learner that trains on batched games (``learn_against(env_kwargs, opponent, trials, seed)``,
the deep learners of ``penaltyzoo.agents.deep_br``) plays its learning matches there instead:
the same trials (trial ``t`` seeded ``trial_seed(seed, t)``), their records returned alike.

Checkpoints travel as bytes, not paths, so a worker on another machine (Ray) needs no shared
file system.  A failure inside a task (a plug-in that raises, a checkpoint that does not load)
is raised as a :class:`TaskError` that names the task, the player at fault (its spec and league
member), the match and the trial, and the league's own name of the checkpoint.
"""

from __future__ import annotations

import tempfile
import traceback
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.action_check import check_kicker_action
from penaltyzoo.play.agent import Agent, build_agent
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


def checkpoint_bytes(agent: Agent) -> bytes:
    """``agent.save`` into memory."""
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / "agent.ckpt"
        agent.save(path)
        return path.read_bytes()


def frozen_bytes(agent: Agent) -> bytes | None:
    """What a frozen snapshot of ``agent`` needs, in memory: an agent that can save its
    weights alone (``save_weights(path)``: no replay, no optimiser) does; None for the others,
    whose snapshot is their whole checkpoint."""
    save = getattr(agent, "save_weights", None)
    if not callable(save):
        return None
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / "agent.ckpt"
        save(path)
        return path.read_bytes()


def load_bytes(agent: Agent, data: bytes, name: str = "") -> None:
    """``agent.load`` from memory; an error names the checkpoint ``name`` (the league's
    file), not the temporary copy."""
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / (name or "agent.ckpt")
        path.write_bytes(data)
        try:
            agent.load(path)
        except Exception as err:
            if not name:
                raise
            text = str(err).replace(str(path), f"checkpoints/{name}")
            raise type(err)(text) if _plain(err) else ValueError(text) from None


def _plain(err: Exception) -> bool:
    """Whether ``type(err)(message)`` rebuilds an error of its kind."""
    try:
        type(err)("x")
    except Exception:
        return False
    return True


def reseed(agent: Agent, seed: int) -> None:
    """Fresh randomness for a frozen agent: a checkpoint restores its generator too, and two
    matches against one snapshot must not replay the same draws.  In place, because an agent's
    parts may share its generator (the DQN keeper's replay does)."""
    rng = getattr(agent, "rng", None)
    if isinstance(rng, np.random.Generator):
        rng.bit_generator.state = np.random.default_rng(seed).bit_generator.state


def build(payload: AgentPayload, role: str, env: raw_env, frozen: bool,
          seed: int | None = None) -> Agent:
    """The agent a payload describes, set up against ``env``, its checkpoint loaded; a frozen
    agent is put in evaluation mode and, with ``seed``, reseeded.  A frozen agent without a
    checkpoint (a scripted entry) is set up with ``seed`` itself, so generators it keeps inside
    (a mixture kicker's members) are fresh for every match too."""
    setup_seed = seed if frozen and seed is not None and payload.checkpoint is None else (
        payload.setup_seed)
    agent = build_agent(payload.spec, role, env, setup_seed, **dict(payload.args))
    if payload.checkpoint is not None:
        load_bytes(agent, payload.checkpoint, payload.checkpoint_name)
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


def _check_first_shot(payload: AgentPayload, env: raw_env, where: _Where) -> None:
    """A kicker's first shot against the env's action set, before any trial counts, on a copy
    (the kicker that plays keeps its draws).  Here in the worker, not at config load: a
    plug-in's code runs only where its hang, exit or exception is contained and named."""
    where.doing = f"checking the first shot of {payload.describe('kicker')}, before trial 0"
    copy = build(payload, "kicker", env, frozen=True, seed=0)
    where.player(copy, payload, "kicker")
    check_kicker_action(copy, env)


def run_task(task: Task) -> TaskResult:
    """Play the task's matches in order; the worker's entry point."""
    where = _Where(task)
    try:
        return _play_task(task, where)
    except Exception as err:
        raise where.error(err) from err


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


def _play_task(task: Task, where: _Where) -> TaskResult:
    env = raw_env(**dict(task.env))
    other = "kicker" if task.role == "keeper" else "keeper"
    where.doing = f"building {task.agent.describe(task.role)}"
    agent = build(task.agent, task.role, env, frozen=not task.learn)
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
    checkpoint = checkpoint_bytes(agent) if task.learn else None
    frozen = frozen_bytes(agent) if task.learn else None
    env.close()
    return TaskResult(task.task_id, results, checkpoint, stats, frozen)
