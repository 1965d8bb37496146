"""Scripted kickers: the thesis's ``spread`` kicker and its variations.

A kicker chooses one shot per trial.  In the env's ``box`` action set the shot is
``[angle_deg, power]``; in the ``aim`` set a scripted kicker takes the discrete shot nearest to
the one it means (see :meth:`ScriptedKicker.shot`).  Angles are positive toward the keeper's
left (``penaltyzoo.core.sides``).
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.envs.inputs import BOX_TOLERANCE
from penaltyzoo.envs.timing import WAIT
from penaltyzoo.play.agent import AgentContext, BaseAgent, make_agent
from penaltyzoo.play.batch_acting import row_info


def _pair(value: Sequence[float], name: str) -> tuple[float, float]:
    try:
        lo, hi = (float(v) for v in value)
    except (TypeError, ValueError):
        raise ValueError(f"{name} must be [low, high], got {value!r}") from None
    if not (np.isfinite(lo) and np.isfinite(hi)):
        raise ValueError(f"{name} must be finite numbers [low, high], got [{lo}, {hi}]")
    if hi < lo:
        raise ValueError(f"{name} must have low <= high, got [{lo}, {hi}]")
    return lo, hi


def checked_power(power: float) -> float:
    """A scripted kicker's shot power, checked: in (0, 100]."""
    if not 0.0 < float(power) <= 100.0:
        raise ValueError(f"power must be in (0, 100], got {power!r}")
    return float(power)


class ScriptedKicker(BaseAgent):
    """Base of the scripted kickers: subclasses choose ``(angle_deg, power)`` in ``choose``."""

    role = "kicker"

    def choose(self) -> tuple[float, float]:
        raise NotImplementedError

    def reach(self) -> float | None:
        """The widest angle (degrees, either side) ``choose`` can return; None if unbounded."""
        return None

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        space, reach = context.action_space, self.reach()
        if isinstance(space, gym.spaces.Box) and reach is not None and (
                reach > float(space.high[0]) + BOX_TOLERANCE):
            # refused here rather than clipped at the shot: the kicker would not be the one
            # its config describes
            raise ValueError(f"kicker {self.name!r} shoots up to {reach:g} degrees, past the "
                             f"env's max_shot_angle of {float(space.high[0]):g}; narrow its "
                             "angles or raise the env's max_shot_angle")

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        return self.shot(*self.choose())

    def shot(self, angle_deg: float, power: float) -> Any:
        """The action for a shot in the env's kicker action set."""
        space = self.context.action_space
        if isinstance(space, gym.spaces.Discrete):
            actions = self.context.kicker_actions
            table = np.asarray([(a.angle, a.power) for a in actions])
            cost = np.abs(table[:, 0] - angle_deg) + 1e-3 * np.abs(table[:, 1] - power)
            # the wait (a kicker that may wait: the table's last entry) is not a shot
            cost[[a.kind == WAIT.kind for a in actions]] = np.inf
            return int(np.argmin(cost))
        # clipped in Python floats (np.clip costs ~4 us a shot): the float32 array is the same
        low, high = float(space.low[0]), float(space.high[0])
        angle = low if angle_deg < low else high if angle_deg > high else angle_deg
        return np.array([angle, min(power, float(space.high[1]))], dtype=np.float32)

    def shots_of(self, angles: np.ndarray, power: float) -> np.ndarray:
        """:meth:`shot` of each of ``angles`` at one ``power``, as one array."""
        space = self.context.action_space
        if isinstance(space, gym.spaces.Discrete):
            return np.array([self.shot(float(a), power) for a in angles], np.int64)
        angle = np.clip(np.asarray(angles, np.float64), space.low[0], space.high[0])
        power = min(power, float(space.high[1]))
        return np.stack([angle, np.full(len(angle), power)], 1).astype(np.float32)

    def chosen_shots(self, n: int) -> np.ndarray:
        """``n`` shots drawn one by one, as ``n`` calls of :meth:`act` draw them."""
        return np.array([self.act(None, {}) for _ in range(n)])


class SpreadKicker(ScriptedKicker):
    """The thesis's kicker: power 40 at a uniformly drawn whole-degree angle in ``angle_range``,
    shifted by ``offset`` degrees (the thesis suspected an uneven spread: offset makes one)."""

    name = "spread"

    def __init__(self, angle_range: Sequence[float] = (-30, 30), power: float = 40.0,
                 offset: float = 0.0, whole_degrees: bool = True) -> None:
        super().__init__()
        self.angle_range = _pair(angle_range, "angle_range")
        self.power = checked_power(power)
        self.offset = float(offset)
        self.whole_degrees = bool(whole_degrees)
        lo, hi = self.angle_range
        if self.whole_degrees and np.ceil(lo) > np.floor(hi):
            raise ValueError(f"angle_range [{lo:g}, {hi:g}] holds no whole degree; widen it or "
                             "pass whole_degrees = false")
        self.name = f"spread[{lo:g},{hi:g}]" + (f"{self.offset:+g}" if self.offset else "")
        # the whole degrees drawn from: low and high (exclusive), once
        self._degrees = (int(np.ceil(lo)), int(np.floor(hi)) + 1)

    def choose(self) -> tuple[float, float]:
        lo, hi = self.angle_range
        if self.whole_degrees:
            angle = float(self.rng.integers(*self._degrees))
        else:
            angle = float(self.rng.uniform(lo, hi))
        return angle + self.offset, self.power

    def reach(self) -> float:
        return max(abs(a + self.offset) for a in self.angle_range)

    def shots(self, n: int) -> np.ndarray:
        """The actions of the next ``n`` trials, as ``n`` calls of :meth:`act` give them (a
        generator's ``integers`` and ``uniform`` draw the same stream one at a time or in a
        block), for the vector envs (:mod:`penaltyzoo.play.vector_views`)."""
        lo, hi = self.angle_range
        if self.whole_degrees:
            angles = self.rng.integers(int(np.ceil(lo)), int(np.floor(hi)) + 1, size=n)
        else:
            angles = self.rng.uniform(lo, hi, size=n)
        return self.shots_of(angles.astype(np.float64) + self.offset, self.power)


