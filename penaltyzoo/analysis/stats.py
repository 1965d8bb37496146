"""Small statistical helpers for save rates and across-seed aggregates.

Save rates are binomial proportions, often from a few dozen shots per side, so the helpers favour
methods that stay honest at small counts: Wilson score intervals rather than the Wald interval
(which collapses to zero width at 0% or 100%), Newcombe's hybrid score interval for a difference,
and Fisher's exact test.  Every function accepts plain numbers; the interval functions also take
numpy arrays and work element-wise, so a whole table is done in one call.
"""

from __future__ import annotations

from collections.abc import Iterable, Sequence

import numpy as np

from penaltyzoo.analysis.special import fisher_two_sided, norm_ppf, norm_sf, t_ppf

ArrayLike = float | int | np.ndarray | Sequence[float]


def _z(confidence: float) -> float:
    if not 0.0 < confidence < 1.0:
        raise ValueError(f"confidence must be in (0, 1), got {confidence!r}")
    return norm_ppf(0.5 + confidence / 2.0)


def _unwrap(x: np.ndarray) -> float | np.ndarray:
    # Scalars in, scalars out: callers formatting one number should not get a 0-d array.
    return float(x) if np.ndim(x) == 0 else x


def wilson_interval(
    successes: ArrayLike, n: ArrayLike, confidence: float = 0.95
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Wilson score interval for a binomial proportion ``successes / n``.

    Chosen because it keeps sensible coverage for small ``n`` and for rates near 0 or 1, where
    keepers' save rates often sit.  Element-wise over arrays; ``n == 0`` gives ``(nan, nan)``.
    """
    z = _z(confidence)
    s = np.asarray(successes, dtype=float)
    m = np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        p = s / m
        denom = 1.0 + z**2 / m
        centre = (p + z**2 / (2.0 * m)) / denom
        half = z * np.sqrt(p * (1.0 - p) / m + z**2 / (4.0 * m**2)) / denom
        low = np.where(m > 0, np.clip(centre - half, 0.0, 1.0), np.nan)
        high = np.where(m > 0, np.clip(centre + half, 0.0, 1.0), np.nan)
    # At p = 0 or 1 the bound is exactly 0 or 1; rounding must not move it off.
    low = np.where((m > 0) & (s == 0), 0.0, low)
    high = np.where((m > 0) & (s == m), 1.0, high)
    return _unwrap(low), _unwrap(high)


def newcombe_diff_interval(
    s1: ArrayLike, n1: ArrayLike, s2: ArrayLike, n2: ArrayLike, confidence: float = 0.95
) -> tuple[float | np.ndarray, float | np.ndarray]:
    """Newcombe's hybrid score interval (his method 10, 1998) for ``p1 - p2``.

    Built from the two Wilson intervals, so it inherits their good small-sample behaviour and,
    unlike the Wald difference interval, never leaves [-1, 1].  NaN where either ``n`` is 0.
    """
    l1, u1 = wilson_interval(s1, n1, confidence)
    l2, u2 = wilson_interval(s2, n2, confidence)
    with np.errstate(invalid="ignore", divide="ignore"):
        p1 = np.asarray(s1, dtype=float) / np.asarray(n1, dtype=float)
        p2 = np.asarray(s2, dtype=float) / np.asarray(n2, dtype=float)
    d = p1 - p2
    low = d - np.sqrt((p1 - l1) ** 2 + (u2 - p2) ** 2)
    high = d + np.sqrt((u1 - p1) ** 2 + (p2 - l2) ** 2)
    return _unwrap(np.asarray(low)), _unwrap(np.asarray(high))


def two_sided_fisher(s1: int, n1: int, s2: int, n2: int) -> float:
    """Two-sided Fisher exact p-value for ``s1/n1`` against ``s2/n2``; NaN if a group is empty.

    Exact whatever the counts (no normal approximation), at the price of being conservative.
    """
    s1, n1, s2, n2 = (int(v) for v in (s1, n1, s2, n2))
    if n1 <= 0 or n2 <= 0:
        return float("nan")
    if not (0 <= s1 <= n1 and 0 <= s2 <= n2):
        raise ValueError(f"successes must lie in [0, n]: got {s1}/{n1} and {s2}/{n2}")
    return float(min(1.0, fisher_two_sided(((s1, n1 - s1), (s2, n2 - s2)))))


def two_proportion_ztest(s1: int, n1: int, s2: int, n2: int) -> float:
    """Two-sided pooled two-proportion z-test p-value; NaN if a group is empty.

    Offered as the textbook alternative to Fisher: slightly more powerful for large counts but
    anticonservative for small ones.  Identical pooled rates of 0 or 1 give p = 1 (no evidence).
    """
    if n1 <= 0 or n2 <= 0:
        return float("nan")
    pooled = (s1 + s2) / (n1 + n2)
    se = np.sqrt(pooled * (1.0 - pooled) * (1.0 / n1 + 1.0 / n2))
    if se == 0.0:
        return 1.0
    z = (s1 / n1 - s2 / n2) / se
    return float(2.0 * norm_sf(abs(z)))


def holm(pvalues: Iterable[float]) -> np.ndarray:
    """Holm-Bonferroni step-down adjusted p-values, in the input order.

    Controls the family-wise error rate over several groups (runs, phases, seeds) without
    Bonferroni's full penalty.  Adjusted values are monotone in the raw ones and capped at 1;
    NaNs stay NaN and do not count toward the number of tests.
    """
    p = np.asarray(list(pvalues), dtype=float)
    adjusted = np.full_like(p, np.nan)
    ok = ~np.isnan(p)
    m = int(ok.sum())
    if m == 0:
        return adjusted
    valid = p[ok]
    order = np.argsort(valid, kind="stable")
    stepped = valid[order] * (m - np.arange(m))
    stepped = np.minimum(np.maximum.accumulate(stepped), 1.0)
    out = np.empty(m)
    out[order] = stepped
    adjusted[ok] = out
    return adjusted


def _finite(values: Iterable[float]) -> np.ndarray:
    a = np.asarray(list(values) if not isinstance(values, np.ndarray) else values, dtype=float)
    return a[~np.isnan(a)]


def median_iqr(values: Iterable[float]) -> tuple[float, float, float]:
    """``(median, q1, q3)`` of the non-NaN values (linear quantiles); all NaN if none.

    For across-seed summaries: robust to the odd seed whose training diverged.
    """
    a = _finite(values)
    if a.size == 0:
        return float("nan"), float("nan"), float("nan")
    q1, med, q3 = np.quantile(a, [0.25, 0.5, 0.75])
    return float(med), float(q1), float(q3)


def mean_ci(values: Iterable[float], confidence: float = 0.95) -> tuple[float, float, float]:
    """``(mean, low, high)``: Student t interval for the mean of the non-NaN values.

    The t interval suits the handful of seeds a run usually has.  Fewer than two values give
    NaN bounds (the spread is unknown); identical values give a zero-width interval.
    """
    _z(confidence)  # validates it
    a = _finite(values)
    if a.size == 0:
        return float("nan"), float("nan"), float("nan")
    mean = float(a.mean())
    if a.size < 2:
        return mean, float("nan"), float("nan")
    half = float(t_ppf(0.5 + confidence / 2.0, a.size - 1) * a.std(ddof=1) / np.sqrt(a.size))
    return mean, mean - half, mean + half
