"""The reproduction's "what the simulator's rules change": its plan and its section."""

from __future__ import annotations

from pathlib import Path

from penaltyzoo.studies.thesis.plan import RULE_BASES, RULE_VARIANTS, study_plan
from penaltyzoo.studies.thesis.results import Results
from penaltyzoo.studies.thesis.rules import rules_section
from penaltyzoo.train.config import load_config

CONFIGS = Path(__file__).resolve().parents[1] / "configs"


def test_the_plan_trains_every_faithful_and_beyond_config_under_each_earlier_rule(tmp_path):
    plan = study_plan(CONFIGS, tmp_path, ablations=True)
    assert {(b, lab) for b, lab, _ in plan.rule_rows} == {
        (b, lab) for b in RULE_BASES for _, lab, _ in RULE_VARIANTS}
    for base, label, name in plan.rule_rows:
        preset = dict(next(p for _, lab, p in RULE_VARIANTS if lab == label))
        cfg, original = load_config(plan.configs[name]), load_config(plan.configs[base])
        # the preset's other overrides (hfo_code's, say) are kept, the rule's fields added
        assert cfg.env["preset_overrides"] == {**original.env.get("preset_overrides", {}),
                                               **preset}
        assert {k: v for k, v in cfg.env.items() if k != "preset_overrides"} == {
            k: v for k, v in original.env.items() if k != "preset_overrides"}
        assert cfg.keeper == original.keeper and cfg.phases == original.phases
    assert not study_plan(CONFIGS, tmp_path / "none", ablations=False).rule_rows


def _agg(accuracy: float) -> dict:
    return {"accuracy_mean": accuracy, "accuracy_ci95": [accuracy - 0.01, accuracy + 0.01],
            "runs": 3, "failures": 1}


def _runs(accuracies: list[float]) -> list[dict]:
    return [{"evaluation": {"trials": 1000, "save_rate": a}} for a in accuracies]


def _limit(rate: float) -> dict:
    return {"noise_on": {"trials": 2000, "save_rate": rate, "ci95": [rate - 0.01, rate]}}


def test_the_section_compares_each_config_with_itself_under_the_earlier_rules(tmp_path):
    plan = study_plan(CONFIGS, tmp_path, ablations=True)
    aggs, by_config = {}, {}
    for base in RULE_BASES:
        aggs[base], by_config[base] = _agg(0.40), _runs([0.39, 0.40, 0.41])
    for _, _, name in plan.rule_rows:
        aggs[name], by_config[name] = _agg(0.80), _runs([0.79, 0.80, 0.81])
    r = Results(runs=tmp_path, seeds=[1, 2, 3], aggs=aggs, by_config=by_config,
                oracle=_limit(0.98), ceiling={}, peers=[], plan=plan,
                oracle_rules={lab: _limit(0.999) for _, lab, _ in RULE_VARIANTS})
    text = "\n".join(rules_section(r))
    assert "## What the simulator's rules change" in text
    assert "| oracle (physical limit, noise on) | 98.0%" in text
    for base in RULE_BASES:
        assert f"`{base}`: 40.0% under HFO's rules against 80.0% under the earlier rules " \
               "(-40.0 pts" in text
    assert "a significant difference" in text
    assert "56.7 pts below the thesis's 96.7% under HFO's rules; going back to the earlier " \
           "rules moves it by +40.0 pts" in text
    assert rules_section(Results(runs=tmp_path, seeds=[1], aggs={}, by_config={}, oracle={},
                                 ceiling={}, peers=[],
                                 plan=study_plan(CONFIGS, tmp_path / "x", False))) == []
