"""The left-vs-right test: is a keeper weaker on one side (or a kicker stronger)?

:func:`side_bias` compares a keeper's save rates on target left and right, per group of ``by``;
:func:`left_right_test` is the comparison itself, shared with the kicker table
(:mod:`penaltyzoo.analysis.kickers`), which tests a kicker's scoring rate the same way.  Centre
shots take no part in the comparison.
"""

from __future__ import annotations

import numpy as np
import pandas as pd

from penaltyzoo.analysis.grouping import (
    NO_SIDE,
    SIDE_ORDER,
    Keys,
    add_rates,
    group_counts,
    prepare,
    select,
    side_codes,
    wilson_rate,
)
from penaltyzoo.analysis.stats import (
    holm,
    newcombe_diff_interval,
    two_proportion_ztest,
    two_sided_fisher,
)
from penaltyzoo.core.sides import LEFT, RIGHT

TESTS: tuple[str, ...] = ("fisher", "ztest")
ADJUSTMENTS: tuple[str | None, ...] = ("holm", None)
TEST_NAMES: dict[str, str] = {"fisher": "Fisher", "ztest": "z-test"}
# The columns of the comparison, in the order both tables show them.
TEST_COLUMNS = ("bias", "bias_low", "bias_high", "test", "p_value", "p_adjusted")


def check_test(test: str, alpha: float, adjust: str | None) -> None:
    """``ValueError`` naming the valid choices for a bad test, level or adjustment."""
    if adjust not in ADJUSTMENTS:
        raise ValueError(f"adjust must be one of {ADJUSTMENTS}, got {adjust!r}")
    if test not in TESTS:
        raise ValueError(f"test must be one of {TESTS}, got {test!r}")
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must be in (0, 1), got {alpha!r}")


def per_side_counts(work: pd.DataFrame, ikeys: list[str], centre_half_width: float | None
                    ) -> pd.DataFrame:
    """One row per group; for each side: ``shots_<side>``, ``on_target_<side>``,
    ``goals_<side>`` (zeros where a side has no shots)."""
    work = work.copy()
    work["_side"] = side_codes(work, centre_half_width)
    t = add_rates(group_counts(work, ikeys, ["_side"]))
    groups = group_counts(work, ikeys)[ikeys]
    g, code = t["_g"].to_numpy(), t["_side"].to_numpy()
    for c in ("shots", "on_target", "goals"):
        table = np.zeros((len(groups), len(SIDE_ORDER)), dtype=np.int64)
        table[g, code] = t[c].to_numpy()
        for i, side in enumerate(SIDE_ORDER):
            groups[f"{c}_{side}"] = table[:, i]
    return groups


def left_right_test(t: pd.DataFrame, keeper: bool, alpha: float, test: str,
                    adjust: str | None) -> pd.DataFrame:
    """Compare left and right: ``bias`` with Newcombe interval, p, Holm p, side and verdict.

    For a keeper the rate is the save rate on target and the verdict names the side with the
    lower rate ("weak side"); for a kicker it is the scoring rate on target and the verdict
    names the side with the higher rate ("strong side").
    """
    nl, nr = t["on_target_left"].to_numpy(), t["on_target_right"].to_numpy()
    gl, gr = t["goals_left"].to_numpy(), t["goals_right"].to_numpy()
    sl, sr = (nl - gl, nr - gr) if keeper else (gl, gr)
    conf = 1.0 - alpha
    t["n"] = (nl + nr).astype(np.int64)
    with np.errstate(invalid="ignore", divide="ignore"):
        t["bias"] = np.where((nl > 0) & (nr > 0), sl / nl - sr / nr, np.nan)
    low, high = newcombe_diff_interval(sl, nl, sr, nr, conf)
    t["bias_low"], t["bias_high"] = np.asarray(low, float), np.asarray(high, float)
    t["test"] = pd.Series([test] * len(t), index=t.index, dtype=object)
    run_test = two_sided_fisher if test == "fisher" else two_proportion_ztest
    p = np.asarray([run_test(*v) for v in zip(sl, nl, sr, nr, strict=True)], dtype=float)
    t["p_value"], t["p_adjusted"] = p, (holm(p) if adjust == "holm" else p)
    word = "weak" if keeper else "strong"
    chosen = [
        NO_SIDE if not (padj < alpha) or bias == 0
        else (LEFT if (bias < 0) == keeper else RIGHT)
        for bias, padj in zip(t["bias"], t["p_adjusted"], strict=True)
    ]
    t[f"{word}_side"] = pd.Series(chosen, index=t.index, dtype=object)
    t["verdict"] = pd.Series([f"{word} side: {s}" for s in chosen], index=t.index, dtype=object)
    return t


def side_bias(
    df: pd.DataFrame,
    by: Keys = None,
    alpha: float = 0.05,
    test: str = "fisher",
    centre_half_width: float | None = None,
    adjust: str | None = "holm",
) -> pd.DataFrame:
    """Left-vs-right test of the keeper's save rate on target, per group of ``by``.

    The default test is Fisher's exact test: it is exact at the few dozen shots per side a
    phase may have, and conservative (a balanced keeper is called biased at most ``alpha`` of
    the time, usually less), which is the error to prefer before calling a keeper one-sided.
    ``test="ztest"`` gives the pooled two-proportion z-test.  With several groups the p-values
    are Holm-adjusted across them (``adjust="holm"``, the default: one family of tests, e.g.
    the phases of a run); ``adjust=None`` leaves them raw, for groups that are separate
    reports (independent replicates).  Intervals are at confidence ``1 - alpha``.  Centre
    shots take no part in the comparison.

    Columns: ``*by``, ``n`` (on-target shots left + right), ``left_on_target``, ``left_goals``,
    ``right_on_target``, ``right_goals``, ``save_rate_left[_low/_high]``,
    ``save_rate_right[_low/_high]`` (Wilson), ``bias`` (save rate left - right), ``bias_low``,
    ``bias_high`` (Newcombe), ``test``, ``p_value``, ``p_adjusted`` (Holm), ``weak_side`` and
    ``verdict`` ("weak side: left|right|none").  A weak side is named only when
    ``p_adjusted < alpha``: the side with the lower save rate.
    """
    check_test(test, alpha, adjust)
    needed = ["crossing_y"] if centre_half_width is not None else ["side"]
    work, keys, ikeys = prepare(df, by, ["side"], needed)
    t = left_right_test(per_side_counts(work, ikeys, centre_half_width), True, alpha, test,
                        adjust)
    for side in (LEFT, RIGHT):
        n, g = t[f"on_target_{side}"], t[f"goals_{side}"]
        t[f"{side}_on_target"], t[f"{side}_goals"] = n, g
        rate, low, high = wilson_rate(n - g, n, 1.0 - alpha)
        t[f"save_rate_{side}"], t[f"save_rate_{side}_low"], t[f"save_rate_{side}_high"] = (
            rate, low, high)
    rates = [f"save_rate_{s}{x}" for s in (LEFT, RIGHT) for x in ("", "_low", "_high")]
    columns = ["n", "left_on_target", "left_goals", "right_on_target", "right_goals", *rates,
               *TEST_COLUMNS, "weak_side", "verdict"]
    return select(t, keys, columns)
