"""The ``watching`` penalty as the batched engine plays it for exact best responses: a kicker
that may wait, in the loop, against a keeper that plays a blind action sequence while the
ball is at rest and the oracle's reaction once it moves.

As in the single env (``envs.aec``, ``kicker_may_wait``), each cycle ``t`` of the run-up the
kicker first acts on the state after ``t`` cycles (shoot, struck that very cycle, or wait; at
cycle ``run_up`` it must shoot), then the keeper acts on what it saw before the kick: its
sequence's entry ``t`` while the ball is at rest, so a shot at cycle ``t`` meets the keeper's
actions ``0..t`` and then the oracle.  Entries of the sequence after the kick are never
played.

The kicker is a population of vectorised rules (:mod:`.watching_kickers`), replicate ``r``
one rule's index and one row of uniforms (:class:`.exact_game.Replicates`, its ``shots`` the
rules' indices here), so the keeper's screen (:func:`.exact_keeper.keeper_best_response`,
which needs only ``mix`` and ``saves``) runs unchanged on common random numbers with the
kicker reacting to what it sees.
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from penaltyzoo.league.equilibrium.exact_game import CHUNK, WIDTH, ExactGame
from penaltyzoo.league.equilibrium.watching_kickers import Reactive, TimedShot
from penaltyzoo.sim.batched import layout as L

KickerRule = Callable[[np.ndarray, int, np.ndarray], np.ndarray]


class WatchingGame(ExactGame):
    """The batched game of a watching-like env (``kicker_may_wait``), against ``kickers``."""

    watching = True

    def __init__(self, env_kwargs: Mapping[str, Any], kickers: Sequence[KickerRule] = (),
                 chunk: int = CHUNK) -> None:
        super().__init__(env_kwargs, chunk)
        self.wait = len(self.kicker_actions)
        self.kickers = tuple(kickers)

    def with_kickers(self, kickers: Sequence[KickerRule]) -> WatchingGame:
        """The same game (sharing its engine) against another kicker population."""
        other = copy.copy(self)
        other.kickers = tuple(kickers)
        return other

    def timed(self, shot: int, cycle: int) -> TimedShot:
        return TimedShot(int(shot), int(cycle), self.wait)

    def reactive(self, to_right: int, to_left: int, fallback: int, threshold: float = 0.05,
                 patient: bool = False) -> Reactive:
        return Reactive(int(to_right), int(to_left), int(fallback), self.run_up, self.wait,
                        float(threshold), bool(patient))

    def shot_index(self, angle: float, power: float) -> int:
        """The table's shot nearest ``(angle, power)``."""
        return int(np.argmin(np.abs(self.angles - angle) + np.abs(self.powers - power)))

    def mix(self, kicker_mix: Any) -> np.ndarray:
        """A probability vector over the kicker population (checked)."""
        mix = np.asarray(kicker_mix, np.float64)
        if not self.kickers:
            raise ValueError("this watching game has no kickers; give them with with_kickers")
        if mix.shape != (len(self.kickers),) or np.any(mix < 0) or mix.sum() <= 0:
            raise ValueError(f"kicker_mix must be {len(self.kickers)} non-negative weights, one "
                             f"a kicker of the population, got {kicker_mix!r}")
        return mix / mix.sum()

    def _play(self, seqs: np.ndarray, kickers: np.ndarray, rows: np.ndarray) -> np.ndarray:
        m, sim, n_act = len(seqs), self.sim, len(self.keeper_actions)
        mask = np.zeros(sim.n, np.bool_)
        mask[:m] = True
        pad = np.zeros((sim.n, WIDTH))
        pad[:m] = rows
        sim.reset_uniforms(pad, mask)
        blind = np.full((sim.n, self.blind), -1, np.int64)
        blind[:m] = seqs
        rule = np.full(sim.n, -1, np.int64)
        rule[:m] = kickers
        waiting = mask.copy()
        prefix = np.zeros(sim.n, np.int64)
        for t in range(self.max_cycles):
            live = mask & ~sim.done
            if not live.any():
                break
            if t <= self.run_up:
                self._kick(t, live & waiting, rule, prefix)
                waiting &= ~(sim.Z[L.SHOT_SET] != 0)
            action = self.reaction(sim.F)
            if t < self.blind:
                at_rest = (sim.F[L.BVX] == 0.0) & (sim.F[L.BVY] == 0.0)
                action = np.where((blind[:, t] >= 0) & at_rest, blind[:, t], action)
                prefix += action * n_act ** t
            sim.step_accel(self.ax[action], self.ay[action], self.is_catch[action],
                           self.catch_dir[action], max_cycles=self.max_cycles, mask=live)
        return sim.outcome[:m] != L.GOAL

    def _kick(self, t: int, asking: np.ndarray, rule: np.ndarray, prefix: np.ndarray) -> None:
        """The kickers of ``asking`` act at cycle ``t``: those that shoot are struck now."""
        choice = np.full(self.sim.n, self.wait, np.int64)
        for k in np.unique(rule[asking]):
            idx = np.flatnonzero(asking & (rule == k))
            choice[idx] = self.kickers[k](self.sim.F[:, idx], t, prefix[idx])
        if t == self.run_up and np.any(choice[asking] == self.wait):
            raise ValueError(f"a kicker waited at cycle run_up={self.run_up}, where it must "
                             "shoot")
        shoot = asking & (choice != self.wait)
        if shoot.any():
            j = np.where(shoot, choice, 0)
            self.sim.set_shot(self.angles[j], self.powers[j], at_cycle=t, mask=shoot)
