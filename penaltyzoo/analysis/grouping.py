"""Grouping trial records and counting their outcomes: the machinery under every table.

Each table takes the flat trial-record DataFrame (:mod:`penaltyzoo.play.records`), checks the
columns it needs, groups the rows by ``by`` (any record column or list of columns; groups in
order of first appearance, so phases stay in training order) and maybe a split of its own (a
side, a band), counts the outcomes of each group and adds the save rates with their Wilson
intervals.  An empty frame gives an empty table with the same columns.
"""

from __future__ import annotations

from collections.abc import Sequence

import numpy as np
import pandas as pd

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.core.outcomes import ON_TARGET, OUTCOMES
from penaltyzoo.core.sides import CENTRE, LEFT, RIGHT, SIDES

NO_SIDE = "none"
SIDE_ORDER: tuple[str, ...] = (*SIDES, NO_SIDE)

# Outcome -> count column, in the order the tables show them.
COUNT_COLUMNS: dict[str, str] = {
    "goal": "goals",
    "save": "saves",
    "parried": "parried",
    "post": "post",
    "wide": "wide",
    "stopped": "stopped",
    "timeout": "timeout",
}
RATE_COLUMNS: tuple[str, ...] = (
    "shots",
    *COUNT_COLUMNS.values(),
    "on_target",
    "save_rate",
    "save_rate_low",
    "save_rate_high",
    "overall_save_rate",
    "overall_save_rate_low",
    "overall_save_rate_high",
)

Keys = str | Sequence[str] | None

_ALL = "_all"  # constant key standing in for "no grouping", dropped before returning


def _keys(by: Keys) -> list[str]:
    if by is None:
        return []
    keys = [by] if isinstance(by, str) else list(by)
    if len(set(keys)) != len(keys):
        raise ValueError(f"repeated column in by={keys}")
    return keys


def check_columns(df: pd.DataFrame, needed: Sequence[str]) -> None:
    """``KeyError`` naming the columns the records lack; ``ValueError`` on unknown outcomes."""
    missing = [c for c in needed if c not in df.columns]
    if missing:
        raise KeyError(f"trial records lack column(s) {missing}; see penaltyzoo.play.records")
    if "outcome" in needed and len(df):
        bad = df.loc[~df["outcome"].isin(OUTCOMES), "outcome"]
        if len(bad):
            raise ValueError(f"unknown outcome(s) {sorted(map(str, bad.unique()))}; "
                             f"expected one of {OUTCOMES}")


def prepare(df: pd.DataFrame, by: Keys, reserved: Sequence[str], needed: Sequence[str]
            ) -> tuple[pd.DataFrame, list[str], list[str]]:
    """Check columns; return (work frame, public keys, internal keys never empty).

    ``reserved`` are the columns the table splits by itself (``by`` may not name them).
    """
    keys = _keys(by)
    clash = [k for k in keys if k in reserved or k == _ALL]
    if clash:
        raise ValueError(f"cannot group by {clash}: the table already splits by it")
    check_columns(df, ["outcome", *needed, *keys])
    work = df[list(dict.fromkeys([*keys, "outcome", *needed]))].copy()
    if keys:
        return work, keys, keys
    work[_ALL] = 0
    return work, keys, [_ALL]


def sides_from_y(y: pd.Series | np.ndarray, centre_half_width: float) -> np.ndarray:
    """Vectorised :func:`penaltyzoo.core.sides.side_of`: same strict bounds, NaN -> ``"none"``."""
    a = np.asarray(y, dtype=float)
    return np.select(
        [np.isnan(a), a > centre_half_width, a < -centre_half_width],
        [NO_SIDE, LEFT, RIGHT],
        default=CENTRE,
    ).astype(object)


