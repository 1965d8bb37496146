"""``results/thesis-reproduction.md``: the reproduction's report, section by section.

Every number is read from :class:`~penaltyzoo.studies.thesis.results.Results` or computed here
from the runs' records (the pooled side tests); the sentences that explain the gap to the
thesis are :mod:`penaltyzoo.studies.thesis.findings`, the figures
:mod:`penaltyzoo.studies.thesis.figures`.
"""

from __future__ import annotations

import math
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.numbers import MISSING
from penaltyzoo.analysis.stats import mean_ci, median_iqr
from penaltyzoo.core.provenance import header_lines, provenance, run_commits
from penaltyzoo.studies.sb3_peer import SB3_STEPS_PER_TRIAL
from penaltyzoo.studies.thesis.figures import write_figures
from penaltyzoo.studies.thesis.findings import findings
from penaltyzoo.studies.thesis.plan import ABLATED, SIDE_ABLATED, SIDE_ABLATION, THESIS
from penaltyzoo.studies.thesis.results import (
    Results,
    accuracy_text,
    md_table,
    pooled_side_test,
    trials_text,
)
from penaltyzoo.studies.thesis.rules import rules_section
from penaltyzoo.studies.thesis.targets import held_out_section, target_rows, targets_section


def answer(r: Results, side: dict[str, Any]) -> list[str]:
    """The report's answer, for its first lines: the faithful keeper beside the thesis, the
    beyond keepers beside the physical limit, and the targets met."""
    a, oracle = r.aggs, r.oracle["noise_on"]["save_rate"]
    rows = target_rows(a, oracle, side)
    missed = [what for what, _, met in rows if not met]
    return [
        f"- The thesis's keeper as its text describes saves {accuracy_text(a['thesis-shaped'])} "
        f"with intermediate rewards (the thesis: {numbers.rate(THESIS['shaped']['accuracy'])}) "
        f"and {accuracy_text(a['thesis-sparse-curriculum'])} through its curriculum (the "
        f"thesis: {numbers.rate(THESIS['curriculum']['accuracy'])}); accuracy is the greedy "
        "save rate over 1000 evaluation trials.",
        f"- The beyond keepers save {accuracy_text(a['beyond-shaped'])} after "
        f"{numbers.count(a['beyond-shaped']['total_trials_median'])} training trials (median) "
        f"with intermediate rewards and {accuracy_text(a['beyond-sparse-curriculum'])} through "
        f"the curriculum; the physical limit (the oracle keeper) is {numbers.rate(oracle)}.",
        f"- Targets for going past the thesis: {len(rows) - len(missed)} of {len(rows)} met"
        + (f"; not met: {'; '.join(missed)}." if missed else "."), ""]


def _opening(r: Results, side: dict[str, Any]) -> list[str]:
    md: list[str] = ["# The thesis's results, reproduced and beaten", "", *answer(r, side)]
    md += header_lines(provenance(r.command, list(r.seeds)))
    if r.held_out is not None:
        md.append(f"- held-out seeds: {list(r.held_out.seeds)}")
    every = [r.by_config] + ([r.held_out.by_config] if r.held_out else [])
    md += [f"- runs: `{r.runs}` (one folder per config and seed; rerunning the command resumes "
           "them), trained at "
           + run_commits([s for by in every for rs in by.values() for s in rs]), ""]
    md += ["Each row is trained under the same seeds. Trials are counted until the promotion "
           "criterion (25 saves in a row unless the config says otherwise); accuracy is the "
           "greedy save rate over 1000 evaluation trials against the full [-30, 30] kicker, "
           "as a mean over seeds with a 95% t interval. Physics: preset `hfo_code` (HFO's "
           "numbers, the ball at 10.5 m as in the published code), noise on.", ""]
    return md


def _beside(a: dict[str, Any], label: str, thesis: str, name: str, text) -> list[str]:
    """One row of the comparison: the thesis's number, then faithful, published, beyond."""
    return [label, thesis, text(a[f"thesis-{name}"]), text(a[f"thesis-{name}-published"]),
            text(a[f"beyond-{name}"])]


