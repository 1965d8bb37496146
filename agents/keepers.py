"""Scripted keepers: the ``oracle`` (the physical limit), ``still``, ``random`` and ``guess`` (an
oracle that commits to a side during the run-up)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from penaltyzoo.play.agent import AgentContext, BaseAgent, make_agent


class RandomKeeper(BaseAgent):
    """Uniformly random actions (BaseAgent's default)."""

    name = "random"
    role = "keeper"


class StillKeeper(BaseAgent):
    """Stays where it is: the ``stay`` action where the set has one; otherwise the two gentlest
    opposite dashes in turn, which keep it within a few centimetres of its start."""

    name = "still"
    role = "keeper"

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        actions = context.keeper_actions
        stay = [i for i, a in enumerate(actions) if a.power == 0.0]
        if stay:
            self.cycle_actions = [stay[0]]
        else:
            gentlest = min(a.power for a in actions)
            self.cycle_actions = [i for i, a in enumerate(actions) if a.power == gentlest]
        self.turn = 0

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> int:
        self.turn += 1
        return self.cycle_actions[self.turn % len(self.cycle_actions)]

    def end_trial(self, record: Mapping[str, Any]) -> None:
        self.turn = 0


class OracleKeeper(BaseAgent):
    """Knows the physics and sees the true state (``info["state"]``): each cycle it predicts
    where the ball's line of travel meets its own line of movement and takes the dash whose
    noise-free outcome — its position once the residual speed has decayed — lands nearest that
    point.  Before the kick it holds its ground: it does not know the shot.

    Its save rate against a kicker is the limit for a keeper with these actions; learning keepers
    are measured against it.
    """

    name = "oracle"
    role = "keeper"

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        p = context.preset
        self.decay = p.player_decay
        # the y-acceleration each action gives a keeper facing the kicker (noise-free)
        accels = []
        for action in context.keeper_actions:
            power, direction = action.power, action.angle
            mag = min(abs(power) * p.effort * p.dash_power_rate * p.dash_rate(direction),
                      p.player_accel_max) * np.sign(power)
            accels.append(mag * np.sin(np.radians(direction)))
        self.accel_y = np.asarray(accels)
        self.speed_max = p.player_speed_max

    def target_y(self, state: tuple[float, ...]) -> float | None:
        bx, by, vx, vy, kx, ky = state[:6]
        if vx >= 0.0:                  # the ball is at rest or going away: nothing to cover
            return None
        return by + vy * (kx - bx) / vx

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> int:
        state = info["state"]
        target = self.target_y(state)
        ky, kvy = state[5], state[7]
        if target is None:
            target = ky - kvy * self.decay / (1.0 - self.decay)   # hold: cancel the drift
        v = np.clip(kvy + self.accel_y, -self.speed_max, self.speed_max)
        rest = ky + v + v * self.decay / (1.0 - self.decay)
        return int(np.argmin(np.abs(rest - target)))


class GuessingKeeper(BaseAgent):
    """A keeper that commits to ``guess_y`` (m, + = its left) during the run-up, then reacts.

    Until the ball moves, its base keeper (``base``, a spec; it must steer by
    ``info["state"]``, as the oracle does) is shown the ball already travelling toward
    ``(keeper_x, guess_y)``, so the base's own choice of dash carries it there; once the ball is
    struck the base sees the truth.  ``guess_y = 0`` is the base keeper itself.
    """

    role = "keeper"

    def __init__(self, guess_y: float = 0.0, base: str = "oracle",
                 base_args: Mapping[str, Any] | None = None) -> None:
        super().__init__()
        self.guess_y = float(guess_y)
        self.base = make_agent(base, "keeper", **dict(base_args or {}))
        self.name = f"guess[{self.guess_y:+g}]" if self.guess_y else self.base.name

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        self.base.setup(context)

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        state = info["state"]
        bx, by, bvx, bvy, kx = state[:5]
        if self.guess_y and bvx == 0.0 and bvy == 0.0 and bx > kx:
            # a phantom ball one metre a cycle toward the guessed point on the keeper's line
            phantom = (bx, by, -1.0, -(self.guess_y - by) / (kx - bx), *state[4:])
            info = {**info, "state": phantom}
        return self.base.act(observation, info)

    def end_trial(self, record: Mapping[str, Any]) -> None:
        self.base.end_trial(record)
