"""The angle-bin keeper: registered by name, dashes toward the ball's angle bin, dithers in the
middle one, and refuses an observation it cannot read."""

from __future__ import annotations

import numpy as np
import pytest

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import build_agent, registered_names


def one_hot(angle_bin: int, distance_bin: int = 0, n_angle: int = 5, n_distance: int = 5):
    obs = np.zeros(n_angle * n_distance, np.float32)
    obs[angle_bin * n_distance + distance_bin] = 1.0
    return obs


def test_registered_and_acting_on_the_thesis_actions():
    assert "angle-bin" in registered_names("keeper")
    env = raw_env(preset="hfo_code", keeper_observation="thesis")
    keeper = build_agent("angle-bin", "keeper", env, 0)
    actions = env.keeper_action_table
    # the thesis's six dashes: 0-2 toward +y (the keeper's left) at 33.3/66.6/100, 3-5 toward -y
    assert keeper.act(one_hot(4, 2), {}) == 2 and actions[2].power == 100 and actions[2].angle > 0
    assert keeper.act(one_hot(3), {}) == 2
    assert keeper.act(one_hot(0, 4), {}) == 5 and actions[5].angle < 0
    # the middle bin: the gentlest dash left, then right, turn after turn
    keeper = build_agent("angle-bin", "keeper", env, 0)
    assert [keeper.act(one_hot(2, d), {}) for d in range(4)] == [0, 3, 0, 3]


def test_other_bin_counts_follow_the_observation():
    options = {"angle_bins": 3, "distance_bins": [0.0, 5.0, 20.0]}
    env = raw_env(preset="hfo_code", keeper_observation="thesis", observation_options=options)
    keeper = build_agent("angle-bin", "keeper", env, 0)
    assert keeper.n_distance == 2 and keeper.middle == 1
    assert keeper.act(one_hot(2, 1, 3, 2), {}) == 2
    assert keeper.act(one_hot(0, 1, 3, 2), {}) == 5


def test_refuses_an_observation_without_bins():
    env = raw_env(preset="hfo_code", keeper_observation="kinematic")
    with pytest.raises(ValueError, match="keeper_observation 'thesis'"):
        build_agent("angle-bin", "keeper", env, 0)
