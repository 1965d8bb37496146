"""A learning kicker: a multi-armed bandit over the env's discrete shots (aim points x powers).

The kicker shoots once per trial, so its whole problem is which shot to take: a bandit.  Each
arm keeps a (discounted) count of shots and of goals; the policy turns those into a choice
(``thompson``, ``ucb`` or ``epsilon``: :mod:`penaltyzoo.agents.arm_choice`, shared with the
plan-bandit keeper).

``discount`` < 1 forgets old shots geometrically (every count is multiplied by it before each
update), which keeps the kicker following a keeper that is itself learning; 1 keeps them all.
``contextual=True`` keeps one table per distinct observation (rounded to ``context_decimals``):
the kicker observes the keeper's position and the run-up before it shoots.  At the kick the
keeper is always on its line, so one table is the default.

With ``train(False)`` (a frozen league entry, an evaluation) the kicker stops learning and takes
its best arm by posterior mean (``frozen_policy="greedy"``, a pure strategy: the league's Nash
mixture does the mixing) or keeps sampling its policy (``"sample"``, a mixed strategy).
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.agents.arm_choice import ArmPolicy, ArmPolicyHolder
from penaltyzoo.core.files import atomic_write_text
from penaltyzoo.play.agent import AgentContext, BaseAgent, corrupt_checkpoint, read_json_checkpoint

CHECKPOINT_FORMAT = "penaltyzoo-bandit-kicker"


class BanditKicker(ArmPolicyHolder, BaseAgent):
    """A bandit kicker over the env's ``kicker_actions="aim"`` shots."""

    name = "bandit"
    role = "kicker"

    def __init__(self, policy: str = "thompson", epsilon: float = 0.1, ucb_c: float = 1.0,
                 discount: float = 1.0, prior: tuple[float, float] | list[float] = (1.0, 1.0),
                 contextual: bool = False, context_decimals: int = 1,
                 frozen_policy: str = "greedy") -> None:
        super().__init__()
        self.arms = ArmPolicy(policy, epsilon, ucb_c, discount, prior, frozen_policy)
        if isinstance(context_decimals, bool) or not isinstance(context_decimals, int):
            raise ValueError(f"bandit context_decimals must be an integer, got "
                             f"{context_decimals!r}")
        self.contextual, self.context_decimals = bool(contextual), context_decimals
        self.n_arms = 0
        self.tables: dict[str, np.ndarray] = {}   # context key -> [[shots], [goals]] per arm
        self.trials = 0
        self._goal_threshold = 0.0

    # ------------------------------------------------------------------ setup
    def setup(self, context: AgentContext) -> None:
        if not isinstance(context.action_space, gym.spaces.Discrete):
            raise ValueError(
                "the bandit kicker needs a discrete set of shots: make the env with "
                f"kicker_actions='aim' (got action space {context.action_space})")
        super().setup(context)
        self.n_arms = int(context.action_space.n)
        self.tables = {}
        self.trials = 0
        # a goal is any reward above the midpoint of the env's goal and no-goal rewards
        rewards = dict(context.env_config.get("kicker_rewards") or {"goal": 1.0, "other": -1.0})
        self._goal_threshold = (float(rewards["goal"]) + float(rewards["other"])) / 2.0

    def _key(self, observation: np.ndarray) -> str:
        if not self.contextual:
            return "-"
        values = np.round(np.asarray(observation, dtype=float), self.context_decimals) + 0.0
        return ",".join(f"{v:g}" for v in values.ravel())

    def _table(self, key: str) -> np.ndarray:
        if key not in self.tables:
            self.tables[key] = np.zeros((2, self.n_arms))
        return self.tables[key]

    @property
    def policy(self) -> str:
        return self.arms.policy

    # ------------------------------------------------------------------ acting
    def means(self, observation: np.ndarray | None = None) -> np.ndarray:
        """Posterior mean scoring rate of every arm (the prior's mean for untried arms); with
        no observation, over every context's shots together."""
        if observation is not None:
            return self.arms.means(self._table(self._key(observation)))
        return self.arms.means(sum(self.tables.values(), np.zeros((2, self.n_arms))))

    def act(self, observation: np.ndarray, info: Mapping[str, Any] | None = None) -> int:
        if self.context is None:
            raise RuntimeError("bandit kicker: setup() was not called")
        return self.arms.choose(self._table(self._key(observation)), self.rng, self.training)

    def act_batch(self, observations: np.ndarray, infos: Mapping[str, Any] | None = None
                  ) -> list[int]:
        """:meth:`act` of each trial of a batch, in order (a frozen kicker learns nothing in
        between, so these are the shots trial-by-trial play gives)."""
        return [self.act(observation) for observation in observations]

    # ------------------------------------------------------------------ learning
    def learn(self, observation, action, reward, next_observation, terminated, truncated) -> None:
        if not self.training:
            return
        arm = int(action)
        if not 0 <= arm < self.n_arms:
            raise ValueError(f"bandit kicker: action {action!r} is not one of its "
                             f"{self.n_arms} shots")
        self.arms.update(self._table(self._key(observation)), arm,
                         float(reward) > self._goal_threshold)

    def end_trial(self, record: Mapping[str, Any]) -> None:
        if self.training:
            self.trials += 1

    def stats(self) -> dict[str, Any]:
        mean = self.means()
        best = int(np.argmax(mean)) if self.n_arms else -1
        action = self.context.kicker_actions[best] if self.context and best >= 0 else None
        shot = None if action is None else (action.angle, action.power)
        return {"trials": self.trials, "best_arm": best, "best_mean": float(mean.max())
                if self.n_arms else math.nan, "best_shot": shot}

    # ------------------------------------------------------------------ checkpoints
    def save(self, path: str | Path) -> None:
        """The tables, counters and random state as JSON, written atomically and durably."""
        payload = {"format": CHECKPOINT_FORMAT, "version": 1, "n_arms": self.n_arms,
                   "policy": self.policy, "trials": self.trials,
                   "tables": {k: v.tolist() for k, v in self.tables.items()},
                   "rng": self.rng.bit_generator.state}
        atomic_write_text(Path(path), json.dumps(payload))

    def load(self, path: str | Path) -> None:
        what = "bandit kicker checkpoint"
        payload = read_json_checkpoint(path, CHECKPOINT_FORMAT, what)
        try:
            tables = {str(k): np.asarray(v, dtype=float) for k, v in payload["tables"].items()}
            trials = int(payload["trials"])
            rng_state = payload["rng"]
        except (ValueError, KeyError, TypeError, AttributeError) as err:
            raise corrupt_checkpoint(path, what, err) from None
        if payload["n_arms"] != self.n_arms:
            raise ValueError(f"checkpoint {path} has {payload['n_arms']} shots; this kicker's "
                             f"env has {self.n_arms}")
        self.tables, self.trials = tables, trials
        self.rng.bit_generator.state = rng_state
