"""Scripted keepers: the ``oracle`` (the physical limit), ``still``, ``random`` and ``guess`` (an
oracle that commits to a side during the run-up)."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from penaltyzoo.agents.kickers import MixtureKicker
from penaltyzoo.envs.actions import CATCH, DASH
from penaltyzoo.play.agent import AgentContext, BaseAgent, make_agent
from penaltyzoo.play.oracle_reaction import OracleReaction
from penaltyzoo.sim import catch

# two dashes whose resting points lie this close to the target (m) are equally good
_TIE = 1e-9


class RandomKeeper(BaseAgent):
    """Uniformly random actions (BaseAgent's default)."""

    name = "random"
    role = "keeper"


class StillKeeper(BaseAgent):
    """Stays where it is: the ``stay`` action where the set has one; otherwise the two gentlest
    opposite dashes in turn, which keep it within a few centimetres of its start.  It never
    catches."""

    name = "still"
    role = "keeper"

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        actions = context.keeper_actions
        dashes = [i for i, a in enumerate(actions) if a.kind == DASH]
        stay = [i for i in dashes if actions[i].power == 0.0]
        if stay:
            self.cycle_actions = [stay[0]]
        else:
            gentlest = min(actions[i].power for i in dashes)
            self.cycle_actions = [i for i in dashes if actions[i].power == gentlest]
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
    point.  Before the kick it holds its ground: it does not know the shot.  Where dashes tie
    (a keeper at rest with no stay action has only a left and a right one to hold it with) it
    draws one from its seeded generator, so that it favours neither side.

    With a catch in its action set it catches whenever the catch is certain: the preset's
    ``catch_probability`` is 1 and the ball, where it is now (the server judges the catch
    before the cycle's movement), lies in the catchable area.  A certain catch ends the trial,
    so the catch ban never stops it.

    Its save rate against a kicker is the limit for a keeper with these actions; learning keepers
    are measured against it.
    """

    name = "oracle"
    role = "keeper"

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        p = context.preset
        self.preset = p
        self.decay = p.player_decay
        self.speed_max = p.player_speed_max
        actions = context.keeper_actions
        # the y-acceleration each dash gives a keeper facing the kicker (noise-free)
        self.dash_index = np.asarray([i for i, a in enumerate(actions) if a.kind == DASH])
        self.accel_y = np.asarray([p.dash_accel(actions[i].power, actions[i].angle)[1]
                                   for i in self.dash_index])
        catches = [i for i, a in enumerate(actions) if a.kind == CATCH]
        self.catch_index = catches[0] if catches and p.catch_probability >= 1.0 else None
        self.catch_angle = actions[catches[0]].angle if catches else float("nan")
        self.reaction = OracleReaction(p, actions)

    def act_batch(self, observations: np.ndarray, infos: Mapping[str, Any]) -> np.ndarray:
        """:meth:`act` of every game of a batch (``infos["state"]`` a ``(k, 8)`` array):
        the same rule, vectorised (:class:`~penaltyzoo.play.oracle_reaction.OracleReaction`);
        ties are drawn from its generator too, in another order than one game at a time."""
        return self.reaction(np.asarray(infos["state"]).T, self.rng)

    def target_y(self, state: tuple[float, ...]) -> float | None:
        bx, by, vx, vy, kx, ky = state[:6]
        if vx >= 0.0:                  # the ball is at rest or going away: nothing to cover
            return None
        return by + vy * (kx - bx) / vx

    def catch_is_certain(self, state: tuple[float, ...]) -> bool:
        if self.catch_index is None:
            return False
        rx, ry = state[0] - state[4], state[1] - state[5]
        return catch.in_area(self.preset, rx, ry, catch.direction(self.preset, rx, ry,
                                                                   self.catch_angle))

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> int:
        state = info["state"]          # a SimState, or a tuple in its order (GuessingKeeper)
        if self.catch_is_certain(state):
            return self.catch_index
        target = self.target_y(state)
        ky, kvy = state[5], state[7]
        if target is None:
            target = ky - kvy * self.decay / (1.0 - self.decay)   # hold: cancel the drift
        v = np.clip(kvy + self.accel_y, -self.speed_max, self.speed_max)
        miss = np.abs(ky + v + v * self.decay / (1.0 - self.decay) - target)
        best = np.flatnonzero(miss <= miss.min() + _TIE)
        pick = best[0] if len(best) == 1 else best[self.rng.integers(len(best))]
        return int(self.dash_index[pick])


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


class MixtureKeeper(MixtureKicker):
    """A weighted mix of other keepers, one drawn per trial (``components`` as the mixture
    kicker's): a matrix game's mixed keeper, e.g. ``V_grid``'s Nash mixture of plans."""

    role = "keeper"
