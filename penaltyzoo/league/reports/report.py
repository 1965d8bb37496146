"""A finished league's report: ``league.md`` and its figures, written from the league's saved
``summary.json``, ``state.json`` (its entries) and records (never from the live league).

One builder a section: the opening, the headline, the run generation by generation, the
payoff matrix, the ratings, the scenario check and the sides of the latest keeper; each reads
the saved summary and returns report-kit blocks.
"""

from __future__ import annotations

import json
import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.figures import payoff_heatmap, pyplot, save_figure
from penaltyzoo.analysis.gametheory import Payoff
from penaltyzoo.analysis.report_kit import (
    MISSING,
    Block,
    bullets,
    heading,
    image,
    p_text,
    paragraph,
    present,
    render_markdown,
    table,
)
from penaltyzoo.analysis.tables import side_table
from penaltyzoo.core.provenance import header_lines
from penaltyzoo.league.reports.deep_gaps import deep_gap_blocks, deep_gap_rows
from penaltyzoo.league.reports.report_equilibrium import equilibrium_blocks
from penaltyzoo.league.reports.verdict import reference_value
from penaltyzoo.league.run.entries import Entry
from penaltyzoo.league.run.folder_trust import read_league_config, read_trusted_state
from penaltyzoo.play.records import read_records

Summary = Mapping[str, Any]


def _gap(value: Any, guaranteed: Any) -> str:
    """How far below ``value`` a guarantee is, in percentage points."""
    if value is None or guaranteed is None:
        return MISSING
    return numbers.points(value - guaranteed, signed=False)


def _bullets(items: Sequence[str]) -> Block:
    # lines may come already bulleted (provenance.header_lines); the list adds its own bullet
    return bullets([line[2:] if line.startswith("- ") else line for line in items])


# --------------------------------------------------------------------------- the opening


def _opening(s: Summary) -> list[Block]:
    """The title, the answer (the headline, at most ten lines), then where it comes from."""
    return [heading(1, f"League `{s['config']}`"), _bullets(_headline_lines(s)),
            _bullets(header_lines(s["provenance"])), paragraph(
        f"{s['generations']} generations, {numbers.count(s['trials'])} trials, {s['entries']} "
        f"frozen entries. "
        "Payoffs are keeper save rates: every trial that is not a goal counts for the keeper "
        "(a miss too); the goal rate is 100% minus the save rate. "
        "Exploitability = how far the best-responding entry of the other population moves the "
        "save rate past the league's Nash value, in points of save rate.")]


def _keeper_line(what: str, t: Mapping[str, Any], bias: str | None) -> str:
    return (f"{what} `{t['entry']}`: exploitability "
            f"**{numbers.points(t['exploitability'], signed=False)}**; "
            f"saves {numbers.rate(t['vs_nash'])} against the league's Nash kickers, "
            f"{numbers.rate(t['worst_case'])} against the league's best kicker for it, "
            f"{numbers.rate(t.get('worst_case_all'))} against the best of every kicker; "
            f"{bias or 'no side-bias test'}")


def _headline_lines(s: Summary) -> list[str]:
    h = s["headline"]
    lines = [f"League value (Nash save rate of the league's game): **{numbers.rate(h['value'])}**",
             "The league's keeper mixture guarantees "
             f"**{numbers.rate(h.get('keeper_mix_worst_case_all'))}** against every kicker "
             f"evaluated "
             "(league, held-out and probe kickers): "
             f"{_gap(h.get('value'), h.get('keeper_mix_worst_case_all'))} below the value, "
             "which is what a kicker from outside the league could still take off it"]
    if s.get("scenario_check"):
        lines.append(f"Reference: the scripted oracles of the scenario check, mixed at Nash, "
                     f"guarantee {numbers.rate(s['scenario_check']['value'])} (below)")
    if h.get("latest_keeper"):
        lines.append(_keeper_line("Latest keeper", {
            "entry": h["latest_keeper"], "exploitability": h["latest_keeper_exploitability"],
            "vs_nash": h.get("latest_keeper_vs_nash"), "worst_case": h["latest_keeper_worst_case"],
            "worst_case_all": h.get("latest_keeper_worst_case_all")},
            h.get("latest_keeper_side_bias")))
    for item in s.get("held_out", []):
        if item["population"] == "keeper":
            lines.append(_keeper_line(f"Held-out keeper ({item['learner']}, never in the pool)",
                                      item, item.get("side_bias")))
    if h.get("latest_kicker"):
        lines.append(f"Latest kicker `{h['latest_kicker']}`: exploitability "
                     f"**{numbers.points(h['latest_kicker_exploitability'], signed=False)}** "
                     f"(the league's best keeper "
                     f"for it saves {numbers.rate(h['latest_kicker_worst_case'])}; the Nash "
                     f"keepers "
                     f"save {numbers.rate(h.get('latest_kicker_vs_nash'))})")
    return lines


