"""Save-rate tables: pooled, by side, by band of the goal line and by shot angle; outcome shares.

Every function is pure: trial records in (:mod:`penaltyzoo.play.records`), a new DataFrame out,
grouped by ``by`` as :mod:`penaltyzoo.analysis.grouping` describes.  Each rate table carries
both save rates (``RATE_COLUMNS``): on target (the keeper's merit) and overall (misses count for
the keeper), each with its 95% Wilson interval.
"""

from __future__ import annotations

import math

import numpy as np
import pandas as pd

from penaltyzoo.analysis.grouping import (
    COUNT_COLUMNS,
    NO_SIDE,
    RATE_COLUMNS,
    SIDE_ORDER,
    Keys,
    add_rates,
    group_counts,
    prepare,
    select,
    side_codes,
)


def save_table(df: pd.DataFrame, by: Keys = None) -> pd.DataFrame:
    """Save rates per group with all sides pooled (one row per group).

    Columns: ``*by``, then ``RATE_COLUMNS`` (shots, goals, saves, parried, post, wide, stopped,
    timeout, on_target, save_rate[_low/_high], overall_save_rate[_low/_high]).
    """
    work, keys, ikeys = prepare(df, by, [], [])
    return select(add_rates(group_counts(work, ikeys)), keys, RATE_COLUMNS)


def side_table(
    df: pd.DataFrame, by: Keys = None, centre_half_width: float | None = None
) -> pd.DataFrame:
    """Save rates per side (left, centre, right, then ``"none"`` apart), per group of ``by``.

    With ``centre_half_width`` the side is recomputed from ``crossing_y`` (same rule as
    :func:`penaltyzoo.core.sides.side_of`) instead of read from the ``side`` column, to try another
    width of the centre without re-running.  Sides with no shots in a group get no row.
    Columns: ``*by``, ``side``, then ``RATE_COLUMNS``.
    """
    needed = ["crossing_y"] if centre_half_width is not None else ["side"]
    work, keys, ikeys = prepare(df, by, ["side"], needed)
    work["_side"] = side_codes(work, centre_half_width)
    t = group_counts(work, ikeys, ["_side"])
    t["side"] = pd.Series([SIDE_ORDER[int(i)] for i in t["_side"]], index=t.index, dtype=object)
    return select(add_rates(t), [*keys, "side"], RATE_COLUMNS)


def _bin_table(df: pd.DataFrame, column: str, width: float, by: Keys, name: str
               ) -> pd.DataFrame:
    if not (isinstance(width, int | float) and width > 0 and math.isfinite(width)):
        raise ValueError(f"bin width must be a positive number, got {width!r}")
    work, keys, ikeys = prepare(df, by, [name], [column])
    x = work[column].to_numpy(dtype=float)
    # Edges at multiples of width; rounding keeps a value on an edge (0.3 / 0.1) in its bin.
    with np.errstate(invalid="ignore"):
        work["_bin"] = np.floor(np.round(x / width, 9))
    t = group_counts(work, ikeys, ["_bin"])
    k = t["_bin"].to_numpy(dtype=float)
    low, high = np.round(k * width, 9), np.round((k + 1) * width, 9)
    labels = [NO_SIDE if math.isnan(a) else f"[{a:g}, {b:g})"
              for a, b in zip(low, high, strict=True)]
    t[name] = pd.Series(labels, index=t.index, dtype=object)
    t[f"{name}_low"], t[f"{name}_high"], t[f"{name}_mid"] = low, high, (low + high) / 2.0
    first = [*keys, name, f"{name}_low", f"{name}_high", f"{name}_mid"]
    return select(add_rates(t), first, RATE_COLUMNS)


def band_table(df: pd.DataFrame, band_width: float = 1.0, by: Keys = None) -> pd.DataFrame:
    """Save rates per band of ``crossing_y`` along the goal line.

    Bands are half-open ``[k*w, (k+1)*w)`` for integer ``k``, labelled by that interval; rows
    with no crossing point form the band ``"none"``, last.  Columns: ``*by``, ``band``,
    ``band_low``, ``band_high``, ``band_mid``, then ``RATE_COLUMNS``.
    """
    return _bin_table(df, "crossing_y", band_width, by, "band")


def angle_table(df: pd.DataFrame, bin_deg: float = 5, by: Keys = None) -> pd.DataFrame:
    """Save rates per bin of aimed shot angle (degrees, positive toward the keeper's left).

    Bins as in :func:`band_table`.  Columns: ``*by``, ``angle_bin``, ``angle_bin_low``,
    ``angle_bin_high``, ``angle_bin_mid``, then ``RATE_COLUMNS``.
    """
    return _bin_table(df, "shot_angle_deg", bin_deg, by, "angle_bin")


def outcome_table(df: pd.DataFrame, by: Keys = None) -> pd.DataFrame:
    """Counts and shares of each outcome (all seven, zeros included) per group; long format.

    Columns: ``*by``, ``outcome``, ``count``, ``shots``, ``share``.
    """
    work, keys, ikeys = prepare(df, by, ["outcome"], [])
    t = group_counts(work, ikeys)
    counts = list(COUNT_COLUMNS.values())
    t["shots"] = t[counts].sum(axis=1).astype(np.int64)
    long = t.melt(id_vars=[*ikeys, "shots"], value_vars=counts, var_name="_c",
                  value_name="count", ignore_index=False)
    # melt stacks outcome by outcome; put each group's seven rows together, in outcome order.
    long["_o"] = long["_c"].map({c: i for i, c in enumerate(counts)})
    long = long.reset_index(names="_g").sort_values(["_g", "_o"], kind="stable")
    names = {c: o for o, c in COUNT_COLUMNS.items()}
    long["outcome"] = long["_c"].map(names).astype(object)
    long["count"] = long["count"].astype(np.int64)
    with np.errstate(invalid="ignore", divide="ignore"):
        long["share"] = np.where(long["shots"] > 0, long["count"] / long["shots"], np.nan)
    return select(long, keys, ["outcome", "count", "shots", "share"])
