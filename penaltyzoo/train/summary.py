"""A training run's summary (summary.json): trials per phase, pass or fail, the final greedy
evaluation with its intervals and side bias, the probes, the preset and the provenance.  Read
from the run's records and state, so it can be written again from the folder alone."""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.analysis.tables import outcome_table, side_bias, side_table
from penaltyzoo.core.outcomes import keeper_won
from penaltyzoo.core.provenance import provenance
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.records import read_records
from penaltyzoo.train.config import Config

EVAL_PHASE = "eval"      # the records' phase of the final evaluation
PHASE_KEYS = ("name", "trials", "passed", "failed", "trials_to_criterion", "best_streak")


def keeper_summary(keeper: Any) -> dict[str, Any]:
    """The keeper as it ended: its name, and its ``stats()`` and ``diagnostics()`` if any."""
    out: dict[str, Any] = {"name": keeper.name}
    for key in ("stats", "diagnostics"):
        fn = getattr(keeper, key, None)
        if callable(fn):
            out[key] = fn()
    return out


def summarise(run_dir: Path, cfg: Config, state: dict[str, Any], seed: int,
              command: str = "") -> dict[str, Any]:
    """The run summary: trials per phase, pass or fail, and the final evaluation."""
    df = read_records(run_dir)
    train_trials = int((df["phase"] != EVAL_PHASE).sum())
    return {
        "config": cfg.name, "seed": seed, "run_dir": str(run_dir),
        "status": "failed" if state.get("failed_phase") else "passed",
        "failed_phase": state.get("failed_phase"),
        "phases": [{k: p[k] for k in PHASE_KEYS} for p in state["phases"]],
        "train_trials": train_trials,
        "evaluation": evaluation(df[df["phase"] == EVAL_PHASE], cfg),
        "probes": state.get("probes"),
        "wall_seconds": state.get("wall_seconds"), "interruptions": state.get("interruptions", 0),
        "preset": raw_env(**cfg.env).preset.as_dict(),
        "provenance": provenance(command, seed),
    }


def evaluation(ev: pd.DataFrame, cfg: Config) -> dict[str, Any]:
    """The greedy evaluation's numbers: the catch rate and the save rate over all trials (key
    ``non_goal_rate``, older than the glossary) with 95% Wilson intervals, outcomes, sides and
    the side-bias test."""
    n = len(ev)
    saves = int((ev["outcome"] == "save").sum())
    non_goals = sum(keeper_won(o) for o in ev["outcome"])
    low, high = wilson_interval(saves, n) if n else (math.nan, math.nan)
    nlow, nhigh = wilson_interval(non_goals, n) if n else (math.nan, math.nan)
    out: dict[str, Any] = {
        "trials": n, "kicker": cfg.eval_kicker().spec, "kicker_args": cfg.eval_kicker().args,
        "save_rate": saves / n if n else math.nan, "save_rate_ci95": [low, high],
        "non_goal_rate": non_goals / n if n else math.nan, "non_goal_rate_ci95": [nlow, nhigh],
    }
    if n:
        out["outcomes"] = {r["outcome"]: int(r["count"])
                           for r in outcome_table(ev).to_dict("records")}
        out["sides"] = side_table(ev).to_dict("records")
        bias = side_bias(ev).to_dict("records")
        out["side_bias"] = bias[0] if bias else {}
    return out
