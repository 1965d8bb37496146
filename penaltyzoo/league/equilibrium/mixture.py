"""The league's Nash keeper and Nash kicker as players: ``league:RUN_DIR``.

:class:`LeagueMixture` reads a league's folder
(:class:`penaltyzoo.league.equilibrium.saved.SavedLeague`),
builds every entry of its role that the Nash mixture of the league's payoff matrix plays, frozen
from its checkpoint, and at the start of each trial draws one of them by its Nash weight (from
its own seeded generator) to play the whole trial.  It is registered by entry point as
``league`` for both roles, with the spec argument ``run_dir``, so it goes wherever a spec goes::

    penaltyzoo eval --keeper league:runs/league-small-seed0 --kicker fixed --trials 2000

The mixture never learns: its members are frozen snapshots.  ``counts`` says how many trials
each member played.
"""

from __future__ import annotations

import json
from collections.abc import Mapping
from dataclasses import replace
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.equilibrium.saved import SavedLeague
from penaltyzoo.league.workers.checkpoint_bytes import load_bytes
from penaltyzoo.league.workers.tasks import reseed
from penaltyzoo.play.agent import Agent, AgentContext, BaseAgent, make_agent

# env options that decide what the members see and do; the rest (rewards) they never read
_MEMBER_ENV_KEYS = ("preset", "keeper_observation", "observation_options", "keeper_actions",
                    "keeper_stay", "kicker_actions", "kicker_aims", "kicker_powers",
                    "kicker_aim_margin", "max_shot_angle", "run_up_cycles")


def _plain(value: Any) -> Any:
    return json.loads(json.dumps(value, default=str))


class LeagueMixture(BaseAgent):
    """A league's Nash mixture of one role's frozen entries; one entry plays each trial."""

    spec_argument = "run_dir"

    def __init__(self, run_dir: str | Path) -> None:
        super().__init__()
        self.league = SavedLeague(run_dir)
        self.run_dir = Path(run_dir)
        self.name = f"league[{self.run_dir.name}]"
        self.members: list[Agent] = []
        self.labels: list[str] = []
        self.weights = np.zeros(0)
        self.counts = np.zeros(0, dtype=np.int64)
        self.current: int | None = None

    @classmethod
    def env_of(cls, run_dir: str | Path) -> dict[str, Any]:
        """The env the league in ``run_dir`` played in: where its mixtures play
        (:func:`penaltyzoo.play.agent.player_env`), so a command needs no env options."""
        return SavedLeague(run_dir).env_kwargs

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        self._check_env(context.env_config)
        entries = self.league.mixture(context.role)
        self.members, self.labels = [], []
        for i, entry in enumerate(entries):
            seed = derive_seed(context.seed, "league-member", entry.name)
            member = make_agent(entry.spec, context.role, **entry.args)
            member.setup(replace(context, seed=seed))
            if entry.checkpoint is not None:
                load_bytes(member, self.league.checkpoint_bytes(entry), entry.checkpoint.name,
                           self.league.side_files(entry))
            member.train(False)
            reseed(member, derive_seed(seed, "frozen", i))
            self.members.append(member)
            self.labels.append(entry.name)
        self.weights = np.asarray([e.weight for e in entries])
        self.counts = np.zeros(len(entries), dtype=np.int64)
        self.current = None

    def _check_env(self, env_config: Mapping[str, Any]) -> None:
        """The members were trained in the league's env: refuse another one, naming what
        differs."""
        env = raw_env(**self.league.env_kwargs)
        league_env = env.config
        env.close()
        differ = [k for k in _MEMBER_ENV_KEYS
                  if _plain(league_env.get(k)) != _plain(env_config.get(k))]
        if differ:
            shown = ", ".join(f"{k} = {league_env.get(k)!r} (here {env_config.get(k)!r})"
                              for k in differ)
            raise ValueError(f"league:{self.run_dir}: its entries played in another env: "
                             f"{shown}; play it in its league's env (scenario "
                             f"{self.league.cfg.scenario!r} with the config's [env] table), "
                             "which `penaltyzoo eval` and `render` use when given no env "
                             "options")

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        if self.current is None:               # the trial's first action: draw its member
            self.current = int(self.rng.choice(len(self.members), p=self.weights))
            self.counts[self.current] += 1
        return self.members[self.current].act(observation, info)

    def end_trial(self, record: Mapping[str, Any]) -> None:
        if self.current is not None:
            self.members[self.current].end_trial(record)
        self.current = None

    def train(self, mode: bool = True) -> None:
        """A mixture of frozen snapshots: its members stay in evaluation mode."""
        self.training = mode
