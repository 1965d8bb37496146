"""Reports from trial records: ``report.md``, a self-contained ``report.html`` and PNG figures.

The content is built once as a list of blocks (headings, paragraphs, tables, images) and then
rendered twice, to Markdown and to HTML, so the two files always say the same thing.  Tables
come from :mod:`penaltyzoo.analysis.tables`; figures are drawn with matplotlib on the Agg backend,
imported only when a figure is drawn.
"""

from __future__ import annotations

import html
import math
import re
import shlex
import sys
from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis import tables as analysis
from penaltyzoo.analysis.gametheory import Payoff
from penaltyzoo.analysis.tables import OUTCOMES, side_bias, verdict_text

DEFAULT_GOAL_WIDTH = 14.02  # m, RoboCup 2D goal width, used when a run's summary lacks one


@dataclass
class RunData:
    """One run to report: its name, its trial records and its summary (if it wrote one)."""

    name: str
    records: pd.DataFrame
    summary: dict | None = None


# --------------------------------------------------------------------------- content blocks


@dataclass(frozen=True)
class _Block:
    kind: str  # h1 | h2 | h3 | p | list | table | img
    text: str = ""
    items: tuple[str, ...] = ()
    table: pd.DataFrame | None = None


def _h(level: int, text: str) -> _Block:
    return _Block(f"h{level}", text)


def _p(text: str) -> _Block:
    return _Block("p", text)


def _table(df: pd.DataFrame) -> _Block:
    return _Block("table", table=df)


def _img(filename: str, caption: str) -> _Block:
    return _Block("img", text=caption, items=(filename,))


def _md_cell(value: Any) -> str:
    return "" if _missing(value) else str(value).replace("|", "\\|").replace("\n", " ")


def _md_table(df: pd.DataFrame) -> str:
    if df.empty:
        return "_(no rows)_"
    head = "| " + " | ".join(_md_cell(c) for c in df.columns) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    rows = ["| " + " | ".join(_md_cell(v) for v in row) + " |" for row in df.itertuples(False)]
    return "\n".join([head, rule, *rows])


def render_markdown(blocks: Sequence[_Block]) -> str:
    """Markdown text of the blocks."""
    out = []
    for b in blocks:
        if b.kind.startswith("h"):
            out.append("#" * int(b.kind[1]) + " " + b.text)
        elif b.kind == "p":
            out.append(b.text)
        elif b.kind == "list":
            out.append("\n".join(f"- {item}" for item in b.items))
        elif b.kind == "table":
            out.append(_md_table(b.table))
        elif b.kind == "img":
            out.append(f"![{b.text}]({b.items[0]})\n\n_{b.text}_")
    return "\n\n".join(out) + "\n"


def _inline_html(text: str) -> str:
    # The only inline Markdown the report writes: `code` and **bold**.
    escaped = html.escape(text, quote=False)
    escaped = re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", escaped)


_CSS = """body{font-family:sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;color:#222}
table{border-collapse:collapse;margin:0.5rem 0 1.5rem;font-size:0.85rem}
th,td{border:1px solid #ccc;padding:0.2rem 0.5rem;text-align:right}
th{background:#f2f2f2}figure{margin:1rem 0}img{max-width:100%}
figcaption{font-style:italic;font-size:0.9rem}code{background:#f4f4f4;padding:0 0.2rem}"""


def render_html(blocks: Sequence[_Block], title: str) -> str:
    """Self-contained HTML of the blocks (inline CSS; images are files beside the page)."""
    body = []
    for b in blocks:
        if b.kind.startswith("h"):
            body.append(f"<{b.kind}>{_inline_html(b.text)}</{b.kind}>")
        elif b.kind == "p":
            body.append(f"<p>{_inline_html(b.text)}</p>")
        elif b.kind == "list":
            items = "".join(f"<li>{_inline_html(i)}</li>" for i in b.items)
            body.append(f"<ul>{items}</ul>")
        elif b.kind == "table":
            if b.table.empty:
                body.append("<p><em>(no rows)</em></p>")
            else:
                body.append(b.table.to_html(index=False, border=0, na_rep="", escape=True))
        elif b.kind == "img":
            src, cap = html.escape(b.items[0]), html.escape(b.text)
            body.append(f'<figure><img src="{src}" alt="{cap}">'
                        f"<figcaption>{cap}</figcaption></figure>")
    return (
        "<!DOCTYPE html>\n<html lang=\"en\">\n<head>\n<meta charset=\"utf-8\">\n"
        f"<title>{html.escape(title)}</title>\n<style>\n{_CSS}\n</style>\n</head>\n<body>\n"
        + "\n".join(body)
        + "\n</body>\n</html>\n"
    )


