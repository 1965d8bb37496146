"""The league on the ``watching`` scenario (a kicker that may wait, seeing the keeper): its
config, a tiny league end to end with the timed strategies as probes, league-eval's best
responses over the timed strategies and the finer plan family, and the study's ``V_grid``."""

from __future__ import annotations

import json
from pathlib import Path

import pytest

from penaltyzoo.analysis.report_kit import render_markdown
from penaltyzoo.league.equilibrium.exploitability import measure_league, nash_conv_table
from penaltyzoo.league.reports.exploitability_report import answer_lines, league_eval_blocks
from penaltyzoo.league.reports.report import write_league_report
from penaltyzoo.league.reports.report_equilibrium import reads_shots
from penaltyzoo.league.reports.verdict import reference_value, shipped_doc
from penaltyzoo.league.run.config import load_league_config, parse_league_config
from penaltyzoo.league.run.coordinator import League
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.league.workers.backends import SerialBackend
from penaltyzoo.play.records import read_records
from penaltyzoo.studies.league.study import nash_conv_curve, study_config
from penaltyzoo.train.config import config_to_dict, dump_toml
from tests.test_league import TINY_DQN
from tests.test_numbers import check

ROOT = Path(__file__).resolve().parents[1]
CONFIG = ROOT / "configs" / "league-watching-small.toml"
# the kicker's timed strategies of the watching scenario (league/game/timed_grid.py): each of the 7
# hard shots at cycle 0 and at cycle 5, the reactive kicker at once and patient for the 6 wide
TIMED = 7 + 7 + 6 + 6


def tiny_watching_league() -> dict:
    """The shipped config's members, on a budget that plays in seconds."""
    cfg = config_to_dict(load_league_config(CONFIG))
    cfg["league"] = {**cfg["league"], "generations": 2, "matches_per_generation": 1,
                     "trials_per_match": 10, "eval_trials": 4}
    cfg["run"] = {"backend": "serial", "tensorboard": False}
    cfg["keepers"] = [{**m, "args": TINY_DQN} if m["name"] == "dqn" else m
                      for m in cfg["keepers"]]
    return cfg


def test_the_shipped_config_is_watching_with_a_dqn_keeper_and_the_watcher_learning():
    cfg = load_league_config(CONFIG)
    assert cfg.scenario == "watching" and cfg.resolved_env()["kicker_may_wait"] is True
    learners = {m.name: m.spec for m in (*cfg.keepers, *cfg.kickers) if m.learner}
    assert learners == {"dqn": "dqn", "watcher": "watcher"}
    assert cfg.league.probe_shots


def test_a_tiny_watching_league_runs_with_the_timed_strategies_as_probes(tmp_path):
    cfg = parse_league_config(tiny_watching_league())
    summary = League(cfg, tmp_path / "run", progress=False, backend=SerialBackend()).run()
    state = json.loads((tmp_path / "run" / "state.json").read_text())
    probes = [e for e in state["entries"] if e["source"] == "probe_shots"]
    assert len(probes) == TIMED and not any(e["in_pool"] for e in probes)
    assert {e["spec"] for e in probes} == {"timed", "reactive"}
    assert "react[+22.6,70]" in {e["name"] for e in probes}
    df = read_records(tmp_path / "run")
    train = df[df["kind"] == "train"]
    assert not train["kicker"].isin([e["name"] for e in probes]).any()     # held out
    assert train["kicker"].str.startswith("watcher").any()                 # the watcher learns
    # a probe's save rates are measured: every keeper's guaranteed rate reads off them
    assert summary["headline"]["keeper_mix_worst_case_all"] <= summary["headline"]["value"]
    assert (df["kind"] == "eval").any() and df["kicker"].isin([e["name"] for e in probes]).any()
    # its report names the probes for what they are
    text = write_league_report(tmp_path / "run", tmp_path / "report").read_text()
    assert "every timed strategy (held-out probes)" in text and "every pure shot" not in text


@pytest.fixture
def made_watching_league(tmp_path):
    """A watching league folder written by hand: scripted entries only, a known payoff."""
    cfg = {"name": "made-watching", "seed": 0, "scenario": "watching",
           "league": {"generations": 1, "trials_per_match": 5, "matches_per_generation": 1},
           "run": {"backend": "serial"},
           "keepers": [{"name": "oracle", "spec": "oracle"}],
           "kickers": [{"name": "reactive", "spec": "reactive",
                        "args": {"angle": 22.6, "power": 70.0}},
                       {"name": "watcher", "spec": "watcher", "learner": True}]}
    parsed = parse_league_config(cfg)
    (tmp_path / "config.toml").write_text(dump_toml(config_to_dict(parsed)), encoding="utf-8")
    entries = [{"name": "oracle", "population": "keeper", "spec": "oracle", "args": {},
                "checkpoint": None, "source": "oracle", "version": None, "generation": 0,
                "in_pool": True},
               {"name": "reactive", "population": "kicker", "spec": "reactive",
                "args": {"angle": 22.6, "power": 70.0}, "checkpoint": None,
                "source": "reactive", "version": None, "generation": 0, "in_pool": True}]
    # as the league writes it (every key of the schema), with these entries and payoff
    state = {**LeagueState(stage="done", generation=1).to_dict(), "entries": entries,
             "payoff": {"oracle": {"reactive": [100, 20]}}}
    (tmp_path / "state.json").write_text(json.dumps(state), encoding="utf-8")
    return tmp_path


def test_league_eval_on_a_waiting_kicker_ranges_over_the_timed_strategies(made_watching_league):
    m = measure_league(made_watching_league, shot_trials=4, plan_trials=2, mixture_trials=10,
                       dqn_trials=0, progress=False)
    assert m["timed"] and len(m["shots"]) == len(m["vs_shots"]) == TIMED
    assert "shot[+22.6,70]@0" in m["shots"] and "react-late[-22.6,70]" in m["shots"]
    # the keeper's plans: the finer family that watching's V_grid is measured over (67)
    assert len(m["plans"]) == 67 and any(p.endswith("@5]") for p in m["plans"])
    t = nash_conv_table(m, draws=20)
    assert t["kicker_best_shot"] in m["shots"]
    text = "\n".join(str(b) for b in league_eval_blocks(m, t))
    assert "every timed strategy of a kicker that may wait" in text
    # the report of this measurement reads at a glance: its answer first, numbers formatted
    report = "\n".join(["# league-eval", "", *answer_lines(t), "",
                        render_markdown(league_eval_blocks(m, t))])
    check(report, "NashConv **")
    assert " pts" in report


def test_the_study_finds_watchings_v_grid_and_skips_the_shot_read_curve(tmp_path):
    gv = reference_value(study_config(CONFIG, "psro", 1).resolved_env())
    assert gv is not None and gv.name == "watching" and len(gv.kickers) == TIMED
    assert len(gv.keepers) == 67 and 0.15 < gv.value < 0.3       # watching-both.json
    assert not reads_shots(gv) and nash_conv_curve(None, None, gv) == []
    assert shipped_doc(gv) == "docs/watching-both.md"
    contested = reference_value(load_league_config(ROOT / "configs" / "league-small.toml")
                                .resolved_env())
    assert contested.name == "contested" and reads_shots(contested)
