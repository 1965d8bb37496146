"""The deep league learners (penaltyzoo.agents.deep_br): the batched replay and the clock,
checkpoints, the league task's batched matches (the trials and seeds of the trial loop), and,
slow, that each learns a best response whose answer is known by construction: a keeper
against a kicker that always shoots one corner hard dashes that way and saves far more than
the oracle standing in the middle; a kicker against a keeper that always dashes one way
scores far more than its shot at that side."""

from __future__ import annotations

import numpy as np
import pytest

from penaltyzoo.agents.deep_br.batch_replay import BatchReplay
from penaltyzoo.agents.deep_br.features import with_clock
from penaltyzoo.agents.deep_br.settings import BatchSettings
from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import WIDTH, ExactGame, Replicates
from penaltyzoo.league.workers.tasks import AgentPayload, MatchPlan, Task, run_task
from penaltyzoo.play.agent import build_agent
from penaltyzoo.sim.batched import layout as L

ENV = scenario_env("contested", {"keeper_observation": "kinematic", "keeper_reward": "sparse",
                                 "outcome_rewards": {"goal": -1.0, "save": 1.0,
                                                     "parried": 1.0}})
KEEPER, KICKER = "deep-keeper", "deep-kicker"
SMALL = {"num_envs": 32, "hidden": [16], "warmup": 64, "batch_size": 32}


def test_replay_wraps_and_samples_what_was_added():
    rb = BatchReplay(5, 2, 0.9, np.random.default_rng(0))
    for k in range(3):
        obs = np.full((2, 2), k, np.float32)
        rb.add(obs, np.array([k, k]), np.array([k, k], np.float32), obs + 1, np.array([1, 0]))
    assert len(rb) == 5 and rb.pos == 1 and rb.actions[0] == 2
    obs, act, rew, nxt, term, disc = rb.sample(50)
    assert np.all(obs[:, 0] == act) and np.all(nxt == obs + 1) and np.all(disc == np.float32(0.9))
    with pytest.raises(ValueError, match="exceed the capacity"):
        rb.add(*(np.zeros((6, 2)),) * 1, np.zeros(6), np.zeros(6), np.zeros((6, 2)), np.zeros(6))


def test_clock_is_one_hot_and_saturates():
    x = with_clock(np.zeros((3, 2)), np.array([0, 5, 9]), blind=6, clock=True)
    assert x.shape == (3, 9) and np.all(x[:, 2:].sum(axis=1) == 1)
    assert x[0, 2] == 1 and x[1, 7] == 1 and x[2, 8] == 1
    assert with_clock(np.zeros((3, 2)), np.array([0, 1, 2]), 6, clock=False).shape == (3, 2)


def test_settings_name_the_bad_value():
    with pytest.raises(ValueError, match="explore must be one of"):
        BatchSettings(explore="sometimes")
    with pytest.raises(ValueError, match="epsilon_end must be in"):
        BatchSettings(epsilon_end=2.0)
    with pytest.raises(ValueError, match="valid options"):
        build_agent(KEEPER, "keeper", raw_env(**ENV), 0, no_such_option=1)


def test_checkpoint_round_trip_acts_alike(tmp_path):
    env = raw_env(**ENV)
    a = build_agent(KEEPER, "keeper", env, 3, **SMALL)
    b = build_agent(KEEPER, "keeper", env, 4, **SMALL)
    obs = np.random.default_rng(0).uniform(-1, 1, (20, 9)).astype(np.float32)
    cycles = np.arange(20) % 8
    a.save(tmp_path / "a.ckpt")
    b.load(tmp_path / "a.ckpt")
    assert np.array_equal(a.act_batch(obs, {"cycle": cycles}), b.act_batch(obs, {"cycle": cycles}))
    assert a.act(obs[3], {"cycle": 3}) == int(a.act_batch(obs[3:4], {"cycle": cycles[3:4]})[0])
    kicker = build_agent(KICKER, "kicker", env, 0, **SMALL)
    with pytest.raises(ValueError, match="format is not"):
        kicker.load(tmp_path / "a.ckpt")


