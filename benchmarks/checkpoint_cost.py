"""What a training run's checkpoints cost as the run grows, beside the training itself, in the
same run: the incremental checkpoint (the replay as segments, only the new rows written:
:mod:`penaltyzoo.agents.dqn.replay_segments`) against the previous scheme (the whole replay in every
checkpoint), both written atomically with fsync every ``checkpoint_every`` trials of one
real training run.

Prints, at 2k, 5k, 10k and 20k trials, the CPU seconds per 1000 trials of the training
(playing and learning, the window of 1000 trials before that point), of the incremental
checkpoints and of the whole-replay ones in the same window, their ratios to the training's
and the bytes each scheme wrote per checkpoint there.  Target: the incremental checkpoints'
cost per 1000 trials flat from 2k to 20k (its 20k / 2k ratio near 1), where the whole-replay
scheme's grows with the replay.

Then a league's folder (``--league-config``, default ``configs/league-small.toml``, cut to
``--generations``), with its DQN learner's replay as segments and, in the same run, whole in
every checkpoint (:mod:`league_checkpoint_sizes`): the folder's size after each generation, its
slope over the generations against the new data per generation (target: no larger), its peak
while a generation commits and the bytes each generation wrote.

    python benchmarks/checkpoint_cost.py --trials 20000
    python benchmarks/checkpoint_cost.py --part league --generations 8
"""

from __future__ import annotations

import argparse
import json
import tempfile
import time
from pathlib import Path

from league_checkpoint_sizes import both_schemes, report

from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.match import Match
from penaltyzoo.train.config import load_config

ROOT = Path(__file__).resolve().parents[1]
POINTS = (2000, 5000, 10000, 20000)


def _timed(fn, *args) -> tuple[float, object]:
    """CPU seconds of ``fn(*args)`` (CPU time: steadier than wall time on a shared machine)
    and what it returned."""
    t0 = time.process_time()
    result = fn(*args)
    return time.process_time() - t0, result


def _size(folder: Path, names: list[str]) -> int:
    return sum((folder / n).stat().st_size for n in names)


def measure(config: Path, seed: int, trials: int, every: int, tmp: Path) -> list[dict]:
    """One training run of ``trials`` trials, checkpointed both ways every ``every`` trials;
    a row per checkpoint: the training's CPU seconds since the last one, each scheme's CPU
    seconds and bytes."""
    cfg = load_config(config)
    env = raw_env(**cfg.env)
    keeper = build_agent(cfg.keeper.spec, "keeper", env, seed, **cfg.keeper.args)
    kick = cfg.phases[0].kicker
    kicker = build_agent(kick.spec, "kicker", env, derive_seed(seed, "kicker"), **kick.args)
    match = Match(env, keeper, kicker)
    new_dir, old_dir = tmp / "incremental", tmp / "whole"
    new_dir.mkdir()
    old_dir.mkdir()
    rows, train_cpu = [], 0.0
    for t in range(trials):
        t0 = time.process_time()
        match.play(trial_seed(seed, t))
        train_cpu += time.process_time() - t0
        if (t + 1) % every:
            continue
        name = f"keeper-{t + 1:08d}.ckpt"
        new_cpu, files = _timed(keeper.save_incremental, new_dir / name)
        new_bytes = _size(new_dir, [name, name.replace(".ckpt", ".seg")])
        old_cpu, _ = _timed(keeper.save, old_dir / name)
        old_bytes = _size(old_dir, [name])
        # as a run does once the state commits them: only what the last checkpoint names
        for p in new_dir.iterdir():
            if p.name not in files and p.name != name:
                p.unlink()
        for p in old_dir.iterdir():
            if p.name != name:
                p.unlink()
        rows.append({"trial": t + 1, "train_cpu": train_cpu, "new_cpu": new_cpu,
                     "old_cpu": old_cpu, "new_bytes": new_bytes, "old_bytes": old_bytes,
                     "replay": len(keeper.replay)})
        train_cpu = 0.0
    return rows


