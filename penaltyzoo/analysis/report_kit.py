"""The report kit: what every report of the package is made of.

A report is built once as a list of :class:`Block` (headings, paragraphs, lists, tables,
images) and rendered twice, to Markdown and to self-contained HTML, so the two files always
say the same thing.  The numbers are written by :mod:`penaltyzoo.analysis.numbers`, one
formatter a kind of number (rates in %, differences in points, intervals as ``[a, b]``,
ratings as integers), with one marker for a missing value, :data:`MISSING` (a dash: it reads
the same in a table cell and in a sentence); :func:`present` applies them to a table.
"""

from __future__ import annotations

import html
import re
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.numbers import MISSING, missing


@dataclass(frozen=True)
class Block:
    """One piece of a report."""

    kind: str  # h1 | h2 | h3 | p | list | table | img
    text: str = ""
    items: tuple[str, ...] = ()
    table: pd.DataFrame | None = None


def heading(level: int, text: str) -> Block:
    return Block(f"h{level}", text)


def paragraph(text: str) -> Block:
    return Block("p", text)


def table(df: pd.DataFrame) -> Block:
    return Block("table", table=df)


def bullets(items: Sequence[str]) -> Block:
    return Block("list", items=tuple(items))


def image(filename: str, caption: str) -> Block:
    return Block("img", text=caption, items=(filename,))


def _md_cell(value: Any) -> str:
    return MISSING if missing(value) else str(value).replace("|", "\\|").replace("\n", " ")


def markdown_table(df: pd.DataFrame) -> str:
    """A DataFrame as a Markdown table (cells as ``str``, missing values as :data:`MISSING`)."""
    if df.empty:
        return "_(no rows)_"
    head = "| " + " | ".join(_md_cell(c) for c in df.columns) + " |"
    rule = "|" + "|".join("---" for _ in df.columns) + "|"
    rows = ["| " + " | ".join(_md_cell(v) for v in row) + " |" for row in df.itertuples(False)]
    return "\n".join([head, rule, *rows])


def render_markdown(blocks: Sequence[Block]) -> str:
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
            out.append(markdown_table(b.table))
        elif b.kind == "img":
            out.append(f"![{b.text}]({b.items[0]})\n\n_{b.text}_")
    return "\n\n".join(out) + "\n"


def _inline_html(text: str) -> str:
    # The only inline Markdown the report writes: `code` and **bold**.
    escaped = html.escape(text, quote=False)
    escaped = re.sub(r"`([^`]+)`", r"<code>\1</code>", escaped)
    return re.sub(r"\*\*([^*]+)\*\*", r"<strong>\1</strong>", escaped)


# Tables fit the page's width: cells wrap (a column name at its underscores, anywhere if it
# must), so a table of twenty columns narrows instead of running off the page (the screenshot
# test of tests/test_report_page.py measures it in a browser).
_CSS = """body{font-family:sans-serif;max-width:72rem;margin:2rem auto;padding:0 1rem;color:#222}
table{border-collapse:collapse;margin:0.5rem 0 1.5rem;font-size:0.8rem;max-width:100%}
th,td{border:1px solid #ccc;padding:0.2rem 0.4rem;text-align:right;overflow-wrap:anywhere}
th{background:#f2f2f2}figure{margin:1rem 0}img{max-width:100%}
figcaption{font-style:italic;font-size:0.9rem}code{background:#f4f4f4;padding:0 0.2rem}"""


def render_html(blocks: Sequence[Block], title: str) -> str:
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
                page = b.table.rename(columns=lambda c: str(c).replace("_", "_<wbr>"))
                body.append(page.to_html(index=False, border=0, na_rep=MISSING, escape=True)
                            .replace("_&lt;wbr&gt;", "_<wbr>"))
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


# The numbers themselves are written by penaltyzoo.analysis.numbers alone (rate, points,
# rate_interval, rating, count, decimal, p_value): no report formats a float of its own.
p_text = numbers.p_value         # the name the reports knew it by


def present(df: pd.DataFrame, ci: str = "95% CI") -> pd.DataFrame:
    """A table formatted for reading (:mod:`penaltyzoo.analysis.numbers`): each
    ``x``/``x_low``/``x_high`` triple becomes one ``x [ci]`` column ("81.2% [77.0, 85.0]";
    ``bias``, a difference of rates, in points: "+1.2 pts [-0.5, +3.0]"), shares and rates
    become percentages, p-values get two significant digits, counts thousands separators and
    any other number at most four decimals, never an exponent."""
    out = pd.DataFrame(index=df.index)
    skip: set[str] = set()
    for c in df.columns:
        if c in skip:
            continue
        low, high = f"{c}_low", f"{c}_high"
        if low in df.columns and high in df.columns and c not in ("band", "angle_bin"):
            shown = numbers.points_interval if c == "bias" else numbers.rate_interval
            out[f"{c} [{ci}]"] = [shown(x, lo, hi)
                                  for x, lo, hi in zip(df[c], df[low], df[high], strict=True)]
            skip |= {low, high}
        elif c in ("p_value", "p_adjusted"):
            out[c] = [p_text(p) for p in df[c]]
        elif c.startswith("share") or c.endswith("_rate") or c == "share":
            out[c] = [numbers.rate(x) for x in df[c]]
        elif c == "bias":
            out[c] = [numbers.points(x) for x in df[c]]
        elif pd.api.types.is_integer_dtype(df[c]):
            out[c] = [numbers.count(x) for x in df[c]]
        elif pd.api.types.is_float_dtype(df[c]):
            out[c] = [numbers.decimal(x) for x in df[c]]
        else:
            out[c] = [MISSING if missing(x) else str(x) for x in df[c]]
    return out.reset_index(drop=True)
