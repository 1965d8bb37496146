"""The info contract's record numbers (:func:`penaltyzoo.envs.infos.record_numbers`) of a
batch of games, kept as one ``(len(NUMBER_KEYS), N)`` float array: set by a compiled loop for
the games that have just ended, zeroed where a game restarts, read out with each key's type."""

from __future__ import annotations

import math

import numpy as np

from penaltyzoo.envs.infos import LIVE_KEYS, start_info
from penaltyzoo.sim.batched import layout as L
from penaltyzoo.sim.batched.jit import kernel
from penaltyzoo.sim.state import SimState

# the record's numbers of an info, as they stand before a trial ends, in the contract's order
_ZEROS = {k: v for k, v in start_info(SimState(*[0.0] * 8)).items() if k not in LIVE_KEYS}
NUMBER_KEYS: tuple[str, ...] = tuple(_ZEROS)
NUMBER_TYPES = tuple({bool: np.bool_, int: np.int64, float: np.float64}[type(v)]
                     for v in _ZEROS.values())
_ROWS = {k: j for j, k in enumerate(NUMBER_KEYS)}
(_ANGLE, _POWER, _SPEED, _CROSS, _VALID, _SIDE, _KX, _KY, _TOUCHED, _POST, _TRUNC, _KEEPER_R,
 _KICKER_R, _STEPS) = (_ROWS[k] for k in (
    "shot_angle_deg", "shot_power", "shot_speed", "crossing_y", "crossing_valid", "side",
    "keeper_x", "keeper_y", "touched", "hit_post", "truncated", "keeper_return",
    "kicker_return", "keeper_steps"))


@kernel
def _finite(x):
    return x if math.isfinite(x) else 0.0


@kernel
def numbers_row(F, Z, i, centre_half_width, keeper_return, kicker_return, keeper_steps, out):
    """The record numbers of game ``i`` into ``out[:, i]``."""
    crossing = F[L.CROSS_Y, i]
    valid = not math.isnan(crossing)
    out[_ANGLE, i] = _finite(F[L.SHOT_ANGLE, i])
    out[_POWER, i] = _finite(F[L.SHOT_POWER, i])
    out[_SPEED, i] = _finite(F[L.SHOT_SPEED, i])
    out[_CROSS, i] = _finite(crossing)
    out[_VALID, i] = 1.0 if valid else 0.0
    side = 0.0
    if valid and crossing > centre_half_width:
        side = 1.0
    elif valid and crossing < -centre_half_width:
        side = -1.0
    out[_SIDE, i] = side
    out[_KX, i], out[_KY, i] = F[L.KX, i], F[L.KY, i]
    out[_TOUCHED, i] = 1.0 if Z[L.TOUCHED, i] != 0 else 0.0
    out[_POST, i] = 1.0 if Z[L.HIT_POST, i] != 0 else 0.0
    out[_TRUNC, i] = 1.0 if Z[L.TRUNCATED, i] != 0 else 0.0
    out[_KEEPER_R, i] = keeper_return[i]
    out[_KICKER_R, i] = kicker_return[i]
    out[_STEPS, i] = keeper_steps[i]


@kernel
def fill_numbers(F, Z, rows, centre_half_width, keeper_return, kicker_return, keeper_steps,
                 out):
    """The record numbers of the games ``rows`` into ``out``."""
    for i in rows:
        numbers_row(F, Z, i, centre_half_width, keeper_return, kicker_return, keeper_steps,
                    out)


# the table's rows of each type, read out in one copy a type
_BY_TYPE = tuple((kind, np.array([j for j, t in enumerate(NUMBER_TYPES) if t is kind]))
                 for kind in (np.float64, np.int64, np.bool_))


def numbers_of(table: np.ndarray) -> dict[str, np.ndarray]:
    """The info's record numbers, each key with its type (the rows of one fresh array a
    type, so that no step's infos share memory with another's)."""
    out = {}
    for kind, rows in _BY_TYPE:
        block = table[rows] != 0.0 if kind is np.bool_ else table[rows].astype(kind, copy=False)
        out.update((NUMBER_KEYS[j], block[k]) for k, j in enumerate(rows))
    return {key: out[key] for key in NUMBER_KEYS}
