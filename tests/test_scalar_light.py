"""The scalar path's shortcuts keep the numbers of the long way: the trail is kept only where
it is drawn, a box shot inside the box is the one the numpy checks give, the thesis encoder's
cached rows are the one-hot vectors it encodes."""

from __future__ import annotations

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo.envs.inputs import box_shot
from penaltyzoo.sim.state import SimState


def _play(env) -> None:
    env.reset(seed=3)
    env.step(env.action_space(penaltyzoo.KICKER).sample())
    for _ in range(5):
        env.step(0)


def test_trail_is_kept_only_when_rendering():
    plain = penaltyzoo.raw_env()
    _play(plain)
    drawn = penaltyzoo.raw_env(render_mode="rgb_array")
    _play(drawn)
    assert len(plain.sim.trail) == 1
    assert len(drawn.sim.trail) == drawn.sim.cycle + 1


@pytest.mark.parametrize("action", [[0.0, 0.0], [-12.5, 40.0], [30.0, 100.0], [7.25, 1e-3]])
def test_box_shot_inside_the_box_is_the_checked_one(action):
    space = penaltyzoo.raw_env(kicker_actions="box").action_space(penaltyzoo.KICKER)
    fast = box_shot(np.array(action, np.float32), space)
    slow = box_shot([float(np.float32(a)) for a in action], space)      # a list: numpy's path
    assert fast == slow
    assert all(type(x) is float for x in fast)


def test_box_shot_refuses_what_it_refused():
    space = penaltyzoo.raw_env(kicker_actions="box").action_space(penaltyzoo.KICKER)
    for bad in ([np.nan, 40.0], [0.0, np.inf], [float(space.high[0]) + 1.0, 10.0]):
        with pytest.raises(ValueError):
            box_shot(np.array(bad, np.float32), space)


def test_thesis_encoding_is_a_fresh_one_hot():
    enc = penaltyzoo.raw_env().keeper_obs
    state = SimState(5.0, 1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0)
    a, d = enc.bins(state)
    obs = enc.encode(state)
    want = np.zeros(enc.space.shape, np.float32)
    want[a * enc.n_distance + d] = 1.0
    assert obs.dtype == np.float32 and np.array_equal(obs, want)
    obs[:] = 7.0                                   # a caller's writes do not reach the cache
    assert np.array_equal(enc.encode(state), want)
