"""Issue 15, as a hostile user would try it, through the CLI in subprocesses: two processes on
one folder, kills at every phase boundary, bad specs that must write nothing, a spec that
would run a command, run state that must not be trusted, and the settings a resume keeps.
Each case asserts the exit code, the message, and that nothing already written is lost."""

from __future__ import annotations

import json
import os
import time
from pathlib import Path

import pytest
from faults_kit import (
    LEAGUE_TOML,
    TRAIN_TOML,
    TRAIN_TRIALS,
    assert_same_run,
    cli,
    die_at,
    records,
    start,
    write,
)


@pytest.fixture(scope="module")
def work(tmp_path_factory):
    """The configs and an uninterrupted reference run of each, shared by the module."""
    root = tmp_path_factory.mktemp("faults")
    train = write(root / "tiny.toml", TRAIN_TOML)
    league = write(root / "league.toml", LEAGUE_TOML)
    assert cli("train", train, "--out", root / "ref", "--no-progress").returncode == 0
    return {"root": root, "train": train, "league": league, "ref": root / "ref"}


def _held(out: Path, proc, what: str, timeout: float = 900) -> None:
    """Wait until ``proc`` holds the folder ``out``'s lock."""
    t0 = time.monotonic()
    while True:
        try:
            if json.loads((out / ".lock").read_text()).get("pid") == proc.pid:
                return
        except (OSError, ValueError):
            pass
        assert proc.poll() is None, f"{what} ended early: {proc.communicate()}"
        assert time.monotonic() - t0 < timeout, f"{what} never took {out}"
        time.sleep(0.05)


@pytest.fixture
def gate(tmp_path):
    path = tmp_path / "gate"
    path.write_text("closed")
    yield path
    path.unlink(missing_ok=True)        # never leave a first run waiting


# --------------------------------------------------------------------------- 1: the lock


def test_a_second_train_on_a_running_folder_is_refused_and_the_first_loses_nothing(work, gate):
    out = work["root"] / "two"
    first = start("train", work["train"], "--out", out, "--no-progress", gate=gate)
    _held(out, first, "the first run")
    second = cli("train", work["train"], "--out", out, "--no-progress")
    gate.unlink()
    assert second.returncode == 2
    assert f"is in use by PID {first.pid} on host {os.uname().nodename}" in second.stderr
    assert "Traceback" not in second.stderr
    stdout, stderr = first.communicate(timeout=1800)
    assert first.returncode == 0, stderr
    assert "passed" in stdout
    assert len(records(out)) == TRAIN_TRIALS
    assert_same_run(out, work["ref"])                   # its summary is true


def test_a_second_league_on_a_running_folder_is_refused(work, gate):
    out = work["root"] / "league-two"
    first = start("league", work["league"], "--out", out, "--no-progress", gate=gate)
    _held(out, first, "the first league")
    second = cli("league", work["league"], "--out", out, "--no-progress")
    gate.unlink()
    assert second.returncode == 2
    assert f"is in use by PID {first.pid}" in second.stderr
    assert first.wait(1800) == 0
    assert json.loads((out / "state.json").read_text())["stage"] == "done"
    assert (out / "summary.json").exists()


@pytest.mark.parametrize("command", ["train", "league"])
def test_two_processes_started_together_one_runs_the_other_is_refused(work, gate, command):
    """Started at the same moment, gated so that neither can finish before the other meets the
    folder: exactly one takes the lock and runs to a complete folder, the other is refused
    naming it."""
    out = work["root"] / f"together-{command}"
    both = [start(command, work[command], "--out", out, "--no-progress", gate=gate)
            for _ in range(2)]
    t0 = time.monotonic()
    while sum(p.poll() is not None for p in both) == 0:       # the loser exits, refused
        assert time.monotonic() - t0 < 900, "neither process met the other"
        time.sleep(0.05)
    loser = next(p for p in both if p.poll() is not None)
    winner = next(p for p in both if p is not loser)
    _held(out, winner, "the winner")
    gate.unlink()
    _, err = loser.communicate()
    assert loser.returncode == 2, err
    assert f"is in use by PID {winner.pid}" in err and "Traceback" not in err
    assert winner.wait(1800) == 0, winner.communicate()[1]
    if command == "train":
        assert len(records(out)) == TRAIN_TRIALS
        assert_same_run(out, work["ref"])
    else:
        assert json.loads((out / "state.json").read_text())["stage"] == "done"
        assert (out / "summary.json").exists()


