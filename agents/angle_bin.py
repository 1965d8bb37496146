"""The angle-bin keeper: a hand-written rule on the thesis's binned observation.

The thesis's keeper sees only a one-hot of the ball's (angle bin, distance bin) from the keeper
(:class:`penaltyzoo.envs.observations.ThesisObservation`): no velocity.  This rule dashes at
full power toward the side of the ball's angle bin and dithers (the gentlest dash left, then
right) while the ball is in the middle bin.  Its save rate is a lower bound on what that
observation allows, which ``penaltyzoo reproduce thesis`` reports as the binned ceiling.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np

from penaltyzoo.envs.actions import Action
from penaltyzoo.play.agent import AgentContext, BaseAgent


def _count(bins: int | Sequence[float]) -> int:
    """Bins given as a count or as their edges (the observation's two forms)."""
    return int(bins) if isinstance(bins, int | np.integer) else len(bins) - 1


def _dash_toward(actions: Sequence[Action], side: float, strongest: bool) -> int:
    """Index of the strongest (or gentlest) dash toward ``side`` (+1: +y, the keeper's left)."""
    toward = [i for i, a in enumerate(actions)
              if a.power > 0 and np.sign(np.sin(np.radians(a.angle))) == side]
    if not toward:
        raise ValueError(f"angle-bin keeper: the keeper's action set has no dash toward "
                         f"{'+y' if side > 0 else '-y'}; it needs sideways dashes both ways "
                         "(e.g. keeper_actions = 'thesis6')")
    pick = max if strongest else min
    return pick(toward, key=lambda i: actions[i].power)


class AngleBinKeeper(BaseAgent):
    """Full dash toward the side of the ball's angle bin; dither in the middle bin."""

    name = "angle-bin"
    role = "keeper"

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        observation = context.env_config.get("keeper_observation", "thesis")
        if observation != "thesis":
            raise ValueError(f"angle-bin keeper: needs keeper_observation 'thesis' (the binned "
                             f"one-hot it reads), got {observation!r}")
        options = context.env_config.get("observation_options", {})
        self.n_distance = _count(options.get("distance_bins", 5))
        n_angle = context.observation_space.shape[0] // self.n_distance
        self.middle = (n_angle - 1) / 2          # the middle bin's index (5 bins: 2)
        actions = context.keeper_actions
        self.full_left = _dash_toward(actions, 1.0, strongest=True)
        self.full_right = _dash_toward(actions, -1.0, strongest=True)
        self.dither = (_dash_toward(actions, 1.0, strongest=False),
                       _dash_toward(actions, -1.0, strongest=False))
        # Counted over the keeper's whole life, not per trial: the dither's phase carries on
        # from one trial to the next.
        self.turn = 0

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> int:
        angle_bin = int(np.argmax(observation)) // self.n_distance
        self.turn += 1
        if angle_bin > self.middle:
            return self.full_left
        if angle_bin < self.middle:
            return self.full_right
        return self.dither[0] if self.turn % 2 else self.dither[1]
