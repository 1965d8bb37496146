"""Statistics helpers and analysis tables, checked against hand computations and known values."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from penaltyzoo.analysis import tables as analysis
from penaltyzoo.analysis.stats import (
    holm,
    mean_ci,
    median_iqr,
    newcombe_diff_interval,
    two_proportion_ztest,
    two_sided_fisher,
    wilson_interval,
)
from penaltyzoo.core import outcomes
from penaltyzoo.core.sides import side_of

try:  # tests/ may or may not become a package
    from tests.synthetic import empty_records, make_records
except ImportError:  # pragma: no cover
    from synthetic import empty_records, make_records

Z95 = 1.959963984540054


def frame(outcomes: list[str], ys: list[float], seed: int = 0) -> pd.DataFrame:
    """Schema-complete records with the given outcomes and crossing points (sides from y)."""
    df = make_records(len(outcomes), seed=seed)
    df["outcome"] = pd.array(outcomes, dtype="string")
    df["crossing_y"] = np.asarray(ys, dtype=float)
    df["side"] = pd.array([side_of(y, 1.0) for y in ys], dtype="string")
    return df


def lr_frame(left: tuple[int, int], right: tuple[int, int], centre: tuple[int, int] = (0, 0),
             **cols: str) -> pd.DataFrame:
    """Records with (on-target shots, goals) per side; non-goals are saves."""
    outcomes, ys = [], []
    for (n, goals), y in ((left, 3.0), (right, -3.0), (centre, 0.0)):
        outcomes += ["goal"] * goals + ["save"] * (n - goals)
        ys += [y] * n
    df = frame(outcomes, ys)
    for k, v in cols.items():
        df[k] = v
    return df


def holm_by_hand(pvalues) -> np.ndarray:
    """Holm's rule written out: k-th smallest p times (m - k), running maximum, cap at 1."""
    p = np.asarray(pvalues, dtype=float)
    out, running = np.empty(len(p)), 0.0
    for rank, i in enumerate(np.argsort(p)):
        running = max(running, min(1.0, (len(p) - rank) * p[i]))
        out[i] = running
    return out


# --------------------------------------------------------------------------- stats


def test_wilson_known_values():
    low, high = wilson_interval(8, 10)
    assert low == pytest.approx(0.4902, abs=5e-4)
    assert high == pytest.approx(0.9433, abs=5e-4)
    # Closed form at zero successes: upper bound z^2 / (n + z^2).
    low, high = wilson_interval(0, 10)
    assert low == 0.0
    assert high == pytest.approx(Z95**2 / (10 + Z95**2), rel=1e-9)
    low, high = wilson_interval(10, 10)
    assert high == 1.0 and low == pytest.approx(10 / (10 + Z95**2), rel=1e-9)


def test_wilson_vectorised_and_empty():
    s, n = np.array([8, 0, 3, 5]), np.array([10, 0, 3, 50])
    low, high = wilson_interval(s, n)
    for i in range(4):
        lo, hi = wilson_interval(int(s[i]), int(n[i]))
        if n[i] == 0:
            assert math.isnan(low[i]) and math.isnan(high[i]) and math.isnan(lo)
        else:
            assert (low[i], high[i]) == pytest.approx((lo, hi))
    # Wider at higher confidence.
    assert wilson_interval(8, 10, 0.99)[0] < wilson_interval(8, 10, 0.95)[0]


def test_newcombe_known_values():
    # Newcombe (1998), Statistics in Medicine 17:873, Table II, method 10.
    assert newcombe_diff_interval(56, 70, 48, 80) == pytest.approx((0.0524, 0.3339), abs=1e-4)
    assert newcombe_diff_interval(9, 10, 3, 10) == pytest.approx((0.1705, 0.8090), abs=1e-4)
    assert all(math.isnan(v) for v in newcombe_diff_interval(1, 0, 3, 10))


