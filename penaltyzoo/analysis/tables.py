"""Tables over trial records: save rates by side, band and angle; side-bias tests; kickers.

Every function is pure: it takes the flat trial-record DataFrame (:mod:`penaltyzoo.play.records`)
and returns a new DataFrame, with no I/O.  Sides are named from the keeper's point of view
(:mod:`penaltyzoo.core.sides`).

Two save rates are reported, because a kicker's misses must not flatter a keeper:

* the **save rate on target** (``save_rate``): among shots on target (``ON_TARGET``: everything
  but ``wide`` and ``post``), the share that were not goals.  This is the keeper's own merit and
  the rate every test here uses;
* the **overall save rate** (``overall_save_rate``): all non-goals over all shots, the RoboCup
  count in which a miss counts for the keeper.

Grouping (``by``) accepts any record column or list of columns; groups come out in order of
first appearance, so phases stay in training order.  An empty frame gives an empty table with
the same columns.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from dataclasses import dataclass

import numpy as np
import pandas as pd

from penaltyzoo.analysis.stats import (
    holm,
    newcombe_diff_interval,
    two_proportion_ztest,
    two_sided_fisher,
    wilson_interval,
)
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
TESTS: tuple[str, ...] = ("fisher", "ztest")
ADJUSTMENTS: tuple[str | None, ...] = ("holm", None)
TEST_NAMES: dict[str, str] = {"fisher": "Fisher", "ztest": "z-test"}

Keys = str | Sequence[str] | None


# --------------------------------------------------------------------------- helpers

_ALL = "_all"  # constant key standing in for "no grouping", dropped before returning


def _keys(by: Keys) -> list[str]:
    if by is None:
        return []
    keys = [by] if isinstance(by, str) else list(by)
    if len(set(keys)) != len(keys):
        raise ValueError(f"repeated column in by={keys}")
    return keys


def _check(df: pd.DataFrame, needed: Sequence[str]) -> None:
    missing = [c for c in needed if c not in df.columns]
    if missing:
        raise KeyError(f"trial records lack column(s) {missing}; see penaltyzoo.play.records")
    if "outcome" in needed and len(df):
        bad = df.loc[~df["outcome"].isin(OUTCOMES), "outcome"]
        if len(bad):
            raise ValueError(f"unknown outcome(s) {sorted(map(str, bad.unique()))}; "
                             f"expected one of {OUTCOMES}")


def _prepare(df: pd.DataFrame, by: Keys, reserved: Sequence[str], needed: Sequence[str]
             ) -> tuple[pd.DataFrame, list[str], list[str]]:
    """Check columns; return (work frame, public keys, internal keys never empty)."""
    keys = _keys(by)
    clash = [k for k in keys if k in reserved or k == _ALL]
    if clash:
        raise ValueError(f"cannot group by {clash}: the table already splits by it")
    _check(df, ["outcome", *needed, *keys])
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


def _side_codes(df: pd.DataFrame, centre_half_width: float | None) -> np.ndarray:
    """Index into ``SIDE_ORDER`` of each row's side."""
    if centre_half_width is not None:
        _check(df, ["crossing_y"])
        side = pd.Series(sides_from_y(df["crossing_y"], centre_half_width), index=df.index)
    else:
        _check(df, ["side"])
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


def _counts(work: pd.DataFrame, keys: list[str], extra: Sequence[str] = ()) -> pd.DataFrame:
    """One row per group of ``keys + extra`` (ordered as in :func:`_group_codes`): the key
    values, the outcome counts, and ``_g``, the index of the row's ``keys`` group."""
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


def _rate(kept: np.ndarray, n: np.ndarray, confidence: float) -> tuple[np.ndarray, ...]:
    kept, n = np.asarray(kept, dtype=float), np.asarray(n, dtype=float)
    with np.errstate(invalid="ignore", divide="ignore"):
        rate = np.where(n > 0, kept / n, np.nan)
    low, high = wilson_interval(kept, n, confidence)
    return rate, np.asarray(low, dtype=float), np.asarray(high, dtype=float)


def _add_rates(t: pd.DataFrame, confidence: float = 0.95) -> pd.DataFrame:
    counts = list(COUNT_COLUMNS.values())
    t[counts] = t[counts].astype(np.int64)
    t["shots"] = t[counts].sum(axis=1).astype(np.int64)
    on_target = [COUNT_COLUMNS[o] for o in OUTCOMES if o in ON_TARGET]
    t["on_target"] = t[on_target].sum(axis=1).astype(np.int64)
    for prefix, n in (("save_rate", t["on_target"]), ("overall_save_rate", t["shots"])):
        rate, low, high = _rate(n - t["goals"], n, confidence)
        t[prefix], t[f"{prefix}_low"], t[f"{prefix}_high"] = rate, low, high
    return t


def _finish(t: pd.DataFrame, keys: list[str], columns: Sequence[str]) -> pd.DataFrame:
    return t[[*keys, *columns]].reset_index(drop=True)


# --------------------------------------------------------------------------- rate tables


