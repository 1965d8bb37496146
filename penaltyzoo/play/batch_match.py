"""Matches on the batched engine: many trials of one keeper against one kicker stepped
together (:class:`penaltyzoo.envs.batch_game.BatchedPenalty`), with the records the trial loop
writes (:class:`penaltyzoo.play.match.Match`), for frozen players (evaluation: nobody learns).

Players act in batch through optional methods of the agent protocol
(:mod:`penaltyzoo.play.agent`):

* a keeper's ``act_batch(observations, infos) -> actions``: the observations of the games still
  on, stacked (``(k, ...)``), their infos as arrays of ``k`` (the keys of
  :meth:`BatchedPenalty.infos`, ``state`` a ``(k, 8)`` array of the SimState), one action each;
* a kicker's ``shots(n)`` (the actions of its next ``n`` trials, as ``n`` calls of ``act`` give
  them: what the vector envs ask, :mod:`penaltyzoo.play.vector_views`), or its ``act_batch`` on
  the games' first observations and infos, in trial order.

A player may have the methods and still not act in batch now (a plan keeper whose base keeper
cannot): ``batch_ready`` False says so.  Any other player acts through :class:`PerGameCopies`:
one copy of it a game of the batch, each acting on its own game, so every player works, at the
scalar loop's speed.

Draw for draw: game ``t`` is reset with the trial's seed as the AEC env is (the engine replays
the scalar simulator's random streams), and a player that acts in batch draws what the scalar
player draws over the same trials in order, so a match of scripted players writes the outcomes,
shots and cycles the scalar :class:`Match` writes (``tests/test_batch_match.py``); floats agree
to the engine's tolerance (1e-9 m), not always to the last bit.  Per-game copies draw from
their own generators: the same distribution, other draws.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping, Sequence
from typing import Any

import numpy as np

from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.envs.infos import start_info
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.batch_acting import acts_in_batch, row_info, shoots_in_batch

__all__ = ["PerGameCopies", "batch_player", "play_batch"]

Infos = Mapping[str, np.ndarray]


class PerGameCopies:
    """A player that cannot act in batch, as one copy a game (``make(j)``: the copy of game
    slot ``j``, built on first use and kept for the games that slot plays later)."""

    def __init__(self, make: Callable[[int], Agent]) -> None:
        self.make = make
        self.copies: list[Agent] = []

    def copy(self, j: int) -> Agent:
        while len(self.copies) <= j:
            self.copies.append(self.make(len(self.copies)))
        return self.copies[j]

    def act_rows(self, rows: np.ndarray, observations: np.ndarray, infos: Infos) -> list[Any]:
        return [self.copy(int(j)).act(observations[k], row_info(infos, k))
                for k, j in enumerate(rows)]

    def end_trials(self, records: Sequence[Mapping[str, Any]]) -> None:
        for j, record in enumerate(records):
            self.copy(j).end_trial(record)


def batch_player(agent: Agent, make: Callable[[int], Agent], role: str) -> Agent | PerGameCopies:
    """``agent`` itself if it acts in batch in ``role``, else its :class:`PerGameCopies`."""
    if acts_in_batch(agent) or (role == "kicker" and shoots_in_batch(agent)):
        return agent
    return PerGameCopies(make)


def _act(player: Agent | PerGameCopies, rows: np.ndarray, observations: np.ndarray,
         infos: Infos) -> list[Any] | np.ndarray:
    if isinstance(player, PerGameCopies):
        return player.act_rows(rows, observations, infos)
    return player.act_batch(observations, infos)


def _kicks(game: BatchedPenalty, kicker: Agent | PerGameCopies, m: int) -> np.ndarray:
    """The shots of games 0..m-1, in the kicker space's dtype, a valid filler after them."""
    space = game.kicker_space
    out = np.zeros((game.n,) + space.shape, space.dtype)
    observations = None if shoots_in_batch(kicker) else game.kicker_observations()[:m]
    if isinstance(kicker, PerGameCopies):
        shots = [kicker.copy(j).act(observations[j], start_info(game.sim.state(j)))
                 for j in range(m)]
    elif shoots_in_batch(kicker):
        shots = kicker.shots(m)
    else:
        shots = kicker.act_batch(observations, {k: v[:m] for k, v in game.infos("kicker").items()})
    out[:m] = np.asarray(shots, space.dtype).reshape((m,) + space.shape)
    out[m:] = out[0]
    return out


def _play_chunk(game: BatchedPenalty, keeper: Agent | PerGameCopies,
                kicker: Agent | PerGameCopies, seeds: Sequence[int]) -> list[dict[str, Any]]:
    m, n = len(seeds), game.n
    mask = np.zeros(n, np.bool_)
    mask[:m] = True
    game.reset([int(s) for s in seeds] + [None] * (n - m), mask)
    game.kick(_kicks(game, kicker, m), mask)
    space = game.keeper_space
    actions = np.zeros((n,) + space.shape, space.dtype)
    live = mask & ~game.sim.done
    while live.any():
        rows = np.flatnonzero(live)
        infos = {k: v[rows] for k, v in game.infos("keeper").items()}
        chosen = _act(keeper, rows, game.keeper_observations()[rows], infos)
        actions[rows] = np.asarray(chosen, space.dtype).reshape((len(rows),) + space.shape)
        game.keeper_step(actions, live)
        live &= ~game.sim.done
    records = [{"seed": int(seeds[i]), **game.record(i)} for i in range(m)]
    for player in (keeper, kicker):
        if isinstance(player, PerGameCopies):
            player.end_trials(records)
        else:
            for record in records:
                player.end_trial(record)
    return records


def play_batch(game: BatchedPenalty, keeper: Agent | PerGameCopies,
               kicker: Agent | PerGameCopies, seeds: Sequence[int]) -> list[dict[str, Any]]:
    """One trial a seed (reset as ``raw_env.reset(seed=...)``), ``game.n`` at a time, between
    two frozen players (:func:`batch_player`): each trial's record with its ``seed``, in the
    order of ``seeds`` (the rows a league task's match returns)."""
    records: list[dict[str, Any]] = []
    for start in range(0, len(seeds), game.n):
        records += _play_chunk(game, keeper, kicker, seeds[start:start + game.n])
    return records
