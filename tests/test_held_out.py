"""Held-out seeds (issue 27): the studies train them beside their own seeds and report each
target on both sets, saying where a claim holds on one set only."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from penaltyzoo.cli import main
from penaltyzoo.cli.commands import reproduce as reproduce_command
from penaltyzoo.studies import side_bias
from penaltyzoo.studies.future_work import continuous, dqfd
from penaltyzoo.studies.future_work.comparisons import comparisons
from penaltyzoo.studies.future_work.held_out import held_out_section as future_held_out
from penaltyzoo.studies.future_work.parts import StudyResults
from penaltyzoo.studies.seed_sets import check_held_out, seeds_text
from penaltyzoo.studies.thesis import targets
from penaltyzoo.studies.thesis.plan import study_plan
from penaltyzoo.studies.thesis.results import Results

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def agg(median: float, acc: float, failures: int = 0, runs: int = 10) -> dict:
    return {"runs": runs, "failures": failures, "total_trials_median": median,
            "total_trials_q1": median, "total_trials_q3": median, "total_trials_mean": median,
            "accuracy_mean": acc, "accuracy_median": acc, "accuracy_ci95": [acc - .01, acc + .01],
            "phases": []}


def test_seed_sets_are_named_and_may_not_overlap():
    assert seeds_text(range(11, 21)) == "seeds 11-20" and seeds_text([3]) == "seed 3"
    assert seeds_text([1, 5, 9]) == "seeds 1, 5, 9"
    assert check_held_out([1, 2], [12, 11, 11]) == [11, 12]
    with pytest.raises(ValueError, match="held-out seeds 2 are also among the study's seeds"):
        check_held_out([1, 2], [2, 3])


def _side(one_sided: bool) -> dict:
    return {"significant_seeds": int(one_sided), "seeds": 10,
            "pooled": {"weak_side": "left" if one_sided else "none", "verdict": "v",
                       "p_value": 0.01 if one_sided else 0.5}}


def test_the_thesis_reports_each_target_on_both_seed_sets(tmp_path, monkeypatch):
    plan = study_plan(CONFIGS, tmp_path, ablations=False)
    names = ("beyond-shaped", "beyond-sparse-curriculum", "beyond-sparse-direct")
    mine = {n: agg(100, 0.98) for n in names}
    theirs = {**mine, "beyond-shaped": agg(300, 0.98)}          # misses 200 trials held out
    # the curriculum keeper is one-sided on the study's seeds only
    monkeypatch.setattr(targets, "pooled_side_test",
                        lambda runs, name, seeds: _side(one_sided=seeds[0] == 1))
    oracle = {"noise_on": {"save_rate": 0.98, "trials": 2000, "ci95": [0.97, 0.99]}}
    r = Results(runs=tmp_path, seeds=list(range(1, 11)), aggs=mine, by_config={},
                oracle=oracle, ceiling={}, peers=[], plan=plan)
    assert targets.held_out_section(r) == []                    # no held-out seeds: no section
    r.held_out = Results(runs=tmp_path, seeds=list(range(11, 21)), aggs=theirs, by_config={},
                         oracle=oracle, ceiling={}, peers=[], plan=plan)
    text = "\n".join(targets.held_out_section(r))
    assert "## The targets on seeds 1-10 and on held-out seeds 11-20" in text
    assert ("| intermediate reward: 25 in a row within 200 trials (median) | 100 (met) | "
            "300 (**not met**) | on seeds 1-10 only |") in text
    assert "no significant left-right difference" in text and "on held-out seeds 11-20 only" in text
    assert "Holding on one set only: intermediate reward: 25 in a row" in text
    assert "| beyond-shaped | 98.0% [97.0, 99.0] | 98.0% [97.0, 99.0] | 100 (median" in text


def test_the_future_work_reports_every_comparison_on_the_held_out_seeds(tmp_path):
    chosen = comparisons(["sarsa-shaped", "continuous"])
    configs = {n for c in chosen for n in c.configs}

    def results(seeds, gap_at_100):
        six, pdqn = {"1": {str(p): {"save_rate": 0.30} for p in continuous.POWERS}}, {
            "1": {str(p): {"save_rate": 0.30 + gap_at_100} for p in continuous.POWERS}}
        m = {"trials": 4, "powers": list(continuous.POWERS), "oracles": {},
             "learners": {"future-continuous-dqn6": six, "future-pdqn": pdqn, "future-td3": {}}}
        return StudyResults(seeds=seeds, runs=tmp_path, configs_dir=CONFIGS,
                            aggs={n: agg(50, 0.9) for n in configs}, by_config={},
                            measures={"continuous": m})

    r = results(list(range(1, 11)), 0.12)
    assert future_held_out(chosen, r) == []
    r.held_out = results(list(range(11, 21)), 0.07)          # +12 points, then +7 held out
    text = "\n".join(future_held_out(chosen, r))
    assert "## Seeds 1-10 beside held-out seeds 11-20" in text
    assert ("| Continuous dash parameters: the best continuous keeper saves +10 points at "
            "power 100 | met | **not met** | on seeds 1-10 only |") in text
    assert "### SARSA and expected SARSA against Q-learning, shaped reward: held-out" in text
    assert "+7.0 pts" in text and "`future-sarsa-shaped` | 10/10 | 10/10 |" in text


def test_dqfds_target_is_judged_on_each_set():
    r = StudyResults(seeds=[1], runs=Path("."), configs_dir=CONFIGS, by_config={}, aggs={
        dqfd.BASE: agg(80, 0.9), dqfd.DEMOS[100]: agg(40, 0.9),
        dqfd.DEMOS[1000]: agg(float("nan"), 0.9, failures=10)})
    assert list(dqfd.targets(r).values()) == [True, None]


def test_the_command_line_hands_the_held_out_seeds_to_the_study(monkeypatch):
    seen = {}
    monkeypatch.setattr(reproduce_command, "reproduce_future",
                        lambda seeds, runs, out, configs, **kw: seen.update(kw) or out)
    assert main(["reproduce", "future-work", "--held-out-seeds", "--no-progress"]) == 0
    assert seen["held_out"] == list(range(11, 21))
    assert main(["reproduce", "future-work", "--held-out-seeds", "21-23,30"]) == 0
    assert seen["held_out"] == [21, 22, 23, 30]
    monkeypatch.setattr(reproduce_command, "run_study",
                        lambda seeds, runs, out, configs, **kw: seen.update(kw) or out)
    assert main(["reproduce", "side-bias", "--held-out-seeds", "4-6", "--seeds", "3"]) == 0
    assert seen["held_out"] == [4, 5, 6]
    with pytest.raises(SystemExit):
        main(["reproduce", "thesis", "--held-out-seeds", "eleven"])


def _side_bias_rows(seeds: list[int], one_sided: bool) -> pd.DataFrame:
    names = [v[0] for v in side_bias.VARIANTS] + ["beyond"]
    return pd.DataFrame([{"variant": n, "seed": s, "bias": (0.3 if one_sided else 0.0) + 0.01 * s,
                          "p_value": 0.01 if one_sided else 0.6,
                          "weak_side": "right" if one_sided else "none", "save_rate": 0.5,
                          "save_rate_left": 0.6, "save_rate_right": 0.4,
                          "dead_units_last": 0.1 * s, "top_action_share": 0.5 + 0.01 * s,
                          "probe": None}
                         for n in names for s in seeds])


def test_the_side_bias_study_reports_the_held_out_seeds_beside_its_own(tmp_path):
    mine, theirs = _side_bias_rows([1, 2, 3], True), _side_bias_rows([11, 12, 13], False)
    path = side_bias.write_side_bias(tmp_path / "out", tmp_path, [1, 2, 3], mine, "cmd", "",
                                     theirs)
    text = path.read_text()
    assert "- held-out seeds: [11, 12, 13]" in text
    assert "## Seeds 1-3 beside held-out seeds 11-13" in text
    row = next(line for line in text.splitlines() if line.startswith("| baseline |")
               and "0/3" in line)
    assert row.startswith("| baseline | 3/3 (100.0%") and "| 0/3 (0.0%" in row
    assert "### Findings on held-out seeds 11-13" in text
    alone = side_bias.write_side_bias(tmp_path / "alone", tmp_path, [1, 2, 3], mine, "cmd")
    assert "held-out" not in alone.read_text()
