"""Issue 15: ``kill -9`` at random moments of a short training run and of a small league,
resumed each time: the records and the summary are those of an uninterrupted run, with no trial
lost and none counted twice.  N = 10 kills of each here; more under ``-m slow``."""

from __future__ import annotations

import json
import time
from pathlib import Path

import numpy as np
import pytest
from faults_kit import LEAGUE_TOML, TRAIN_TOML, assert_same_run, cli, start, write


def _holder(lock: Path) -> int | None:
    try:
        return json.loads(lock.read_text()).get("pid")
    except (OSError, ValueError):
        return None


def _done(run_dir: Path) -> bool:
    try:
        return json.loads((run_dir / "state.json").read_text()).get("stage") == "done"
    except (OSError, ValueError, AttributeError):
        return False


def _span(args: tuple, out: Path) -> float:
    """The uninterrupted run into ``out``: how long it holds its folder until its state says
    it is done (seconds; the summary and the exit after it are not what the kills test)."""
    proc = start(*args, "--out", out, "--no-progress")
    while _holder(out / ".lock") != proc.pid and proc.poll() is None:
        time.sleep(0.02)
    t0 = time.monotonic()
    while not _done(out) and proc.poll() is None:
        time.sleep(0.02)
    span = time.monotonic() - t0
    _, stderr = proc.communicate(timeout=900)
    assert proc.returncode == 0, stderr
    return span


def _committed(run_dir: Path) -> int:
    """The trials the folder's state has committed (0 before it has one)."""
    try:
        return int(json.loads((run_dir / "state.json").read_text())["trial"])
    except (OSError, ValueError, KeyError, TypeError):
        return 0


def _kill_and_resume(args: tuple, out: Path, kills: int, span: float, total: int,
                     rng: np.random.Generator) -> int:
    """``kills`` times: start the run, kill -9 it at a random moment of what is left of its
    work (``span`` scaled by the share of its ``total`` trials not yet committed: a resumed
    run has less ahead of it, the faster its checkpoints the less); then run it to its end.
    Returns how many kills found it still running."""
    landed = 0
    for _ in range(kills):
        left = max(0.05, 1 - _committed(out) / total)
        proc = start(*args, "--out", out, "--no-progress")
        while _holder(out / ".lock") != proc.pid and proc.poll() is None:
            time.sleep(0.01)
        time.sleep(rng.uniform(0, span * left))
        landed += proc.poll() is None
        proc.kill()
        proc.communicate()
    final = cli(*args, "--out", out, "--no-progress")
    assert final.returncode == 0, final.stderr
    return landed


def _crash_test(tmp_path: Path, kind: str, text: str, kills: int, seed: int) -> None:
    config = write(tmp_path / f"{kind}.toml", text)
    args = (kind, config)
    span = _span(args, tmp_path / "ref")
    out = tmp_path / "crashed"
    total = _committed(tmp_path / "ref")
    landed = _kill_and_resume(args, out, kills, span, total, np.random.default_rng(seed))
    assert landed >= kills // 2          # most kills met a running process
    assert_same_run(out, tmp_path / "ref")


def test_random_kills_of_a_training_run_resume_to_the_uninterrupted_run(tmp_path):
    _crash_test(tmp_path, "train", TRAIN_TOML, kills=10, seed=15)


def test_random_kills_of_a_league_resume_to_the_uninterrupted_league(tmp_path):
    _crash_test(tmp_path, "league", LEAGUE_TOML, kills=10, seed=15)


@pytest.mark.slow
@pytest.mark.parametrize("kind, text", [("train", TRAIN_TOML), ("league", LEAGUE_TOML)])
def test_many_random_kills_resume_to_the_uninterrupted_run(tmp_path, kind, text):
    _crash_test(tmp_path, kind, text, kills=30, seed=1015)