def _headline(s: Summary) -> list[Block]:
    mix = pd.DataFrame(
        [{"population": "keeper", **r} for r in s["keeper_mixture"]]
        + [{"population": "kicker", **r} for r in s["kicker_mixture"]])
    if not mix.empty:
        mix["weight"] = mix["weight"].map(numbers.rate)
    return [heading(2, "The Nash mixtures"), paragraph(
        "A frozen snapshot is a pure strategy (a DQN keeper plays greedily once frozen, a bandit "
        "kicker takes its best shot). In a game without a pure saddle point every pure keeper "
        "has a shot it cannot stop, and its exploitability is the whole value; what a league "
        "can make unexploitable is its mixture, so both are tracked below."),
        paragraph("Nash mixtures of the league (entries with weight > 0):"), table(mix)]


# --------------------------------------------------------------------------- over the run


def _plot_history(rows: list[dict[str, Any]], keepers: Sequence[str], learners: Sequence[str],
                  path: Path) -> Path:
    """Left: the league's value, what its keeper mixture guarantees, and how each keeper
    learner's latest snapshot fares against the league's Nash kickers.  Right: exploitability
    of each learner's latest snapshot."""
    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 3.8))
    gens = [r["generation"] for r in rows]
    left.plot(gens, [100 * r["value"] for r in rows], color="black", marker="o",
              label="league value")
    left.plot(gens, [100 * r["keeper_mix_worst_case_all"] for r in rows], color="black",
              linestyle="--", label="keeper mixture, guaranteed")
    for name in keepers:
        pts = [(r["generation"], 100 * r[f"{name}.vs_nash"]) for r in rows
               if f"{name}.vs_nash" in r]
        if pts:
            left.plot(*zip(*pts, strict=True), marker=".", label=f"{name} vs Nash kickers")
    left.set_ylim(0, 100)
    left.set_xlabel("generation")
    left.set_ylabel("keeper save rate (%), league evaluation trials")
    left.legend(fontsize=7)
    for name in learners:
        pts = [(r["generation"], 100 * r[f"{name}.exploitability"]) for r in rows
               if f"{name}.exploitability" in r]
        if pts:
            right.plot(*zip(*pts, strict=True), marker="o", label=name)
    right.axhline(0.0, color="black", linewidth=0.8)
    right.set_xlabel("generation")
    right.set_ylabel("exploitability (pts of save rate)")
    right.legend(fontsize=7)
    fig.suptitle("Each learner's latest snapshot against the league as it stood then")
    return save_figure(fig, path)


def _side_cell(r: Mapping[str, Any], name: str) -> str:
    p = r.get(f"{name}.side_bias_p", math.nan)
    if p is None or math.isnan(p):
        return MISSING
    weak = r.get(f"{name}.weak_side", "")
    return (f"{numbers.points(r[f'{name}.side_bias'])} (p {p_text(p)}"
            + (f", weak {weak}" if weak not in ("", "none") else "") + ")")