def save_table(df: pd.DataFrame, by: Keys = None) -> pd.DataFrame:
    """Save rates per group with all sides pooled (one row per group).

    Columns: ``*by``, then ``RATE_COLUMNS`` (shots, goals, saves, parried, post, wide, stopped,
    timeout, on_target, save_rate[_low/_high], overall_save_rate[_low/_high]).
    """
    work, keys, ikeys = _prepare(df, by, [], [])
    return _finish(_add_rates(_counts(work, ikeys)), keys, RATE_COLUMNS)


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
    work, keys, ikeys = _prepare(df, by, ["side"], needed)
    work["_side"] = _side_codes(work, centre_half_width)
    t = _counts(work, ikeys, ["_side"])
    t["side"] = pd.Series([SIDE_ORDER[int(i)] for i in t["_side"]], index=t.index, dtype=object)
    return _finish(_add_rates(t), [*keys, "side"], RATE_COLUMNS)


def _bin_table(df: pd.DataFrame, column: str, width: float, by: Keys, name: str
               ) -> pd.DataFrame:
    if not (isinstance(width, int | float) and width > 0 and math.isfinite(width)):
        raise ValueError(f"bin width must be a positive number, got {width!r}")
    work, keys, ikeys = _prepare(df, by, [name], [column])
    x = work[column].to_numpy(dtype=float)
    # Edges at multiples of width; rounding keeps a value on an edge (0.3 / 0.1) in its bin.
    with np.errstate(invalid="ignore"):
        work["_bin"] = np.floor(np.round(x / width, 9))
    t = _counts(work, ikeys, ["_bin"])
    k = t["_bin"].to_numpy(dtype=float)
    low, high = np.round(k * width, 9), np.round((k + 1) * width, 9)
    labels = [NO_SIDE if math.isnan(a) else f"[{a:g}, {b:g})"
              for a, b in zip(low, high, strict=True)]
    t[name] = pd.Series(labels, index=t.index, dtype=object)
    t[f"{name}_low"], t[f"{name}_high"], t[f"{name}_mid"] = low, high, (low + high) / 2.0
    first = [*keys, name, f"{name}_low", f"{name}_high", f"{name}_mid"]
    return _finish(_add_rates(t), first, RATE_COLUMNS)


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
    work, keys, ikeys = _prepare(df, by, ["outcome"], [])
    t = _counts(work, ikeys)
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
    return _finish(long, keys, ["outcome", "count", "shots", "share"])


# --------------------------------------------------------------------------- left vs right


def _check_test(test: str, alpha: float, adjust: str | None) -> None:
    if adjust not in ADJUSTMENTS:
        raise ValueError(f"adjust must be one of {ADJUSTMENTS}, got {adjust!r}")
    if test not in TESTS:
        raise ValueError(f"test must be one of {TESTS}, got {test!r}")
    if not 0.0 < alpha < 1.0:
        raise ValueError(f"alpha must be in (0, 1), got {alpha!r}")


def _per_side(work: pd.DataFrame, ikeys: list[str], centre_half_width: float | None
              ) -> pd.DataFrame:
    """One row per group; for each side: ``shots_<side>``, ``on_target_<side>``,
    ``goals_<side>`` (zeros where a side has no shots)."""
    work = work.copy()
    work["_side"] = _side_codes(work, centre_half_width)
    t = _add_rates(_counts(work, ikeys, ["_side"]))
    groups = _counts(work, ikeys)[ikeys]
    g, code = t["_g"].to_numpy(), t["_side"].to_numpy()
    for c in ("shots", "on_target", "goals"):
        table = np.zeros((len(groups), len(SIDE_ORDER)), dtype=np.int64)
        table[g, code] = t[c].to_numpy()
        for i, side in enumerate(SIDE_ORDER):
            groups[f"{c}_{side}"] = table[:, i]
    return groups


def _lr_test(t: pd.DataFrame, keeper: bool, alpha: float, test: str, adjust: str | None
             ) -> pd.DataFrame:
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


