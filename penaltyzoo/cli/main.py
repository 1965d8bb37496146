"""The ``penaltyzoo`` command line: thin over training, evaluation, rendering and reports."""

from __future__ import annotations

import argparse
import json
import sys
from collections.abc import Sequence
from pathlib import Path
from typing import Any

from penaltyzoo.cli import game_value, league_eval
from penaltyzoo.cli.common import command_line, print_summary
from penaltyzoo.core.seeds import derive_seed

DESCRIPTION = """Penalty shoot-outs between learning goalkeepers and kickers.

  penaltyzoo demo                          train a small keeper, evaluate it, render penalties
  penaltyzoo train configs/thesis-shaped.toml --seed 1
  penaltyzoo eval --keeper runs/thesis-shaped-seed1 --kicker spread --trials 1000
  penaltyzoo render --keeper oracle --kicker spread --trials 4 --out penalties.gif
  penaltyzoo report runs/thesis-shaped-seed1 --out reports/shaped
"""


def _literal(text: str) -> Any:
    """A command-line value: JSON or TOML literal, else the plain string."""
    try:
        return json.loads(text)
    except json.JSONDecodeError:
        pass
    import tomllib

    try:
        return tomllib.loads(f"v = {text}")["v"]
    except tomllib.TOMLDecodeError:
        return text


def _kwargs(pairs: Sequence[str] | None, flag: str) -> dict[str, Any]:
    out: dict[str, Any] = {}
    for pair in pairs or []:
        key, sep, value = pair.partition("=")
        if not sep or not key:
            raise SystemExit(f"{flag} takes KEY=VALUE, got {pair!r}")
        out[key.strip()] = _literal(value)
    return out


# --------------------------------------------------------------------------- players


def _add_players(p: argparse.ArgumentParser, default_kicker: str = "spread") -> None:
    p.add_argument("--keeper", default="oracle",
                   help="a keeper spec (oracle, still, random, dqn, module:Class) or a run folder "
                        "whose trained keeper to load (default: oracle)")
    p.add_argument("--keeper-arg", action="append", metavar="KEY=VALUE",
                   help="keyword argument for the keeper (repeatable)")
    p.add_argument("--checkpoint", type=Path, help="a keeper checkpoint to load")
    p.add_argument("--kicker", default=default_kicker,
                   help=f"a kicker spec (default: {default_kicker})")
    p.add_argument("--kicker-arg", action="append", metavar="KEY=VALUE",
                   help="keyword argument for the kicker (repeatable), e.g. angle_range=[-30,30]")
    p.add_argument("--env", action="append", metavar="KEY=VALUE",
                   help="environment option (repeatable), e.g. preset=spl")
    p.add_argument("--seed", type=int, default=0, help="seed (default 0)")


def _players(args: argparse.Namespace, render_mode: str | None = None):
    """The env, keeper and kicker that eval and render play."""
    from penaltyzoo.envs.aec import raw_env
    from penaltyzoo.play.agent import build_agent
    from penaltyzoo.train.config import load_config

    env_kwargs: dict[str, Any] = {}
    keeper_spec, keeper_args = args.keeper, _kwargs(args.keeper_arg, "--keeper-arg")
    checkpoint = args.checkpoint
    run_dir = Path(args.keeper)
    if run_dir.is_dir():
        cfg_path, state_path = run_dir / "config.toml", run_dir / "state.json"
        if not cfg_path.is_file() or not state_path.is_file():
            raise SystemExit(f"{run_dir} is not a penaltyzoo run folder (no config.toml and "
                             "state.json)")
        cfg = load_config(cfg_path)
        env_kwargs.update(cfg.env)
        keeper_spec, keeper_args = cfg.keeper.spec, {**cfg.keeper.args, **keeper_args}
        state = json.loads(state_path.read_text(encoding="utf-8"))
        if checkpoint is None and state.get("keeper_ckpt"):
            checkpoint = run_dir / "checkpoints" / state["keeper_ckpt"]
    env_kwargs.update(_kwargs(args.env, "--env"))
    env = raw_env(render_mode=render_mode, **env_kwargs)
    keeper = build_agent(keeper_spec, "keeper", env, derive_seed(args.seed, "keeper"),
                         **keeper_args)
    if checkpoint is not None:
        keeper.load(checkpoint)
    keeper.train(False)
    kicker = build_agent(args.kicker, "kicker", env, derive_seed(args.seed, "kicker"),
                         **_kwargs(args.kicker_arg, "--kicker-arg"))
    return env, keeper, kicker


# --------------------------------------------------------------------------- commands


