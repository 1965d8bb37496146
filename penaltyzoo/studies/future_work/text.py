"""How the future-work study's sections write and compare their configs' numbers.

The cells are the thesis reproduction's (:mod:`penaltyzoo.studies.thesis.results`: trials to
criterion as mean, median, IQR and passes; accuracy as a mean with its 95% t interval), so the
two reports read alike; the comparisons here turn two aggregates into a sentence whose every
number and verdict is computed from them.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

from penaltyzoo.analysis import numbers
from penaltyzoo.studies.future_work.parts import StudyResults
from penaltyzoo.studies.thesis.results import (
    accuracy_text,
    md_table,
    passed_text,
    pooled_side_test,
    trials_text,
)

__all__ = ["accuracy_verdict", "config_table", "median_trials", "side_cell", "side_of",
           "trials_verdict"]


def median_trials(agg: dict[str, Any]) -> float:
    """The median trials to criterion of the runs that passed (NaN if none did)."""
    return float(agg["total_trials_median"])


def config_table(r: StudyResults, rows: Sequence[tuple[str, ...]], header: Sequence[str]
                 ) -> str:
    """A table of configs: the given leading cells, then passed, trials to criterion and
    accuracy of the config named by the row's first cell."""
    body = [[*cells, passed_text(r.aggs[cells[0]]), trials_text(r.aggs[cells[0]]),
             accuracy_text(r.aggs[cells[0]])] for cells in rows]
    return md_table([*header, "passed", "trials to criterion", "accuracy"], body)


def trials_verdict(a: dict[str, Any], b: dict[str, Any], name_a: str, name_b: str) -> str:
    """``a``'s median trials to criterion against ``b``'s, as a ratio, with the passes."""
    ma, mb = median_trials(a), median_trials(b)
    passes = (f" ({passed_text(a)} and {passed_text(b)} runs passed; medians over the runs "
              "that passed)")
    if math.isnan(ma) or math.isnan(mb):
        failed = name_a if math.isnan(ma) else name_b
        return f"{failed} never reached the criterion{passes}"
    ratio = ma / mb
    word = "fewer" if ratio < 1 else "more" if ratio > 1 else "as many"
    return (f"{name_a} needs a median {numbers.count(ma)} trials to the criterion, "
            f"{name_b} {numbers.count(mb)}: {numbers.decimal(ratio, 2)} times, {word}{passes}")


def accuracy_verdict(a: dict[str, Any], b: dict[str, Any], name_a: str, name_b: str) -> str:
    """``a``'s mean accuracy against ``b``'s: the difference, and whether the 95% intervals
    overlap (then no difference is shown at these seeds)."""
    da, db = a["accuracy_mean"], b["accuracy_mean"]
    (la, ha), (lb, hb) = a["accuracy_ci95"], b["accuracy_ci95"]
    if any(math.isnan(x) for x in (da, db)):
        return f"the accuracy of {name_a} or {name_b} is not measured"
    overlap = not (la > hb or lb > ha) or any(math.isnan(x) for x in (la, ha, lb, hb))
    diff = numbers.points(da - db)
    verdict = ("the 95% intervals overlap: no difference shown at these seeds" if overlap
               else f"the intervals are apart: {name_a if da > db else name_b} is the more "
               "accurate")
    return (f"accuracy {numbers.rate(da)} for {name_a}, {numbers.rate(db)} for {name_b} "
            f"({diff}; {verdict})")


def side_of(r: StudyResults, config: str) -> dict[str, Any]:
    """The side test of a config's evaluations, per seed (Holm) and pooled."""
    return pooled_side_test(r.runs, config, r.seeds)


def side_cell(side: dict[str, Any]) -> list[str]:
    """Saves left / right, seeds one-sided, pooled weak side (cells of a table)."""
    p = side["pooled"]
    return [f"{numbers.rate(p.get('save_rate_left', math.nan))} / "
            f"{numbers.rate(p.get('save_rate_right', math.nan))}",
            f"{side['significant_seeds']} of {side['seeds']}",
            f"{p.get('weak_side')} (p={numbers.p_value(p.get('p_value', math.nan))})"]
