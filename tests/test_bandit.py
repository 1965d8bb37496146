"""The bandit kicker: it finds a keeper's weak side, through the AEC env and the Kicker-v0 view,
and it keeps the agent protocol (frozen play, checkpoints, errors)."""

from __future__ import annotations

import os
import stat

import gymnasium as gym
import numpy as np
import pytest

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.play.agent import agent_context, build_agent
from penaltyzoo.play.match import Match

GUESSER = "guess"


def _contested():
    return raw_env(**scenario_env("contested"))


def _play(env, keeper, kicker, trials: int, seed: int = 0) -> list[dict]:
    match = Match(env, keeper, kicker)
    return [match.play(seed * 100_000 + t, learn=False, learn_kicker=True)
            for t in range(trials)]


@pytest.mark.parametrize("guess_y, weak_sign", [(4.0, -1.0), (-4.0, 1.0)])
@pytest.mark.parametrize("policy", ["thompson", "ucb", "epsilon"])
def test_bandit_learns_to_shoot_at_the_weak_side(policy, guess_y, weak_sign):
    # The keeper commits to one side during the run-up: the other side is its weak one.
    env = _contested()
    keeper = build_agent(GUESSER, "keeper", env, 1, guess_y=guess_y)
    keeper.train(False)
    kicker = build_agent("bandit", "kicker", env, 2, policy=policy)
    records = _play(env, keeper, kicker, 700)
    late = records[-250:]
    goal_rate = np.mean([r["outcome"] == "goal" for r in late])
    assert goal_rate > 0.75, f"{policy}: scored {goal_rate:.2f} in the last 250 shots"
    # its best shot is a hard one away from the side the keeper guessed (angle > 0 is toward the
    # keeper's left): at the weak side, or through the middle, which the guessing keeper leaves
    best = env.kicker_action_table[kicker.stats()["best_arm"]]
    angle, power = best.angle, best.power
    hardest = max(shot.power for shot in env.kicker_action_table)
    assert np.sign(angle) in (weak_sign, 0.0) and power == hardest
    # and the early shots, before it knew, were no better than the late ones
    early = np.mean([r["outcome"] == "goal" for r in records[:50]])
    assert early < goal_rate


def test_a_kicker_that_does_not_learn_does_not_find_it():
    # the same loop with learning off: the test above can fail
    env = _contested()
    keeper = build_agent(GUESSER, "keeper", env, 1, guess_y=4.0)
    kicker = build_agent("bandit", "kicker", env, 2)
    kicker.train(False)
    kicker.frozen_policy = "sample"
    records = _play(env, keeper, kicker, 300)
    assert np.mean([r["outcome"] == "goal" for r in records]) < 0.6


def test_the_kicker_view_serves_the_bandit_unchanged():
    env = gym.make("penaltyzoo/Kicker-v0", keeper=GUESSER, keeper_kwargs={"guess_y": 4.0},
                   **scenario_env("contested"))
    kicker = build_agent("bandit", "kicker", env.unwrapped.game, 3)
    goals = []
    obs, info = env.reset(seed=0)
    for t in range(500):
        action = kicker.act(obs, info)
        next_obs, reward, terminated, truncated, info = env.step(action)
        kicker.learn(obs, action, reward, next_obs, terminated, truncated)
        kicker.end_trial(env.unwrapped.last_record)
        goals.append(env.unwrapped.last_record["outcome"] == "goal")
        obs, info = env.reset(seed=t + 1)
    assert np.mean(goals[-150:]) > 0.75
    angle = env.unwrapped.game.kicker_action_table[kicker.stats()["best_arm"]].angle
    assert angle < 0


