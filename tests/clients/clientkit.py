"""What the client tests share: a keeper's save rate, measured the same way for every library
(the parallel env, a kicker aiming uniformly over its aims, fresh seeds), and a random keeper's
to beat."""

from __future__ import annotations

import os
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np
import torch

import penaltyzoo
from penaltyzoo import KEEPER, KICKER
from penaltyzoo.analysis.stats import wilson_interval

# Tiny networks on a shared 2-core machine: torch's OpenMP threads spin against any other load
# and make each small forward about 10x slower.
torch.set_num_threads(1)

EVAL_SEED = 10_000       # far from every training seed
EVAL_TRIALS = 300


def save_rate(act: Callable[[Any, dict], int], trials: int = EVAL_TRIALS, seed: int = EVAL_SEED,
              **env_kwargs: Any) -> dict[str, Any]:
    """The save rate of keeper policy ``act(observation, info) -> action`` over ``trials``
    trials of the parallel env (``env_kwargs``, ``kicker_actions="aim"``), with its Wilson 95%
    interval."""
    env = penaltyzoo.parallel_env(**{**env_kwargs, "kicker_actions": "aim"})
    rng = np.random.default_rng(seed)
    saves = 0
    for t in range(trials):
        obs, infos = env.reset(seed=seed + t)
        kick = int(rng.integers(env.n_shots))
        while env.agents:
            obs, _, _, _, infos = env.step({KICKER: kick, KEEPER: int(act(obs[KEEPER],
                                                                          infos[KEEPER]))})
            kick = env.wait_index
        saves += env.last_record["outcome"] == "save"
    low, high = wilson_interval(saves, trials)
    return {"rate": saves / trials, "low": float(low), "high": float(high), "n": trials}


def random_keeper(seed: int = 1, n_actions: int = 6) -> Callable[[Any, dict], int]:
    rng = np.random.default_rng(seed)
    return lambda obs, info: int(rng.integers(n_actions))


def assert_beats_random(trained: dict[str, Any], **env_kwargs: Any) -> None:
    """The trained keeper's interval lies wholly above a random keeper's."""
    rand = save_rate(random_keeper(), **env_kwargs)
    print(f"trained {trained['rate']:.3f} [{trained['low']:.3f}, {trained['high']:.3f}], "
          f"random {rand['rate']:.3f} [{rand['low']:.3f}, {rand['high']:.3f}]")
    assert trained["low"] > rand["high"], (trained, rand)


def event_files(folder: str | os.PathLike) -> list[Path]:
    return list(Path(folder).rglob("events.out.tfevents*"))