def test_an_experiment_on_a_running_seed_folder_is_refused(work, gate):
    root = work["root"] / "exp"
    first = start("train", work["train"], "--out", root / "tiny" / "seed5", "--seed", "5",
                  "--no-progress", gate=gate)
    _held(root / "tiny" / "seed5", first, "the seed's run")
    second = cli("experiment", work["train"], "--seeds", "1", "--seed-start", "5",
                 "--out", root, "--workers", "1", "--no-progress")
    gate.unlink()
    assert second.returncode == 2, second.stderr
    assert f"is in use by PID {first.pid}" in second.stderr
    assert first.wait(1800) == 0


# --------------------------------------------------------------------------- 2: crash windows


@pytest.mark.parametrize("where, n, moment", [
    ("state", 1, "after the created state, before the first trial"),
    ("trial", 12, "before the first checkpoint, records already flushed"),
    ("state", 2, "just after the first checkpoint"),
    ("trial", 80, "during the evaluation"),
    ("summary", 1, "done, before the summary"),
])
def test_a_kill_at_a_phase_boundary_resumes_to_the_uninterrupted_run(work, where, n, moment):
    out = work["root"] / f"kill-{where}-{n}"
    died = die_at(where, n, "train", work["train"], "--out", out, "--no-progress")
    assert died.returncode == 137, died.stderr
    assert (out / "state.json").exists(), moment      # a run folder from its first write
    resumed = cli("train", work["train"], "--out", out, "--no-progress")
    assert resumed.returncode == 0, resumed.stderr
    assert_same_run(out, work["ref"])


def test_a_league_killed_at_its_boundaries_resumes_to_the_uninterrupted_league(work):
    ref = work["root"] / "league-ref"
    assert cli("league", work["league"], "--out", ref, "--no-progress").returncode == 0
    for where, n in (("state", 1), ("result", 3), ("summary", 1)):
        out = work["root"] / f"league-kill-{where}"
        died = die_at(where, n, "league", work["league"], "--out", out, "--no-progress")
        assert died.returncode == 137, died.stderr
        assert (out / "state.json").exists()
        assert cli("league", work["league"], "--out", out, "--no-progress").returncode == 0
        assert_same_run(out, ref)


# --------------------------------------------------------------------------- 3, 5: specs


@pytest.mark.parametrize("section, bad, message", [
    ("kicker = { spec = \"spread\" }", "kicker = { spec = \"no-such-kicker\" }",
     "phases.0.kicker: unknown kicker 'no-such-kicker'; registered kickers:"),
    ("kicker = { spec = \"spread\" }", "kicker = { spec = \"spread\", args = { wild = 1 } }",
     "phases.0.kicker: kicker spec 'spread': bad keyword arguments"),
    ("spec = \"dqn\"\n", "spec = \"no-such-keeper\"\n", "unknown keeper 'no-such-keeper'"),
])
def test_a_bad_agent_spec_or_argument_writes_nothing(work, section, bad, message):
    out = work["root"] / "bad-spec"
    config = write(work["root"] / "bad.toml", TRAIN_TOML.replace(section, bad, 1))
    r = cli("train", config, "--out", out, "--no-progress")
    assert r.returncode == 2 and message in r.stderr, r.stderr
    assert not out.exists()


