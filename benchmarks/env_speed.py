"""How fast is a penalty cycle?  Five loops in one run, each timed over ``--steps`` cycles:

a. bare:      the simulator's own pymunk ``Space`` stepped once per cycle, nothing else;
b. minimal:   the least any use of pymunk needs per cycle: set the two kinematic bodies'
              velocities, step the space, read their two positions (with pymunk's ordinary
              ``body.velocity = v``);
c. simulator: ``Simulator.step`` (rcssserver motion, sweeps, referee), with a new shot and a
              reset whenever a trial ends;
d. raw_env:   the AEC ``raw_env`` (kick, keeper cycles, dead steps, resets);
e. env:       ``penaltyzoo.env()`` (the OrderEnforcingWrapper) driven as an agent loop drives it:
              ``agent_iter`` / ``last()`` / ``step``, with resets.

And two floors, the same agent loop over an AEC env that does nothing (no physics, a fixed
observation, 16 keeper steps a trial, rewards accumulated as PettingZoo's API asks):

f. empty_pz:  through PettingZoo's own ``OrderEnforcingWrapper``;
g. empty_pzoo: through penaltyzoo's faster subclass of it (the wrapper ``env()`` uses).

The floors say what the API alone costs: (g) + (b) is the least any wrapped AEC env that steps
pymunk once a cycle can cost, before a line of physics.  (The simulator itself no longer crosses
into pymunk every cycle: it moves its kinematic bodies on its own floats, as Chipmunk would, and
asks pymunk's space only for the post sweeps.)

Then two ratios, each measured in this run in CPU time (``time.process_time``), the median of
``--ratio-repeat`` runs (default 5, at least 3) of ``--ratio-steps`` steps, the loops taking
turns:

- ``gym.make("penaltyzoo/Keeper-v0")``'s cost per step (random keeper actions, the default
  kicker, resets included) against ``gym.make("CartPole-v1")``'s: the issue's target is at most
  2x;
- ``penaltyzoo.env()``'s cost per agent step (each ``env.step`` of an ``agent_iter`` loop with
  random actions, dead steps and resets included) against PettingZoo's own ``rps_v2`` driven
  the same way: the target is to stay about 1x.

Every figure is per keeper cycle (the kick, the dead steps and the resets are counted in the time
of the loops that have them).  The issue's target is "env step <= 8 bare steps": (e) against (a).

    python benchmarks/env_speed.py --steps 100000
"""

from __future__ import annotations

import argparse
import json
import math
import platform
import statistics
import time

import gymnasium as gym
import numpy as np
import pymunk
from gymnasium import spaces
from pettingzoo import AECEnv
from pettingzoo.classic import rps_v2
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

import penaltyzoo
from penaltyzoo.envs.aec import _OrderEnforcingWrapper
from penaltyzoo.play import gym_views  # noqa: F401  (registers penaltyzoo/Keeper-v0)
from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import make_preset

TARGET_RATIO = 8.0
KEEPER_VS_CARTPOLE = 2.0


def _actions(n: int, n_actions: int, seed: int = 0) -> list[int]:
    return np.random.default_rng(seed).integers(n_actions, size=n).tolist()


def bench_bare(steps: int, preset) -> float:
    space = Simulator(preset).space
    dt = preset.cycle_seconds
    step = space.step
    t0 = time.perf_counter()
    for _ in range(steps):
        step(dt)
    return time.perf_counter() - t0


def bench_minimal(steps: int, preset) -> float:
    sim = Simulator(preset)
    space, ball, keeper = sim.space, sim.ball_body, sim.keeper_body
    dt = preset.cycle_seconds
    bv, kv = (-0.1, 0.0), (0.0, 0.01)
    t0 = time.perf_counter()
    for _ in range(steps):
        ball.velocity = bv
        keeper.velocity = kv
        space.step(dt)
        bx, by = ball.position
        kx, ky = keeper.position
    return time.perf_counter() - t0


def bench_simulator(steps: int, preset, shots: list[tuple[float, float]]) -> float:
    sim = Simulator(preset)
    rng = np.random.default_rng(0)
    table = penaltyzoo.raw_env().keeper_action_table
    actions = [table[a] for a in _actions(steps, len(table))]
    sim.reset(rng)
    sim.set_shot(*shots[0])
    trial = 0
    t0 = time.perf_counter()
    for action in actions:
        if sim.step(action.power, action.angle):
            trial += 1
            sim.reset(rng)
            sim.set_shot(*shots[trial % len(shots)])
    return time.perf_counter() - t0


def bench_raw_env(steps: int, shots) -> float:
    env = penaltyzoo.raw_env()
    actions = _actions(steps, env.action_space(penaltyzoo.KEEPER).n)
    kicks = [np.array(s, np.float32) for s in shots]
    env.reset(seed=0)
    trial, done = 0, 0
    t0 = time.perf_counter()
    while done < steps:
        agent = env.agent_selection
        if env.terminations[agent] or env.truncations[agent]:
            env.step(None)
            if not env.agents:
                trial += 1
                env.reset()
        elif agent == penaltyzoo.KICKER:
            env.step(kicks[trial % len(kicks)])
        else:
            env.step(actions[done])
            done += 1
    return time.perf_counter() - t0


