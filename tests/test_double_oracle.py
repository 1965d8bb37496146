"""The double oracle (league.equilibrium.double_oracle) on games whose value is known by
construction, and exact_solution's fresh judgement on a small batched game.

* A random matrix game with exact best responses: the loop ends at the full game's value (an
  LP over the whole matrix), and at every iteration the two best responses bracket it.
* A game whose keeper best response is planted: one row is the best reply to every kicker
  mixture, so the loop must find it and end with it as the keeper's whole mixture.
* ``contested`` with a one-cycle run-up (49 sequences): the fresh bounds bracket the
  restricted value, NashConv is their difference, and the intervals are those of the counts.
"""

from __future__ import annotations

import numpy as np
import pytest

from penaltyzoo.analysis.gametheory import solve_zero_sum
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.double_oracle import double_oracle
from penaltyzoo.league.equilibrium.exact_game import ExactGame
from penaltyzoo.league.equilibrium.exact_solution import gains_of, solve_exact


def _matrix_oracles(a: np.ndarray):
    def payoff(rows, cols):
        return a[np.ix_(list(rows), list(cols))]

    def keeper_oracle(cols, y):
        values = a[:, list(cols)] @ y
        return int(values.argmax()), float(values.max())

    def kicker_oracle(rows, x):
        values = x @ a[list(rows)]
        return int(values.argmin()), float(values.min())

    return payoff, keeper_oracle, kicker_oracle


@pytest.mark.parametrize("seed", [0, 1, 2])
def test_it_reaches_the_full_games_value(seed):
    a = np.random.default_rng(seed).random((40, 30))
    _, _, value = solve_zero_sum(a)
    result = double_oracle(*_matrix_oracles(a), [0], [0], iterations=100, tol=1e-9)
    assert result.value == pytest.approx(value, abs=1e-7)
    low, up = result.bounds
    assert low == pytest.approx(value, abs=1e-7) and up == pytest.approx(value, abs=1e-7)
    for _, _, _, lo, hi in result.history:
        assert lo <= value + 1e-9 <= hi + 2e-9
    assert len(result.keepers) < 40 or len(result.kickers) < 30    # it did not need it all


def test_it_finds_a_planted_best_response():
    rng = np.random.default_rng(5)
    a = rng.uniform(0.2, 0.5, (25, 12))
    a[17] = a.max(axis=0) + 0.05                      # row 17 beats every row, column by column
    result = double_oracle(*_matrix_oracles(a), [0, 1], [0], iterations=50, tol=1e-9)
    assert 17 in result.keepers
    assert result.x[result.keepers.index(17)] == pytest.approx(1.0)
    assert result.value == pytest.approx(a[17].min())


def test_bad_input_is_named():
    with pytest.raises(ValueError, match="need iterations >= 1"):
        double_oracle(*_matrix_oracles(np.eye(2)), [], [0])


def test_gains_are_the_counts_differences():
    counts = {"keeper_best_response": (20_000, 8_400), "kicker_best_response": (20_000, 7_800),
              "mixture_value": (20_000, 8_100)}
    g = gains_of(counts)
    assert g["nash_conv"][0] == pytest.approx(0.42 - 0.39)
    assert g["keeper_gain"][0] == pytest.approx(0.42 - 0.405)
    for name, (value, lo, hi) in g.items():
        assert lo < value < hi and hi - lo < 0.02, name      # within +-1 point at 20,000


def test_contested_solution_is_judged_on_fresh_trials():
    game = ExactGame({**scenario_env("contested"), "run_up_cycles": 1}, chunk=4096)
    sol = solve_exact(game, [[6, 6]], [8, 12], iterations=4, cell_trials=300, fresh=2000,
                      kicker_trials=300, seed=1, start=8, final=4)
    up = sol.counts["keeper_best_response"][1] / 2000
    low = sol.counts["kicker_best_response"][1] / 2000
    assert sol.gains["nash_conv"][0] == pytest.approx(up - low)
    half = 3 * np.sqrt(0.25 / 2000)
    assert low - half <= sol.oracle.value <= up + half
    assert all(len(k) == 2 for k in sol.oracle.keepers)
