"""The batched engine's speed: ``Keeper-v0`` as a Gymnasium vector env of N games
(``gym.make_vec(..., vectorization_mode="vector_entry_point")``) against the single
``Keeper-v0``, random keepers and the default kicker (``spread``), in one run, as a ratio of
env steps per second (CPU time), the same through the numpy methods the compiled cycle
replaced (``fused=False``) and the self-play ``BatchedPenalty.step``; and numba's compile time
of the kernel, cold (an empty cache) and from its on-disk cache (what every later process
pays), each in a fresh process.

    python benchmarks/batched_speed.py                 # N = 1024, the issue's target: >= 150x
    python benchmarks/batched_speed.py --num-envs 256 --scalar-steps 20000
"""

from __future__ import annotations

import argparse
import json
import os
import subprocess
import sys
import tempfile
import time

import gymnasium as gym
import numpy as np

import penaltyzoo  # noqa: F401  (registers the envs)
from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.sim.batched import jit

TARGET_RATIO = 150.0
_FIRST_CALL = ("import time; t = time.process_time();"
               "from penaltyzoo.sim.batched.engine import BatchedSimulator;"
               "from penaltyzoo.sim.presets import HFO;"
               "s = BatchedSimulator(HFO, 4); s.set_shot(0.0, 40.0); s.step(100.0, 90.0);"
               "print(time.process_time() - t)")


def first_call_seconds(cache_dir: str) -> float:
    """CPU seconds of a fresh process's first batched step (import + compile or cache load)."""
    env = {**os.environ, "NUMBA_CACHE_DIR": cache_dir}
    out = subprocess.run([sys.executable, "-c", _FIRST_CALL], env=env, check=True,
                         capture_output=True, text=True)
    return float(out.stdout.strip().splitlines()[-1])


def scalar_steps_per_second(steps: int, seed: int = 0) -> float:
    env = gym.make("penaltyzoo/Keeper-v0")
    actions = np.random.default_rng(seed).integers(env.action_space.n, size=steps).tolist()
    env.reset(seed=seed)
    t = time.process_time()
    for a in actions:
        _, _, terminated, truncated, _ = env.step(a)
        if terminated or truncated:
            env.reset()
    return steps / (time.process_time() - t)


def batched_steps_per_second(num_envs: int, calls: int, seed: int = 0,
                             fused: bool = True) -> float:
    vec = gym.make_vec("penaltyzoo/Keeper-v0", num_envs=num_envs,
                       vectorization_mode="vector_entry_point")
    vec.games.fused = fused
    n_actions = vec.single_action_space.n
    actions = np.random.default_rng(seed).integers(n_actions, size=(calls + 20, num_envs))
    vec.reset(seed=seed)
    for a in actions[:20]:                       # warm: compiled, caches touched
        vec.step(a)
    t = time.process_time()
    for a in actions[20:]:
        vec.step(a)
    return calls * num_envs / (time.process_time() - t)


def self_play_steps_per_second(num_envs: int, calls: int, seed: int = 0,
                               fused: bool = True) -> float:
    """``BatchedPenalty.step`` (both roles' actions as arrays, random), game-cycles a second."""
    game = BatchedPenalty(num_envs)
    game.fused = fused
    rng, box = np.random.default_rng(seed), game.kicker_space
    kicks = rng.uniform(box.low, box.high, (calls + 20, num_envs, 2)).astype(box.dtype)
    keeps = rng.integers(game.keeper_space.n, size=(calls + 20, num_envs))
    game.reset(seed=seed)
    for k, a in zip(kicks[:20], keeps[:20], strict=True):
        game.step(k, a)
    t = time.process_time()
    for k, a in zip(kicks[20:], keeps[20:], strict=True):
        game.step(k, a)
    return calls * num_envs / (time.process_time() - t)


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    ap.add_argument("--num-envs", type=int, default=1024)
    ap.add_argument("--calls", type=int, default=300, help="vector env steps timed")
    ap.add_argument("--scalar-steps", type=int, default=30000)
    ap.add_argument("--json", action="store_true", help="print the figures as JSON")
    args = ap.parse_args()
    with tempfile.TemporaryDirectory() as cache:
        cold = first_call_seconds(cache)
        cached = first_call_seconds(cache)
    scalar = scalar_steps_per_second(args.scalar_steps)
    batched = batched_steps_per_second(args.num_envs, args.calls)
    unfused = batched_steps_per_second(args.num_envs, args.calls, fused=False)
    self_play = self_play_steps_per_second(args.num_envs, args.calls)
    self_unfused = self_play_steps_per_second(args.num_envs, args.calls, fused=False)
    ratio = batched / scalar
    figures = {"numba": jit.ENABLED, "num_envs": args.num_envs,
               "scalar_steps_per_s": round(scalar), "batched_steps_per_s": round(batched),
               "batched_numpy_methods_steps_per_s": round(unfused),
               "self_play_steps_per_s": round(self_play),
               "self_play_numpy_methods_steps_per_s": round(self_unfused),
               "ratio": round(ratio, 1), "self_play_ratio": round(self_play / scalar, 1),
               "target_ratio": TARGET_RATIO,
               "first_call_cold_s": round(cold, 2), "first_call_cached_s": round(cached, 2)}
    if args.json:
        print(json.dumps(figures))
        return
    print(f"numba: {'on' if jit.ENABLED else 'off (the pure-Python kernel)'}")
    print(f"first batched step in a fresh process: {cold:.2f} s CPU with an empty numba cache "
          f"(the compile), {cached:.2f} s from the cache")
    print(f"Keeper-v0 single:            {scalar:12,.0f} steps/s")
    print(f"Keeper-v0 vector, N={args.num_envs:<5d}:  {batched:12,.0f} steps/s "
          f"({unfused:,.0f} through the numpy methods, fused=False: "
          f"{batched / unfused:.1f}x faster fused)")
    print(f"self-play BatchedPenalty.step, N={args.num_envs}: {self_play:12,.0f} game-cycles/s, "
          f"{self_play / scalar:.1f}x Keeper-v0 single ({self_unfused:,.0f} fused=False: "
          f"{self_play / self_unfused:.1f}x)")
    verdict = "meets" if ratio >= TARGET_RATIO else "misses"
    print(f"ratio {ratio:.1f}x ({verdict} the target of {TARGET_RATIO:g}x)")


if __name__ == "__main__":
    main()
