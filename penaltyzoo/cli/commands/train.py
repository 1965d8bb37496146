"""``penaltyzoo train CONFIG``: train a keeper from a TOML config (resumes if interrupted)."""

from __future__ import annotations

import argparse
from pathlib import Path

from penaltyzoo.cli.common import command_line, print_summary
from penaltyzoo.train.config import load_config
from penaltyzoo.train.run import TrainingRun, default_run_dir


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("config", type=Path, help="a TOML config, e.g. configs/thesis-shaped.toml")
    p.add_argument("--seed", type=int, help="the run's seed (default: the config's)")
    p.add_argument("--out", type=Path, help="run folder (default: RUNS/<name>-seed<seed>)")
    p.add_argument("--runs", type=Path, default=Path("runs"), help="root of run folders")
    p.add_argument("--max-trials", type=int, help="cap every phase's trial budget (smoke runs)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")


def run(args: argparse.Namespace) -> int:
    overrides = {"seed": args.seed} if args.seed is not None else {}
    cfg = load_config(args.config, overrides)
    out = args.out or default_run_dir(cfg, cfg.seed, args.runs)
    summary = TrainingRun(cfg, out, progress=not args.no_progress, max_trials=args.max_trials,
                          command=command_line()).run()
    print_summary(summary)
    return 0 if summary.get("status") in ("passed", "failed") else 130
