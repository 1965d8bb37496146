"""What a frame says: the shot's number, its outcome and a legend, checked without a
screenshot (the labelled frame differs from the unlabelled one where the label sits, and only
there), a ball big enough to see, and a ball that stays on the canvas when it flies wide."""

from __future__ import annotations

import importlib.util

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo import build_agent
from penaltyzoo.envs.render import BALL_MIN_PX, Renderer
from penaltyzoo.play.frames import play_frames

pytestmark = pytest.mark.skipif(importlib.util.find_spec("pygame") is None,
                                reason="pygame (the render extra) is not installed")


def _finished_sim(preset="hfo", seed=0):
    env = penaltyzoo.raw_env(preset=preset, noise=False)
    env.reset(seed=seed)
    env.step(np.array([12.0, 40.0], np.float32))
    while env.agents:
        env.step(None if env.terminations[env.agent_selection] else 0)
    assert env.sim.outcome is not None
    return env


def _inside(mask: np.ndarray, rect) -> np.ndarray:
    box = np.zeros_like(mask)
    box[rect.top:rect.bottom, rect.left:rect.right] = True
    return mask & box


def test_the_label_changes_the_frame_where_it_sits_and_only_there():
    env = _finished_sim()
    plain = Renderer(env.preset, "rgb_array", labels=False).draw(env.sim)
    renderer = Renderer(env.preset, "rgb_array")
    labelled = renderer.draw(env.sim)
    changed = np.any(labelled != plain, axis=2)
    rects = renderer.labels.rects
    assert _inside(changed, rects["outcome"]).sum() > 30      # the outcome's word is drawn
    assert _inside(changed, rects["legend"]).sum() > 30
    outside = changed & ~_inside(np.ones_like(changed), rects["header"]) \
        & ~_inside(np.ones_like(changed), rects["legend"])
    assert not outside.any()                                 # the drawing itself is untouched


def test_the_outcome_and_the_shot_number_are_in_the_words():
    env = _finished_sim()
    renderer = Renderer(env.preset, "rgb_array")
    first = renderer.draw(env.sim)
    rect = renderer.labels.rects["outcome"]
    env.sim.outcome = "goal" if env.sim.outcome != "goal" else "save"
    other = Renderer(env.preset, "rgb_array").draw(env.sim)
    assert _inside(np.any(first != other, axis=2), rect).any()
    env.reset(seed=1)                                        # the next shot: shot 2
    env.step(np.array([-12.0, 40.0], np.float32))
    renderer.draw(env.sim)
    assert renderer.shot == 2


def test_a_gif_of_four_penalties_counts_its_shots():
    env = penaltyzoo.raw_env(render_mode="rgb_array")
    keeper, kicker = build_agent("oracle", "keeper", env, 0), build_agent("spread", "kicker",
                                                                           env, 1)
    frames, records = play_frames(env, keeper, kicker, 3, 0)
    assert env._renderer.shot == 3 and len(frames) == len(records) == 3


def _ball_pixels(frame: np.ndarray, renderer: Renderer) -> np.ndarray:
    white = np.all(frame >= 245, axis=2)
    return white & ~_inside(np.ones_like(white), renderer.labels.rects["legend"])


@pytest.mark.parametrize("preset", ["hfo", "spl"])
def test_the_ball_is_big_enough_to_see(preset):
    env = _finished_sim(preset)
    renderer = Renderer(env.preset, "rgb_array")
    ys, xs = np.nonzero(_ball_pixels(renderer.draw(env.sim), renderer))
    assert xs.max() - xs.min() + 1 >= 2 * BALL_MIN_PX - 2 >= 8    # white inside its outline


def test_a_ball_past_the_edge_is_drawn_at_the_edge():
    env = _finished_sim("spl")
    renderer = Renderer(env.preset, "rgb_array")
    for x, y in ((0.5, 2.7), (0.5, -2.7), (3.0, 0.0), (-2.0, 0.0)):     # all past the view
        env.sim.place_ball(x, y)
        assert _ball_pixels(renderer.draw(env.sim), renderer).sum() > 20


def test_a_parried_spl_ball_stays_on_the_canvas():
    env = penaltyzoo.raw_env(render_mode="rgb_array", preset="spl")
    keeper, kicker = build_agent("oracle", "keeper", env, 0), build_agent("spread", "kicker",
                                                                           env, 1)
    for seed in range(40):          # one trial at a time: a trial's frames are megabytes
        frames, records = play_frames(env, keeper, kicker, 1, seed)
        if records[0]["outcome"] == "parried":
            break
    else:
        pytest.fail("no parried ball in 40 spl trials")
    for frame in frames[0]:
        assert _ball_pixels(frame, env._renderer).sum() > 20, "the ball left the canvas"
