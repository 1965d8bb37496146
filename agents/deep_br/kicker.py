"""``deep-kicker``: a DQN kicker over the scenario's discrete shots that learns as a league's
best-response learner on batched games (:mod:`.kicker_games`), in a scenario whose kicker
shoots at once (``contested``).  A trial is one decision, so its Q-values are the goal rates
of the shots against the keeper it trains against; its defaults are the deep keeper's
(:mod:`.base`) with far fewer trials to settle epsilon (14 shots, no run-up to explore).

A kicker that watches the keeper (``watching``: it may wait, and sees the keeper's position,
velocity and the clock) is not played on the batched games yet; this learner refuses it.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from penaltyzoo.agents.deep_br.base import DeepLearner
from penaltyzoo.agents.deep_br.keeper_games import Tally
from penaltyzoo.agents.deep_br.kicker_games import KeeperAct, KickerGames
from penaltyzoo.agents.deep_br.opponents import keeper_driver
from penaltyzoo.play.agent import AgentContext

KICKER_DEFAULTS: dict[str, Any] = {"clock": False, "decay_trials": 20_000, "warmup": 500,
                                   "updates_per_step": 1}


class DeepKicker(DeepLearner):
    """A Q-network kicker trained on batched games (see the module docstring)."""

    name = "deep-kicker"
    role = "kicker"
    format_tag = "penaltyzoo-deep-kicker"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__(**{**KICKER_DEFAULTS, **kwargs})
        self._games: KickerGames | None = None
        self._games_env: dict[str, Any] | None = None

    def setup(self, context: AgentContext) -> None:
        if context.env_config.get("kicker_may_wait"):
            raise ValueError("deep-kicker shoots at the trial's start; a kicker that may wait "
                             "(kicker_may_wait, the 'watching' scenario) is not supported yet")
        super().setup(context)

    def games(self, env_kwargs: Mapping[str, Any]) -> KickerGames:
        """The batched games of ``env_kwargs`` and their replay (kept while the env is)."""
        if self._games is None or self._games_env != dict(env_kwargs):
            self._games = KickerGames(env_kwargs, self.learner, self.config, self.settings,
                                      self.rng)
            self._games_env = dict(env_kwargs)
        self._games.learner = self.learner
        return self._games

    def train_on(self, env_kwargs: Mapping[str, Any], keeper: KeeperAct, trials: int,
                 seed: int, keep_records: bool = False) -> Tally:
        """``trials`` learning trials against ``keeper`` (actions of the live games)."""
        tally = self.games(env_kwargs).play(keeper, trials, seed, True, keep_records)
        self.trials += tally.trials
        return tally

    def learn_against(self, env_kwargs: Mapping[str, Any], keeper: Any, trials: int,
                      seed: int) -> list[dict[str, Any]]:
        """A league match against the frozen ``keeper`` agent; the trials' records."""
        games = self.games(env_kwargs)
        return self.train_on(env_kwargs, keeper_driver(keeper, games.games), trials, seed,
                             keep_records=True).records
