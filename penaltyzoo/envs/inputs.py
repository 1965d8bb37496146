"""What the env is given, checked: its options and its agents' actions, each error naming the
option or the action and the valid choices."""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from penaltyzoo.envs.actions import KICKER_ACTION_SETS, Action, aim_points
from penaltyzoo.sim.presets import Preset


def check_number(name: str, value: Any, minimum: float | None = None,
                  integer: bool = False) -> None:
    ok = isinstance(value, (int, np.integer) if integer else (int, float, np.number)) and not (
        isinstance(value, bool))
    if not ok or (not integer and not math.isfinite(value)):
        kind = "an integer" if integer else "a finite number"
        raise ValueError(f"{name} must be {kind}, got {value!r}")
    if minimum is not None and value < minimum:
        raise ValueError(f"{name} must be at least {minimum}, got {value!r}")


def discrete_index(action: Any, n: int, what: str, where: str) -> int:
    """An action of a Discrete(n) set as an int, or a ValueError that names the valid range."""
    try:
        # float("2") == int("2"): a string is refused by type, not parsed
        valid = (not isinstance(action, (bool, np.bool_, str, bytes))
                 and float(action) == int(action))
        index = int(action)
    except (TypeError, ValueError, OverflowError):
        valid = False
    if not valid or not 0 <= index < n:
        raise ValueError(f"{what} must be an integer in [0, {n}) ({where}), got {action!r}")
    return index


def check_options(run_up_cycles: Any, max_cycles: Any, max_shot_angle: Any,
                   shaping_scale: Any, render_mode: Any, kicker_actions: Any,
                   render_modes: Sequence[str]) -> None:
    """The scalar options' checks, each error naming its option."""
    check_number("run_up_cycles", run_up_cycles, 0, integer=True)
    check_number("max_cycles", max_cycles, 1, integer=True)
    check_number("max_shot_angle", max_shot_angle, 0)
    check_number("shaping_scale", shaping_scale)
    if not 0 < max_shot_angle < 90:
        raise ValueError(f"max_shot_angle must be in (0, 90) degrees, got {max_shot_angle}")
    if render_mode is not None and render_mode not in render_modes:
        raise ValueError(f"render_mode must be None or one of {list(render_modes)}, "
                         f"got {render_mode!r}")
    if kicker_actions not in KICKER_ACTION_SETS:
        raise ValueError(f"unknown kicker_actions {kicker_actions!r}; "
                         f"valid: {', '.join(KICKER_ACTION_SETS)}")


def kicker_actions_of(p: Preset, mode: str, aims: Any, powers: Sequence[float],
                    aim_margin: float | None, max_shot_angle: float
                    ) -> tuple[tuple[Action, ...], spaces.Space]:
    """The kicker's action table and space: ``box`` (any [angle, power], no table) or ``aim``
    (``aims`` points across the goal x ``powers``)."""
    if mode == "box":
        return (), spaces.Box(np.array([-max_shot_angle, 0.0], np.float32),
                              np.array([max_shot_angle, p.max_power], np.float32),
                              dtype=np.float32)
    check_number("kicker_aims", aims, 1, integer=True)
    margin = p.ball_radius + p.post_radius if aim_margin is None else float(aim_margin)
    table = aim_points(int(aims), list(powers), p.half_goal, margin, p.penalty_distance)
    return table, spaces.Discrete(len(table))


def box_shot(action: Any, space: spaces.Box) -> tuple[float, float]:
    """A ``box`` kicker action as (angle_deg, power), or a ValueError naming the valid box."""
    try:
        arr = np.asarray(action, dtype=np.float64)
    except (TypeError, ValueError):
        arr = None
    if arr is None or arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(
            "kicker action must be a finite array [angle_deg, power] of shape (2,), "
            f"got {action!r}")
    if np.any(arr < space.low - 1e-6) or np.any(arr > space.high + 1e-6):
        raise ValueError(
            f"kicker action {arr.tolist()} is outside the action space: angle in "
            f"[{space.low[0]}, {space.high[0]}] deg, power in [0, {space.high[1]}]")
    return float(arr[0]), float(arr[1])