def cmd_train(args: argparse.Namespace) -> int:
    from penaltyzoo.train.config import load_config
    from penaltyzoo.train.run import TrainingRun, default_run_dir

    overrides = {"seed": args.seed} if args.seed is not None else {}
    cfg = load_config(args.config, overrides)
    out = args.out or default_run_dir(cfg, cfg.seed, args.runs)
    run = TrainingRun(cfg, out, progress=not args.no_progress, max_trials=args.max_trials,
                      command=command_line())
    summary = run.run()
    print_summary(summary)
    return 0 if summary.get("status") in ("passed", "failed") else 130


def _play_eval(env, keeper, kicker, trials: int, seed: int, progress: bool):
    import pandas as pd

    from penaltyzoo.core.seeds import trial_seed
    from penaltyzoo.play.match import Match, full_record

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


def cmd_eval(args: argparse.Namespace) -> int:
    from penaltyzoo.analysis.stats import wilson_interval
    from penaltyzoo.analysis.tables import outcome_table, side_bias, verdict_text
    from penaltyzoo.play.records import RecordWriter, to_frame

    env, keeper, kicker = _players(args)
    df = _play_eval(env, keeper, kicker, args.trials, args.seed, not args.no_progress)
    n = len(df)
    saves = int((df["outcome"] == "save").sum())
    non_goals = int((df["outcome"] != "goal").sum())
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


def cmd_render(args: argparse.Namespace) -> int:
    from penaltyzoo.play.frames import play_frames, save_frames

    env, keeper, kicker = _players(args, render_mode="rgb_array")
    frames, records = play_frames(env, keeper, kicker, args.trials, args.seed)
    path = save_frames(frames, args.out, fps=env.metadata["render_fps"])
    for r in records:
        print(f"{r['outcome']:8s} angle {r['shot_angle_deg']:+6.1f}  crossing y "
              f"{r['crossing_y']:+6.2f} m  ({r['side']})")
    print(f"{len(records)} penalties written to {path}")
    return 0


def cmd_report(args: argparse.Namespace) -> int:
    from penaltyzoo.cli.report import report_runs

    paths = report_runs(args.run_dirs, args.out, command_line())
    for p in paths.values():
        print(p)
    return 0


def cmd_experiment(args: argparse.Namespace) -> int:
    from penaltyzoo.train.experiment import run_experiment

    seeds = list(range(args.seed_start, args.seed_start + args.seeds))
    for config in args.configs:
        agg = run_experiment(config, seeds, args.out, workers=args.workers,
                             max_trials=args.max_trials, command=command_line(),
                             progress=not args.no_progress)
        lo, hi = max(agg["accuracy_ci95"][0], 0.0), min(agg["accuracy_ci95"][1], 1.0)
        print(f"{agg['config']}: {agg['runs']} runs, {agg['failures']} failed; accuracy "
              f"{agg['accuracy_mean']:.3f} [{lo:.3f}, {hi:.3f}]; median trials "
              f"{agg['total_trials_median']}")
        for ph in agg["phases"]:
            print(f"  {ph['name']}: passed {ph['passed']}/{ph['reached']}, median "
                  f"{ph['trials_median']} (IQR {ph['trials_q1']}-{ph['trials_q3']})")
        print(f"  aggregate: {Path(args.out) / agg['config'] / 'aggregate.json'}")
    return 0


def cmd_reproduce(args: argparse.Namespace) -> int:
    seeds = list(range(args.seed_start, args.seed_start + args.seeds))
    runs = args.runs or Path("runs") / args.what
    if args.what == "side-bias":
        from penaltyzoo.studies.side_bias import run_study

        path = run_study(seeds, runs, args.out, args.configs, workers=args.workers,
                         command=command_line(), progress=not args.no_progress)
    else:
        from penaltyzoo.studies.thesis import reproduce

        path = reproduce(seeds, runs, args.out, args.configs, workers=args.workers,
                         command=command_line(), progress=not args.no_progress, sb3=not args.no_sb3,
                         ablations=not args.no_ablations)
    print(path)
    return 0


def cmd_demo(args: argparse.Namespace) -> int:
    from penaltyzoo.cli.demo import run_demo

    return run_demo(Path(args.out), seed=args.seed, max_trials=args.max_trials,
                    progress=not args.no_progress, command=command_line())


# --------------------------------------------------------------------------- parser


