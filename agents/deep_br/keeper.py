"""``deep-keeper``: a DQN keeper that learns as a league's best-response learner on batched
games (:mod:`.keeper_games`), against a kicker that cannot see it (``contested``).

Its defaults are what the diagnosis of issue 24 found a best response needs (``DEFAULTS``,
:class:`.settings.BatchSettings`): the clock in its observation (the run-up's observation is
otherwise the same at every cycle while the keeper stands), the sparse outcome reward of the
env it learns in (the league's ``shaped`` reward pays for distance to the ball's line, which a
keeper committed to the wrong side recovers, and so it commits at two-thirds power), and many
more updates than the league's trial-by-trial DQN gets (about 100,000 trials, not 8,000).
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from penaltyzoo.agents.deep_br.base import DeepLearner
from penaltyzoo.agents.deep_br.features import with_clock
from penaltyzoo.agents.deep_br.keeper_games import KeeperGames, Shooter, Tally
from penaltyzoo.agents.deep_br.opponents import kicker_shooter


class DeepKeeper(DeepLearner):
    """A Q-network keeper trained on batched games (see the module docstring)."""

    name = "deep-keeper"
    role = "keeper"
    format_tag = "penaltyzoo-deep-keeper"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**kwargs)
        self._games: KeeperGames | None = None
        self._games_env: dict[str, Any] | None = None

    def games(self, env_kwargs: Mapping[str, Any]) -> KeeperGames:
        """The batched games of ``env_kwargs`` and their replay, kept while the env is the
        same (a league task's matches fill one replay)."""
        if self._games is None or self._games_env != dict(env_kwargs):
            self._games = KeeperGames(env_kwargs, self.learner, self.config, self.settings,
                                      self.rng)
            self._games_env = dict(env_kwargs)
        self._games.learner = self.learner
        return self._games

    def train_on(self, env_kwargs: Mapping[str, Any], shooter: Shooter, trials: int,
                 seed: int, keep_records: bool = False) -> Tally:
        """``trials`` learning trials against ``shooter`` (kicker action indices per game)."""
        tally = self.games(env_kwargs).play(shooter, trials, seed, True, keep_records)
        self.trials += tally.trials
        return tally

    def learn_against(self, env_kwargs: Mapping[str, Any], kicker: Any, trials: int,
                      seed: int) -> list[dict[str, Any]]:
        """A league match: ``trials`` learning trials against the frozen ``kicker`` agent;
        their records (each with its seed), as the trial loop would return them."""
        games = self.games(env_kwargs)
        return self.train_on(env_kwargs, kicker_shooter(kicker, games.games), trials, seed,
                             keep_records=True).records

    def act_batch(self, observations: np.ndarray, infos: Mapping[str, Any]) -> np.ndarray:
        """Greedy actions of many games at once (a kicker learner's batched opponent, the
        batched engine's evaluations): the batched act of every player, its clock from
        ``infos["cycle"]``."""
        x = with_clock(observations, np.asarray(infos["cycle"]), self.blind, self.uses_clock)
        return self.q(x).argmax(axis=1)
