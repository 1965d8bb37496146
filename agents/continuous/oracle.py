"""The oracle with continuous dashes: the physical limit of ``keeper_actions = "continuous"``.

Like the six-dash oracle (``agents/keepers.py``) it sees the true state and acts on the
noise-free physics, one cycle ahead; what it may choose is any dash.  Each cycle it predicts the
ball's end-of-cycle positions until the ball crosses the goal line (HFO's referee judges
captures at the ends of cycles only, so a fast ball can pass between two of them) and takes the
dash whose resting point -- the keeper's position once the dash's speed has decayed -- lies
nearest one of them.  The dashes it weighs are every direction the server allows (multiples of
the preset's ``dash_angle_step``; every 5 degrees where it is 0) x ``power_steps`` powers; with
``dashes = "thesis6"`` only the thesis's six, through the same rule, so that the gain of the
continuous set is measured like for like.  Before the kick it holds its ground.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.envs.actions import keeper_action_set
from penaltyzoo.play.agent import AgentContext, BaseAgent

DASH_SETS = ("continuous", "thesis6")
_TIE = 1e-9
_HORIZON = 60      # cycles of ball prediction at most


def candidate_dashes(preset: Any, dashes: str, power_steps: int) -> np.ndarray:
    """The ``(power, direction)`` pairs the oracle weighs, shape (n, 2)."""
    if dashes == "thesis6":
        return np.array([(a.power, a.angle) for a in keeper_action_set("thesis6")])
    step = preset.dash_angle_step or 5.0
    directions = np.arange(-180.0 + step, 180.0 + 1e-9, step)
    powers = np.linspace(0.0, preset.max_power, power_steps)
    return np.array([(p, d) for d in directions for p in powers])


def ball_path(state: Any, decay: float) -> np.ndarray:
    """The ball's noise-free end-of-cycle positions before it crosses the goal line, (t, 2)."""
    x, y, vx, vy = state[0], state[1], state[2], state[3]
    out = []
    for _ in range(_HORIZON):
        x, y = x + vx, y + vy
        if x <= 0.0 or (vx * vx + vy * vy) < 1e-6:
            break
        out.append((x, y))
        vx, vy = vx * decay, vy * decay
    return np.asarray(out).reshape(-1, 2)


class ContinuousOracle(BaseAgent):
    """The oracle keeper of the continuous dash set (see the module's docstring)."""

    name = "oracle-continuous"
    role = "keeper"

    def __init__(self, dashes: str = "continuous", power_steps: int = 51) -> None:
        super().__init__()
        if dashes not in DASH_SETS:
            raise ValueError(f"dashes must be one of {list(DASH_SETS)}, got {dashes!r}")
        if not isinstance(power_steps, int) or power_steps < 2:
            raise ValueError(f"power_steps must be an integer >= 2, got {power_steps!r}")
        self.dashes, self.power_steps = dashes, power_steps
        if dashes != "continuous":
            self.name = f"oracle-continuous[{dashes}]"

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        if not isinstance(context.action_space, gym.spaces.Box):
            raise ValueError(f"{self.name} plays keeper_actions = 'continuous' (a Box), got "
                             f"{context.env_config.get('keeper_actions')!r}")
        p = context.preset
        self.decay, self.speed_max, self.ball_decay = p.player_decay, p.player_speed_max, (
            p.ball_decay)
        self.candidates = candidate_dashes(p, self.dashes, self.power_steps).astype(np.float32)
        self.accel = np.array([p.dash_accel(float(pw), float(d)) for pw, d in self.candidates])

    def resting_points(self, state: Any) -> np.ndarray:
        """Where each candidate dash leaves the keeper once its speed has decayed, (n, 2)."""
        v = np.array([state[6], state[7]]) + self.accel
        speed = np.hypot(v[:, 0], v[:, 1])
        v *= np.minimum(1.0, self.speed_max / np.maximum(speed, 1e-12))[:, None]
        return np.array([state[4], state[5]]) + v / (1.0 - self.decay)

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        state = info["state"]
        path = ball_path(state, self.ball_decay) if state[2] < 0.0 else np.empty((0, 2))
        if not len(path):                       # nothing coming: hold the current position
            path = np.array([[state[4], state[5]]])
        rest = self.resting_points(state)
        miss = np.min(np.hypot(rest[:, None, 0] - path[None, :, 0],
                               rest[:, None, 1] - path[None, :, 1]), axis=1)
        best = np.flatnonzero(miss <= miss.min() + _TIE)
        pick = best[0] if len(best) == 1 else best[self.rng.integers(len(best))]
        return self.candidates[pick].copy()
