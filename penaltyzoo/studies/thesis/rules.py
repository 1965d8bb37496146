"""What the simulator's rules change: the report's section comparing HFO's rules (the ``hfo``
presets) with the package's earlier rules, one step at a time, under the same seeds.

Every config of :data:`~penaltyzoo.studies.thesis.plan.RULE_BASES` is trained again with its
preset's fields changed as :data:`~penaltyzoo.studies.thesis.plan.RULE_VARIANTS` says, and the
oracle's physical limit is measured under each set of rules too, so the section says how much of
a keeper's accuracy the rules themselves move, measured rather than argued.
"""

from __future__ import annotations

from typing import Any

from penaltyzoo.analysis import numbers
from penaltyzoo.studies.thesis.findings import compare_accuracy
from penaltyzoo.studies.thesis.plan import RULE_BASES, RULE_VARIANTS, THESIS
from penaltyzoo.studies.thesis.results import Results, accuracy_text, md_table, passed_text

HFO_RULES = "HFO's rules (the preset)"


def _oracle_cell(limit: dict[str, Any]) -> str:
    on = limit["noise_on"]
    return numbers.rate_interval(on["save_rate"], *on["ci95"])


def _table(r: Results) -> str:
    names = {(base, label): name for base, label, name in r.plan.rule_rows}
    labels = [label for _, label, _ in RULE_VARIANTS]
    rows = [["oracle (physical limit, noise on)", _oracle_cell(r.oracle)]
            + [_oracle_cell(r.oracle_rules[label]) for label in labels]]
    for base in RULE_BASES:
        cells = [f"{accuracy_text(r.aggs[base])}; {passed_text(r.aggs[base])} pass"]
        for label in labels:
            agg = r.aggs[names[(base, label)]]
            cells.append(f"{accuracy_text(agg)}; {passed_text(agg)} pass")
        rows.append([base, *cells])
    return md_table(["keeper", HFO_RULES, *labels], rows)


def _shift(r: Results, base: str, label: str) -> str:
    name = next(n for b, lab, n in r.plan.rule_rows if b == base and lab == label)
    diff, p = compare_accuracy(r.by_config, base, name)
    verdict = ("a significant difference" if p < 0.05 else "no significant difference") if (
        p == p) else "too few runs for a test"
    return (f"`{base}`: {numbers.rate(r.aggs[base]['accuracy_mean'])} under HFO's rules "
            f"against {numbers.rate(r.aggs[name]['accuracy_mean'])} under the earlier rules "
            f"({numbers.points(diff)}, Welch p = {numbers.p_value(p)}): {verdict}")


def _conclusion(r: Results) -> list[str]:
    earlier = RULE_VARIANTS[-1][1]
    name = next(n for b, lab, n in r.plan.rule_rows if b == "thesis-shaped" and lab == earlier)
    oracle_now = r.oracle["noise_on"]["save_rate"]
    oracle_then = r.oracle_rules[earlier]["noise_on"]["save_rate"]
    now, then = r.aggs["thesis-shaped"]["accuracy_mean"], r.aggs[name]["accuracy_mean"]
    gap = THESIS["shaped"]["accuracy"] - now
    return [
        f"The physical limit is {numbers.rate(oracle_then)} under the earlier rules and "
        f"{numbers.rate(oracle_now)} under HFO's. Each config's accuracy under HFO's rules "
        f"against the earlier rules, same "
        "seeds:", "",
        *[f"- {_shift(r, base, earlier)}." for base in RULE_BASES], "",
        f"The faithful shaped keeper is {numbers.points(gap, signed=False)} below the "
        f"thesis's {numbers.rate(THESIS['shaped']['accuracy'])} under HFO's rules; going back "
        f"to the earlier rules moves it by {numbers.points(then - now)}.", ""]


def rules_section(r: Results) -> list[str]:
    """The section "What the simulator's rules change"; empty when the plan has no rule
    variants (``--no-ablations``)."""
    if not r.plan.rule_rows:
        return []
    return ["## What the simulator's rules change", "",
            "The faithful configs and the single-phase beyond configs trained again, same "
            "seeds, with their preset's rules taken back one step at a time: capture checked "
            "continuously along each cycle instead of HFO's end-of-cycle check, then also the "
            "package's earlier kick (the kicker touching the ball, where HFO's referee puts it "
            "0.1 m behind, so a power-40 kick is slower) and inelastic posts "
            "(`docs/physics.md` has every rule and its source). Accuracy as above; the oracle "
            "against the thesis's kicker, "
            f"{r.oracle['noise_on']['trials']} trials each.", "",
            _table(r), "", *_conclusion(r)]