def test_deep_kicker_refuses_a_waiting_kicker():
    with pytest.raises(ValueError, match="may wait"):
        build_agent(KICKER, "kicker", raw_env(**scenario_env("watching")), 0)


@pytest.mark.parametrize("role", ["keeper", "kicker"])
def test_league_task_plays_its_matches_on_batched_games(role):
    """A learning task of a deep learner: every trial of each match, seeded as the trial loop
    seeds them, a checkpoint and frozen weights that load."""
    spec = KEEPER if role == "keeper" else KICKER
    opponent = (AgentPayload("spread", "spread", {"angle_range": [-30, 30]}) if role == "keeper"
                else AgentPayload("oracle", "oracle"))
    plans = (MatchPlan(0, opponent, 11, 70), MatchPlan(1, opponent, 12, 50))
    task = Task("t", ENV, role, AgentPayload("me", spec, SMALL), True, plans)
    result = run_task(task)
    for plan, match in zip(plans, result.matches, strict=True):
        assert [r["seed"] for r in match.rows] == [trial_seed(plan.seed, t)
                                                   for t in range(plan.trials)]
        assert {r["outcome"] for r in match.rows} <= set(OUTCOMES)
    frozen = AgentPayload("me@v1", spec, SMALL, result.frozen)
    again = run_task(Task("e", ENV, role, frozen, False, (MatchPlan(0, opponent, 5, 10),)))
    assert len(again.matches[0].rows) == 10


def _keeper_rate(keeper, shot: int, trials: int, seed: int) -> float:
    games = keeper.games(ENV)
    return games.play(lambda rows: np.full(len(rows), shot), trials, seed, learn=False).rate


@pytest.mark.slow
def test_deep_keeper_commits_to_a_one_corner_kicker():
    """Against a kicker that always shoots hard inside the +y post (shot 12), the oracle
    standing in the middle saves about 20%; a keeper that commits that way in the run-up
    about 70%.  The trained deep keeper must save at least 25 points more than the oracle."""
    env = raw_env(**ENV)
    keeper = build_agent(KEEPER, "keeper", env, 1, num_envs=128, decay_trials=8000)
    oracle = ExactGame(ENV)
    reps = Replicates(np.full(4000, 12), np.random.default_rng(0).random((4000, WIDTH)))
    still = oracle.saves(np.full((1, oracle.blind), -1), reps,
                         (np.zeros(4000, np.int64), np.arange(4000))).mean()
    keeper.train_on(ENV, lambda rows: np.full(len(rows), 12), 12_000, seed=5)
    assert _keeper_rate(keeper, 12, 4000, seed=99) >= still + 0.25


@pytest.mark.slow
def test_deep_kicker_shoots_away_from_a_keeper_that_always_dashes_one_way():
    """Against a keeper that dashes full power to +y through the run-up (action 2, every blind
    cycle), then reacts as the oracle, a hard shot inside the -y post scores far more than its
    mirror image; the trained deep kicker's greedy shot is on the -y side and scores at least
    30 points more than its mirror."""
    env = raw_env(**ENV)
    kicker = build_agent(KICKER, "kicker", env, 2, num_envs=128, decay_trials=3000)
    game = ExactGame(ENV)
    games = kicker.games(ENV).games

    def keeper(live: np.ndarray) -> np.ndarray:
        cycle = games.sim.Z[L.CYCLE]
        return np.where(cycle < game.blind, 2, game.reaction(games.sim.F))

    kicker.train_on(ENV, keeper, 5000, seed=7)
    table = env.kicker_action_table
    shot = kicker.act(games.kicker_observations()[0], {"cycle": 0})
    mirror = next(j for j, a in enumerate(table) if a.power == table[shot].power
                  and np.isclose(a.angle, -table[shot].angle))

    def goals(j: int) -> float:
        reps = Replicates(np.full(3000, j), np.random.default_rng(j).random((3000, WIDTH)))
        seq = np.full((1, game.blind), 2)
        return 1.0 - game.saves(seq, reps, (np.zeros(3000, np.int64), np.arange(3000))).mean()

    assert table[shot].angle < 0 and goals(shot) >= goals(mirror) + 0.3
