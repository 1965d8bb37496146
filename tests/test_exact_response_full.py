"""The keeper's exact best response at full size (all 7^6 blind run-ups of ``contested``)
against the grid's Nash kicker (penaltyzoo/data/game_values/scenarios.json): measured on fresh
trials, it saves at least the grid's value (its best plan is one of the sequences), to within
both intervals."""

from __future__ import annotations

import json

import pytest

from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import ExactGame, mix_of_labels
from penaltyzoo.league.equilibrium.exact_keeper import keeper_best_response
from penaltyzoo.league.reports.verdict import GAME_VALUES

DOCS = GAME_VALUES / "scenarios.json"


@pytest.mark.slow
def test_full_keeper_response_reaches_the_grid_value():
    grid = json.loads(DOCS.read_text())["games"]["contested"]
    game = ExactGame(scenario_env("contested"))
    mix = mix_of_labels(game, grid["kicker_mix"])
    response = keeper_best_response(game, mix, seed=3, fresh=20_000)
    assert response.interval[1] >= grid["value_interval"][0]
    assert response.trials == 20_000 and sum(response.rounds[-1]) > 0


def test_mix_of_labels_names_the_unknown():
    game = ExactGame({**scenario_env("contested"), "run_up_cycles": 1}, chunk=64)
    mix = mix_of_labels(game, {"shot[-22.6,70]": 1.0, "shot[+22.6,70]": 1.0})
    assert sorted(mix.nonzero()[0]) == [8, 12] and mix.sum() == pytest.approx(1.0)
    with pytest.raises(ValueError, match="unknown shots"):
        mix_of_labels(game, {"shot[+99,70]": 1.0})
