"""The compiled cycle (``BatchedPenalty.play``, :mod:`penaltyzoo.envs.batch_cycle`) against the
numpy methods it replaces (``fused=False``: reset, kick, keeper_step one numpy operation at a
time): the same seeds and actions give the same observations, rewards, ends, infos and
engine state, call by call, in self-play and in the ``Keeper-v0`` vector env."""

from __future__ import annotations

import os
import subprocess
import sys
from pathlib import Path

import gymnasium as gym
import numpy as np
import pytest

import penaltyzoo  # noqa: F401  (registers the envs)
from penaltyzoo.envs.batch_game import BatchedPenalty
from penaltyzoo.envs.scenarios import scenario_env

CONFIGS = [
    {},
    {"noise": False, "keeper_observation": "kinematic", "keeper_reward": "shaped",
     "keeper_actions": "thesis6_catch"},
    {"preset": "spl", "keeper_actions": "thesis6_catch", "keeper_reward": "shaped",
     "kicker_actions": "aim"},
    {"preset": "general_moving", "keeper_actions": "continuous",
     "keeper_observation": "kinematic", "run_up_cycles": 3},
    {**scenario_env("contested"), "max_cycles": 30},
]


def _same(a, b) -> None:
    """Equal arrays: integers and booleans exactly, floats to the last bits."""
    a, b = np.asarray(a), np.asarray(b)
    assert a.dtype == b.dtype and a.shape == b.shape
    if a.dtype.kind == "f":
        np.testing.assert_allclose(a, b, rtol=1e-12, atol=1e-12)
    else:
        np.testing.assert_array_equal(a, b)


def _same_infos(a: dict, b: dict) -> None:
    assert list(a) == list(b)
    for key in a:
        _same(a[key], b[key])


def _actions(space, n, rng):
    if isinstance(space, gym.spaces.Discrete):
        return rng.integers(space.n, size=n)
    return rng.uniform(space.low, space.high, (n,) + space.shape).astype(space.dtype)


@pytest.mark.parametrize("config", CONFIGS, ids=range(len(CONFIGS)))
def test_self_play_cycle_equals_numpy_methods(config):
    n = 12
    fused, ref = BatchedPenalty(n, **config), BatchedPenalty(n, **config)
    assert fused.fused
    ref.fused = False
    fused.reset(seed=5)
    ref.reset(seed=5)
    rng, ends = np.random.default_rng(1), 0
    for _ in range(150):
        kick = _actions(fused.kicker_space, n, rng)
        keep = _actions(fused.keeper_space, n, rng)
        got, want = fused.step(kick, keep), ref.step(kick, keep)
        for a, b in zip(got, want, strict=True):
            _same(a, b)
        _same_infos(fused.infos("keeper"), ref.infos("keeper"))
        _same_infos(fused.infos("kicker"), ref.infos("kicker"))
        ends += int(np.sum(got.terminated | got.truncated))
    _same(fused.sim.F, ref.sim.F)
    _same(fused.sim.Z, ref.sim.Z)
    assert ends > n                      # restarts were exercised


@pytest.mark.parametrize("config", CONFIGS[:3], ids=range(3))
def test_keeper_vector_env_cycle_equals_numpy_methods(config):
    n = 10
    make = {"num_envs": n, "vectorization_mode": "vector_entry_point", **config}
    fused, ref = gym.make_vec("penaltyzoo/Keeper-v0", **make), \
        gym.make_vec("penaltyzoo/Keeper-v0", **make)
    ref.games.fused = False
    _same(fused.reset(seed=3)[0], ref.reset(seed=3)[0])
    rng = np.random.default_rng(2)
    for _ in range(200):
        actions = _actions(fused.single_action_space, n, rng)
        got, want = fused.step(actions), ref.step(actions)
        for a, b in zip(got[:4], want[:4], strict=True):
            _same(a, b)
        _same_infos(got[4], want[4])
    _same(fused.games.sim.F, ref.games.sim.F)


def test_cycle_without_numba():
    """The compiled cycle's functions run as Python without numba, with the same results."""
    root = Path(__file__).resolve().parents[1]
    code = ("import numpy as np, gymnasium as gym, penaltyzoo;"
            "from penaltyzoo.sim.batched import jit; assert not jit.ENABLED;"
            "mk = lambda: gym.make_vec('penaltyzoo/Keeper-v0', num_envs=3,"
            " vectorization_mode='vector_entry_point', keeper_reward='shaped');"
            "a, b = mk(), mk(); b.games.fused = False; a.reset(seed=1); b.reset(seed=1);"
            "acts = np.random.default_rng(0).integers(6, size=(60, 3));"
            "outs = [(a.step(x), b.step(x)) for x in acts];"
            "assert all(np.allclose(p[k], q[k], rtol=1e-12, atol=1e-12)"
            " for p, q in outs for k in range(4))")
    env = {**os.environ, "PENALTYZOO_NUMBA": "0",
           "PYTHONPATH": os.pathsep.join([str(root), os.environ.get("PYTHONPATH", "")])}
    subprocess.run([sys.executable, "-c", code], cwd=root, env=env, check=True)