def test_fisher_and_ztest_known_values():
    # Fisher's tea-tasting table [[3, 1], [1, 3]]: two-sided p = 34/70.
    assert two_sided_fisher(3, 4, 1, 4) == pytest.approx(34 / 70, rel=1e-9)
    assert math.isnan(two_sided_fisher(0, 0, 1, 4))
    # Pooled z for 30/100 vs 50/100: z = -0.2 / sqrt(0.4 * 0.6 * 0.02).
    z = 0.2 / math.sqrt(0.4 * 0.6 * 0.02)
    assert two_proportion_ztest(30, 100, 50, 100) == pytest.approx(math.erfc(z / math.sqrt(2)))
    assert two_proportion_ztest(5, 5, 7, 7) == 1.0


def test_holm_known_example():
    adjusted = holm([0.01, 0.04, 0.03, 0.005])
    # Sorted 0.005, 0.01, 0.03, 0.04 times 4, 3, 2, 1 = 0.02, 0.03, 0.06, 0.04 -> monotone 0.06.
    np.testing.assert_allclose(adjusted, [0.03, 0.06, 0.06, 0.02])
    np.testing.assert_allclose(holm([0.5, 0.6]), [1.0, 1.0])  # capped at 1
    out = holm([0.02, float("nan"), 0.04])  # NaN is not a test
    assert math.isnan(out[1])
    np.testing.assert_allclose(out[[0, 2]], [0.04, 0.04])
    assert holm([0.3])[0] == 0.3


def test_mean_ci_and_median_iqr():
    mean, low, high = mean_ci([1, 2, 3, 4, 5])
    half = 2.7764451051977987 * math.sqrt(2.5) / math.sqrt(5)  # t(0.975, 4) * s / sqrt(n)
    assert (mean, low, high) == pytest.approx((3.0, 3.0 - half, 3.0 + half))
    assert math.isnan(mean_ci([4.0])[1])
    assert median_iqr([1, 2, 3, 4, 5, 6, 7, 8, float("nan")]) == pytest.approx((4.5, 2.75, 6.25))


# --------------------------------------------------------------------------- tables


def test_side_table_matches_direct_counts():
    df = make_records(500, {"left": 0.6, "centre": 0.7, "right": 0.9}, seed=3, miss_rate=0.1,
                      none_rate=0.03)
    t = analysis.side_table(df).set_index("side")
    assert list(t.index) == ["left", "centre", "right", "none"]
    for side, row in t.iterrows():
        part = df[df["side"] == side]
        on_target = part[~part["outcome"].isin(["wide", "post"])]
        assert row["shots"] == len(part)
        assert row["goals"] == (part["outcome"] == "goal").sum()
        assert row["on_target"] == len(on_target)
        kept = (on_target["outcome"] != "goal").sum()
        assert row["save_rate"] == pytest.approx(kept / len(on_target))
        lo, hi = wilson_interval(kept, len(on_target))
        assert (row["save_rate_low"], row["save_rate_high"]) == pytest.approx((lo, hi))
        assert row["overall_save_rate"] == pytest.approx((part["outcome"] != "goal").mean())
    assert t["shots"].sum() == len(df)


def test_misses_do_not_change_the_on_target_save_rate():
    base = make_records(400, {"left": 0.6, "centre": 0.8, "right": 0.9}, seed=5)
    misses = make_records(150, 0.5, seed=6, miss_rate=1.0)
    assert set(misses["outcome"]) <= {"wide", "post"}
    both = pd.concat([base, misses], ignore_index=True)
    before = analysis.side_table(base).set_index("side")
    after = analysis.side_table(both).set_index("side")
    for side in ("left", "right"):
        assert after.loc[side, "save_rate"] == before.loc[side, "save_rate"]
        assert after.loc[side, "on_target"] == before.loc[side, "on_target"]
        # The overall (RoboCup) rate does count the misses for the keeper.
        shots = both[both["side"] == side]
        assert after.loc[side, "overall_save_rate"] == pytest.approx(
            (shots["outcome"] != "goal").mean())
        assert after.loc[side, "overall_save_rate"] > before.loc[side, "overall_save_rate"]
    pooled_before = analysis.save_table(base)["save_rate"].iloc[0]
    assert analysis.save_table(both)["save_rate"].iloc[0] == pooled_before
    assert analysis.side_bias(both)["p_value"].iloc[0] == analysis.side_bias(base)["p_value"][0]


