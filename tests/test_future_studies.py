"""The future-work comparisons of items 1 and 3 (studies/future_work/continuous.py,
studies/future_work/general.py): their measurements run and their sections are computed from
them."""

from __future__ import annotations

from penaltyzoo.studies.future_work import continuous as future_continuous
from penaltyzoo.studies.future_work import general as future_general
from penaltyzoo.studies.future_work.parts import Comparison, MeasureContext, StudyResults


def _results(tmp_path, name, measured):
    return StudyResults(seeds=[1], runs=tmp_path, configs_dir=tmp_path, aggs={}, by_config={},
                        measures={name: measured})


def test_the_continuous_comparison_measures_the_oracles_and_states_its_verdict(tmp_path):
    assert isinstance(future_continuous.COMPARISON, Comparison)
    ctx = MeasureContext(seeds=[1], workers=1, runs=tmp_path, configs_dir=tmp_path)
    m = future_continuous.measure(ctx, trials=4)
    assert set(m["oracles"]) == {o[0] for o in future_continuous.ORACLES}
    assert all(r["100.0"]["trials"] == 4 for r in m["oracles"].values())
    empty = "\n".join(future_continuous.section(_results(tmp_path, "continuous", m)))
    assert "No trained" in empty and "nan points" not in empty
    # made-up trained seeds: the verdict is computed from them
    fake = {"1": {str(p): {"save_rate": 0.3} for p in (40.0, 60.0, 100.0)}}
    m["learners"] = {"future-continuous-dqn6": fake,
                     "future-td3": {"1": {str(p): {"save_rate": 0.45} for p in
                                          (40.0, 60.0, 100.0)}}, "future-pdqn": {}}
    v = future_continuous.verdict(m)
    assert v["best_continuous"] == "future-td3" and round(v["gap_points"], 6) == 15.0
    text = "\n".join(future_continuous.section(_results(tmp_path, "continuous", m)))
    assert "+15.0 pts" in text and "is met" in text


def test_the_general_comparison_compares_with_the_oracle_on_the_same_shots(tmp_path):
    ctx = MeasureContext(seeds=[1], workers=1, runs=tmp_path, configs_dir=tmp_path)
    m = future_general.measure(ctx, trials=4)
    assert m["oracle_penalties"]["trials"] == 4 and m["specialist"] == {}
    empty = "\n".join(future_general.section(_results(tmp_path, "general", m)))
    assert "no trained run to measure" in empty and "nan" not in empty
    m["general"]["future-general"] = {"1": {"keeper": {"save_rate": 0.5},
                                            "oracle": {"save_rate": 0.6},
                                            "penalties": {"save_rate": 0.9}}}
    v = future_general.verdict(m["general"]["future-general"])
    assert round(v["gap_points"], 6) == 10.0 and not v["met"]
    text = "\n".join(future_general.section(_results(tmp_path, "general", m)))
    assert "10.0 pts fewer than the oracle" in text and "not met" in text