_TEST_COLUMNS = ("bias", "bias_low", "bias_high", "test", "p_value", "p_adjusted")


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
    _check_test(test, alpha, adjust)
    needed = ["crossing_y"] if centre_half_width is not None else ["side"]
    work, keys, ikeys = _prepare(df, by, ["side"], needed)
    t = _lr_test(_per_side(work, ikeys, centre_half_width), True, alpha, test, adjust)
    for side in (LEFT, RIGHT):
        n, g = t[f"on_target_{side}"], t[f"goals_{side}"]
        t[f"{side}_on_target"], t[f"{side}_goals"] = n, g
        rate, low, high = _rate(n - g, n, 1.0 - alpha)
        t[f"save_rate_{side}"], t[f"save_rate_{side}_low"], t[f"save_rate_{side}_high"] = (
            rate, low, high)
    rates = [f"save_rate_{s}{x}" for s in (LEFT, RIGHT) for x in ("", "_low", "_high")]
    columns = ["n", "left_on_target", "left_goals", "right_on_target", "right_goals", *rates,
               *_TEST_COLUMNS, "weak_side", "verdict"]
    return _finish(t, keys, columns)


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
    rate on target, as in :func:`side_bias`: ``n``, ``bias`` (score rate left - right),
    ``bias_low``, ``bias_high``, ``test``, ``p_value``, ``p_adjusted`` (Holm across groups
    unless ``adjust=None``),
    ``strong_side`` and ``verdict`` ("strong side: left|right|none": where it scores more).
    """
    _check_test(test, alpha, adjust)
    needed = ["shot_angle_deg", "crossing_y" if centre_half_width is not None else "side"]
    work, keys, ikeys = _prepare(df, by, ["side"], needed)
    t = _per_side(work, ikeys, centre_half_width)
    totals = _counts(work, ikeys)
    shots = totals[list(COUNT_COLUMNS.values())].sum(axis=1).to_numpy(dtype=float)
    t["shots"] = shots.astype(np.int64)
    with np.errstate(invalid="ignore", divide="ignore"):
        for side in SIDE_ORDER:
            t[f"share_{side}"] = t[f"shots_{side}"] / shots
        t["wide_rate"] = totals["wide"].to_numpy() / shots
        t["post_rate"] = totals["post"].to_numpy() / shots
    t["miss_rate"] = t["wide_rate"] + t["post_rate"]
    angle = work.groupby(ikeys, sort=False, dropna=False)["shot_angle_deg"]
    stats = pd.DataFrame({"angle_mean": angle.mean(), "angle_sd": angle.std(ddof=1)})
    t = t.merge(stats.reset_index(), on=ikeys, how="left", sort=False)
    for side in SIDES:
        rate, low, high = _rate(t[f"goals_{side}"], t[f"on_target_{side}"], 1.0 - alpha)
        t[f"score_rate_{side}"], t[f"score_rate_{side}_low"] = rate, low
        t[f"score_rate_{side}_high"] = high
    t = _lr_test(t, False, alpha, test, adjust)
    per_side = [f"{c}_{s}" for s in SIDES for c in ("on_target", "goals")]
    rates = [f"score_rate_{s}{x}" for s in SIDES for x in ("", "_low", "_high")]
    columns = ["shots", *(f"share_{s}" for s in SIDE_ORDER), "angle_mean", "angle_sd",
               "miss_rate", "wide_rate", "post_rate", *per_side, *rates, "n", *_TEST_COLUMNS,
               "strong_side", "verdict"]
    return _finish(t, keys, columns)


# --------------------------------------------------------------------------- verdicts


@dataclass(frozen=True)
class SideVerdict:
    """A keeper's left-vs-right verdict: one row of :func:`side_bias`, typed."""

    weak_side: str
    save_rate_left: float
    save_rate_left_low: float
    save_rate_left_high: float
    save_rate_right: float
    save_rate_right_low: float
    save_rate_right_high: float
    bias: float
    bias_low: float
    bias_high: float
    test: str
    p_value: float
    p_adjusted: float
    n: int

    @classmethod
    def from_row(cls, row: pd.Series | dict) -> SideVerdict:
        get = row.get if isinstance(row, dict) else row.__getitem__
        return cls(**{f: get(f) for f in cls.__dataclass_fields__})

    def text(self) -> str:
        """One line, e.g. ``weak side: left (save rate 61% [55, 67] vs 88% [84, 91] on the
        right; Fisher p=0.0003, n=412)``."""
        left = _rate_text(self.save_rate_left, self.save_rate_left_low, self.save_rate_left_high)
        right = _rate_text(
            self.save_rate_right, self.save_rate_right_low, self.save_rate_right_high
        )
        if self.weak_side == RIGHT:
            rates = f"save rate {right} vs {left} on the left"
        elif self.weak_side == LEFT:
            rates = f"save rate {left} vs {right} on the right"
        else:
            rates = f"save rate {left} on the left vs {right} on the right"
        p = f"{TEST_NAMES.get(self.test, self.test)} p{_p_text(self.p_value)}"
        if _differs(self.p_value, self.p_adjusted):
            p += f", Holm-adjusted p{_p_text(self.p_adjusted)}"
        return f"weak side: {self.weak_side} ({rates}; {p}, n={int(self.n)})"


def verdict_text(row: pd.Series | dict) -> str:
    """One-line human sentence for a row of :func:`side_bias`."""
    return SideVerdict.from_row(row).text()


def _pct(x: float) -> str:
    return "n/a" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.0f}"


def _rate_text(rate: float, low: float, high: float) -> str:
    if rate is None or math.isnan(rate):
        return "n/a"
    return f"{_pct(rate)}% [{_pct(low)}, {_pct(high)}]"


def _p_text(p: float) -> str:
    """``"=0.0003"``, ``"<0.0001"`` or ``"=n/a"``: the relation and the value."""
    if p is None or math.isnan(p):
        return "=n/a"
    return "<0.0001" if p < 1e-4 else f"={p:.2g}"


def _differs(a: float, b: float) -> bool:
    if a is None or b is None or math.isnan(a) or math.isnan(b):
        return False
    return not math.isclose(a, b, rel_tol=1e-9)
