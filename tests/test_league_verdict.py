"""The league's numbers in words (penaltyzoo.league.reports.verdict), the scripted grid's best
response to a mixture of kicker entries (penaltyzoo.league.reports.report_equilibrium) and the
league study's figures over seeds (penaltyzoo.studies.league.study)."""

from __future__ import annotations

from pathlib import Path

import numpy as np
import pandas as pd
import pytest

import penaltyzoo
from penaltyzoo.cli.commands.game_value import json_path, rewrite_page
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.game.game_solution import GameValue
from penaltyzoo.league.reports.report_equilibrium import grid_best_response, shot_distribution
from penaltyzoo.league.reports.verdict import (
    GAME_VALUES,
    SHIPPED,
    reference_value,
    verdict_lines,
)
from penaltyzoo.league.run.config import load_league_config
from penaltyzoo.studies.league.report import meta_table, targets_verdict
from penaltyzoo.studies.league.study import over_seeds, study_config

ROOT = Path(__file__).resolve().parents[1]
SHOTS = ["shot[-22.6,70]", "shot[+22.6,70]"]


def tiny_game() -> GameValue:
    n = np.full((2, 2), 100)
    saves = np.array([[80, 10], [10, 80]])
    return GameValue("g", {}, ["plan[L]", "plan[R]"], SHOTS, n, saves, np.zeros((2, 2)),
                     np.arange(4).reshape(2, 2), 0.45, (0.4, 0.5), {"plan[L]": 0.5,
                     "plan[R]": 0.5}, {SHOTS[0]: 0.5, SHOTS[1]: 0.5}, ("plan[L]", 0.1),
                     (SHOTS[0], 0.8), (0.35, 0.3, 0.4), (0.35, 0.3, 0.4), 0.015, 0, 1, 100)


def records() -> pd.DataFrame:
    # kicker a shoots left 3 times in 4 (its aims as the env's table has them, to 6 digits)
    return pd.DataFrame({"kicker": ["a"] * 4 + ["b"] * 2, "kind": ["eval"] * 6,
                         "shot_angle_deg": [-22.619865, -22.619865, -22.619865, 22.619865,
                                            22.619865, 22.619865],
                         "shot_power": [70.0] * 6})


def test_a_kickers_shots_are_read_from_its_evaluations():
    assert shot_distribution(records(), "a", SHOTS) == pytest.approx([0.75, 0.25])
    assert shot_distribution(records(), "b", SHOTS) == pytest.approx([0.0, 1.0])


def test_the_grids_best_response_weights_its_rows_by_the_mixtures_shots():
    # {a: 1}: 3/4 left -> plan[L] saves 0.75*0.8 + 0.25*0.1; {a: .5, b: .5}: 3/8 left -> R
    assert grid_best_response(tiny_game(), records(), {"a": 1.0}) == (
        "plan[L]", pytest.approx(0.625))
    plan, rate = grid_best_response(tiny_game(), records(), {"a": 0.5, "b": 0.5})
    assert plan == "plan[R]" and rate == pytest.approx(0.375 * 0.1 + 0.625 * 0.8)


def summary(value=0.31, guaranteed=0.28) -> dict:
    return {"payoff": {"keepers": ["k1", "k2"], "kickers": ["c1"]},
            "headline": {"value": value, "keeper_mix_worst_case_all": guaranteed,
                         "latest_keeper": "dqn@v10", "latest_keeper_worst_case": 0.1,
                         "latest_keeper_vs_nash": 0.31, "latest_keeper_exploitability": 0.21,
                         "latest_kicker": None}}


def test_the_verdict_says_what_the_numbers_mean_and_how_far_from_v_grid():
    text = "\n".join(verdict_lines(summary(), tiny_game()))
    assert "league's value is 31.0%" in text and "0% would mean" in text
    assert "guarantees 28.1%" not in text and "guarantees 28.0%" in text
    assert "V_grid = 45.0% [40.0, 50.0]" in text and "17.0 pts short of it" in text
    assert "exploitability 21.0 pts" in text
    near = "\n".join(verdict_lines(summary(guaranteed=0.42), tiny_game()))
    assert "3.0 pts short of it, within 5.0 pts" in near
    above = "\n".join(verdict_lines(summary(guaranteed=0.47), tiny_game()))
    assert "2.0 pts above it" in above and "league-eval" in above
    assert "not measured" in "\n".join(verdict_lines(summary(), None))
    assert "no complete payoff matrix" in verdict_lines({"headline": {}})[0]