def _comparison(a: dict[str, Any]) -> list[str]:
    """The thesis's tables beside ours, row for row."""
    def phase(i: int):
        return lambda agg: trials_text(agg, i) if len(agg["phases"]) > i else MISSING

    rows = [
        _beside(a, "intermediate reward: trials to criterion", str(THESIS["shaped"]["trials"]),
                "shaped", trials_text),
        _beside(a, "intermediate reward: accuracy", numbers.rate(THESIS["shaped"]["accuracy"]),
                "shaped", accuracy_text),
    ]
    for i, t in enumerate(THESIS["curriculum"]["phases"]):
        rows.append(_beside(a, f"curriculum, no intermediate reward: phase {i + 1} trials",
                            str(t), "sparse-curriculum", phase(i)))
    rows += [
        _beside(a, "curriculum: all phases", str(sum(THESIS["curriculum"]["phases"])),
                "sparse-curriculum", trials_text),
        _beside(a, "curriculum: accuracy", numbers.rate(THESIS["curriculum"]["accuracy"]),
                "sparse-curriculum", accuracy_text),
        _beside(a, "no intermediate reward, no curriculum", THESIS["direct"], "sparse-direct",
                trials_text),
        _beside(a, "no intermediate reward, no curriculum: accuracy", MISSING, "sparse-direct",
                accuracy_text),
    ]
    return ["## The thesis's tables beside ours", "",
            md_table(["", "thesis", "ours, as the text describes", "ours, published-code defects",
                      "ours, beyond (configs/beyond-*)"], rows), ""]


def _physical_limit(oracle: dict[str, Any]) -> list[str]:
    on, off = oracle["noise_on"], oracle["noise_off"]
    return [f"**Physical limit.** The oracle keeper (`agents/keepers.py`: it predicts where the "
            f"ball meets its line and dashes there) saves "
            f"{numbers.rate_interval(on['save_rate'], *on['ci95'])} of "
            f"{numbers.count(on['trials'])} shots of the thesis's kicker with noise on and "
            f"{numbers.rate(off['save_rate'])} with noise off.", ""]


def _side_ablation(r: Results) -> list[str]:
    base, label, _, _ = SIDE_ABLATION
    rows = []
    for name, what in ((base, "symmetric Q-network (the config)"), (SIDE_ABLATED, label)):
        side = pooled_side_test(r.runs, name, r.seeds)
        pooled = side["pooled"]
        rows.append([what, trials_text(r.aggs[name]), accuracy_text(r.aggs[name]),
                     f"{numbers.rate(pooled.get('save_rate_left', math.nan))} / "
                     f"{numbers.rate(pooled.get('save_rate_right', math.nan))}",
                     f"{side['significant_seeds']} of {side['seeds']}",
                     f"{pooled.get('weak_side')} "
                     f"(p={numbers.p_value(pooled.get('p_value', math.nan))})"])
    return ["### The weak side: a symmetric network against mirror augmentation", "",
            f"`{base}` with its mirror-equivariant Q-network (`symmetric = true`: Q(s, a) is "
            "the mean of the MLP's Q(s, a) and Q(mirror s, mirror a), so a reflected state "
            "gets the reflected greedy action whatever the weights), and the same config with "
            "mirror augmentation of the replay instead, under the same seeds. Save rates by "
            "side are pooled over every seed's evaluation; a seed is one-sided when its own "
            "Fisher test, Holm-adjusted across seeds, is significant at 0.05.", "",
            md_table(["keeper", "trials to criterion", "accuracy", "saves left / right",
                      "seeds one-sided", "pooled weak side"], rows), ""]


