"""A scenario's value and both sides' equilibrium strategies from exact best responses: the
double oracle (:mod:`.double_oracle`) on the batched game, with the keeper's exact response
(every blind run-up then the oracle, :func:`.exact_keeper.keeper_best_response`) and the
kicker's (``contested``: its best pure shot, :func:`.exact_kicker.kicker_best_response`;
``watching``: the backward induction over the keeper's run-up,
:func:`.watching_kicker.watching_kicker_response`, the kicker in the loop).

Then the solution is judged on trials that did not choose it: the two mixtures against each
other, and each side's best response to the other measured fresh, give each side's gain and
NashConv with 95% intervals (a parametric bootstrap over the three binomials).
"""

from __future__ import annotations

from dataclasses import dataclass
from typing import Any

import numpy as np

from penaltyzoo.analysis.equilibrium import binomial_bootstrap
from penaltyzoo.league.equilibrium.double_oracle import DoubleOracle, double_oracle
from penaltyzoo.league.equilibrium.exact_game import WIDTH, ExactGame, Replicates
from penaltyzoo.league.equilibrium.exact_keeper import keeper_best_response
from penaltyzoo.league.equilibrium.exact_kicker import kicker_best_response
from penaltyzoo.league.equilibrium.exact_watching import WatchingGame
from penaltyzoo.league.equilibrium.watching_kicker import watching_kicker_response

GAINS = ("keeper_best_response", "kicker_best_response", "mixture_value", "keeper_gain",
         "kicker_gain", "nash_conv")


@dataclass
class Solution:
    """The double oracle's run and the fresh judgement: ``counts[name] = (trials, saves)`` of
    the keeper's best response to ``y``, the kicker's to ``x`` (saves: its misses) and ``x``
    against ``y``; ``gains[name] = (value, low, high)`` for each of :data:`GAINS`."""

    oracle: DoubleOracle
    counts: dict[str, tuple[int, int]]
    gains: dict[str, tuple[float, float, float]]


def _play_matrix(game: ExactGame, seqs: Any, kickers: list, trials: int,
                 rng: np.random.Generator) -> np.ndarray:
    """Save rates of every sequence against every kicker (a watching rule or a shot index),
    on ``trials`` common trials a column."""
    S = np.asarray(seqs, np.int64)
    if isinstance(game, WatchingGame):
        game, ids = game.with_kickers(kickers), np.arange(len(kickers))
    else:
        ids = np.asarray(kickers, np.int64)
    rows = rng.random((trials, WIDTH))
    reps = Replicates(np.repeat(ids, trials), np.tile(rows, (len(kickers), 1)))
    cells = len(kickers) * trials
    pairs = (np.repeat(np.arange(len(S)), cells), np.tile(np.arange(cells), len(S)))
    return game.saves(S, reps, pairs).reshape(len(S), len(kickers), trials).mean(axis=2)


def mixture_counts(game: ExactGame, seqs: Any, x: np.ndarray, kickers: list, y: np.ndarray,
                   trials: int, rng: np.random.Generator) -> tuple[int, int]:
    """``(trials, saves)`` of the keeper mixture ``x`` over ``seqs`` against the kicker
    mixture ``y`` over ``kickers``, each trial drawing both."""
    S = np.asarray(seqs, np.int64)
    x, y = np.asarray(x, float) / np.sum(x), np.asarray(y, float) / np.sum(y)
    cols = rng.choice(len(kickers), trials, p=y)
    if isinstance(game, WatchingGame):
        game, shots = game.with_kickers(kickers), cols
    else:
        shots = np.asarray(kickers, np.int64)[cols]
    reps = Replicates(shots, rng.random((trials, WIDTH)))
    saved = game.saves(S, reps, (rng.choice(len(S), trials, p=x), np.arange(trials)))
    return int(trials), int(saved.sum())


