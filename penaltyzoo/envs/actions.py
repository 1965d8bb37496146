"""Named action sets, for both roles in one shape: a table of :class:`Action` records.

A keeper action is a dash: ``Action("dash", power, direction)`` with the direction relative to
its body, which faces the kicker (+x), so +90 is a sideways dash to ``+y``, the keeper's left
(see :mod:`penaltyzoo.core.sides`); or the goalie's catch, ``Action("catch", 0.0, direction)``, with
the direction relative to the body and NaN meaning "at the ball" (:mod:`penaltyzoo.sim.catch`).  A
kicker action is a shot: ``Action("shot", power, angle)`` with the angle measured at the ball
from the line to the goal centre, positive toward the keeper's left.  Either way the left-right
reflection of an action negates its angle (NaN stays NaN: a catch at the ball is its own mirror).
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import NamedTuple

import numpy as np
from gymnasium import spaces

from penaltyzoo.core.registry import Registry

DASH, SHOT, CATCH = "dash", "shot", "catch"


class Action(NamedTuple):
    """One entry of an action table."""

    kind: str        # "dash" or "catch" (keeper), "shot" (kicker)
    power: float     # 0..100 (a catch has none: 0)
    angle: float     # degrees: a dash's or catch's direction relative to the body (a catch's
                     # NaN: at the ball), a shot's aim

    def mirrored(self) -> Action:
        return self._replace(angle=-self.angle + 0.0)


def _dashes(*pairs: tuple[float, float]) -> tuple[Action, ...]:
    return tuple(Action(DASH, power, direction) for power, direction in pairs)


# The thesis keeper: 'move slightly / moderately / at full speed', left then right, as the
# published code's sideways dashes at power 33.3, 66.6 and 100.
_THESIS6 = _dashes((33.3, 90.0), (66.6, 90.0), (100.0, 90.0),
                   (33.3, -90.0), (66.6, -90.0), (100.0, -90.0))
STAY = Action(DASH, 0.0, 0.0)
# rcssserver's goalie can also catch (the thesis's keeper never did): aimed at the ball
CATCH_AT_BALL = Action(CATCH, 0.0, math.nan)

KEEPER_ACTION_SETS: dict[str, tuple[Action, ...]] = {
    "thesis6": _THESIS6,
    "thesis6_stay": _THESIS6 + (STAY,),
    "thesis6_catch": _THESIS6 + (CATCH_AT_BALL,),
}


def _an_action_set(name: str, obj: object) -> tuple[Action, ...]:
    if isinstance(getattr(obj, "space", None), spaces.Box) and callable(
            getattr(obj, "action", None)):
        return obj   # a continuous set (penaltyzoo.envs.continuous_actions): a Box, no table
    actions = tuple(obj) if isinstance(obj, (tuple, list)) else None
    if not actions or not all(isinstance(a, Action) and a.kind in (DASH, CATCH)
                              for a in actions):
        raise ValueError(f"keeper_actions {name!r} must be a non-empty sequence of "
                         f"Action('dash' | 'catch', power, angle), got {obj!r}")
    return actions


# keeper action sets by name: built in, registered, plug-ins' (group penaltyzoo.action_sets)
ACTION_SET_REGISTRY: Registry[tuple[Action, ...]] = Registry(
    "keeper_actions", "penaltyzoo.action_sets", KEEPER_ACTION_SETS, _an_action_set)


def keeper_action_set(name: str, stay: bool = False) -> tuple[Action, ...]:
    """The keeper action set ``name``, with a stay (no dash) added if ``stay``."""
    actions = ACTION_SET_REGISTRY.get(name)
    if stay and isinstance(actions, tuple) and STAY not in actions:
        actions = actions + (STAY,)
    return actions


def _key(action: Action) -> tuple:
    # NaN angles (an angle the action does not fix) compare equal to each other here
    return (action.kind, action.power, "nan" if math.isnan(action.angle) else action.angle)


def mirror_permutation(actions: Sequence[Action]) -> tuple[int, ...] | None:
    """For each action the index of its left-right reflection, if every reflection is in the
    table (None otherwise)."""
    index = {_key(a): i for i, a in enumerate(actions)}
    out = []
    for a in actions:
        j = index.get(_key(a.mirrored()))
        if j is None:
            return None
        out.append(j)
    return tuple(out)


def shot_label(angle: float, power: float) -> str:
    """A shot's name in records and reports, e.g. ``shot[+22.6,100]``."""
    return f"shot[{angle:+.1f},{power:g}]"


def plan_label(action: Action, hold: int, start: int = 0) -> str:
    """A run-up plan's name (the ``plan`` keeper's): ``plan[L100x3]`` is a power-100 dash to the
    keeper's left (+y) in its first 3 cycles, ``plan[R33.3x2@4]`` a power-33.3 dash to its right
    in cycles 4 and 5, ``plan[none]`` no plan at all."""
    if hold == 0:
        return "plan[none]"
    side, ahead = math.sin(math.radians(action.angle)), math.cos(math.radians(action.angle))
    if action.kind != DASH or action.power == 0.0:
        way = action.kind[0].upper() if action.kind != DASH else "S"     # C(atch), S(tay)
    else:
        way = "L" if side > 1e-9 else "R" if side < -1e-9 else "F" if ahead > 0 else "B"
    return f"plan[{way}{action.power:g}x{hold}" + (f"@{start}]" if start else "]")


KICKER_ACTION_SETS = ("box", "aim")


def aim_points(n_aims: int, powers: Sequence[float], half_goal: float, margin: float,
               distance: float) -> tuple[Action, ...]:
    """Discrete shots: ``n_aims`` points evenly spread across the goal mouth x each power.

    Points run from ``-(half_goal - margin)`` to ``+(half_goal - margin)`` and are returned as the
    shot angles (deg) that aim at them from the penalty spot, so the set is mirror symmetric.
    """
    if n_aims < 1:
        raise ValueError(f"kicker_aims must be at least 1, got {n_aims}")
    if not powers or any(not 0 < p <= 100 for p in powers):
        raise ValueError(f"kicker_powers must be non-empty, each in (0, 100], got {powers}")
    if not 0 <= margin < half_goal:
        raise ValueError(f"kicker_aim_margin must be in [0, {half_goal}), got {margin}")
    ys = np.linspace(-(half_goal - margin), half_goal - margin, n_aims) if n_aims > 1 else [0.0]
    return tuple(Action(SHOT, float(p), float(np.degrees(np.arctan2(y, distance))))
                 for p in powers for y in ys)