def _learners(hist: list[dict[str, Any]]) -> tuple[list[str], list[str]]:
    """The learners of the history, and those of them that are keepers."""
    learners = list(dict.fromkeys(k.split(".")[0] for r in hist for k in r
                                  if k.endswith(".exploitability")))
    keepers = [name for name in learners if any(f"{name}.worst_case_all" in r
                                                and not math.isnan(r[f"{name}.worst_case_all"])
                                                for r in hist)]
    return learners, keepers


def _history_table(hist: list[dict[str, Any]], learners: Sequence[str],
                   keepers: Sequence[str]) -> pd.DataFrame:
    rows = []
    for r in hist:
        row = {"gen": r["generation"], "league": f"{r['league_keepers']}x{r['league_kickers']}",
               "value": numbers.rate(r["value"]),
               "mixture guarantees": numbers.rate(r["keeper_mix_worst_case_all"])}
        for name in learners:
            if f"{name}.entry" not in r:
                continue
            row[name] = r[f"{name}.entry"]
            row[f"{name} expl."] = numbers.points(r[f"{name}.exploitability"], signed=False)
            if name in keepers:
                row[f"{name} vs Nash"] = numbers.rate(r[f"{name}.vs_nash"])
                row[f"{name} side bias"] = _side_cell(r, name)
        rows.append(row)
    return pd.DataFrame(rows)


def _history_said(hist: list[dict[str, Any]], keepers: Sequence[str]) -> str:
    first, last = hist[0], hist[-1]
    said = [f"From generation {first['generation']} to {last['generation']} the league's "
            f"value went from {numbers.rate(first['value'])} to {numbers.rate(last['value'])} "
            f"and what its "
            f"keeper mixture guarantees from {numbers.rate(first['keeper_mix_worst_case_all'])} to "
            f"{numbers.rate(last['keeper_mix_worst_case_all'])}."]
    for name in keepers:
        best = max(r[f"{name}.worst_case_all"] for r in hist if f"{name}.worst_case_all" in r)
        said.append(f"The most any latest snapshot of `{name}` guaranteed against every "
                    f"kicker was {numbers.rate(best)}.")
    return " ".join(said)


def _over_the_run(s: Summary, out: Path) -> list[Block]:
    hist = s["history"]
    learners, keepers = _learners(hist)
    fig = _plot_history(hist, keepers, learners, out / "league_exploitability.png")
    blocks = [heading(2, "Over the run"), image(
        fig.name, "Left: the league's value, the guaranteed save rate of its keeper mixture, "
        "and each keeper learner's latest snapshot against the league's Nash kickers. Right: "
        "exploitability of each learner's latest snapshot. Both on the league as it stood at "
        "that generation."), paragraph(
        "Per generation at which entries joined: the league then (keepers x kickers in the "
        "pool), its value, what its keeper mixture guarantees; each learner's latest snapshot, "
        "its exploitability, for keepers the save rate against the Nash kickers and the side "
        "bias (save rate left - right on target, Fisher's test) over its evaluation matches."),
        table(_history_table(hist, learners, keepers))]
    if hist:
        blocks.append(paragraph(_history_said(hist, keepers)))
    return blocks


# --------------------------------------------------------------------------- the payoff matrix


def _shown_entries(s: Summary, entries: Sequence[Entry]) -> set[str]:
    """The entries a readable matrix keeps: Nash supports, learners' latest, fixed entries."""
    shown = {r["entry"] for r in (*s["keeper_mixture"], *s["kicker_mixture"])}
    shown |= {e.name for e in entries if e.version is None}
    last = s["history"][-1] if s["history"] else {}
    shown |= {v for k, v in last.items() if k.endswith(".entry")}
    return shown


def _payoff(pay: Mapping[str, Any]) -> Payoff:
    """The saved matrix as frames (keepers x kickers): save rate, trials, trials not goals."""
    n = pd.DataFrame(pay["n"], index=pay["keepers"], columns=pay["kickers"])
    saves = pd.DataFrame(pay["saves"], index=pay["keepers"], columns=pay["kickers"])
    rate = saves / n.where(n > 0)
    for frame in (rate, n, saves):
        frame.index.name, frame.columns.name = "keeper", "kicker"
    return Payoff(rate=rate, n=n, saves=saves)


