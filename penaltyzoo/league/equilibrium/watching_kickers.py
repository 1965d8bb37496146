"""Kickers that may wait, as vectorised rules the batched watching game
(:class:`.exact_watching.WatchingGame`) plays in the loop.

A rule is called once a cycle of the run-up, for the trials whose kicker has not shot yet:
``rule(F, cycle, prefix)`` with ``F`` the engine's state columns of those trials (what the
kicker sees: the keeper's position and velocity), the cycle, and each trial's *prefix code*,
the keeper's actions so far as one integer (:func:`prefix_code`).  It returns one action a
trial: a shot's index in the kicker's table, or ``wait`` (the table's length), which is not
allowed at the last cycle ``run_up``.

* :class:`TimedShot`: one shot at a fixed cycle, whatever it sees (the blind timed kicker,
  ``agents.timed.TimedKicker``);
* :class:`Reactive`: waits until the keeper is more than ``threshold`` metres off the centre,
  then shoots to the other side (``agents.timed.ReactiveKicker``, written again here: agents/
  sits above the package);
* :class:`PrefixPolicy`: an action for every prefix of the keeper's run-up it knows, the form
  of the backward induction's best reply (:mod:`.watching_kicker`); a prefix it does not know
  (a keeper off the mixture it answered) gets the shot it would take at the deepest prefix it
  knows.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass, field

import numpy as np

from penaltyzoo.sim.batched import layout as L


def prefix_code(actions: Sequence[int], n_actions: int) -> int:
    """The code of a prefix of keeper actions: ``sum(a_i * n_actions**i)``."""
    return int(sum(int(a) * n_actions ** i for i, a in enumerate(actions)))


@dataclass(frozen=True)
class TimedShot:
    """Shot ``shot`` at cycle ``cycle``, the wait before it."""

    shot: int
    cycle: int
    wait: int

    @property
    def label(self) -> str:
        return f"timed[{self.shot}@{self.cycle}]"

    def __call__(self, F: np.ndarray, cycle: int, prefix: np.ndarray) -> np.ndarray:
        return np.full(F.shape[1], self.shot if cycle >= self.cycle else self.wait, np.int64)


@dataclass(frozen=True)
class Reactive:
    """The wait until ``|keeper_y| > threshold``, then shot ``to_right`` (the keeper moved to
    its left, +y) or ``to_left``; at the last cycle ``run_up`` without a move, ``fallback``.
    A ``patient`` one looks only at the last cycle, at where the keeper is then (a keeper on
    one side but moving to the other fools it)."""

    to_right: int
    to_left: int
    fallback: int
    run_up: int
    wait: int
    threshold: float = 0.05
    patient: bool = False

    @property
    def label(self) -> str:
        return (f"reactive[{self.to_right}/{self.to_left},fallback {self.fallback}"
                f"{',patient' if self.patient else ''}]")

    def __call__(self, F: np.ndarray, cycle: int, prefix: np.ndarray) -> np.ndarray:
        ky = F[L.KY]
        away = np.where(ky > 0.0, self.to_right, self.to_left)
        last = cycle >= self.run_up
        idle = self.fallback if last else self.wait
        moved = np.abs(ky) > self.threshold
        if self.patient and not last:
            moved = np.zeros_like(moved)
        return np.where(moved, away, idle).astype(np.int64)


@dataclass
class PrefixPolicy:
    """``actions[t][code]``: the action at cycle t after the keeper's prefix ``code``, and
    ``shots[t][code]`` the best shot there (what an unknown prefix below it is answered with)."""

    actions: list[Mapping[int, int]]
    shots: list[Mapping[int, int]]
    n_actions: int
    wait: int
    name: str = "tree"
    _tables: list[tuple[np.ndarray, np.ndarray, np.ndarray]] = field(default_factory=list,
                                                                      repr=False)

    @property
    def label(self) -> str:
        return self.name

    def __post_init__(self) -> None:
        for acts, shots in zip(self.actions, self.shots, strict=True):
            keys = np.asarray(sorted(acts), np.int64)
            self._tables.append((keys, np.asarray([acts[k] for k in keys], np.int64),
                                 np.asarray([shots[k] for k in keys], np.int64)))

    def __call__(self, F: np.ndarray, cycle: int, prefix: np.ndarray) -> np.ndarray:
        out = np.full(len(prefix), -1, np.int64)
        for t in range(cycle, -1, -1):       # the deepest known prefix first
            keys, acts, shots = self._tables[t]
            if len(keys) == 0:
                continue
            code = prefix % (self.n_actions ** t)
            pos = np.clip(np.searchsorted(keys, code), 0, len(keys) - 1)
            known = (keys[pos] == code) & (out < 0)
            out[known] = acts[pos[known]] if t == cycle else shots[pos[known]]
        if np.any(out < 0):
            raise ValueError("a prefix policy must know the empty prefix (cycle 0)")
        return out
