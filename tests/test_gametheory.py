"""Payoff matrices, Nash equilibria of known games, exploitability and Bradley-Terry ratings."""

from __future__ import annotations

import math

import numpy as np
import pandas as pd
import pytest

from penaltyzoo.analysis.gametheory import (
    best_response_gain,
    bradley_terry,
    exploitability,
    payoff_matrix,
    solve_zero_sum,
)

try:  # tests/ may or may not become a package
    from tests.synthetic import make_records
except ImportError:  # pragma: no cover
    from synthetic import make_records

RPS = np.array([[0, -1, 1], [1, 0, -1], [-1, 1, 0]], dtype=float)


def assert_equilibrium(A: np.ndarray, x: np.ndarray, y: np.ndarray, value: float) -> None:
    """Nash conditions, checked from first principles: neither side can improve."""
    A = np.asarray(A, dtype=float)
    assert np.all(np.asarray(x) >= -1e-9) and np.sum(x) == pytest.approx(1.0)
    assert np.all(np.asarray(y) >= -1e-9) and np.sum(y) == pytest.approx(1.0)
    assert (np.asarray(x) @ A).min() == pytest.approx(value, abs=1e-7)  # kicker can't push it
    assert (A @ np.asarray(y)).max() == pytest.approx(value, abs=1e-7)  # keeper can't lift it


def test_payoff_matrix_counts_and_rates():
    pairs = {("k1", "s1"): 0.9, ("k1", "s2"): 0.5, ("k2", "s1"): 0.7}
    frames = [make_records(120, p, seed=i, keeper=kp, kicker=kc, miss_rate=0.1)
              for i, ((kp, kc), p) in enumerate(pairs.items())]
    df = pd.concat(frames, ignore_index=True)
    pm = payoff_matrix(df)
    assert list(pm.rate.index) == ["k1", "k2"] and list(pm.rate.columns) == ["s1", "s2"]
    for (kp, kc), _ in pairs.items():
        part = df[(df["keeper"] == kp) & (df["kicker"] == kc)]
        assert pm.n.loc[kp, kc] == len(part)
        # All shots count: a miss is a non-goal, so it counts for the keeper here.
        assert pm.rate.loc[kp, kc] == pytest.approx((part["outcome"] != "goal").mean())
        assert pm.saves.loc[kp, kc] == (part["outcome"] != "goal").sum()
    assert pm.n.loc["k2", "s2"] == 0 and math.isnan(pm.rate.loc["k2", "s2"])


@pytest.mark.parametrize("shift", [0.0, 0.5, 3.0])
def test_rock_paper_scissors(shift):
    x, y, v = solve_zero_sum(RPS + shift)
    np.testing.assert_allclose(x, [1 / 3] * 3, atol=1e-7)
    np.testing.assert_allclose(y, [1 / 3] * 3, atol=1e-7)
    assert v == pytest.approx(shift, abs=1e-9)
    assert_equilibrium(RPS + shift, x, y, v)


def test_matching_pennies_and_a_skewed_2x2():
    x, y, v = solve_zero_sum([[1.0, 0.0], [0.0, 1.0]])
    np.testing.assert_allclose(x, [0.5, 0.5], atol=1e-7)
    np.testing.assert_allclose(y, [0.5, 0.5], atol=1e-7)
    assert v == pytest.approx(0.5)
    # Fully mixed 2x2 [[a, b], [c, d]]: x1 = (d - c) / (a - b - c + d), value (ad - bc) / same.
    a, b, c, d = 0.9, 0.3, 0.4, 0.8
    x, y, v = solve_zero_sum([[a, b], [c, d]])
    den = a - b - c + d
    assert x[0] == pytest.approx((d - c) / den, abs=1e-7)
    assert y[0] == pytest.approx((d - b) / den, abs=1e-7)
    assert v == pytest.approx((a * d - b * c) / den, abs=1e-7)


def test_pure_saddle_point():
    A = np.array([[0.7, 0.6, 0.9], [0.5, 0.4, 0.8]])  # row 0 dominates; column 1 is best vs it
    x, y, v = solve_zero_sum(A)
    np.testing.assert_allclose(x, [1.0, 0.0], atol=1e-7)
    np.testing.assert_allclose(y, [0.0, 1.0, 0.0], atol=1e-7)
    assert v == pytest.approx(0.6)


