"""A Stable-Baselines3 DQN peer for the thesis keeper: the same protocol, an off-the-shelf learner.

SB3's DQN learns on ``penaltyzoo/Keeper-v0`` until ``streak`` saves in a row (trials to
criterion) or ``budget_trials`` trials, whichever comes first, and is then evaluated greedily on
a fresh, differently seeded env: the protocol of our own keeper, so the two compare directly.

    >>> from penaltyzoo.studies.sb3_peer import run_sb3
    >>> run_sb3("sb3-zoo-cartpole", seed=0, budget_trials=1500,
    ...         env_kwargs=dict(preset="hfo_code", keeper_observation="kinematic",
    ...                         keeper_reward="shaped"))             # doctest: +SKIP

:func:`run_peers` runs every variant under every seed in the package's process pool
(:func:`penaltyzoo.core.pool.process_pool`: spawned workers, one torch thread each).
Stable-Baselines3 is an optional dependency (``pip install 'penaltyzoo[sb3]'``), imported only
when a run starts.
"""

from __future__ import annotations

import os
import time
from collections.abc import Sequence
from typing import Any

import gymnasium as gym

from penaltyzoo.core.outcomes import MISSES
from penaltyzoo.core.pool import process_pool
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.infos import outcome_name
from penaltyzoo.play import gym_views  # noqa: F401  (registers penaltyzoo/Keeper-v0)

SB3_VARIANTS: dict[str, dict[str, Any]] = {
    # Every DQN argument at SB3's default (learning_starts=100, buffer 1e6, train_freq 4, ...).
    "sb3-default": {"policy": "MlpPolicy"},
    # rl-baselines3-zoo, repo DLR-RM/rl-baselines3-zoo, path hyperparams/dqn.yml, entry
    # "CartPole-v1" ("Almost Tuned"), as of commit ce95481b041fe5314c1b2f1a53940d169b9253fc
    # (also in hyperparams/python/dqn.py for seals/CartPole-v0).  Its n_timesteps (5e4) is
    # left out: the trial budget is ours.  An older revision of the file (commit 019107eb...,
    # lr 2.5e-4, batch 512, train_freq 16) predates the zoo's CHANGELOG entry "Updated DQN
    # hyperparameters on simpler gym env"; these are the updated values.
    "sb3-zoo-cartpole": {
        "policy": "MlpPolicy",
        "learning_rate": 2.3e-3,
        "batch_size": 64,
        "buffer_size": 100_000,
        "learning_starts": 1000,
        "gamma": 0.99,
        "target_update_interval": 10,
        "train_freq": 256,
        "gradient_steps": 128,
        "exploration_fraction": 0.16,
        "exploration_final_eps": 0.04,
        "policy_kwargs": {"net_arch": [256, 256]},
    },
}

ENV_ID = "penaltyzoo/Keeper-v0"
# SB3 sizes its exploration schedule by total_timesteps: a cap near the steps the trial budget
# takes (a trial of the hfo_code preset lasts about 16 cycles) makes it explore for the run it
# gets.
SB3_STEPS_PER_TRIAL = 16


def _import_sb3() -> Any:
    try:
        import stable_baselines3
    except ImportError as exc:  # an optional extra: say how to get it
        raise ImportError(
            "the SB3 peer needs Stable-Baselines3: pip install 'penaltyzoo[sb3]'") from exc
    return stable_baselines3


def _make_callback(base: type, budget_trials: int, streak: int) -> Any:
    """A BaseCallback that counts trials at episode ends and stops at criterion or budget."""

    class _TrialCallback(base):
        def __init__(self) -> None:
            super().__init__()
            self.trials = 0
            self.run = 0
            self.trials_to_criterion: int | None = None

        def _on_step(self) -> bool:
            for done, info in zip(self.locals["dones"], self.locals["infos"], strict=True):
                if not done:
                    continue
                self.trials += 1
                # "save" only, as our promotion rule counts by default (a parry is no save)
                self.run = self.run + 1 if outcome_name(info) == "save" else 0
                if self.run >= streak and self.trials_to_criterion is None:
                    self.trials_to_criterion = self.trials
            return self.trials_to_criterion is None and self.trials < budget_trials

    return _TrialCallback()


