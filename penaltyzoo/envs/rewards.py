"""Named keeper reward schemes.  The kicker's reward is the opposite outcome (env option)."""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Protocol

from penaltyzoo.core.registry import Registry
from penaltyzoo.sim.state import SimState

# r_trial of the thesis's section 3.2: -500 for a goal, +500 for a capture, nothing else.
SPARSE_OUTCOME_REWARDS: dict[str, float] = {
    "goal": -500.0, "save": 500.0, "parried": 0.0, "post": 0.0, "wide": 0.0,
    "stopped": 0.0, "timeout": 0.0,
}

def distance_to_ball_line(state: tuple[float, ...]) -> float:
    """Distance from the keeper's centre to the line through the ball along its velocity.

    NaN while the ball is at rest: before the kick the line does not exist.
    """
    bx, by, vx, vy, kx, ky = state[:6]
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return math.nan
    return abs((kx - bx) * vy - (ky - by) * vx) / speed


class RewardScheme(Protocol):
    """A keeper reward: ``reset()`` at the start of a trial, then a reward for each cycle from
    the state after it and the outcome (None until the referee ends the trial).  A scheme is
    made by ``factory(outcome_rewards=..., shaping_scale=...)``."""

    def reset(self) -> None: ...

    def __call__(self, state: SimState, outcome: str | None) -> float: ...


class OutcomeReward:
    """``sparse``: the outcome reward only (the thesis's r_trial unless ``outcome_rewards``
    says otherwise)."""

    def __init__(self, outcome_rewards: Mapping[str, float] | None = None,
                 shaping_scale: float = 100.0) -> None:
        rewards = dict(SPARSE_OUTCOME_REWARDS)
        for key, value in (outcome_rewards or {}).items():
            if key not in rewards:
                raise ValueError(
                    f"outcome_rewards: unknown outcome {key!r}; valid: {', '.join(rewards)}")
            rewards[key] = float(value)
        self.outcome_rewards = rewards
        self.shaping_scale = float(shaping_scale)

    def reset(self) -> None:
        return None

    def __call__(self, state: SimState, outcome: str | None) -> float:
        return 0.0 if outcome is None else self.outcome_rewards[outcome]


class ShapedReward(OutcomeReward):
    """``shaped``: equation 7 of the thesis, the outcome reward plus ``shaping_scale`` x the
    decrease of the keeper's distance to the ball's line."""

    def __init__(self, outcome_rewards: Mapping[str, float] | None = None,
                 shaping_scale: float = 100.0) -> None:
        super().__init__(outcome_rewards, shaping_scale)
        self._previous = math.nan

    def reset(self) -> None:
        self._previous = math.nan

    def __call__(self, state: SimState, outcome: str | None) -> float:
        reward = 0.0
        current = distance_to_ball_line(state) if outcome != "save" else math.nan
        if not (math.isnan(current) or math.isnan(self._previous)):
            reward = self.shaping_scale * (self._previous - current)
        self._previous = current
        if outcome is not None:
            reward += self.outcome_rewards[outcome]
        return reward


KEEPER_REWARDS: dict[str, type] = {"sparse": OutcomeReward, "shaped": ShapedReward}


def _a_factory(name: str, obj: object) -> type:
    if not callable(obj):
        raise ValueError(f"keeper_reward {name!r} is a {type(obj).__name__}, not a reward "
                         "class (called with outcome_rewards and shaping_scale)")
    return obj  # type: ignore[return-value]


# reward schemes by name: built in, registered, and plug-ins' (group penaltyzoo.rewards)
REWARD_REGISTRY: Registry[type] = Registry("keeper_reward", "penaltyzoo.rewards", KEEPER_REWARDS,
                                           _a_factory)


def make_keeper_reward(name: str, outcome_rewards: Mapping[str, float] | None = None,
                       shaping_scale: float = 100.0) -> RewardScheme:
    """The reward scheme ``name``, checked against the :class:`RewardScheme` contract."""
    scheme = REWARD_REGISTRY.get(name)(outcome_rewards=outcome_rewards,
                                       shaping_scale=shaping_scale)
    if not (callable(scheme) and callable(getattr(scheme, "reset", None))):
        raise ValueError(f"keeper_reward {name!r} made a {type(scheme).__name__}, which has "
                         "no reset() and __call__(state, outcome)")
    return scheme
