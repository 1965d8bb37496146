"""The oracle keeper's reaction as a vectorised function of the batched state.

The same rule as ``agents.keepers.OracleKeeper.act`` (agents/ sit above the package, so the
rule is written again here, and ``tests/test_exact_oracle.py`` holds the two equal; the oracle's
batched act, ``OracleKeeper.act_batch``, is this function): the
target is where the ball's line of travel meets the keeper's line (or, when the ball is not
coming, the point that cancels the keeper's drift); the dash taken is the one whose noise-free
resting point lands nearest it; with a catch in the action set and a certain catch
(``catch_probability`` 1, the ball in the catchable area now) it catches.  Ties, which only a
keeper without a stay action meets, are broken at random from ``rng`` (the first, without).
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np

from penaltyzoo.envs.actions import CATCH, DASH, Action
from penaltyzoo.sim.batched import layout as L
from penaltyzoo.sim.presets import Preset

_TIE = 1e-9


class OracleReaction:
    """``reaction(F)``: every trial's oracle action index, from the engine's state rows."""

    def __init__(self, preset: Preset, actions: Sequence[Action]) -> None:
        self.preset = preset
        self.decay, self.speed_max = preset.player_decay, preset.player_speed_max
        self.dash_index = np.asarray([i for i, a in enumerate(actions) if a.kind == DASH])
        if len(self.dash_index) == 0:
            raise ValueError("the oracle needs at least one dash in the keeper's action set")
        self.accel_y = np.asarray([preset.dash_accel(actions[i].power, actions[i].angle)[1]
                                   for i in self.dash_index])
        catches = [i for i, a in enumerate(actions) if a.kind == CATCH]
        self.catch_index = catches[0] if catches and preset.catch_probability >= 1.0 else None
        self.catch_angle = actions[catches[0]].angle if catches else float("nan")

    def catch_is_certain(self, F: np.ndarray) -> np.ndarray:
        """Whether each ball lies in the catchable area now (``sim.catch.in_area``)."""
        p = self.preset
        rx, ry = F[L.BX] - F[L.KX], F[L.BY] - F[L.KY]
        aim = np.degrees(np.arctan2(ry, rx)) if np.isnan(self.catch_angle) else self.catch_angle
        th = np.radians(np.clip(aim, p.min_catch_angle, p.max_catch_angle))
        along = rx * np.cos(th) + ry * np.sin(th)
        across = ry * np.cos(th) - rx * np.sin(th)
        half = p.catchable_area_w / 2.0
        return (along >= 0.0) & (along <= p.catchable_area_l) & (np.abs(across) <= half)

    def target_y(self, F: np.ndarray) -> np.ndarray:
        bx, by, vx, vy, kx, ky, _, kvy = F[:8]
        hold = ky - kvy * self.decay / (1.0 - self.decay)
        coming = vx < 0.0
        # never a division by zero: the ball is coming (vx < 0) or the divisor is -1
        line = by + vy * (kx - bx) / np.where(coming, vx, -1.0)
        return np.where(coming, line, hold)

    def __call__(self, F: np.ndarray, rng: np.random.Generator | None = None) -> np.ndarray:
        ky, kvy = F[L.KY], F[L.KVY]
        target = self.target_y(F)
        v = np.clip(kvy[None] + self.accel_y[:, None], -self.speed_max, self.speed_max)
        miss = np.abs(ky[None] + v + v * self.decay / (1.0 - self.decay) - target[None])
        tied = miss <= miss.min(axis=0)[None] + _TIE
        pick = np.argmax(tied, axis=0)
        if rng is not None:       # a draw among tied dashes only where there is a tie
            ties = np.flatnonzero(tied.sum(axis=0) > 1)
            if len(ties):
                pick[ties] = np.argmax(tied[:, ties] * (1.0 + rng.random((len(tied), len(ties)))),
                                       axis=0)
        action = self.dash_index[pick]
        if self.catch_index is not None:
            action = np.where(self.catch_is_certain(F), self.catch_index, action)
        return action