def test_on_target_constant():
    assert outcomes.ON_TARGET == {"goal", "save", "parried", "stopped", "timeout"}
    assert outcomes.ON_TARGET | outcomes.MISSES == set(outcomes.OUTCOMES)


def test_side_recomputed_from_crossing_y():
    df = make_records(300, 0.8, seed=7, miss_rate=0.05, none_rate=0.02)
    t = analysis.side_table(df, centre_half_width=2.5).set_index("side")
    expected = pd.Series([side_of(y, 2.5) for y in df["crossing_y"]]).value_counts()
    for side, n in expected.items():
        assert t.loc[side, "shots"] == n
    # A wider centre takes shots from both sides.
    default = analysis.side_table(df).set_index("side")
    assert t.loc["centre", "shots"] > default.loc["centre", "shots"]


def test_band_table_edges():
    df = frame(["goal", "save", "goal", "save", "save", "save", "wide"],
               [0.0, 0.999, 1.0, -0.5, -1.0, float("nan"), 8.0])
    t = analysis.band_table(df, band_width=1.0).set_index("band")
    assert list(t.index) == ["[-1, 0)", "[0, 1)", "[1, 2)", "[8, 9)", "none"]
    assert t.loc["[-1, 0)", "shots"] == 2 and t.loc["[0, 1)", "shots"] == 2
    assert t.loc["[1, 2)", "goals"] == 1 and t.loc["none", "shots"] == 1
    assert t.loc["[0, 1)", "save_rate"] == 0.5
    assert math.isnan(t.loc["[8, 9)", "save_rate"])  # only a miss: nothing on target
    fine = analysis.band_table(frame(["save"], [0.3]), band_width=0.1)
    assert fine["band"].tolist() == ["[0.3, 0.4)"]
    with pytest.raises(ValueError):
        analysis.band_table(df, band_width=0)


def test_angle_table_counts():
    df = make_records(400, 0.7, seed=8)
    t = analysis.angle_table(df, bin_deg=10)
    k = np.floor(df["shot_angle_deg"].to_numpy() / 10)
    counts = pd.Series(k).value_counts()
    for _, row in t.iterrows():
        assert row["shots"] == counts[row["angle_bin_low"] / 10]
    assert t["angle_bin_low"].is_monotonic_increasing
    assert (t["angle_bin_high"] - t["angle_bin_low"]).eq(10).all()


def test_outcome_table_shares():
    df = pd.concat([make_records(100, 0.7, seed=1, miss_rate=0.2, phase="a"),
                    make_records(50, 0.7, seed=2, phase="b")], ignore_index=True)
    t = analysis.outcome_table(df, by="phase")
    assert len(t) == 2 * len(outcomes.OUTCOMES)
    for phase, part in t.groupby("phase"):
        assert part["share"].sum() == pytest.approx(1.0)
        direct = df.loc[df["phase"] == phase, "outcome"].value_counts()
        for _, row in part.iterrows():
            assert row["count"] == direct.get(row["outcome"], 0)


# --------------------------------------------------------------------------- side bias


