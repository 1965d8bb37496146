"""The run-up plan keeper (``plan``): one of its actions held for a few of the cycles before the
ball moves, then a base keeper (the oracle), which reacts to the shot.

The keeper of a scenario with a run-up moves blind: the shot is hidden until the ball is struck,
so whatever it does then is a plan fixed in advance.  The plans "action ``a`` for ``hold``
cycles from cycle ``start``" span where it stands and how fast it moves when the ball is struck,
which is all the run-up decides; the oracle's reaction to the moving ball is the physical limit
of what follows.  :mod:`penaltyzoo.league.game.game_value` plays a grid of them against every pure
shot to measure a scenario's value without learning.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from penaltyzoo.envs.actions import plan_label
from penaltyzoo.play.agent import AgentContext, BaseAgent, make_agent
from penaltyzoo.play.batch_acting import acts_in_batch


class PlanKeeper(BaseAgent):
    """Keeper action ``action`` (an index into the keeper's action set) in cycles ``start`` to
    ``start + hold - 1`` of the trial while the ball is at rest, the base keeper (``base``, a spec,
    with ``base_args``) otherwise.  The oracle as base holds its ground before the kick, so a
    plan with ``start = 0`` leaves the keeper standing where the dash took it."""

    role = "keeper"

    def __init__(self, action: int = 0, hold: int = 0, start: int = 0, base: str = "oracle",
                 base_args: Mapping[str, Any] | None = None) -> None:
        super().__init__()
        for key, value, least in (("action", action, 0), ("hold", hold, 0), ("start", start, 0)):
            if isinstance(value, bool) or not isinstance(value, int | np.integer) or value < least:
                raise ValueError(f"plan keeper: {key} must be an integer >= {least}, "
                                 f"got {value!r}")
        self.action, self.hold, self.start = int(action), int(hold), int(start)
        self.base = make_agent(base, "keeper", **dict(base_args or {}))
        self.name = "plan"
        self.cycle = 0

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        actions = context.keeper_actions
        if not 0 <= self.action < len(actions):
            raise ValueError(f"plan keeper: action must index the keeper's action set, "
                             f"[0, {len(actions)}), got {self.action}")
        self.name = plan_label(actions[self.action], self.hold, self.start)
        self.base.setup(context)

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        cycle, self.cycle = self.cycle, self.cycle + 1
        state = info["state"]
        blind = state[2] == 0.0 and state[3] == 0.0          # the ball is not moving yet
        if blind and self.start <= cycle < self.start + self.hold:
            return self.action
        return self.base.act(observation, info)

    @property
    def batch_ready(self) -> bool:
        """It acts in batch where its base keeper does."""
        return acts_in_batch(self.base)

    def act_batch(self, observations: np.ndarray, infos: Mapping[str, Any]) -> np.ndarray:
        """:meth:`act` of every game of a batch: a game's cycle is ``infos["cycle"]`` (the
        keeper acts once a cycle from cycle 0, so it is the count :meth:`act` keeps)."""
        base = np.asarray(self.base.act_batch(observations, infos))
        state, cycle = np.asarray(infos["state"]), np.asarray(infos["cycle"])
        blind = (state[:, 2] == 0.0) & (state[:, 3] == 0.0)
        planned = blind & (cycle >= self.start) & (cycle < self.start + self.hold)
        return np.where(planned, self.action, base)

    def end_trial(self, record: Mapping[str, Any]) -> None:
        self.cycle = 0
        self.base.end_trial(record)