def window(rows: list[dict], point: int, every: int) -> dict:
    """The 1000 trials up to ``point``: CPU seconds per 1000 trials of each, bytes per
    checkpoint."""
    inside = [r for r in rows if point - 1000 < r["trial"] <= point]
    per = 1000 / (len(inside) * every)          # each row covers the ``every`` trials before it
    total = {k: sum(r[k] for r in inside) * per for k in ("train_cpu", "new_cpu", "old_cpu")}
    return {**total, "new_bytes": inside[-1]["new_bytes"], "old_bytes": inside[-1]["old_bytes"],
            "replay": inside[-1]["replay"]}


def league_part(args: argparse.Namespace) -> dict:
    """The league's folder, both schemes (:mod:`league_checkpoint_sizes`)."""
    overrides = {} if args.league_trials is None else {"trials_per_match": args.league_trials}
    results = both_schemes(args.league_config, args.generations, overrides)
    lines, figures = report(results)
    seg = figures["segments"]
    verdict = "PASS" if seg["slope"] <= figures["new_data"] else "MISS"
    print(f"{args.league_config.name}, {args.generations} generations: the league's folder")
    print("\n".join(lines))
    print(f"segments: slope {seg['slope'] / 1e6:.3f} <= new data {figures['new_data'] / 1e6:.3f} "
          f"MB/generation: {verdict}; peak {seg['peak'] / 1e6:.2f} MB (whole replay: "
          f"{figures['whole']['peak'] / 1e6:.2f}); last generation wrote "
          f"{seg['rows'][-1]['written'] / 1e6:.2f} MB (whole replay: "
          f"{figures['whole']['rows'][-1]['written'] / 1e6:.2f})")
    return figures


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--part", choices=("all", "training", "league"), default="all")
    parser.add_argument("--config", type=Path, default=ROOT / "configs" / "thesis-shaped.toml")
    parser.add_argument("--seed", type=int, default=1)
    parser.add_argument("--trials", type=int, default=20000)
    parser.add_argument("--every", type=int, default=None,
                        help="trials between checkpoints (default: the config's)")
    parser.add_argument("--league-config", type=Path,
                        default=ROOT / "configs" / "league-small.toml")
    parser.add_argument("--generations", type=int, default=8)
    parser.add_argument("--league-trials", type=int, default=None,
                        help="trials per training match (default: the league config's)")
    args = parser.parse_args()
    if args.part != "training":
        league = league_part(args)
        if args.part == "league":
            print(json.dumps({"league": league}))
            return
    every = args.every or load_config(args.config).run.checkpoint_every
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-bench-") as tmp:
        rows = measure(args.config, args.seed, args.trials, every, Path(tmp))
    points = [p for p in POINTS if p <= args.trials] or [args.trials]
    out = {}
    print(f"{args.config.name}, seed {args.seed}, a checkpoint every {every} trials; CPU "
          "seconds per 1000 trials (the 1000 trials up to each point)")
    for p in points:
        w = window(rows, p, every)
        out[p] = w
        print(f"  {p:>6} trials (replay {w['replay']:,}): training {w['train_cpu']:.2f} s; "
              f"incremental checkpoints {w['new_cpu']:.3f} s "
              f"({w['new_cpu'] / w['train_cpu']:.4f} of training, {w['new_bytes'] / 1e6:.2f} MB "
              f"each); whole replay {w['old_cpu']:.3f} s "
              f"({w['old_cpu'] / w['train_cpu']:.4f} of training, {w['old_bytes'] / 1e6:.2f} MB "
              f"each); incremental / whole {w['new_cpu'] / w['old_cpu']:.3f}")
    first, last = out[points[0]], out[points[-1]]
    growth_new = last["new_cpu"] / first["new_cpu"]
    growth_old = last["old_cpu"] / first["old_cpu"]
    verdict = "PASS" if growth_new < 1.5 else "MISS"
    print(f"growth {points[-1]} / {points[0]} trials: incremental {growth_new:.2f}, whole replay "
          f"{growth_old:.2f} (target: incremental flat, < 1.5: {verdict})")
    print(json.dumps({"every": every, "points": out, "growth_incremental": growth_new,
                      "growth_whole": growth_old}))


if __name__ == "__main__":
    main()