# --------------------------------------------------------------------------- formatting


def _missing(value: Any) -> bool:
    if value is None or value is pd.NA:
        return True
    return isinstance(value, float) and math.isnan(value)


def _pct(x: float) -> str:
    return "" if _missing(x) else f"{100 * x:.1f}%"


def _interval(x: float, low: float, high: float, unit: str) -> str:
    if _missing(x):
        return ""
    scale = 100.0
    return f"{scale * x:.1f}{unit} [{scale * low:.1f}, {scale * high:.1f}]"


def _p_format(p: float) -> str:
    if _missing(p):
        return ""
    return "<0.0001" if p < 1e-4 else f"{p:.2g}"


def present(df: pd.DataFrame, ci: str = "95% CI") -> pd.DataFrame:
    """A table formatted for reading: each ``x``/``x_low``/``x_high`` triple becomes one
    ``x [ci]`` column ("81.2% [77.0, 85.0]"; ``bias`` in percentage points), shares and rates
    become percentages, p-values get two significant digits."""
    out = pd.DataFrame(index=df.index)
    skip: set[str] = set()
    for c in df.columns:
        if c in skip:
            continue
        low, high = f"{c}_low", f"{c}_high"
        if low in df.columns and high in df.columns and c not in ("band", "angle_bin"):
            unit = " pp" if c == "bias" else "%"
            out[f"{c} [{ci}]"] = [_interval(x, lo, hi, unit)
                                  for x, lo, hi in zip(df[c], df[low], df[high], strict=True)]
            skip |= {low, high}
        elif c in ("p_value", "p_adjusted"):
            out[c] = [_p_format(p) for p in df[c]]
        elif c.startswith("share") or c.endswith("_rate") or c == "share":
            out[c] = [_pct(x) for x in df[c]]
        elif pd.api.types.is_float_dtype(df[c]):
            out[c] = ["" if _missing(x) else f"{x:.3g}" for x in df[c]]
        else:
            out[c] = ["" if _missing(x) else str(x) for x in df[c]]
    return out.reset_index(drop=True)


# --------------------------------------------------------------------------- figures


def _pyplot():
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    return plt


def _save(fig: Any, path: Path) -> Path:
    fig.tight_layout()
    fig.savefig(path, dpi=110, bbox_inches="tight")  # keeps outside legends in the picture
    _pyplot().close(fig)
    return path


def plot_goals_along_line(
    goals: Mapping[str, np.ndarray], goal_widths: Mapping[str, float], path: Path,
    bin_width: float = 0.5,
) -> Path:
    """Histogram of where goals crossed the goal line, one panel per run, posts marked.

    Drawn as the kicker sees the goal: +y (the keeper's left) to the right.
    """
    plt = _pyplot()
    names = list(goals)
    fig, axes = plt.subplots(len(names), 1, figsize=(7, 1.2 + 1.8 * len(names)), sharex=True,
                             squeeze=False)
    reach = max(w / 2.0 for w in goal_widths.values()) + 1.0
    for ax, name in zip(axes[:, 0], names, strict=True):
        y = np.asarray(goals[name], dtype=float)
        y = y[~np.isnan(y)]
        lim = max(reach, float(np.abs(y).max()) + bin_width if y.size else 0.0)
        k = math.ceil(lim / bin_width)
        ax.hist(y, bins=np.arange(-k, k + 1) * bin_width, color="tab:red", alpha=0.8)
        half = goal_widths[name] / 2.0
        for post in (-half, half):
            ax.axvline(post, color="black", linewidth=2)
        ax.set_ylabel("goals")
        ax.set_title(f"{name}: {y.size} goals", fontsize=10)
        if not y.size:
            ax.text(0.5, 0.5, "no goals", transform=ax.transAxes, ha="center", va="center")
    ax = axes[-1, 0]
    ax.set_xlabel("crossing point y (m)   [keeper's right  <-  0  ->  keeper's left]")
    return _save(fig, path)


