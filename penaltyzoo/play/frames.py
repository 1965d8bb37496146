"""Playing penalties into frames and saving them: an animated GIF or a PNG strip."""

from __future__ import annotations

from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.aec import KEEPER, KICKER
from penaltyzoo.play.agent import Agent


def play_frames(env, keeper: Agent, kicker: Agent, trials: int, seed: int
                ) -> tuple[list[list[np.ndarray]], list[dict[str, Any]]]:
    """Frames of each of ``trials`` penalties (env with render_mode rgb_array) and their records."""
    env = env.unwrapped
    if env.render_mode != "rgb_array":
        raise ValueError("play_frames needs an env made with render_mode='rgb_array'")
    all_frames, records = [], []
    for t in range(trials):
        env.reset(seed=trial_seed(seed, t))
        env.step(kicker.act(env.observe(KICKER), env.infos[KICKER]))
        frames = [env.render()]
        while not (env.terminations[KEEPER] or env.truncations[KEEPER]):
            env.step(keeper.act(env.observe(KEEPER), env.infos[KEEPER]))
            frames.append(env.render())
        record = env.infos[KEEPER]["record"]
        keeper.end_trial(record)
        kicker.end_trial(record)
        all_frames.append(frames)
        records.append(record)
    return all_frames, records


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
