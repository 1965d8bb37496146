"""Leagues of keepers against kickers: payoff matrices, Nash mixtures, exploitability, ratings.

The league game is zero-sum: the keeper (row player) wants to keep the ball out, the kicker
(column player) wants to score.  The payoff ``A[i, j]`` is keeper ``i``'s save rate against
kicker ``j`` counted the RoboCup way (every non-goal counts for the keeper, misses included),
because a kicker that misses has lost that penalty whatever the keeper did.
"""

from __future__ import annotations

from collections.abc import Hashable
from dataclasses import dataclass

import numpy as np
import pandas as pd
from scipy.optimize import linprog

Matrix = np.ndarray | pd.DataFrame


@dataclass(frozen=True)
class Payoff:
    """A league's payoff: ``rate`` (keeper save rate, NaN where a pair never met), ``n``
    (shots per pair) and ``saves`` (non-goals per pair), all indexed keeper x kicker."""

    rate: pd.DataFrame
    n: pd.DataFrame
    saves: pd.DataFrame


def payoff_matrix(df: pd.DataFrame, row: str = "keeper", col: str = "kicker") -> Payoff:
    """Keeper save rate (non-goal share, all shots count) per (``row``, ``col``) pair.

    Rows and columns keep the order in which the players first appear in the records.
    """
    missing = [c for c in (row, col, "outcome") if c not in df.columns]
    if missing:
        raise KeyError(f"trial records lack column(s) {missing}")
    rows = pd.unique(df[row].astype(object))
    cols = pd.unique(df[col].astype(object))
    work = pd.DataFrame({
        "r": df[row].astype(object).to_numpy(),
        "c": df[col].astype(object).to_numpy(),
        "saved": (~df["outcome"].isin(["goal"])).to_numpy(dtype=np.int64),
    })
    grouped = work.groupby(["r", "c"], sort=False)["saved"]
    n = grouped.size().unstack("c").reindex(index=rows, columns=cols).fillna(0).astype(np.int64)
    saves = grouped.sum().unstack("c").reindex(index=rows, columns=cols).fillna(0)
    saves = saves.astype(np.int64)
    rate = (saves / n.where(n > 0)).astype(float)
    for frame in (n, saves, rate):
        frame.index.name, frame.columns.name = row, col
    return Payoff(rate=rate, n=n, saves=saves)


def _as_array(A: Matrix) -> np.ndarray:
    a = np.asarray(A, dtype=float)
    if a.ndim != 2 or a.size == 0:
        raise ValueError(f"payoff must be a non-empty 2-D matrix, got shape {a.shape}")
    if np.isnan(a).any():
        raise ValueError("payoff has missing entries (pairs that never met); fill or drop them")
    return a


def _labelled(values: np.ndarray, A: Matrix, axis: int) -> np.ndarray | pd.Series:
    if isinstance(A, pd.DataFrame):
        return pd.Series(values, index=A.index if axis == 0 else A.columns)
    return values


def _maximin(a: np.ndarray) -> tuple[np.ndarray, float]:
    """The row player's optimal mixture and the value: max_x min_j (x^T a)_j."""
    m, k = a.shape
    # Variables (x_1..x_m, v); maximise v subject to a^T x >= v, sum x = 1, x >= 0.
    c = np.r_[np.zeros(m), -1.0]
    a_ub = np.c_[-a.T, np.ones(k)]
    a_eq = np.r_[np.ones(m), 0.0][None, :]
    bounds = [(0.0, None)] * m + [(None, None)]
    res = linprog(c, A_ub=a_ub, b_ub=np.zeros(k), A_eq=a_eq, b_eq=[1.0], bounds=bounds,
                  method="highs")
    if not res.success:
        raise RuntimeError(f"linear program failed: {res.message}")
    x = np.clip(res.x[:m], 0.0, None)
    return x / x.sum(), float(res.x[m])