def plot_save_rate_by_angle(table: pd.DataFrame, path: Path) -> Path:
    """Save rate on target per shot-angle bin, with Wilson intervals, one series per run.

    ``table`` is :func:`penaltyzoo.analysis.tables.angle_table` grouped by ``run``.
    """
    plt = _pyplot()
    fig, ax = plt.subplots(figsize=(7, 4))
    runs = list(dict.fromkeys(table["run"]))
    widths = (table["angle_bin_high"] - table["angle_bin_low"]).dropna()
    step = float(widths.iloc[0]) if len(widths) else 1.0
    for i, name in enumerate(runs):
        t = table[(table["run"] == name) & table["save_rate"].notna()]
        # Small horizontal offsets keep several runs' error bars apart.
        x = t["angle_bin_mid"] + (i - (len(runs) - 1) / 2) * step * 0.12
        err = [t["save_rate"] - t["save_rate_low"], t["save_rate_high"] - t["save_rate"]]
        ax.errorbar(x, t["save_rate"], yerr=err, fmt="o-", capsize=3, label=name)
    ax.set_ylim(-0.02, 1.02)
    ax.set_xlabel("aimed shot angle (deg, + = toward the keeper's left)")
    ax.set_ylabel("save rate on target")
    if runs:
        ax.legend(fontsize=8)
    return _save(fig, path)


def plot_side_bias_by_phase(table: pd.DataFrame, path: Path) -> Path:
    """Bias index (save rate left - right) per phase with its Newcombe interval, per run.

    ``table`` is :func:`penaltyzoo.analysis.tables.side_bias` grouped by ``run`` and ``phase``;
    phases are placed in order of first appearance.
    """
    plt = _pyplot()
    phases = list(dict.fromkeys(table["phase"]))
    where = {p: i for i, p in enumerate(phases)}
    runs = list(dict.fromkeys(table["run"]))
    fig, ax = plt.subplots(figsize=(max(6, 0.8 * len(phases) + 3), 4))
    ax.axhline(0.0, color="grey", linewidth=1)
    for i, name in enumerate(runs):
        t = table[(table["run"] == name) & table["bias"].notna()]
        x = np.array([where[p] for p in t["phase"]]) + (i - (len(runs) - 1) / 2) * 0.1
        err = [t["bias"] - t["bias_low"], t["bias_high"] - t["bias"]]
        ax.errorbar(x, t["bias"], yerr=err, fmt="o-", capsize=3, label=name)
    ax.set_xticks(range(len(phases)), [str(p) for p in phases], rotation=30, ha="right")
    ax.set_ylim(-1.02, 1.02)
    ax.set_xlabel("phase")
    ax.set_ylabel("save rate left - right\n(< 0: weaker on the left)")
    ax.legend(fontsize=8)
    return _save(fig, path)


def plot_outcome_shares(table: pd.DataFrame, path: Path) -> Path:
    """Stacked bars of outcome shares per run (``analysis.outcome_table`` by ``run``)."""
    plt = _pyplot()
    runs = list(dict.fromkeys(table["run"]))
    fig, ax = plt.subplots(figsize=(7, 1.5 + 0.5 * len(runs)))
    left = np.zeros(len(runs))
    colours = plt.get_cmap("tab10")
    for k, outcome in enumerate(OUTCOMES):
        t = table[table["outcome"] == outcome].set_index("run").reindex(runs)
        share = t["share"].fillna(0.0).to_numpy()
        ax.barh(runs, share, left=left, color=colours(k), label=outcome)
        left += share
    ax.set_xlim(0, 1)
    ax.invert_yaxis()
    ax.set_xlabel("share of shots")
    ax.legend(fontsize=8, loc="upper left", bbox_to_anchor=(1.01, 1.0))
    return _save(fig, path)


def payoff_heatmap(payoff: Payoff | pd.DataFrame, path: Path, title: str | None = None) -> Path:
    """Heat map of a league's keeper save rates, each cell annotated (with its shots)."""
    plt = _pyplot()
    rate = payoff.rate if isinstance(payoff, Payoff) else payoff
    counts = payoff.n if isinstance(payoff, Payoff) else None
    a = rate.to_numpy(dtype=float)
    fig, ax = plt.subplots(figsize=(1.5 + 1.1 * a.shape[1], 1.2 + 0.7 * a.shape[0]))
    image = ax.imshow(np.ma.masked_invalid(a), vmin=0.0, vmax=1.0, cmap="RdYlGn", aspect="auto")
    for i in range(a.shape[0]):
        for j in range(a.shape[1]):
            text = "-" if math.isnan(a[i, j]) else f"{a[i, j]:.2f}"
            if counts is not None:
                text += f"\nn={int(counts.iat[i, j])}"
            ax.text(j, i, text, ha="center", va="center", fontsize=8)
    ax.set_xticks(range(a.shape[1]), [str(c) for c in rate.columns], rotation=30, ha="right")
    ax.set_yticks(range(a.shape[0]), [str(r) for r in rate.index])
    ax.set_xlabel(str(rate.columns.name or "kicker"))
    ax.set_ylabel(str(rate.index.name or "keeper"))
    fig.colorbar(image, ax=ax, label="keeper save rate")
    if title:
        ax.set_title(title)
    return _save(fig, Path(path))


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


