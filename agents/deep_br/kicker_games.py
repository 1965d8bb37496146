"""A Q-network kicker trained and played on N games at once, against a keeper driven on the
same games (:func:`.opponents.keeper_driver`), in a scenario where the kicker shoots at the
trial's start (``contested``: it sees nothing of the keeper).

A trial is one decision: the shot, epsilon-greedy on the kicker's observation, then the
keeper plays the trial out, and the transition (observation, shot, the kicker's reward,
terminal) goes to the replay.  Trial ``t`` of a call is seeded ``trial_seed(seed, t)``.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any

import numpy as np

from penaltyzoo.agents.deep_br.batch_replay import BatchReplay
from penaltyzoo.agents.deep_br.keeper_games import Tally
from penaltyzoo.agents.deep_br.settings import BatchSettings, epsilon_at
from penaltyzoo.agents.dqn.config import DQNConfig
from penaltyzoo.agents.dqn.learner import Learner
from penaltyzoo.agents.dqn.network import numpy_forward
from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.batch_game import BatchedPenalty

# the keeper's action in every game, given the games still on
KeeperAct = Callable[[np.ndarray], np.ndarray]


class KickerGames:
    """The batched games of ``env_kwargs`` and the replay of a kicker ``learner``."""

    def __init__(self, env_kwargs: Mapping[str, Any], learner: Learner, config: DQNConfig,
                 settings: BatchSettings, rng: np.random.Generator) -> None:
        self.games = BatchedPenalty(settings.num_envs, **dict(env_kwargs))
        self.learner, self.config, self.settings, self.rng = learner, config, settings, rng
        self.n_actions = int(self.games.kicker_space.n)
        self.obs_dim = int(np.prod(self.games.kicker_observation_space.shape))
        self.replay = BatchReplay(config.buffer_size, self.obs_dim, config.gamma, rng)
        n = self.games.n
        self.trial_of, self.shot = np.zeros(n, np.int64), np.zeros(n, np.int64)
        self.first_obs = np.zeros((n, self.obs_dim), np.float32)
        self.played = 0

    def _start(self, rows: np.ndarray, first: int, seed: int, eps: float) -> None:
        g = self.games
        seeds: list[int | None] = [None] * g.n
        for k, i in enumerate(rows):
            seeds[i] = trial_seed(seed, first + k)
            self.trial_of[i] = first + k
        mask = np.zeros(g.n, np.bool_)
        mask[rows] = True
        g.reset(seeds, mask)
        x = np.asarray(g.kicker_observations(), np.float32).reshape(g.n, -1)[rows]
        shot = numpy_forward(self.learner.online.weights, x).argmax(axis=1)
        rand = self.rng.random(len(rows)) < eps
        shot = np.where(rand, self.rng.integers(self.n_actions, size=len(rows)), shot)
        self.first_obs[rows], self.shot[rows] = x, shot
        shots = np.zeros(g.n, np.int64)
        shots[rows] = shot
        g.kick(shots, mask)

    def play(self, keeper: KeeperAct, trials: int, seed: int, learn: bool,
             keep_records: bool = False) -> Tally:
        """``trials`` trials against ``keeper``; the tally's ``saves`` are the keeper's."""
        g, tally = self.games, Tally()
        active = np.zeros(g.n, np.bool_)
        rows = np.arange(min(g.n, trials))
        self._start(rows, 0, seed, self._eps(learn, 0))
        active[rows], started = True, len(rows)
        while active.any():
            _, kicker_r, term, trunc = g.keeper_step(keeper(active), active)
            ended = np.flatnonzero(active & (term | trunc))
            if learn and len(ended):
                x = self.first_obs[ended]
                self.replay.add(x, self.shot[ended], kicker_r[ended] * self.config.reward_scale,
                                x, np.ones(len(ended), np.bool_))
            if learn:
                self.replay.train(self.learner, self.settings, self.config.batch_size)
            tally.count(self.games, self.trial_of, ended, seed, keep_records)
            again = ended[:max(0, trials - started)]
            active[ended] = False
            if len(again):
                self._start(again, started, seed, self._eps(learn, tally.trials))
                active[again], started = True, started + len(again)
        if learn:
            self.played += tally.trials
        return tally.in_order()

    def _eps(self, learn: bool, done: int) -> float:
        return epsilon_at(self.settings, self.played + done) if learn else 0.0
