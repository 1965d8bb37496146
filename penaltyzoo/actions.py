"""Named action sets.  A keeper action is a dash: (power, direction relative to its body, deg).

The keeper's body faces the kicker (+x), so direction +90 is a sideways dash to ``+y``, the
keeper's left (see :mod:`penaltyzoo.sides`).  A kicker action is a shot: (angle_deg, power).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

# The thesis keeper: 'move slightly / moderately / at full speed', left then right, as the
# published code's sideways dashes at power 33.3, 66.6 and 100.
_THESIS6 = ((33.3, 90.0), (66.6, 90.0), (100.0, 90.0),
            (33.3, -90.0), (66.6, -90.0), (100.0, -90.0))

KEEPER_ACTION_SETS: dict[str, tuple[tuple[float, float], ...]] = {
    "thesis6": _THESIS6,
    "thesis6_stay": _THESIS6 + ((0.0, 0.0),),
}


def keeper_action_set(name: str, stay: bool = False) -> tuple[tuple[float, float], ...]:
    if name not in KEEPER_ACTION_SETS:
        raise ValueError(
            f"unknown keeper_actions {name!r}; valid: {', '.join(KEEPER_ACTION_SETS)}"
        )
    actions = KEEPER_ACTION_SETS[name]
    if stay and (0.0, 0.0) not in actions:
        actions = actions + ((0.0, 0.0),)
    return actions


def mirror_permutation(actions: Sequence[tuple[float, float]], angle_index: int = 1
                       ) -> tuple[int, ...] | None:
    """For each action the index of its left-right reflection (the angle negated), if all exist."""
    index = {a: i for i, a in enumerate(actions)}
    out = []
    for a in actions:
        m = list(a)
        m[angle_index] = -m[angle_index] + 0.0
        j = index.get(tuple(m))
        if j is None:
            return None
        out.append(j)
    return tuple(out)


KICKER_ACTION_SETS = ("box", "aim")


def aim_points(n_aims: int, powers: Sequence[float], half_goal: float, margin: float,
               distance: float) -> tuple[tuple[float, float], ...]:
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
    return tuple((float(np.degrees(np.arctan2(y, distance))), float(p))
                 for p in powers for y in ys)
