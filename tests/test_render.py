"""Rendering: rgb_array frames, human mode on SDL's dummy driver (set in conftest), and the
env without pygame (an optional dependency, the ``render`` extra)."""

from __future__ import annotations

import importlib.util
import os
import subprocess
import sys

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo.play.frames import FrameRecorder, play_frames
from penaltyzoo.play.match import Match

KICKER, KEEPER = penaltyzoo.KICKER, penaltyzoo.KEEPER
needs_pygame = pytest.mark.skipif(importlib.util.find_spec("pygame") is None,
                                  reason="pygame (the render extra) is not installed")

WITHOUT_PYGAME = """
import sys
sys.modules["pygame"] = None                 # as if not installed: `import pygame` fails
import penaltyzoo
from penaltyzoo.envs.render import Renderer
e = penaltyzoo.env(render_mode="rgb_array")
e.reset(seed=0)
e.step([0.0, 40.0])
e.step(0)                                    # playing needs no pygame
try:
    e.render()
except ImportError as err:
    assert "penaltyzoo[render]" in str(err), err
else:
    raise SystemExit("render() without pygame must raise an ImportError naming the extra")
"""


def test_the_env_loads_and_plays_without_pygame_and_says_what_drawing_needs():
    subprocess.run([sys.executable, "-c", WITHOUT_PYGAME], check=True, timeout=120)


def test_importing_the_package_does_not_import_pygame():
    code = "import sys, penaltyzoo, penaltyzoo.envs.render; assert 'pygame' not in sys.modules"
    subprocess.run([sys.executable, "-c", code], check=True, timeout=120)


@needs_pygame
def test_sdl_drivers_are_dummy():
    assert os.environ["SDL_VIDEODRIVER"] == "dummy"
    assert os.environ["SDL_AUDIODRIVER"] == "dummy"


@needs_pygame
@pytest.mark.parametrize("preset", ["hfo", "spl"])
def test_rgb_array_frames_are_uint8_images_that_follow_the_ball(preset):
    e = penaltyzoo.env(render_mode="rgb_array", preset=preset, noise=False,
                       keeper_actions="thesis6_stay")
    e.reset(seed=0)
    first = e.render()
    assert isinstance(first, np.ndarray) and first.dtype == np.uint8
    assert first.ndim == 3 and first.shape[2] == 3 and first.shape[0] > 100
    kept = first.copy()
    e.step(np.array([15.0, 40.0], np.float32))
    frames = [first]
    for _ in range(4):
        e.step(6)                                  # stay: only the ball moves
        frames.append(e.render())
    for a, b in zip(frames, frames[1:], strict=False):
        assert a.shape == b.shape
        assert np.any(a != b), "the frame must change as the ball moves"
    # frames are copies: drawing later ones did not change an earlier one
    assert np.array_equal(first, kept)
    # the ball is drawn in white: the frame has white pixels, moving from frame to frame
    white = [np.argwhere(np.all(f >= 245, axis=2)).mean(axis=0) for f in frames]
    assert all(np.linalg.norm(w1 - w0) > 0.5 for w0, w1 in zip(white, white[1:], strict=False))
    e.close()


@needs_pygame
def test_human_mode_returns_none_on_the_dummy_driver():
    e = penaltyzoo.env(render_mode="human")
    e.unwrapped.metadata = {**e.unwrapped.metadata, "render_fps": 10_000}
    e.reset(seed=0)                       # human mode draws on reset and on every step
    assert e.render() is None
    e.step(np.array([0.0, 40.0], np.float32))
    e.step(0)
    assert e.render() is None
    e.close()
    e.close()                              # closing twice is harmless


def test_render_without_a_mode_warns_and_returns_none():
    e = penaltyzoo.env()
    e.reset(seed=0)
    with pytest.warns(UserWarning, match="render_mode"):
        assert e.render() is None


@needs_pygame
def test_play_frames_draws_the_kick_and_every_keeper_step_through_a_hook():
    env = penaltyzoo.env(render_mode="rgb_array", max_cycles=12)
    keeper = penaltyzoo.build_agent("oracle", "keeper", env, 0)
    kicker = penaltyzoo.build_agent("spread", "kicker", env, 1)
    frames, records = play_frames(env, keeper, kicker, 2, seed=3)
    assert [len(f) for f in frames] == [r["keeper_steps"] + 1 for r in records]
    assert all(f.dtype == np.uint8 for trial in frames for f in trial)
    # the same recorder on any match: the frames follow the trials it plays
    recorder = FrameRecorder()
    match = Match(env, keeper, kicker, hooks=[recorder])
    again = [match.play(s, learn=False) for s in (3, 4)]
    assert len(recorder.trials) == 2
    assert [len(f) for f in recorder.trials] == [r["keeper_steps"] + 1 for r in again]


def test_frames_need_an_rgb_array_env():
    env = penaltyzoo.env()
    agents = (penaltyzoo.build_agent("still", "keeper", env), penaltyzoo.build_agent(
        "fixed", "kicker", env))
    with pytest.raises(ValueError, match="render_mode='rgb_array'.*None"):
        play_frames(env, *agents, 1, seed=0)
