"""The run folder (create, resume or refuse; state, checkpoints, the stop flag) and the phase
hooks a training run calls without knowing what they do."""

from __future__ import annotations

import json
import signal

import pytest

from penaltyzoo.core.toml import read_toml
from penaltyzoo.play.records import read_records
from penaltyzoo.train.config import parse_config
from penaltyzoo.train.hooks import PHASE_HOOKS, register_phase_hook
from penaltyzoo.train.run import TrainingRun
from penaltyzoo.train.run_folder import RunExists, RunFolder, StopFlag, checkpoint_name

CONFIG = {"name": "x", "seed": 1, "phases": [{"name": "a", "kicker": {"spec": "spread"}}]}


def _read(path):
    return read_toml(path)


def test_a_fresh_folder_is_created_and_resumed_with_the_same_config(tmp_path):
    folder = RunFolder(tmp_path / "run")
    assert folder.open(CONFIG, _read) is None
    assert folder.checkpoints.is_dir() and _read(folder.config_path) == CONFIG
    folder.write_state({"version": 1, "trial": 7})
    assert folder.open({**CONFIG, "phases": ({"name": "a", "kicker": {"spec": "spread"}},)},
                       _read) == {"version": 1, "trial": 7}          # tuples equal lists


@pytest.mark.parametrize("what, command", [("run", "train"), ("league", "league")])
def test_another_run_or_a_foreign_folder_is_refused_by_name(tmp_path, what, command):
    folder = RunFolder(tmp_path / "run", what, command)
    folder.open(CONFIG, _read)
    folder.write_state({"version": 1})
    with pytest.raises(RunExists, match=f"holds a {what} of a different config or seed; resume "
                       f"it with `penaltyzoo {command} .*config.toml --out .*run` or choose"):
        folder.open({**CONFIG, "seed": 2}, _read)
    folder.config_path.write_text("name = [")
    with pytest.raises(RunExists, match=f"holds a {what} whose config.toml cannot be read"):
        folder.open(CONFIG, _read)
    (tmp_path / "other").mkdir()
    (tmp_path / "other" / "notes.txt").write_text("mine")
    with pytest.raises(RunExists, match=f"not a penaltyzoo {what} folder; choose another --out"):
        RunFolder(tmp_path / "other", what, command).open(CONFIG, _read)


def test_a_corrupt_or_foreign_state_is_refused(tmp_path):
    folder = RunFolder(tmp_path, "league", "league", kind="league")
    folder.state_path.write_text("{")
    with pytest.raises(RunExists, match="is corrupt"):
        folder.read_state()
    folder.state_path.write_text(json.dumps({"version": 1}))
    with pytest.raises(RunExists, match="is not a league state of version 1"):
        folder.read_state()


def test_checkpoints_not_named_by_the_state_are_removed(tmp_path):
    folder = RunFolder(tmp_path)
    folder.open(CONFIG, _read)
    names = [checkpoint_name("keeper", t) for t in (250, 500)] + ["kicker-00000500.ckpt"]
    for name in names:
        folder.checkpoint(name).write_bytes(b"x")
    assert sorted(folder.prune_checkpoints({names[1], names[2], None})) == [names[0]]
    assert sorted(p.name for p in folder.checkpoints.iterdir()) == names[1:]
    assert names[0] == "keeper-00000250.ckpt"


def test_the_stop_flag_stops_at_the_boundary_then_at_once():
    with StopFlag(after=3) as stop:
        assert not stop.due(2) and stop.due(3)
    with StopFlag() as stop:
        signal.raise_signal(signal.SIGINT)           # the first Ctrl-C: stop when convenient
        assert stop.requested and stop.due(0)
        with pytest.raises(KeyboardInterrupt):       # the second: now
            signal.raise_signal(signal.SIGINT)
    assert signal.getsignal(signal.SIGINT) is signal.default_int_handler


# --------------------------------------------------------------------------- phase hooks


class AimAtTheOpenSide:
    """A user's hook: probes the phase's own kicker, then aims every shot at the keeper's
    right."""

    needs_previous_phase = False

    def __init__(self):
        self.calls = 0

    def before_phase(self, index, phase, play):
        self.calls += 1
        rows = play(7, index)
        return None if rows is None else {"trials": len(rows), "side": "right"}

    def kicker_args(self, record):
        return {"side": record["side"], "probability": 1.0}


@pytest.fixture
def aim_hook():
    hook = AimAtTheOpenSide()
    register_phase_hook("aim", hook)
    yield hook
    PHASE_HOOKS.pop("aim")


def test_a_registered_hook_runs_before_its_phase(aim_hook, tmp_path):
    cfg = parse_config({"name": "hooked", "keeper": {"spec": "still"},
                        "phases": [{"name": "p", "max_trials": 20, "remedy": "aim",
                                    "promotion": {"rule": "never"},
                                    "kicker": {"spec": "corner", "args": {"side": "left"}}}],
                        "evaluation": {"trials": 3}})
    summary = TrainingRun(cfg, tmp_path / "run", progress=False).run()
    assert summary["probes"] == {"0": {"trials": 7, "side": "right"}}
    df = read_records(tmp_path / "run")
    assert (df["phase"] == "p:probe").sum() == 7
    assert (df[df["phase"] == "p"]["shot_angle_deg"] < 0).all()     # aimed at the right
    assert aim_hook.calls == 1


def test_an_unknown_remedy_names_the_valid_ones():
    with pytest.raises(ValueError, match="unknown remedy 'magic'; valid: none, weak_side"):
        parse_config({**CONFIG, "phases": [{"name": "a", "kicker": {"spec": "spread"},
                                            "remedy": "magic"}]})
