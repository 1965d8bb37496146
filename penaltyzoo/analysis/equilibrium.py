"""How far a pair of mixtures is from equilibrium, and how sure a measured game is.

Pure functions over the zero-sum matrix game of :mod:`penaltyzoo.analysis.gametheory` (rows:
keepers, maximising the save rate; columns: kickers, minimising it):

* :func:`gains` and :func:`nash_conv`: each side's gain by best-responding to the other's
  mixture, and their sum, NashConv (Lanctot et al. 2017), 0 exactly at a Nash equilibrium;
* :func:`trials_for_half_width`: how many trials a cell needs for its 95% interval to reach a
  given half-width, so that a measurement can spend trials where the rate is uncertain;
* :func:`binomial_bootstrap`: a statistic of independently measured binomial rates (a game's
  value, a NashConv) re-computed on resampled counts, for its interval.
"""

from __future__ import annotations

from collections.abc import Callable

import numpy as np
import pandas as pd
from scipy.stats import norm

from penaltyzoo.analysis.stats import wilson_interval

Mixture = np.ndarray | pd.Series


def _vectors(A: np.ndarray | pd.DataFrame, x: Mixture, y: Mixture
             ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    if isinstance(A, pd.DataFrame):
        # labelled mixtures are matched to A by label, not by position
        x = x.reindex(A.index).fillna(0.0) if isinstance(x, pd.Series) else x
        y = y.reindex(A.columns).fillna(0.0) if isinstance(y, pd.Series) else y
    a = np.asarray(A, dtype=float)
    xv, yv = np.asarray(x, dtype=float), np.asarray(y, dtype=float)
    if a.ndim != 2 or xv.shape != (a.shape[0],) or yv.shape != (a.shape[1],):
        raise ValueError(f"mixtures of shapes {xv.shape}, {yv.shape} do not fit the payoff "
                         f"matrix {a.shape}")
    if np.isnan(a).any():
        raise ValueError("payoff has missing entries (pairs that never met)")
    for name, mix in (("keeper", xv), ("kicker", yv)):
        if (mix < -1e-12).any() or not np.isclose(mix.sum(), 1.0):
            raise ValueError(f"{name} mixture must be a probability vector, got {mix}")
    return a, xv, yv


def gains(A: np.ndarray | pd.DataFrame, keeper_mix: Mixture, kicker_mix: Mixture
          ) -> tuple[float, float]:
    """``(keeper_gain, kicker_gain)``: how much the keeper's best response to the kicker mixture
    saves over the keeper mixture (``max_i (A y)_i - x^T A y``), and how much the kicker's best
    response to the keeper mixture takes off it (``x^T A y - min_j (x^T A)_j``).  Both >= 0."""
    a, x, y = _vectors(A, keeper_mix, kicker_mix)
    played = float(x @ a @ y)
    return float((a @ y).max() - played), float(played - (x @ a).min())


def nash_conv(A: np.ndarray | pd.DataFrame, keeper_mix: Mixture, kicker_mix: Mixture) -> float:
    """The sum of both gains, ``max_i (A y)_i - min_j (x^T A)_j``: 0 at a Nash equilibrium,
    and otherwise what the two best responses together gain."""
    keeper_gain, kicker_gain = gains(A, keeper_mix, kicker_mix)
    return keeper_gain + kicker_gain


def trials_for_half_width(saves: np.ndarray, n: np.ndarray, half_width: float,
                          confidence: float = 0.95) -> np.ndarray:
    """For each cell, the trials (at least ``n``) at which its Wilson interval's half-width would
    be at most ``half_width``, if its rate stayed what ``saves / n`` says (shrunk a little toward
    1/2, as Agresti and Coull's estimate is, so that a rate of 0 after few trials still asks for
    some more)."""
    if not 0.0 < half_width < 0.5:
        raise ValueError(f"half_width must be in (0, 0.5), got {half_width!r}")
    s, m = np.asarray(saves, dtype=float), np.asarray(n, dtype=float)
    z = float(norm.ppf(0.5 + confidence / 2.0))
    p = (s + 2.0) / (m + 4.0)
    need = np.ceil(z ** 2 * p * (1.0 - p) / half_width ** 2)
    return np.maximum(need, m).astype(np.int64)


def half_widths(saves: np.ndarray, n: np.ndarray, confidence: float = 0.95) -> np.ndarray:
    """The Wilson interval's half-width of each cell (its width over 2)."""
    lo, hi = wilson_interval(np.asarray(saves), np.asarray(n), confidence)
    return (np.asarray(hi) - np.asarray(lo)) / 2.0


def binomial_bootstrap(saves: np.ndarray, n: np.ndarray,
                       statistic: Callable[[np.ndarray], float], draws: int,
                       rng: np.random.Generator) -> np.ndarray:
    """``statistic`` of the rates of independent binomial measurements (``saves[k]`` of
    ``n[k]``), re-computed on ``draws`` resamples in which each count is drawn anew from
    Binomial(n, saves / n): the parametric bootstrap over cells."""
    s, m = np.asarray(saves, dtype=np.int64), np.asarray(n, dtype=np.int64)
    if s.shape != m.shape or (m <= 0).any() or (s < 0).any() or (s > m).any():
        raise ValueError("saves and n must have one shape, with 0 <= saves <= n and n > 0")
    if draws < 1:
        raise ValueError(f"draws must be at least 1, got {draws!r}")
    p = s / m
    return np.array([statistic(rng.binomial(m, p) / m) for _ in range(int(draws))])
