"""The scalar path's shortcuts keep the numbers of the long way: the trail is kept only where
it is drawn, a box shot inside the box is the one the numpy checks give, the thesis encoder's
cached rows are the one-hot vectors it encodes, the clips in Python floats give np.clip's
float32 arrays, and the post sweep asks pymunk of every path that can reach a post."""

from __future__ import annotations

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo.envs.inputs import box_shot
from penaltyzoo.play.agent import build_agent
from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import make_preset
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


def test_scripted_shots_are_the_clipped_ones():
    env = penaltyzoo.raw_env(kicker_actions="box", max_shot_angle=25.0)
    kicker = build_agent("spread", "kicker", env, 0, angle_range=[-20, 20])
    assert type(kicker).__name__ == "SpreadKicker"
    space = env.action_space(penaltyzoo.KICKER)
    rng = np.random.default_rng(1)
    for angle in [*rng.uniform(-60.0, 60.0, 500), 25.0, -25.0, 1e-9, -0.0, np.nan]:
        power = float(rng.uniform(0.0, 150.0))
        want = np.array([float(np.clip(angle, space.low[0], space.high[0])),
                         min(power, float(space.high[1]))], np.float32)
        got = kicker.shot(float(angle), power)
        assert got.dtype == np.float32
        np.testing.assert_array_equal(got, want)
        assert np.signbit(got[0]) == np.signbit(want[0])


def test_kicker_observation_is_the_clipped_one():
    enc = penaltyzoo.raw_env().kicker_obs
    p = enc.preset
    rng = np.random.default_rng(2)
    for kx, ky in [*rng.uniform(-40.0, 40.0, (500, 2)), (0.0, -0.0), (np.nan, 1.0)]:
        state = SimState(0.0, 0.0, 0.0, 0.0, float(kx), float(ky), 0.0, 0.0)
        want = np.clip(np.array([kx / p.penalty_distance, ky / p.half_goal, enc.run_up],
                                np.float32), -1.0, 1.0)
        got = enc.encode(state)
        assert got.dtype == np.float32
        np.testing.assert_array_equal(got, want)
        assert np.array_equal(np.signbit(got), np.signbit(want))


@pytest.mark.parametrize("preset", ["hfo", "spl"])
def test_the_post_cull_skips_no_hit(preset):
    # every path near the goal line: the simulator's post sweep against pymunk asked every time
    sim = Simulator(make_preset(preset), noise=False)
    p = sim.preset
    rng = np.random.default_rng(3)
    hits = 0
    for _ in range(4000):
        post_y = p.half_goal * rng.choice([-1.0, 1.0])
        sim.bx, sim.by = rng.uniform(-0.3, 0.6), post_y + rng.uniform(-0.6, 0.6)
        bv = (rng.uniform(-1.5, 0.5), rng.uniform(-0.8, 0.8))
        want = 1.0, None
        for hit in sim.space.segment_query((sim.bx, sim.by), (sim.bx + bv[0], sim.by + bv[1]),
                                           p.ball_radius, sim._post_filter):
            nx, ny = hit.normal
            if hit.alpha < want[0] and bv[0] * nx + bv[1] * ny < 0.0:
                want = hit.alpha, "post"
        assert sim._post_sweep(bv) == want
        hits += want[1] == "post"
    assert hits > 100                       # the paths do reach the posts
