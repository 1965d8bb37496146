"""Every report writer of the package, on synthetic inputs full of long floats, writes its numbers
the one way (penaltyzoo.analysis.numbers: no float with more than four decimals or in exponent
notation), in the one vocabulary (no retired name of a rate, NashConv and exploitability in
points, never in %), and opens with its answer in its first ten lines."""

from __future__ import annotations

from pathlib import Path

import pandas as pd
import pytest

from penaltyzoo.analysis.report_kit import render_markdown
from penaltyzoo.core.provenance import provenance
from penaltyzoo.core.report_header import read_header
from penaltyzoo.league.reports.game_value_report import game_value_blocks
from penaltyzoo.league.reports.verdict import verdict_lines
from penaltyzoo.studies import side_bias
from penaltyzoo.studies.future_work import study as future_study
from penaltyzoo.studies.future_work import text as future_text
from penaltyzoo.studies.future_work.comparisons import comparisons
from penaltyzoo.studies.future_work.parts import StudyResults
from penaltyzoo.studies.league.report import write_study_report
from penaltyzoo.studies.thesis import report as thesis_report
from penaltyzoo.studies.thesis import targets as thesis_targets
from penaltyzoo.studies.thesis.plan import study_plan
from penaltyzoo.studies.thesis.results import Results
from tests.test_held_out import _side_bias_rows
from tests.test_league_verdict import tiny_game
from tests.test_numbers import check

CONFIGS = Path(__file__).resolve().parents[1] / "configs"
LONG = 0.9666666666666667                         # a float printed raw gives itself away
def test_the_checks_fail_on_what_they_must():
    for bad in ("rate 0.9666666666666667", "the non-goal rate", "NashConv 3 pp",
                "exploitability 2.1%", "NashConv **4.5%**"):
        with pytest.raises(AssertionError):
            check(bad)
    check("NashConv **2.1 pts [0.5, 3.0]**; exploitability 2.1 pts; save rate 81.2%")


def _agg(trials: float = 123.456789, acc: float = LONG) -> dict:
    phase = {"trials_median": trials, "trials_q1": trials / 3, "trials_q3": trials * 1.7,
             "trials_mean": trials * 1.1, "passed": 3, "reached": 3}
    return {"runs": 3, "failures": 0, "total_trials_median": trials,
            "total_trials_q1": trials / 3, "total_trials_q3": trials * 1.7,
            "total_trials_mean": trials * 1.1, "accuracy_mean": acc, "accuracy_median": acc,
            "accuracy_ci95": [acc - 0.0123456, acc + 0.0123456], "wall_seconds_median": 12.3456,
            "phases": [phase] * 4}


def _summary(rate: float) -> dict:
    return {"evaluation": {"save_rate": rate, "trials": 1000},
            "keeper": {"diagnostics": {"dead_units": [0.123456789, 0.3333333333],
                                       "greedy_top_action_share": 0.7777777777}}}


def _side(runs, name, seeds) -> dict:
    return {"significant_seeds": 1, "seeds": 3, "pooled": {
        "save_rate_left": 0.91234567, "save_rate_right": 0.8, "weak_side": "right",
        "p_value": 3.3e-5, "verdict": "weak side: right"}}


def test_the_thesis_reproduction(tmp_path, monkeypatch):
    plan = study_plan(CONFIGS, tmp_path / "derived", ablations=False)
    names = [*plan.configs, *(n for rows in (plan.extra_rows, plan.rule_rows)
                              for _, _, n in rows)]
    monkeypatch.setattr(thesis_report, "pooled_side_test", _side)
    monkeypatch.setattr(thesis_targets, "pooled_side_test", _side)
    monkeypatch.setattr(thesis_report, "write_figures", lambda *a, **k: [])
    limit = {"save_rate": LONG, "trials": 2000, "ci95": [0.95, 0.97777777]}
    r = Results(runs=tmp_path, seeds=[1, 2, 3], command="cmd", aggs={n: _agg() for n in names},
                by_config={n: [_summary(LONG), _summary(0.5123456)] * 2 for n in names},
                oracle={"noise_on": limit, "noise_off": limit},
                ceiling={"save_rate": 0.51234567, "trials": 1000}, peers=[], plan=plan)
    text = thesis_report.write_reproduction(tmp_path / "out", r).read_text(encoding="utf-8")
    check(text, "Targets for going past the thesis: ")
    assert read_header(text).command == "cmd"       # the header under the answer is found
    assert "96.7% [95.4, 97.9]" in text            # the accuracy and its interval, clipped


def test_the_future_work_report_opens_with_its_targets(tmp_path, monkeypatch):
    monkeypatch.setattr(future_text, "pooled_side_test", _side)
    chosen = comparisons(None)
    configs = {n for c in chosen for n in c.configs}
    r = StudyResults(seeds=[1, 2, 3], runs=tmp_path, configs_dir=CONFIGS,
                     aggs={n: _agg() for n in configs}, by_config={})
    lines = future_study.answer(chosen, r)
    text = "\n".join(["# t", "", *lines] + [line for c in chosen for line in c.section(r)])
    check(text, "targets met** on seeds 1-3")
    assert len(lines) <= 10


def test_the_side_bias_study(tmp_path):
    rows = _side_bias_rows([1, 2, 3], True)
    rows["bias"] = rows["bias"] + 0.0123456789
    rows["save_rate"] = LONG
    text = side_bias.write_side_bias(tmp_path / "out", tmp_path, [1, 2, 3], rows,
                                     "cmd").read_text(encoding="utf-8")
    check(text, "The thesis-faithful curriculum keeper (`baseline`): one-sided in")
    assert read_header(text).command == "cmd"


def _study_rows() -> pd.DataFrame:
    rows = []
    for meta, seed in (("psro", 1), ("psro", 2), ("pfsp", 1)):
        row = {"config": "league-small", "meta": meta, "seed": seed, "trials": 12000,
               "league_value": LONG / 2, "wall_seconds": 3723.456789}
        for key, x in (("nash_conv", 0.0234567891), ("kicker_best_response", 0.44123456),
                       ("keeper_best_response", 0.4651234)):
            row |= {key: x, f"{key}_low": x - 0.0111111, f"{key}_high": x + 0.0111111}
        rows.append(row)
    return pd.DataFrame(rows)


def test_the_league_study(tmp_path):
    curves = pd.DataFrame({"config": "league-small", "meta": ["psro"] * 2, "seed": 1,
                           "trials": [1000, 2000], "nash_conv": [0.1234567, 0.0456789]})
    result = {"rows": _study_rows().to_dict("records"), "curves": curves.to_dict("records")}
    path = write_study_report(result, tmp_path, provenance("cmd", [1, 2]),
                              lambda config: tiny_game())
    text = path.read_text(encoding="utf-8")
    check(text, "`league-small`: Targets")
    assert read_header(text).command == "cmd"


def test_a_games_page_and_the_league_verdict():
    gv = tiny_game()
    check(render_markdown(game_value_blocks(gv, ["configs/x.toml"])))
    summary = {"headline": {"value": LONG / 3, "keeper_mix_worst_case_all": 0.29876543,
                            "latest_keeper": "dqn@3", "latest_keeper_vs_nash": 0.3123456,
                            "latest_keeper_worst_case": 0.1111111,
                            "latest_keeper_exploitability": 0.2012345},
               "payoff": {"keepers": ["a", "b"], "kickers": ["x", "y"]}}
    check("\n".join(verdict_lines(summary, gv)))


