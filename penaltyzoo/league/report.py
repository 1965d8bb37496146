"""A finished league's report: ``league.md`` and its figures, written from the league's saved
``summary.json`` and records (never from the live league)."""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd


def _pct(x: Any) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:.1f}%"


def _gap(value: Any, guaranteed: Any) -> str:
    if value is None or guaranteed is None:
        return "n/a"
    return f"{100 * (value - guaranteed):.1f} pp"


def _pp(x: Any) -> str:
    return "" if x is None or (isinstance(x, float) and math.isnan(x)) else f"{100 * x:+.1f} pp"


def _plot_history(rows: list[dict[str, Any]], keepers: Sequence[str], learners: Sequence[str],
                  path: Path) -> Path:
    """Left: the league's value, what its keeper mixture guarantees, and how each keeper
    learner's latest snapshot fares against the league's Nash kickers.  Right: exploitability
    of each learner's latest snapshot."""
    from penaltyzoo.analysis.figures import pyplot, save_figure

    plt = pyplot()
    fig, (left, right) = plt.subplots(1, 2, figsize=(11, 3.8))
    gens = [r["generation"] for r in rows]
    left.plot(gens, [r["value"] for r in rows], color="black", marker="o", label="league value")
    left.plot(gens, [r["keeper_mix_worst_case_all"] for r in rows], color="black",
              linestyle="--", label="keeper mixture, guaranteed")
    for name in keepers:
        pts = [(r["generation"], r[f"{name}.vs_nash"]) for r in rows if f"{name}.vs_nash" in r]
        if pts:
            left.plot(*zip(*pts, strict=True), marker=".", label=f"{name} vs Nash kickers")
    left.set_ylim(0, 1)
    left.set_xlabel("generation")
    left.set_ylabel("keeper save rate")
    left.legend(fontsize=7)
    for name in learners:
        pts = [(r["generation"], r[f"{name}.exploitability"]) for r in rows
               if f"{name}.exploitability" in r]
        if pts:
            right.plot(*zip(*pts, strict=True), marker="o", label=name)
    right.axhline(0.0, color="black", linewidth=0.8)
    right.set_xlabel("generation")
    right.set_ylabel("exploitability (save rate)")
    right.legend(fontsize=7)
    fig.suptitle("Each learner's latest snapshot against the league as it stood then")
    return save_figure(fig, path)


def _side_cell(r: Mapping[str, Any], name: str) -> str:
    from penaltyzoo.analysis.report_kit import p_text

    p = r.get(f"{name}.side_bias_p", math.nan)
    if p is None or math.isnan(p):
        return ""
    weak = r.get(f"{name}.weak_side", "")
    return (f"{_pp(r[f'{name}.side_bias'])} (p {p_text(p)}"
            + (f", weak {weak}" if weak not in ("", "none") else "") + ")")


