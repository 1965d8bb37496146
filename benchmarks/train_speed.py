"""Training speed of the thesis-shaped experiment beside the bare environment, in the same run.

Prints env steps and trials per second of DQN training (configs/thesis-shaped.toml, and the
beyond-shaped keeper for comparison), the wall-clock time and trials to 25 saves in a row
(median over seeds), and the bare environment's own steps per second (the same env, a fixed
kick and random keeper actions, no agent).  Target: training at no less than half the bare
environment's speed.  The thesis needed 813 trials on average.

    python benchmarks/train_speed.py --seeds 5
"""

from __future__ import annotations

import argparse
import json
import statistics
import time
from pathlib import Path

import numpy as np

from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import KEEPER, raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import Match
from penaltyzoo.train.config import load_config

ROOT = Path(__file__).resolve().parents[1]
THESIS_TRIALS = 813


def bare_env_speed(env_kwargs: dict, steps: int) -> float:
    """Steps per second of the env alone: a fixed kick, then random keeper actions."""
    env = raw_env(**env_kwargs)
    actions = np.random.default_rng(0).integers(0, env.action_space(KEEPER).n, steps).tolist()
    kick = np.array([10.0, 40.0], np.float32)
    done, trial = 0, 0
    t0 = time.perf_counter()
    while done < steps:
        env.reset(seed=trial)
        trial += 1
        env.step(kick)
        while not (env.terminations[KEEPER] or env.truncations[KEEPER]) and done < steps:
            env.observe(KEEPER)
            env.step(actions[done])
            done += 1
    return done / (time.perf_counter() - t0)


def train(config: Path, seed: int, budget: int) -> dict:
    cfg = load_config(config)
    env = raw_env(**cfg.env)
    keeper = build_agent(cfg.keeper.spec, "keeper", env, seed, **cfg.keeper.args)
    kick = cfg.phases[0].kicker
    match = Match(env, keeper, build_agent(kick.spec, "kicker", env, derive_seed(seed, "kicker"),
                                           **kick.args))
    k = cfg.phases[0].promotion.k
    steps = streak = 0
    criterion = criterion_s = None
    t0 = time.perf_counter()
    for t in range(budget):
        record = match.play(trial_seed(seed, t))
        steps += record["keeper_steps"]
        streak = streak + 1 if record["outcome"] == "save" else 0
        if streak >= k and criterion is None:
            criterion, criterion_s = t + 1, time.perf_counter() - t0
    wall = time.perf_counter() - t0
    return {"seed": seed, "steps_per_s": steps / wall, "trials_per_s": budget / wall,
            "criterion_trials": criterion, "criterion_seconds": criterion_s}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--seeds", type=int, default=5)
    parser.add_argument("--budget", type=int, default=1500, help="trials per training run")
    parser.add_argument("--bare-steps", type=int, default=100_000)
    args = parser.parse_args()
    out = {}
    for name in ("thesis-shaped", "beyond-shaped"):
        config = ROOT / "configs" / f"{name}.toml"
        bare = bare_env_speed(load_config(config).env, args.bare_steps)
        runs = [train(config, s, args.budget) for s in range(1, args.seeds + 1)]
        speed = statistics.median(r["steps_per_s"] for r in runs)
        passed = [r for r in runs if r["criterion_trials"] is not None]
        med_trials = statistics.median(r["criterion_trials"] for r in passed) if passed else None
        med_s = statistics.median(r["criterion_seconds"] for r in passed) if passed else None
        ratio = speed / bare
        # the target is the thesis's training; beyond-shaped (4 updates of 64 a step) is shown
        # for comparison
        verdict = (f"target >= 0.5: {'PASS' if ratio >= 0.5 else 'MISS'}"
                   if name == "thesis-shaped" else "no target")
        print(f"{name}: bare env {bare:,.0f} steps/s; training {speed:,.0f} steps/s, "
              f"{statistics.median(r['trials_per_s'] for r in runs):,.1f} trials/s; "
              f"ratio {ratio:.2f} ({verdict})")
        print(f"  25 in a row: {len(passed)}/{len(runs)} seeds within {args.budget} trials; "
              f"median {med_trials} trials, {med_s if med_s is None else round(med_s, 2)} s "
              f"(thesis: {THESIS_TRIALS} trials)")
        out[name] = {"bare_steps_per_s": bare, "train_steps_per_s": speed, "ratio": ratio,
                     "passed": len(passed), "seeds": len(runs),
                     "median_criterion_trials": med_trials, "median_criterion_s": med_s}
    print(json.dumps(out))


if __name__ == "__main__":
    main()
