"""Rendering: rgb_array frames, and human mode on SDL's dummy driver (set in conftest)."""

from __future__ import annotations

import os

import numpy as np
import pytest

import penaltyzoo

pytest.importorskip("pygame")

KICKER, KEEPER = penaltyzoo.KICKER, penaltyzoo.KEEPER


def test_sdl_drivers_are_dummy():
    assert os.environ["SDL_VIDEODRIVER"] == "dummy"
    assert os.environ["SDL_AUDIODRIVER"] == "dummy"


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
