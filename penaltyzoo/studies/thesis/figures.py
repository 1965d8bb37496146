"""The thesis's figures (9 to 12), redrawn from our runs for results/thesis-reproduction.md."""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis.figures import plot_goals_along_line, pyplot, save_figure
from penaltyzoo.play.records import read_records


def _train(df: pd.DataFrame) -> pd.DataFrame:
    return df[df["phase"] != "eval"]


def _load(runs: Path, name: str, seed: int) -> pd.DataFrame | None:
    d = runs / name / f"seed{seed}"
    return read_records(d) if (d / "records").is_dir() else None


def fig9_rewards(path: Path, runs: Path, seed: int) -> Path:
    """Reward per trial of a typical shaped run, faithful and beyond (the thesis's Figure 9)."""
    plt = pyplot()
    fig, axes = plt.subplots(2, 1, figsize=(8, 5.5))
    for ax, name in zip(axes, ["thesis-shaped", "beyond-shaped"], strict=True):
        df = _load(runs, name, seed)
        if df is None:
            continue
        tr = _train(df)
        ax.plot(tr["trial"], tr["keeper_reward"], ".", markersize=2, alpha=0.5)
        ax.plot(tr["trial"], tr["keeper_reward"].rolling(50, min_periods=1).mean(), "-",
                color="black", linewidth=1, label="mean of 50")
        ax.set_title(f"{name}, seed {seed}: {len(tr)} training trials", fontsize=10)
        ax.set_ylabel("keeper reward per trial")
        ax.legend(loc="lower right", fontsize=8)
    axes[-1].set_xlabel("training trial")
    fig.suptitle("Keeper reward per training trial (no evaluation trials)", fontsize=11)
    return save_figure(fig, path)


def fig11_trials(path: Path, aggs: dict[str, Any], thesis: dict[str, Any]) -> Path:
    """Mean trials per phase (passed runs) for both agents, beside the thesis's (Figure 11)."""
    plt = pyplot()
    groups = [("intermediate reward", ["full"], "thesis-shaped", "beyond-shaped",
               [thesis["shaped"]["trials"]]),
              ("curriculum, no intermediate reward", ["phase 1", "phase 2", "phase 3", "phase 4"],
               "thesis-sparse-curriculum", "beyond-sparse-curriculum",
               thesis["curriculum"]["phases"])]
    fig, axes = plt.subplots(1, 2, figsize=(10, 4), gridspec_kw={"width_ratios": [1, 3]})
    for ax, (title, labels, faithful, beyond, theirs) in zip(axes, groups, strict=True):
        x = np.arange(len(labels))
        for k, (label, values) in enumerate([
            ("thesis", theirs),
            ("ours, as the text", [p["trials_mean"] for p in aggs[faithful]["phases"]]),
            ("ours, beyond", [p["trials_mean"] for p in aggs[beyond]["phases"]]),
        ]):
            vals = [v if v is not None and not math.isnan(v) else 0.0 for v in values]
            vals += [0.0] * (len(labels) - len(vals))
            ax.bar(x + (k - 1) * 0.27, vals, 0.27, label=label)
        for i, ph in enumerate(aggs[faithful]["phases"]):
            if ph["passed"] < ph["reached"]:
                ax.text(i, 0, f"{ph['passed']}/{ph['reached']}\npassed", ha="center",
                        va="bottom", fontsize=7)
        ax.set_xticks(x, labels)
        ax.set_xlabel("phase")
        ax.set_title(title, fontsize=10)
        ax.set_ylabel("training trials to criterion\n(mean over the runs that passed)")
    axes[1].legend(fontsize=8)
    return save_figure(fig, path)


def fig12_captures(path: Path, runs: Path, seed: int) -> Path:
    """Cumulative captures over the curriculum's trials, phases marked (Figure 12)."""
    plt = pyplot()
    fig, axes = plt.subplots(1, 2, figsize=(10, 3.8))
    for ax, name in zip(axes, ["thesis-sparse-curriculum", "beyond-sparse-curriculum"],
                        strict=True):
        df = _load(runs, name, seed)
        if df is None:
            continue
        tr = _train(df)
        ax.plot(tr["trial"], (tr["outcome"] == "save").astype(int).cumsum(), color="tab:blue")
        for phase, g in tr.groupby("phase", sort=False):
            ax.axvline(g["trial"].iloc[0], color="grey", linestyle=":", linewidth=1)
            ax.text(g["trial"].iloc[0], 0, f" {phase.split('-')[0]}", fontsize=7, rotation=90,
                    va="bottom")
        ax.set_title(f"{name}, seed {seed}: training trials only", fontsize=10)
        ax.set_xlabel("training trial")
        ax.set_ylabel("captures so far (cumulative)")
    return save_figure(fig, path)


def fig10_goals(path: Path, runs: Path, seeds: Sequence[int], goal_width: float) -> Path:
    """Where the curriculum keepers concede, over the evaluations of every seed (Figure 10)."""
    goals, widths, pooled = {}, {}, {}
    for name in ["thesis-sparse-curriculum", "beyond-sparse-curriculum"]:
        ys = []
        for s in seeds:
            df = _load(runs, name, s)
            if df is not None:
                ev = df[(df["phase"] == "eval") & (df["outcome"] == "goal")]
                ys.append(ev["crossing_y"].to_numpy(float))
        goals[name] = np.concatenate(ys) if ys else np.array([])
        widths[name] = goal_width
        pooled[name] = f"the evaluation trials of {len(ys)} seeds (no training trials)"
    return plot_goals_along_line(goals, widths, path, pooled=pooled)


def write_figures(fig_dir: Path, runs: Path, seeds: Sequence[int], aggs: dict[str, Any],
                  thesis: dict[str, Any], goal_width: float = 14.02) -> list[str]:
    seed = seeds[0]
    items = [
        (fig9_rewards(fig_dir / "fig9-rewards.png", runs, seed),
         "Reward per trial of a shaped run (the thesis's Figure 9)"),
        (fig10_goals(fig_dir / "fig10-goals-by-side.png", runs, seeds, goal_width),
         f"Goals conceded along the goal line in the final evaluations of all {len(seeds)} "
         "seeds (Figure 10)"),
        (fig11_trials(fig_dir / "fig11-trials-per-phase.png", aggs, thesis),
         "Trials per phase for both agents (Figure 11)"),
        (fig12_captures(fig_dir / "fig12-captures.png", runs, seed),
         "Captures across the four phases (Figure 12)"),
    ]
    md = ["## Figures", ""]
    for p, caption in items:
        md += [f"![{caption}]({fig_dir.name}/{p.name})", "", f"*{caption}.*", ""]
    return md