def test_frozen_bandit_is_greedy_and_does_not_learn():
    env = _contested()
    kicker = build_agent("bandit", "kicker", env, 0)
    obs = np.zeros(3, np.float32)
    for _ in range(20):
        kicker.learn(obs, 5, 1.0, obs, True, False)     # arm 5 always scores
        kicker.learn(obs, 2, -1.0, obs, True, False)
    kicker.train(False)
    assert {kicker.act(obs, {}) for _ in range(50)} == {5}
    before = kicker.tables["-"].copy()
    kicker.learn(obs, 2, 1.0, obs, True, False)
    np.testing.assert_array_equal(kicker.tables["-"], before)


def test_discount_follows_a_keeper_that_changes():
    env = _contested()
    obs = np.zeros(3, np.float32)
    kickers = {d: build_agent("bandit", "kicker", env, 0, discount=d) for d in (1.0, 0.9)}
    for k in kickers.values():
        for _ in range(200):
            k.learn(obs, 0, 1.0, obs, True, False)      # arm 0 scored for a long time...
        for t in range(40):
            k.learn(obs, 0, -1.0, obs, True, False)     # ...then the keeper learnt it
            k.learn(obs, 1, 1.0 if t % 4 else -1.0, obs, True, False)   # arm 1 scores 3 in 4
    assert kickers[0.9].stats()["best_arm"] == 1
    assert kickers[1.0].stats()["best_arm"] == 0


def test_contextual_tables_are_kept_apart():
    env = _contested()
    k = build_agent("bandit", "kicker", env, 0, contextual=True)
    a, b = np.array([0.0, 0.0, 0.5], np.float32), np.array([0.0, 0.5, 0.5], np.float32)
    for _ in range(30):
        k.learn(a, 1, 1.0, a, True, False)
        k.learn(b, 4, 1.0, b, True, False)
    k.train(False)
    assert k.act(a, {}) == 1 and k.act(b, {}) == 4


def test_checkpoint_round_trip_continues_identically(tmp_path):
    env = _contested()
    keeper = build_agent(GUESSER, "keeper", env, 1, guess_y=2.0)
    first = build_agent("bandit", "kicker", env, 7)
    _play(env, keeper, first, 40)
    first.save(tmp_path / "k.ckpt")
    second = build_agent("bandit", "kicker", env, 99)
    second.load(tmp_path / "k.ckpt")
    obs = np.zeros(3, np.float32)
    assert [first.act(obs, {}) for _ in range(30)] == [second.act(obs, {}) for _ in range(30)]
    with pytest.raises(ValueError, match="corrupt"):
        (tmp_path / "bad.ckpt").write_text("{}")
        second.load(tmp_path / "bad.ckpt")


def test_a_checkpoint_is_flushed_to_disk_file_and_folder(tmp_path, monkeypatch):
    kicker = build_agent("bandit", "kicker", _contested(), 7)
    synced, fsync = [], os.fsync
    monkeypatch.setattr(os, "fsync", lambda fd: (synced.append(os.fstat(fd).st_mode), fsync(fd)))
    kicker.save(tmp_path / "k.ckpt")
    assert any(stat.S_ISREG(m) for m in synced) and any(stat.S_ISDIR(m) for m in synced)
    assert [p.name for p in tmp_path.iterdir()] == ["k.ckpt"]


def test_errors_name_the_choices():
    with pytest.raises(ValueError, match="thompson"):
        build_agent("bandit", "kicker", _contested(), 0, policy="greedy")
    with pytest.raises(ValueError, match="kicker_actions='aim'"):
        build_agent("bandit", "kicker", raw_env(), 0)      # the default Box kicker actions
    with pytest.raises(ValueError, match="discount"):
        build_agent("bandit", "kicker", _contested(), 0, discount=0.0)


def test_guessing_keeper_commits_before_the_kick():
    env = _contested()
    keeper = build_agent(GUESSER, "keeper", env, 0, guess_y=3.0)
    ctx = agent_context(env, "keeper")
    assert ctx.role == "keeper"
    centre = build_agent("fixed", "kicker", env, 0, angle=0.0, power=100.0)
    record = Match(env, keeper, centre).play(0, learn=False)
    assert record["keeper_y"] > 1.0          # it went left before it could see the shot
