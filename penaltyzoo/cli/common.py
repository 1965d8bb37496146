"""What several commands share: the command line as typed, the three rates of an evaluation,
the outcome table, and a training run's summary."""

from __future__ import annotations

import argparse
import shlex
import sys
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.core.outcomes import MISSES
from penaltyzoo.train.config import Config
from penaltyzoo.train.extend import finished_note, finished_state, reopen
from penaltyzoo.train.run_folder import RunExists, RunFolder

# The clone the package runs from (an editable install, or PYTHONPATH): the studies read its
# configs/ and write its results/ whatever the working directory.
CLONE = Path(__file__).resolve().parents[2]


def clone_folder(name: str) -> Path:
    """The clone's folder ``name`` (``configs``, ``results``); outside a clone (an installed
    wheel), ``name`` under the working directory."""
    in_clone = (CLONE / "pyproject.toml").is_file() and (CLONE / "configs").is_dir()
    return CLONE / name if in_clone else Path(name)


def add_folder_arguments(p: argparse.ArgumentParser) -> None:
    """``--configs DIR`` and ``--results DIR`` (also ``--out``), by default the clone's."""
    configs, results = clone_folder("configs"), clone_folder("results")
    p.add_argument("--configs", type=Path, default=configs, metavar="DIR",
                   help="the folder of the study's config TOMLs (default: the clone's configs/, "
                        "or ./configs outside a clone)")
    p.add_argument("--results", "--out", dest="results", type=Path, default=results,
                   metavar="DIR", help="the folder the report is written to (default: the "
                   "clone's results/, or ./results outside a clone)")


BACKENDS = ("serial", "local", "ray")


def add_backend_arguments(p: argparse.ArgumentParser, backend: str | None = "local",
                          workers: int | None = 2) -> None:
    """``--backend`` and ``--workers``: where a command's matches run."""
    shown = backend or "the config's, local processes"
    count = "the config's" if workers is None else str(workers)
    p.add_argument("--backend", choices=BACKENDS, default=backend,
                   help=f"where matches run: in this process (serial), in worker processes "
                        f"(local) or on Ray (default: {shown})")
    p.add_argument("--workers", type=int, default=workers,
                   help=f"worker processes / Ray CPUs (default: {count})")


def add_progress_argument(p: argparse.ArgumentParser) -> None:
    p.add_argument("--no-progress", action="store_true",
                   help="no progress bars or progress lines on stderr")


def command_line() -> str:
    """The command as the user typed it, quoted so that it can be pasted back."""
    return " ".join(["penaltyzoo", *(shlex.quote(a) for a in sys.argv[1:])])


# The glossary (docs/conventions.md, analysis.numbers.VOCABULARY) names each once.
RATES = (("save rate on target", "shots on target that were not goals"),
         ("catch rate", "trials the keeper caught the ball"),
         ("save rate", "trials that were not goals, misses included"))


def rate_lines(outcomes: dict[str, int]) -> list[str]:
    """The save rate on target, the catch rate and the save rate over all trials of
    ``outcomes`` (counts by outcome), each in % with its 95% Wilson interval and what it
    counts."""
    trials = sum(outcomes.values())
    goals = outcomes.get("goal", 0)
    on_target = trials - sum(outcomes.get(o, 0) for o in MISSES)
    counts = ((on_target - goals, on_target), (outcomes.get("save", 0), trials),
              (trials - goals, trials))
    lines = []
    for (name, what), (k, n) in zip(RATES, counts, strict=True):
        if n == 0:
            lines.append(f"{name:<20s}  {numbers.MISSING}  ({what}: none)")
            continue
        lo, hi = wilson_interval(k, n)
        lines.append(f"{name:<20s}{numbers.rate(k / n):>7s}  95% Wilson "
                     f"{numbers.interval(lo, hi)}  ({what}: {k}/{n})")
    return lines


def outcome_text(table: pd.DataFrame) -> str:
    """An outcome table (analysis.tables.outcome_table) as text, its shares in %."""
    return table.to_string(index=False, formatters={"share": numbers.rate})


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
        print(f"  evaluation: {ev['trials']} greedy trials vs {ev['kicker']}; "
              f"{ev.get('side_bias', {}).get('verdict', '')}")
        for line in rate_lines(ev.get("outcomes", {})):
            print(f"    {line}")
    print(f"  records, checkpoints and summary.json in {s['run_dir']}")
