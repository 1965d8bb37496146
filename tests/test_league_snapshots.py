"""A league's frozen snapshots are stored as weights only (issue 15, item 8): a DQN learner's
snapshot file holds no replay and no optimiser, and the league plays exactly as it did when
its snapshots were whole checkpoints."""

from __future__ import annotations

import json

import pandas as pd

import penaltyzoo.league.run.state as league_state
import penaltyzoo.league.workers.tasks as league_tasks
from penaltyzoo.agents.dqn.container import read_tree
from penaltyzoo.play.records import read_records
from tests.test_league import run_league


def _entries(out):
    return {e["name"]: e for e in json.loads((out / "state.json").read_text())["entries"]}


def test_a_dqn_learners_snapshots_hold_its_weights_alone(tmp_path):
    _, out = run_league(tmp_path, snapshots={"every": 1, "initial": True})
    state = json.loads((out / "state.json").read_text())
    learner = next(x for x in state["learners"] if x["name"] == "dqn")
    snapshots = [e for e in state["entries"] if e["source"] == "dqn"]
    assert [e["version"] for e in snapshots] == [0, 1, 2]
    full = out / "checkpoints" / learner["checkpoint"]
    assert "replay" in read_tree(full)
    # the learner's whole checkpoint: the file and the replay segments it names
    whole = full.stat().st_size + sum(
        (out / "checkpoints" / f).stat().st_size
        for f in state.get("checkpoint_files", {}).get(learner["checkpoint"], []))
    for e in snapshots:
        path = out / "checkpoints" / e["checkpoint"]
        assert e["checkpoint"] == f"{e['name']}-weights.ckpt"
        saved = read_tree(path)
        assert saved["content"] == "weights" and "replay" not in saved
        assert path.stat().st_size < whole / 4
        assert e["checkpoint"] in state["checksums"]
    # the bandit kicker cannot save its weights alone: its snapshots are its checkpoints
    assert all(not e["checkpoint"].endswith("-weights.ckpt")
               for e in state["entries"] if e["source"] == "bandit")


def test_weights_only_snapshots_play_as_whole_checkpoints_did(tmp_path, monkeypatch):
    _, lean = run_league(tmp_path, "lean")
    monkeypatch.setattr(league_tasks, "frozen_bytes", lambda agent: None)
    monkeypatch.setattr(league_state, "frozen_bytes", lambda agent: None)
    _, whole = run_league(tmp_path, "whole")
    assert any(e["checkpoint"].endswith("-weights.ckpt") for e in _entries(lean).values())
    assert not any((e["checkpoint"] or "").endswith("-weights.ckpt")
                   for e in _entries(whole).values())
    pd.testing.assert_frame_equal(read_records(lean).drop(columns=["run"]),
                                  read_records(whole).drop(columns=["run"]))
    for name in ("ratings", "payoff"):
        assert (json.loads((lean / "state.json").read_text())[name]
                == json.loads((whole / "state.json").read_text())[name])
