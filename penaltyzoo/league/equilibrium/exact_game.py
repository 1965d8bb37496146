"""A scenario's penalty as the batched engine plays it for exact best responses: a kicker's
shot from its action table struck at the run-up's end, a keeper that plays a blind action
sequence through the run-up (cycles 0 to ``run_up_cycles``: it cannot see the shot, struck in
the last of them) and then the oracle's reaction (:mod:`.exact_oracle`).

Streams are bulk rows of uniforms (``BatchedSimulator.reset_uniforms``): replicate ``r`` is a
shot and a row, the same for every keeper sequence it is played against (common random
numbers), so two sequences are compared on the same draws.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.envs.actions import CATCH, shot_label
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.timing import WAIT
from penaltyzoo.league.equilibrium.exact_oracle import OracleReaction
from penaltyzoo.sim.batched.engine import BatchedSimulator

GOAL = OUTCOMES.index("goal")
WIDTH = 160          # uniforms in a replicate's row: a trial rarely draws more (then: spill)
CHUNK = 8192         # trials stepped together


@dataclass
class Replicates:
    """``shots[r]`` (an index into the kicker's table) and ``rows[r]`` (its uniforms)."""

    shots: np.ndarray
    rows: np.ndarray

    @classmethod
    def draw(cls, rng: np.random.Generator, n: int, kicker_mix: np.ndarray) -> Replicates:
        return cls(rng.choice(len(kicker_mix), n, p=kicker_mix), rng.random((n, WIDTH)))


class ExactGame:
    """The batched game of the env ``env_kwargs`` (a scenario's keyword arguments)."""

    watching = False      # whether the kicker may wait (``exact_watching.WatchingGame``)

    def __init__(self, env_kwargs: Mapping[str, Any], chunk: int = CHUNK) -> None:
        env = raw_env(**dict(env_kwargs))
        if bool(getattr(env, "kicker_may_wait", False)) != self.watching:
            raise ValueError("ExactGame needs a kicker that cannot see the keeper "
                             "(contested-like scenarios), WatchingGame one that may wait "
                             f"(watching-like); this env has kicker_may_wait="
                             f"{env.kicker_may_wait}")
        self.preset, self.noise = env.preset, env.sim.noise
        self.keeper_actions = tuple(env.keeper_action_table)
        # the shots (a kicker that may wait has the wait as its table's last entry)
        self.kicker_actions = tuple(a for a in env.kicker_action_table if a.kind != WAIT.kind)
        self.run_up, self.max_cycles = int(env.run_up_cycles), int(env.max_cycles)
        self.blind = self.run_up + 1
        self.reaction = OracleReaction(self.preset, self.keeper_actions)
        acc = [self.preset.dash_accel(a.power, a.angle) if a.kind != CATCH else (0.0, 0.0)
               for a in self.keeper_actions]
        self.ax, self.ay = np.asarray(acc, np.float64).T.copy()
        self.is_catch = np.asarray([a.kind == CATCH for a in self.keeper_actions])
        self.catch_dir = np.asarray([a.angle if a.kind == CATCH else np.nan
                                     for a in self.keeper_actions])
        self.angles = np.asarray([a.angle for a in self.kicker_actions])
        self.powers = np.asarray([a.power for a in self.kicker_actions])
        self.chunk = int(chunk)
        self.sim = BatchedSimulator(self.preset, self.chunk, self.noise, block=WIDTH)

    def mix(self, kicker_mix: Any) -> np.ndarray:
        """A probability vector over the kicker's table (checked)."""
        mix = np.asarray(kicker_mix, np.float64)
        if mix.shape != (len(self.kicker_actions),) or np.any(mix < 0) or mix.sum() <= 0:
            raise ValueError(f"kicker_mix must be {len(self.kicker_actions)} non-negative "
                             f"weights over the kicker's action table, got {kicker_mix!r}")
        return mix / mix.sum()

    def saves(self, sequences: np.ndarray, reps: Replicates, pairs: tuple[np.ndarray, np.ndarray]
              ) -> np.ndarray:
        """Whether trial ``(sequences[s], replicate r)`` of each pair ``(s, r)`` was not a goal;
        a sequence row of -1 entries is the oracle from the start."""
        s_idx, r_idx = pairs
        out = np.empty(len(s_idx), np.bool_)
        for start in range(0, len(s_idx), self.chunk):
            s, r = s_idx[start:start + self.chunk], r_idx[start:start + self.chunk]
            out[start:start + len(s)] = self._play(sequences[s], reps.shots[r], reps.rows[r])
        return out

    def _play(self, seqs: np.ndarray, shots: np.ndarray, rows: np.ndarray) -> np.ndarray:
        m, sim = len(seqs), self.sim
        mask = np.zeros(sim.n, np.bool_)
        mask[:m] = True
        pad = np.zeros((sim.n, WIDTH))
        pad[:m] = rows
        sim.reset_uniforms(pad, mask)
        angle, power = np.zeros(sim.n), np.zeros(sim.n)
        angle[:m], power[:m] = self.angles[shots], self.powers[shots]
        sim.set_shot(angle, power, at_cycle=self.run_up, mask=mask)
        blind = np.full((sim.n, self.blind), -1, np.int64)
        blind[:m] = seqs
        for t in range(self.max_cycles):
            live = mask & ~sim.done
            if not live.any():
                break
            action = self.reaction(sim.F)
            if t < self.blind:
                action = np.where(blind[:, t] >= 0, blind[:, t], action)
            sim.step_accel(self.ax[action], self.ay[action], self.is_catch[action],
                           self.catch_dir[action], max_cycles=self.max_cycles, mask=live)
        return sim.outcome[:m] != GOAL


def mix_of_labels(game: ExactGame, weights: Mapping[str, float]) -> np.ndarray:
    """A kicker mixture named by shot labels (``shot[-22.6,70]``, as
    ``penaltyzoo/data/game_values/scenarios.json`` writes them) as weights over the kicker's
    table."""
    labels = [shot_label(a.angle, a.power) for a in game.kicker_actions]
    unknown = sorted(set(weights) - set(labels))
    if unknown:
        raise ValueError(f"unknown shots {unknown}; the kicker's shots are {labels}")
    return game.mix([float(weights.get(label, 0.0)) for label in labels])