def build_parser() -> argparse.ArgumentParser:
    parser = argparse.ArgumentParser(prog="penaltyzoo", description=DESCRIPTION,
                                     formatter_class=argparse.RawDescriptionHelpFormatter)
    sub = parser.add_subparsers(dest="command", required=True, metavar="COMMAND")

    p = sub.add_parser("train", help="train a keeper from a TOML config (resumes if interrupted)")
    p.add_argument("config", type=Path, help="a TOML config, e.g. configs/thesis-shaped.toml")
    p.add_argument("--seed", type=int, help="the run's seed (default: the config's)")
    p.add_argument("--out", type=Path, help="run folder (default: RUNS/<name>-seed<seed>)")
    p.add_argument("--runs", type=Path, default=Path("runs"), help="root of run folders")
    p.add_argument("--max-trials", type=int, help="cap every phase's trial budget (smoke runs)")
    p.add_argument("--no-progress", action="store_true", help="no progress bars")
    p.set_defaults(func=cmd_train)

    p = sub.add_parser("eval", help="a keeper against a kicker, greedy: save rate and side bias")
    _add_players(p)
    p.add_argument("--trials", type=int, default=1000, help="number of trials (default 1000)")
    p.add_argument("--alpha", type=float, default=0.05, help="significance level of the "
                   "side-bias test (default 0.05)")
    p.add_argument("--out", type=Path, help="also write the trial records to this folder")
    p.add_argument("--no-progress", action="store_true", help="no progress bar")
    p.set_defaults(func=cmd_eval)

    p = sub.add_parser("render", help="render penalties to a GIF (or a PNG strip)")
    _add_players(p)
    p.add_argument("--trials", type=int, default=4, help="number of penalties (default 4)")
    p.add_argument("--out", type=Path, default=Path("penalties.gif"),
                   help="output .gif or .png (default penalties.gif)")
    p.set_defaults(func=cmd_render)

    p = sub.add_parser("report", help="side-bias report (md, html, png) of one or more runs")
    p.add_argument("run_dirs", nargs="+", type=Path, help="run folders (finished or running)")
    p.add_argument("--out", type=Path, help="report folder (default: RUN_DIR/report)")
    p.set_defaults(func=cmd_report)

    p = sub.add_parser("experiment", help="train configs under N seeds in parallel; aggregate")
    p.add_argument("configs", nargs="+", type=Path, help="TOML configs")
    p.add_argument("--seeds", type=int, default=10, help="number of seeds (default 10)")
    p.add_argument("--seed-start", type=int, default=1, help="first seed (default 1)")
    p.add_argument("--out", type=Path, default=Path("runs/experiments"),
                   help="root of the experiment's run folders")
    p.add_argument("--workers", type=int, help="processes (default: one per core)")
    p.add_argument("--max-trials", type=int, help="cap every phase's budget")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=cmd_experiment)

    p = sub.add_parser("reproduce", help="rerun the thesis's experiments (thesis: "
                       "results/thesis-reproduction.md) or the side-bias study (side-bias: "
                       "results/side-bias.md)")
    p.add_argument("what", choices=["thesis", "side-bias"], help="which study")
    p.add_argument("--seeds", type=int, default=10, help="seeds per config (default 10)")
    p.add_argument("--seed-start", type=int, default=1)
    p.add_argument("--runs", type=Path, help="run folders, kept so the command resumes "
                   "(default runs/<what>)")
    p.add_argument("--out", type=Path, default=Path("results"), help="report folder")
    p.add_argument("--configs", type=Path, default=Path("configs"), help="config folder")
    p.add_argument("--workers", type=int, help="processes (default: one per core)")
    p.add_argument("--no-sb3", action="store_true", help="skip the Stable-Baselines3 peer")
    p.add_argument("--no-ablations", action="store_true", help="skip the ablation runs")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=cmd_reproduce)

    p = sub.add_parser("demo", help="the main job on a small default: train, evaluate, render")
    p.add_argument("--out", type=Path, default=Path("runs/demo"), help="folder (default runs/demo)")
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--max-trials", type=int, default=1500, help="training budget (default 1500)")
    p.add_argument("--no-progress", action="store_true")
    p.set_defaults(func=cmd_demo)

    from penaltyzoo.cli.league import add_league_parser

    add_league_parser(sub)
    league_eval.add_parser(sub)
    game_value.add_parser(sub)
    return parser


def main(argv: Sequence[str] | None = None) -> int:
    parser = build_parser()
    args = parser.parse_args(argv)
    for name in ("trials", "max_trials", "seeds", "workers"):
        value = getattr(args, name, None)
        if value is not None and value < (0 if name == "trials" else 1):
            parser.error(f"--{name.replace('_', '-')} must be positive, got {value}")
    try:
        return int(args.func(args) or 0)
    except (ValueError, FileNotFoundError, TypeError, RuntimeError) as err:
        print(f"penaltyzoo {args.command}: error: {err}", file=sys.stderr)
        return 2


if __name__ == "__main__":  # pragma: no cover
    sys.exit(main())