def bench_env(steps: int, shots) -> float:
    env = penaltyzoo.env()
    actions = _actions(steps, env.action_space(penaltyzoo.KEEPER).n)
    kicks = [np.array(s, np.float32) for s in shots]
    env.reset(seed=0)
    trial, done = 0, 0
    t0 = time.perf_counter()
    while done < steps:
        for agent in env.agent_iter():
            _obs, _reward, terminated, truncated, _info = env.last()
            if terminated or truncated:
                action = None
            elif agent == penaltyzoo.KICKER:
                action = kicks[trial % len(kicks)]
            else:
                action = actions[done]
                done += 1
                if done == steps:
                    env.step(action)
                    break
            env.step(action)
        trial += 1
        env.reset()
    return time.perf_counter() - t0


class EmptyAEC(AECEnv):
    """Two agents, no physics: the API's bookkeeping and nothing else."""

    metadata = {"name": "empty_v0", "render_modes": []}

    def __init__(self) -> None:
        self.possible_agents = [penaltyzoo.KICKER, penaltyzoo.KEEPER]
        self._obs = np.zeros(9, np.float32)
        self._observation_space = spaces.Box(-1.0, 1.0, (9,), np.float32)
        self._action_space = spaces.Discrete(6)

    def observation_space(self, agent: str) -> spaces.Space:
        return self._observation_space

    def action_space(self, agent: str) -> spaces.Space:
        return self._action_space

    def observe(self, agent: str) -> np.ndarray:
        return self._obs

    def reset(self, seed: int | None = None, options: dict | None = None) -> None:
        self.agents = list(self.possible_agents)
        self.rewards = {a: 0.0 for a in self.agents}
        self._cumulative_rewards = {a: 0.0 for a in self.agents}
        self.terminations = {a: False for a in self.agents}
        self.truncations = {a: False for a in self.agents}
        self.infos = {a: {} for a in self.agents}
        self.agent_selection = penaltyzoo.KEEPER
        self.cycle = 0

    def step(self, action) -> None:
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        self.cycle += 1
        self._cumulative_rewards[agent] = 0.0
        if self.cycle >= 16:
            self.terminations = {a: True for a in self.agents}
        self.rewards[agent] = 1.0
        self._accumulate_rewards()


def bench_empty(steps: int, wrapper) -> float:
    env = wrapper(EmptyAEC())
    env.reset(seed=0)
    done = 0
    t0 = time.perf_counter()
    while done < steps:
        for _agent in env.agent_iter():
            _obs, _reward, terminated, truncated, _info = env.last()
            if terminated or truncated:
                env.step(None)
            else:
                env.step(0)
                done += 1
                if done == steps:
                    break
        env.reset()
    return time.perf_counter() - t0


def cpu_gym(env_id: str, steps: int) -> float:
    """CPU seconds of ``steps`` random steps of ``gym.make(env_id)``, resets included."""
    env = gym.make(env_id)
    env.action_space.seed(0)
    actions = _actions(steps, env.action_space.n)
    env.reset(seed=0)
    t0 = time.process_time()
    for action in actions:
        _obs, _reward, terminated, truncated, _info = env.step(action)
        if terminated or truncated:
            env.reset()
    seconds = time.process_time() - t0
    env.close()
    return seconds


def cpu_agent_steps(env: AECEnv, steps: int) -> float:
    """CPU seconds of ``steps`` agent steps (``env.step`` calls, dead steps included) of an
    ``agent_iter`` loop with random actions (each agent's space sampled, seeded), resets
    included."""
    env.reset(seed=0)
    for agent in env.possible_agents:
        env.action_space(agent).seed(0)
    done = 0
    t0 = time.process_time()
    while done < steps:
        for agent in env.agent_iter():
            _obs, _reward, terminated, truncated, _info = env.last()
            env.step(None if terminated or truncated else env.action_space(agent).sample())
            done += 1
            if done == steps:
                break
        env.reset()
    return time.process_time() - t0


