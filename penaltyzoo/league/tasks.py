"""What a worker does: play one agent's matches, as a pure function of its inputs.

A :class:`Task` names an agent (spec, arguments, checkpoint bytes) and the matches it plays, in
order, each against a frozen opponent with its own seed.  A learning task plays its matches
learning as it goes and returns its agent's new checkpoint; an evaluation task plays with
learning off.  Nothing here reads the league's state or the clock, and every random draw comes
from the seeds in the task, so running a task again (on another worker, another backend, after a
worker died) gives the same result.  That is what makes a league deterministic.

Checkpoints travel as bytes, not paths, so a worker on another machine (Ray) needs no shared
file system.
"""

from __future__ import annotations

import tempfile
from collections.abc import Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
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


def checkpoint_bytes(agent: Agent) -> bytes:
    """``agent.save`` into memory."""
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / "agent.ckpt"
        agent.save(path)
        return path.read_bytes()


def load_bytes(agent: Agent, data: bytes) -> None:
    """``agent.load`` from memory."""
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / "agent.ckpt"
        path.write_bytes(data)
        agent.load(path)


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
        load_bytes(agent, payload.checkpoint)
    agent.train(not frozen)
    if frozen and seed is not None:
        reseed(agent, seed)
    return agent


def run_task(task: Task) -> TaskResult:
    """Play the task's matches in order; the worker's entry point."""
    env = raw_env(**dict(task.env))
    other = "kicker" if task.role == "keeper" else "keeper"
    agent = build(task.agent, task.role, env, frozen=not task.learn)
    results = []
    for plan in task.matches:
        opponent = build(plan.opponent, other, env, frozen=True, seed=plan.seed)
        if not task.learn:
            reseed(agent, derive_seed(plan.seed, "agent"))
        keeper, kicker = (agent, opponent) if task.role == "keeper" else (opponent, agent)
        labels = ((task.agent.label, plan.opponent.label) if task.role == "keeper"
                  else (plan.opponent.label, task.agent.label))
        match = Match(env, keeper, kicker)
        learn_keeper = task.learn and task.role == "keeper"
        learn_kicker = task.learn and task.role == "kicker"
        rows = []
        for t in range(plan.trials):
            seed = trial_seed(plan.seed, t)
            record = match.play(seed, learn=learn_keeper, learn_kicker=learn_kicker)
            rows.append({"seed": seed, **record})
        results.append(MatchResult(plan.index, labels[0], labels[1], rows))
    stats = {}
    if task.learn and callable(getattr(agent, "stats", None)):
        stats = {k: v for k, v in agent.stats().items()
                 if v is None or isinstance(v, (int, float, str, bool))}
    checkpoint = checkpoint_bytes(agent) if task.learn else None
    env.close()
    return TaskResult(task.task_id, results, checkpoint, stats)
