"""NashConv and the measurement helpers of penaltyzoo.analysis.equilibrium, on games whose
answers are known."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from penaltyzoo.analysis.equilibrium import (
    binomial_bootstrap,
    gains,
    half_widths,
    nash_conv,
    trials_for_half_width,
)
from penaltyzoo.analysis.gametheory import solve_zero_sum

# a 2 x 2 save-rate game without a saddle point: the keeper's Nash mixture is
# x1 = (d - c) / (a - b - c + d) = 2/9, the kicker's y1 = (d - b) / (a - b - c + d) = 4/9, and
# the value (ad - bc) / (a - b - c + d) = 0.46 / 0.9
GAME = np.array([[0.9, 0.2], [0.4, 0.6]])
X, Y, VALUE = np.array([2 / 9, 7 / 9]), np.array([4 / 9, 5 / 9]), 0.46 / 0.9


def test_the_exact_nash_mixtures_have_nash_conv_zero():
    assert nash_conv(GAME, X, Y) == pytest.approx(0.0, abs=1e-12)
    assert gains(GAME, X, Y) == pytest.approx((0.0, 0.0), abs=1e-12)
    x, y, value = solve_zero_sum(GAME)
    assert value == pytest.approx(VALUE)
    assert nash_conv(GAME, x, y) == pytest.approx(0.0, abs=1e-7)


@pytest.mark.parametrize("size", [3, 6, 11])
def test_the_lp_solution_of_any_game_has_nash_conv_zero(size):
    A = np.random.default_rng(size).random((size, size + 2))
    x, y, _ = solve_zero_sum(A)
    assert nash_conv(A, x, y) == pytest.approx(0.0, abs=1e-7)


def test_a_pure_strategy_has_the_gap_it_should():
    # the keeper plays row 0 for sure against the Nash kicker: the kicker answers with column 1
    # (0.2), so it gains x A y - 0.2; the keeper gains nothing, being already a best response to
    # y (every row earns the value against y)
    keeper_pure = np.array([1.0, 0.0])
    played = float(keeper_pure @ GAME @ Y)
    keeper_gain, kicker_gain = gains(GAME, keeper_pure, Y)
    assert played == pytest.approx(VALUE)
    assert keeper_gain == pytest.approx(0.0, abs=1e-12)
    assert kicker_gain == pytest.approx(VALUE - 0.2)
    assert nash_conv(GAME, keeper_pure, Y) == pytest.approx(VALUE - 0.2)
    # both pure: (row 0, column 0) is 0.9; the kicker moves to column 1 (0.2), the keeper is
    # already at its best against column 0
    both = nash_conv(GAME, keeper_pure, np.array([1.0, 0.0]))
    assert both == pytest.approx(0.9 - 0.2)


def test_matching_pennies_is_the_textbook_case():
    A = np.eye(2)
    assert nash_conv(A, [0.5, 0.5], [0.5, 0.5]) == pytest.approx(0.0)
    assert nash_conv(A, [1.0, 0.0], [1.0, 0.0]) == pytest.approx(1.0)


def test_labelled_mixtures_are_matched_by_label():
    A = pd.DataFrame(GAME, index=["k1", "k2"], columns=["c1", "c2"])
    x = pd.Series([7 / 9, 2 / 9], index=["k2", "k1"])
    y = pd.Series([5 / 9, 4 / 9], index=["c2", "c1"])
    assert nash_conv(A, x, y) == pytest.approx(0.0, abs=1e-12)


def test_bad_mixtures_are_refused():
    with pytest.raises(ValueError, match="probability vector"):
        nash_conv(GAME, [0.7, 0.7], Y)
    with pytest.raises(ValueError, match="do not fit"):
        nash_conv(GAME, [1.0], Y)


@pytest.mark.parametrize("saves, n", [(150, 300), (30, 300), (0, 300), (297, 300)])
def test_trials_for_a_half_width_reach_it(saves, n):
    need = int(trials_for_half_width(np.array([saves]), np.array([n]), 0.015)[0])
    assert need >= n
    # the same rate over the trials asked for is inside the half-width
    rate = saves / n
    assert half_widths(np.array([round(rate * need)]), np.array([need]))[0] <= 0.0151
    # rates near 0 and 1 ask for fewer than rates near a half
    assert need <= trials_for_half_width(np.array([n // 2]), np.array([n]), 0.015)[0]


def test_the_binomial_bootstrap_is_seeded_and_covers_the_truth():
    rng_a, rng_b = np.random.default_rng(1), np.random.default_rng(1)
    saves, n = np.array([300, 700]), np.array([1000, 1000])
    a = binomial_bootstrap(saves, n, lambda r: float(r.mean()), 400, rng_a)
    b = binomial_bootstrap(saves, n, lambda r: float(r.mean()), 400, rng_b)
    assert np.array_equal(a, b) and a.shape == (400,)
    lo, hi = np.percentile(a, [2.5, 97.5])
    assert lo < 0.5 < hi and hi - lo < 0.05
    with pytest.raises(ValueError, match="0 <= saves <= n"):
        binomial_bootstrap(np.array([5]), np.array([3]), float, 10, rng_a)