def test_side_bias_hand_example():
    df = lr_frame(left=(20, 10), right=(20, 2), centre=(30, 30))
    row = analysis.side_bias(df).iloc[0]
    assert row["n"] == 40
    assert row["save_rate_left"] == 0.5 and row["save_rate_right"] == 0.9
    assert row["bias"] == pytest.approx(-0.4)
    assert row["p_value"] == pytest.approx(two_sided_fisher(10, 20, 18, 20))
    assert row["p_value"] < 0.05 and row["verdict"] == "weak side: left"
    lo, hi = newcombe_diff_interval(10, 20, 18, 20)
    assert (row["bias_low"], row["bias_high"]) == pytest.approx((lo, hi))
    z = analysis.side_bias(df, test="ztest").iloc[0]
    assert z["p_value"] == pytest.approx(two_proportion_ztest(10, 20, 18, 20))
    mirrored = analysis.side_bias(lr_frame(left=(20, 2), right=(20, 10))).iloc[0]
    assert mirrored["verdict"] == "weak side: right"


def test_side_bias_groups_holm_and_order():
    df = pd.concat([lr_frame((30, 12), (30, 3), phase="warmup"),
                    lr_frame((30, 5), (30, 5), phase="b"),
                    lr_frame((30, 3), (30, 14), phase="a")], ignore_index=True)
    t = analysis.side_bias(df, by="phase")
    assert t["phase"].tolist() == ["warmup", "b", "a"]  # first appearance, not sorted
    np.testing.assert_allclose(t["p_adjusted"], holm_by_hand(t["p_value"]))
    raw = analysis.side_bias(df, by="phase", adjust=None)
    np.testing.assert_allclose(raw["p_adjusted"], raw["p_value"])
    assert t.loc[t["phase"] == "b", "verdict"].item() == "weak side: none"


def test_side_bias_missing_side_and_empty():
    only_left = lr_frame(left=(25, 5), right=(0, 0))
    row = analysis.side_bias(only_left).iloc[0]
    assert row["right_on_target"] == 0 and math.isnan(row["p_value"])
    assert row["verdict"] == "weak side: none"
    assert analysis.verdict_text(row).startswith("weak side: none")


def test_verdict_text_format():
    row = {"weak_side": "left", "save_rate_left": 0.61, "save_rate_left_low": 0.55,
           "save_rate_left_high": 0.67, "save_rate_right": 0.88, "save_rate_right_low": 0.84,
           "save_rate_right_high": 0.91, "bias": -0.27, "bias_low": -0.34, "bias_high": -0.2,
           "test": "fisher", "p_value": 0.0003, "p_adjusted": 0.0003, "n": 412}
    assert analysis.verdict_text(row) == (
        "weak side: left (save rate 61% [55, 67] vs 88% [84, 91] on the right; "
        "Fisher p=0.0003, n=412)")
    row = {**row, "weak_side": "right", "save_rate_left": 0.88, "save_rate_left_low": 0.84,
           "save_rate_left_high": 0.91, "save_rate_right": 0.61, "save_rate_right_low": 0.55,
           "save_rate_right_high": 0.67, "p_adjusted": 0.0009}
    text = analysis.verdict_text(row)
    assert text.startswith("weak side: right (save rate 61% [55, 67] vs 88% [84, 91] on the left")
    assert "Holm-adjusted p=0.0009" in text


REPLICATES, TRIALS, ALPHA = 400, 300, 0.05


def replicated(save_prob: dict | float, seed: int) -> pd.DataFrame:
    """REPLICATES independent reports of TRIALS trials each, in one frame (one draw stream)."""
    df = make_records(REPLICATES * TRIALS, save_prob, seed=seed)
    df["replicate"] = df["trial"] // TRIALS
    return df


def test_calibration_balanced_keeper_rarely_called_biased():
    df = replicated(0.8, seed=11)
    # Each replicate is its own report, so no correction across them.
    t = analysis.side_bias(df, by="replicate", alpha=ALPHA, adjust=None)
    assert len(t) == REPLICATES
    bound = ALPHA + 3 * math.sqrt(ALPHA * (1 - ALPHA) / REPLICATES)
    assert (t["verdict"] != "weak side: none").mean() <= bound
    z = analysis.side_bias(df, by="replicate", alpha=ALPHA, test="ztest", adjust=None)
    assert (z["verdict"] != "weak side: none").mean() <= bound
    # The grouped call says what separate single-run calls say.
    for r in range(5):
        single = analysis.side_bias(df[df["replicate"] == r], alpha=ALPHA).iloc[0]
        assert single["verdict"] == t.loc[r, "verdict"]
        assert single["p_adjusted"] == pytest.approx(t.loc[r, "p_value"])