def test_random_games_satisfy_the_equilibrium_conditions():
    rng = np.random.default_rng(4)
    for shape in [(3, 5), (6, 2), (4, 4)]:
        A = rng.random(shape)
        x, y, v = solve_zero_sum(A)
        assert_equilibrium(A, x, y, v)
        assert exploitability(A, x, y) == pytest.approx((0.0, 0.0), abs=1e-7)


def test_dataframe_in_labelled_series_out():
    A = pd.DataFrame([[1.0, 0.0], [0.0, 1.0]], index=["a", "b"], columns=["p", "q"])
    x, y, _ = solve_zero_sum(A)
    assert list(x.index) == ["a", "b"] and list(y.index) == ["p", "q"]
    assert best_response_gain(A, i_row="b") == pytest.approx(0.5)
    assert best_response_gain(A, j_col="q") == pytest.approx(0.5)
    with pytest.raises(ValueError):
        solve_zero_sum(pd.DataFrame([[0.5, np.nan]]))


def test_exploitability_of_pure_strategies():
    # Always rock: paper beats it by 1 below the value 0; a uniform kicker is unexploitable.
    assert exploitability(RPS, [1, 0, 0], [1 / 3] * 3) == pytest.approx((1.0, 0.0), abs=1e-9)
    assert exploitability(RPS, [1 / 3] * 3, [0, 0, 1]) == pytest.approx((0.0, 1.0), abs=1e-9)
    A = np.array([[0.9, 0.5], [0.6, 0.7]])
    x, y, v = solve_zero_sum(A)
    for i in range(2):
        assert best_response_gain(A, i_row=i) == pytest.approx(v - A[i].min())
        assert best_response_gain(A, i_row=i) == pytest.approx(
            exploitability(A, np.eye(2)[i], y)[0])
    for j in range(2):
        assert best_response_gain(A, j_col=j) == pytest.approx(A[:, j].max() - v)
    with pytest.raises(ValueError):
        best_response_gain(A)
    with pytest.raises(ValueError):
        exploitability(A, [0.7, 0.7], y)


def test_bradley_terry_single_pair_closed_form():
    keeper, kicker = bradley_terry([[7]], [[10]])
    # With 0.5 pseudo-wins each way: P = 7.5 / 11 = 1 / (1 + 10^((K - R) / 400)).
    assert keeper[0] - kicker[0] == pytest.approx(400 * math.log10(7.5 / 3.5), rel=1e-6)
    assert (keeper[0] + kicker[0]) / 2 == pytest.approx(1500.0)
    keeper, kicker = bradley_terry([[10]], [[10]])  # all saves: finite thanks to the prior
    assert math.isfinite(keeper[0]) and keeper[0] - kicker[0] == pytest.approx(
        400 * math.log10(10.5 / 0.5), rel=1e-6)


def test_bradley_terry_recovers_known_ratings():
    rng = np.random.default_rng(9)
    true_keep, true_kick = rng.normal(1500, 150, 4), rng.normal(1500, 150, 5)
    p = 1 / (1 + 10 ** ((true_kick[None, :] - true_keep[:, None]) / 400))
    games = np.full((4, 5), 5000)
    wins = rng.binomial(games, p)
    keep, kick = bradley_terry(wins, games)
    fitted = keep[:, None] - kick[None, :]
    np.testing.assert_allclose(fitted, true_keep[:, None] - true_kick[None, :], atol=15)
    assert np.mean(np.r_[keep, kick]) == pytest.approx(1500.0)


def test_bradley_terry_score_equations_and_missing_players():
    wins = np.array([[8, 3, 0], [2, 0, 0]], dtype=float)
    games = np.array([[10, 10, 0], [10, 0, 0]], dtype=float)
    keep, kick = bradley_terry(wins, games)
    assert math.isnan(kick[2])  # never played
    # At the maximum likelihood each player's expected wins equal its (prior-padded) wins.
    played = games > 0
    p = 1 / (1 + 10 ** ((kick[None, :2] - keep[:, None]) / 400))
    n_eff = np.where(played[:, :2], games[:, :2] + 1.0, 0.0)
    w_eff = np.where(played[:, :2], wins[:, :2] + 0.5, 0.0)
    np.testing.assert_allclose((n_eff * p).sum(axis=1), w_eff.sum(axis=1), rtol=1e-6)
    np.testing.assert_allclose((n_eff * p).sum(axis=0), w_eff.sum(axis=0), rtol=1e-6)