def side_codes(df: pd.DataFrame, centre_half_width: float | None) -> np.ndarray:
    """Index into ``SIDE_ORDER`` of each row's side: the ``side`` column, or with
    ``centre_half_width`` the side recomputed from ``crossing_y``."""
    if centre_half_width is not None:
        check_columns(df, ["crossing_y"])
        side = pd.Series(sides_from_y(df["crossing_y"], centre_half_width), index=df.index)
    else:
        check_columns(df, ["side"])
        side = df["side"].astype(object).where(df["side"].notna(), NO_SIDE)
    codes = side.map({s: i for i, s in enumerate(SIDE_ORDER)})
    if codes.isna().any():
        bad = sorted(map(str, side[codes.isna()].unique()))
        raise ValueError(f"unknown side(s) {bad}; expected one of {SIDE_ORDER}")
    return codes.to_numpy(dtype=np.int64)


def _group_codes(work: pd.DataFrame, keys: list[str], extra: Sequence[str] = ()
                 ) -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Group rows by ``keys + extra``.

    Returns, per row, its group index; per group, the index of its ``keys`` group and its first
    row.  Groups of ``keys`` are numbered in order of first appearance (phases stay in training
    order); within one, groups follow the sorted ``extra`` values (side codes, bin indices),
    NaN last.
    """
    n = len(work)
    if n == 0:
        empty = np.zeros(0, dtype=np.int64)
        return empty, empty, empty
    codes = np.column_stack([pd.factorize(work[k], use_na_sentinel=False)[0] for k in keys])
    _, first, inverse = np.unique(codes, axis=0, return_index=True, return_inverse=True)
    by_appearance = np.argsort(first, kind="stable")
    rank = np.empty_like(by_appearance)
    rank[by_appearance] = np.arange(len(by_appearance))
    columns = [rank[inverse.ravel()]]
    columns += [pd.factorize(work[c], sort=True, use_na_sentinel=False)[0] for c in extra]
    combined = np.column_stack(columns)
    uniq, first, inverse = np.unique(combined, axis=0, return_index=True, return_inverse=True)
    return inverse.ravel(), uniq[:, 0], first


def group_counts(work: pd.DataFrame, keys: list[str], extra: Sequence[str] = ()
                 ) -> pd.DataFrame:
    """One row per group of ``keys + extra`` (``keys`` groups in order of first appearance,
    then the sorted ``extra`` values, NaN last): the key values, the outcome counts, and
    ``_g``, the index of the row's ``keys`` group."""
    extra = list(extra)
    row_group, key_group, first = _group_codes(work, keys, extra)
    outcome = pd.Categorical(work["outcome"], categories=OUTCOMES).codes
    counts = np.zeros((len(first), len(OUTCOMES)), dtype=np.int64)
    np.add.at(counts, (row_group, outcome), 1)
    out = work[[*keys, *extra]].iloc[first].reset_index(drop=True)
    for j, outcome_name in enumerate(OUTCOMES):
        out[COUNT_COLUMNS[outcome_name]] = counts[:, j]
    out["_g"] = key_group
    return out


def wilson_rate(kept: np.ndarray, n: np.ndarray, confidence: float) -> tuple[np.ndarray, ...]:
    """(kept / n, Wilson low, Wilson high), elementwise; NaN where ``n`` is 0."""
    kept, n = np.asarray(kept, dtype=float), np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(n > 0, kept / n, np.nan)
    low, high = wilson_interval(kept, n, confidence)
    return rate, np.asarray(low, dtype=float), np.asarray(high, dtype=float)


def add_rates(t: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    """Add ``shots``, ``on_target`` and both save rates with their intervals to counts."""
    counts = list(COUNT_COLUMNS.values())
    t[counts] = t[counts].astype(np.int64)
    t["shots"] = t[counts].sum(axis=1).astype(np.int64)
    on_target = [COUNT_COLUMNS[o] for o in OUTCOMES if o in ON_TARGET]
    t["on_target"] = t[on_target].sum(axis=1).astype(np.int64)
    for prefix, n in (("save_rate", t["on_target"]), ("overall_save_rate", t["shots"])):
        rate, low, high = wilson_rate(n - t["goals"], n, confidence)
        t[prefix], t[f"{prefix}_low"], t[f"{prefix}_high"] = rate, low, high
    return t


def select(t: pd.DataFrame, keys: list[str], columns: Sequence[str]) -> pd.DataFrame:
    """The table as returned: the public keys, then ``columns``, on a fresh index."""
    return t[[*keys, *columns]].reset_index(drop=True)
