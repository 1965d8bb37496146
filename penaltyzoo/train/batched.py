"""A run's trials played N at a time on the batched engine (``[train] envs = N``).

:class:`BatchedTrials` plays a keeper against a kicker in N games of
:class:`penaltyzoo.envs.batch_game.BatchedPenalty` with one call of the keeper's
``act_batch`` a cycle for all of them, and hands the trials back one by one, in the order of
their indices, as the scalar run (:class:`penaltyzoo.train.run.TrainingRun`'s ``Match``) plays
them:

- trial ``t`` is a game reset with ``trial_seed(run_seed, t)`` (the scalar run's env seed), its
  shot the kicker's next (a kicker with ``shots(n)`` is asked for a block; any other acts on
  the game's first observation), so trial ``t`` meets the shot it meets in a scalar run;
- games that end are restarted with the next trial at once; a trial that ends before an earlier
  one waits for it, so that the keeper learns from, and the run records, the trials in order:
  when trial ``t`` is handed back the keeper has learnt from trials ``< t`` only (its
  transitions in order through ``learn``, then ``end_trial``, then the kicker's ``end_trial``,
  as :func:`penaltyzoo.play.loop.play_trial` calls them);
- trials are played in chunks that end at the run's checkpoints (``chunk`` trials): every trial
  of a chunk ends before a trial of the next starts, so that a checkpoint at a chunk's end
  holds no trial half played and a resumed run plays on exactly as an uninterrupted one.  A run
  stopped inside a chunk resumes correctly (every trial recorded once), though not
  bit-identically: its kicker has drawn the shots of the trials in flight.

What differs from a scalar run is the lag: trial ``t`` starts before the keeper has learnt
from the up to N - 1 trials still in flight, so the keeper that plays it is older than a scalar
run's (and a kicker that adapts in ``end_trial`` hears of outcomes as late).

The consumer stops pulling when it is done (a phase promoted, a stop asked for): the trials in
flight are dropped and never learnt from.
"""

from __future__ import annotations

from collections.abc import Iterator, Mapping
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.envs.infos import start_info
from penaltyzoo.play.batch_acting import acts_in_batch

Played = tuple[int, int, dict[str, Any]]      # (trial, env seed, the env's record)


def check_batched_keeper(keeper: Any, spec: str) -> None:
    """A ValueError naming the keeper if it cannot act for N games at once."""
    if not acts_in_batch(keeper):
        raise ValueError(f"train.envs > 1 plays the keeper in batches: keeper {spec!r} has no "
                         "act_batch(observations, infos); use envs = 1, or a keeper that has "
                         "one (dqn and its variants, oracle, plans)")


def watched(played: Iterator[Played], hook: Any) -> Iterator[tuple[int, dict[str, Any]]]:
    """``(seed, record)`` of each trial played, ``hook`` (a TrialHook) told of its end."""
    for _, seed, record in played:
        hook.on_end(None, record)
        yield seed, record


class BatchedTrials:
    """N games of ``env_kwargs`` (a config's ``env`` table) for the trials of run ``seed``."""

    def __init__(self, env_kwargs: Mapping[str, Any], num_envs: int, seed: int) -> None:
        self.games = BatchedPenalty(num_envs, **env_kwargs)
        self.n, self.seed = self.games.n, int(seed)
        space = self.games.keeper_space
        self.filler = np.zeros((self.n,) + space.shape, space.dtype)

    def play(self, keeper: Any, kicker: Any, start: int, end: int, chunk: int, base: int,
             learn: bool) -> Iterator[Played]:
        """Trials ``start .. end - 1`` in order, in chunks ending where ``(t - base) % chunk``
        is 0 (the run's checkpoints); the keeper learns from them if ``learn``."""
        t = start
        while t < end:
            stop = min(end, t + chunk - (t - base) % chunk)
            yield from _Chunk(self, keeper, kicker, learn).play(t, stop)
            t = stop


class _Chunk:
    """Trials ``start .. stop - 1`` on the games of a :class:`BatchedTrials`."""

    def __init__(self, owner: BatchedTrials, keeper: Any, kicker: Any, learn: bool) -> None:
        self.owner, self.games = owner, owner.games
        self.keeper, self.kicker, self.learn = keeper, kicker, learn
        n = owner.n
        self.trial_of = np.full(n, -1, np.int64)        # the trial each game plays (-1: idle)
        self.steps: list[list[tuple]] = [[] for _ in range(n)]
        self.ended: dict[int, tuple[dict[str, Any], list[tuple]]] = {}
        self.scripted = callable(getattr(kicker, "shots", None))

    def play(self, start: int, stop: int) -> Iterator[Played]:
        self.next_start, self.stop, nxt = start, stop, start
        self._start(np.arange(self.owner.n))
        obs = self.games.keeper_observations()
        while nxt < stop:
            ended, obs = self._cycle(obs)
            for i in ended:
                self.ended[int(self.trial_of[i])] = (self.games.record(i), self.steps[i])
                self.steps[i], self.trial_of[i] = [], -1
            while nxt in self.ended:
                record, steps = self.ended.pop(nxt)
                self._hand_over(record, steps)
                yield nxt, trial_seed(self.owner.seed, nxt), record
                nxt += 1
            if len(ended) and self.next_start < stop:
                self._start(ended)
                obs = self.games.keeper_observations()

    def _cycle(self, obs: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """One cycle of every game in a trial; the games that ended, and what keepers see."""
        live = self.trial_of >= 0
        rows = np.flatnonzero(live)
        actions = self.owner.filler.copy()
        infos = self.games.infos()
        actions[rows] = self.keeper.act_batch(obs[rows], {k: v[rows] for k, v in infos.items()})
        reward, _, terminated, truncated = self.games.keeper_step(actions, live)
        next_obs = self.games.keeper_observations()
        if self.learn:
            for i in rows:
                self.steps[i].append((obs[i], actions[i], float(reward[i]), next_obs[i],
                                      bool(terminated[i]), bool(truncated[i])))
        return np.flatnonzero((terminated | truncated) & live), next_obs

    def _start(self, rows: np.ndarray) -> None:
        """The next trials on games ``rows`` (in order), as far as the chunk has trials."""
        rows = rows[:max(0, self.stop - self.next_start)]
        if not len(rows):
            return
        n, g = self.owner.n, self.games
        trials = self.next_start + np.arange(len(rows))
        self.next_start += len(rows)
        seeds: list[int | None] = [None] * n
        for i, t in zip(rows, trials, strict=True):
            seeds[i] = trial_seed(self.owner.seed, int(t))
        mask = np.zeros(n, np.bool_)
        mask[rows] = True
        g.reset(seeds, mask)
        self.trial_of[rows] = trials
        g.kick(self._shots(rows), mask)

    def _shots(self, rows: np.ndarray) -> np.ndarray:
        """The kicker's shots for the trials starting on ``rows`` (a filler elsewhere)."""
        g, space = self.games, self.games.kicker_space
        out = np.zeros((self.owner.n,) + space.shape, space.dtype)
        if self.scripted:
            out[rows] = np.asarray(self.kicker.shots(len(rows)), space.dtype)
            return out
        kicker_obs = g.kicker_observations()
        for i in rows:
            out[i] = self.kicker.act(kicker_obs[i], start_info(g.sim.state(i)))
        return out

    def _hand_over(self, record: dict[str, Any], steps: list[tuple]) -> None:
        """The keeper learns from a trial, in order, as the scalar loop has it learn."""
        keeper = self.keeper
        for step in steps:
            keeper.learn(*step)
        keeper.end_trial(record)
        self.kicker.end_trial(record)
