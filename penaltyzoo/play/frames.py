"""Playing penalties into frames and saving them: an animated GIF or a PNG strip."""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np
from pettingzoo import AECEnv

from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.loop import Step, Trial, TrialHook
from penaltyzoo.play.match import Match


def _check_rgb_array(env: AECEnv) -> None:
    if env.unwrapped.render_mode != "rgb_array":
        raise ValueError("frames need an env made with render_mode='rgb_array', got "
                         f"render_mode={env.unwrapped.render_mode!r}")


class FrameRecorder(TrialHook):
    """A trial hook that draws a frame after the kick and after every keeper step:
    ``trials`` holds each finished trial's frames (the env needs render_mode 'rgb_array')."""

    def __init__(self) -> None:
        self.trials: list[list[np.ndarray]] = []
        self._frames: list[np.ndarray] = []

    def on_kick(self, trial: Trial) -> None:
        _check_rgb_array(trial.env)
        self._frames = [trial.env.render()]

    def on_step(self, trial: Trial, step: Step) -> None:
        self._frames.append(trial.env.render())

    def on_end(self, trial: Trial, record: Mapping[str, Any]) -> None:
        self.trials.append(self._frames)


def play_frames(env: AECEnv, keeper: Agent, kicker: Agent, trials: int, seed: int
                ) -> tuple[list[list[np.ndarray]], list[dict[str, Any]]]:
    """Frames of each of ``trials`` penalties (env with render_mode rgb_array) and their records;
    nobody learns."""
    _check_rgb_array(env)
    recorder = FrameRecorder()
    match = Match(env, keeper, kicker, hooks=[recorder])
    records = [match.play(trial_seed(seed, t), learn=False) for t in range(trials)]
    return recorder.trials, records


def save_frames(trials: list[list[np.ndarray]], path: str | Path, fps: int = 10) -> Path:
    """``.gif``: every frame of every trial, with a pause after each; ``.png``: a strip of each
    trial's last frame side by side."""
    from PIL import Image

    path = Path(path)
    if path.suffix.lower() not in (".gif", ".png"):
        raise ValueError(f"render output must end in .gif or .png, got {path.name!r}")
    if not trials or not all(trials):
        raise ValueError("no frames to save")
    path.parent.mkdir(parents=True, exist_ok=True)
    if path.suffix.lower() == ".png":
        strip = np.concatenate([frames[-1] for frames in trials], axis=1)
        Image.fromarray(strip).save(path)
        return path
    images, durations = [], []
    frame_ms = int(1000 / fps)
    for frames in trials:
        for i, frame in enumerate(frames):
            images.append(Image.fromarray(frame).convert("P", palette=Image.Palette.ADAPTIVE))
            durations.append(frame_ms * (8 if i == len(frames) - 1 else 1))
    images[0].save(path, save_all=True, append_images=images[1:], duration=durations, loop=0,
                   optimize=False)
    return path
