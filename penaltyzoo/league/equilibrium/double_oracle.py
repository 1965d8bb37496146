"""A game's value from its exact best responses: the double oracle (McMahan, Gordon and Blum
2003) over a growing restricted game.

Each iteration solves the restricted matrix game of the keepers and kickers found so far (save
rates, :func:`penaltyzoo.analysis.gametheory.solve_zero_sum`), then asks each side's exact best
response to the other's restricted Nash mixture and adds both.  The best responses bound the
game's value: the kicker's best reply to the keeper mixture ``x`` concedes ``low`` saves, the
keeper's to the kicker mixture ``y`` makes ``up``, and ``low <= value <= up``; ``up - low`` is
the restricted solution's NashConv in the whole game.  It stops when that is within ``tol`` or
a best response is no longer new.

The oracles are given as callables, so the same loop runs on the batched games
(:mod:`.exact_solution`) and on a plain matrix whose answer is known (the tests).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from penaltyzoo.analysis.gametheory import solve_zero_sum

# payoff(keepers, kickers) -> save-rate matrix; keeper_oracle(kickers, y) -> (keeper, up);
# kicker_oracle(keepers, x) -> (kicker, low)
Payoff = Callable[[Sequence[Any], Sequence[Any]], np.ndarray]
Oracle = Callable[[Sequence[Any], np.ndarray], tuple[Any, float]]


@dataclass
class DoubleOracle:
    """The restricted game at the end (its strategies, matrix, Nash mixtures and value) and,
    per iteration, ``(keepers, kickers, value, low, up)``."""

    keepers: list[Any]
    kickers: list[Any]
    matrix: np.ndarray
    x: np.ndarray
    y: np.ndarray
    value: float
    history: list[tuple[int, int, float, float, float]] = field(default_factory=list)

    @property
    def bounds(self) -> tuple[float, float]:
        """The last iteration's ``(low, up)``."""
        return self.history[-1][3], self.history[-1][4]


def _same_kicker(a: Any, b: Any) -> bool:
    """Kickers named by an index are the same if equal; others (rules) only if identical."""
    if isinstance(a, (int, np.integer)) and isinstance(b, (int, np.integer)):
        return int(a) == int(b)
    return a is b


def _grow(matrix: np.ndarray, payoff: Payoff, keepers: list, kickers: list, rows: int,
          cols: int) -> np.ndarray:
    """The matrix of ``keepers`` x ``kickers`` from the one of their first ``rows`` x ``cols``,
    measuring only the new cells."""
    out = np.zeros((len(keepers), len(kickers)))
    out[:rows, :cols] = matrix
    if len(kickers) > cols and rows:
        out[:rows, cols:] = payoff(keepers[:rows], kickers[cols:])
    if len(keepers) > rows:
        out[rows:, :] = payoff(keepers[rows:], kickers)
    return out


def double_oracle(payoff: Payoff, keeper_oracle: Oracle, kicker_oracle: Oracle,
                  keepers: Sequence[Any], kickers: Sequence[Any], iterations: int = 8,
                  tol: float = 0.01, same: Callable[[Any, Any], bool] | None = None
                  ) -> DoubleOracle:
    """Run the double oracle from the strategies ``keepers`` and ``kickers`` (see the module
    docstring); ``same(a, b)`` says whether a keeper found is one already there (default
    ``==``; kickers found are always added unless their ``low`` shows nothing to gain)."""
    if iterations < 1 or not keepers or not kickers:
        raise ValueError(f"need iterations >= 1 and a keeper and a kicker to start from; got "
                         f"iterations={iterations}, {len(keepers)} keepers, {len(kickers)} "
                         "kickers")
    same = same or (lambda a, b: bool(np.all(np.asarray(a) == np.asarray(b))))
    keepers, kickers = list(keepers), list(kickers)
    matrix = _grow(np.zeros((0, 0)), payoff, keepers, kickers, 0, 0)
    history: list[tuple[int, int, float, float, float]] = []
    for i in range(int(iterations)):
        sx, sy, value = solve_zero_sum(matrix)
        x, y = np.asarray(sx, float), np.asarray(sy, float)
        keeper, up = keeper_oracle(kickers, y)
        kicker, low = kicker_oracle(keepers, x)
        history.append((len(keepers), len(kickers), float(value), float(low), float(up)))
        new_keeper = not any(same(keeper, k) for k in keepers)
        new_kicker = low < value - tol / 2 and not any(_same_kicker(kicker, k) for k in kickers)
        if up - low <= tol or not (new_keeper or new_kicker) or i == iterations - 1:
            break
        rows, cols = len(keepers), len(kickers)
        keepers += [keeper] if new_keeper else []
        kickers += [kicker] if new_kicker else []
        matrix = _grow(matrix, payoff, keepers, kickers, rows, cols)
    return DoubleOracle(keepers, kickers, matrix, x, y, float(value), history)
