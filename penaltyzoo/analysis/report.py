"""The run report: ``report.md``, a self-contained ``report.html`` and PNG figures of one or
more runs' trial records, built with the report kit (:mod:`penaltyzoo.analysis.report_kit`)
from the tables of :mod:`penaltyzoo.analysis.tables` (rates, the side test, its verdicts,
kickers) and the figures of
:mod:`penaltyzoo.analysis.figures`.
"""

from __future__ import annotations

import shlex
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.figures import (
    plot_goals_along_line,
    plot_outcome_shares,
    plot_save_rate_by_angle,
    plot_side_bias_by_phase,
)
from penaltyzoo.analysis.kickers import kicker_table
from penaltyzoo.analysis.rates import (
    angle_table,
    band_table,
    outcome_table,
    save_table,
    side_table,
)
from penaltyzoo.analysis.report_kit import (
    Block,
    bullets,
    heading,
    image,
    paragraph,
    present,
    render_html,
    render_markdown,
    table,
)
from penaltyzoo.analysis.side_test import TEST_NAMES, side_bias
from penaltyzoo.analysis.verdicts import verdict_text

DEFAULT_GOAL_WIDTH = 14.02  # m, RoboCup 2D goal width, used when a run's summary lacks one
EVAL_PHASE = "eval"         # the records' phase of a training run's greedy evaluation

# The glossary (docs/conventions.md, analysis.numbers.VOCABULARY) names each rate once: the
# tables' save_rate is the save rate on target, their overall_save_rate the save rate over all
# trials (the league's payoff), shown as save_rate_all_trials, and a summary's
# evaluation.save_rate (a key older than the glossary) as what it is, the catch rate.
SHOWN_AS = {f"overall_save_rate{x}": f"save_rate_all_trials{x}" for x in ("", "_low", "_high")}
SUMMARY_KEYS_SHOWN_AS = {"evaluation.save_rate": "evaluation.save_rate (catch rate)",
                         "evaluation.save_rate_ci95": "evaluation.save_rate_ci95 (catch rate)"}


@dataclass
class RunData:
    """One run to report: its name, its trial records and its summary (if it wrote one)."""

    name: str
    records: pd.DataFrame
    summary: dict | None = None


# --------------------------------------------------------------------------- the report


def goal_width_of(summary: Mapping | None) -> float:
    """Goal width from ``summary["preset"]["goal_width"]``, else the RoboCup 14.02 m."""
    preset = (summary or {}).get("preset")
    if isinstance(preset, Mapping):
        width = preset.get("goal_width")
        if isinstance(width, int | float) and width > 0:
            return float(width)
    return DEFAULT_GOAL_WIDTH


def _validate(runs: Sequence[RunData]) -> None:
    if not runs:
        raise ValueError("no runs given: nothing to report")
    names = [r.name for r in runs]
    if len(set(names)) != len(names):
        raise ValueError(f"run names must be unique, got {names}")
    for r in runs:
        if r.records is None or len(r.records) == 0:
            raise ValueError(f"run {r.name!r} has no trial records: nothing to report "
                             f"(did it finish any trial?)")


def headline_trials(df: pd.DataFrame) -> tuple[pd.DataFrame, str]:
    """The trials a run's headline (its side bias, the comparison of runs) is measured on, and
    what they are: the greedy evaluation's when the run has one, since training trials mix
    the keeper's early, exploring selves with its last; otherwise every trial."""
    if "phase" in df.columns:
        ev = df[df["phase"] == EVAL_PHASE]
        if len(ev):
            return ev, f"the greedy evaluation's {len(ev)} trials"
    return df, f"all {len(df)} trials (the run has no evaluation trials)"


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, str | int | float | bool)


def _shown(key: str, value: Any) -> str:
    """A summary's value as the reports write numbers: a rate in %, any other float in fixed
    notation (never 0.9666666666666667 or 1.2e+03)."""
    if isinstance(value, bool) or not isinstance(value, float):
        return str(value)
    return numbers.rate(value) if "rate" in key else numbers.decimal(value)