def solve_zero_sum(A: Matrix) -> tuple[np.ndarray | pd.Series, np.ndarray | pd.Series, float]:
    """Nash equilibrium ``(row_mixture, col_mixture, value)`` of the zero-sum game ``A``.

    The row player (keeper) maximises ``x^T A y``, the column player (kicker) minimises it.
    Both linear programs are solved (HiGHS); by the minimax theorem their values agree, and the
    row program's value is returned.  With a DataFrame the mixtures are Series labelled by its
    index and columns.
    """
    a = _as_array(A)
    x, value = _maximin(a)
    # The column player's problem is the row player's on -A^T.
    y, neg_value = _maximin(-a.T)
    if not np.isclose(value, -neg_value, atol=1e-7):
        raise RuntimeError(f"primal and dual values disagree: {value} vs {-neg_value}")
    return _labelled(x, A, 0), _labelled(y, A, 1), value


def exploitability(
    A: Matrix, row_mixture: np.ndarray | pd.Series, col_mixture: np.ndarray | pd.Series,
    value: float | None = None,
) -> tuple[float, float]:
    """How much a best-responding opponent gains against each mixture, relative to the value.

    * keeper mixture ``x``: ``value - min_j (x^T A)_j`` -- how far below the game value the
      best kicker against ``x`` pushes the save rate;
    * kicker mixture ``y``: ``max_i (A y)_i - value`` -- how far above it the best keeper
      against ``y`` lifts the save rate.

    Both are >= 0 and both are 0 exactly at a Nash equilibrium.  ``value`` is solved for when
    not given.  Returns ``(row_exploitability, col_exploitability)``.
    """
    a = _as_array(A)
    if isinstance(A, pd.DataFrame):
        # Labelled mixtures are matched to A by label, not by position.
        if isinstance(row_mixture, pd.Series):
            row_mixture = row_mixture.reindex(A.index)
        if isinstance(col_mixture, pd.Series):
            col_mixture = col_mixture.reindex(A.columns)
    x = np.asarray(row_mixture, dtype=float)
    y = np.asarray(col_mixture, dtype=float)
    if x.shape != (a.shape[0],) or y.shape != (a.shape[1],):
        raise ValueError(f"mixtures of shapes {x.shape}, {y.shape} do not fit A {a.shape}")
    for name, mix in (("row", x), ("column", y)):
        if (mix < -1e-12).any() or not np.isclose(mix.sum(), 1.0):
            raise ValueError(f"{name} mixture must be a probability vector, got {mix}")
    v = solve_zero_sum(a)[2] if value is None else float(value)
    return float(v - (x @ a).min()), float((a @ y).max() - v)


def _position(labels: pd.Index | None, key: Hashable, size: int, what: str) -> int:
    if labels is not None and key in labels:
        return int(labels.get_loc(key))
    if isinstance(key, int | np.integer) and -size <= int(key) < size:
        return int(key)
    raise KeyError(f"no {what} {key!r}")


def best_response_gain(
    A: Matrix, i_row: Hashable | None = None, j_col: Hashable | None = None,
    value: float | None = None,
) -> float:
    """Exploitability of one pure strategy, e.g. "the latest keeper" in a league.

    * keeper row ``i``: ``value - min_j A[i, j]`` -- how much save rate the best kicker of the
      league takes off keeper ``i`` compared with the Nash keeper mixture's guaranteed value;
    * kicker column ``j``: ``max_i A[i, j] - value`` -- how much the best keeper of the league
      gains against kicker ``j`` over the value the Nash kicker mixture concedes.

    Give exactly one of ``i_row``/``j_col``: a label of the DataFrame or a position.
    """
    if (i_row is None) == (j_col is None):
        raise ValueError("give exactly one of i_row and j_col")
    a = _as_array(A)
    v = solve_zero_sum(a)[2] if value is None else float(value)
    frame = A if isinstance(A, pd.DataFrame) else None
    if i_row is not None:
        i = _position(None if frame is None else frame.index, i_row, a.shape[0], "keeper row")
        return float(v - a[i, :].min())
    j = _position(None if frame is None else frame.columns, j_col, a.shape[1], "kicker column")
    return float(a[:, j].max() - v)


