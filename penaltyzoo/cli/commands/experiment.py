"""``penaltyzoo experiment CONFIG...``: train configs under N seeds in parallel; aggregate."""

from __future__ import annotations

import argparse
from pathlib import Path

from penaltyzoo.analysis import numbers
from penaltyzoo.cli.common import add_progress_argument, command_line
from penaltyzoo.train.experiment import run_experiment

DESCRIPTION = """Train each config under N seeds, in parallel processes, and aggregate the runs:
accuracy with its interval, failures, and the trials each phase took (aggregate.json)."""

EXAMPLES = (
    "penaltyzoo experiment configs/beyond-shaped.toml --seeds 10",
    "penaltyzoo experiment configs/thesis-shaped.toml configs/beyond-shaped.toml --seeds 3 "
    "--max-trials 2000 --workers 2",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("configs", nargs="+", type=Path, help="TOML configs")
    p.add_argument("--seeds", type=int, default=10, help="number of seeds (default 10)")
    p.add_argument("--seed-start", type=int, default=1, help="first seed (default 1)")
    p.add_argument("--out", type=Path, default=Path("runs/experiments"),
                   help="root of the experiment's run folders")
    p.add_argument("--workers", type=int, help="processes (default: one per core)")
    p.add_argument("--max-trials", type=int, help="cap every phase's budget")
    add_progress_argument(p)
    p.add_argument("--no-tensorboard", action="store_true",
                   help="no TensorBoard curves in the run folder (config: [run] tensorboard)")


def run(args: argparse.Namespace) -> int:
    seeds = list(range(args.seed_start, args.seed_start + args.seeds))
    for config in args.configs:
        agg = run_experiment(config, seeds, args.out, workers=args.workers,
                             max_trials=args.max_trials, command=command_line(),
                             progress=not args.no_progress,
                             tensorboard=not args.no_tensorboard)
        lo, hi = max(agg["accuracy_ci95"][0], 0.0), min(agg["accuracy_ci95"][1], 1.0)
        print(f"{agg['config']}: {agg['runs']} runs, {agg['failures']} failed; accuracy "
              f"{numbers.rate_interval(agg['accuracy_mean'], lo, hi)}; median trials "
              f"{numbers.count(agg['total_trials_median'])}")
        for ph in agg["phases"]:
            print(f"  {ph['name']}: passed {ph['passed']}/{ph['reached']}, median "
                  f"{ph['trials_median']} (IQR {ph['trials_q1']}-{ph['trials_q3']})")
        print(f"  aggregate: {Path(args.out) / agg['config'] / 'aggregate.json'}")
    return 0
