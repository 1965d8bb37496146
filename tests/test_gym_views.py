"""The single-agent Gymnasium views: Gymnasium's env checker, one episode of each, their
seeding, and a Stable-Baselines3 smoke test."""

from __future__ import annotations

import warnings

import gymnasium as gym
import pytest
from gymnasium.utils.env_checker import check_env

import penaltyzoo  # (registers the views)


def checked(env_id, **kwargs):
    with warnings.catch_warnings():
        # the checker recommends a [-1, 1] Box; the kicker's Box is [angle_deg, power]
        warnings.simplefilter("ignore", UserWarning)
        env = gym.make(env_id, **kwargs).unwrapped
        check_env(env, skip_render_check=kwargs.get("render_mode") is None)
    return env


@pytest.mark.parametrize("kwargs", [{}, {"keeper_observation": "kinematic"},
                                    {"render_mode": "rgb_array"},
                                    {"kicker": "fixed", "kicker_kwargs": {"angle": 12.0}}])
def test_keeper_view_passes_the_env_checker(kwargs):
    env = checked("penaltyzoo/Keeper-v0", **kwargs)
    assert isinstance(env.action_space, gym.spaces.Discrete) and env.action_space.n == 6


@pytest.mark.parametrize("kwargs", [{}, {"kicker_actions": "aim"},
                                    {"kicker_actions": "aim", "render_mode": "rgb_array"},
                                    {"keeper": "still"}])
def test_kicker_view_passes_the_env_checker(kwargs):
    env = checked("penaltyzoo/Kicker-v0", **kwargs)
    space = env.action_space
    if kwargs.get("kicker_actions") == "aim":
        assert isinstance(space, gym.spaces.Discrete) and space.n == 9
    else:
        assert isinstance(space, gym.spaces.Box) and space.shape == (2,)


def test_keeper_episode_ends_with_the_record():
    env = gym.make("penaltyzoo/Keeper-v0")
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert info["kicked"] is False
    total, steps = 0.0, 0
    while True:
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        total += reward
        steps += 1
        if terminated or truncated:
            break
    record = env.unwrapped.last_record
    assert record["keeper_steps"] == steps == info["keeper_steps"]
    assert record["keeper_reward"] == pytest.approx(total)
    assert info["keeper_return"] == pytest.approx(total)
    assert total in (-500.0, 0.0, 500.0)           # sparse


def test_keeper_view_seeding_replays_the_kicker():
    env = gym.make("penaltyzoo/Keeper-v0")
    angles = []
    for _ in range(2):
        env.reset(seed=11)
        done = False
        while not done:
            *_, terminated, truncated, info = env.step(0)
            done = terminated or truncated
        angles.append(env.unwrapped.last_record["shot_angle_deg"])
    assert angles[0] == angles[1]
    other = set()
    for seed in range(8):
        env.reset(seed=seed)
        other.add(env.unwrapped.game.sim.shot[0])
    assert len(other) > 1, "the kicker's shot must follow the seed"


@pytest.mark.parametrize("kicker_actions", ["box", "aim"])
def test_kicker_episode_is_one_shot(kicker_actions):
    env = gym.make("penaltyzoo/Kicker-v0", kicker_actions=kicker_actions)
    env.reset(seed=0)
    outcomes = set()
    for seed in range(10):
        env.reset(seed=seed)
        obs, reward, terminated, truncated, info = env.step(env.action_space.sample())
        assert terminated or truncated
        outcome = env.unwrapped.last_record["outcome"]
        assert reward == (1.0 if outcome == "goal" else -1.0)
        assert info["outcome"] == penaltyzoo.OUTCOMES.index(outcome)
        outcomes.add(outcome)
    assert outcomes


def test_stable_baselines3_dqn_learns_on_keeper_view():
    sb3 = pytest.importorskip("stable_baselines3")
    env = gym.make("penaltyzoo/Keeper-v0")
    model = sb3.DQN("MlpPolicy", env, learning_starts=50, buffer_size=1000, batch_size=16,
                    train_freq=4, seed=0, verbose=0, device="cpu")
    model.learn(total_timesteps=300)
    obs, _ = env.reset(seed=0)
    action, _ = model.predict(obs, deterministic=True)
    assert env.action_space.contains(int(action))
