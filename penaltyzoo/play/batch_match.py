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
to the engine's tolerance (1e-9 m), not always to the last bit.  Where a player draws
within a trial the order differs: the oracle's tie-breaks (only a keeper without a stay action
meets a tie) and a symmetric DQN's tied Q-values are drawn a cycle of all games at a time, and a
DQN's one forward of the batch may round a Q-value differently from one row's.  Per-game copies
draw from their own generators: the same distribution, other draws (the league's workers play a
task with such a player on the AEC env instead: ``league.workers.tasks.run_evaluations``).
"""

from __future__ import annotations

import copy
from collections.abc import Callable, Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.envs.infos import start_info
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.batch_acting import acts_in_batch, row_info, shoots_in_batch

__all__ = ["BATCH", "Pairing", "PerGameCopies", "batch_player", "deep_copies", "play_agents",
           "play_batch", "play_matches"]

Infos = Mapping[str, np.ndarray]
BATCH = 4096                     # games the batched engine steps together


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


@dataclass(frozen=True)
class Pairing:
    """One match for :func:`play_matches`: its two players (:func:`batch_player`) and one seed
    a trial."""

    keeper: Agent | PerGameCopies
    kicker: Agent | PerGameCopies
    seeds: Sequence[int]


# a match's share of a chunk: (match index, its first trial, the row it starts at, rows)
Piece = tuple[int, int, int, int]


def _kicks(game: BatchedPenalty, kicker: Agent | PerGameCopies, rows: range) -> np.ndarray:
    """The shots of the games ``rows`` (in the kicker space's dtype)."""
    space, m = game.kicker_space, len(rows)
    observations = None if shoots_in_batch(kicker) else game.kicker_observations()[rows.start:
                                                                                   rows.stop]
    if isinstance(kicker, PerGameCopies):
        shots = [kicker.copy(j).act(observations[k], start_info(game.sim.state(j)))
                 for k, j in enumerate(rows)]
    elif shoots_in_batch(kicker):
        shots = kicker.shots(m)
    else:
        infos = {k: v[rows.start:rows.stop] for k, v in game.infos("kicker").items()}
        shots = kicker.act_batch(observations, infos)
    return np.asarray(shots, space.dtype).reshape((m,) + space.shape)


class _Rows(Mapping):
    """The infos of some games, each key sliced when it is read (a scripted keeper reads two)."""

    def __init__(self, infos: Infos, rows: np.ndarray) -> None:
        self.infos, self.rows = infos, rows

    def __getitem__(self, key: str) -> np.ndarray:
        return self.infos[key][self.rows]

    def __iter__(self):
        return iter(self.infos)

    def __len__(self) -> int:
        return len(self.infos)


def _keepers_step(game: BatchedPenalty, matches: Sequence[Pairing], pieces: Sequence[Piece],
                  live: np.ndarray, actions: np.ndarray) -> None:
    """Every live game's keeper acts (each match's on its own rows), and the games step."""
    observations, infos = game.keeper_observations(), game.infos("keeper")
    space = game.keeper_space
    for i, _, row, m in pieces:
        rows = row + np.flatnonzero(live[row:row + m])
        if len(rows):
            chosen = _act(matches[i].keeper, rows, observations[rows], _Rows(infos, rows))
            actions[rows] = np.asarray(chosen, space.dtype).reshape((len(rows),) + space.shape)
    game.keeper_step(actions, live)


def _end_trials(player: Agent | PerGameCopies, rows: range,
                records: Sequence[Mapping[str, Any]]) -> None:
    for j, record in zip(rows, records, strict=True):
        (player.copy(j) if isinstance(player, PerGameCopies) else player).end_trial(record)


def _play_chunk(game: BatchedPenalty, matches: Sequence[Pairing], pieces: Sequence[Piece],
                out: list[list[dict[str, Any]]]) -> None:
    """The trials ``pieces`` name, together: reset, kicked, played to the end, recorded."""
    n = game.n
    seeds: list[int | None] = [None] * n
    mask = np.zeros(n, np.bool_)
    shots = np.zeros((n,) + game.kicker_space.shape, game.kicker_space.dtype)
    for i, first, row, m in pieces:
        seeds[row:row + m] = [int(s) for s in matches[i].seeds[first:first + m]]
        mask[row:row + m] = True
    game.reset(seeds, mask)
    for i, _, row, m in pieces:
        shots[row:row + m] = _kicks(game, matches[i].kicker, range(row, row + m))
    shots[~mask] = shots[np.flatnonzero(mask)[0]]
    game.kick(shots, mask)
    actions = np.zeros((n,) + game.keeper_space.shape, game.keeper_space.dtype)
    live = mask & ~game.sim.done
    while live.any():
        _keepers_step(game, matches, pieces, live, actions)
        live &= ~game.sim.done
    for i, _, row, m in pieces:
        records = [{"seed": seeds[j], **game.record(j)} for j in range(row, row + m)]
        out[i] += records
        _end_trials(matches[i].keeper, range(row, row + m), records)
        _end_trials(matches[i].kicker, range(row, row + m), records)


def play_matches(game: BatchedPenalty, matches: Sequence[Pairing]) -> list[list[dict[str, Any]]]:
    """Every match's trials (reset as ``raw_env.reset(seed=...)``), packed ``game.n`` games at
    a time whatever match they belong to: each match's records, each with its ``seed``, in the
    order of its seeds (the rows a league task's match returns).  A match's trials are played
    in order across chunks, so its players draw as one trial after another would."""
    out: list[list[dict[str, Any]]] = [[] for _ in matches]
    pieces: list[Piece] = []
    fill = 0
    for i, match in enumerate(matches):
        first = 0
        while first < len(match.seeds):
            m = min(len(match.seeds) - first, game.n - fill)
            pieces.append((i, first, fill, m))
            first, fill = first + m, fill + m
            if fill == game.n:
                _play_chunk(game, matches, pieces, out)
                pieces, fill = [], 0
    if pieces:
        _play_chunk(game, matches, pieces, out)
    return out


def play_batch(game: BatchedPenalty, keeper: Agent | PerGameCopies,
               kicker: Agent | PerGameCopies, seeds: Sequence[int]) -> list[dict[str, Any]]:
    """:func:`play_matches` of one match."""
    return play_matches(game, [Pairing(keeper, kicker, seeds)])[0]


def deep_copies(agent: Agent, seed: int) -> Callable[[int], Agent]:
    """The maker of per-game copies of a built ``agent`` (deep copies, each with a generator
    seeded from ``seed`` and its game slot), for :func:`batch_player`."""

    def make(j: int) -> Agent:
        clone = copy.deepcopy(agent)
        if isinstance(getattr(clone, "rng", None), np.random.Generator):
            clone.rng = np.random.default_rng(derive_seed(seed, "copy", j))
        return clone

    return make


def play_agents(env: raw_env, keeper: Agent, kicker: Agent, seeds: Sequence[int]
                ) -> list[dict[str, Any]]:
    """Two built, frozen players in ``env``'s game on the batched engine, one trial a seed:
    what ``Match(env, keeper, kicker).play(seed, learn=False)`` records for each seed (with
    its ``seed``), in order; a player that cannot act in batch plays through deep copies."""
    games = BatchedPenalty(max(1, min(BATCH, len(seeds))), **env.unwrapped.config)
    base = int(seeds[0]) if len(seeds) else 0
    return play_batch(games, batch_player(keeper, deep_copies(keeper, base), "keeper"),
                      batch_player(kicker, deep_copies(kicker, base + 1), "kicker"), seeds)
