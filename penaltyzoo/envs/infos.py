"""The info contract: what every penaltyzoo env puts in an agent's ``info``, every step.

Replay buffers (Tianshou's, TorchRL's specs, RLlib's episodes) stack infos step by step, so
each agent's info has the same keys on every step from ``reset`` on, each key always of the same
type, numbers only (``bool``, ``int``, ``float``, and ``state``: a :class:`SimState` of eight
floats, which numpy and torch read as a float vector), never NaN.

========================  =====  ==================================================================
key                       type   value
========================  =====  ==================================================================
``cycle``                 int    simulator cycles played so far (100 ms each)
``kicked``                bool   the ball has been struck
``shot_taken``            bool   the kicker has chosen its shot (before the strike, in a run-up)
``state``                 8 x    :class:`~penaltyzoo.sim.state.SimState`: ball x, y, vx, vy,
                          float  keeper x, y, vx, vy (m, m/cycle; the true state, for
                                 scripted players such as the oracle)
``outcome``               int    -1 while the trial is on, then the index of its outcome in
                                 :data:`penaltyzoo.OUTCOMES` (``outcome_name(info)`` names it)
========================  =====  ==================================================================

and the trial record's numbers, 0 (False) until the step that ends the trial:
``shot_angle_deg``, ``shot_power``, ``shot_speed`` (float), ``crossing_y`` (float; 0 where the
record's is NaN, a ball that never reaches the goal line), ``crossing_valid`` (bool),
``side`` (int: +1 the keeper's left, 0 centre or none, -1 its right), ``keeper_x``,
``keeper_y`` (float), ``touched``, ``hit_post``, ``truncated`` (bool), ``keeper_return``,
``kicker_return`` (float: each agent's total reward over the trial), ``keeper_steps`` (int).

Where an agent's actions are masked it also gets ``action_mask`` (an int8 array, PettingZoo's
convention) on every step; the envs say where (the parallel env's ``action_mask`` option).

The full record, with its strings (outcome, side, preset) and NaNs as the records keep them, is
never in an info: it is ``env.unwrapped.last_record`` (every env: the record of the most recent
trial that ended, None before the first), and the trial loop's ``Trial.record``.
"""

from __future__ import annotations

import math
from collections.abc import Mapping
from typing import Any

from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.core.sides import LEFT, RIGHT
from penaltyzoo.sim.state import SimState

# the keys that change every cycle
LIVE_KEYS = ("cycle", "kicked", "shot_taken", "state", "outcome")
# the record's numbers, by type, as they stand before the trial ends
_RECORD_ZEROS: dict[str, Any] = {
    "shot_angle_deg": 0.0, "shot_power": 0.0, "shot_speed": 0.0, "crossing_y": 0.0,
    "crossing_valid": False, "side": 0, "keeper_x": 0.0, "keeper_y": 0.0, "touched": False,
    "hit_post": False, "truncated": False, "keeper_return": 0.0, "kicker_return": 0.0,
    "keeper_steps": 0,
}
INFO_KEYS: tuple[str, ...] = LIVE_KEYS + tuple(_RECORD_ZEROS)
_OUTCOME_CODE = {name: i for i, name in enumerate(OUTCOMES)}
_SIDE_CODE = {LEFT: 1, RIGHT: -1}


# an info at reset, its state left to fill (in INFO_KEYS's order)
_START: dict[str, Any] = {"cycle": 0, "kicked": False, "shot_taken": False, "state": None,
                          "outcome": -1, **_RECORD_ZEROS}


def start_info(state: SimState) -> dict[str, Any]:
    """An agent's info at ``reset``: cycle 0, nothing kicked, no outcome, the record's zeros."""
    info = _START.copy()          # a new dict every reset, without building it key by key
    info["state"] = state
    return info


def _finite(x: float) -> float:
    return float(x) if math.isfinite(x) else 0.0


def record_numbers(record: Mapping[str, Any]) -> dict[str, Any]:
    """The info's numbers of a finished trial's record (its keys as in :data:`INFO_KEYS`)."""
    crossing = record["crossing_y"]
    return {
        "outcome": _OUTCOME_CODE[record["outcome"]],
        "shot_angle_deg": _finite(record["shot_angle_deg"]),
        "shot_power": _finite(record["shot_power"]),
        "shot_speed": _finite(record["shot_speed"]),
        "crossing_y": _finite(crossing),
        "crossing_valid": not math.isnan(crossing),
        "side": _SIDE_CODE.get(record["side"], 0),
        "keeper_x": float(record["keeper_x"]), "keeper_y": float(record["keeper_y"]),
        "touched": bool(record["touched"]), "hit_post": bool(record["hit_post"]),
        "truncated": bool(record["truncated"]),
        "keeper_return": float(record["keeper_reward"]),
        "kicker_return": float(record["kicker_reward"]),
        "keeper_steps": int(record["keeper_steps"]),
    }


def outcome_name(info: Mapping[str, Any]) -> str | None:
    """The outcome an info reports (``"save"``, ``"goal"``...), or None while the trial is on."""
    code = info["outcome"]
    return None if code < 0 else OUTCOMES[code]
