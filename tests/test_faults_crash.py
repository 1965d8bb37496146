"""Issue 15: ``kill -9`` at random moments of a short training run and of a small league,
resumed each time: the records and the summary are those of an uninterrupted run, with no trial
lost and none counted twice.  N = 10 kills of each in every run (CI's too); 30 of each under
``-m soak`` (about 4 minutes, left out of the default run to keep the suite in CI's time)."""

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


def _span(args: tuple, out: Path) -> float:
    """The uninterrupted run into ``out``: how long it holds its folder (seconds)."""
    proc = start(*args, "--out", out, "--no-progress")
    while _holder(out / ".lock") != proc.pid and proc.poll() is None:
        time.sleep(0.02)
    t0 = time.monotonic()
    _, stderr = proc.communicate(timeout=900)
    assert proc.returncode == 0, stderr
    return time.monotonic() - t0


def _kill_and_resume(args: tuple, out: Path, kills: int, span: float,
                     rng: np.random.Generator) -> int:
    """``kills`` times: start the run, kill -9 it at a random moment; then run it to its end.
    Returns how many kills found it still running.  Each restart resumes, so the delays are
    drawn over the run's span shared out among the kills (mean ``span / kills``): the kills
    then fall across the whole life of the folder rather than all after its end."""
    landed = 0
    for _ in range(kills):
        proc = start(*args, "--out", out, "--no-progress")
        while _holder(out / ".lock") != proc.pid and proc.poll() is None:
            time.sleep(0.01)
        time.sleep(rng.uniform(0, 2 * span / kills))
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
    landed = _kill_and_resume(args, out, kills, span, np.random.default_rng(seed))
    assert landed >= kills // 2          # most kills met a running process
    assert_same_run(out, tmp_path / "ref")


def test_random_kills_of_a_training_run_resume_to_the_uninterrupted_run(tmp_path):
    _crash_test(tmp_path, "train", TRAIN_TOML, kills=10, seed=15)


def test_random_kills_of_a_league_resume_to_the_uninterrupted_league(tmp_path):
    _crash_test(tmp_path, "league", LEAGUE_TOML, kills=10, seed=15)


@pytest.mark.slow
@pytest.mark.soak
@pytest.mark.parametrize("kind, text", [("train", TRAIN_TOML), ("league", LEAGUE_TOML)])
def test_many_random_kills_resume_to_the_uninterrupted_run(tmp_path, kind, text):
    _crash_test(tmp_path, kind, text, kills=30, seed=1015)
