"""The watching game's abstraction as an OpenSpiel game (a python game, registered with
pyspiel): the keeper's blind run-up, one action a cycle, and the kicker's wait or shot each
cycle, seeing the keeper's actions so far; payoffs (the keeper's save rate after each prefix
and shot) from the simulator, given as a table.

Each cycle ``t`` of ``0..run_up`` the kicker moves first (a shot ``j`` or, before the last
cycle, the wait), seeing the keeper's actions ``0..t-1``; then the keeper moves, seeing only
its own actions (it has not seen this cycle's shot).  After a shot at cycle ``t`` the game ends
with the keeper's utility ``table[(t, prefix of t + 1 actions, j)]`` and the kicker's its
negative.  Only tests import this (``open_spiel`` is a test dependency).
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pyspiel

KEEPER, KICKER = 0, 1


class AbstractGame(pyspiel.Game):
    """The abstraction with payoffs ``table`` (keeper actions ``0..n_keeper-1``, shots
    ``0..n_shots-1``, the wait ``n_shots``)."""

    def __init__(self, table: Mapping[tuple[int, tuple[int, ...], int], float], n_keeper: int,
                 n_shots: int, run_up: int) -> None:
        game_type = pyspiel.GameType(
            short_name="python_penaltyzoo_watching",
            long_name="penaltyzoo watching abstraction",
            dynamics=pyspiel.GameType.Dynamics.SEQUENTIAL,
            chance_mode=pyspiel.GameType.ChanceMode.DETERMINISTIC,
            information=pyspiel.GameType.Information.IMPERFECT_INFORMATION,
            utility=pyspiel.GameType.Utility.ZERO_SUM,
            reward_model=pyspiel.GameType.RewardModel.TERMINAL,
            max_num_players=2, min_num_players=2,
            provides_information_state_string=True, provides_information_state_tensor=False,
            provides_observation_string=False, provides_observation_tensor=False)
        info = pyspiel.GameInfo(num_distinct_actions=max(n_keeper, n_shots + 1),
                                max_chance_outcomes=0, num_players=2, min_utility=-1.0,
                                max_utility=1.0, utility_sum=0.0,
                                max_game_length=2 * (run_up + 1))
        super().__init__(game_type, info, {})
        # the states read the payoffs from their class (pyspiel may hand them a copy of the game)
        self.state_class = type("State", (AbstractState,), {
            "table": table, "n_keeper": n_keeper, "n_shots": n_shots, "run_up": run_up})

    def new_initial_state(self):
        return self.state_class(self)

    def make_py_observer(self, iig_obs_type=None, params=None):
        return Observer()


class AbstractState(pyspiel.State):
    """A cycle, the keeper's actions so far and the kicker's shot (None: it waited)."""

    table: Mapping[tuple[int, tuple[int, ...], int], float]
    n_keeper = n_shots = run_up = 0

    def __init__(self, game: AbstractGame) -> None:
        super().__init__(game)
        self.cycle, self.prefix, self.shot, self.mover = 0, (), None, KICKER
        self.done = False

    def current_player(self):
        return pyspiel.PlayerId.TERMINAL if self.done else self.mover

    def _legal_actions(self, player):
        if player == KEEPER:
            return list(range(self.n_keeper))
        return list(range(self.n_shots + (self.cycle < self.run_up)))

    def _apply_action(self, action):
        if self.mover == KICKER:
            self.shot = None if action == self.n_shots else int(action)
            self.mover = KEEPER
            return
        self.prefix += (int(action),)
        if self.shot is not None:
            self.done = True
        else:
            self.cycle += 1
            self.mover = KICKER

    def _action_to_string(self, player, action):
        if player == KEEPER:
            return f"keeper {action}"
        return "wait" if action == self.n_shots else f"shot {action}"

    def is_terminal(self):
        return self.done

    def returns(self):
        if not self.done:
            return [0.0, 0.0]
        save = float(self.table[(self.cycle, self.prefix, self.shot)])
        return [save, -save]

    def __str__(self):
        return f"t{self.cycle} {self.prefix} {self.shot}"


class Observer:
    """Information states: the kicker sees the keeper's actions so far, the keeper its own
    (and the cycle, so that it recalls the kicker waited before)."""

    def __init__(self) -> None:
        self.tensor, self.dict = np.zeros(0), {}

    def set_from(self, state, player):
        pass

    def string_from(self, state, player):
        who = "kicker" if player == KICKER else "keeper"
        return f"{who} t{state.cycle} {state.prefix}"


def make_game(table: Mapping[tuple[int, tuple[int, ...], int], float], n_keeper: int,
              n_shots: int, run_up: int) -> AbstractGame:
    """The abstraction with payoffs ``table``."""
    return AbstractGame(table, n_keeper, n_shots, run_up)
