"""The watching kicker's best reply to a keeper mixture, by backward induction over the
keeper's observed run-up.

The keeper plays blind sequence ``S[k]`` (then the oracle, once the ball moves) with
probability ``w[k]``.  The kicker, at cycle ``t``, has seen the keeper's first ``t`` actions:
a node of the tree of the mixture's prefixes.  Shooting ``j`` there meets the keeper's
actions ``0..t`` and then the oracle, so its goal rate is the mixture over the node's children
``q`` (prefixes of length ``t + 1``) of ``g(q, j)``, each measured on ``trials`` trials (common
random numbers across cells); waiting is worth the children's values, weighted the same way.
At the last cycle the kicker must shoot.  The policy that takes the better of the two at every
node is the best reply of every kicker that conditions on what the keeper has done, so it
bounds every observation-conditioned kicker (the watcher, the reactive kicker, a deep one)
from above, up to what the keeper's motion noise adds to its actions.

Beside it, the best *blind timed* shot (one aim at one cycle, whatever it sees: the kicker
that sees only its own observation) from the same cells.  Both are chosen on those cells and
then measured again on ``fresh`` trials of a stream the choice never saw; the fresh figures,
with their Wilson intervals, are the values.
"""

from __future__ import annotations

from dataclasses import dataclass

import numpy as np

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.league.equilibrium.exact_game import WIDTH, Replicates
from penaltyzoo.league.equilibrium.exact_watching import KickerRule, WatchingGame
from penaltyzoo.league.equilibrium.watching_kickers import PrefixPolicy


@dataclass
class Measured:
    """A kicker's goals in ``trials`` fresh trials, with the Wilson interval, and the figure
    it was chosen on."""

    goals: int
    trials: int
    interval: tuple[float, float]
    chosen_on: float

    @property
    def value(self) -> float:
        return self.goals / self.trials


@dataclass
class WatchingKickerResponse:
    """The backward induction's policy and its fresh goal rate, the best blind timed shot
    ``(shot, cycle)`` and its, and the policy's shot cycle against each sequence."""

    policy: PrefixPolicy
    tree: Measured
    timed: tuple[int, int]
    blind: Measured
    shot_cycles: np.ndarray


def prefix_codes(S: np.ndarray, length: int, n_actions: int) -> np.ndarray:
    """Each row's code of its first ``length`` actions (:func:`.watching_kickers.prefix_code`)."""
    powers = n_actions ** np.arange(length, dtype=np.int64)
    return S[:, :length] @ powers if length else np.zeros(len(S), np.int64)


def _cells(game: WatchingGame, S: np.ndarray, trials: int, rng: np.random.Generator
           ) -> list[tuple[np.ndarray, np.ndarray]]:
    """Per cycle t: the distinct prefixes of length t + 1 (codes) and ``g[q, j]``, the goal
    rate of shot j at cycle t after prefix q, on ``trials`` common trials."""
    n_shots, n_act = len(game.kicker_actions), len(game.keeper_actions)
    rules = [game.timed(j, t) for t in range(game.blind) for j in range(n_shots)]
    rows = rng.random((trials, WIDTH))
    reps = Replicates(np.repeat(np.arange(len(rules)), trials), np.tile(rows, (len(rules), 1)))
    play = game.with_kickers(rules)
    out = []
    for t in range(game.blind):
        uniq, first = np.unique(prefix_codes(S, t + 1, n_act), return_index=True)
        block = np.arange(t * n_shots * trials, (t + 1) * n_shots * trials)
        pairs = (np.repeat(first, len(block)), np.tile(block, len(uniq)))
        saved = play.saves(S, reps, pairs).reshape(len(uniq), n_shots, trials)
        out.append((uniq, 1.0 - saved.mean(axis=2)))
    return out


