"""What several commands share: the command line as typed, and a training run's summary."""

from __future__ import annotations

import shlex
import sys
from pathlib import Path
from typing import Any

from penaltyzoo.train.config import Config
from penaltyzoo.train.extend import finished_note, finished_state, reopen
from penaltyzoo.train.run_folder import RunExists, RunFolder


def command_line() -> str:
    """The command as the user typed it, quoted so that it can be pasted back."""
    return " ".join(["penaltyzoo", *(shlex.quote(a) for a in sys.argv[1:])])


def before_training(run_dir: Path, cfg: Config, resume: bool, max_trials: int | None) -> None:
    """``--resume``: reopen the finished run in ``run_dir`` to train its failed phase longer;
    without it, a finished run is said to be finished (its saved summary follows)."""
    folder = RunFolder(run_dir)
    if resume:
        print(reopen(folder, cfg, max_trials))
        return
    try:
        state = finished_state(folder)
    except RunExists:
        return                      # TrainingRun refuses it with the reason
    if state is not None:
        print(finished_note(folder, state))


def print_summary(s: dict[str, Any]) -> None:
    if s.get("status") == "interrupted":
        print(f"interrupted after trial {s['trial']}; resume with: {s['resume']}")
        return
    print(f"run {s['run_dir']}: {s['status']}")
    for p in s["phases"]:
        mark = "passed" if p["passed"] else "FAILED"
        print(f"  phase {p['name']}: {p['trials']} trials, {mark} (best streak {p['best_streak']})")
    ev = s["evaluation"]
    if ev.get("trials"):
        lo, hi = ev["save_rate_ci95"]
        print(f"  evaluation: {ev['trials']} greedy trials vs {ev['kicker']}: save rate "
              f"{ev['save_rate']:.3f} [{lo:.3f}, {hi:.3f}]; "
              f"{ev.get('side_bias', {}).get('verdict', '')}")
    print(f"  records, checkpoints and summary.json in {s['run_dir']}")
