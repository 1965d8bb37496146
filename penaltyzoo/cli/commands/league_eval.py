"""``penaltyzoo league-eval RUN_DIR``: a finished league's Nash keeper and Nash kicker against
independent best responses, and their NashConv
(:mod:`penaltyzoo.league.equilibrium.exploitability`).

    penaltyzoo league-eval runs/league-small-seed0
    penaltyzoo league-eval runs/league-seed1 --dqn-trials 50000 --workers 2

Prints the table and writes ``RUN_DIR/league-eval.json`` and ``RUN_DIR/league-eval.md``; the
measurements are kept in ``RUN_DIR/league-eval/``, so the command resumes where it stopped.
"""

from __future__ import annotations

import argparse
from pathlib import Path

from penaltyzoo.analysis.report_kit import bullets, heading, render_markdown
from penaltyzoo.cli.common import add_backend_arguments, add_progress_argument, command_line
from penaltyzoo.core.files import atomic_write_json, atomic_write_text
from penaltyzoo.core.provenance import header_lines, provenance
from penaltyzoo.league.equilibrium.exploitability import measure_league, nash_conv_table
from penaltyzoo.league.reports.exploitability_report import (
    answer_lines,
    league_eval_blocks,
    summary_lines,
)
from penaltyzoo.league.workers.backends import make_backend

DESCRIPTION = """How far a league's Nash keeper and Nash kicker are from an equilibrium of the game
itself: each played against independent best responses (every pure shot; every run-up plan and
a fresh keeper trained against the Nash kicker), and their NashConv in points with 95%
intervals. Writes RUN_DIR/league-eval.json and RUN_DIR/league-eval.md; the measurements are
kept in RUN_DIR/league-eval/, so the command resumes where it stopped."""

EXAMPLES = (
    "penaltyzoo league-eval runs/league-small-seed0",
    "penaltyzoo league-eval runs/league-seed1 --dqn-trials 50000 --workers 2",
    "penaltyzoo league-eval runs/league-small-seed0 --shot-trials 200 --plan-trials 100 "
    "--mixture-trials 200 --dqn-trials 0     # a quick look",
)


def add_arguments(p: argparse.ArgumentParser) -> None:
    p.add_argument("run_dir", type=Path, help="a league folder (finished, or as it stands)")
    p.add_argument("--shot-trials", type=int, default=2000,
                   help="trials of each pure shot against the Nash keeper (default 2000)")
    p.add_argument("--plan-trials", type=int, default=2000,
                   help="trials of each run-up plan against the Nash kicker (default 2000)")
    p.add_argument("--mixture-trials", type=int, default=4000,
                   help="trials of the Nash keeper against the Nash kicker (default 4000)")
    p.add_argument("--fresh-trials", type=int, help="trials that measure each chosen best "
                   "response again (default: as many as chose it)")
    p.add_argument("--dqn-trials", type=int, help="training budget of the fresh keeper "
                   "(default: what the league's main keeper learner had; 0: none)")
    p.add_argument("--dqn-eval-trials", type=int, default=2000,
                   help="greedy trials of the fresh keeper (default 2000)")
    p.add_argument("--exact-trials", type=int, default=0,
                   help="the exact best response, measured on this many fresh trials: in "
                   "contested-like games the keeper's (every blind run-up then the oracle; "
                   "20000 takes about 2 minutes), in watching-like ones the kicker's (backward "
                   "induction over the Nash keeper's sampled run-ups, beside the best blind "
                   "timed shot) (default 0: none)")
    p.add_argument("--seed", type=int, default=0, help="seed of the measurements (default 0)")
    add_backend_arguments(p)
    add_progress_argument(p)


def run(args: argparse.Namespace) -> int:
    """Measure, print the table, write the JSON and the markdown into the league folder."""
    for name in ("shot_trials", "plan_trials", "mixture_trials", "dqn_eval_trials",
                 "fresh_trials"):
        if getattr(args, name) is not None and getattr(args, name) < 1:
            raise ValueError(f"--{name.replace('_', '-')} must be at least 1, got "
                             f"{getattr(args, name)}")
    if args.exact_trials < 0:
        raise ValueError(f"--exact-trials must be 0 (none) or more, got {args.exact_trials}")
    with make_backend(args.backend, args.workers) as backend:
        m = measure_league(args.run_dir, shot_trials=args.shot_trials,
                           plan_trials=args.plan_trials, mixture_trials=args.mixture_trials,
                           dqn_trials=args.dqn_trials, dqn_eval_trials=args.dqn_eval_trials,
                           seed=args.seed, backend=backend,
                           progress=False if args.no_progress else None,
                           fresh_trials=args.fresh_trials, exact_trials=args.exact_trials)
    t = nash_conv_table(m)
    prov = provenance(command_line(), args.seed)
    print(f"league {m['run_dir']}")
    print("\n".join(summary_lines(t)))
    json_path = atomic_write_json(args.run_dir / "league-eval.json",
                                  {"measurements": m, "results": t, "provenance": prov})
    opening = [heading(1, f"How exploitable league `{Path(m['run_dir']).name}` is"),
               bullets(answer_lines(t))]
    md = (render_markdown(opening) + "\n" + "\n".join(header_lines(prov)) + "\n\n"
          + render_markdown(league_eval_blocks(m, t)))
    md_path = atomic_write_text(args.run_dir / "league-eval.md", md)
    print(f"written: {json_path}, {md_path}")
    return 0