def _oracles(game: ExactGame, cell_trials: int, fresh: int, seed: int, keeper_args: dict,
             kicker_trials: int) -> tuple[Any, Any, Any]:
    rng = np.random.default_rng(np.random.SeedSequence([seed, 1]))
    calls = iter(range(1, 10**6))

    def payoff(seqs: list, kickers: list) -> np.ndarray:
        return _play_matrix(game, seqs, kickers, cell_trials, rng)

    def keeper_oracle(kickers: list, y: np.ndarray) -> tuple[Any, float]:
        play = game.with_kickers(kickers) if isinstance(game, WatchingGame) else game
        mix = y if isinstance(game, WatchingGame) else np.bincount(
            np.asarray(kickers), y, len(game.kicker_actions))
        r = keeper_best_response(play, mix, seed=seed * 1000 + next(calls), fresh=fresh,
                                 **keeper_args)
        return r.sequence, r.value

    def kicker_oracle(seqs: list, x: np.ndarray) -> tuple[Any, float]:
        s = seed * 1000 + next(calls)
        if isinstance(game, WatchingGame):
            r = watching_kicker_response(game, seqs, x, kicker_trials, fresh, s)
            return r.policy, 1.0 - r.tree.value
        k = kicker_best_response(game, seqs, x, kicker_trials, fresh, s)
        return k.shot, 1.0 - k.value

    return payoff, keeper_oracle, kicker_oracle


def solve_exact(game: ExactGame, start_sequences: Any, start_kickers: list,
                iterations: int = 6, tol: float = 0.01, cell_trials: int = 2000,
                fresh: int = 4000, kicker_trials: int = 1000, seed: int = 0,
                judge_trials: int | None = None, **keeper_args: Any) -> Solution:
    """The double oracle on ``game`` (an :class:`ExactGame`, its kickers shot indices, or a
    :class:`WatchingGame`, its kickers rules) from the given strategies, each best response
    measured again on ``fresh`` trials (what the loop stops on), then the fresh judgement on
    ``judge_trials`` trials a figure (default ``fresh``; 20,000 gives intervals within +-1
    point).  ``keeper_args`` go to the keeper's screen (``sequences``: the candidates, default
    all)."""
    payoff, keeper_oracle, kicker_oracle = _oracles(game, cell_trials, fresh, seed,
                                                    keeper_args, kicker_trials)
    oracle = double_oracle(payoff, keeper_oracle, kicker_oracle,
                           [tuple(int(a) for a in s) for s in np.atleast_2d(start_sequences)],
                           list(start_kickers), iterations, tol)
    return judge(game, oracle, judge_trials or fresh, seed, kicker_trials, keeper_args)


def judge(game: ExactGame, oracle: DoubleOracle, trials: int, seed: int, kicker_trials: int,
          keeper_args: dict) -> Solution:
    """Both best responses to the final mixtures and the mixtures against each other, on
    fresh streams (seeds the double oracle never used)."""
    _, keeper_oracle, kicker_oracle = _oracles(game, 1, trials, seed + 7919, keeper_args,
                                               kicker_trials)
    _, up = keeper_oracle(oracle.kickers, oracle.y)
    _, low = kicker_oracle(oracle.keepers, oracle.x)
    rng = np.random.default_rng(np.random.SeedSequence([seed, 2]))
    counts = {"keeper_best_response": (trials, int(round(up * trials))),
              "kicker_best_response": (trials, int(round(low * trials))),
              "mixture_value": mixture_counts(game, oracle.keepers, oracle.x, oracle.kickers,
                                              oracle.y, trials, rng)}
    return Solution(oracle, counts, gains_of(counts, seed))


def gains_of(counts: dict[str, tuple[int, int]], seed: int = 0, draws: int = 4000
             ) -> dict[str, tuple[float, float, float]]:
    """Each of :data:`GAINS` with its 95% interval from the three fresh binomials."""
    n = np.array([counts[k][0] for k in GAINS[:3]], float)
    saves = np.array([counts[k][1] for k in GAINS[:3]], float)

    def statistic(rates: np.ndarray) -> np.ndarray:
        up, low, mix = rates
        return np.array([up, low, mix, up - mix, mix - low, up - low])

    point = statistic(saves / n)
    boot = binomial_bootstrap(saves, n, statistic, draws, np.random.default_rng(seed))
    lo, hi = np.percentile(boot, [2.5, 97.5], axis=0)
    return {k: (float(point[i]), float(lo[i]), float(hi[i])) for i, k in enumerate(GAINS)}
