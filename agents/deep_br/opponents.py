"""A league's frozen opponents driven on N batched games: a kicker asked for the shots of the
games that start a trial, a keeper asked for every live game's action each cycle.

An opponent that acts on a batch (``shots(n)`` for a kicker whose shots depend on nothing it
sees, ``act_batch(observations, infos)`` for a keeper) is asked once for all the games;
any other is asked game by game, with the single env's observation and info.
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np

from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.play.batch_acting import acts_in_batch
from penaltyzoo.sim.state import SimState


def info_row(infos: dict[str, np.ndarray], i: int) -> dict[str, Any]:
    """Game i's info (of the batched games' ``infos``) as the single env's dict."""
    row = {k: v[i].item() for k, v in infos.items() if k != "state"}
    row["state"] = SimState(*map(float, infos["state"][i]))
    return row


def kicker_shooter(kicker: Any, games: BatchedPenalty) -> Callable[[np.ndarray], np.ndarray]:
    """``shoot(rows)``: the kicker's actions (indices of its table) for the games ``rows``,
    which have just been reset."""
    def shoot(rows: np.ndarray) -> np.ndarray:
        if callable(getattr(kicker, "shots", None)):
            return np.asarray(kicker.shots(len(rows)))
        obs, infos = games.kicker_observations(), games.infos("kicker")
        return np.asarray([kicker.act(obs[i], info_row(infos, int(i))) for i in rows])
    return shoot


def keeper_driver(keeper: Any, games: BatchedPenalty) -> Callable[[np.ndarray], np.ndarray]:
    """``act(live)``: the keeper's action in every game (a valid filler where not ``live``)."""
    def act(live: np.ndarray) -> np.ndarray:
        obs = games.keeper_observations()
        if acts_in_batch(keeper):
            return np.asarray(keeper.act_batch(obs, games.infos("keeper")), np.int64)
        out, infos = np.zeros(games.n, np.int64), games.infos("keeper")
        for i in np.flatnonzero(live):
            out[i] = int(keeper.act(obs[i], info_row(infos, int(i))))
        return out
    return act