def bradley_terry(
    wins: Matrix, games: Matrix, prior: float = 0.5, tol: float = 1e-10, max_iter: int = 100_000
) -> tuple[np.ndarray | pd.Series, np.ndarray | pd.Series]:
    """Bradley-Terry ratings of a bipartite league, on the Elo scale.

    ``wins[i, j]`` is how many of the ``games[i, j]`` shots keeper ``i`` kept out against
    kicker ``j``.  The model is ``P(keeper i saves against kicker j) = 1 / (1 + 10^((K_j -
    R_i) / 400))`` with keeper ratings ``R`` and kicker ratings ``K``; it is fitted by
    Hunter's (2004) MM iterations.  Only differences are identified, so the ratings are
    anchored with the mean over *all* players (keepers and kickers together) at 1500, which
    keeps a keeper's and a kicker's ratings comparable.

    Every pair that met gets ``prior`` pseudo-wins each way (0.5 by default): without it a
    keeper that saved everything would have an infinite rating.  Players with no games get
    NaN.  Separate components of the league (players that never met, directly or through
    others) are each anchored to mean 1500, since nothing links their scales.  Returns
    ``(keeper_ratings, kicker_ratings)``; Series when the inputs are DataFrames.
    """
    w = np.asarray(wins, dtype=float)
    n = np.asarray(games, dtype=float)
    if w.shape != n.shape or w.ndim != 2:
        raise ValueError(f"wins {w.shape} and games {n.shape} must be matrices of one shape")
    if (w < 0).any() or (w > n).any():
        raise ValueError("wins must lie between 0 and games")
    played = n > 0
    w_eff = np.where(played, w + prior, 0.0)
    n_eff = np.where(played, n + 2.0 * prior, 0.0)
    keeper, kicker = _mm(w_eff, n_eff, tol, max_iter)
    r_keep = 400.0 * np.log10(keeper)
    r_kick = 400.0 * np.log10(kicker)
    for comp_rows, comp_cols in _components(played):
        shift = 1500.0 - np.mean(np.r_[r_keep[comp_rows], r_kick[comp_cols]])
        r_keep[comp_rows] += shift
        r_kick[comp_cols] += shift
    r_keep[~played.any(axis=1)] = np.nan
    r_kick[~played.any(axis=0)] = np.nan
    return _labelled(r_keep, wins, 0), _labelled(r_kick, wins, 1)


def _mm(w: np.ndarray, n: np.ndarray, tol: float, max_iter: int
        ) -> tuple[np.ndarray, np.ndarray]:
    """MM iterations for strengths ``p`` (keepers) and ``q`` (kickers)."""
    m, k = w.shape
    keeper_wins = w.sum(axis=1)
    kicker_wins = (n - w).sum(axis=0)
    p, q = np.ones(m), np.ones(k)
    rows, cols = n.sum(axis=1) > 0, n.sum(axis=0) > 0
    for _ in range(max_iter):
        denom = (n / (p[:, None] + q[None, :])).sum(axis=1)
        p_new = np.where(rows, keeper_wins / np.where(rows, denom, 1.0), 1.0)
        denom = (n / (p_new[:, None] + q[None, :])).sum(axis=0)
        q_new = np.where(cols, kicker_wins / np.where(cols, denom, 1.0), 1.0)
        # Fix the free scale each sweep so the iterates cannot drift off to 0 or infinity.
        scale = np.exp(np.mean(np.log(np.r_[p_new[rows], q_new[cols]])))
        p_new, q_new = p_new / scale, q_new / scale
        change = max(np.abs(np.log(p_new / p)).max(), np.abs(np.log(q_new / q)).max())
        p, q = p_new, q_new
        if change < tol:
            break
    return p, q


def _components(played: np.ndarray) -> list[tuple[np.ndarray, np.ndarray]]:
    """Connected components of the bipartite graph of pairs that met (rows, cols masks)."""
    m, k = played.shape
    seen_r, seen_c = np.zeros(m, bool), np.zeros(k, bool)
    out = []
    for start in range(m):
        if seen_r[start] or not played[start].any():
            continue
        rows, cols = np.zeros(m, bool), np.zeros(k, bool)
        rows[start] = True
        while True:
            new_cols = played[rows].any(axis=0) & ~cols
            cols |= new_cols
            new_rows = played[:, cols].any(axis=1) & ~rows
            rows |= new_rows
            if not new_rows.any() and not new_cols.any():
                break
        seen_r |= rows
        seen_c |= cols
        out.append((rows, cols))
    return out