def _scalar(value: Any) -> bool:
    return value is None or isinstance(value, str | int | float | bool)


def _flatten(summary: Mapping, prefix: str = "") -> list[tuple[str, str]]:
    """Scalar entries of a nested summary as ``("a.b", "value")``; lists of scalars joined."""
    rows: list[tuple[str, str]] = []
    for key, value in summary.items():
        name = f"{prefix}{key}"
        if isinstance(value, Mapping):
            rows += _flatten(value, f"{name}.")
        elif _scalar(value):
            rows.append((name, str(value)))
        elif isinstance(value, list | tuple) and all(_scalar(v) for v in value):
            rows.append((name, ", ".join(map(str, value))))
    return rows


def _summary_blocks(summary: Mapping) -> list[_Block]:
    """The summary's scalars in one table, then each top-level list of records as a table."""
    blocks = [_h(3, "Summary"),
              _table(pd.DataFrame(_flatten(summary), columns=["key", "value"]))]
    for key, value in summary.items():
        if isinstance(value, list) and value and all(isinstance(v, Mapping) for v in value):
            rows = [{k: (v if _scalar(v) else str(v)) for k, v in item.items()} for item in value]
            blocks += [_p(f"`{key}`:"), _table(present(pd.DataFrame(rows)))]
    return blocks


def _phases(df: pd.DataFrame) -> list:
    return list(pd.unique(df["phase"])) if "phase" in df.columns else []


def _outcomes_wide(df: pd.DataFrame) -> pd.DataFrame:
    t = analysis.outcome_table(df)
    return present(t[["outcome", "count", "share"]])


_KICKER_COLUMNS = [
    "shots", "share_left", "share_centre", "share_right", "share_none", "angle_mean",
    "angle_sd", "miss_rate", "wide_rate", "post_rate",
    *(f"score_rate_{s}{x}" for s in ("left", "centre", "right") for x in ("", "_low", "_high")),
    "bias", "bias_low", "bias_high", "p_value", "p_adjusted", "verdict",
]
_DROP = ["band_low", "band_high", "band_mid", "angle_bin_low", "angle_bin_high", "angle_bin_mid"]


def _run_blocks(run: RunData, df: pd.DataFrame, bias_row: pd.Series, opts: dict,
                multi: bool) -> tuple[list[_Block], pd.DataFrame | None]:
    """The section of one run, and its per-phase side-bias table when it has phases."""
    ci = opts["ci"]
    blocks = [_h(2, f"Run `{run.name}`"), _p(f"{len(df)} trials.")]
    if run.summary:
        blocks += _summary_blocks(run.summary)
    adjusted = " (p Holm-adjusted across the runs)" if multi else ""
    blocks += [_h(3, "Side bias"), _p(f"**{verdict_text(bias_row)}**{adjusted}")]
    phase_bias = None
    if len(_phases(df)) > 1:
        phase_bias = side_bias(df, by="phase", alpha=opts["alpha"], test=opts["test"],
                               centre_half_width=opts["chw"])
        blocks.append(_p("Per phase (p Holm-adjusted across the phases of this run):"))
        blocks.append(_Block("list", items=tuple(
            f"`{row['phase']}`: {verdict_text(row)}" for _, row in phase_bias.iterrows())))
        blocks.append(_table(present(phase_bias, ci)))
    blocks += [
        _h(3, "Outcomes"), _table(_outcomes_wide(df)),
        _h(3, "Save rate by side"),
        _table(present(analysis.side_table(df, centre_half_width=opts["chw"]))),
        _h(3, f"Save rate by band of the goal line ({opts['band']:g} m)"),
        _table(present(analysis.band_table(df, opts["band"]).drop(columns=_DROP,
                                                                  errors="ignore"))),
        _h(3, "Kickers"),
        _table(present(analysis.kicker_table(df, alpha=opts["alpha"], test=opts["test"],
                                             centre_half_width=opts["chw"])
                       [["kicker", *_KICKER_COLUMNS]], ci)),
    ]
    if phase_bias is not None:
        phase_bias = phase_bias.assign(run=run.name)
    return blocks, phase_bias


