"""``penaltyzoo eval``: a keeper against a kicker, greedy: save rate and side bias."""

from __future__ import annotations

import argparse
import importlib
from collections import deque
from pathlib import Path
from types import ModuleType

import pandas as pd

from penaltyzoo.analysis.tables import outcome_table, side_bias, verdict_text
from penaltyzoo.cli.common import add_progress_argument, outcome_text, rate_lines
from penaltyzoo.cli.players import add_player_arguments, players
from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.batch_acting import ENGINES
from penaltyzoo.play.match import Match, full_record
from penaltyzoo.play.records import RecordWriter, to_frame
from penaltyzoo.train.progress import progress_bar, tick

DESCRIPTION = """Play a keeper against a kicker, greedily (nobody learns), and print the save rate
on target, the catch rate and the save rate over all trials in % with their 95% intervals, the
outcome table and the side-bias verdict. A keeper may be a training run's folder and either
player a league's Nash mixture (league:RUN_DIR), which bring the env they were trained in."""

EXAMPLES = (
    "penaltyzoo eval --keeper runs/beyond-shaped-seed1 --kicker spread --trials 1000",
    "penaltyzoo eval --keeper oracle --kicker fixed --kicker-arg angle=20 --env preset=spl",
    "penaltyzoo eval --keeper plan --kicker fixed --scenario contested --trials 500",
    "penaltyzoo eval --keeper league:runs/league-small-seed0 --kicker fixed --trials 2000",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_player_arguments(p)
    p.add_argument("--trials", type=int, default=1000, help="number of trials (default 1000)")
    p.add_argument("--alpha", type=float, default=0.05, help="significance level of the "
                   "side-bias test (default 0.05)")
    p.add_argument("--out", type=Path, help="also write the trial records to this folder")
    p.add_argument("--engine", choices=ENGINES, default="scalar",
                   help="where the trials play: the AEC env, trial by trial (default), or the "
                   "batched engine, many at once (the same outcomes for scripted players; a "
                   "kicker that may wait plays on the AEC env)")
    add_progress_argument(p)


def _batched() -> ModuleType:
    """:mod:`penaltyzoo.play.batch_match`, imported when asked for, as ``cli.main`` imports a
    command: it loads the compiled engine (numba), which the default, scalar evaluation's
    start-up should not pay."""
    return importlib.import_module("penaltyzoo.play.batch_match")


def play_eval(env, keeper: Agent, kicker: Agent, trials: int, seed: int, progress: bool,
              engine: str = "scalar") -> pd.DataFrame:
    """``trials`` greedy trials, seeded by ``seed`` and the trial's index, as records (on the
    batched engine with ``engine = "batched"``)."""
    if engine == "batched" and not env.unwrapped.kicker_may_wait:
        seeds = [trial_seed(seed, t) for t in range(trials)]
        rows = _batched().play_agents(env, keeper, kicker, seeds)
        return pd.DataFrame([full_record({k: v for k, v in r.items() if k != "seed"},
                                         run="eval", phase="eval", trial=t, seed=s,
                                         keeper=keeper.name, kicker=kicker.name)
                             for t, (s, r) in enumerate(zip(seeds, rows, strict=True))])
    match = Match(env, keeper, kicker)
    rows = []
    bar = progress_bar(progress, "evaluation", trials)
    recent: deque = deque(maxlen=100)
    try:
        for t in range(trials):
            s = trial_seed(seed, t)
            rows.append(full_record(match.play(s, learn=False), run="eval", phase="eval",
                                    trial=t, seed=s, keeper=keeper.name, kicker=kicker.name))
            recent.append(rows[-1]["outcome"] == "save")
            tick(bar, recent)
    finally:
        if bar is not None:
            bar.close()
    return pd.DataFrame(rows)


def run(args: argparse.Namespace) -> int:
    if args.trials < 1:             # a rate of no trials is no rate
        raise ValueError(f"--trials must be at least 1 for an evaluation, got {args.trials}")
    env, keeper, kicker = players(args)
    df = play_eval(env, keeper, kicker, args.trials, args.seed, not args.no_progress,
                   args.engine)
    print(f"{keeper.name} vs {kicker.name}: {len(df)} trials, seed {args.seed}")
    outcomes = outcome_table(to_frame(df.to_dict("records")))
    for line in rate_lines(dict(zip(outcomes["outcome"], outcomes["count"], strict=True))):
        print(line)
    print(outcome_text(outcomes))
    bias = side_bias(to_frame(df.to_dict("records")), alpha=args.alpha)
    if len(bias):
        print(verdict_text(bias.iloc[0]))
    if args.out:
        with RecordWriter(args.out) as writer:
            for row in df.to_dict("records"):
                writer.append(row)
        print(f"records written to {Path(args.out) / 'records'}")
    return 0
