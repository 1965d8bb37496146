"""Why the faithful numbers differ from the thesis's: the report's explanations, measured.

Each sentence states a measurement and only the conclusion that measurement supports: dead
units and a collapsed greedy policy at the thesis's learning rate, the Keras initialisation,
the published code's defects (Welch's t-test over seeds), the binned observation (the
angle-bin keeper's ceiling and the ablation that gives the beyond keeper the thesis's
observation), the update schedule, and what the simulator does not model.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np
from scipy.stats import ttest_ind

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.numbers import MISSING
from penaltyzoo.studies.thesis.plan import SCHEDULE_ABLATION, THESIS_OBS_ABLATION
from penaltyzoo.studies.thesis.results import Results, accuracy_text, passed_text

Summaries = dict[str, list[dict[str, Any]]]


def _diagnostic(runs: list[dict[str, Any]], key: str) -> list[Any]:
    found = [r.get("keeper", {}).get("diagnostics", {}).get(key) for r in runs]
    return [x for x in found if x is not None]


def _dead_units(runs: list[dict[str, Any]]) -> list[float]:
    """Per hidden layer, the mean share of dead units over the runs."""
    layers = [x for x in _diagnostic(runs, "dead_units") if x]
    return [float(np.mean([x[i] for x in layers])) for i in range(len(layers[0]))] if layers else []


def _top_share(runs: list[dict[str, Any]]) -> float:
    shares = _diagnostic(runs, "greedy_top_action_share")
    return float(np.mean(shares)) if shares else math.nan


def _accuracies(runs: list[dict[str, Any]]) -> list[float]:
    return [r["evaluation"]["save_rate"] for r in runs if r["evaluation"].get("trials")]


def compare_accuracy(by_config: Summaries, a: str, b: str) -> tuple[float, float]:
    """(mean accuracy of a - that of b, Welch's t-test p-value over the seeds)."""
    x, y = _accuracies(by_config[a]), _accuracies(by_config[b])
    if len(x) < 2 or len(y) < 2:
        return float(np.mean(x) - np.mean(y)), math.nan
    return float(np.mean(x) - np.mean(y)), float(ttest_ind(x, y, equal_var=False).pvalue)


def _learning_rate(r: Results) -> str:
    faithful, runs = r.aggs["thesis-shaped"], r.by_config
    top, top_beyond = _top_share(runs["thesis-shaped"]), _top_share(runs["beyond-shaped"])
    return (
        "- **The thesis's learning rate kills much of the network.** With Adam at lr 0.1 (the "
        "thesis's alpha, the published code's setting) the faithful shaped keeper ends with "
        + ", ".join(numbers.rate(d, 0) for d in _dead_units(runs["thesis-shaped"]))
        + " of the units of its two hidden layers dead (zero on every one of 2000 replayed "
        "observations), against " + ", ".join(numbers.rate(d, 0) for d in _dead_units(
            runs["beyond-shaped"]))
        + f" for the beyond keeper; its greedy policy takes its most common action in "
        f"{numbers.rate(top, 0)} of those states (beyond keeper: {numbers.rate(top_beyond, 0)}). "
        f"A network that "
        "answers most states with the same dash saves the shots on that side and few others: "
        f"its accuracy is {accuracy_text(faithful)}, and {passed_text(faithful)} runs reach the "
        "criterion.")


def _initialisation(r: Results) -> list[str]:
    lines = []
    for base, label, name in r.plan.extra_rows:
        d, p = compare_accuracy(r.by_config, name, base)
        verdict = ("a significant part of the gap" if p < 0.05 and d > 0 else
                   "not a significant difference: initialisation does not explain the gap")
        lines.append(
            f"- **Initialisation** ({label}): {accuracy_text(r.aggs[name])} against "
            f"{accuracy_text(r.aggs[base])} with torch's default ({numbers.points(d)}, "
            f"Welch p = {numbers.p_value(p)}); {passed_text(r.aggs[name])} runs reach the "
            f"criterion: "
            f"{verdict}.")
    return lines


def _defects(r: Results) -> str:
    pub, faithful = r.aggs["thesis-shaped-published"], r.aggs["thesis-shaped"]
    d, p = compare_accuracy(r.by_config, "thesis-shaped-published", "thesis-shaped")
    far_below = (max(pub["accuracy_mean"], faithful["accuracy_mean"])
                 < r.oracle["noise_on"]["save_rate"] - 0.2)
    return (
        "- **The published code's defects** (the action's index in the TD target, no target "
        f"network, no terminal mask, every trial that was not a goal counted as a save), with "
        f"intermediate rewards: "
        f"{accuracy_text(pub)}, against {accuracy_text(faithful)} for the algorithm the text "
        f"describes ({numbers.points(d)}, Welch p = {numbers.p_value(p)}); "
        f"{passed_text(pub)} runs reach the criterion. "
        + ("The defects change the result significantly." if p < 0.05 else
           "At these seeds the defects make no significant difference"
           + (": with lr 0.1 both versions end more than 20 points below the oracle in this "
              "simulator, so the defects cannot explain the thesis's 96.7% here."
              if far_below else ".")))


def _binned_state(r: Results) -> str:
    beyond, thesis_obs = r.aggs["beyond-shaped"], r.aggs.get(THESIS_OBS_ABLATION)
    return (
        f"- **The binned state is not Markov.** The 5 x 5 one-hot of angle and distance "
        f"carries no velocity: a hand-written rule on it (dash toward the ball's angle bin) "
        f"saves {numbers.rate(r.ceiling['save_rate'])} of {numbers.count(r.ceiling['trials'])} "
        f"shots, and the beyond "
        "keeper given the thesis's observation instead of the kinematic one reaches "
        + (accuracy_text(thesis_obs) if thesis_obs else MISSING)
        + f", against {accuracy_text(beyond)} with the kinematic observation and the "
        f"oracle's {numbers.rate(r.oracle['noise_on']['save_rate'])}"
        + (f": the observation alone costs the same learner "
           f"{numbers.points(beyond['accuracy_mean'] - thesis_obs['accuracy_mean'], signed=False)}."
           if thesis_obs else "."))


def _schedule(r: Results) -> list[str]:
    sched, beyond = r.aggs.get(SCHEDULE_ABLATION), r.aggs["beyond-shaped"]
    if sched is None:
        return []
    return [
        "- **The update schedule.** The thesis's schedule (a batch of 16 every 50 steps, "
        "about 0.02 gradient steps a cycle) with everything else of the beyond keeper: "
        f"{passed_text(sched)} runs pass, accuracy {accuracy_text(sched)}, against "
        f"{passed_text(beyond)} and {accuracy_text(beyond)} with the beyond "
        "keeper's own schedule: the thesis's schedule alone costs "
        f"{numbers.points(beyond['accuracy_mean'] - sched['accuracy_mean'], signed=False)}."]


_SIMULATOR = (
    "- **The simulator.** Ours follows rcssserver's ball, kick and dash and HFO's referee, "
    "checked against measurements of the real server (`docs/physics.md`); it models no "
    "stamina (15 cycles of dashing cost none in the server either) and no ball-body "
    "collision. The physical limit is the oracle's save rate above, so an accuracy below it "
    "is the learner's, not the physics'; the section on the simulator's rules measures what "
    "the rules themselves move.")


def findings(r: Results) -> list[str]:
    """The section "Why our faithful numbers differ from the thesis's (measured)"."""
    lines = ["## Why our faithful numbers differ from the thesis's (measured)", ""]
    lines += [_learning_rate(r), *_initialisation(r), _defects(r), _binned_state(r),
              *_schedule(r), _SIMULATOR]
    return lines + [""]