def _flatten(summary: Mapping, prefix: str = "") -> list[tuple[str, str]]:
    """Scalar entries of a nested summary as ``("a.b", "value")``; lists of scalars joined."""
    rows: list[tuple[str, str]] = []
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            rows += _flatten(value, f"{name}.")
        elif _scalar(value):
            rows.append((name, _shown(name, value)))
        elif isinstance(value, list | tuple) and all(_scalar(v) for v in value):
            rows.append((name, ", ".join(_shown(name, v) for v in value)))
    return rows


def _summary_blocks(summary: Mapping) -> list[Block]:
    """The summary's scalars in one table, then each top-level list of records as a table."""
    rows = [(SUMMARY_KEYS_SHOWN_AS.get(k, k), v) for k, v in _flatten(summary)]
    blocks = [heading(3, "Summary (summary.json)"),
              table(pd.DataFrame(rows, columns=["key", "value"]))]
    for key, value in summary.items():
        if isinstance(value, list) and value and all(isinstance(v, Mapping) for v in value):
            rows = [{k: (v if _scalar(v) else str(v)) for k, v in item.items()} for item in value]
            blocks += [paragraph(f"`{key}`:"), table(present(pd.DataFrame(rows)))]
    return blocks


def _phases(df: pd.DataFrame) -> list:
    return list(pd.unique(df["phase"])) if "phase" in df.columns else []


def _outcomes_wide(df: pd.DataFrame) -> pd.DataFrame:
    t = outcome_table(df)
    return present(t[["outcome", "count", "share"]])


_KICKER_COLUMNS = [
    "shots", "share_left", "share_centre", "share_right", "share_none", "angle_mean",
    "angle_sd", "miss_rate", "wide_rate", "post_rate",
    *(f"score_rate_{s}{x}" for s in ("left", "centre", "right") for x in ("", "_low", "_high")),
    "bias", "bias_low", "bias_high", "p_value", "p_adjusted", "verdict",
]
_DROP = ["band_low", "band_high", "band_mid", "angle_bin_low", "angle_bin_high", "angle_bin_mid"]


def _kicker_tables(shown: pd.DataFrame) -> list[Block]:
    """The kickers' table in two, where they shot and how they scored (goal rate: goals over
    shots on target, the glossary's word), so each fits a page."""
    scored = [c for c in shown.columns if c.startswith(("goal_rate", "bias", "p_", "verdict"))]
    where = [c for c in shown.columns if c not in scored]
    return [table(shown[where]), table(shown[["kicker", *scored]])]


def _run_blocks(run: RunData, df: pd.DataFrame, bias_row: pd.Series, opts: dict,
                multi: bool) -> tuple[list[Block], pd.DataFrame | None]:
    """The section of one run, and its per-phase side-bias table when it has phases."""
    ci = opts["ci"]
    blocks = [heading(2, f"Run `{run.name}`"), paragraph(f"{numbers.count(len(df))} trials.")]
    adjusted = " (p Holm-adjusted across the runs)" if multi else ""
    what = headline_trials(df)[1]
    blocks += [heading(3, "Side bias"), paragraph(f"**{verdict_text(bias_row)}**{adjusted}"),
               paragraph(f"Measured on {what}; the tables below count every trial.")]
    phase_bias = None
    if len(_phases(df)) > 1:
        phase_bias = side_bias(df, by="phase", alpha=opts["alpha"], test=opts["test"],
                               centre_half_width=opts["chw"])
        blocks.append(paragraph("Per phase (p Holm-adjusted across the phases of this run):"))
        blocks.append(bullets((
            f"`{row['phase']}`: {verdict_text(row)}" for _, row in phase_bias.iterrows())))
        blocks.append(table(present(phase_bias, ci)))
    blocks += [
        heading(3, "Outcomes"), table(_outcomes_wide(df)),
        heading(3, "Save rate by side"),
        table(present(side_table(df, centre_half_width=opts["chw"]).rename(columns=SHOWN_AS))),
        heading(3, f"Save rate by band of the goal line ({opts['band']:g} m)"),
        table(present(band_table(df, opts["band"]).drop(columns=_DROP, errors="ignore")
                      .rename(columns=SHOWN_AS))),
        heading(3, "Kickers"),
        *_kicker_tables(present(kicker_table(df, alpha=opts["alpha"], test=opts["test"],
                                             centre_half_width=opts["chw"])
                                [["kicker", *_KICKER_COLUMNS]]
                                .rename(columns=lambda c: c.replace("score_rate", "goal_rate")),
                                ci)),
    ]
    if run.summary:                 # the saved summary's every number, after the tables
        blocks += _summary_blocks(run.summary)
    if phase_bias is not None:
        phase_bias = phase_bias.assign(run=run.name)
    return blocks, phase_bias


