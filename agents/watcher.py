"""A learning kicker that watches the keeper (``watcher``): tabular Q-learning over what it sees
during the run-up, for a kicker that may wait (the ``watching`` scenario).

Each cycle until it shoots the kicker sees the keeper's position, velocity and the cycles it has
left (``kicker_observation="watching"``), and either shoots or waits.  A shot ends its part of
the trial, so the value of a shot in a context is its expected reward, a contextual bandit's
arm; the value of the wait is what the best action of the next cycle is worth, learnt by
bootstrapping from it (Q-learning, undiscounted: the trial is a few cycles long).  The
observation is binned (the keeper's sideways position and velocity, the cycles left), and the
values are tables: the contexts that matter are few (the keeper has committed to a side or it
has not, and how long the kicker may still wait), and a table learns them in a few thousand
trials where a network would need many more.  The pitch's symmetry halves that again: every
transition is also learnt as its mirror image (``mirror``).

Values start at the goal's reward (optimism: every action is tried in every context it meets)
and each moves by ``max(1/n, step_min)`` toward its target, a sample average that keeps
following a keeper that changes.  ``epsilon`` of the actions in training are drawn at random
among the valid ones; frozen (``train(False)``) it takes its best valid action, ties at random.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.envs.timing import WAIT
from penaltyzoo.play.agent import (
    AgentContext,
    BaseAgent,
    atomic_write_text,
    corrupt_checkpoint,
    read_json_checkpoint,
)

CHECKPOINT_FORMAT = "penaltyzoo-watching-kicker"
# sideways position (m) and velocity (m/cycle) edges: a dash of the weakest power moves the
# keeper 0.08 m and 0.03 m/cycle in its first cycle, one of full power 0.24 m and 0.09 m/cycle
Y_EDGES = (-0.5, -0.15, -0.05, 0.05, 0.15, 0.5)
VY_EDGES = (-0.06, -0.02, 0.02, 0.06)


def _edges(values: Sequence[float], name: str) -> np.ndarray:
    edges = np.asarray(values, dtype=float)
    if edges.ndim != 1 or len(edges) < 1 or np.any(np.diff(edges) <= 0):
        raise ValueError(f"watching kicker: {name} must be increasing numbers, got {values!r}")
    if not np.allclose(edges, -edges[::-1]):
        raise ValueError(f"watching kicker: {name} must be symmetric about 0 (the mirror "
                         f"image of a context is a context), got {values!r}")
    return edges


def _mirror_actions(actions: Sequence[Any]) -> list[int]:
    """Each action's left-right reflection (aim points differ from their mirror's in the 14th
    digit, so the nearest angle of the same kind and power)."""
    return [min(range(len(actions)), key=lambda j, a=a: (actions[j].kind != a.kind,
                                                         actions[j].power != a.power,
                                                         abs(actions[j].angle + a.angle)))
            for a in actions]


class WatchingKicker(BaseAgent):
    """Q-learning over the binned ``watching`` observation and the env's shots and wait."""

    name = "watcher"
    role = "kicker"

    def __init__(self, epsilon: float = 0.1, step_min: float = 0.01,
                 y_edges: Sequence[float] = Y_EDGES, vy_edges: Sequence[float] = VY_EDGES,
                 mirror: bool = True) -> None:
        super().__init__()
        if not 0.0 <= float(epsilon) <= 1.0:
            raise ValueError(f"watching kicker: epsilon must be in [0, 1], got {epsilon!r}")
        if not 0.0 <= float(step_min) <= 1.0:
            raise ValueError(f"watching kicker: step_min must be in [0, 1], got {step_min!r}")
        self.epsilon, self.step_min, self.mirror = float(epsilon), float(step_min), bool(mirror)
        self.y_edges, self.vy_edges = _edges(y_edges, "y_edges"), _edges(vy_edges, "vy_edges")
        self.tables: dict[str, np.ndarray] = {}        # context -> [[values], [counts]]
        self.trials = 0
        self.n_actions, self.wait = 0, None

    # ------------------------------------------------------------------ setup
    def setup(self, context: AgentContext) -> None:
        config = context.env_config
        if (not isinstance(context.action_space, gym.spaces.Discrete)
                or config.get("kicker_observation") != "watching"):
            raise ValueError("the watching kicker needs the env's discrete shots and the "
                             "watching observation: kicker_actions='aim', "
                             "kicker_observation='watching' (the scenario 'watching')")
        super().setup(context)
        actions = context.kicker_actions
        self.n_actions = len(actions)
        self.wait = self.n_actions - 1 if actions[-1].kind == WAIT.kind else None
        self.mirror_action = _mirror_actions(actions)
        self.scale = (context.preset.half_goal, context.preset.player_speed_max,
                      max(int(config.get("run_up_cycles", 0)), 1))
        self.optimism = float(dict(config.get("kicker_rewards") or {}).get("goal", 1.0))
        self.tables, self.trials = {}, 0

    def _key(self, observation: np.ndarray) -> str:
        y_scale, vy_scale, run_up = self.scale
        y = int(np.searchsorted(self.y_edges, observation[1] * y_scale))
        vy = int(np.searchsorted(self.vy_edges, observation[3] * vy_scale))
        return f"{round(float(observation[4]) * run_up)},{y},{vy}"

    def _table(self, key: str) -> np.ndarray:
        if key not in self.tables:
            self.tables[key] = np.array([np.full(self.n_actions, self.optimism),
                                         np.zeros(self.n_actions)])
        return self.tables[key]

    def _valid(self, observation: np.ndarray) -> np.ndarray:
        """The actions valid where ``observation`` was seen: every shot, and the wait while
        cycles are left."""
        valid = np.ones(self.n_actions, dtype=bool)
        if self.wait is not None and float(observation[4]) <= 1e-6:
            valid[self.wait] = False
        return valid

    def values(self, observation: np.ndarray) -> np.ndarray:
        """The learnt value of every action where ``observation`` is seen (NaN: not valid)."""
        return np.where(self._valid(observation), self._table(self._key(observation))[0], np.nan)

    # ------------------------------------------------------------------ acting
    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> int:
        mask = info.get("action_mask")
        valid = (np.asarray(mask, dtype=bool)[:self.n_actions] if mask is not None
                 else self._valid(observation))
        choices = np.flatnonzero(valid)
        if self.training and self.rng.random() < self.epsilon:
            return int(self.rng.choice(choices))
        q = self._table(self._key(observation))[0][choices]
        best = choices[q >= q.max() - 1e-12]
        return int(best[0] if len(best) == 1 else self.rng.choice(best))

    # ------------------------------------------------------------------ learning
    def learn(self, observation, action, reward, next_observation, terminated, truncated) -> None:
        if not self.training:
            return
        target = float(reward)
        if not (terminated or truncated):       # a wait: what the next cycle is worth
            target += float(np.nanmax(self.values(next_observation)))
        self._update(observation, int(action), target)
        if self.mirror:
            m = self.context.mirror_observation
            self._update(m(np.asarray(observation)), self.mirror_action[int(action)], target)

    def _update(self, observation: np.ndarray, action: int, target: float) -> None:
        table = self._table(self._key(observation))
        table[1, action] += 1.0
        step = max(1.0 / table[1, action], self.step_min)
        table[0, action] += step * (target - table[0, action])

    def end_trial(self, record: Mapping[str, Any]) -> None:
        if self.training:
            self.trials += 1

    def stats(self) -> dict[str, Any]:
        return {"trials": self.trials, "contexts": len(self.tables)}

    # ------------------------------------------------------------------ checkpoints
    def save(self, path: str | Path) -> None:
        """The tables, counters and random state as JSON, written atomically and durably."""
        payload = {"format": CHECKPOINT_FORMAT, "version": 1, "n_actions": self.n_actions,
                   "trials": self.trials, "tables": {k: v.tolist() for k, v in self.tables.items()},
                   "rng": self.rng.bit_generator.state}
        atomic_write_text(Path(path), json.dumps(payload))

    def load(self, path: str | Path) -> None:
        what = "watching kicker checkpoint"
        payload = read_json_checkpoint(path, CHECKPOINT_FORMAT, what)
        try:
            tables = {str(k): np.asarray(v, dtype=float) for k, v in payload["tables"].items()}
            trials, rng_state, n = int(payload["trials"]), payload["rng"], payload["n_actions"]
        except (ValueError, KeyError, TypeError, AttributeError) as err:
            raise corrupt_checkpoint(path, what, err) from None
        if n != self.n_actions:
            raise ValueError(f"checkpoint {path} has {n} actions; this kicker's env has "
                             f"{self.n_actions}")
        self.tables, self.trials = tables, trials
        self.rng.bit_generator.state = rng_state
