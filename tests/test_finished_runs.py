"""A finished run started again says that it is finished and what to do; ``--resume`` trains
its failed phase longer and evaluates again, keeping the trials already played."""

from __future__ import annotations

import json

import pytest

from penaltyzoo.cli.main import main
from penaltyzoo.play.records import read_records

CONFIG = """
name = "capped"
seed = 3
[env]
preset = "hfo_code"
[keeper]
spec = "still"
[[phases]]
name = "hard"
max_trials = 40
kicker = { spec = "spread" }
promotion = { rule = "streak", k = 25 }
[evaluation]
trials = 6
"""


@pytest.fixture
def config(tmp_path):
    path = tmp_path / "capped.toml"
    path.write_text(CONFIG, encoding="utf-8")
    return path


def _train(config, out, *extra):
    return main(["train", str(config), "--out", str(out), "--no-progress", *extra])


def _summary(out):
    return json.loads((out / "summary.json").read_text(encoding="utf-8"))


def test_a_finished_run_says_so_and_what_to_do(config, tmp_path, capsys):
    out = tmp_path / "run"
    assert _train(config, out, "--max-trials", "8") == 0
    first = capsys.readouterr().out
    assert "finished run" not in first
    assert _train(config, out, "--max-trials", "20") == 0
    again = capsys.readouterr().out
    assert "holds a finished run (failed in phase hard after 8 training trials)" in again
    assert "new --out" in again and "--resume" in again
    assert _summary(out)["phases"][0]["trials"] == 8          # unchanged, as it says


def test_demo_on_a_finished_folder_says_so(monkeypatch, tmp_path, capsys):
    from penaltyzoo.cli.commands import demo

    calls = []
    monkeypatch.setattr(demo, "before_training", lambda *a: calls.append(a))
    monkeypatch.setattr(demo, "TrainingRun", _Stop)
    with pytest.raises(_Stopped):
        demo.run_demo(tmp_path, max_trials=5, resume=True)
    assert calls and calls[0][0] == tmp_path / "run" and calls[0][2] is True


class _Stopped(Exception):
    pass


class _Stop:
    def __init__(self, *args, **kwargs):
        raise _Stopped


def test_resume_trains_the_failed_phase_longer_and_evaluates_again(config, tmp_path, capsys):
    out = tmp_path / "run"
    assert _train(config, out, "--max-trials", "8") == 0
    before = read_records(out)
    assert _train(config, out, "--max-trials", "20", "--resume") == 0
    printed = capsys.readouterr().out
    assert "reopened" in printed and "continues from trial 8 up to 20" in printed
    after = read_records(out)
    s = _summary(out)
    assert s["phases"][0]["trials"] == 20 and s["train_trials"] == 20
    assert s["evaluation"]["trials"] == 6
    assert list(after["trial"]) == list(range(26))            # every trial once, in order
    assert (after["phase"] == "eval").sum() == 6
    kept = before[before["phase"] != "eval"].reset_index(drop=True)
    assert after.iloc[:8].reset_index(drop=True)[kept.columns].equals(kept)


def test_resume_refuses_what_it_cannot_extend(config, tmp_path, capsys):
    out = tmp_path / "run"
    assert _train(config, out, "--max-trials", "8", "--resume") == 2
    assert "holds none" in capsys.readouterr().err
    assert _train(config, out, "--max-trials", "8") == 0
    assert _train(config, out, "--max-trials", "8", "--resume") == 2
    assert "give --max-trials above 8" in capsys.readouterr().err
    assert _summary(out)["phases"][0]["trials"] == 8          # nothing was lost
