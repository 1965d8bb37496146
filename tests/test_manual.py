"""The env's docstring is its manual (envs/manual.py): it names every argument with its
default, and its index tables agree with the env's own spaces and action tables."""

from __future__ import annotations

import inspect
import re

import penaltyzoo
from penaltyzoo import KEEPER, KICKER
from penaltyzoo.envs.actions import keeper_action_set
from penaltyzoo.envs.manual import MANUAL
from penaltyzoo.envs.parallel import PenaltyParallelEnv


def test_the_envs_docstring_is_the_manual():
    assert penaltyzoo.raw_env.__doc__ == MANUAL == PenaltyParallelEnv.__doc__
    for section in ("Observation space", "Action space", "Rewards", "Starting state",
                    "Episode end", "Arguments", "Version history"):
        assert f"\n{section}\n" in MANUAL, section


def test_every_argument_is_named_with_its_default():
    for cls in (penaltyzoo.raw_env, PenaltyParallelEnv):
        for name, p in inspect.signature(cls.__init__).parameters.items():
            if name in ("self", "env_kwargs"):
                continue
            assert f"``{name}={p.default!r}``" in MANUAL.replace('"', "'"), name


def test_the_index_tables_are_the_envs():
    rows = re.findall(r"^(\d)\s+move (left|right), [a-z ]+?\s+([\d.]+)\s+([+-]\d+)$", MANUAL,
                      flags=re.M)
    table = keeper_action_set("thesis6")
    assert [(int(i), float(p), float(d)) for i, _, p, d in rows] == [
        (i, a.power, a.angle) for i, a in enumerate(table)]
    env = penaltyzoo.raw_env()
    assert env.observation_space(KEEPER).shape == (25,)
    assert penaltyzoo.raw_env(keeper_observation="kinematic").observation_space(
        KEEPER).shape == (9,)
    assert env.observation_space(KICKER).shape == (3,)
    box = env.action_space(KICKER)
    assert box.low.tolist() == [-60.0, 0.0] and box.high.tolist() == [60.0, 100.0]
    aim = penaltyzoo.raw_env(kicker_actions="aim", kicker_aims=3, kicker_powers=[40.0, 100.0])
    assert [a.power for a in aim.kicker_action_table] == [40.0] * 3 + [100.0] * 3  # p * aims + a
    assert aim.kicker_action_table[0].angle < 0 < aim.kicker_action_table[2].angle
