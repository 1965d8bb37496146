"""What the reproduction measured, and how its report writes a config's numbers.

:class:`Results` holds every measurement the report reads (named, so that the report's
builders take one argument, not eleven); the ``*_text`` functions write a config's aggregate
(:func:`penaltyzoo.train.experiment.aggregate`) the one way every table and sentence of the
report shows it, with the report kit's formatters.
"""

from __future__ import annotations

from collections.abc import Sequence
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.report_kit import markdown_table
from penaltyzoo.analysis.tables import side_bias
from penaltyzoo.play.records import read_records
from penaltyzoo.studies.thesis.plan import Plan


@dataclass
class Results:
    """Everything the reproduction measured, as its report reads it."""

    runs: Path                                  # the run folders: <runs>/<config>/seed<k>/
    seeds: list[int]
    aggs: dict[str, dict[str, Any]]             # config -> its aggregate over the seeds
    by_config: dict[str, list[dict[str, Any]]]  # config -> its runs' summaries
    oracle: dict[str, Any]                      # limits.oracle_limit
    ceiling: dict[str, Any]                     # limits.binned_ceiling
    peers: list[dict[str, Any]]                 # sb3_peer.run_peers (empty without SB3)
    plan: Plan
    command: str = ""
    # rule variant label -> limits.oracle_limit under those rules (empty without ablations)
    oracle_rules: dict[str, dict[str, Any]] = field(default_factory=dict)
    # the same measurements on held-out seeds (issue 27), or None
    held_out: Results | None = None


def pooled_side_test(runs: Path, name: str, seeds: Sequence[int]) -> dict[str, Any]:
    """The side test of a config's evaluations: per seed (Holm across seeds) and pooled."""
    frames = [read_records(runs / name / f"seed{s}") for s in seeds]
    ev = pd.concat([f[f["phase"] == "eval"] for f in frames], ignore_index=True)
    per_seed = side_bias(ev, by="run", adjust="holm")
    pooled = side_bias(ev).iloc[0].to_dict()
    return {"significant_seeds": int((per_seed["weak_side"].isin(["left", "right"])).sum()),
            "seeds": len(frames), "pooled": pooled}


def trials_text(agg: dict[str, Any], i: int | None = None) -> str:
    """Trials to criterion, in all (``i`` None) or in phase ``i``: the mean (median, IQR;
    passes/runs), or how it failed."""
    if i is None:
        med, q1, q3, mean = (agg["total_trials_median"], agg["total_trials_q1"],
                             agg["total_trials_q3"], agg["total_trials_mean"])
        passed = agg["runs"] - agg["failures"]
    else:
        ph = agg["phases"][i]
        med, q1, q3, mean, passed = (ph["trials_median"], ph["trials_q1"], ph["trials_q3"],
                                     ph["trials_mean"], ph["passed"])
    if not passed:
        return f"failed ({agg['runs']}/{agg['runs']})" if i is None else "never passed"
    return (f"{numbers.count(mean)} (median {numbers.count(med)}, IQR "
            f"{numbers.count(q1)}-{numbers.count(q3)}; {passed}/{agg['runs']})")


def accuracy_text(agg: dict[str, Any]) -> str:
    """The mean accuracy over seeds with its 95% t interval, clipped to [0, 1]."""
    lo, hi = agg["accuracy_ci95"]
    lo, hi = max(lo, 0.0), min(hi, 1.0)          # a t interval knows nothing of [0, 1]
    return numbers.rate_interval(agg["accuracy_mean"], lo, hi)


def passed_text(agg: dict[str, Any]) -> str:
    """Runs that reached the criterion, of all runs."""
    return f"{agg['runs'] - agg['failures']}/{agg['runs']}"


def md_table(header: Sequence[str], rows: Sequence[Sequence[str]]) -> str:
    """Rows of text cells as a Markdown table (the report kit's)."""
    return markdown_table(pd.DataFrame([list(r) for r in rows], columns=list(header)))
