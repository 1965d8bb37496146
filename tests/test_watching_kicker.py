"""The learning kicker that watches (agents/watcher.py): it conditions on what it sees during the
run-up, so it learns to punish a keeper that commits early."""

from __future__ import annotations

import numpy as np
import pytest

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.play.agent import BaseAgent, build_agent
from penaltyzoo.play.match import Match

LEFT100, RIGHT100 = 2, 5          # contested's keeper set: full-power dashes


class EitherPlan(BaseAgent):
    """A keeper that commits early: a full dash to a side drawn per trial, held the whole run-up
    (contested's Nash keeper)."""

    role, name = "keeper", "either"

    def __init__(self, env, actions):
        super().__init__()
        self.plans = [build_agent("plan", "keeper", env, 0, action=a, hold=6) for a in actions]
        self.current, self.draw = 0, np.random.default_rng(5)

    def act(self, observation, info):
        return self.plans[self.current].act(observation, info)

    def end_trial(self, record):
        self.plans[self.current].end_trial(record)
        self.current = int(self.draw.integers(len(self.plans)))


def _goal_rate(match, trials, first_seed):
    records = [match.play(first_seed + s, learn=False) for s in range(trials)]
    return np.mean([r["outcome"] == "goal" for r in records]), records


def _trained(env, keeper, trials=2000):
    kicker = build_agent("watcher", "kicker", env, 0)
    match = Match(env, keeper, kicker)
    for seed in range(trials):
        match.play(seed, learn=False, learn_kicker=True)
    kicker.train(False)
    return kicker, match


def test_the_watching_kicker_learns_to_shoot_away_from_a_keeper_that_dashes_left():
    env = raw_env(**scenario_env("watching"))
    kicker, match = _trained(env, build_agent("plan", "keeper", env, 0, action=LEFT100, hold=6))
    rate, records = _goal_rate(match, 300, 10**6)
    assert all(r["shot_angle_deg"] < 0 for r in records)        # to the keeper's right
    assert rate > 0.85


def test_the_watching_kicker_punishes_a_keeper_that_commits_early_beyond_any_fixed_shot():
    env = raw_env(**scenario_env("watching"))
    keeper = EitherPlan(env, [LEFT100, RIGHT100])
    _, match = _trained(env, keeper)
    sides, records = [], []
    for seed in range(400):
        sides.append(1.0 if keeper.current == 0 else -1.0)     # dashing left: +y
        records.append(match.play(10**6 + seed, learn=False))
    rate = np.mean([r["outcome"] == "goal" for r in records])
    # each shot goes to the side away from the keeper's dash
    shots = [np.sign(r["shot_angle_deg"]) for r in records]
    assert shots == [-side for side in sides]
    # the best blind shot (contested's, struck after the run-up) against the same keeper
    fixed = []
    for index in (8, 12):                              # [-22.6, 70] and [+22.6, 70]
        timed = build_agent("timed", "kicker", env, 0, angle=env.kicker_action_table[index].angle,
                            power=70.0, cycle=5)
        fixed.append(_goal_rate(Match(env, keeper, timed), 400, 10**6)[0])
    assert rate > max(fixed) + 0.15, (rate, fixed)


def test_the_watching_kicker_saves_and_loads_what_it_learnt(tmp_path):
    env = raw_env(**scenario_env("watching"))
    kicker, _ = _trained(env, build_agent("oracle", "keeper", env, 0), trials=200)
    kicker.save(tmp_path / "k.json")
    again = build_agent("watcher", "kicker", env, 1)
    again.load(tmp_path / "k.json")
    assert again.tables.keys() == kicker.tables.keys() and again.trials == 200
    assert all(np.array_equal(again.tables[k], kicker.tables[k]) for k in kicker.tables)


def test_the_watching_kicker_needs_the_watching_observation():
    with pytest.raises(ValueError, match="kicker_observation='watching'"):
        build_agent("watcher", "kicker", raw_env(**scenario_env("contested")), 0)
    with pytest.raises(ValueError, match="symmetric"):
        build_agent("watcher", "kicker", raw_env(**scenario_env("watching")), 0,
                    y_edges=[0.1, 0.2])