def bench_ratios(steps: int, repeat: int) -> dict:
    """Keeper-v0 / CartPole-v1 per step and penaltyzoo.env() / rps_v2 per agent step: CPU
    time, the median of ``repeat`` runs taken in turns."""
    loops = {
        "keeper_v0": lambda: cpu_gym("penaltyzoo/Keeper-v0", steps),
        "cartpole_v1": lambda: cpu_gym("CartPole-v1", steps),
        "penaltyzoo_aec": lambda: cpu_agent_steps(penaltyzoo.env(), steps),
        "rps_v2": lambda: cpu_agent_steps(rps_v2.env(), steps),
    }
    runs: dict[str, list[float]] = {name: [] for name in loops}
    for _ in range(repeat):
        for name, run in loops.items():
            runs[name].append(run())
    us = {name: statistics.median(r) / steps * 1e6 for name, r in runs.items()}
    keeper = us["keeper_v0"] / us["cartpole_v1"]
    aec = us["penaltyzoo_aec"] / us["rps_v2"]
    print(f"CPU time per step, median of {repeat}, {steps} steps a run:")
    for name, value in us.items():
        print(f"  {name:<15} {value:>8.2f} us")
    verdict = "PASS" if keeper <= KEEPER_VS_CARTPOLE else "MISS"
    print(f"Keeper-v0 / CartPole-v1 per step: {keeper:.2f}x (target <= "
          f"{KEEPER_VS_CARTPOLE:g}x) -> {verdict}")
    print(f"penaltyzoo.env() / rps_v2 per agent step: {aec:.2f}x (about 1x: kept)")
    return {"cpu_us_per_step": {k: round(v, 3) for k, v in us.items()},
            "keeper_vs_cartpole": round(keeper, 3), "aec_vs_rps": round(aec, 3),
            "keeper_verdict": verdict}


def main(argv: list[str] | None = None) -> dict:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--steps", type=int, default=100_000, help="cycles per loop")
    parser.add_argument("--repeat", type=int, default=1,
                        help="time each loop this many times and keep the fastest")
    parser.add_argument("--ratio-steps", type=int, default=20_000,
                        help="steps per run of the two ratios (0: skip them)")
    parser.add_argument("--ratio-repeat", type=int, default=5,
                        help="runs of each ratio's loops; the median is kept (at least 3)")
    args = parser.parse_args(argv)
    if args.steps < 1 or args.repeat < 1:
        parser.error("--steps and --repeat must be positive")
    if args.ratio_steps < 0 or args.ratio_repeat < 3:
        parser.error("--ratio-steps must be 0 or more and --ratio-repeat at least 3")
    n = args.steps
    preset = make_preset("hfo")
    # the thesis's kicker: power 40 at whole degrees in [-30, 30]
    shots = [(float(a), 40.0) for a in np.random.default_rng(1).integers(-30, 31, size=64)]
    loops = {
        "bare": lambda: bench_bare(n, preset),
        "minimal": lambda: bench_minimal(n, preset),
        "simulator": lambda: bench_simulator(n, preset, shots),
        "raw_env": lambda: bench_raw_env(n, shots),
        "env": lambda: bench_env(n, shots),
        "empty_pz": lambda: bench_empty(n, OrderEnforcingWrapper),
        "empty_pzoo": lambda: bench_empty(n, _OrderEnforcingWrapper),
    }
    # round-robin, keeping each loop's fastest run: a burst of load elsewhere on the machine
    # then slows one run of every loop rather than every run of one loop
    seconds = {name: math.inf for name in loops}
    for _ in range(args.repeat):
        for name, run in loops.items():
            seconds[name] = min(seconds[name], run())
    us = {name: s / n * 1e6 for name, s in seconds.items()}
    print(f"penaltyzoo env speed: {n} cycles per loop, best of {args.repeat}; "
          f"python {platform.python_version()}, pymunk {pymunk.version}")
    print(f"{'loop':<11} {'steps/s':>12} {'us/step':>9} {'x bare':>8} {'x minimal':>10}")
    for name in loops:
        print(f"{name:<11} {n / seconds[name]:>12,.0f} {us[name]:>9.2f} "
              f"{us[name] / us['bare']:>8.2f} {us[name] / us['minimal']:>10.2f}")
    ratio = us["env"] / us["bare"]
    verdict = "PASS" if ratio <= TARGET_RATIO else "MISS"
    print(f"target: env step <= {TARGET_RATIO:g} bare steps: {ratio:.2f} bare steps -> {verdict}")
    floor = (us["empty_pzoo"] + us["minimal"]) / us["bare"]
    print(f"floor: an AEC env that does nothing costs {us['empty_pz'] / us['bare']:.2f} bare steps "
          f"through PettingZoo's wrapper, {us['empty_pzoo'] / us['bare']:.2f} through "
          f"penaltyzoo's; with the minimal pymunk cycle, {floor:.2f} bare steps before any "
          "physics, observation or reward")
    result = {
        "steps": n,
        "repeat": args.repeat,
        "us_per_step": {k: round(v, 3) for k, v in us.items()},
        "steps_per_second": {k: round(n / s) for k, s in seconds.items()},
        "ratio_vs_bare": {k: round(v / us["bare"], 3) for k, v in us.items()},
        "ratio_vs_minimal": {k: round(v / us["minimal"], 3) for k, v in us.items()},
        "target": f"env step <= {TARGET_RATIO:g} bare steps",
        "env_vs_bare": round(ratio, 3),
        "floor_vs_bare": round(floor, 3),
        "verdict": verdict,
    }
    if args.ratio_steps:
        result["ratios"] = bench_ratios(args.ratio_steps, args.ratio_repeat)
    assert all(math.isfinite(v) for v in us.values())
    print(json.dumps(result))
    return result


if __name__ == "__main__":
    main()
