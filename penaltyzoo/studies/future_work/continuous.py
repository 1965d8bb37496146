"""Issue 14, item 1: continuous dash parameters, as a comparison of the future-work study.

Trained (every seed): the beyond DQN keeper on the six dashes (``future-continuous-dqn6``), TD3
(``future-td3``) and P-DQN (``future-pdqn``) on ``keeper_actions = "continuous"``, all against
the spread at powers 40, 60 and 100 (one drawn per trial).  Measured: each trained keeper's
greedy save rate against the spread at each power on fresh trials, and the physical limits --
the six-dash oracle, the continuous oracle's rule on the six dashes, and the continuous oracle
(the new limit).  The target: the best continuous keeper saves at least 10 points more of the
power-100 spread than the best six-dash one.
"""

from __future__ import annotations

from typing import Any

from penaltyzoo.analysis import numbers
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.studies.future_work.parts import Comparison, MeasureContext, StudyResults
from penaltyzoo.studies.future_work.players import (
    median,
    save_rate,
    scripted_keeper,
    seed_runs,
    trained_keeper,
)

POWERS = (40.0, 60.0, 100.0)
SIX_DASH = ("future-continuous-dqn6",)
CONTINUOUS = ("future-td3", "future-pdqn")
CONFIGS = SIX_DASH + CONTINUOUS
ENV = {"preset": "hfo_code", "keeper_observation": "kinematic", "keeper_reward": "shaped"}
# (label, keeper spec, its args, keeper_actions)
ORACLES = (("oracle, six dashes", "oracle", {}, "thesis6"),
           ("continuous oracle's rule, six dashes", "oracle-continuous",
            {"dashes": "thesis6"}, "continuous"),
           ("continuous oracle (the new limit)", "oracle-continuous", {}, "continuous"))
TARGET_POINTS = 10.0


def spread(power: float) -> tuple[str, dict[str, Any]]:
    return "spread", {"angle_range": [-30, 30], "power": power}


def measure(ctx: MeasureContext, trials: int = 1000) -> dict[str, Any]:
    """The oracles' and the trained keepers' save rates at each power (fresh trial seeds)."""
    seed = derive_seed(ctx.seeds[0], "future-continuous")
    oracles = {}
    for label, spec, args, actions in ORACLES:
        env, keeper = scripted_keeper(spec, {**ENV, "keeper_actions": actions}, seed, **args)
        oracles[label] = {str(p): save_rate(env, keeper, spread(p), trials,
                                            derive_seed(seed, int(p))) for p in POWERS}
    learners: dict[str, dict[str, Any]] = {}
    for config in CONFIGS:
        per_seed = {}
        for s, run_dir in seed_runs(ctx.runs, config, ctx.seeds):
            built = trained_keeper(run_dir, seed=s)
            if built is None:
                continue
            env, keeper = built
            fresh = derive_seed(s, "future-continuous", "eval")
            per_seed[str(s)] = {str(p): save_rate(env, keeper, spread(p), trials,
                                                  derive_seed(fresh, int(p))) for p in POWERS}
        learners[config] = per_seed
    return {"trials": trials, "powers": list(POWERS), "oracles": oracles,
            "learners": learners}


def _median_at(per_seed: dict[str, Any], power: float) -> float:
    return median([r[str(power)]["save_rate"] for r in per_seed.values()])


def verdict(m: dict[str, Any]) -> dict[str, Any]:
    """The best six-dash and continuous learners at power 100 (median over seeds), the gap."""
    at100 = {c: _median_at(m["learners"].get(c, {}), 100.0) for c in CONFIGS}
    best6 = max(SIX_DASH, key=lambda c: at100[c] if at100[c] == at100[c] else -1.0)
    bestc = max(CONTINUOUS, key=lambda c: at100[c] if at100[c] == at100[c] else -1.0)
    gap = 100.0 * (at100[bestc] - at100[best6])
    return {"best_six_dash": best6, "best_continuous": bestc, "gap_points": gap,
            "met": None if gap != gap else gap >= TARGET_POINTS}


def section(r: StudyResults) -> list[str]:
    m = r.measures.get("continuous")
    if not m:
        return ["Not measured."]
    head = "| keeper | " + " | ".join(f"power {p:g}" for p in m["powers"]) + " |"
    lines = [f"Greedy save rate against the spread (-30..30 deg) at each power, {m['trials']} "
             "fresh trials a cell; learners: median over their seeds (each seed in brackets).",
             "", head, "|---" * (len(m["powers"]) + 1) + "|"]
    for label, rates in m["oracles"].items():
        lines.append(f"| {label} | " + " | ".join(
            numbers.rate_interval(rates[str(p)]["save_rate"], *rates[str(p)]["ci95"])
            for p in m["powers"]) + " |")
    for config in CONFIGS:
        per_seed = m["learners"].get(config, {})
        cells = [f"{numbers.rate(_median_at(per_seed, p))} ("
                 + ", ".join(numbers.rate(v[str(p)]["save_rate"]) for v in per_seed.values()) + ")"
                 for p in m["powers"]]
        lines.append(f"| `{config}` | " + " | ".join(cells) + " |")
    v = verdict(m)
    if v["met"] is None:
        return [*lines, "", "No trained six-dash and continuous keepers to compare yet."]
    lines += ["", f"At power 100 the best continuous keeper (`{v['best_continuous']}`) saves "
              f"{numbers.points(v['gap_points'] / 100)} against the best six-dash keeper "
              f"(`{v['best_six_dash']}`): the target of +{TARGET_POINTS:g} is "
              f"{'met' if v['met'] else 'not met'}."]
    return lines


def targets(r: StudyResults) -> dict[str, bool | None]:
    m = r.measures.get("continuous")
    claim = f"the best continuous keeper saves +{TARGET_POINTS:g} points at power 100"
    return {claim: verdict(m)["met"] if m else None}


COMPARISON = Comparison(name="continuous", title="Continuous dash parameters", configs=CONFIGS,
                        section=section, measure=measure, targets=targets)
COMPARISONS = [COMPARISON]        # what future_work/comparisons.py lists
