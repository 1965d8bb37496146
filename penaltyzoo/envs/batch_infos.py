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


# the table's rows of each type; an info's arrays by type: (key, block, row), in the contract's
# order (the live keys, then the record's numbers)
_ROWS_OF = {kind: np.array([j for j, t in enumerate(NUMBER_TYPES) if t is kind], np.int64)
            for kind in (np.float64, np.int64, np.bool_)}
_LIVE = (("cycle", 1, 0), ("kicked", 2, 0), ("shot_taken", 2, 1), ("state", 3, 0),
         ("outcome", 1, 1))
_NUMBERED = {NUMBER_KEYS[j]: (block, extra + k) for block, kind, extra in
             ((0, np.float64, 0), (1, np.int64, 2), (2, np.bool_, 2))
             for k, j in enumerate(_ROWS_OF[kind])}
_LAYOUT = _LIVE + tuple((key, *_NUMBERED[key]) for key in NUMBER_KEYS)


@kernel
def info_fill(F, Z, shot, numbers, float_rows, int_rows, bool_rows, out_f, out_i, out_b,
              out_state):
    """Every game's info into the blocks of one type each (rows as ``_LAYOUT`` says)."""
    for i in range(F.shape[1]):
        for k in range(8):
            out_state[i, k] = F[k, i]
        out_i[0, i], out_i[1, i] = Z[L.CYCLE, i], Z[L.OUTCOME, i]
        out_b[0, i], out_b[1, i] = Z[L.KICKED, i] != 0, shot[i]
        for k in range(float_rows.shape[0]):
            out_f[k, i] = numbers[float_rows[k], i]
        for k in range(int_rows.shape[0]):
            out_i[2 + k, i] = int(numbers[int_rows[k], i])
        for k in range(bool_rows.shape[0]):
            out_b[2 + k, i] = numbers[bool_rows[k], i] != 0.0


def infos_of(F: np.ndarray, Z: np.ndarray, shot: np.ndarray, numbers: np.ndarray
             ) -> dict[str, np.ndarray]:
    """The info contract of every game as arrays (fresh ones each call): the engine's state
    ``F``, ``Z``, each game's ``shot_taken`` and the record numbers' table."""
    n = F.shape[1]
    rows = _ROWS_OF[np.float64], _ROWS_OF[np.int64], _ROWS_OF[np.bool_]
    blocks = (np.empty((len(rows[0]), n)), np.empty((2 + len(rows[1]), n), np.int64),
              np.empty((2 + len(rows[2]), n), np.bool_), np.empty((n, 8)))
    info_fill(F, Z, shot, numbers, *rows, *blocks)
    return {key: blocks[3] if block == 3 else blocks[block][row] for key, block, row in _LAYOUT}