def _comparison(all_df: pd.DataFrame, bias: pd.DataFrame, ci: str) -> pd.DataFrame:
    rates = analysis.save_table(all_df, by="run")
    cols = ["run", "shots", "on_target", "save_rate", "save_rate_low", "save_rate_high",
            "overall_save_rate", "overall_save_rate_low", "overall_save_rate_high"]
    merged = rates[cols].merge(
        bias[["run", "n", "bias", "bias_low", "bias_high", "p_value", "p_adjusted", "verdict"]],
        on="run", how="left")
    return present(merged, ci)


def _figures(frames: dict[str, pd.DataFrame], runs: Sequence[RunData],
             phase_bias: list[pd.DataFrame], out_dir: Path, opts: dict
             ) -> list[tuple[str, Path, str]]:
    all_df = pd.concat(frames.values(), ignore_index=True)
    goals = {name: df.loc[df["outcome"] == "goal", "crossing_y"].to_numpy(dtype=float)
             for name, df in frames.items()}
    widths = {r.name: goal_width_of(r.summary) for r in runs}
    figs = [
        ("goals_along_line", plot_goals_along_line(goals, widths, out_dir / "goals_along_line.png"),
         "Goals conceded along the goal line (seen from the kicker; black lines: posts)"),
        ("save_rate_by_angle",
         plot_save_rate_by_angle(analysis.angle_table(all_df, opts["angle"], by="run"),
                                 out_dir / "save_rate_by_angle.png"),
         f"Save rate on target by shot angle ({opts['angle']:g} deg bins, 95% Wilson intervals)"),
    ]
    if phase_bias:
        path = plot_side_bias_by_phase(pd.concat(phase_bias, ignore_index=True),
                                       out_dir / "side_bias_by_phase.png")
        figs.append(("side_bias_by_phase", path,
                     f"Side bias per phase: save rate left - right with Newcombe intervals "
                     f"({opts['ci']})"))
    figs.append(("outcome_shares",
                 plot_outcome_shares(analysis.outcome_table(all_df, by="run"),
                                     out_dir / "outcome_shares.png"),
                 "Outcome shares per run"))
    return figs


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
    all_df = pd.concat(frames.values(), ignore_index=True)
    bias = side_bias(all_df, by="run", alpha=alpha, test=test,
                     centre_half_width=centre_half_width)
    header = [f"Command: `{shlex.join(sys.argv)}`"] if header_lines is None else header_lines
    # Lines may come already bulleted (provenance.header_lines); the list adds its own bullet.
    header = [line[2:] if line.startswith(("- ", "* ")) else line for line in header]
    blocks = [_h(1, title), _Block("list", items=(
        *header, "Runs: " + ", ".join(f"`{r.name}`" for r in runs)))]
    blocks.append(_p(
        "Sides are named from the keeper's point of view (+y = the keeper's left). The save "
        "rate on target counts only shots on target (not wide, not off the post), so a "
        "kicker's misses do not flatter the keeper; the overall save rate counts every "
        f"non-goal. Side bias = save rate left - right, tested with "
        f"{analysis.TEST_NAMES[test]} at alpha = {alpha:g}; a weak side is named only when the "
        "(Holm-adjusted) p-value is below alpha."))
    multi = len(runs) > 1
    if multi:
        blocks += [_h(2, "Comparison of runs"),
                   _p("p-values Holm-adjusted across the runs."),
                   _table(_comparison(all_df, bias, opts["ci"]))]
    sections, phase_bias = [], []
    for r in runs:
        row = bias[bias["run"] == r.name].iloc[0]
        run_blocks, pb = _run_blocks(r, frames[r.name], row, opts, multi)
        sections += run_blocks
        if pb is not None:
            phase_bias.append(pb)
    figures = _figures(frames, runs, phase_bias, out_dir, opts)
    blocks.append(_h(2, "Figures"))
    blocks += [_img(path.name, caption) for _, path, caption in figures]
    blocks += sections
    md, page = out_dir / "report.md", out_dir / "report.html"
    md.write_text(render_markdown(blocks), encoding="utf-8")
    page.write_text(render_html(blocks, title), encoding="utf-8")
    return {"markdown": md, "html": page, **{key: path for key, path, _ in figures}}