def write_league_report(run_dir: str | Path, out_dir: str | Path | None = None) -> Path:
    """``league.md`` with its figures (``league_exploitability.png``, ``league_payoff.png``,
    ``league_payoff_shots.png`` with probes) and the whole payoff matrix
    (``league_payoff.csv``) from a finished league's folder; returns the Markdown's path."""
    import json

    from penaltyzoo.analysis.figures import payoff_heatmap
    from penaltyzoo.analysis.report_kit import heading, image, paragraph, render_markdown, table
    from penaltyzoo.core.provenance import header_lines
    from penaltyzoo.play.records import read_records

    run_dir = Path(run_dir)
    summary_path = run_dir / "summary.json"
    if not summary_path.is_file():
        raise FileNotFoundError(f"{run_dir} has no summary.json: the league has not finished "
                                "(run `penaltyzoo league` on its config to resume it)")
    s = json.loads(summary_path.read_text(encoding="utf-8"))
    records = read_records(run_dir)
    out = Path(out_dir) if out_dir else run_dir
    out.mkdir(parents=True, exist_ok=True)
    h = s["headline"]
    blocks = [heading(1, f"League `{s['config']}`"), _list_block(header_lines(s["provenance"]))]
    blocks.append(paragraph(
        f"{s['generations']} generations, {s['trials']} trials, {s['entries']} frozen entries. "
        "Payoffs are keeper save rates counting every non-goal (a miss counts for the keeper). "
        "Exploitability = how far the best-responding entry of the other population moves the "
        "save rate past the league's Nash value."))
    blocks.append(heading(2, "Headline"))
    lines = [f"League value (Nash save rate of the league's game): **{_pct(h['value'])}**",
             "The league's keeper mixture guarantees "
             f"**{_pct(h.get('keeper_mix_worst_case_all'))}** against every kicker evaluated "
             "(league, held-out and probe kickers): "
             f"{_gap(h.get('value'), h.get('keeper_mix_worst_case_all'))} below the value, "
             "which is what a kicker from outside the league could still take off it"]
    check = s.get("scenario_check")
    if check:
        lines.append(f"Reference: the scripted oracles of the scenario check, mixed at Nash, "
                     f"guarantee {_pct(check['value'])} (below)")

    def keeper_line(what: str, t: Mapping[str, Any], bias: str | None) -> str:
        return (f"{what} `{t['entry']}`: exploitability **{_pct(t['exploitability'])}**; "
                f"saves {_pct(t['vs_nash'])} against the league's Nash kickers, "
                f"{_pct(t['worst_case'])} against the league's best kicker for it, "
                f"{_pct(t.get('worst_case_all'))} against the best of every kicker; "
                f"{bias or 'no side-bias test'}")

    if h.get("latest_keeper"):
        lines.append(keeper_line("Latest keeper", {
            "entry": h["latest_keeper"], "exploitability": h["latest_keeper_exploitability"],
            "vs_nash": h.get("latest_keeper_vs_nash"), "worst_case": h["latest_keeper_worst_case"],
            "worst_case_all": h.get("latest_keeper_worst_case_all")},
            h.get("latest_keeper_side_bias")))
    for item in s.get("held_out", []):
        if item["population"] == "keeper":
            lines.append(keeper_line(f"Held-out keeper ({item['learner']}, never in the pool)",
                                     item, item.get("side_bias")))
    if h.get("latest_kicker"):
        lines.append(f"Latest kicker `{h['latest_kicker']}`: exploitability "
                     f"**{_pct(h['latest_kicker_exploitability'])}** (the league's best keeper "
                     f"for it saves {_pct(h['latest_kicker_worst_case'])}; the Nash keepers "
                     f"save {_pct(h.get('latest_kicker_vs_nash'))})")
    blocks.append(_list_block(lines))
    blocks.append(paragraph(
        "A frozen snapshot is a pure strategy (a DQN keeper plays greedily once frozen, a bandit "
        "kicker takes its best shot). In a game without a pure saddle point every pure keeper "
        "has a shot it cannot stop, and its exploitability is the whole value; what a league "
        "can make unexploitable is its mixture, so both are tracked below."))
    blocks.append(paragraph("Nash mixtures of the league (entries with weight > 0):"))
    mix = pd.DataFrame(
        [{"population": "keeper", **r} for r in s["keeper_mixture"]]
        + [{"population": "kicker", **r} for r in s["kicker_mixture"]])
    if not mix.empty:
        mix["weight"] = mix["weight"].map(lambda w: f"{w:.3f}")
    blocks.append(table(mix))

    blocks.append(heading(2, "Over the run"))
    hist = s["history"]
    learners = list(dict.fromkeys(k.split(".")[0] for r in hist for k in r
                                  if k.endswith(".exploitability")))
    keepers = [name for name in learners if any(f"{name}.worst_case_all" in r
                                                and not math.isnan(r[f"{name}.worst_case_all"])
                                                for r in hist)]
    fig = _plot_history(hist, keepers, learners, out / "league_exploitability.png")
    blocks.append(image(fig.name, "Left: the league's value, the guaranteed save rate of its "
                                 "keeper mixture, and each keeper learner's latest snapshot "
                                 "against the league's Nash kickers. Right: exploitability of "
                                 "each learner's latest snapshot. Both on the league as it "
                                 "stood at that generation."))
    table_rows = []
    for r in hist:
        row = {"gen": r["generation"], "league": f"{r['league_keepers']}x{r['league_kickers']}",
               "value": _pct(r["value"]), "mixture guarantees": _pct(
                   r["keeper_mix_worst_case_all"])}
        for name in learners:
            if f"{name}.entry" not in r:
                continue
            row[name] = r[f"{name}.entry"]
            row[f"{name} expl."] = _pct(r[f"{name}.exploitability"])
            if name in keepers:
                row[f"{name} vs Nash"] = _pct(r[f"{name}.vs_nash"])
                row[f"{name} side bias"] = _side_cell(r, name)
        table_rows.append(row)
    blocks.append(paragraph("Per generation at which entries joined: the league then (keepers x "
                     "kickers in the pool), its value, what its keeper mixture guarantees; each "
                     "learner's latest snapshot, its exploitability, for keepers the save rate "
                     "against the Nash kickers and the side bias (save rate left - right on "
                     "target, Fisher's test) over its evaluation matches."))
    blocks.append(table(pd.DataFrame(table_rows)))
    if hist:
        first, last = hist[0], hist[-1]
        said = [f"From generation {first['generation']} to {last['generation']} the league's "
                f"value went from {_pct(first['value'])} to {_pct(last['value'])} and what its "
                f"keeper mixture guarantees from {_pct(first['keeper_mix_worst_case_all'])} to "
                f"{_pct(last['keeper_mix_worst_case_all'])}."]
        for name in keepers:
            best = max(r[f"{name}.worst_case_all"] for r in hist if f"{name}.worst_case_all" in r)
            said.append(f"The most any latest snapshot of `{name}` guaranteed against every "
                        f"kicker was {_pct(best)}.")
        blocks.append(paragraph(" ".join(said)))

    blocks.append(heading(2, "Payoff matrix"))
    pay = s["payoff"]
    n = pd.DataFrame(pay["n"], index=pay["keepers"], columns=pay["kickers"])
    saves = pd.DataFrame(pay["saves"], index=pay["keepers"], columns=pay["kickers"])
    rate = saves / n.where(n > 0)
    for frame in (rate, n, saves):
        frame.index.name, frame.columns.name = "keeper", "kicker"
    csv = out / "league_payoff.csv"
    long = pd.DataFrame({"trials": n.stack(), "non_goals": saves.stack(),
                         "save_rate": rate.stack(future_stack=True)}).reset_index()
    long.to_csv(csv, index=False)
    entries = json.loads((run_dir / "state.json").read_text(encoding="utf-8"))["entries"]
    shown = _shown_entries(s, entries)
    probes = [e["name"] for e in entries if e["source"] == "probe_shots"]
    keepers = [k for k in pay["keepers"] if k in shown]
    league_kickers = [c for c in pay["kickers"] if c in shown and c not in probes]
    blocks.append(paragraph(f"The whole matrix ({len(pay['keepers'])} keepers x "
                     f"{len(pay['kickers'])} kickers, trials and non-goals of every pair) is "
                     f"`{csv.name}`; here the entries that matter: the Nash supports, each "
                     "learner's latest snapshot and the fixed entries."))
    figures = [("league_payoff.png", league_kickers, "the league's kickers")]
    if probes:
        figures.append(("league_payoff_shots.png", probes,
                        "every pure shot (held-out probes): each keeper's worst case is its "
                        "lowest cell"))
    from penaltyzoo.analysis.gametheory import Payoff

    for filename, kickers, what in figures:
        sub = Payoff(rate=rate.loc[keepers, kickers], n=n.loc[keepers, kickers],
                     saves=saves.loc[keepers, kickers])
        heat = payoff_heatmap(sub, out / filename, title=f"Keeper save rate against {what}")
        blocks.append(image(heat.name, f"Keeper save rate against {what} (n = trials)"))
        cells = sub.rate.map(lambda v: "" if pd.isna(v) else f"{100 * v:.0f}%") + sub.n.map(
            lambda k: f" ({k})")
        cells.insert(0, "keeper", cells.index)
        blocks.append(table(cells.reset_index(drop=True)))

    blocks.append(heading(2, "Ratings"))
    ratings = pd.DataFrame(s["ratings"])
    bt = pd.DataFrame(s["bradley_terry"]).rename(columns={"elo": "bradley_terry_elo"})
    if not ratings.empty:
        ratings = ratings.merge(bt, on=["player", "population"], how="left")
        top = ratings.groupby("population", sort=False).head(8)
        ratings = ratings[ratings.index.isin(top.index) | ~ratings["frozen"].astype(bool)]
        for c in ("mu", "sigma", "ordinal", "bradley_terry_elo"):
            ratings[c] = ratings[c].map(lambda v: "" if pd.isna(v) else f"{v:.1f}")
    blocks.append(paragraph(
        "OpenSkill (Plackett-Luce unless configured), updated trial by trial as matches were "
        "applied; learners drift, frozen entries do not. Bradley-Terry: the batch fit of the "
        "payoff matrix (Elo scale, mean 1500). The top 8 of each population by ordinal "
        "(mu - 3 sigma) and the learners; every player is in summary.json."))
    blocks.append(table(ratings.reset_index(drop=True)))
    if "scenario_check" in s:
        blocks += _scenario_blocks(s["scenario_check"])
    if h.get("latest_keeper"):
        from penaltyzoo.analysis.report_kit import present
        from penaltyzoo.analysis.tables import side_table

        rows = records[(records["keeper"] == h["latest_keeper"]) & (records["kind"] == "eval")]
        blocks.append(heading(2, f"Sides of the latest keeper `{h['latest_keeper']}`"))
        blocks.append(paragraph(h.get("latest_keeper_side_bias") or ""))
        blocks.append(table(present(side_table(rows))))
    md = out / "league.md"
    md.write_text(render_markdown(blocks), encoding="utf-8")
    return md