def _write_csv(payoff: Payoff, path: Path) -> Path:
    long = pd.DataFrame({"trials": payoff.n.stack(), "non_goals": payoff.saves.stack(),
                         "save_rate": payoff.rate.stack(future_stack=True)}).reset_index()
    long.to_csv(path, index=False)
    return path


def _heatmap(payoff: Payoff, keepers: list[str], kickers: list[str], what: str,
             path: Path) -> list[Block]:
    sub = Payoff(rate=payoff.rate.loc[keepers, kickers], n=payoff.n.loc[keepers, kickers],
                 saves=payoff.saves.loc[keepers, kickers])
    heat = payoff_heatmap(sub, path, title=f"Keeper save rate against {what}")
    cells = sub.rate.map(lambda v: numbers.rate(v, 0)) + sub.n.map(lambda k: f" ({k})")
    cells.insert(0, "keeper", cells.index)
    return [image(heat.name, f"Keeper save rate against {what} (n = trials)"),
            table(cells.reset_index(drop=True))]


def _payoff_section(s: Summary, entries: Sequence[Entry], out: Path) -> list[Block]:
    pay = s["payoff"]
    payoff = _payoff(pay)
    csv = _write_csv(payoff, out / "league_payoff.csv")
    shown = _shown_entries(s, entries)
    probe_entries = [e for e in entries if e.source == "probe_shots"]
    probes = [e.name for e in probe_entries]
    # a kicker that may wait is probed with its timed strategies, not with shots alone
    probed = ("every pure shot" if all(e.spec == "fixed" for e in probe_entries)
              else "every timed strategy")
    keepers = [k for k in pay["keepers"] if k in shown]
    league_kickers = [c for c in pay["kickers"] if c in shown and c not in probes]
    blocks = [heading(2, "Payoff matrix"), paragraph(
        f"The whole matrix ({len(pay['keepers'])} keepers x {len(pay['kickers'])} kickers, "
        f"trials and trials not goals of every pair) is `{csv.name}`; here the entries that "
        "matter: the Nash supports, each learner's latest snapshot and the fixed entries.")]
    blocks += _heatmap(payoff, keepers, league_kickers, "the league's kickers",
                       out / "league_payoff.png")
    if probes:
        blocks += _heatmap(payoff, keepers, probes, f"{probed} (held-out probes): each "
                           "keeper's worst case is its lowest cell",
                           out / "league_payoff_shots.png")
    return blocks


# --------------------------------------------------------------------------- ratings, sides


def _ratings(s: Summary) -> list[Block]:
    ratings = pd.DataFrame(s["ratings"])
    bt = pd.DataFrame(s["bradley_terry"]).rename(columns={"elo": "bradley_terry_elo"})
    if not ratings.empty:
        ratings = ratings.merge(bt, on=["player", "population"], how="left")
        top = ratings.groupby("population", sort=False).head(8)
        ratings = ratings[ratings.index.isin(top.index) | ~ratings["frozen"].astype(bool)]
        for c in ("mu", "ordinal", "bradley_terry_elo"):
            ratings[c] = ratings[c].map(numbers.rating)
        ratings["sigma"] = ratings["sigma"].map(lambda v: numbers.decimal(v, 2))
    return [heading(2, "Ratings"), paragraph(
        "OpenSkill (Plackett-Luce unless configured), updated trial by trial as matches were "
        "applied; learners drift, frozen entries do not. Bradley-Terry: the batch fit of the "
        "payoff matrix (Elo scale, mean 1500). The top 8 of each population by ordinal "
        "(mu - 3 sigma) and the learners; every player is in summary.json."),
        table(ratings.reset_index(drop=True))]


def _mix_text(names: Sequence[str], weights: Sequence[float]) -> str:
    return ", ".join(f"{k} {numbers.rate(w, 0)}" for k, w in zip(names, weights, strict=True)
                     if w > 1e-3)


