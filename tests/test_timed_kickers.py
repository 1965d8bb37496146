"""The timed kickers (agents/timed.py): a shot at a fixed cycle, and the reactive kicker that
waits until the keeper commits, then shoots to the other side."""

from __future__ import annotations

import pytest

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.loop import Trial
from penaltyzoo.play.match import Match

WAIT = 14                      # watching: 7 aims x 2 powers, then the wait
PLUS_22, MINUS_22 = 12, 8      # shots [+22.6, 70] and [-22.6, 70]


def _turns(kicker_spec, keeper_action, seed=0, **kwargs):
    """The kicker's actions, cycle by cycle, against a keeper taking ``keeper_action``."""
    env = raw_env(**scenario_env("watching"))
    kicker = build_agent(kicker_spec, "kicker", env, 0, **kwargs)
    trial = Trial(env)
    obs, info = trial.reset(seed)
    actions = []
    while trial.kicker_to_act:
        actions.append(kicker.act(obs, info))
        trial.kick(actions[-1])
        trial.keeper_step(keeper_action)
        if trial.kicker_to_act:
            obs, info = trial.kicker_observation()
    return actions


def test_the_timed_kicker_waits_until_its_cycle_then_shoots():
    assert _turns("timed", 6, angle=22.6, power=70.0, cycle=3) == [WAIT] * 3 + [PLUS_22]
    assert _turns("timed", 2, angle=-22.6, power=70.0, cycle=0) == [MINUS_22]
    # past the last cycle it may wait to, it shoots there
    assert _turns("timed", 6, angle=22.6, power=70.0, cycle=9) == [WAIT] * 5 + [PLUS_22]


def test_a_timed_kicker_shoots_at_once_where_it_may_not_wait():
    env = raw_env(**scenario_env("contested"))
    kicker = build_agent("timed", "kicker", env, 0, angle=22.6, power=70.0, cycle=3)
    env.reset(seed=0)
    assert kicker.act(env.observe(env.KICKER_ID), env.infos[env.KICKER_ID]) == PLUS_22
    assert kicker.name == "timed[+22.6,70@3]"


def test_the_reactive_kicker_shoots_away_from_a_keeper_that_commits():
    kwargs = {"angle": 0.0, "power": 70.0, "away_angle": 22.6}
    # a dash to the keeper's left (+y) is seen after one cycle: the shot goes to its right
    assert _turns("reactive", 0, **kwargs) == [WAIT, MINUS_22]
    assert _turns("reactive", 5, **kwargs) == [WAIT, PLUS_22]
    # a keeper that stays gets the fallback shot at the last cycle
    assert _turns("reactive", 6, **kwargs) == [WAIT] * 5 + [10]


def test_the_reactive_kicker_punishes_an_early_commitment():
    env = raw_env(**scenario_env("watching"))
    keeper = build_agent("plan", "keeper", env, 0, action=2, hold=6)        # L100 x 6
    goals = {}
    for spec, kwargs in (("timed", {"angle": 22.6, "power": 70.0, "cycle": 5}),
                         ("timed", {"angle": -22.6, "power": 70.0, "cycle": 5}),
                         ("reactive", {"angle": 22.6, "power": 70.0})):
        kicker = build_agent(spec, "kicker", env, 1, **kwargs)
        match = Match(env, keeper, kicker)
        records = [match.play(seed, learn=False) for seed in range(150)]
        goals[kicker.name] = sum(r["outcome"] == "goal" for r in records) / len(records)
    reactive = goals.pop("reactive[+22.6,70,away 22.6/70]")
    assert reactive >= max(goals.values()) - 0.05 and reactive > 0.7, goals


@pytest.mark.parametrize("kwargs, message", [({"cycle": -1}, "cycle must be an integer"),
                                             ({"cycle": 1.5}, "cycle must be an integer")])
def test_the_timed_kicker_checks_its_cycle(kwargs, message):
    with pytest.raises(ValueError, match=message):
        build_agent("timed", "kicker", raw_env(**scenario_env("watching")), 0, **kwargs)


def test_the_reactive_kicker_checks_its_threshold():
    with pytest.raises(ValueError, match="threshold must be > 0"):
        build_agent("reactive", "kicker", raw_env(**scenario_env("watching")), 0, threshold=0)