def _evaluate(model: Any, env_kwargs: dict[str, Any], seed: int, trials: int) -> dict[str, int]:
    """Greedy play over ``trials`` trials; the count of each outcome."""
    env = gym.make(ENV_ID, **env_kwargs)
    counts: dict[str, int] = {}
    try:
        # seed once: later resets continue the env's and the kicker's streams
        obs, _ = env.reset(seed=seed)
        for _ in range(trials):
            while True:
                action, _ = model.predict(obs, deterministic=True)
                obs, _, terminated, truncated, info = env.step(int(action))
                if terminated or truncated:
                    break
            outcome = outcome_name(info)
            counts[outcome] = counts.get(outcome, 0) + 1
            obs, _ = env.reset()
    finally:
        env.close()
    return counts


def run_sb3(variant: str, seed: int, env_kwargs: dict[str, Any], budget_trials: int,
            eval_trials: int = 1000, streak: int = 25, *,
            total_timesteps: int | None = None) -> dict[str, Any]:
    """Train SB3 DQN (``variant`` of :data:`SB3_VARIANTS`) to criterion or budget, then evaluate.

    ``total_timesteps`` is only a cap (the callback stops training) but SB3 scales its
    exploration schedule by it; the default, ``budget_trials * max_cycles``, can never cut a
    run short.  ``accuracy`` is the share of evaluation trials saved (outcome ``save``);
    ``save_rate_on_target`` is our analysis's ``save_rate`` (non-goals among shots not wide or
    off a post) and ``outcomes`` the evaluation's outcome counts.
    """
    if variant not in SB3_VARIANTS:
        raise ValueError(f"unknown SB3 variant {variant!r}; valid: {', '.join(SB3_VARIANTS)}")
    sb3 = _import_sb3()
    import torch
    from stable_baselines3.common.callbacks import BaseCallback

    threads = torch.get_num_threads()
    torch.set_num_threads(1)  # tiny networks: more threads only contend for the shared cores
    try:
        start = time.perf_counter()
        env = gym.make(ENV_ID, **env_kwargs)
        if total_timesteps is None:
            total_timesteps = budget_trials * env.unwrapped.game.max_cycles
        # seed= seeds torch, numpy, the action space and the env's first reset
        model = sb3.DQN(env=env, seed=seed, device="cpu", verbose=0, **SB3_VARIANTS[variant])
        callback = _make_callback(BaseCallback, budget_trials, streak)
        model.learn(total_timesteps=total_timesteps, callback=callback)
        model.get_env().close()
        train_seconds = time.perf_counter() - start
        counts = _evaluate(model, env_kwargs, derive_seed(seed, "sb3-eval"), eval_trials)
        wall_seconds = time.perf_counter() - start
    finally:
        torch.set_num_threads(threads)

    on_target = sum(n for o, n in counts.items() if o not in MISSES)
    goals = counts.get("goal", 0)
    return {
        "variant": variant,
        "seed": seed,
        "trials_to_criterion": callback.trials_to_criterion,
        "train_trials": callback.trials,
        "train_steps": int(model.num_timesteps),
        "accuracy": counts.get("save", 0) / eval_trials if eval_trials else float("nan"),
        "save_rate_on_target": (on_target - goals) / on_target if on_target else float("nan"),
        "outcomes": counts,
        "wall_seconds": wall_seconds,
        "train_seconds": train_seconds,
    }


def _peer_job(job: tuple[str, int, dict[str, Any], int]) -> dict[str, Any]:
    variant, seed, env_kwargs, budget = job
    return run_sb3(variant, seed, env_kwargs, budget_trials=budget, eval_trials=1000,
                   total_timesteps=budget * SB3_STEPS_PER_TRIAL)


def run_peers(seeds: Sequence[int], env_kwargs: dict[str, Any], budget_trials: int,
              workers: int | None = None) -> list[dict[str, Any]]:
    """Every variant of :data:`SB3_VARIANTS` under every seed (variant by variant), each to
    criterion or ``budget_trials`` then 1000 greedy trials, its exploration sized by
    :data:`SB3_STEPS_PER_TRIAL`; in ``workers`` spawned processes (default: one a core)."""
    jobs = [(v, s, dict(env_kwargs), budget_trials) for v in SB3_VARIANTS for s in seeds]
    with process_pool(workers or os.cpu_count() or 1) as pool:
        return list(pool.map(_peer_job, jobs))
