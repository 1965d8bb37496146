"""What the future-work comparisons of issue 14's items 1 and 3 measure with: a trained run's
keeper set against another game, and a greedy save rate on fresh trials."""

from __future__ import annotations

import json
import statistics
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.core.seeds import derive_seed, trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import Agent, build_agent
from penaltyzoo.play.match import Match
from penaltyzoo.train.config import load_config
from penaltyzoo.train.run_folder import RunFolder


def trained_keeper(run_dir: Path, env_overrides: Mapping[str, Any] | None = None,
                   seed: int = 0) -> tuple[raw_env, Agent] | None:
    """The greedy keeper of the run in ``run_dir`` (its config and latest checkpoint) in its
    env with ``env_overrides`` on top; None when the run has no checkpoint yet."""
    folder = RunFolder(run_dir)
    if not folder.config_path.is_file() or not folder.state_path.is_file():
        return None
    state = json.loads(folder.state_path.read_text(encoding="utf-8"))
    if not state.get("keeper_ckpt"):
        return None
    cfg = load_config(folder.config_path)
    env = raw_env(**{**cfg.env, **dict(env_overrides or {})})
    keeper = build_agent(cfg.keeper.spec, "keeper", env, derive_seed(seed, "keeper"),
                         **cfg.keeper.args)
    keeper.load(folder.checkpoint(state["keeper_ckpt"]))
    keeper.train(False)
    return env, keeper


def save_rate(env: raw_env, keeper: Agent, kicker: tuple[str, Mapping[str, Any]], trials: int,
              seed: int) -> dict[str, Any]:
    """Greedy trials of ``keeper`` against ``kicker`` (spec, args) on trial seeds of ``seed``:
    the saves' share (every outcome but a goal counts for the keeper, as the thesis's
    accuracy does not: ``save_rate`` is saves only) with its 95% Wilson interval."""
    spec, args = kicker
    match = Match(env, keeper, build_agent(spec, "kicker", env, derive_seed(seed, "kicker"),
                                           **dict(args)))
    saves = sum(match.play(trial_seed(seed, t), learn=False)["outcome"] == "save"
                for t in range(trials))
    lo, hi = wilson_interval(saves, trials)
    return {"trials": trials, "save_rate": saves / trials, "ci95": [lo, hi]}


def scripted_keeper(spec: str, env_kwargs: Mapping[str, Any], seed: int,
                    **args: Any) -> tuple[raw_env, Agent]:
    env = raw_env(**dict(env_kwargs))
    return env, build_agent(spec, "keeper", env, derive_seed(seed, "keeper"), **args)


def seed_runs(runs: Path, config: str, seeds: list[int]) -> list[tuple[int, Path]]:
    """The run folders of ``config`` under the study's ``runs``, one a seed."""
    return [(s, runs / config / f"seed{s}") for s in seeds]


def median(values: list[float]) -> float:
    return statistics.median(values) if values else float("nan")

