"""``penaltyzoo eval``: a keeper against a kicker, greedy: save rate and side bias."""

from __future__ import annotations

import argparse
from pathlib import Path

import pandas as pd

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.analysis.tables import outcome_table, side_bias, verdict_text
from penaltyzoo.cli.players import add_player_arguments, players
from penaltyzoo.core.outcomes import keeper_won
from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.match import Match, full_record
from penaltyzoo.play.records import RecordWriter, to_frame


def add_arguments(p: argparse.ArgumentParser) -> None:
    add_player_arguments(p)
    p.add_argument("--trials", type=int, default=1000, help="number of trials (default 1000)")
    p.add_argument("--alpha", type=float, default=0.05, help="significance level of the "
                   "side-bias test (default 0.05)")
    p.add_argument("--out", type=Path, help="also write the trial records to this folder")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")


def play_eval(env, keeper: Agent, kicker: Agent, trials: int, seed: int, progress: bool
              ) -> pd.DataFrame:
    """``trials`` greedy trials, seeded by ``seed`` and the trial's index, as records."""
    match = Match(env, keeper, kicker)
    rows = []
    iterator = range(trials)
    if progress:
        from tqdm.auto import tqdm

        iterator = tqdm(iterator, desc="evaluation", unit="trial")
    for t in iterator:
        s = trial_seed(seed, t)
        rows.append(full_record(match.play(s, learn=False), run="eval", phase="eval", trial=t,
                                seed=s, keeper=keeper.name, kicker=kicker.name))
    return pd.DataFrame(rows)


def run(args: argparse.Namespace) -> int:
    env, keeper, kicker = players(args)
    df = play_eval(env, keeper, kicker, args.trials, args.seed, not args.no_progress)
    n = len(df)
    saves = int((df["outcome"] == "save").sum())
    non_goals = sum(keeper_won(o) for o in df["outcome"])
    lo, hi = wilson_interval(saves, n)
    nlo, nhi = wilson_interval(non_goals, n)
    print(f"{keeper.name} vs {kicker.name}: {n} trials, seed {args.seed}")
    print(f"save rate     {saves / n:.3f}  95% Wilson [{lo:.3f}, {hi:.3f}]")
    print(f"non-goal rate {non_goals / n:.3f}  95% Wilson [{nlo:.3f}, {nhi:.3f}]")
    print(outcome_table(to_frame(df.to_dict("records"))).to_string(index=False))
    bias = side_bias(to_frame(df.to_dict("records")), alpha=args.alpha)
    if len(bias):
        print(verdict_text(bias.iloc[0]))
    if args.out:
        with RecordWriter(args.out) as writer:
            for row in df.to_dict("records"):
                writer.append(row)
        print(f"records written to {Path(args.out) / 'records'}")
    return 0
