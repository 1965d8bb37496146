"""The reproduction's targets for going past the thesis, checked on the study's seeds and, when
it has them, on held-out seeds side by side (issue 27: a claim that holds on seeds nobody tuned
on, or says that it does not)."""

from __future__ import annotations

import math
from typing import Any

from penaltyzoo.analysis import numbers
from penaltyzoo.studies.seed_sets import seeds_text
from penaltyzoo.studies.thesis.results import (
    Results,
    accuracy_text,
    md_table,
    pooled_side_test,
    trials_text,
)

SIDE_CONFIG = "beyond-sparse-curriculum"      # the target on the weak side is this config's


def _mark(ok: bool) -> str:
    return "met" if ok else "**not met**"


def target_rows(a: dict[str, Any], oracle_rate: float, side: dict[str, Any]
                ) -> list[tuple[str, str, bool]]:
    """Each target: (what it asks, what was measured, whether it is met), from the configs'
    aggregates ``a``, the oracle's save rate and the curriculum keeper's side test."""
    shaped, curr, direct = a["beyond-shaped"], a[SIDE_CONFIG], a["beyond-sparse-direct"]
    pooled = side["pooled"]
    return [
        ("intermediate reward: 25 in a row within 200 trials (median)",
         numbers.count(shaped["total_trials_median"]), shaped["total_trials_median"] <= 200),
        ("intermediate reward: accuracy within 1 point of the oracle "
         f"({numbers.rate(oracle_rate)}), median", numbers.rate(shaped["accuracy_median"]),
         shaped["accuracy_median"] >= oracle_rate - 0.01),
        ("no intermediate reward, curriculum: within 1500 trials in all (median)",
         numbers.count(curr["total_trials_median"]), curr["total_trials_median"] <= 1500),
        ("no intermediate reward, curriculum: within 2 points of the oracle, median",
         numbers.rate(curr["accuracy_median"]), curr["accuracy_median"] >= oracle_rate - 0.02),
        ("no intermediate reward, curriculum: no significant left-right difference",
         f"{side['significant_seeds']} of {side['seeds']} seeds one-sided; pooled "
         f"{pooled.get('verdict')} (Fisher p={numbers.p_value(pooled.get('p_value', math.nan))})",
         pooled.get("weak_side") not in ("left", "right")),
        ("no intermediate reward, no curriculum: learns (passes, median trials)",
         f"{direct['runs'] - direct['failures']}/{direct['runs']} passed, median "
         f"{numbers.count(direct['total_trials_median'])}, accuracy "
         f"{numbers.rate(direct['accuracy_median'])}", direct["failures"] == 0),
    ]


def targets_section(a: dict[str, Any], oracle_rate: float, side: dict[str, Any]) -> list[str]:
    """The section "Targets for going past the thesis" on the study's seeds."""
    rows = [[what, measured, _mark(met)] for what, measured, met in
            target_rows(a, oracle_rate, side)]
    return ["## Targets for going past the thesis", "",
            md_table(["target", "measured", ""], rows), ""]


def _holds(first: bool, second: bool, names: tuple[str, str]) -> str:
    if first and second:
        return "on both"
    return f"on {names[0]} only" if first else f"on {names[1]} only" if second else "on neither"


def held_out_section(r: Results) -> list[str]:
    """The targets and every config's numbers on the study's seeds beside the held-out ones;
    empty without held-out seeds."""
    h = r.held_out
    if h is None:
        return []
    names = (seeds_text(r.seeds), f"held-out {seeds_text(h.seeds)}")
    oracle_rate = r.oracle["noise_on"]["save_rate"]
    mine, theirs = (target_rows(x.aggs, oracle_rate, pooled_side_test(x.runs, SIDE_CONFIG,
                                                                      x.seeds))
                    for x in (r, h))
    rows = [[what, f"{m1} ({_mark(ok1)})", f"{m2} ({_mark(ok2)})", _holds(ok1, ok2, names)]
            for (what, m1, ok1), (_, m2, ok2) in zip(mine, theirs, strict=True)]
    one_set = [f"{row[0]} ({row[3]})" for row in rows if row[3].endswith("only")]
    configs = [[name, accuracy_text(agg), accuracy_text(h.aggs[name]), trials_text(agg),
                trials_text(h.aggs[name])] for name, agg in r.aggs.items() if name in h.aggs]
    return [f"## The targets on {names[0]} and on {names[1]}", "",
            f"Every config trained again under {names[1]}, which no config was tuned on, and "
            "measured alike (the oracle's limit is the same scripted measurement).", "",
            md_table(["target", names[0], names[1], "holds"], rows), "",
            ("Holding on one set only: " + "; ".join(one_set) + "." if one_set else
             "Every target holds on both sets, or on neither."), "",
            md_table(["config", f"accuracy, {names[0]}", f"accuracy, {names[1]}",
                      f"trials to criterion, {names[0]}", f"trials to criterion, {names[1]}"],
                     configs), ""]
