"""The future-work study's comparison of pre-training from demonstrations (issue 14, item 4;
DQfD, Hester et al. 2018).

The beyond-shaped keeper pre-trained on 0, 100 and 1000 of the oracle's trials
(``agents/dqn/dqfd.py``), under the same seeds as beyond-shaped itself; the target is at most
half the beyond keeper's median trials to criterion.  A keeper pre-trained on a one-sided
demonstrator (the oracle against left shots only) gets the side test of its evaluations.
"""

from __future__ import annotations

from penaltyzoo.analysis import numbers
from penaltyzoo.studies.future_work.parts import Comparison, StudyResults
from penaltyzoo.studies.future_work.text import (
    config_table,
    median_trials,
    side_cell,
    side_of,
    trials_verdict,
)
from penaltyzoo.studies.thesis.results import md_table

BASE = "beyond-shaped"
DEMOS = {0: "future-dqfd-0", 100: "future-dqfd-100", 1000: "future-dqfd-1000"}
ONE_SIDED = "future-dqfd-one-sided"
BEYOND_REGIME = "future-dqfd-1000-beyond"   # pre-trained, then trained as the beyond keeper


def targets(r: StudyResults) -> dict[str, bool | None]:
    """Pre-training on 100 and on 1000 demonstration trials: at most half the beyond keeper's
    median trials to the criterion (None where a median is not measured)."""
    base = median_trials(r.aggs[BASE])
    out: dict[str, bool | None] = {}
    for n in (100, 1000):
        med = median_trials(r.aggs[DEMOS[n]])
        out[f"{n} demonstration trials: at most half the trials to criterion"] = (
            None if med != med or base != base else med <= base / 2)
    return out


def _target(r: StudyResults) -> list[str]:
    base = median_trials(r.aggs[BASE])
    lines = []
    for config, n in ((DEMOS[100], "100"), (DEMOS[1000], "1000")):
        med = median_trials(r.aggs[config])
        met = med <= base / 2
        verdict = trials_verdict(r.aggs[config], r.aggs[BASE], "the pre-trained keeper",
                                 "the beyond keeper")
        lines.append(f"- {n} demonstration trials: {verdict}. "
                     f"Target (at most half, {numbers.decimal(base / 2)}): "
                     f"{'met' if met else '**not met**'}.")
    return lines


def _side(r: StudyResults) -> list[str]:
    rows, sides = [], {}
    for name, what in ((DEMOS[1000], "oracle, both sides (1000 trials)"),
                       (ONE_SIDED, "oracle, left shots only (1000 trials)")):
        sides[name] = side_of(r, name)
        rows.append([what, *side_cell(sides[name])])
    weak = sides[ONE_SIDED]["pooled"].get("weak_side")
    inherited = weak == "right"
    verdict = ("inherits the demonstrator's weak side: its pooled save rate is significantly "
               "lower on the right, the side it never saw demonstrated" if inherited else
               f"does not inherit a weak right side after training (pooled weak side: {weak})")
    return ["The one-sided demonstrator: the oracle's trials against shots to the left only "
            "(angles 0 to +30 degrees), then the same training against the full [-30, 30] "
            "kicker. Save rates by side pooled over every seed's evaluation; a seed is one-sided "
            "when its own Fisher test, Holm-adjusted across seeds, is significant at 0.05.", "",
            md_table(["demonstrator", "saves left / right", "seeds one-sided",
                      "pooled weak side"], rows), "",
            f"The keeper pre-trained on the one-sided demonstrator {verdict}.", ""]


def section(r: StudyResults) -> list[str]:
    rows = [(BASE, "0 (the beyond keeper, its own exploration)")]
    rows += [(DEMOS[n], f"{n}" + (" (DQfD's regime, no pre-training)" if n == 0 else ""))
             for n in DEMOS]
    rows.append((ONE_SIDED, "1000, left shots only"))
    rows.append((BEYOND_REGIME, "1000, then the beyond keeper's regime"))
    md = ["Pre-training as DQfD's: gradient steps on the demonstrated transitions alone, the "
          "TD loss plus the large-margin loss that ranks the oracle's action first "
          "(`agents/dqn/margin.py`), then the demonstrations kept in the replay. Training then "
          "follows DQfD's regime: no random warm-up, epsilon 0.01 throughout, one update a "
          "step, and after each an update on a batch of demonstrations with the margin loss "
          "(DQfD's full loss). `future-dqfd-0` is that regime with no demonstrations, the "
          "control that shows what the regime alone does; `future-dqfd-1000-beyond` is "
          "pre-trained alike and then trained in the beyond keeper's regime (4 updates a step, "
          "epsilon 0.05 to 0.02, no margin loss), which shows what the regime does to a "
          "pre-trained keeper. The regime was chosen on seeds 101-106, apart from this study's.",
          "", config_table(r, rows, ["config", "demonstration trials"]), ""]
    md += _target(r) + [""] + _side(r)
    return md


COMPARISONS = [Comparison(name="dqfd", title="Pre-training from demonstrations (DQfD)",
                          configs=[BASE, *DEMOS.values(), ONE_SIDED, BEYOND_REGIME],
                          section=section, targets=targets)]
