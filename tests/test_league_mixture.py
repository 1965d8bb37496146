"""A league's Nash mixtures as players (league:RUN_DIR): the spec syntax, the draw of one entry per
trial by its Nash weight, and league-eval's NashConv over them."""

from __future__ import annotations

import json

import pytest
from scipy.stats import chisquare

from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.config import parse_league_config
from penaltyzoo.league.exploitability import measure_league, nash_conv_table
from penaltyzoo.league.mixture import LeagueMixture
from penaltyzoo.play.agent import build_agent, make_agent, resolve
from penaltyzoo.play.match import Match
from penaltyzoo.train.config import config_to_dict, dump_toml

# save rates keeper x kicker with a mixed equilibrium: keeper (2/9, 7/9), kicker (4/9, 5/9)
RATES = {"oracle": {"centre": 0.9, "wide": 0.2}, "still": {"centre": 0.4, "wide": 0.6}}
CONFIG = {
    "name": "made", "seed": 0, "scenario": "contested",
    "league": {"generations": 1, "trials_per_match": 5, "matches_per_generation": 1},
    "run": {"backend": "serial"},
    "keepers": [{"name": "oracle", "spec": "oracle"}, {"name": "still", "spec": "still"}],
    "kickers": [{"name": "centre", "spec": "fixed", "args": {"angle": 0.0, "power": 70.0}},
                {"name": "wide", "spec": "fixed", "args": {"angle": 22.6, "power": 70.0}},
                {"name": "bandit", "spec": "bandit", "learner": True}],
}


@pytest.fixture
def made_league(tmp_path):
    """A league folder written by hand: scripted entries and a payoff with a known Nash."""
    cfg = parse_league_config(CONFIG)
    (tmp_path / "config.toml").write_text(dump_toml(config_to_dict(cfg)), encoding="utf-8")
    entries = [{"name": m["name"], "population": pop, "spec": m["spec"],
                "args": m.get("args", {}), "checkpoint": None, "source": m["name"],
                "version": None, "generation": 0, "in_pool": True}
               for pop, key in (("keeper", "keepers"), ("kicker", "kickers"))
               for m in CONFIG[key] if not m.get("learner")]
    payoff = {k: {c: [900, round(900 * r)] for c, r in row.items()} for k, row in RATES.items()}
    state = {"version": 1, "kind": "league", "stage": "done", "generation": 1, "trial": 0,
             "entries": entries, "payoff": payoff}
    (tmp_path / "state.json").write_text(json.dumps(state), encoding="utf-8")
    return tmp_path


def test_a_registered_name_with_an_argument_reaches_its_factory(made_league):
    factory = resolve(f"league:{made_league}", "kicker")
    assert factory.func is LeagueMixture and factory.keywords == {"run_dir": str(made_league)}
    assert isinstance(make_agent(f"league:{made_league}", "keeper"), LeagueMixture)


def test_module_and_class_keep_their_meaning():
    assert resolve("agents.keepers:OracleKeeper", "keeper").__name__ == "OracleKeeper"
    # a registered name without a spec argument before the colon is a module path, as before
    with pytest.raises(ValueError, match="cannot import module 'fixed'"):
        resolve("fixed:Kicker", "kicker")
    with pytest.raises(ValueError, match="'league' needs an argument after the colon"):
        resolve("league:", "keeper")
    with pytest.raises(ValueError, match="not a league folder"):
        make_agent("league:/no/such/league", "keeper")


def test_the_kicker_mixture_draws_entries_by_their_nash_weights(made_league):
    env = raw_env(**scenario_env("contested"))
    kicker = build_agent(f"league:{made_league}", "kicker", env, 7)
    assert kicker.labels == ["centre", "wide"]
    assert kicker.weights == pytest.approx([4 / 9, 5 / 9], abs=1e-6)
    env.reset(seed=0)
    obs, info = env.observe(env.KICKER_ID), env.infos[env.KICKER_ID]
    shots = []
    for _ in range(6000):
        shots.append(kicker.act(obs, info))
        kicker.end_trial({})
    counts = kicker.counts
    assert counts.sum() == 6000
    assert chisquare(counts, 6000 * kicker.weights).pvalue > 1e-3
    # the test can fail: the same draws are far from an even split
    assert chisquare(counts, [3000, 3000]).pvalue < 1e-6
    # each trial's shot is its member's: the centre one as often as the centre member played
    table = env.kicker_action_table
    centre = [i for i, a in enumerate(table) if a.angle == 0.0 and a.power == 70.0]
    assert shots.count(centre[0]) == counts[0] and len(set(shots)) == 2


def test_the_keeper_mixture_keeps_its_member_for_a_whole_trial(made_league):
    env = raw_env(**scenario_env("contested"))
    keeper = build_agent(f"league:{made_league}", "keeper", env, 3)
    assert keeper.weights == pytest.approx([2 / 9, 7 / 9], abs=1e-6)
    kicker = build_agent("fixed", "kicker", env, 0, angle=0.0, power=70.0)
    match = Match(env, keeper, kicker)
    for t in range(60):
        match.play(t, learn=False)
        assert keeper.current is None              # drawn afresh at the next trial
    assert keeper.counts.sum() == 60


def test_a_mixture_refuses_an_env_its_entries_did_not_play_in(made_league):
    env = raw_env(**scenario_env("contested", {"kicker_powers": [40.0, 100.0]}))
    with pytest.raises(ValueError, match="kicker_powers"):
        build_agent(f"league:{made_league}", "keeper", env, 0)


def test_league_eval_measures_both_best_responses(made_league):
    m = measure_league(made_league, shot_trials=30, plan_trials=5, mixture_trials=40,
                       dqn_trials=0, progress=False)
    assert len(m["vs_shots"]) == 14 and len(m["plans_vs"]) == len(m["plans"])
    t = nash_conv_table(m, draws=50)
    s = {k: t[k]["value"] for k in ("kicker_best_response", "keeper_best_response",
                                    "mixture_value", "kicker_gain", "keeper_gain", "nash_conv")}
    assert s["nash_conv"] == pytest.approx(s["kicker_gain"] + s["keeper_gain"])
    assert s["nash_conv"] == pytest.approx(s["keeper_best_response"]
                                           - s["kicker_best_response"])
    assert t["kicker_best_shot"] in m["shots"] and t["keeper_best_plan"] in m["plans"]
    for k in s:
        assert t[k]["low"] <= t[k]["high"]
    # cached: a second call reads the saved measurements
    again = measure_league(made_league, shot_trials=30, plan_trials=5, mixture_trials=40,
                           dqn_trials=0, progress=False)
    assert again["vs_shots"] == m["vs_shots"]
    assert sorted(p.name for p in (made_league / "league-eval").iterdir()) == [
        "mixture-40-s0.json", "plans-5-s0.json", "shots-30-s0.json"]