def test_seed_minus_one_writes_nothing(work):
    out = work["root"] / "minus-one"
    r = cli("train", work["train"], "--out", out, "--seed", "-1", "--no-progress")
    assert r.returncode == 2 and "seed" in r.stderr and "greater than or equal to 0" in r.stderr
    assert not out.exists()


def test_a_spec_naming_a_function_is_refused_before_it_is_called(work):
    marker = work["root"] / "pwned"
    head, rest = TRAIN_TOML.split("[keeper]")
    evil = f'[keeper]\nspec = "os:system"\nargs = {{ command = "touch {marker}" }}\n\n'
    config = write(work["root"] / "evil.toml", head + evil + "[[phases]]" +
                   rest.split("[[phases]]", 1)[1])
    r = cli("train", config, "--out", work["root"] / "evil", "--no-progress")
    assert r.returncode == 2
    assert "keeper spec 'os:system' names a function" in r.stderr
    assert not marker.exists()
    assert not (work["root"] / "evil").exists()


# --------------------------------------------------------------------------- 7: run state


def _copy_run(work, name: str) -> Path:
    import shutil

    out = work["root"] / name
    shutil.copytree(work["ref"], out)
    (out / ".lock").unlink()
    return out


def _state(out: Path) -> dict:
    return json.loads((out / "state.json").read_text())


@pytest.mark.parametrize("change, message", [
    (lambda s: [s], "holds a JSON list, not an object"),
    (lambda s: {**s, "keeper_ckpt": 123}, "keeper_ckpt: Input should be a valid string"),
    (lambda s: {**s, "keeper_ckpt": "../../../etc/passwd"},
     "keeper_ckpt: Value error, must be a file name inside checkpoints/"),
])
def test_run_state_is_checked_before_it_is_trusted(work, change, message):
    out = _copy_run(work, "state-bad")
    try:
        (out / "state.json").write_text(json.dumps(change(_state(out))))
        for args in (("eval", "--keeper", out, "--trials", "5", "--no-progress"),
                     ("train", work["train"], "--out", out, "--no-progress")):
            r = cli(*args)
            assert r.returncode == 2, r.stderr
            assert message in r.stderr and "Traceback" not in r.stderr
    finally:
        import shutil

        shutil.rmtree(out)


def test_a_bit_flip_in_a_checkpoint_is_a_clear_error_naming_the_file(work):
    out = _copy_run(work, "flipped")
    ckpt = out / "checkpoints" / _state(out)["keeper_ckpt"]
    data = bytearray(ckpt.read_bytes())
    data[len(data) // 2] ^= 0x01
    ckpt.write_bytes(bytes(data))
    r = cli("eval", "--keeper", out, "--trials", "5", "--no-progress")
    assert r.returncode == 2
    assert f"checkpoint {ckpt} is damaged: its SHA-256" in r.stderr


def test_eval_of_zero_trials_is_refused(work):
    r = cli("eval", "--keeper", "still", "--trials", "0", "--no-progress")
    assert r.returncode == 2 and "--trials must be at least 1" in r.stderr
    assert "KeyError" not in r.stderr


def test_max_trials_is_kept_on_resume_and_in_the_hint(work, tmp_path):
    out = tmp_path / "capped"
    died = die_at("trial", 20, "train", work["train"], "--out", out, "--max-trials", "10",
                  "--no-progress")
    assert died.returncode == 137
    r = cli("train", work["train"], "--out", out, "--no-progress")     # the flag forgotten
    assert r.returncode == 0, r.stderr
    assert json.loads((out / "summary.json").read_text())["train_trials"] == 20
    # finished: another cap reads it back as it ended, and says so (--resume would reopen it)
    r = cli("train", work["train"], "--out", out, "--max-trials", "12", "--no-progress")
    assert r.returncode == 0 and "holds a finished run" in r.stdout, r.stderr
    assert json.loads((out / "summary.json").read_text())["train_trials"] == 20