def _comparison(all_df: pd.DataFrame, bias: pd.DataFrame, ci: str) -> pd.DataFrame:
    rates = save_table(all_df, by="run")
    cols = ["run", "shots", "on_target", "save_rate", "save_rate_low", "save_rate_high",
            "overall_save_rate", "overall_save_rate_low", "overall_save_rate_high"]
    merged = rates[cols].merge(
        bias[["run", "n", "bias", "bias_low", "bias_high", "p_value", "p_adjusted", "verdict"]],
        on="run", how="left")
    return present(merged.rename(columns=SHOWN_AS), ci)


def _figures(frames: dict[str, pd.DataFrame], runs: Sequence[RunData],
             phase_bias: list[pd.DataFrame], out_dir: Path, opts: dict
             ) -> list[tuple[str, Path, str]]:
    all_df = pd.concat(frames.values(), ignore_index=True)
    heads = {name: headline_trials(df) for name, df in frames.items()}
    goals = {name: df.loc[df["outcome"] == "goal", "crossing_y"].to_numpy(dtype=float)
             for name, (df, _) in heads.items()}
    widths = {r.name: goal_width_of(r.summary) for r in runs}
    figs = [
        ("goals_along_line",
         plot_goals_along_line(goals, widths, out_dir / "goals_along_line.png",
                               pooled={name: what for name, (_, what) in heads.items()}),
         "Goals conceded along the goal line, on each run's headline trials (its greedy "
         "evaluation's where it has one; seen from the kicker; black lines: posts)"),
        ("save_rate_by_angle",
         plot_save_rate_by_angle(angle_table(all_df, opts["angle"], by="run"),
                                 out_dir / "save_rate_by_angle.png"),
         f"Save rate on target by shot angle over every trial of each run, training and "
         f"evaluation pooled ({opts['angle']:g} deg bins, 95% Wilson intervals)"),
    ]
    if phase_bias:
        path = plot_side_bias_by_phase(pd.concat(phase_bias, ignore_index=True),
                                       out_dir / "side_bias_by_phase.png")
        figs.append(("side_bias_by_phase", path,
                     f"Side bias per phase: save rate left - right in points, with Newcombe "
                     f"intervals ({opts['ci']})"))
    figs.append(("outcome_shares",
                 plot_outcome_shares(outcome_table(all_df, by="run"),
                                     out_dir / "outcome_shares.png"),
                 "Outcome shares per run, over every trial (training and evaluation pooled)"))
    return figs


ANSWER_RUNS = 8     # runs named in the answer; the comparison table holds them all


def _answer(heads: pd.DataFrame, bias: pd.DataFrame, what: Mapping[str, str]) -> list[Block]:
    """The report's answer, first and in at most ten lines: each run's save rate and side
    verdict on its headline trials."""
    rates = save_table(heads, by="run").set_index("run")
    lines = []
    for name in list(what)[:ANSWER_RUNS]:
        r, row = rates.loc[name], bias[bias["run"] == name].iloc[0]
        saved = numbers.rate_interval(r["save_rate"], r["save_rate_low"], r["save_rate_high"])
        lines.append(f"`{name}`: save rate **{saved}** on {numbers.count(r['on_target'])} "
                     f"shots on target of {what[name]}; {verdict_text(row)}")
    if len(what) > ANSWER_RUNS:
        lines.append(f"... and {len(what) - ANSWER_RUNS} more runs: the comparison below")
    return [bullets(lines)]


