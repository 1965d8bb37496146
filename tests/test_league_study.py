"""The league study end to end, tiny: psro leagues of a DQN and a plan-bandit keeper, their
NashConv, and the report's table of each keeper learner as a best response."""

from __future__ import annotations

import json
import re
from pathlib import Path

from penaltyzoo.cli import main

ROOT = Path(__file__).resolve().parents[1]


def _tiny(tmp_path: Path) -> Path:
    text = (ROOT / "configs" / "league-small.toml").read_text()
    for key, value in (("trials_per_match", 40), ("eval_trials", 20), ("matches_per_generation",
                                                                        2)):
        text = re.sub(rf"(?m)^{key} = \d+", f"{key} = {value}", text)
    text = text.replace('name = "league-small"', 'name = "tiny"')
    path = tmp_path / "tiny.toml"
    path.write_text(text)
    return path


def test_the_study_reports_each_keeper_learner_as_a_best_response(tmp_path):
    out = tmp_path / "out"
    code = main(["league-study", str(_tiny(tmp_path)), "--meta", "psro,pfsp", "--seeds", "1",
                 "--generations", "2", "--shot-trials", "30", "--plan-trials", "20",
                 "--mixture-trials", "40", "--fresh-trials", "50", "--dqn-trials", "0",
                 "--runs", str(tmp_path / "runs"),
                 "--out", str(out), "--backend", "serial", "--no-progress"])
    assert code == 0
    result = json.loads((out / "league-study.json").read_text())
    assert {r["meta"] for r in result["rows"]} == {"psro", "pfsp"}
    learners = {r["learner"] for r in result["responses"]}
    assert learners == {"dqn", "plans"}                  # psro learners only, both keepers
    for r in result["responses"]:
        assert r["meta"] == "psro" and 0.0 <= r["rate"] <= 1.0 and 0.0 <= r["grid_rate"] <= 1.0
        assert abs(r["gap"] - (r["rate"] - r["grid_rate"])) < 1e-12
    # the chosen best responses measured again on --fresh-trials, not the selection's 30 and 20
    for row in result["rows"]:
        cached = Path(row["run_dir"]) / "league-eval"
        for what in ("shot", "plan"):
            (trials, _), = json.loads((cached / f"fresh-{what}-50-s1.json").read_text())
            assert trials == 50
    text = (out / "league.md").read_text()
    assert "Each psro keeper learner as a best response" in text
    assert re.search(r"\| plans \| \d+ \|", text) and re.search(r"\| dqn \| \d+ \|", text)
