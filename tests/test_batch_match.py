"""Evaluation matches on the batched engine (``penaltyzoo.play.batch_match``) against the AEC
env's trial loop: for scripted players the same records draw for draw (outcome, shot, cycles,
steps: every field but the floats, which agree to the engine's tolerance), on a small grid of
the game-value measurement and a league's evaluation task; and every player still plays,
through per-game copies where it cannot act in batch."""

from __future__ import annotations

import numpy as np
import pandas as pd
import pytest

from penaltyzoo.cli.main import main
from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.game.game_value import plan_payloads, shot_payloads
from penaltyzoo.league.game.measure import Cell, play_cells
from penaltyzoo.league.workers.checkpoint_bytes import checkpoint_bytes
from penaltyzoo.league.workers.tasks import (
    AgentPayload,
    MatchPlan,
    Task,
    build,
    plays_batched,
    run_task,
)
from penaltyzoo.play.batch_acting import ENGINES
from penaltyzoo.play.batch_match import PerGameCopies, batch_player, deep_copies, play_agents
from penaltyzoo.play.match import Match
from penaltyzoo.play.records import read_records
from tests.test_league import comparable, run_league

EXACT = ("seed", "outcome", "shot_angle_deg", "shot_power", "side", "cycles", "touched",
         "hit_post", "truncated", "keeper_steps", "preset")
FLOATS = ("shot_speed", "crossing_y", "keeper_x", "keeper_y", "keeper_reward", "kicker_reward")


@pytest.fixture(scope="module")
def contested() -> dict:
    return scenario_env("contested")


def _rows(env: dict, keeper: AgentPayload, kicker: AgentPayload, trials: int, engine: str,
          seed: int = 11) -> list[dict]:
    task = Task("t", env, "keeper", keeper, False, (MatchPlan(0, kicker, seed, trials),),
                engine=engine)
    result = run_task(task)
    assert (result.matches[0].keeper, result.matches[0].kicker) == (keeper.label, kicker.label)
    return result.matches[0].rows


def _same(a: list[dict], b: list[dict]) -> None:
    assert len(a) == len(b)
    for x, y in zip(a, b, strict=True):
        assert x.keys() == y.keys()
        assert {k: x[k] for k in EXACT} == {k: y[k] for k in EXACT}
        for k in FLOATS:
            assert x[k] == pytest.approx(y[k], rel=0, abs=1e-9, nan_ok=True), k


def test_a_small_game_value_grid_counts_the_same_on_both_engines(contested):
    env = raw_env(**contested)
    keepers, kickers = plan_payloads(env)[:4], shot_payloads(env)[::3]
    cells = [Cell(k, c, 40, 1000 + 7 * i + j) for i, k in enumerate(keepers)
             for j, c in enumerate(kickers)]
    scalar = play_cells(contested, cells, None, engine="scalar")
    batched = play_cells(contested, cells, None, engine="batched")
    assert scalar == batched
    # a grid with saves and goals: the equality is not the trivial one
    assert 0 < sum(c.saves for c in batched) < sum(c.trials for c in batched)


@pytest.mark.parametrize("kicker", [
    AgentPayload("spread", "spread", {"angle_range": [-30, 30]}),
    AgentPayload("mix", "mixture", {"components": [
        {"spec": "fixed", "angle": 12.0, "power": 70.0, "weight": 1.0},
        {"spec": "spread", "weight": 2.0}]}),
    AgentPayload("bandit", "bandit", {}),
])
def test_scripted_matches_write_the_same_records_draw_for_draw(contested, kicker):
    keeper = plan_payloads(raw_env(**contested))[5]
    _same(_rows(contested, keeper, kicker, 50, "scalar"),
          _rows(contested, keeper, kicker, 50, "batched"))


