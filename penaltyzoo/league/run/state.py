"""A league's state: the league it starts as (:func:`initial_state`), and its state.json read
back with the config's PFSP windows (:func:`read_state`).  Its checkpoints are kept by
:class:`penaltyzoo.league.run.checkpoint_store.CheckpointStore`; the state itself is
:class:`penaltyzoo.league.run.league_state.LeagueState`.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.game.game_value import kicker_payloads
from penaltyzoo.league.run.checkpoint_store import CheckpointStore
from penaltyzoo.league.run.config import LeagueConfig, Member, load_league_config
from penaltyzoo.league.run.entries import (
    POPULATIONS,
    Entry,
    Learner,
    pending_pairs,
    snapshot_entry,
)
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.league.run.matchmaking import WinRates
from penaltyzoo.league.run.ratings import Ratings
from penaltyzoo.league.workers.checkpoint_bytes import checkpoint_bytes, frozen_bytes
from penaltyzoo.play.agent import build_agent


def read_state(data: dict[str, Any], cfg: LeagueConfig) -> LeagueState:
    """The league state of state.json ``data`` (ValueError naming any bad field)."""
    return LeagueState.from_dict(data, {name: cfg.matchmaking_of(name).pfsp_window
                                        for name in data.get("win_rates", {})})


def load_state(run_dir: str | Path) -> LeagueState:
    """The state the league in ``run_dir`` last committed (state.json, read with the PFSP
    windows of its config.toml)."""
    run_dir = Path(run_dir)
    data = json.loads((run_dir / "state.json").read_text(encoding="utf-8"))
    return read_state(data, load_league_config(run_dir / "config.toml"))


def initial_state(cfg: LeagueConfig, seed: int, env_kwargs: dict[str, Any],
                  store: CheckpointStore) -> LeagueState:
    """A new league: learners at version 0, fixed entries, initial snapshots, the probe
    shots, everyone rated, every frozen pair pending."""
    env = raw_env(**env_kwargs)
    entries: list[Entry] = []
    learners: list[Learner] = []
    ratings = Ratings(cfg.ratings.model, cfg.ratings.tau)
    for population in POPULATIONS:
        for m in cfg.members(population):
            if m.learner:
                _add_learner(cfg, m, population, seed, env, store, entries, learners, ratings)
            else:
                _add_fixed(m, population, store, entries, ratings)
    if cfg.league.probe_shots:
        # the kicker's pure strategies, as V_grid's columns: its shots, or, if it may wait,
        # its timed strategies (a shot alone says nothing of when it is struck)
        for probe in kicker_payloads(env):
            entries.append(Entry(probe.label, "kicker", probe.spec, dict(probe.args),
                                 None, "probe_shots", None, 0, False))
            ratings.add(probe.label, "kicker", frozen=True)
    env.close()
    win_rates = {x.name: WinRates(cfg.matchmaking_of(x.name).pfsp_window) for x in learners}
    return LeagueState(entries=entries, learners=learners, ratings=ratings, win_rates=win_rates,
                       pending=pending_pairs(entries, {}), checksums=dict(store.sums))


def _add_learner(cfg: LeagueConfig, m: Member, population: str, seed: int, env: raw_env,
                 store: CheckpointStore, entries: list[Entry], learners: list[Learner],
                 ratings: Ratings) -> None:
    """A learner at version 0 (from its checkpoint, if it names one), with its initial
    snapshot if the config asks for it."""
    setup_seed = derive_seed(seed, "learner", m.name)
    agent = build_agent(m.spec, population, env, setup_seed, **m.args)
    if m.checkpoint is not None:
        agent.load(m.checkpoint)
    file = store.write(f"{m.name}@v0.ckpt", checkpoint_bytes(agent))
    learners.append(Learner(m.name, population, 0, file, file, setup_seed))
    ratings.add(m.name, population, frozen=False)
    if cfg.snapshots_of(m.name).initial:
        store.note_weights(file, frozen_bytes(agent))
        entries.append(snapshot_entry(learners[-1], m, 0,
                                      store.snapshot(file, learners[-1].label)))
        ratings.add(entries[-1].name, population, frozen=True, like=m.name)


def _add_fixed(m: Member, population: str, store: CheckpointStore, entries: list[Entry],
               ratings: Ratings) -> None:
    file = None
    if m.checkpoint is not None:
        file = store.write(f"{m.name}.ckpt", Path(m.checkpoint).read_bytes())
    entries.append(Entry(m.name, population, m.spec, dict(m.args), file, m.name, None, 0,
                         m.in_pool))
    ratings.add(m.name, population, frozen=True)
