"""The weak-side remedy phase, and reports on runs that are still running."""

from __future__ import annotations

import json
import textwrap

import pytest

from penaltyzoo.cli.report import load_run, report_runs
from penaltyzoo.play.records import read_records
from penaltyzoo.train.config import parse_config
from penaltyzoo.train.run import TrainingRun

LEFTY = textwrap.dedent('''
    from penaltyzoo import BaseAgent

    class LeftyKeeper(BaseAgent):
        """Always dashes to its left at full power: strong left, weak right."""
        name = "lefty"
        def act(self, observation, info):
            return 2
''')


@pytest.fixture
def lefty(tmp_path, monkeypatch):
    (tmp_path / "lefty_keeper.py").write_text(LEFTY)
    monkeypatch.syspath_prepend(str(tmp_path))
    return "lefty_keeper:LeftyKeeper"


def _cfg(keeper: str, remedy: str = "weak_side") -> dict:
    return {
        "name": "remedy",
        "env": {"preset": "hfo_code"},
        "keeper": {"spec": keeper},
        "phases": [
            {"name": "p1", "max_trials": 30, "promotion": {"rule": "never"},
             "kicker": {"spec": "spread", "args": {"angle_range": [-30, 30]}}},
            {"name": "weak", "max_trials": 60, "promotion": {"rule": "never"},
             "remedy": remedy, "probe_trials": 120,
             "kicker": {"spec": "corner", "args": {"probability": 1.0,
                                                   "angle_range": [15, 30]}}},
        ],
        "evaluation": {"trials": 10},
    }


def test_weak_side_phase_aims_at_the_probed_weak_side(lefty, tmp_path):
    summary = TrainingRun(parse_config(_cfg(lefty)), tmp_path / "run", progress=False).run()
    probe = summary["probes"]["1"]
    assert probe["weak_side"] == "right" and probe["significant"]
    assert probe["save_rate_left"] > probe["save_rate_right"]
    df = read_records(tmp_path / "run")
    assert (df["phase"] == "weak:probe").sum() == 120
    weak = df[df["phase"] == "weak"]
    # every shot aimed right; a ball that bounced back off a post has no crossing point (side
    # "none"), every other one crossed on the right
    assert len(weak) == 60 and (weak["shot_angle_deg"] < 0).all()
    crossed = weak[weak["side"] != "none"]
    assert len(crossed) >= 55 and (crossed["side"] == "right").all()
    assert list(df["trial"]) == list(range(len(df)))


def test_remedy_on_the_first_phase_is_refused(lefty):
    cfg = _cfg(lefty)
    cfg["phases"] = cfg["phases"][1:]
    with pytest.raises(ValueError, match="remedy"):
        parse_config(cfg)


def test_report_works_on_a_running_run_and_refuses_foreign_folders(lefty, tmp_path):
    cfg = parse_config(_cfg(lefty, remedy="none"))
    TrainingRun(cfg, tmp_path / "run", progress=False, stop_after=40).run()
    run = load_run(tmp_path / "run")
    assert run.summary == {"status": "running"} and len(run.records) == 40
    paths = report_runs([tmp_path / "run"], tmp_path / "rep", "test")
    assert paths["markdown"].read_text().count("weak side") >= 1
    (tmp_path / "foreign").mkdir()
    (tmp_path / "foreign" / "notes.txt").write_text("hello")
    with pytest.raises(ValueError, match="not a penaltyzoo run folder"):
        load_run(tmp_path / "foreign")
    with pytest.raises(FileNotFoundError):
        load_run(tmp_path / "missing")
    json.loads((tmp_path / "run" / "state.json").read_text())


def test_a_probe_cut_short_is_played_again_on_resume(lefty, tmp_path):
    cfg = parse_config(_cfg(lefty))
    straight = TrainingRun(cfg, tmp_path / "straight", progress=False).run()
    first = TrainingRun(cfg, tmp_path / "cut", progress=False, stop_after=80).run()
    assert first["status"] == "interrupted"
    # stopped 50 trials into the probe: they are forgotten, the probe plays again
    assert len(read_records(tmp_path / "cut")) == 30
    again = TrainingRun(cfg, tmp_path / "cut", progress=False).run()
    assert again["probes"] == straight["probes"]
    a = read_records(tmp_path / "straight").drop(columns=["run"])
    b = read_records(tmp_path / "cut").drop(columns=["run"])
    assert a.equals(b)
