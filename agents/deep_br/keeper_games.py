"""A Q-network keeper trained and played on N games at once (:class:`BatchedPenalty`).

Each game plays one counted trial after another: trial ``t`` of a call is seeded
``trial_seed(seed, t)``, as the league's trial loop seeds it, and its shot is drawn from the
``shooter`` (a kicker that cannot see the keeper: its shot is known at the trial's start).
While learning, every live game's transition goes to the replay each cycle and the network
takes ``updates_per_step`` gradient steps (:meth:`penaltyzoo.agents.dqn.learner.Learner.update`)
per cycle of all the games.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from penaltyzoo.agents.deep_br.batch_replay import BatchReplay
from penaltyzoo.agents.deep_br.features import clock_width, with_clock
from penaltyzoo.agents.deep_br.settings import BatchSettings, epsilon_at
from penaltyzoo.agents.dqn.config import DQNConfig
from penaltyzoo.agents.dqn.learner import Learner
from penaltyzoo.agents.dqn.network import numpy_forward
from penaltyzoo.core.outcomes import OUTCOMES, keeper_won
from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.sim.batched import layout as L

# the kicker's action indices for the games ``rows`` that start a trial
Shooter = Callable[[np.ndarray], np.ndarray]


@dataclass
class Tally:
    """What a call played: trials, the keeper's wins, and the records if they were kept."""

    trials: int = 0
    saves: int = 0
    records: list[dict[str, Any]] = field(default_factory=list)
    order: list[int] = field(default_factory=list)      # each record's trial index

    def keep(self, trial: int, record: dict[str, Any]) -> None:
        self.order.append(trial)
        self.records.append(record)

    def count(self, games: BatchedPenalty, trial_of: np.ndarray, ended: np.ndarray, seed: int,
              keep: bool) -> None:
        """The trials of the games ``ended`` (each the trial ``trial_of[i]``), their records
        kept (each with its seed) if ``keep``."""
        for i in ended:
            trial = int(trial_of[i])
            if keep:
                self.keep(trial, {"seed": trial_seed(seed, trial), **games.record(int(i))})
            self.saves += int(keeper_won(OUTCOMES[int(games.sim.outcome[i])]))
            self.trials += 1

    def in_order(self) -> Tally:
        """The records in trial order (games end in any order)."""
        self.records = [self.records[k] for k in np.argsort(self.order, kind="stable")]
        self.order = sorted(self.order)
        return self

    @property
    def rate(self) -> float:
        return self.saves / max(1, self.trials)


class KeeperGames:
    """The batched games of ``env_kwargs`` and the replay of a keeper ``learner``."""

    def __init__(self, env_kwargs: Mapping[str, Any], learner: Learner, config: DQNConfig,
                 settings: BatchSettings, rng: np.random.Generator) -> None:
        self.games = BatchedPenalty(settings.num_envs, **dict(env_kwargs))
        self.learner, self.config, self.settings, self.rng = learner, config, settings, rng
        self.blind = int(self.games.game.run_up_cycles) + 1
        self.n_actions = int(self.games.keeper_space.n)
        self.obs_dim = obs_dim(self.games, settings.clock)
        self.replay = BatchReplay(config.buffer_size, self.obs_dim, config.gamma, rng)
        self.trial_of = np.zeros(self.games.n, np.int64)    # each game's trial index
        self.played = 0                                      # trials learnt from so far

    def features(self) -> np.ndarray:
        g = self.games
        return with_clock(g.keeper_observations(), g.sim.Z[L.CYCLE], self.blind,
                          self.settings.clock)

    def _choose(self, x: np.ndarray, eps: float, hold: np.ndarray, until: np.ndarray
                ) -> np.ndarray:
        n = len(x)
        action = numpy_forward(self.learner.online.weights, x).argmax(axis=1)
        if eps > 0.0:
            rand = self.rng.random(n) < eps
            action = np.where(rand, self.rng.integers(self.n_actions, size=n), action)
        cycle = self.games.sim.Z[L.CYCLE]
        return np.where(cycle < until, hold, action)

    def _start(self, rows: np.ndarray, first: int, seed: int, shooter: Shooter) -> None:
        seeds: list[int | None] = [None] * self.games.n
        for k, i in enumerate(rows):
            seeds[i] = trial_seed(seed, first + k)
            self.trial_of[i] = first + k
        mask = np.zeros(self.games.n, np.bool_)
        mask[rows] = True
        self.games.reset(seeds, mask)
        shots = np.zeros(self.games.n, np.int64)
        shots[rows] = shooter(rows)
        self.games.kick(shots, mask)

    def play(self, shooter: Shooter, trials: int, seed: int, learn: bool,
             keep_records: bool = False) -> Tally:
        """``trials`` trials against ``shooter``, learning or greedy."""
        n, s, tally = self.games.n, self.settings, Tally()
        active = np.zeros(n, np.bool_)
        rows = np.arange(min(n, trials))
        self._start(rows, 0, seed, shooter)
        active[rows], started = True, len(rows)
        hold, until = np.zeros(n, np.int64), np.zeros(n, np.int64)
        self._plan_holds(rows, hold, until, learn, self.played)
        while active.any():
            eps = epsilon_at(s, self.played + tally.trials) if learn else 0.0
            x = self.features()
            action = self._choose(x, eps, hold, until)
            reward, _, term, trunc = self.games.keeper_step(action, active)
            if learn:
                live = np.flatnonzero(active)
                self.replay.add(x[live], action[live], reward[live] * self.config.reward_scale,
                                self.features()[live], term[live])
                self.replay.train(self.learner, self.settings, self.config.batch_size)
            ended = np.flatnonzero(active & (term | trunc))
            tally.count(self.games, self.trial_of, ended, seed, keep_records)
            again = ended[:max(0, trials - started)]
            active[ended] = False
            if len(again):
                self._start(again, started, seed, shooter)
                self._plan_holds(again, hold, until, learn, self.played + tally.trials)
                active[again], started = True, started + len(again)
        if learn:
            self.played += tally.trials
        return tally.in_order()

    def _plan_holds(self, rows: np.ndarray, hold: np.ndarray, until: np.ndarray, learn: bool,
                    done: int) -> None:
        until[rows] = 0
        if not learn or self.settings.explore != "hold":
            return
        eps = epsilon_at(self.settings, done)
        pick = rows[self.rng.random(len(rows)) < eps]
        hold[pick] = self.rng.integers(self.n_actions, size=len(pick))
        until[pick] = self.rng.integers(1, self.blind + 1, size=len(pick))



def obs_dim(games: BatchedPenalty, clock: bool) -> int:
    """The keeper network's input width: the env's observation and the clock."""
    blind = int(games.game.run_up_cycles) + 1
    return int(np.prod(games.keeper_observation_space.shape)) + clock_width(blind, clock)
