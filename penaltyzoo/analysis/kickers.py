"""The kicker table: where each kicker sends its shots, how often it misses, where it scores."""

from __future__ import annotations

import numpy as np
import pandas as pd

from penaltyzoo.analysis.grouping import (
    COUNT_COLUMNS,
    SIDE_ORDER,
    Keys,
    group_counts,
    prepare,
    select,
    wilson_rate,
)
from penaltyzoo.analysis.side_test import (
    TEST_COLUMNS,
    check_test,
    left_right_test,
    per_side_counts,
)
from penaltyzoo.core.sides import SIDES


def _shares(t: pd.DataFrame, totals: pd.DataFrame) -> pd.DataFrame:
    """Shot shares by side and miss rates, over all of each group's shots."""
    shots = totals[list(COUNT_COLUMNS.values())].sum(axis=1).to_numpy(dtype=float)
    t["shots"] = shots.astype(np.int64)
    with np.errstate(invalid="ignore", divide="ignore"):
        for side in SIDE_ORDER:
            t[f"share_{side}"] = t[f"shots_{side}"] / shots
        t["wide_rate"] = totals["wide"].to_numpy() / shots
        t["post_rate"] = totals["post"].to_numpy() / shots
    t["miss_rate"] = t["wide_rate"] + t["post_rate"]
    return t


def kicker_table(
    df: pd.DataFrame,
    by: Keys = "kicker",
    alpha: float = 0.05,
    test: str = "fisher",
    centre_half_width: float | None = None,
    adjust: str | None = "holm",
) -> pd.DataFrame:
    """Where each kicker sends its shots, how often it misses, and where it scores.

    Columns: ``*by``, ``shots``, ``share_left``/``share_centre``/``share_right``/``share_none``
    (share of all shots by side), ``angle_mean``, ``angle_sd`` (aimed angle, degrees),
    ``miss_rate`` (wide + post over shots), ``wide_rate``, ``post_rate``, for left, centre and
    right ``on_target_<side>``, ``goals_<side>`` and ``score_rate_<side>[_low/_high]`` (goals
    over shots on target, Wilson at ``1 - alpha``), then the left-vs-right test of the scoring
    rate on target, as in :func:`penaltyzoo.analysis.side_test.side_bias`: ``n``, ``bias``
    (score rate left - right), ``bias_low``, ``bias_high``, ``test``, ``p_value``,
    ``p_adjusted`` (Holm across groups unless ``adjust=None``),
    ``strong_side`` and ``verdict`` ("strong side: left|right|none": where it scores more).
    """
    check_test(test, alpha, adjust)
    needed = ["shot_angle_deg", "crossing_y" if centre_half_width is not None else "side"]
    work, keys, ikeys = prepare(df, by, ["side"], needed)
    t = _shares(per_side_counts(work, ikeys, centre_half_width), group_counts(work, ikeys))
    angle = work.groupby(ikeys, sort=False, dropna=False)["shot_angle_deg"]
    stats = pd.DataFrame({"angle_mean": angle.mean(), "angle_sd": angle.std(ddof=1)})
    t = t.merge(stats.reset_index(), on=ikeys, how="left", sort=False)
    for side in SIDES:
        rate, low, high = wilson_rate(t[f"goals_{side}"], t[f"on_target_{side}"], 1.0 - alpha)
        t[f"score_rate_{side}"], t[f"score_rate_{side}_low"] = rate, low
        t[f"score_rate_{side}_high"] = high
    t = left_right_test(t, False, alpha, test, adjust)
    per_side = [f"{c}_{s}" for s in SIDES for c in ("on_target", "goals")]
    rates = [f"score_rate_{s}{x}" for s in SIDES for x in ("", "_low", "_high")]
    columns = ["shots", *(f"share_{s}" for s in SIDE_ORDER), "angle_mean", "angle_sd",
               "miss_rate", "wide_rate", "post_rate", *per_side, *rates, "n", *TEST_COLUMNS,
               "strong_side", "verdict"]
    return select(t, keys, columns)