def _opening(runs: Sequence[RunData], title: str, header_lines: list[str] | None,
             test: str, alpha: float) -> list[Block]:
    """The title, the provenance list and the paragraph that says how to read the numbers."""
    header = [f"Command: `{shlex.join(sys.argv)}`"] if header_lines is None else header_lines
    # Lines may come already bulleted (provenance.header_lines); the list adds its own bullet.
    header = [line[2:] if line.startswith(("- ", "* ")) else line for line in header]
    return [heading(1, title), bullets((
        *header, "Runs: " + ", ".join(f"`{r.name}`" for r in runs))), paragraph(
        "Sides are named from the keeper's point of view (+y = the keeper's left). The save "
        "rate on target (the tables' `save_rate`) is the share of shots on target (not wide, "
        "not off the post) that were not goals, so a kicker's misses do not flatter the "
        "keeper; the save rate over all trials (`save_rate_all_trials`, the league's payoff) "
        "counts every trial that was not a goal, misses included, and the goal rate is 100% "
        "minus it; the catch rate (a summary's "
        "`evaluation.save_rate`) the trials in which the keeper caught the ball. Side bias = "
        f"save rate left - right, tested with {TEST_NAMES[test]} at alpha = {alpha:g}; a weak "
        "side is named only when the (Holm-adjusted) p-value is below alpha. A run's side "
        "bias is measured on its greedy evaluation's trials when it has them.")]


def write_report(
    runs: list[RunData],
    out_dir: Path,
    title: str,
    header_lines: list[str] | None = None,
    alpha: float = 0.05,
    test: str = "fisher",
    band_width: float = 1.0,
    angle_bin_deg: float = 5.0,
    centre_half_width: float | None = None,
) -> dict[str, Path]:
    """Write ``report.md``, ``report.html`` and the PNG figures into ``out_dir``.

    ``header_lines`` go under the title (the command, commit, seeds...); by default the
    command line of this process.  Side-bias tests use ``test`` at level ``alpha``; with
    several runs their p-values are Holm-adjusted across the runs, and a run's phases across
    its phases.  ``centre_half_width`` recomputes sides from ``crossing_y``.  Raises
    ``ValueError`` when there is no run or a run has no records.  Returns the written paths:
    ``"markdown"``, ``"html"`` and one entry per figure (``"goals_along_line"``,
    ``"save_rate_by_angle"``, ``"side_bias_by_phase"`` when a run has several phases,
    ``"outcome_shares"``).
    """
    _validate(runs)
    out_dir = Path(out_dir)
    out_dir.mkdir(parents=True, exist_ok=True)
    opts = {"alpha": alpha, "test": test, "band": band_width, "angle": angle_bin_deg,
            "chw": centre_half_width, "ci": f"{100 * (1 - alpha):g}% CI"}
    frames = {r.name: r.records.assign(run=r.name) for r in runs}
    heads = pd.concat([headline_trials(df)[0] for df in frames.values()], ignore_index=True)
    bias = side_bias(heads, by="run", alpha=alpha, test=test,
                     centre_half_width=centre_half_width)
    opening = _opening(runs, title, header_lines, test, alpha)
    what = {name: headline_trials(df)[1] for name, df in frames.items()}
    blocks = [opening[0], *_answer(heads, bias, what), *opening[1:]]
    multi = len(runs) > 1
    if multi:
        blocks += [heading(2, "Comparison of runs"),
                   paragraph("p-values Holm-adjusted across the runs."),
                   paragraph("Each run on its evaluation's trials where it has them."),
                   table(_comparison(heads, bias, opts["ci"]))]
    sections, phase_bias = [], []
    for r in runs:
        row = bias[bias["run"] == r.name].iloc[0]
        run_blocks, pb = _run_blocks(r, frames[r.name], row, opts, multi)
        sections += run_blocks
        if pb is not None:
            phase_bias.append(pb)
    figures = _figures(frames, runs, phase_bias, out_dir, opts)
    blocks.append(heading(2, "Figures"))
    blocks += [image(path.name, caption) for _, path, caption in figures]
    blocks += sections
    md, page = out_dir / "report.md", out_dir / "report.html"
    md.write_text(render_markdown(blocks), encoding="utf-8")
    page.write_text(render_html(blocks, title), encoding="utf-8")
    return {"markdown": md, "html": page, **{key: path for key, path, _ in figures}}
