"""Every extension point registers the same way: an installed package adds a preset, an
observation encoder, a keeper action set, a reward scheme, a scenario, a keeper and a kicker
through entry points, and the env and the players use them by name, exactly as the built-in
ones.  The plug-in here is a temporary module with a ``dist-info`` beside it, what ``pip
install`` of such a package leaves on ``sys.path``."""

from __future__ import annotations

import sys
import textwrap

import pytest

import penaltyzoo
from penaltyzoo.envs.actions import ACTION_SET_REGISTRY
from penaltyzoo.envs.observations import OBSERVATION_REGISTRY
from penaltyzoo.envs.rewards import REWARD_REGISTRY
from penaltyzoo.envs.scenarios import SCENARIO_REGISTRY, scenario_env
from penaltyzoo.play.agent import build_agent, registered_names
from penaltyzoo.play.match import Match
from penaltyzoo.sim.presets import PRESET_REGISTRY

PLUGIN = '''
import dataclasses
import numpy as np
from gymnasium import spaces
from penaltyzoo import BaseAgent
from penaltyzoo.envs.actions import Action
from penaltyzoo.envs.observations import SignedPermutation
from penaltyzoo.sim.presets import PRESETS

WIDE_GOAL = dataclasses.replace(PRESETS["hfo"], name="wide-goal", goal_width=20.0)
THREE_DASHES = (Action("dash", 100.0, 90.0), Action("dash", 0.0, 0.0), Action("dash", 100.0, -90.0))
TWO_SHOTS = {"kicker_actions": "aim", "kicker_aims": 2, "kicker_powers": [60.0]}


class BallY:
    """The ball's y relative to the keeper, nothing else."""
    name = "ball-y"
    mirror = SignedPermutation([0], [-1])

    def __init__(self, preset):
        self.space = spaces.Box(-1.0, 1.0, (1,), np.float32)
        self.scale = preset.half_goal

    def encode(self, state):
        return np.clip(np.array([(state.ball_y - state.keeper_y) / self.scale], np.float32), -1, 1)


class SaveBonus:
    """1 for a save, 0 otherwise."""
    def __init__(self, outcome_rewards=None, shaping_scale=1.0):
        self.calls = 0

    def reset(self):
        self.calls = 0

    def __call__(self, state, outcome):
        self.calls += 1
        return 1.0 if outcome == "save" else 0.0


class Follower(BaseAgent):
    """Dashes toward the ball's side (its observation's sign)."""
    name = "follower"

    def act(self, observation, info):
        return 0 if observation[0] > 0.05 else 2 if observation[0] < -0.05 else 1


class Left(BaseAgent):
    """Always the last (leftmost) shot."""
    name = "left"

    def act(self, observation, info):
        return self.context.action_space.n - 1
'''

ENTRY_POINTS = """\
[penaltyzoo.presets]
wide-goal = my_extensions:WIDE_GOAL
[penaltyzoo.observations]
ball-y = my_extensions:BallY
[penaltyzoo.action_sets]
three-dashes = my_extensions:THREE_DASHES
[penaltyzoo.rewards]
save-bonus = my_extensions:SaveBonus
[penaltyzoo.scenarios]
two-shots = my_extensions:TWO_SHOTS
[penaltyzoo.keepers]
follower = my_extensions:Follower
[penaltyzoo.kickers]
left = my_extensions:Left
"""


@pytest.fixture
def installed_plugin(tmp_path, monkeypatch):
    (tmp_path / "my_extensions.py").write_text(textwrap.dedent(PLUGIN))
    dist = tmp_path / "my_extensions-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: my-extensions\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(ENTRY_POINTS)
    monkeypatch.syspath_prepend(str(tmp_path))
    yield
    sys.modules.pop("my_extensions", None)


