"""A keeper action set of continuous dashes: ``Box([power, direction])`` instead of a table.

``keeper_actions = "continuous"``: any dash ``Action("dash", power, direction)`` with the power
in ``[0, max_power]`` and the direction relative to the body in ``[-180, 180]`` degrees (a
backward dash is direction 180; rcssserver's negative powers add nothing).  The server's own
limits still apply inside the simulator: the direction is rounded to the preset's
``dash_angle_step`` (45 degrees on HFO's 15.2.2) and the acceleration capped, so on ``hfo`` the
continuous parameter is the power and the direction is one of eight; on ``spl``
(``dash_angle_step = 0``) both are continuous.  The left-right mirror of ``[power, direction]``
is ``[power, -direction]``.

Hausknecht and Stone (2016) learned HFO's parameterised dash this way; the thesis's six
sideways dashes are three points of this box on each side.
"""

from __future__ import annotations

import math
from dataclasses import dataclass
from typing import Any

import numpy as np
from gymnasium import spaces

from penaltyzoo.envs.actions import ACTION_SET_REGISTRY, DASH, Action


@dataclass(frozen=True)
class ContinuousDashes:
    """Continuous dashes: an action is ``[power, direction_deg]`` in :attr:`space`."""

    name: str = "continuous"
    max_power: float = 100.0
    max_direction: float = 180.0

    @property
    def space(self) -> spaces.Box:
        return spaces.Box(np.array([0.0, -self.max_direction], np.float32),
                          np.array([self.max_power, self.max_direction], np.float32),
                          dtype=np.float32)

    def action(self, value: Any) -> Action:
        """``value`` as a dash, or a ValueError naming the box it must lie in."""
        try:
            arr = np.asarray(value, dtype=np.float64)
        except (TypeError, ValueError):
            arr = None
        if arr is None or arr.shape != (2,) or not np.all(np.isfinite(arr)):
            raise ValueError(f"keeper action must be a finite array [power, direction_deg] of "
                             f"shape (2,) (keeper_actions {self.name!r}), got {value!r}")
        power, direction = float(arr[0]), float(arr[1])
        # float32 actions may round just past the bounds: a hair of slack, then clipped
        if not (-1e-4 <= power <= self.max_power + 1e-4
                and abs(direction) <= self.max_direction + 1e-4):
            raise ValueError(f"keeper action {arr.tolist()} is outside keeper_actions "
                             f"{self.name!r}: power in [0, {self.max_power:g}], direction in "
                             f"[-{self.max_direction:g}, {self.max_direction:g}] deg")
        power = min(max(power, 0.0), self.max_power)
        direction = math.copysign(min(abs(direction), self.max_direction), direction)
        return Action(DASH, power, direction)

    @staticmethod
    def mirrored(value: np.ndarray) -> np.ndarray:
        """The left-right reflection of an action ``[power, direction]``."""
        out = np.array(value, dtype=np.float32, copy=True)
        out[..., 1] = -out[..., 1]
        return out


CONTINUOUS_DASHES = ContinuousDashes()


def is_continuous(action_set: object) -> bool:
    """Whether a keeper action set is continuous (a Box) rather than a table."""
    return isinstance(action_set, ContinuousDashes)


ACTION_SET_REGISTRY.register(CONTINUOUS_DASHES.name, CONTINUOUS_DASHES, replace=True)
