"""A league's folder after each generation, with the DQN learner's replay saved as segments
(only the rows new since the last generation written) and, in the same run, with it saved
whole every generation (the previous scheme): the folder's size, its peak while a generation
commits (the new files are written before the old ones are pruned) and what the generation
wrote.  ``benchmarks/checkpoint_cost.py`` prints it.

*New data* of a generation, measured in the segmented league: the raw bytes of the replay rows
the learner added (the arrays of its new segment, without the file's header), the snapshots'
weights it added, the growth of the files it appends to (records, state.json), and the net
change of the learners' checkpoints without their replay (a new version in, the old one out):
what the league learned and recorded, whatever the scheme that stores it.  The folder grows
linearly in the generations with a slope no larger than that when nothing is copied again.
"""

from __future__ import annotations

import tempfile
from collections.abc import Callable
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.agents.dqn.container import read_tree
from penaltyzoo.agents.dqn.keeper import DQNKeeper
from penaltyzoo.league.run.config import load_league_config
from penaltyzoo.league.run.coordinator import League
from penaltyzoo.league.workers.backends import SerialBackend

Files = dict[str, int]          # path in the folder -> size


def _files(folder: Path) -> Files:
    return {str(p.relative_to(folder)): p.stat().st_size
            for p in folder.rglob("*") if p.is_file() and p.name != "lock"}


def _raw_rows(path: Path) -> int:
    """The bytes of the replay rows a segment file holds, without the file's header."""
    return sum(a.nbytes for a in read_tree(path)["rows"].values())


def _generation_row(before: Files, after: Files, folder: Path) -> dict[str, int]:
    """What one generation did to the folder, from its files before and after."""
    new = {f: s for f, s in after.items() if f not in before}
    grown = sum(max(0, s - before[f]) for f, s in after.items() if f in before)
    pruned = {f: s for f, s in before.items() if f not in after}
    kept = sum(s for f, s in before.items() if f in after)
    rows = sum(_raw_rows(folder / f) for f in new if f.endswith(".seg"))
    checkpoints = (sum(s for f, s in new.items() if f.endswith(".ckpt"))
                   - sum(s for f, s in pruned.items() if f.endswith(".ckpt")))
    return {"size": sum(after.values()), "new_data": rows + checkpoints + grown,
            "written": sum(new.values()) + grown, "peak": kept + sum(pruned.values())
            + sum(new.values()) + grown}


def league_sizes(config: Path, generations: int, tmp: Path, overrides: dict[str, Any]
                 ) -> list[dict[str, int]]:
    """A league of ``generations`` generations; a row per generation (:func:`_generation_row`)."""
    # no refinement rounds: the closing evaluations after the last generation are not measured
    league = {"generations": generations, "refine_trials": 0, **overrides}
    cfg = load_league_config(config, {"league": league,
                                      "run": {"summary_every": 1}})
    out, rows = tmp / "league", []
    seen = {"files": {}}

    def after_commit(_: str) -> None:          # called once a generation is committed
        files = _files(out)
        rows.append(_generation_row(seen["files"], files, out))
        seen["files"] = files

    summary = League(cfg, out, progress=False, backend=SerialBackend(), echo=after_commit).run()
    if summary.get("status") != "done" or len(rows) < generations:
        raise RuntimeError(f"the league stopped after {len(rows)} of {generations} generations "
                           f"({summary.get('status')}): a signal?")
    return rows[:generations]                  # the closing evaluations are not a generation


def both_schemes(config: Path, generations: int, overrides: dict[str, Any]
                 ) -> dict[str, list[dict[str, int]]]:
    """:func:`league_sizes` with segments, then with the whole replay in every checkpoint."""
    out = {}
    saved: Callable[..., Any] = DQNKeeper.save_incremental
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-league-sizes-") as tmp:
        out["segments"] = league_sizes(config, generations, Path(tmp) / "segments", overrides)
        DQNKeeper.save_incremental = None          # the run then saves it whole (save_agent)
        try:
            out["whole"] = league_sizes(config, generations, Path(tmp) / "whole", overrides)
        finally:
            DQNKeeper.save_incremental = saved
    return out


def slope(rows: list[dict[str, int]]) -> tuple[float, float]:
    """The least-squares slope of the folder's size over the generations (bytes per
    generation) and the fit's R^2."""
    n = np.arange(1, len(rows) + 1, dtype=float)
    size = np.array([r["size"] for r in rows], dtype=float)
    k, c = np.polyfit(n, size, 1)
    residual = size - (k * n + c)
    total = float(((size - size.mean()) ** 2).sum()) or 1.0
    return float(k), 1.0 - float((residual ** 2).sum()) / total


def report(results: dict[str, list[dict[str, int]]]) -> tuple[list[str], dict[str, Any]]:
    """The lines to print and the figures of each scheme, against the new data per generation
    (of the segmented league, the first generation left out: it makes the folder)."""
    new = float(np.mean([r["new_data"] for r in results["segments"][1:]]))
    lines, figures = [f"  new data: {new / 1e6:.3f} MB/generation (replay rows, snapshots, "
                      "records and state)"], {"new_data": new}
    for scheme, rows in results.items():
        k, r2 = slope(rows)
        figures[scheme] = {"slope": k, "r2": r2, "rows": rows,
                           "peak": max(r["peak"] for r in rows)}
        lines.append(f"  {scheme}: size after each generation " + ", ".join(
            f"{r['size'] / 1e6:.2f}" for r in rows) + " MB; written " + ", ".join(
            f"{r['written'] / 1e6:.2f}" for r in rows) + " MB")
        lines.append(f"    slope {k / 1e6:.3f} MB/generation (R^2 {r2:.3f}) = "
                     f"{k / new:.2f} x the new data; peak while committing "
                     f"{figures[scheme]['peak'] / 1e6:.2f} MB")
    return lines, figures