def test_every_extension_point_takes_a_plugin_by_its_entry_point(installed_plugin):
    assert "wide-goal" in PRESET_REGISTRY.names()
    assert "ball-y" in OBSERVATION_REGISTRY.names()
    assert "three-dashes" in ACTION_SET_REGISTRY.names()
    assert "save-bonus" in REWARD_REGISTRY.names()
    assert "two-shots" in SCENARIO_REGISTRY.names()
    assert "follower" in registered_names("keeper") and "left" in registered_names("kicker")

    env = penaltyzoo.raw_env(**scenario_env("two-shots", {
        "preset": "wide-goal", "keeper_observation": "ball-y", "keeper_actions": "three-dashes",
        "keeper_reward": "save-bonus", "noise": False}))
    assert env.preset.goal_width == 20.0 and env.action_space("keeper_0").n == 3
    assert env.observation_space("keeper_0").shape == (1,)
    keeper = build_agent("follower", "keeper", env, seed=0)
    kicker = build_agent("left", "kicker", env, seed=1)
    assert keeper.context.mirror_observation is not None     # the encoder's own reflection
    record = Match(env, keeper, kicker).play(seed=3, learn=False)
    assert record["shot_angle_deg"] > 0 and record["preset"] == "wide-goal"
    assert record["keeper_reward"] == (1.0 if record["outcome"] == "save" else 0.0)
    assert env.reward_fn.calls == record["keeper_steps"]


def test_a_plugin_registered_in_process_works_the_same(installed_plugin):
    import my_extensions

    OBSERVATION_REGISTRY.register("ball-y-too", my_extensions.BallY)
    try:
        env = penaltyzoo.raw_env(keeper_observation="ball-y-too")
        assert env.observation_space("keeper_0").shape == (1,)
    finally:
        OBSERVATION_REGISTRY.unregister("ball-y-too")
    with pytest.raises(ValueError, match="unknown keeper_observation 'ball-y-too'; valid: "
                                         "thesis, kinematic, ball-y"):
        penaltyzoo.raw_env(keeper_observation="ball-y-too")


@pytest.mark.parametrize("key, value, message", [
    ("keeper_observation", "not-an-encoder", "does not keep the ObservationEncoder contract"),
    ("keeper_actions", "not-actions", "must be a non-empty sequence of Action"),
    ("preset", "not-a-preset", "is a dict, not a Preset"),
])
def test_a_plugin_that_breaks_its_contract_is_named(installed_plugin, tmp_path, key, value,
                                                      message):
    (tmp_path / "bad_extensions.py").write_text(textwrap.dedent("""
        class NotAnEncoder:
            def __init__(self, preset):
                pass
        NOT_ACTIONS = [(100.0, 90.0)]
        NOT_A_PRESET = {"goal_width": 3}
    """))
    group = {"keeper_observation": "observations", "keeper_actions": "action_sets",
             "preset": "presets"}[key]
    attr = {"keeper_observation": "NotAnEncoder", "keeper_actions": "NOT_ACTIONS",
            "preset": "NOT_A_PRESET"}[key]
    dist = tmp_path / "bad_extensions-0.1.dist-info"
    dist.mkdir()
    (dist / "METADATA").write_text("Metadata-Version: 2.1\nName: bad-extensions\nVersion: 0.1\n")
    (dist / "entry_points.txt").write_text(f"[penaltyzoo.{group}]\n{value} = "
                                           f"bad_extensions:{attr}\n")
    try:
        with pytest.raises(ValueError, match=message):
            penaltyzoo.raw_env(**{key: value})
    finally:
        sys.modules.pop("bad_extensions", None)


def test_the_built_in_names_come_first_and_unknown_names_list_them():
    with pytest.raises(ValueError, match=r"unknown keeper_reward 'dense'; valid: sparse, shaped"):
        penaltyzoo.raw_env(keeper_reward="dense")
    with pytest.raises(ValueError, match=r"unknown preset 'nao'; valid presets: hfo, hfo_code"):
        penaltyzoo.raw_env(preset="nao")
