"""Issue 14, item 3: a general keeper, as a comparison of the future-work study.

Trained (every seed): the beyond DQN keeper on shots from anywhere over the penalty area
(``future-general``: presets ``general``, the ball at rest; ``future-general-moving``: rolling
when struck; :mod:`penaltyzoo.sim.start`, the ``general`` kicker) and the penalty specialist
(``beyond-shaped``).  Measured on fresh trials: each general keeper's greedy save rate over its
own shot distribution beside the oracle's on the same trial seeds, and on the thesis's
penalties (``hfo_code``, the spread at power 40) beside the specialist's and the oracle's.
The target: the general keeper within 3 points of the oracle over its distribution.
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

GENERAL = ("future-general", "future-general-moving")
SPECIALIST = "beyond-shaped"
CONFIGS = (*GENERAL, SPECIALIST)
GENERAL_KICKER = ("general", {"power_range": [40.0, 100.0]})
PENALTIES = {"preset": "hfo_code"}
PENALTY_KICKER = ("spread", {"angle_range": [-30, 30], "power": 40.0})
TARGET_POINTS = 3.0


def _general_rows(ctx: MeasureContext, config: str, trials: int) -> dict[str, Any]:
    out = {}
    for s, run_dir in seed_runs(ctx.runs, config, ctx.seeds):
        built = trained_keeper(run_dir, seed=s)
        if built is None:
            continue
        env, keeper = built
        fresh = derive_seed(s, "future-general", "eval")
        oracle_env, oracle = scripted_keeper("oracle", env.config, s)
        on_penalties = trained_keeper(run_dir, PENALTIES, seed=s)
        out[str(s)] = {
            "keeper": save_rate(env, keeper, GENERAL_KICKER, trials, fresh),
            "oracle": save_rate(oracle_env, oracle, GENERAL_KICKER, trials, fresh),
            "penalties": save_rate(*on_penalties, PENALTY_KICKER, trials, fresh + 1),
        }
    return out


def measure(ctx: MeasureContext, trials: int = 1000) -> dict[str, Any]:
    """The general keepers against the oracle over their shots and on the thesis's penalties;
    the specialist and the oracle on the penalties (fresh trial seeds)."""
    general = {c: _general_rows(ctx, c, trials) for c in GENERAL}
    specialist = {}
    for s, run_dir in seed_runs(ctx.runs, SPECIALIST, ctx.seeds):
        built = trained_keeper(run_dir, seed=s)
        if built is not None:
            specialist[str(s)] = save_rate(*built, PENALTY_KICKER, trials,
                                           derive_seed(s, "future-general", "eval") + 1)
    seed = derive_seed(ctx.seeds[0], "future-general", "oracle")
    oracle = save_rate(*scripted_keeper("oracle", {"preset": "hfo_code"}, seed),
                       PENALTY_KICKER, trials, seed)
    return {"trials": trials, "general": general, "specialist": specialist,
            "oracle_penalties": oracle}


def verdict(rows: dict[str, Any]) -> dict[str, Any]:
    """The oracle's lead over the keeper on its distribution, median over seeds (points)."""
    gaps = [100.0 * (r["oracle"]["save_rate"] - r["keeper"]["save_rate"])
            for r in rows.values()]
    gap = median(gaps)
    return {"gap_points": gap, "met": gap <= TARGET_POINTS if gaps else None}


def _rate(rows: dict[str, Any], key: str) -> str:
    values = [r[key]["save_rate"] for r in rows.values()]
    return f"{numbers.rate(median(values))} (" + ", ".join(numbers.rate(v) for v in values) + ")"


def section(r: StudyResults) -> list[str]:
    m = r.measures.get("general")
    if not m:
        return ["Not measured."]
    lines = [f"Greedy save rates, {m['trials']} fresh trials a cell, median over seeds (each "
             "seed in brackets): over the keeper's own shots (6-20 m, up to 60 deg off the "
             "goal's normal, power 40-100 at uniform points of the mouth) beside the oracle on "
             "the same trial seeds, and on the thesis's penalties (the spread at power 40).", "",
             "| keeper | its shots | oracle, its shots | thesis's penalties |",
             "|---|---|---|---|"]
    for config, rows in m["general"].items():
        lines.append(f"| `{config}` | {_rate(rows, 'keeper')} | {_rate(rows, 'oracle')} | "
                     f"{_rate(rows, 'penalties')} |")
    spec = [v["save_rate"] for v in m["specialist"].values()]
    lines.append(f"| `{SPECIALIST}` (the penalty specialist) | | | {numbers.rate(median(spec))} ("
                 + ", ".join(numbers.rate(v) for v in spec) + ") |")
    lines.append(f"| oracle | | | {numbers.rate(m['oracle_penalties']['save_rate'])} |")
    lines.append("")
    for config, rows in m["general"].items():
        v = verdict(rows)
        if v["met"] is None:
            lines.append(f"- `{config}`: no trained run to measure.")
            continue
        gap = v["gap_points"]
        lines.append(f"- `{config}`: over its shots the keeper saves "
                     f"{numbers.points(abs(gap) / 100, signed=False)} "
                     f"{'fewer' if gap > 0 else 'more'} than the oracle; the target (at most "
                     f"{TARGET_POINTS:g} fewer) is {'met' if v['met'] else 'not met'}.")
    return lines


def targets(r: StudyResults) -> dict[str, bool | None]:
    m = r.measures.get("general") or {"general": {c: {} for c in GENERAL}}
    return {f"`{c}` within {TARGET_POINTS:g} points of the oracle over its shots":
            verdict(rows)["met"] for c, rows in m["general"].items()}


COMPARISON = Comparison(name="general", title="A general keeper", configs=CONFIGS,
                        section=section, measure=measure, targets=targets)
COMPARISONS = [COMPARISON]        # what future_work/comparisons.py lists
