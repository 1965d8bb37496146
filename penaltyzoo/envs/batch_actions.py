"""The agents' actions of a batch, checked as the single env checks one, each error naming the
action set and its valid range: the keeper's (a table's indices, or continuous dashes) as the
engine's commands, and the kicker's shots (a box, or an aim table's indices)."""

from __future__ import annotations

from typing import Any, NamedTuple

import numpy as np
from gymnasium import spaces

from penaltyzoo.envs.actions import CATCH, Action
from penaltyzoo.envs.continuous_actions import ContinuousDashes, is_continuous
from penaltyzoo.envs.inputs import BOX_TOLERANCE
from penaltyzoo.sim.batched.dash import dash_accels


class Commands(NamedTuple):
    """The engine's keeper commands: dash accelerations, and where a catch replaces them."""

    ax: np.ndarray
    ay: np.ndarray
    catch: np.ndarray
    catch_dir: np.ndarray


def indices(actions: Any, n: int, count: int, what: str, where: str) -> np.ndarray:
    """``actions`` as ``count`` indices of a Discrete(n) set, or a ValueError naming the range."""
    arr = np.asarray(actions)
    if arr.shape != (count,) or arr.dtype.kind not in "iu" and not (
            arr.dtype.kind == "f" and np.all(arr == np.round(arr))):
        raise ValueError(f"{what}s must be {count} integers in [0, {n}) ({where}), got "
                         f"{actions!r}")
    arr = arr.astype(np.int64)
    if np.any((arr < 0) | (arr >= n)):
        raise ValueError(f"{what}s must be integers in [0, {n}) ({where}), got {arr.tolist()}")
    return arr


class KeeperCommands:
    """The keeper's action set as engine commands: a table's, computed once; continuous dashes
    checked and converted each call."""

    def __init__(self, table: Any, P: np.ndarray, name: str) -> None:
        self.name, self.P = name, P
        self.continuous = is_continuous(table)
        self.table = table
        if not self.continuous:
            self.size = len(table)
            dashes = [a if a.kind != CATCH else Action(a.kind, 0.0, 0.0) for a in table]
            self.ax, self.ay = dash_accels(P, np.array([a.power for a in dashes]),
                                           np.array([a.angle for a in dashes]))
            self.catch = np.array([a.kind == CATCH for a in table])
            self.catch_dir = np.array([a.angle if a.kind == CATCH else np.nan for a in table])
            self.rows = np.stack([self.ax, self.ay, self.catch.astype(np.float64),
                                  self.catch_dir])
        self._all: np.ndarray | None = None

    def as_rows(self, actions: Any, count: int) -> tuple[np.ndarray, np.ndarray]:
        """``(index, rows)``: each keeper's command as a column of ``rows`` (ax, ay, catch,
        catch direction), for the compiled cycle (:mod:`penaltyzoo.envs.batch_cycle`), which
        checks the indices of a table itself."""
        if not self.continuous:
            if isinstance(actions, np.ndarray) and actions.dtype == np.int64 and \
                    actions.shape == (count,):
                return actions, self.rows
            return indices(actions, self.size, count, "keeper action",
                           f"keeper_actions {self.name!r}"), self.rows
        cmd = self._continuous(actions, count)
        if self._all is None or len(self._all) != count:
            self._all = np.arange(count)
        return self._all, np.stack([cmd.ax, cmd.ay, cmd.catch.astype(np.float64),
                                    cmd.catch_dir])

    def bad(self, actions: np.ndarray) -> ValueError:
        """The error of a table's actions that are not all its indices."""
        try:
            indices(actions, self.size, len(actions), "keeper action",
                    f"keeper_actions {self.name!r}")
        except ValueError as error:
            return error
        return ValueError(f"keeper actions must be indices of keeper_actions {self.name!r}")

    def __call__(self, actions: Any, count: int) -> Commands:
        if self.continuous:
            return self._continuous(actions, count)
        index = indices(actions, self.size, count, "keeper action",
                        f"keeper_actions {self.name!r}")
        return Commands(self.ax[index], self.ay[index], self.catch[index],
                        self.catch_dir[index])

    def _continuous(self, actions: Any, count: int) -> Commands:
        table: ContinuousDashes = self.table
        arr = np.asarray(actions, np.float64)
        ok = arr.shape == (count, 2) and np.all(np.isfinite(arr))
        if not ok or np.any((arr[:, 0] < -1e-4) | (arr[:, 0] > table.max_power + 1e-4)
                            | (np.abs(arr[:, 1]) > table.max_direction + 1e-4)):
            raise ValueError(f"keeper actions must be {count} finite [power, direction_deg] in "
                             f"keeper_actions {self.name!r}: power in [0, {table.max_power:g}],"
                             f" direction in [-{table.max_direction:g}, "
                             f"{table.max_direction:g}] deg, got {actions!r}")
        power = np.clip(arr[:, 0], 0.0, table.max_power)
        direction = np.copysign(np.minimum(np.abs(arr[:, 1]), table.max_direction), arr[:, 1])
        ax, ay = dash_accels(self.P, power, direction)
        return Commands(ax, ay, np.zeros(count, np.bool_), np.full(count, np.nan))


def kicker_shots(actions: Any, space: spaces.Space, table: tuple[Action, ...], count: int
                 ) -> tuple[np.ndarray, np.ndarray]:
    """The kicker's actions as ``(angle_deg, power)`` arrays: a box's (checked as
    :func:`penaltyzoo.envs.inputs.box_shot`, put on its edge within its tolerance) or an aim
    table's indices."""
    if isinstance(space, spaces.Discrete):
        index = indices(actions, len(table), count, "kicker action", "kicker_actions 'aim'")
        return (np.array([a.angle for a in table])[index],
                np.array([a.power for a in table])[index])
    arr = np.asarray(actions)
    if arr.dtype.kind not in "iuf" or arr.shape != (count, 2) or not np.all(np.isfinite(arr)):
        raise ValueError(f"kicker actions must be {count} finite [angle_deg, power] of real "
                         f"numbers, got {actions!r}")
    arr = arr.astype(np.float64)
    low, high = space.low.astype(np.float64), space.high.astype(np.float64)
    if np.any(arr < low - BOX_TOLERANCE) or np.any(arr > high + BOX_TOLERANCE):
        raise ValueError(f"kicker actions {arr.tolist()} are outside the action space: angle in "
                         f"[{space.low[0]}, {space.high[0]}] deg, power in [0, {space.high[1]}]")
    arr = np.minimum(np.maximum(arr, low), high)        # np.clip's, without its overhead
    return arr[:, 0], arr[:, 1]
