"""The env's description of each role (raw_env.describe) and the agent context built from it."""

from __future__ import annotations

import dataclasses

import gymnasium as gym
import numpy as np
import pytest

import penaltyzoo
from penaltyzoo.envs.roles import ROLES, RoleDescription
from penaltyzoo.play.agent import agent_context


@pytest.mark.parametrize("kwargs", [{}, {"kicker_actions": "aim"},
                                    {"keeper_observation": "kinematic", "keeper_stay": True}])
def test_describe_names_each_roles_spaces_table_and_mirrors(kwargs):
    env = penaltyzoo.raw_env(**kwargs)
    keeper, kicker = env.describe("keeper"), env.describe("kicker")
    assert isinstance(keeper, RoleDescription) and (keeper.role, keeper.agent) == (
        "keeper", penaltyzoo.KEEPER)
    assert (kicker.role, kicker.agent) == ("kicker", penaltyzoo.KICKER)
    for d in (keeper, kicker):
        assert d.observation_space is env.observation_space(d.agent)
        assert d.action_space is env.action_space(d.agent)
        assert d.preset is env.preset and d.config == env.config and d.config is not env.config
        if isinstance(d.action_space, gym.spaces.Discrete):
            assert d.action_space.n == len(d.actions)
            # a mirror, where the table has one, is an involution on the action indices
            mirror = d.action_mirror
            assert mirror is not None or d.role == "kicker"
            if mirror is not None:
                assert [mirror[j] for j in mirror] == list(range(len(d.actions)))
                for a, m in zip(d.actions, mirror, strict=True):
                    assert d.actions[m].angle == -a.angle
        else:
            assert d.actions == () and d.action_mirror is None
    assert keeper.actions == tuple(env.keeper_action_table)
    obs = env.observation_space(penaltyzoo.KEEPER).sample()
    if keeper.observation_mirror is not None:
        assert np.array_equal(keeper.observation_mirror(keeper.observation_mirror(obs)), obs)


def test_describe_is_frozen_and_refuses_an_unknown_role():
    d = penaltyzoo.raw_env().describe("kicker")
    with pytest.raises(dataclasses.FrozenInstanceError):
        d.role = "keeper"
    with pytest.raises(ValueError, match=r"role must be one of \['keeper', 'kicker'\].*'goalie'"):
        penaltyzoo.raw_env().describe("goalie")
    assert ROLES == ("keeper", "kicker")


@pytest.mark.parametrize("role", ROLES)
def test_agent_context_is_the_envs_description(role):
    env = penaltyzoo.env(kicker_actions="aim")          # wrapped: agents see through it
    own = env.unwrapped.describe(role)
    ctx = agent_context(env, role, seed=5)
    assert (ctx.role, ctx.seed) == (role, 5)
    assert ctx.observation_space is own.observation_space
    assert ctx.action_space is own.action_space
    assert ctx.preset is own.preset and ctx.env_config == own.config
    assert ctx.mirror_observation is own.observation_mirror
    assert ctx.mirror_action == own.action_mirror
    assert ctx.keeper_actions == env.unwrapped.describe("keeper").actions
    assert ctx.kicker_actions == env.unwrapped.describe("kicker").actions


def test_agent_context_refuses_what_is_not_a_penalty_env():
    view = gym.make("penaltyzoo/Keeper-v0")
    with pytest.raises(TypeError, match="penaltyzoo env.*got"):
        agent_context(view, "keeper")
    with pytest.raises(ValueError, match="role must be one of"):
        agent_context(penaltyzoo.raw_env(), "striker")
