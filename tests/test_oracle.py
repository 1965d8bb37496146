"""The oracle keeper, the physical limit of a package about side bias, has no side of its own.

Before the kick the ball is at rest and a keeper at rest with the thesis's six dashes has only a
left and a right one to hold its ground with: the oracle used to take the first (a dash to its
left) on every trial, so that at power 100 with noise off it saved +12 degrees and conceded -12.
It now draws one of the two from its seeded generator.
"""

from __future__ import annotations

from collections import Counter

import numpy as np
import pytest
from scipy.stats import binomtest, fisher_exact

import penaltyzoo
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import Match

RULES = ["end_of_cycle", "swept"]


def env_and_oracle(rule: str, noise: bool, keeper_actions: str = "thesis6", seed: int = 1):
    env = penaltyzoo.raw_env(preset="hfo_code", noise=noise, keeper_actions=keeper_actions,
                             preset_overrides={"capture_rule": rule})
    return env, build_agent("oracle", "keeper", env, seed)


def shots(env, keeper, angle: float, power: float, trials: int) -> list[dict]:
    match = Match(env, keeper, build_agent("fixed", "kicker", env, 2, angle=angle, power=power))
    return [match.play(t, learn=False) for t in range(trials)]


def test_before_the_kick_the_oracle_takes_either_side_evenly():
    env, oracle = env_and_oracle("end_of_cycle", noise=False)
    env.reset(seed=0)
    info = env.infos[penaltyzoo.KEEPER]
    assert not info["state"].ball_moving
    table = env.keeper_action_table
    firsts = Counter(table[oracle.act(None, info)].angle > 0 for _ in range(1000))
    # only the gentlest dashes hold it, one each way, and it takes each about half the time
    assert {table[oracle.act(None, info)].power for _ in range(50)} == {33.3}
    assert binomtest(firsts[True], 1000).pvalue > 0.001, firsts


@pytest.mark.parametrize("rule", RULES)
@pytest.mark.parametrize("power", [40.0, 100.0])
def test_with_a_stay_action_mirrored_shots_give_mirrored_trials(rule, power):
    """Noise off, no tie to break: the shot at -a is the shot at +a reflected, exactly."""
    env, oracle = env_and_oracle(rule, noise=False, keeper_actions="thesis6_stay")
    for angle in (3.0, 8.0, 12.0, 17.0, 24.0, 30.0):
        (left,), (right,) = shots(env, oracle, angle, power, 1), shots(env, oracle, -angle,
                                                                        power, 1)
        assert left["outcome"] == right["outcome"], angle
        assert left["cycles"] == right["cycles"]
        assert left["crossing_y"] == pytest.approx(-right["crossing_y"], abs=1e-9)
        assert left["keeper_y"] == pytest.approx(-right["keeper_y"], abs=1e-9)
        assert {left["side"], right["side"]} in ({"left", "right"}, {"centre"})


@pytest.mark.parametrize("rule", RULES)
def test_with_the_thesis_actions_mirrored_shots_give_mirrored_outcomes(rule):
    """Noise off, the thesis's six dashes: each trial goes one of the tie-break's ways, and the
    ways of the shot at -12 degrees are those of +12 reflected, taken about equally often."""
    env, oracle = env_and_oracle(rule, noise=False)
    results = {}
    for sign in (1.0, -1.0):
        records = shots(env, oracle, sign * 12.0, 100.0, 200)
        results[sign] = Counter((r["outcome"], round(sign * r["crossing_y"], 9),
                                 round(sign * r["keeper_y"], 9)) for r in records)
    assert set(results[1.0]) == set(results[-1.0])
    saves = [sum(n for (outcome, *_), n in results[s].items() if outcome == "save")
             for s in (1.0, -1.0)]
    assert fisher_exact([[saves[0], 200 - saves[0]], [saves[1], 200 - saves[1]]])[1] > 0.01


@pytest.mark.parametrize("rule", RULES)
def test_with_noise_left_and_right_save_rates_agree(rule):
    """Noise on, power 100 at +-12 degrees, where the first step decides many a trial: the
    keeper's left and right save rates differ by no more than chance (the oracle that always
    stepped left first saved 60% to its left and 33% to its right here under the swept rule,
    20% and 8% under HFO's)."""
    env, oracle = env_and_oracle(rule, noise=True)
    rates = [np.mean([r["outcome"] == "save" for r in shots(env, oracle, sign * 12.0, 100.0,
                                                               600)]) for sign in (1.0, -1.0)]
    table = [[round(r * 600), 600 - round(r * 600)] for r in rates]
    assert fisher_exact(table)[1] > 0.01, rates