class CornerKicker(ScriptedKicker):
    """Aims at ``side`` (the keeper's left or right) with ``probability``, else at the other side;
    the angle is drawn uniformly from ``angle_range`` (magnitudes)."""

    name = "corner"

    def __init__(self, side: str = "left", probability: float = 0.8,
                 angle_range: Sequence[float] = (15, 30), power: float = 40.0) -> None:
        super().__init__()
        if side not in ("left", "right"):
            raise ValueError(f"side must be 'left' or 'right', got {side!r}")
        if not 0.0 <= float(probability) <= 1.0:
            raise ValueError(f"probability must be in [0, 1], got {probability!r}")
        self.side, self.probability = side, float(probability)
        self.angle_range = _pair(angle_range, "angle_range")
        if self.angle_range[0] < 0:
            raise ValueError("corner angle_range holds magnitudes: both ends must be >= 0")
        self.power = checked_power(power)
        self.name = f"corner[{side},{self.probability:g}]"

    def choose(self) -> tuple[float, float]:
        sign = 1.0 if self.side == "left" else -1.0
        if self.rng.random() >= self.probability:
            sign = -sign
        return sign * float(self.rng.uniform(*self.angle_range)), self.power

    def reach(self) -> float:
        return self.angle_range[1]

    def shots(self, n: int) -> np.ndarray:
        """The actions of the next ``n`` trials (see :meth:`SpreadKicker.shots`)."""
        return self.chosen_shots(n)


class FixedKicker(ScriptedKicker):
    """One shot, every time (for tests and demonstrations)."""

    name = "fixed"

    def __init__(self, angle: float = 0.0, power: float = 40.0) -> None:
        super().__init__()
        self.angle, self.power = float(angle), checked_power(power)
        self.name = f"fixed[{self.angle:g}]"

    def choose(self) -> tuple[float, float]:
        return self.angle, self.power

    def reach(self) -> float:
        return abs(self.angle)

    def shots(self, n: int) -> np.ndarray:
        """The actions of the next ``n`` trials (see :meth:`SpreadKicker.shots`): its one shot,
        ``n`` times (it draws nothing)."""
        shot = np.asarray(self.act(None, {}))
        return np.repeat(shot[None], n, axis=0)


class MixtureKicker(BaseAgent):
    """A weighted mix of other kickers, one drawn per trial (at its first action: a kicker that
    may wait acts again in the same trial, with the same member).

    ``components``: a list of ``{"spec": name-or-module:Class, "weight": w, **kwargs}``.
    """

    name = "mixture"
    role = "kicker"

    def __init__(self, components: Sequence[Mapping[str, Any]] = ()) -> None:
        super().__init__()
        if not components:
            raise ValueError("mixture needs at least one component {spec, weight, ...}")
        self.members: list[BaseAgent] = []
        weights = []
        for i, comp in enumerate(components):
            comp = dict(comp)
            if "spec" not in comp:
                raise ValueError(f"mixture component {i} has no 'spec'")
            weight = float(comp.pop("weight", 1.0))
            if weight < 0:
                raise ValueError(f"mixture component {i}: weight must be >= 0, got {weight}")
            self.members.append(make_agent(comp.pop("spec"), self.role, **comp))
            weights.append(weight)
        total = sum(weights)
        if total <= 0:
            raise ValueError("mixture weights must not all be zero")
        self.weights = np.asarray(weights) / total
        self.name = "mixture[" + ",".join(
            f"{m.name}:{w:.2g}" for m, w in zip(self.members, self.weights, strict=True)) + "]"
        self.current: int | None = None      # this trial's member, drawn at its first action

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        for i, member in enumerate(self.members):
            member.setup(AgentContext(**{**context.__dict__, "seed": context.seed * 1000 + i + 1}))

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        if self.current is None:
            self.current = int(self.rng.choice(len(self.members), p=self.weights))
        return self.members[self.current].act(observation, info)

    @property
    def batch_ready(self) -> bool:
        """A kicker mixture acts in batch (one act a trial); a keeper's does not."""
        return self.role == "kicker"

    def act_batch(self, observations: np.ndarray, infos: Mapping[str, Any]) -> list[Any]:
        """The shots of a batch of trials from their first observations, in trial order: a
        member drawn for each, as :meth:`act` draws it (frozen members hear ``end_trial``
        later, which changes none of their shots)."""
        shots = []
        for k, observation in enumerate(observations):
            member = self.members[int(self.rng.choice(len(self.members), p=self.weights))]
            shots.append(member.act(observation, row_info(infos, k)))
        return shots

    def end_trial(self, record: Mapping[str, Any]) -> None:
        if self.current is not None:
            self.members[self.current].end_trial(record)
        self.current = None