def test_the_shipped_v_grid_is_found_for_the_league_configs_and_not_for_another_game():
    for name in ("league.toml", "league-small.toml"):
        gv = reference_value(load_league_config(ROOT / "configs" / name).resolved_env())
        assert gv is not None and gv.name == "contested" and 0.0 < gv.value < 1.0
        assert gv.mixed            # neither side has a pure best strategy
    assert reference_value({"preset": "hfo"}) is None


def test_study_configs_set_the_meta_strategy_and_psros_snapshots():
    cfg = study_config(ROOT / "configs" / "league-small.toml", "psro", 3, generations=2)
    assert cfg.matchmaking.meta_strategy == "psro" and cfg.snapshots.every == 1
    assert cfg.seed == 3 and cfg.league.generations == 2 and cfg.name == "league-small-psro"
    assert study_config(ROOT / "configs" / "league-small.toml", "pfsp", 1).snapshots.every == 2


def test_over_seeds_gives_the_mean_and_a_t_interval():
    rows = pd.DataFrame({"config": ["c"] * 3, "meta": ["psro"] * 3, "x": [0.1, 0.2, 0.3]})
    s = over_seeds(rows, "x").loc[("c", "psro")]
    assert s["mean"] == pytest.approx(0.2) and s["seeds"] == 3
    assert s["high"] - s["mean"] == pytest.approx(4.302653 * 0.1 / np.sqrt(3), rel=1e-5)


def test_over_seeds_cuts_the_interval_to_the_values_the_figure_can_take():
    rows = pd.DataFrame({"config": ["c"] * 2, "meta": ["psro"] * 2, "x": [0.05, 0.6]})
    open_ended = over_seeds(rows, "x").loc[("c", "psro")]
    assert open_ended["low"] < 0 and open_ended["high"] > 1     # 2 seeds: a wide t-interval
    s = over_seeds(rows, "x", (0.0, 1.0)).loc[("c", "psro")]
    assert (s["low"], s["high"]) == (0.0, 1.0) and s["mean"] == pytest.approx(0.325)


def test_the_study_table_counts_the_seeds_that_meet_the_targets(tmp_path):
    rows = pd.DataFrame({"config": ["c"] * 4, "meta": ["psro", "psro", "pfsp", "pfsp"],
                         "seed": [1, 2, 1, 2], "nash_conv": [0.02, 0.01, 0.2, 0.02],
                         "kicker_best_response": [0.445, 0.44, 0.3, 0.45],
                         "wall_seconds": [60.0, 120.0, 60.0, 60.0]})
    t = meta_table(rows, tiny_game())            # V_grid 45%: at least 44% and NashConv <= 3
    assert list(t["targets met"]) == ["2 of 2 seeds", "1 of 2 seeds"]
    assert t["wall time (min)"][0].startswith("1.50 [")
    verdict = targets_verdict(rows, tiny_game())
    assert "reached by psro;" in verdict and "= 44.0%" in verdict
    assert ("missed by pfsp (seed 1 guarantees 30.0% < 44.0% and NashConv 20.0 pts > 3 pts)."
            in verdict)
    assert "cannot be checked" in targets_verdict(rows, None)


def test_the_shipped_reference_values_are_found_from_the_package(tmp_path, monkeypatch):
    # the path is computed from the module's place in the package: a move must not lose it
    assert SHIPPED.is_file(), SHIPPED
    # package data (setup.py), so that an installed wheel has them (.ci/wheel checks it there)
    assert SHIPPED.parent == Path(penaltyzoo.__file__).parent / "data" / "game_values"
    monkeypatch.chdir(tmp_path)                 # no clone's docs/ in sight
    gv = reference_value(scenario_env("contested"))
    assert gv is not None and gv.name == "contested"
    assert reference_value(scenario_env("watching")).name == "watching"


@pytest.mark.parametrize("name", ["scenarios", "watching", "watching-both"])
def test_the_game_pages_are_what_their_shipped_measurements_write(tmp_path, name):
    # one copy of the measurements (the package data); the docs page is written from it
    page = rewrite_page(GAME_VALUES / f"{name}.json", tmp_path / f"{name}.md")
    assert (ROOT / "docs" / f"{name}.md").read_text(encoding="utf-8") == page.read_text(
        encoding="utf-8"), f"docs/{name}.md is stale: penaltyzoo game-value --from-json"


def test_game_value_writes_a_docs_page_s_json_to_the_shipped_copy(tmp_path):
    clone_docs = GAME_VALUES.parents[2] / "docs"
    assert json_path(clone_docs / "watching.md") == GAME_VALUES / "watching.json"
    assert json_path(tmp_path / "contested.md") == tmp_path / "contested.json"
    assert json_path(clone_docs / "x.md", tmp_path / "y.json") == tmp_path / "y.json"