def test_a_player_that_cannot_act_in_batch_plays_through_per_game_copies(contested):
    # the guessing keeper has no batched act: in play_agents (the eval command) one deep copy
    # a game; it draws nothing here (a stay action: no ties), so even its copies agree
    env = raw_env(**contested)
    seeds = [trial_seed(9, t) for t in range(30)]
    rows = {}
    for engine in ENGINES:
        keeper = build(AgentPayload("guess", "guess", {"guess_y": 1.0}), "keeper", env, True, 1)
        kicker = build(AgentPayload("spread", "spread"), "kicker", env, True, 2)
        if engine == "batched":
            assert isinstance(batch_player(keeper, deep_copies(keeper, 0), "keeper"),
                              PerGameCopies)
            rows[engine] = play_agents(env, keeper, kicker, seeds)
        else:
            match = Match(env, keeper, kicker)
            rows[engine] = [{"seed": s, **match.play(s, learn=False)} for s in seeds]
    _same(rows["scalar"], rows["batched"])


def test_a_league_task_whose_player_cannot_act_in_batch_plays_on_the_aec_env(contested):
    keeper = AgentPayload("guess", "guess", {"guess_y": 1.0})
    kicker = AgentPayload("spread", "spread")
    assert (_rows(contested, keeper, kicker, 20, "batched")
            == _rows(contested, keeper, kicker, 20, "scalar"))


def test_a_frozen_dqn_keeper_acts_in_one_forward(contested):
    env = raw_env(**{**contested, "keeper_observation": "kinematic"})
    args = {"hidden": [16], "warmup_steps": 0}
    ckpt = checkpoint_bytes(build(AgentPayload("d", "dqn", args), "keeper", env, False))
    keeper = AgentPayload("dqn@v0", "dqn", args, ckpt)
    game = {**contested, "keeper_observation": "kinematic"}
    a = _rows(game, keeper, AgentPayload("spread", "spread"), 40, "scalar")
    b = _rows(game, keeper, AgentPayload("spread", "spread"), 40, "batched")
    agree = np.mean([x["outcome"] == y["outcome"] for x, y in zip(a, b, strict=True)])
    assert agree >= 0.95     # one forward of the batch rounds like one a row, nearly always


def test_learning_tasks_and_waiting_kickers_stay_on_the_scalar_path(contested):
    plan = (MatchPlan(0, AgentPayload("s", "spread"), 1, 1),)
    oracle = AgentPayload("oracle", "oracle")
    assert plays_batched(Task("t", contested, "keeper", oracle, False, plan, engine="batched"))
    assert not plays_batched(Task("t", contested, "keeper", oracle, True, plan, engine="batched"))
    watching = scenario_env("watching")
    assert not plays_batched(Task("t", watching, "keeper", oracle, False, plan, engine="batched"))
    with pytest.raises(ValueError, match="unknown engine 'gpu'; valid engines: scalar, batched"):
        run_task(Task("t", contested, "keeper", oracle, False, plan, engine="gpu"))


def test_eval_on_the_batched_engine_writes_the_scalar_records(tmp_path):
    # the same command on both engines: the same records, field for field (floats to 1e-9 m)
    frames = {}
    for engine in ENGINES:
        out = tmp_path / engine
        assert main(["eval", "--scenario", "contested", "--keeper", "plan", "--keeper-arg",
                     "action=1", "--keeper-arg", "hold=3", "--kicker", "spread", "--trials",
                     "60", "--seed", "4", "--engine", engine, "--out", str(out),
                     "--no-progress"]) == 0
        frames[engine] = read_records(out)
    scalar, batched = frames["scalar"], frames["batched"]
    assert list(scalar.columns) == list(batched.columns)
    _same(scalar.to_dict("records"), batched.to_dict("records"))
    rest = [c for c in scalar.columns if c not in EXACT + FLOATS]
    assert scalar[rest].equals(batched[rest])


def test_a_league_evaluates_on_the_batched_engine_as_on_the_scalar_one(tmp_path):
    # the tiny league of tests/test_league.py with [run] engine = "batched": the learners'
    # records bit for bit (they play on the AEC env either way), the evaluations' draw for draw
    runs = {e: run_league(tmp_path, e, run={"engine": e})[1] for e in ENGINES}
    frames = {e: comparable(d) for e, d in runs.items()}
    (a, state_a), (b, state_b) = frames["scalar"], frames["batched"]
    assert list(a.columns) == list(b.columns) and len(a) == len(b)
    train = a["kind"] == "train"
    assert train.any() and (~train).any()
    pd.testing.assert_frame_equal(a[train], b[train])
    _same(a[~train].to_dict("records"), b[~train].to_dict("records"))
    assert state_a["payoff"] == state_b["payoff"]