def _scenario_blocks(c: Mapping[str, Any]) -> list[Block]:
    rate = pd.DataFrame(c["rate"], index=c["keepers"], columns=c["kickers"])
    cells = rate.map(lambda v: numbers.rate(v, 0))
    cells.insert(0, "keeper", cells.index)
    miss = dict(zip(c["kickers"], c["miss_rate"], strict=True))
    mixed = ("neither side has a pure best strategy" if c["mixed"]
             else "a pure strategy is optimal for one side")
    k_name, k_worst = c["best_pure_keeper"]
    c_name, c_worst = c["best_pure_kicker"]
    return [
        heading(2, f"The `{c['scenario']}` scenario, measured with scripted players"),
        paragraph(f"The oracle keeper and oracles that guess a side during the run-up (guess[+y]: "
                  f"toward +y m) against every pure shot of the scenario (angle deg, power) and "
                  f"the thesis's spread kicker, {c['trials_per_pair']} trials a pair; the "
                  "keeper's save rate (every trial that is not a goal counts)."),
        table(cells.reset_index(drop=True)),
        paragraph("Miss rate (wide or post) per kicker: " + ", ".join(
            f"{k} {numbers.rate(m, 0)}" for k, m in miss.items())),
        paragraph(f"Nash value {numbers.rate(c['value'])}: keeper mixture "
                  f"{_mix_text(c['keepers'], c['keeper_mix'])}; kicker mixture "
                  f"{_mix_text(c['kickers'], c['kicker_mix'])}. The best pure keeper "
                  f"(`{k_name}`) guarantees only {numbers.rate(k_worst)}, the best pure kicker "
                  f"(`{c_name}`) concedes {numbers.rate(c_worst)}: **{mixed}**."),
    ]


def _latest_keeper_sides(s: Summary, records: pd.DataFrame) -> list[Block]:
    h = s["headline"]
    rows = records[(records["keeper"] == h["latest_keeper"]) & (records["kind"] == "eval")]
    return [heading(2, f"Sides of the latest keeper `{h['latest_keeper']}`"),
            paragraph(h.get("latest_keeper_side_bias") or ""),
            table(present(side_table(rows)))]


# --------------------------------------------------------------------------- the report


def _saved(run_dir: Path) -> tuple[dict[str, Any], list[Entry], pd.DataFrame]:
    """The finished league's summary, entries and records."""
    summary_path = run_dir / "summary.json"
    if not summary_path.is_file():
        raise FileNotFoundError(f"{run_dir} has no summary.json: the league has not finished "
                                "(run `penaltyzoo league` on its config to resume it)")
    s = json.loads(summary_path.read_text(encoding="utf-8"))
    # checked: the folder is untrusted
    return s, read_trusted_state(run_dir).entries, read_records(run_dir)


def write_league_report(run_dir: str | Path, out_dir: str | Path | None = None) -> Path:
    """``league.md`` with its figures (``league_exploitability.png``, ``league_payoff.png``,
    ``league_payoff_shots.png`` with probes) and the whole payoff matrix
    (``league_payoff.csv``) from a finished league's folder; returns the Markdown's path."""
    run_dir = Path(run_dir)
    s, entries, records = _saved(run_dir)
    cfg = read_league_config(run_dir)          # checked, before anything is written
    out = Path(out_dir) if out_dir else run_dir
    out.mkdir(parents=True, exist_ok=True)
    blocks = _opening(s) + _headline(s)
    gv = reference_value(cfg.resolved_env())
    blocks += equilibrium_blocks(run_dir, s, records, gv)
    blocks += deep_gap_blocks(deep_gap_rows(cfg, s, read_trusted_state(run_dir), records))
    blocks += _over_the_run(s, out)
    blocks += _payoff_section(s, entries, out) + _ratings(s)
    if "scenario_check" in s:
        blocks += _scenario_blocks(s["scenario_check"])
    if s["headline"].get("latest_keeper"):
        blocks += _latest_keeper_sides(s, records)
    md = out / "league.md"
    md.write_text(render_markdown(blocks), encoding="utf-8")
    return md