def _every_config(a: dict[str, Any]) -> list[str]:
    rows = [[n, str(g["runs"]), str(g["failures"]), trials_text(g), accuracy_text(g),
             numbers.decimal(g["wall_seconds_median"])] for n, g in a.items()]
    return ["## Every config", "", md_table(
        ["config", "runs", "failed", "trials to criterion, mean (median, IQR)",
         "accuracy, mean [95% CI]", "median wall s"], rows), ""]


def _ablations(a: dict[str, Any], ablation_rows: list[tuple[str, str, str]]) -> list[str]:
    rows = []
    for base in ABLATED:
        full = a[base]
        rows.append([base, "(all ingredients)", trials_text(full), accuracy_text(full), MISSING])
        for b, label, name in ablation_rows:
            if b == base:
                d = a[name]["accuracy_mean"] - full["accuracy_mean"]
                rows.append([base, label, trials_text(a[name]), accuracy_text(a[name]),
                             numbers.points(d)])
    return ["## What each ingredient contributes", "",
            "Each row takes one ingredient away from a beyond config (the rest unchanged), "
            "under the same seeds.", "",
            md_table(["config", "without", "trials to criterion", "accuracy",
                      "accuracy change"], rows), ""]


def _peers(peers: list[dict[str, Any]], ours: dict[str, Any]) -> list[str]:
    rows = []
    for variant, g in pd.DataFrame(peers).groupby("variant", sort=False):
        passed = g["trials_to_criterion"].dropna()
        med = median_iqr(passed.tolist())[0] if len(passed) else math.nan
        m, lo, hi = mean_ci(g["accuracy"].tolist())
        rows.append([variant, f"{len(passed)}/{len(g)}", numbers.count(med),
                     numbers.rate_interval(m, lo, hi),
                     numbers.decimal(float(g["wall_seconds"].median()))])
    rows.append(["penaltyzoo beyond-shaped", f"{ours['runs'] - ours['failures']}/{ours['runs']}",
                 numbers.count(ours["total_trials_median"]), accuracy_text(ours),
                 numbers.decimal(ours["wall_seconds_median"])])
    return ["## A peer: Stable-Baselines3's DQN on `penaltyzoo/Keeper-v0`", "",
            "Same env, kicker, criterion and trial budget as beyond-shaped (SB3 stops at 25 "
            "saves in a row or at the budget, then 1000 greedy trials), measured in the same "
            "command. `sb3-default` is SB3's DQN with its defaults; `sb3-zoo-cartpole` uses the "
            "tuned CartPole-v1 settings of rl-baselines3-zoo "
            "(`penaltyzoo/studies/sb3_peer.py`). SB3 sizes its exploration schedule by "
            "`total_timesteps`, set to "
            f"{SB3_STEPS_PER_TRIAL} x the trial budget (a trial lasts about 16 cycles).", "",
            md_table(["keeper", "passed", "median trials to criterion", "accuracy",
                      "median wall s"], rows), ""]


def write_reproduction(out: Path, r: Results) -> Path:
    """Write ``<out>/thesis-reproduction.md`` and its figures (``<out>/thesis-reproduction/``);
    returns the Markdown's path."""
    fig_dir = out / "thesis-reproduction"
    fig_dir.mkdir(parents=True, exist_ok=True)
    a = r.aggs
    side = pooled_side_test(r.runs, "beyond-sparse-curriculum", r.seeds)
    md = _opening(r, side) + _comparison(a) + _physical_limit(r.oracle)
    md += targets_section(a, r.oracle["noise_on"]["save_rate"], side)
    md += _side_ablation(r) + _every_config(a)
    if r.plan.ablation_rows:
        md += _ablations(a, r.plan.ablation_rows)
    if r.peers:
        md += _peers(r.peers, a["beyond-shaped"])
    md += findings(r)
    md += rules_section(r)
    md += held_out_section(r)
    md += write_figures(fig_dir, r.runs, r.seeds, a, THESIS)
    path = out / "thesis-reproduction.md"
    path.write_text("\n".join(md) + "\n", encoding="utf-8")
    return path
