"""What the env is given, checked: its agents' actions, and the checks its options are made of
(:mod:`penaltyzoo.envs.options` applies them), each error naming the option or the action and
the valid choices."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from typing import Any

import numpy as np
from gymnasium import spaces

from penaltyzoo.envs.actions import Action, aim_points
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


def kicker_actions_of(p: Preset, mode: str, aims: Any, powers: Sequence[float],
                    aim_margin: float | None, max_shot_angle: float
                    ) -> tuple[tuple[Action, ...], spaces.Space]:
    """The kicker's action table and space: ``box`` (any [angle, power], no table) or ``aim``
    (``aims`` points across the goal x ``powers``)."""
    if mode == "box":
        return (), spaces.Box(np.array([-max_shot_angle, 0.0], np.float32),
                              np.array([max_shot_angle, p.max_power], np.float32),
                              dtype=np.float32)
    margin = p.ball_radius + p.post_radius if aim_margin is None else float(aim_margin)
    table = aim_points(int(aims), list(powers), p.half_goal, margin, p.penalty_distance)
    return table, spaces.Discrete(len(table))


BOX_TOLERANCE = 1e-6     # a box shot this far outside the box is taken as on its edge


def box_shot(action: Any, space: spaces.Box) -> tuple[float, float]:
    """A ``box`` kicker action as (angle_deg, power), or a ValueError naming the valid box.
    Only real numbers are taken (an int or float array; no bool, complex, object or string:
    ``["10", "40"]`` is refused, as the keeper refuses ``'2'``); a value within
    :data:`BOX_TOLERANCE` of the box is put on its edge, one further out is refused."""
    if type(action) is np.ndarray and action.shape == (2,) and action.dtype.kind == "f":
        # the usual case, a float array inside the box, without numpy's per-call checks: the
        # same floats the clip would keep (a NaN fails the comparisons and is refused below)
        angle, power = float(action[0]), float(action[1])
        low, high = space.low, space.high
        if float(low[0]) <= angle <= float(high[0]) and float(low[1]) <= power <= float(high[1]):
            return angle, power
    arr = np.asarray(action) if not isinstance(action, (str, bytes)) else None
    if arr is None or arr.dtype.kind not in "iuf":
        kind = "a string" if arr is None else f"dtype {arr.dtype}"
        raise ValueError("kicker action must be a finite array [angle_deg, power] of shape "
                         f"(2,) of real numbers (ints or floats), got {kind}: {action!r}")
    arr = arr.astype(np.float64)
    if arr.shape != (2,) or not np.all(np.isfinite(arr)):
        raise ValueError(
            "kicker action must be a finite array [angle_deg, power] of shape (2,), "
            f"got {action!r}")
    low, high = space.low.astype(np.float64), space.high.astype(np.float64)
    if np.any(arr < low - BOX_TOLERANCE) or np.any(arr > high + BOX_TOLERANCE):
        raise ValueError(
            f"kicker action {arr.tolist()} is outside the action space: angle in "
            f"[{space.low[0]}, {space.high[0]}] deg, power in [0, {space.high[1]}]")
    arr = np.clip(arr, low, high)
    return float(arr[0]), float(arr[1])


def check_flags(noise: Any, keeper_stay: Any) -> None:
    """``noise`` (a bool, or a mapping of ``ball``/``kick``/``keeper`` to bools) and
    ``keeper_stay``: booleans, not strings that look like them (``'no'`` is truthy)."""
    if not isinstance(keeper_stay, (bool, np.bool_)):
        raise ValueError(f"keeper_stay must be true or false, got {keeper_stay!r}")
    if isinstance(noise, (bool, np.bool_)):
        return
    if not isinstance(noise, Mapping):
        raise ValueError(f"noise must be true, false or a table of ball/kick/keeper flags, "
                         f"got {noise!r}")
    for key, value in noise.items():
        if not isinstance(value, (bool, np.bool_)):
            raise ValueError(f"noise.{key} must be true or false, got {value!r}")


def check_rewards(name: str, rewards: Any) -> None:
    """A table of rewards (``outcome_rewards``, ``kicker_rewards``): finite numbers."""
    if rewards is None:
        return
    if not isinstance(rewards, Mapping):
        raise ValueError(f"{name} must be a table of outcome = number, got {rewards!r}")
    for key, value in rewards.items():
        check_number(f"{name}.{key}", value)