def backward_induction(game: WatchingGame, S: np.ndarray, w: np.ndarray,
               cells: list[tuple[np.ndarray, np.ndarray]]) -> tuple[PrefixPolicy, float]:
    """The backward induction's policy and its value, on ``cells`` (per cycle t: the sorted
    codes of the prefixes of length t + 1 and the goal rates ``g[q, j]``, as :func:`_cells`
    measures them or any table gives them)."""
    S, w = S[w > 0], w[w > 0] / w[w > 0].sum()       # a node's mass is never 0
    n_act = len(game.keeper_actions)
    actions: list[dict[int, int]] = [{} for _ in range(game.blind)]
    shots: list[dict[int, int]] = [{} for _ in range(game.blind)]
    later: np.ndarray | None = None          # each row's value at the next cycle's node
    for t in range(game.blind - 1, -1, -1):
        codes_q, g = cells[t]
        q_of = np.searchsorted(codes_q, prefix_codes(S, t + 1, n_act))
        nodes, p_of = np.unique(prefix_codes(S, t, n_act), return_inverse=True)
        mass = np.bincount(p_of, w, len(nodes))
        shoot = np.stack([np.bincount(p_of, w * g[q_of, j], len(nodes))
                          for j in range(g.shape[1])], axis=1) / mass[:, None]
        value = shoot.max(axis=1)
        if later is not None:
            wait = np.bincount(p_of, w * later, len(nodes)) / mass
            waits = wait > value
            value = np.maximum(value, wait)
        else:
            waits = np.zeros(len(nodes), np.bool_)
        for i, code in enumerate(nodes):
            shots[t][int(code)] = int(shoot[i].argmax())
            actions[t][int(code)] = game.wait if waits[i] else int(shoot[i].argmax())
        later = value[p_of]
    return PrefixPolicy(actions, shots, n_act, game.wait), float(later @ w)


def _measure(game: WatchingGame, rule: KickerRule, S: np.ndarray, w: np.ndarray, trials: int,
             rng: np.random.Generator, chosen_on: float) -> Measured:
    reps = Replicates(np.zeros(trials, np.int64), rng.random((trials, WIDTH)))
    pairs = (rng.choice(len(S), trials, p=w), np.arange(trials))
    goals = trials - int(game.with_kickers([rule]).saves(S, reps, pairs).sum())
    lo, hi = wilson_interval(goals, trials)
    return Measured(goals, trials, (float(lo), float(hi)), chosen_on)


def checked_mixture(game: WatchingGame, sequences: np.ndarray, weights: np.ndarray
                    ) -> tuple[np.ndarray, np.ndarray]:
    """The support of a keeper mixture of blind sequences, checked, its weights summing to 1."""
    S = np.atleast_2d(np.asarray(sequences, np.int64))
    w = np.asarray(weights, np.float64)
    n_act = len(game.keeper_actions)
    if S.shape[1] != game.blind or np.any(S < 0) or np.any(S >= n_act):
        raise ValueError(f"sequences must be (k, {game.blind}) keeper action indices in "
                         f"[0, {n_act}) (an explicit run-up: the oracle's -1 is not one), got "
                         f"shape {S.shape}")
    if w.shape != (len(S),) or np.any(w < 0) or w.sum() <= 0:
        raise ValueError(f"weights must be {len(S)} non-negative numbers, one a sequence, "
                         f"got {weights!r}")
    keep = w > 0
    return S[keep], w[keep] / w[keep].sum()


def watching_kicker_response(game: WatchingGame, sequences: np.ndarray, weights: np.ndarray,
                             trials: int = 1000, fresh: int = 20_000, seed: int = 0
                             ) -> WatchingKickerResponse:
    """The kicker's best reply to the keeper playing ``sequences[k]`` (then the oracle) with
    probability ``weights[k]`` (see the module docstring)."""
    S, w = checked_mixture(game, sequences, weights)
    choose, judge = (np.random.default_rng(s) for s in np.random.SeedSequence(seed).spawn(2))
    cells = _cells(game, S, int(trials), choose)
    policy, tree_value = backward_induction(game, S, w, cells)
    n_act = len(game.keeper_actions)
    timed = np.stack([w @ g[np.searchsorted(codes, prefix_codes(S, t + 1, n_act))]
                      for t, (codes, g) in enumerate(cells)])      # (cycle, shot)
    cycle, shot = np.unravel_index(int(timed.argmax()), timed.shape)
    tree = _measure(game, policy, S, w, fresh, judge, tree_value)
    blind = _measure(game, game.timed(int(shot), int(cycle)), S, w, fresh, judge,
                     float(timed.max()))
    return WatchingKickerResponse(policy, tree, (int(shot), int(cycle)), blind,
                                  shot_cycles(policy, S))


def shot_cycles(policy: PrefixPolicy, S: np.ndarray) -> np.ndarray:
    """The cycle at which ``policy`` shoots against each row of ``S`` (noise aside)."""
    return np.asarray([shot_of(policy, row)[0] for row in np.atleast_2d(S)], np.int64)


def shot_of(policy: PrefixPolicy, row: np.ndarray) -> tuple[int, int]:
    """``(cycle, shot)``: when and where ``policy`` shoots against the run-up ``row`` (its
    answer off the tree it knows included)."""
    state = np.zeros((8, 1))
    for t in range(len(policy.actions)):
        code = prefix_codes(np.asarray(row, np.int64)[None], t, policy.n_actions)
        action = int(policy(state, t, code)[0])
        if action != policy.wait:
            return t, action
    raise ValueError("the policy waited at its last cycle")
