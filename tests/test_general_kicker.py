"""The general kicker aims at the goal mouth from wherever the ball lies, rolling or not."""

from __future__ import annotations

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo.play.agent import build_agent, make_agent


@pytest.mark.parametrize("preset", ["general", "general_moving"])
def test_its_noise_free_shots_cross_the_line_inside_the_mouth(preset):
    env = penaltyzoo.raw_env(preset=preset, noise=False, keeper_observation="kinematic_wide")
    kicker = build_agent("general", "kicker", env, seed=3, power_range=[100, 100])
    crossings = []
    for seed in range(12):
        env.reset(seed=seed)
        env.sim.place_keeper(-2.0, 30.0)           # out of the way
        shot = kicker.act(None, {"state": env.sim.state()})
        env.step(shot)
        while not env.sim.done:
            env.step(np.int64(0))
            env.sim.place_keeper(-2.0, 30.0)
        crossings.append(env.sim.crossing_y)
    assert np.all(np.abs(crossings) < env.preset.half_goal - 0.3)
    assert np.std(crossings) > 1.0                 # spread across the mouth, not one point


def test_bad_options_are_named():
    with pytest.raises(ValueError, match="power_range"):
        make_agent("general", "kicker", power_range=[0, 50])
    with pytest.raises(ValueError, match="margin"):
        build_agent("general", "kicker", penaltyzoo.raw_env(), margin=9.0)