def _shown_entries(s: Mapping[str, Any], entries: Sequence[Mapping[str, Any]]) -> set[str]:
    """The entries a readable matrix keeps: Nash supports, learners' latest, fixed entries."""
    shown = {r["entry"] for r in (*s["keeper_mixture"], *s["kicker_mixture"])}
    shown |= {e["name"] for e in entries if e["version"] is None}
    last = s["history"][-1] if s["history"] else {}
    shown |= {v for k, v in last.items() if k.endswith(".entry")}
    return shown


def _list_block(items: Sequence[str]):
    from penaltyzoo.analysis.report_kit import Block

    return Block("list", items=tuple(line[2:] if line.startswith("- ") else line
                                      for line in items))


def _scenario_blocks(c: Mapping[str, Any]) -> list:
    from penaltyzoo.analysis.report_kit import heading, paragraph, table

    rate = pd.DataFrame(c["rate"], index=c["keepers"], columns=c["kickers"])
    cells = rate.map(lambda v: f"{100 * v:.0f}%")
    cells.insert(0, "keeper", cells.index)
    miss = {k: m for k, m in zip(c["kickers"], c["miss_rate"], strict=True)}
    mixed = ("neither side has a pure best strategy" if c["mixed"]
             else "a pure strategy is optimal for one side")
    k_name, k_worst = c["best_pure_keeper"]
    c_name, c_worst = c["best_pure_kicker"]
    kick_mix = ", ".join(f"{k} {w:.2f}" for k, w in zip(c["kickers"], c["kicker_mix"],
                                                          strict=True) if w > 1e-3)
    keep_mix = ", ".join(f"{k} {w:.2f}" for k, w in zip(c["keepers"], c["keeper_mix"],
                                                          strict=True) if w > 1e-3)
    return [
        heading(2, f"The `{c['scenario']}` scenario, measured with scripted players"),
        paragraph(f"The oracle keeper and oracles that guess a side during the run-up (guess[+y]: "
           f"toward +y m) against every pure shot of the scenario (angle deg, power) and the "
           f"thesis's spread kicker, {c['trials_per_pair']} trials a pair; keeper non-goal "
           "rate."),
        table(cells.reset_index(drop=True)),
        paragraph("Miss rate (wide or post) per kicker: " + ", ".join(
            f"{k} {100 * m:.0f}%" for k, m in miss.items())),
        paragraph(f"Nash value {100 * c['value']:.1f}%: keeper mixture {keep_mix}; kicker mixture "
           f"{kick_mix}. The best pure keeper (`{k_name}`) guarantees only "
           f"{100 * k_worst:.1f}%, the best pure kicker (`{c_name}`) concedes "
           f"{100 * c_worst:.1f}%: **{mixed}**."),
    ]
