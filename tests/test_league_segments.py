"""A learner's league checkpoint grows by what it learned: the DQN learner's replay is saved as
segment files, each generation writing only its new rows; state.json names every checkpoint's
segments with their SHA-256, the folder keeps the segments a kept checkpoint needs, and a
missing or damaged segment is refused by name, on resume and by every reader of the folder."""

from __future__ import annotations

import json
import shutil

import pytest

from penaltyzoo.agents.dqn.keeper import DQNKeeper
from penaltyzoo.league.equilibrium.saved import SavedLeague
from penaltyzoo.league.run.config import parse_league_config
from penaltyzoo.league.run.coordinator import League
from penaltyzoo.league.run.folder_trust import read_league_state, read_trusted_files
from penaltyzoo.league.workers.backends import SerialBackend
from penaltyzoo.train.run_folder import RunExists
from tests.test_league import assert_same_league, comparable, run_league, tiny_league


def _state(folder):
    return json.loads((folder / "state.json").read_text())


def _segments(folder):
    return {p.name: p.read_bytes() for p in (folder / "checkpoints").glob("*.seg")}


@pytest.fixture(scope="module")
def leagues(tmp_path_factory):
    """The tiny league over 3 generations, and its state after each of them."""
    root = tmp_path_factory.mktemp("segments")
    cfg = parse_league_config(tiny_league(league={"generations": 3}))
    out, seen = root / "run", []
    for _ in range(3):
        League(cfg, out, progress=False, backend=SerialBackend(), stop_after=1).run()
        seen.append((_state(out), _segments(out)))
    return {"root": root, "cfg": cfg, "out": out, "seen": seen}


def test_each_generation_writes_only_its_own_segment(leagues):
    (s1, seg1), (s2, seg2), _ = leagues["seen"]
    assert s1["checkpoint_files"] == {"dqn@v1.ckpt": ["dqn@v1.seg"]}
    assert s2["checkpoint_files"] == {"dqn@v2.ckpt": ["dqn@v1.seg", "dqn@v2.seg"]}
    assert seg2["dqn@v1.seg"] == seg1["dqn@v1.seg"]         # not rewritten
    for name in seg2:
        assert name in s2["checksums"]
    # the old checkpoint went, its segment stayed while the new checkpoint needed it
    assert "dqn@v1.seg" in seg2 and "dqn@v1.ckpt" not in s2["checksums"]
    # the ring (500 rows) has overwritten all of generation 1's rows by generation 3
    s3, seg3 = leagues["seen"][2]
    assert s3["checkpoint_files"] == {"dqn@v3.ckpt": ["dqn@v2.seg", "dqn@v3.seg"]}
    assert sorted(seg3) == ["dqn@v2.seg", "dqn@v3.seg"]


def test_segments_give_the_league_a_whole_checkpoint_gives(leagues, tmp_path, monkeypatch):
    _, incremental = run_league(tmp_path, "incremental", league={"generations": 3})
    # a DQN learner that cannot save incrementally writes its whole replay every generation
    monkeypatch.setattr(DQNKeeper, "save_incremental", None)
    _, whole = run_league(tmp_path, "whole", league={"generations": 3})
    assert _segments(incremental) and not _segments(whole)
    assert "checkpoint_files" not in _state(whole)
    a, b = comparable(incremental), comparable(whole)
    assert a[0].equals(b[0]) and a[1] == b[1]


def test_resume_from_segments_gives_the_uninterrupted_league(leagues, tmp_path):
    _, straight = run_league(tmp_path, "straight", league={"generations": 3})
    resumed = tmp_path / "resumed"
    shutil.copytree(leagues["out"], resumed)
    League(leagues["cfg"], resumed, progress=False, backend=SerialBackend()).run()
    League(leagues["cfg"], straight, progress=False, backend=SerialBackend()).run()
    assert_same_league(straight, resumed)


@pytest.mark.parametrize("harm, message", [
    (lambda p: p.unlink(), r"dqn@v2\.seg, which does not exist"),
    (lambda p: p.write_bytes(p.read_bytes()[:-3]), r"dqn@v2\.seg is damaged"),
], ids=["missing", "damaged"])
def test_resume_refuses_a_harmed_segment_by_name_and_keeps_the_folder(leagues, tmp_path,
                                                                     harm, message):
    folder = tmp_path / "harmed"
    shutil.copytree(leagues["out"], folder)
    harm(folder / "checkpoints" / "dqn@v2.seg")
    before = {p.name: p.read_bytes() for p in folder.rglob("*") if p.is_file()}
    with pytest.raises(RunExists, match=message):
        League(leagues["cfg"], folder, progress=False, backend=SerialBackend()).run()
    after = {p.name: p.read_bytes() for p in folder.rglob("*") if p.is_file()}
    assert after == before


def _edit(folder, change):
    state = _state(folder)
    change(state)
    (folder / "state.json").write_text(json.dumps(state))


@pytest.mark.parametrize("change, message", [
    (lambda s: s["checksums"].pop("dqn@v2.seg"),
     r"checkpoint_files\.dqn@v3\.ckpt: side file 'dqn@v2\.seg' has no SHA-256"),
    (lambda s: s["checkpoint_files"].update({"ghost.ckpt": []}),
     r"checkpoint_files\.ghost\.ckpt: not a checkpoint the state names"),
    (lambda s: s["checkpoint_files"]["dqn@v3.ckpt"].append("../x.seg"),
     r"checkpoint_files"),
], ids=["no-checksum", "unnamed-checkpoint", "not-a-file-name"])
def test_a_crafted_side_file_record_is_refused(leagues, tmp_path, change, message):
    folder = tmp_path / "crafted"
    shutil.copytree(leagues["out"], folder)
    _edit(folder, change)
    with pytest.raises(ValueError, match=message) as err:
        read_league_state(folder)
    assert "\n" not in str(err.value)


def test_a_reader_gets_the_segments_checked(leagues, tmp_path):
    folder = tmp_path / "read"
    shutil.copytree(leagues["out"], folder)
    state = _state(folder)
    files = read_trusted_files(folder, state["checksums"], state["checkpoint_files"],
                               "dqn@v3.ckpt")
    assert sorted(files) == ["dqn@v2.seg", "dqn@v3.seg"]
    (folder / "checkpoints" / "dqn@v2.seg").write_bytes(b"garbage")
    with pytest.raises(ValueError, match=r"dqn@v2\.seg is damaged.*'dqn@v3\.ckpt' needs"):
        read_trusted_files(folder, state["checksums"], state["checkpoint_files"],
                           "dqn@v3.ckpt")
    assert SavedLeague(folder).state.checkpoint_files == state["checkpoint_files"]
