"""The watching game's abstraction solved by OpenSpiel's CFR+ against the package (issue 24).

The abstraction (tests/openspiel_watching.py): ``watching`` with a short run-up, the keeper's
blind run-up over three actions (stand, full dash either way) then the oracle, the kicker's
wait or shot each cycle over the scenario's hard shots.  Its payoffs, every prefix and shot's
save rate, are measured here on the batched watching game.  Two checks:

* on that same table, the package's solver (the double oracle over the keeper's every
  sequence and the kicker's backward induction, ``league.equilibrium.watching_kicker``) and
  CFR+ give one value, to CFR's convergence;
* the package's value measured on the simulator itself (``exact_solution.solve_exact``, fresh
  trials) agrees with CFR's value of the table within their sampling intervals.
"""

from __future__ import annotations

import itertools

import numpy as np
import pytest

from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.double_oracle import double_oracle
from penaltyzoo.league.equilibrium.exact_game import WIDTH, Replicates
from penaltyzoo.league.equilibrium.exact_keeper import all_sequences
from penaltyzoo.league.equilibrium.exact_solution import solve_exact
from penaltyzoo.league.equilibrium.exact_watching import WatchingGame
from penaltyzoo.league.equilibrium.watching_kicker import backward_induction, prefix_codes

pytest.importorskip("pyspiel")
cfr = pytest.importorskip("open_spiel.python.algorithms.cfr")
exploitability = pytest.importorskip("open_spiel.python.algorithms.exploitability")
expected_game_score = pytest.importorskip("open_spiel.python.algorithms.expected_game_score")
from openspiel_watching import make_game  # noqa: E402  (tests/ is on the path)

ACTIONS = np.array([6, 2, 5])         # stand, full dash to +y, full dash to -y


def _table(game: WatchingGame, trials: int, seed: int) -> dict:
    """Save rate of every prefix (abstract indices) and shot, at the prefix's last cycle."""
    rows = np.random.default_rng(seed).random((trials, WIDTH))
    n_shots, table = len(game.kicker_actions), {}
    for t in range(game.blind):
        play = game.with_kickers([game.timed(j, t) for j in range(n_shots)])
        prefixes = list(itertools.product(range(len(ACTIONS)), repeat=t + 1))
        S = np.array([list(ACTIONS[list(p)]) + [6] * (game.blind - t - 1) for p in prefixes])
        reps = Replicates(np.repeat(np.arange(n_shots), trials), np.tile(rows, (n_shots, 1)))
        cells = n_shots * trials
        pairs = (np.repeat(np.arange(len(S)), cells), np.tile(np.arange(cells), len(S)))
        saved = play.saves(S, reps, pairs).reshape(len(S), n_shots, trials).mean(axis=2)
        for i, p in enumerate(prefixes):
            for j in range(n_shots):
                table[(t, p, j)] = float(saved[i, j])
    return table


def _cfr_value(table: dict, game: WatchingGame, iterations: int) -> tuple[float, float]:
    spiel = make_game(table, len(ACTIONS), len(game.kicker_actions), game.run_up)
    solver = cfr.CFRPlusSolver(spiel)
    for _ in range(iterations):
        solver.evaluate_and_update_policy()
    policy = solver.average_policy()
    value = expected_game_score.policy_value(spiel.new_initial_state(), [policy, policy])[0]
    return float(value), float(exploitability.nash_conv(spiel, policy))


def _table_solution(table: dict, game: WatchingGame) -> float:
    """The package's double oracle with both oracles exact on the table."""
    seqs = [tuple(int(a) for a in s) for s in all_sequences(len(ACTIONS), game.blind)]
    n_act = len(game.keeper_actions)

    def save(seq, policy) -> float:
        real = ACTIONS[list(seq)]
        for t in range(game.blind):
            code = int(prefix_codes(real[None], t, n_act)[0])
            shot = policy(np.zeros((8, 1)), t, np.array([code]))[0]
            if shot != game.wait:
                return table[(t, tuple(seq[:t + 1]), int(shot))]
        raise AssertionError("the policy never shot")

    def payoff(keepers, kickers):
        return np.array([[save(s, k) for k in kickers] for s in keepers])

    def keeper_oracle(kickers, y):
        values = payoff(seqs, kickers) @ y
        return seqs[int(values.argmax())], float(values.max())

    def kicker_oracle(keepers, x):
        S = ACTIONS[np.asarray(keepers)]
        cells = []
        for t in range(game.blind):
            prefixes = list(itertools.product(range(len(ACTIONS)), repeat=t + 1))
            codes = prefix_codes(ACTIONS[np.asarray(prefixes)], t + 1, n_act)
            g = np.array([[1.0 - table[(t, p, j)] for j in range(len(game.kicker_actions))]
                          for p in prefixes])
            order = np.argsort(codes)
            cells.append((codes[order], g[order]))
        policy, goals = backward_induction(game, S, np.asarray(x), cells)
        return policy, 1.0 - goals

    start = kicker_oracle([seqs[0]], np.ones(1))[0]
    return double_oracle(payoff, keeper_oracle, kicker_oracle, [seqs[0]], [start], 60,
                         1e-9).value


def _game(run_up: int) -> WatchingGame:
    return WatchingGame(scenario_env("watching", {"run_up_cycles": run_up, "kicker_aims": 3,
                                                  "kicker_powers": [70.0]}), chunk=8192)


def _check(run_up: int, table_trials: int, fresh: int) -> None:
    game = _game(run_up)
    table = _table(game, table_trials, seed=11)
    value, nash_conv = _cfr_value(table, game, 400)
    assert nash_conv < 2e-3
    # the package's solver on the same table: the same value
    assert _table_solution(table, game) == pytest.approx(value, abs=2 * nash_conv + 1e-6)
    # the package's value on the simulator, within both sampling intervals
    seqs = ACTIONS[all_sequences(len(ACTIONS), game.blind)]
    sol = solve_exact(game, [[6] * game.blind], [game.timed(1, game.run_up)], iterations=6,
                      cell_trials=table_trials, fresh=fresh, kicker_trials=table_trials,
                      sequences=seqs, start=64, final=4, seed=3)
    low = sol.counts["kicker_best_response"][1] / fresh
    up = sol.counts["keeper_best_response"][1] / fresh
    half = 2.0 * np.sqrt(0.25 / table_trials + 0.25 / fresh)
    assert low - half <= value <= up + half
    assert sol.oracle.value == pytest.approx(value, abs=half)


def test_cfr_value_agrees_with_the_packages_one_cycle_run_up():
    _check(run_up=1, table_trials=800, fresh=2000)


@pytest.mark.slow
def test_cfr_value_agrees_with_the_packages_two_cycle_run_up():
    _check(run_up=2, table_trials=1500, fresh=4000)
