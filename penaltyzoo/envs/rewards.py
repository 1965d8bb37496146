"""Named keeper reward schemes.  The kicker's reward is the opposite outcome (env option)."""

from __future__ import annotations

import math
from collections.abc import Mapping

# r_trial of the thesis's section 3.2: -500 for a goal, +500 for a capture, nothing else.
SPARSE_OUTCOME_REWARDS: dict[str, float] = {
    "goal": -500.0, "save": 500.0, "parried": 0.0, "post": 0.0, "wide": 0.0,
    "stopped": 0.0, "timeout": 0.0,
}

KEEPER_REWARDS = ("sparse", "shaped")


def distance_to_ball_line(state: tuple[float, ...]) -> float:
    """Distance from the keeper's centre to the line through the ball along its velocity.

    NaN while the ball is at rest: before the kick the line does not exist.
    """
    bx, by, vx, vy, kx, ky = state[:6]
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return math.nan
    return abs((kx - bx) * vy - (ky - by) * vx) / speed


class KeeperReward:
    """``sparse``: the outcome reward only.  ``shaped``: equation 7 of the thesis, the outcome
    reward plus ``shaping_scale`` x the decrease of the keeper's distance to the ball's line."""

    def __init__(self, scheme: str = "sparse", outcome_rewards: Mapping[str, float] | None = None,
                 shaping_scale: float = 100.0) -> None:
        if scheme not in KEEPER_REWARDS:
            raise ValueError(
                f"unknown keeper_reward {scheme!r}; valid: {', '.join(KEEPER_REWARDS)}")
        rewards = dict(SPARSE_OUTCOME_REWARDS)
        for key, value in (outcome_rewards or {}).items():
            if key not in rewards:
                raise ValueError(
                    f"outcome_rewards: unknown outcome {key!r}; valid: {', '.join(rewards)}")
            rewards[key] = float(value)
        self.scheme = scheme
        self.outcome_rewards = rewards
        self.shaping_scale = float(shaping_scale)
        self._previous = math.nan

    def reset(self) -> None:
        self._previous = math.nan

    def __call__(self, state: tuple[float, ...], outcome: str | None) -> float:
        reward = 0.0
        if self.scheme == "shaped":
            current = distance_to_ball_line(state) if outcome != "save" else math.nan
            if not (math.isnan(current) or math.isnan(self._previous)):
                reward = self.shaping_scale * (self._previous - current)
            self._previous = current
        if outcome is not None:
            reward += self.outcome_rewards[outcome]
        return reward
