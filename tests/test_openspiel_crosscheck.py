"""The package's matrix-game solutions checked against OpenSpiel's (issue 24).

Each shipped game measurement (``penaltyzoo/data/game_values/*.json``: the contested grid and
the watching grids that ``penaltyzoo game-value`` wrote) is solved twice: by
:func:`penaltyzoo.analysis.gametheory.solve_zero_sum` (scipy's LP) and by OpenSpiel's
``lp_solver.solve_zero_sum_matrix_game`` on ``pyspiel.create_matrix_game`` of the same
save-rate matrix.  Values and both mixtures agree to
1e-6, and so do the value and mixtures the measurement saved when it was made.
"""

from __future__ import annotations

import json
from pathlib import Path

import numpy as np
import pytest

from penaltyzoo.analysis.gametheory import solve_zero_sum

pyspiel = pytest.importorskip("pyspiel")
lp_solver = pytest.importorskip("open_spiel.python.algorithms.lp_solver")

DOCS = Path(__file__).resolve().parents[1] / "penaltyzoo" / "data" / "game_values"
GAMES = [(path.name, name) for path in sorted(DOCS.glob("*.json"))
         for name in json.loads(path.read_text(encoding="utf-8")).get("games", {})]
TOL = 1e-6


def _measured(file: str, name: str) -> dict:
    return json.loads((DOCS / file).read_text(encoding="utf-8"))["games"][name]


def _openspiel(a: np.ndarray) -> tuple[np.ndarray, np.ndarray, float]:
    game = pyspiel.create_matrix_game(a.tolist(), (-a).tolist())
    x, y, value, minus_value = lp_solver.solve_zero_sum_matrix_game(game)
    assert value == pytest.approx(-minus_value, abs=TOL)
    return np.asarray(x, dtype=float).ravel(), np.asarray(y, dtype=float).ravel(), float(value)


def test_every_shipped_game_is_checked():
    assert {name for _, name in GAMES} >= {"contested"}


@pytest.mark.parametrize("file,name", GAMES)
def test_openspiel_gives_the_packages_value_and_mixtures(file, name):
    g = _measured(file, name)
    a = np.asarray(g["saves"], dtype=float) / np.asarray(g["n"], dtype=float)
    x, y, value = solve_zero_sum(a)
    ox, oy, ovalue = _openspiel(a)
    assert value == pytest.approx(ovalue, abs=TOL)
    np.testing.assert_allclose(np.asarray(x), ox, atol=TOL)
    np.testing.assert_allclose(np.asarray(y), oy, atol=TOL)
    # each side's mixture guarantees the value against every pure reply of the other
    assert float((ox @ a).min()) == pytest.approx(value, abs=TOL)
    assert float((a @ oy).max()) == pytest.approx(value, abs=TOL)
    # and the measurement saved the same solution when it was made
    assert g["value"] == pytest.approx(ovalue, abs=TOL)
    saved_x = np.array([g["keeper_mix"].get(k, 0.0) for k in g["keepers"]])
    saved_y = np.array([g["kicker_mix"].get(k, 0.0) for k in g["kickers"]])
    np.testing.assert_allclose(saved_x, ox, atol=TOL)
    np.testing.assert_allclose(saved_y, oy, atol=TOL)


def test_the_check_fails_on_a_wrong_solution():
    # a matching pennies game whose solution is known: the check must tell a wrong one
    a = np.array([[1.0, 0.0], [0.0, 1.0]])
    ox, oy, ovalue = _openspiel(a)
    assert ovalue == pytest.approx(0.5, abs=TOL)
    np.testing.assert_allclose(ox, [0.5, 0.5], atol=TOL)
    with pytest.raises(AssertionError):
        np.testing.assert_allclose(np.array([0.6, 0.4]), ox, atol=TOL)
