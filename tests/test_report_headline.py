"""The run report's headline side bias is the greedy evaluation's, not pooled with training;
the rates carry the glossary's names."""

from __future__ import annotations

import pandas as pd

from penaltyzoo.analysis import tables as analysis
from penaltyzoo.analysis.report import EVAL_PHASE, RunData, headline_trials, write_report
from penaltyzoo.train.summary import EVAL_PHASE as TRAINING_EVAL_PHASE
from tests.synthetic import make_records


def _run() -> pd.DataFrame:
    # training: one-sided (weak right); evaluation: balanced and strong
    train = make_records(600, {"left": 0.9, "centre": 0.9, "right": 0.3}, seed=1,
                         phase="full")
    ev = make_records(600, 0.95, seed=2, phase=EVAL_PHASE, first_trial=600)
    return pd.concat([train, ev], ignore_index=True)


def test_the_phase_name_is_the_training_runs():
    assert EVAL_PHASE == TRAINING_EVAL_PHASE


def test_the_headline_is_measured_on_the_evaluation(tmp_path):
    df = _run()
    pooled = analysis.verdict_text(analysis.side_bias(df).iloc[0])
    on_eval = analysis.verdict_text(analysis.side_bias(df[df["phase"] == EVAL_PHASE]).iloc[0])
    assert pooled.startswith("weak side: right") and on_eval.startswith("weak side: none")
    md = write_report([RunData("run", df, {"status": "passed"})], tmp_path, "r")["markdown"]
    text = md.read_text(encoding="utf-8")
    headline = text[text.index("### Side bias"):].split("\n\n")[1]
    assert on_eval in headline and pooled not in headline
    assert "the greedy evaluation's 600 trials" in text


def test_without_an_evaluation_every_trial_counts():
    df = make_records(50, 0.8, seed=3, phase="full")
    trials, what = headline_trials(df)
    assert len(trials) == 50 and "no evaluation" in what


def test_the_rates_carry_the_glossarys_names(tmp_path):
    summary = {"evaluation": {"save_rate": 0.9, "save_rate_ci95": [0.8, 0.95]}}
    runs = [RunData("a", _run(), summary), RunData("b", _run(), summary)]
    text = write_report(runs, tmp_path, "r")["markdown"].read_text(encoding="utf-8")
    assert "overall_save_rate" not in text and "overall save rate" not in text
    assert "non_goal_rate" not in text and "non-goal rate" not in text
    assert "save_rate_all_trials" in text and "evaluation.save_rate (catch rate)" in text


def test_the_goals_figure_counts_the_headline_trials_and_says_so(tmp_path, monkeypatch):
    from penaltyzoo.analysis import report

    seen = {}

    def capture(goals, widths, path, pooled=None):
        seen.update(goals=goals, pooled=pooled)
        path.write_bytes(b"")
        return path

    monkeypatch.setattr(report, "plot_goals_along_line", capture)
    df = _run()
    write_report([RunData("run", df)], tmp_path, "r")
    on_eval = df[(df["phase"] == EVAL_PHASE) & (df["outcome"] == "goal")]
    assert len(seen["goals"]["run"]) == len(on_eval) < (df["outcome"] == "goal").sum()
    assert seen["pooled"]["run"] == "the greedy evaluation's 600 trials"