@pytest.mark.parametrize(("probs", "weak"), [
    ({"left": 0.6, "centre": 0.75, "right": 0.9}, "left"),
    ({"left": 0.9, "centre": 0.75, "right": 0.6}, "right"),
])
def test_power_real_weak_side_is_found(probs, weak):
    df = replicated(probs, seed=12 if weak == "left" else 13)
    t = analysis.side_bias(df, by="replicate", alpha=ALPHA, adjust=None)
    assert (t["verdict"] == f"weak side: {weak}").mean() >= 0.90
    assert (t["weak_side"] == ("right" if weak == "left" else "left")).sum() == 0


# --------------------------------------------------------------------------- kickers


def test_kicker_table():
    corner = make_records(600, {"left": 0.5, "centre": 0.9, "right": 0.9}, seed=21,
                          shots={"left": 0.8, "centre": 0.1, "right": 0.1}, kicker="corner",
                          miss_rate=0.1)
    spread = make_records(300, 0.8, seed=22, kicker="spread")
    t = analysis.kicker_table(pd.concat([corner, spread], ignore_index=True))
    assert t["kicker"].tolist() == ["corner", "spread"]
    shares = t[["share_left", "share_centre", "share_right", "share_none"]].sum(axis=1)
    np.testing.assert_allclose(shares, 1.0)
    c = t.set_index("kicker").loc["corner"]
    assert c["share_left"] == pytest.approx((corner["side"] == "left").mean())
    assert c["miss_rate"] == pytest.approx(corner["outcome"].isin(["wide", "post"]).mean())
    assert c["angle_mean"] == pytest.approx(corner["shot_angle_deg"].mean())
    assert c["angle_sd"] == pytest.approx(corner["shot_angle_deg"].std(ddof=1))
    left = corner[(corner["side"] == "left") & ~corner["outcome"].isin(["wide", "post"])]
    assert c["score_rate_left"] == pytest.approx((left["outcome"] == "goal").mean())
    assert c["verdict"] == "strong side: left"
    np.testing.assert_allclose(t["p_adjusted"], holm_by_hand(t["p_value"]))


# --------------------------------------------------------------------------- robustness


TABLES = {
    "side_table": (analysis.side_table, {"side", "save_rate", "save_rate_low", "on_target"}),
    "band_table": (analysis.band_table, {"band", "save_rate_high", "shots"}),
    "angle_table": (analysis.angle_table, {"angle_bin", "save_rate"}),
    "outcome_table": (analysis.outcome_table, {"outcome", "count", "share"}),
    "side_bias": (analysis.side_bias, {"bias", "p_value", "p_adjusted", "verdict"}),
    "kicker_table": (analysis.kicker_table, {"kicker", "share_left", "verdict"}),
    "save_table": (analysis.save_table, {"save_rate", "overall_save_rate"}),
}


@pytest.mark.parametrize("name", list(TABLES))
def test_empty_records_give_empty_tables(name):
    func, columns = TABLES[name]
    out = func(empty_records())
    assert len(out) == 0 and columns <= set(out.columns)
    grouped = func(empty_records(), by=["run", "phase"])
    assert len(grouped) == 0 and {"run", "phase"} <= set(grouped.columns)


def test_bad_input_is_named():
    df = make_records(10, seed=1)
    df.loc[0, "outcome"] = "offside"
    with pytest.raises(ValueError, match="offside"):
        analysis.side_table(df)
    with pytest.raises(KeyError, match="crossing_y"):
        analysis.band_table(make_records(5).drop(columns="crossing_y"))
    with pytest.raises(ValueError, match="test"):
        analysis.side_bias(make_records(5), test="chi2")
