"""Experiments: one config trained under N seeds in parallel processes, and the aggregate.

Each seed is an ordinary training run in ``OUT/<config name>/seed<k>/`` (so an interrupted
experiment resumes: finished runs are read back, unfinished ones continue).  The aggregate holds,
per phase, the trials to criterion (mean, median, interquartile range, passes and failures) and,
over seeds, the final greedy accuracy (mean with a 95% t interval).
"""

from __future__ import annotations

import json
import math
import os
from collections.abc import Sequence
from concurrent.futures import as_completed
from pathlib import Path
from typing import Any

from penaltyzoo.analysis.stats import mean_ci, median_iqr
from penaltyzoo.core.files import atomic_write_text
from penaltyzoo.core.pool import process_pool, single_threaded
from penaltyzoo.train.config import Config, load_config
from penaltyzoo.train.run import TrainingRun


def _run_one(config_path: str, seed: int, run_dir: str, max_trials: int | None,
             command: str) -> dict[str, Any]:
    cfg = load_config(config_path, {"seed": seed})
    return TrainingRun(cfg, run_dir, progress=False, max_trials=max_trials,
                       command=command).run()


def run_jobs(jobs: Sequence[tuple[str, int, str]], workers: int | None = None,
             max_trials: int | None = None, command: str = "", progress: bool = True,
             desc: str = "runs") -> list[dict[str, Any]]:
    """Train each ``(config_path, seed, run_dir)``, in parallel processes (spawned, one torch
    thread each: :mod:`penaltyzoo.core.pool`); summaries in order.  A run's result depends only
    on its config and seed, so the pool gives what one process would.

    A finished run is read back, an interrupted one resumes: calling again continues the work.
    """
    workers = max(1, min(len(jobs), workers or os.cpu_count() or 1))
    results: list[dict[str, Any] | None] = [None] * len(jobs)
    bar = None
    if progress:
        from tqdm.auto import tqdm

        bar = tqdm(total=len(jobs), desc=desc, unit="run")
    try:
        if workers == 1:
            single_threaded()
            for i, (path, seed, run_dir) in enumerate(jobs):
                results[i] = _run_one(path, seed, run_dir, max_trials, command)
                if bar is not None:
                    bar.update(1)
        else:
            with process_pool(workers, single_threaded) as pool:
                futures = {pool.submit(_run_one, path, seed, run_dir, max_trials, command): i
                           for i, (path, seed, run_dir) in enumerate(jobs)}
                for fut in as_completed(futures):
                    results[futures[fut]] = fut.result()
                    if bar is not None:
                        bar.update(1)
    finally:
        if bar is not None:
            bar.close()
    return [r for r in results if r is not None]


def run_experiment(config_path: str | Path, seeds: Sequence[int], out_root: str | Path,
                   workers: int | None = None, max_trials: int | None = None,
                   command: str = "", progress: bool = True) -> dict[str, Any]:
    """Train ``config_path`` once per seed; returns (and writes) the aggregate."""
    cfg = load_config(config_path)
    out = Path(out_root) / cfg.name
    out.mkdir(parents=True, exist_ok=True)
    jobs = [(str(config_path), s, str(out / f"seed{s}")) for s in seeds]
    summaries = run_jobs(jobs, workers, max_trials, command, progress, desc=cfg.name)
    agg = aggregate(cfg, summaries)
    agg["seeds"] = list(seeds)
    agg["command"] = command
    atomic_write_text(out / "aggregate.json", json.dumps(agg, indent=2, default=str))
    return agg


def aggregate(cfg: Config, summaries: Sequence[dict[str, Any]]) -> dict[str, Any]:
    """Across-seed statistics of a config's runs."""
    phases = []
    for i, phase in enumerate(cfg.phases):
        rows = [s["phases"][i] for s in summaries if len(s["phases"]) > i]
        passed = [r["trials_to_criterion"] for r in rows if r["passed"]
                  and r["trials_to_criterion"] is not None]
        med, q1, q3 = median_iqr(passed) if passed else (math.nan,) * 3
        phases.append({
            "name": phase.name, "reached": len(rows), "passed": len(passed),
            "failed": sum(1 for r in rows if r["failed"]),
            "trials_mean": float(sum(passed) / len(passed)) if passed else math.nan,
            "trials_median": med, "trials_q1": q1, "trials_q3": q3,
        })
    accuracy = [s["evaluation"]["save_rate"] for s in summaries
                if s["evaluation"].get("trials")]
    non_goal = [s["evaluation"]["non_goal_rate"] for s in summaries
                if s["evaluation"].get("trials")]
    totals = [s["train_trials"] for s in summaries if s["status"] == "passed"]
    acc_mean, acc_lo, acc_hi = mean_ci(accuracy) if accuracy else (math.nan,) * 3
    ng_mean, ng_lo, ng_hi = mean_ci(non_goal) if non_goal else (math.nan,) * 3
    tot_med, tot_q1, tot_q3 = median_iqr(totals) if totals else (math.nan,) * 3
    return {
        "config": cfg.name, "runs": len(summaries),
        "failures": sum(1 for s in summaries if s["status"] == "failed"),
        "phases": phases,
        "total_trials_median": tot_med, "total_trials_q1": tot_q1, "total_trials_q3": tot_q3,
        "total_trials_mean": float(sum(totals) / len(totals)) if totals else math.nan,
        "accuracy_mean": acc_mean, "accuracy_ci95": [acc_lo, acc_hi],
        "accuracy_median": median_iqr(accuracy)[0] if accuracy else math.nan,
        "non_goal_mean": ng_mean, "non_goal_ci95": [ng_lo, ng_hi],
        "wall_seconds_median": median_iqr([s["wall_seconds"] for s in summaries])[0],
        "per_seed": [{"seed": s["seed"], "status": s["status"], "train_trials": s["train_trials"],
                      "accuracy": s["evaluation"].get("save_rate"),
                      "verdict": s["evaluation"].get("side_bias", {}).get("verdict"),
                      "wall_seconds": s["wall_seconds"]} for s in summaries],
    }
