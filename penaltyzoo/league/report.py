"""A league's headline numbers and its report (``league.md`` and two figures).

The league game is the payoff matrix of the frozen entries in the pool: keepers x kickers,
keeper save rate (every non-goal counts, :mod:`penaltyzoo.analysis.gametheory`).  Its Nash
equilibrium gives the league's mixture of keepers and of kickers and the game's value; a member's
exploitability is how much the best-responding entry of the other population gains against it
over that value.  "Latest" is a learner's newest snapshot; tracked over the generations (each
time on the league as it stood then) it shows whether training makes the learner harder to
exploit.  Held-out learners (``in_pool = false``, e.g. a keeper trained only against the
thesis's kicker) are measured against the same league without being part of it.
"""

from __future__ import annotations

import math
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis.gametheory import best_response_gain, bradley_terry, solve_zero_sum


def _frames(payoff: Mapping[str, Mapping[str, Sequence[int]]], keepers: Sequence[str],
            kickers: Sequence[str]) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(rate, n, saves) keepers x kickers from ``payoff[keeper][kicker] = [n, saves]``."""
    n = pd.DataFrame(0, index=pd.Index(list(keepers), name="keeper"),
                     columns=pd.Index(list(kickers), name="kicker"), dtype=np.int64)
    saves = n.copy()
    for k in keepers:
        for c in kickers:
            counts = payoff.get(k, {}).get(c)
            if counts:
                n.loc[k, c], saves.loc[k, c] = int(counts[0]), int(counts[1])
    rate = (saves / n.where(n > 0)).astype(float)
    return rate, n, saves


def _complete(rate: pd.DataFrame) -> pd.DataFrame:
    """Drop the rows and columns with missing pairs (entries still being evaluated), the one
    with most gaps first, the newest on a tie."""
    while rate.size and rate.isna().to_numpy().any():
        rows, cols = rate.isna().sum(axis=1), rate.isna().sum(axis=0)
        if rows.max() >= cols.max():
            rate = rate.drop(index=rows[rows == rows.max()].index[-1])
        else:
            rate = rate.drop(columns=cols[cols == cols.max()].index[-1])
    return rate


def _clean(x: float) -> float:
    """LP round-off (-1e-17) shown as the 0 it is."""
    return 0.0 if abs(x) < 1e-9 else float(x)


def _get(e: Any, key: str) -> Any:
    return e[key] if isinstance(e, Mapping) else getattr(e, key)


def league_game(entries: Sequence[Any], payoff: Mapping[str, Mapping[str, Sequence[int]]],
                tracked: Sequence[str] = (), upto: int | None = None) -> dict[str, Any]:
    """The matrix game of the pool as it stood after generation ``upto`` (None: now), and the
    exploitability of the newest entry of each ``tracked`` learner (held-out ones included).

    Returns ``{}`` while no complete matrix exists.
    """
    def alive(e: Any) -> bool:
        return upto is None or _get(e, "generation") <= upto

    def names(population: str, pool: bool | None) -> list[str]:
        return [_get(e, "name") for e in entries if _get(e, "population") == population
                and alive(e) and (pool is None or bool(_get(e, "in_pool")) == pool)]

    rate = _complete(_frames(payoff, names("keeper", True), names("kicker", True))[0])
    if rate.empty:
        return {}
    keeper_mix, kicker_mix, value = solve_zero_sum(rate)
    value = _clean(value)
    out: dict[str, Any] = {"value": value, "keepers": list(rate.index),
                           "kickers": list(rate.columns),
                           "keeper_mix": {k: float(w) for k, w in keeper_mix.items()},
                           "kicker_mix": {k: float(w) for k, w in kicker_mix.items()},
                           "tracked": {}}
    held_out_keepers = names("keeper", False)
    held_out_kickers = names("kicker", False)
    # held-out entries face the league: their rows and columns against the league's members
    full, _, _ = _frames(payoff, list(rate.index) + held_out_keepers,
                         list(rate.columns) + held_out_kickers)
    # the guaranteed save rate of the keeper mixture against every kicker evaluated so far
    every = full.loc[list(rate.index)].dropna(axis=1)
    out["keeper_mix_worst_case_all"] = float(
        (keeper_mix.reindex(every.index).to_numpy() @ every.to_numpy()).min())
    for learner in tracked:
        mine = [e for e in entries if _get(e, "source") == learner and alive(e)]
        if not mine:
            continue
        latest = max(mine, key=lambda e: (_get(e, "generation"), _get(e, "version") or 0))
        name, population = _get(latest, "name"), _get(latest, "population")
        if population == "keeper":
            row = full.loc[[name], list(rate.columns)] if name in full.index else None
            if row is None or row.isna().to_numpy().any():
                continue
            gain = best_response_gain(row, i_row=name, value=value)
            worst = float(row.to_numpy().min())
            worst_all = float(full.loc[name].dropna().min())
            # how it fares against the league's equilibrium kickers (the value, for a Nash
            # keeper; less for a keeper the equilibrium would not play)
            vs_nash = float(row.to_numpy()[0] @ kicker_mix.reindex(rate.columns).to_numpy())
        else:
            col = full.loc[list(rate.index), [name]] if name in full.columns else None
            if col is None or col.isna().to_numpy().any():
                continue
            gain = best_response_gain(col, j_col=name, value=value)
            worst = float(col.to_numpy().max())
            worst_all = math.nan
            vs_nash = float(keeper_mix.reindex(rate.index).to_numpy() @ col.to_numpy()[:, 0])
        out["tracked"][learner] = {"entry": name, "population": population,
                                   "generation": int(_get(latest, "generation")),
                                   "exploitability": _clean(gain), "worst_case": worst,
                                   "worst_case_all": worst_all, "vs_nash": vs_nash}
    return out


def league_payoff(run_dir: str | Path) -> Any:
    """A league folder's payoff matrix (:class:`penaltyzoo.analysis.gametheory.Payoff`: save
    rate, trials and non-goals, keepers x kickers) from its evaluation matches."""
    from penaltyzoo.analysis.gametheory import payoff_matrix
    from penaltyzoo.play.records import read_records

    df = read_records(run_dir)
    return payoff_matrix(df[df["kind"] == "eval"])


def _tracked_learners(cfg: Any) -> list[str]:
    return [m.name for m in (*cfg.keepers, *cfg.kickers) if m.learner]


def _main(cfg: Any, population: str) -> str | None:
    """The learner whose "latest" the headline reports: the first main learner."""
    members = cfg.keepers if population == "keeper" else cfg.kickers
    mains = [m.name for m in members if m.learner and m.role == "main" and m.in_pool]
    return mains[0] if mains else None


def live_metrics(entries: Sequence[Any], payoff: Mapping[str, Any], cfg: Any) -> dict[str, Any]:
    """The numbers a progress line shows: value and the main learners' exploitability."""
    game = league_game(entries, payoff, _tracked_learners(cfg))
    out: dict[str, Any] = {"value": game.get("value")}
    for population in ("keeper", "kicker"):
        main = _main(cfg, population)
        tracked = game.get("tracked", {}).get(main) if main else None
        out[f"latest_{population}"] = tracked["entry"] if tracked else None
        out[f"latest_{population}_exploitability"] = (tracked["exploitability"] if tracked
                                                      else None)
    return out


def summary_text(league: Any, metrics: Mapping[str, Any]) -> str:
    """The periodic summary ``penaltyzoo league`` prints: progress, value, exploitability,
    the top of the ratings."""
    s, cfg = league.state, league.cfg
    done = s["stage"] == "done"
    head = (f"[{cfg.name}] " + ("done" if done else
                                f"generation {s['generation']}/{cfg.league.generations}")
            + f": {s['trial']} trials, {len(league.entries)} entries")
    lines = [head]
    if metrics.get("value") is not None:
        parts = [f"league value (save rate) {metrics['value']:.3f}"]
        for population in ("keeper", "kicker"):
            e = metrics.get(f"latest_{population}_exploitability")
            if e is not None:
                parts.append(f"latest {population} {metrics[f'latest_{population}']} "
                             f"exploitability {e:.3f}")
        lines.append("  " + "; ".join(parts))
    for population in ("keeper", "kicker"):
        top = league.ratings.top(population, cfg.ratings.top_k)
        ranked = ", ".join(f"{r.player} {r.mu:.1f}±{r.sigma:.1f}" for r in top.itertuples())
        lines.append(f"  top {population}s: {ranked}")
    return "\n".join(lines)


# --------------------------------------------------------------------------- the summary


def _side_bias(df: pd.DataFrame, keeper: str) -> dict[str, Any]:
    from penaltyzoo.analysis.tables import side_bias

    rows = df[(df["keeper"] == keeper) & (df["kind"] == "eval")]
    if rows.empty:
        return {}
    t = side_bias(rows)
    if t.empty:
        return {}
    r = t.iloc[0]
    return {"bias": float(r["bias"]), "bias_low": float(r["bias_low"]),
            "bias_high": float(r["bias_high"]), "p_value": float(r["p_value"]),
            "weak_side": str(r["weak_side"]), "verdict": str(r["verdict"]), "n": int(r["n"])}


def history(entries: Sequence[Any], payoff: Mapping[str, Any], cfg: Any,
            records: pd.DataFrame) -> list[dict[str, Any]]:
    """One row per generation at which an entry joined: the league's value then and each
    tracked learner's latest entry, its exploitability and, for keepers, its side bias."""
    generations = sorted({int(_get(e, "generation")) for e in entries})
    rows = []
    for g in generations:
        game = league_game(entries, payoff, _tracked_learners(cfg), upto=g)
        if not game:
            continue
        row: dict[str, Any] = {"generation": g, "value": game["value"],
                               "league_keepers": len(game["keepers"]),
                               "league_kickers": len(game["kickers"]),
                               "keeper_mix_worst_case_all": game["keeper_mix_worst_case_all"]}
        for learner, t in game["tracked"].items():
            row[f"{learner}.entry"] = t["entry"]
            row[f"{learner}.exploitability"] = t["exploitability"]
            row[f"{learner}.worst_case"] = t["worst_case"]
            row[f"{learner}.worst_case_all"] = t["worst_case_all"]
            row[f"{learner}.vs_nash"] = t["vs_nash"]
            if t["population"] == "keeper":
                bias = _side_bias(records, t["entry"])
                row[f"{learner}.side_bias"] = bias.get("bias", math.nan)
                row[f"{learner}.side_bias_p"] = bias.get("p_value", math.nan)
                row[f"{learner}.weak_side"] = bias.get("weak_side", "")
        rows.append(row)
    return rows


def summarise(run_dir: Path, cfg: Any, state: Mapping[str, Any], seed: int, command: str = "",
              backend: Any = None) -> dict[str, Any]:
    """The league's summary.json: headline numbers, mixtures, exploitability over the run,
    ratings (OpenSkill and the batch Bradley-Terry fit), provenance."""
    from penaltyzoo.core.provenance import provenance
    from penaltyzoo.envs.aec import raw_env
    from penaltyzoo.league.ratings import Ratings
    from penaltyzoo.play.records import read_records

    entries = state["entries"]
    payoff = state["payoff"]
    records = read_records(run_dir)
    game = league_game(entries, payoff, _tracked_learners(cfg))
    keepers = [e["name"] for e in entries if e["population"] == "keeper"]
    kickers = [e["name"] for e in entries if e["population"] == "kicker"]
    rate, n, saves = _frames(payoff, keepers, kickers)
    bt_keep, bt_kick = bradley_terry(saves, n)
    ratings = Ratings.from_state(state["ratings"]).table()
    headline: dict[str, Any] = {"value": game.get("value"),
                                "keeper_mix_worst_case_all": game.get("keeper_mix_worst_case_all")}
    for population in ("keeper", "kicker"):
        main = _main(cfg, population)
        t = game.get("tracked", {}).get(main) if main else None
        headline[f"latest_{population}"] = t["entry"] if t else None
        headline[f"latest_{population}_exploitability"] = t["exploitability"] if t else None
        headline[f"latest_{population}_worst_case"] = t["worst_case"] if t else None
        headline[f"latest_{population}_vs_nash"] = t["vs_nash"] if t else None
        if population == "keeper":
            headline["latest_keeper_worst_case_all"] = t["worst_case_all"] if t else None
    main_keeper = headline.get("latest_keeper")
    if main_keeper:
        headline["latest_keeper_side_bias"] = _side_bias(records, main_keeper).get("verdict")
    held_out = []
    for m in (*cfg.keepers, *cfg.kickers):
        t = game.get("tracked", {}).get(m.name)
        if m.learner and not m.in_pool and t:
            item = {"learner": m.name, **t}
            if t["population"] == "keeper":
                item["side_bias"] = _side_bias(records, t["entry"]).get("verdict")
            held_out.append(item)
    summary: dict[str, Any] = {
        "config": cfg.name, "seed": seed, "run_dir": str(run_dir), "status": state["stage"],
        "generations": state["generation"], "trials": state["trial"],
        "entries": len(entries), "headline": headline, "held_out": held_out,
        "keeper_mixture": [{"entry": k, "weight": w} for k, w in
                           game.get("keeper_mix", {}).items() if w > 1e-6],
        "kicker_mixture": [{"entry": k, "weight": w} for k, w in
                           game.get("kicker_mix", {}).items() if w > 1e-6],
        "history": history(entries, payoff, cfg, records),
        "ratings": ratings.to_dict("records"),
        "bradley_terry": [{"player": k, "population": "keeper", "elo": float(v)}
                          for k, v in bt_keep.items()]
        + [{"player": k, "population": "kicker", "elo": float(v)} for k, v in bt_kick.items()],
        "payoff": {"keepers": keepers, "kickers": kickers,
                   "n": n.to_numpy().tolist(), "saves": saves.to_numpy().tolist()},
        "learner_stats": state.get("learner_stats", {}),
        "wall_seconds": state.get("wall_seconds"),
        "interruptions": state.get("interruptions", 0),
        "preset": raw_env(**cfg.resolved_env()).preset.as_dict(),
        "provenance": provenance(command, seed),
    }
    if cfg.scenario and cfg.report.scenario_check_trials > 0:
        summary["scenario_check"] = scenario_check_summary(
            cfg.scenario, cfg.report.scenario_check_trials, seed, backend)
    return summary


def scenario_check_summary(name: str, trials: int, seed: int, backend: Any = None
                           ) -> dict[str, Any]:
    """:func:`penaltyzoo.league.scenario_check.check_scenario` as plain data."""
    from penaltyzoo.league.scenario_check import check_scenario

    c = check_scenario(name, trials, seed, backend=backend)
    return {"scenario": name, "trials_per_pair": trials, "keepers": list(c.rate.index),
            "kickers": list(c.rate.columns), "rate": c.rate.to_numpy().tolist(),
            "miss_rate": [float(x) for x in c.miss_rate], "value": c.value,
            "keeper_mix": [float(x) for x in c.keeper_mix],
            "kicker_mix": [float(x) for x in c.kicker_mix],
            "best_pure_keeper": list(c.best_pure_keeper),
            "best_pure_kicker": list(c.best_pure_kicker), "mixed": c.mixed}


# --------------------------------------------------------------------------- the report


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
    from penaltyzoo.analysis.report import _pyplot, _save

    plt = _pyplot()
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
    return _save(fig, path)


def _side_cell(r: Mapping[str, Any], name: str) -> str:
    from penaltyzoo.analysis.report import _p_format

    p = r.get(f"{name}.side_bias_p", math.nan)
    if p is None or math.isnan(p):
        return ""
    weak = r.get(f"{name}.weak_side", "")
    return (f"{_pp(r[f'{name}.side_bias'])} (p {_p_format(p)}"
            + (f", weak {weak}" if weak not in ("", "none") else "") + ")")


def write_league_report(run_dir: str | Path, out_dir: str | Path | None = None) -> Path:
    """``league.md`` with its figures (``league_exploitability.png``, ``league_payoff.png``,
    ``league_payoff_shots.png`` with probes) and the whole payoff matrix
    (``league_payoff.csv``) from a finished league's folder; returns the Markdown's path."""
    import json

    from penaltyzoo.analysis.report import _h, _img, _p, _table, payoff_heatmap, render_markdown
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
    blocks = [_h(1, f"League `{s['config']}`"), _list_block(header_lines(s["provenance"]))]
    blocks.append(_p(
        f"{s['generations']} generations, {s['trials']} trials, {s['entries']} frozen entries. "
        "Payoffs are keeper save rates counting every non-goal (a miss counts for the keeper). "
        "Exploitability = how far the best-responding entry of the other population moves the "
        "save rate past the league's Nash value."))
    blocks.append(_h(2, "Headline"))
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
    blocks.append(_p(
        "A frozen snapshot is a pure strategy (a DQN keeper plays greedily once frozen, a bandit "
        "kicker takes its best shot). In a game without a pure saddle point every pure keeper "
        "has a shot it cannot stop, and its exploitability is the whole value; what a league "
        "can make unexploitable is its mixture, so both are tracked below."))
    blocks.append(_p("Nash mixtures of the league (entries with weight > 0):"))
    mix = pd.DataFrame(
        [{"population": "keeper", **r} for r in s["keeper_mixture"]]
        + [{"population": "kicker", **r} for r in s["kicker_mixture"]])
    if not mix.empty:
        mix["weight"] = mix["weight"].map(lambda w: f"{w:.3f}")
    blocks.append(_table(mix))

    blocks.append(_h(2, "Over the run"))
    hist = s["history"]
    learners = list(dict.fromkeys(k.split(".")[0] for r in hist for k in r
                                  if k.endswith(".exploitability")))
    keepers = [name for name in learners if any(f"{name}.worst_case_all" in r
                                                and not math.isnan(r[f"{name}.worst_case_all"])
                                                for r in hist)]
    fig = _plot_history(hist, keepers, learners, out / "league_exploitability.png")
    blocks.append(_img(fig.name, "Left: the league's value, the guaranteed save rate of its "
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
    blocks.append(_p("Per generation at which entries joined: the league then (keepers x "
                     "kickers in the pool), its value, what its keeper mixture guarantees; each "
                     "learner's latest snapshot, its exploitability, for keepers the save rate "
                     "against the Nash kickers and the side bias (save rate left - right on "
                     "target, Fisher's test) over its evaluation matches."))
    blocks.append(_table(pd.DataFrame(table_rows)))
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
        blocks.append(_p(" ".join(said)))

    blocks.append(_h(2, "Payoff matrix"))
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
    blocks.append(_p(f"The whole matrix ({len(pay['keepers'])} keepers x "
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
        blocks.append(_img(heat.name, f"Keeper save rate against {what} (n = trials)"))
        cells = sub.rate.map(lambda v: "" if pd.isna(v) else f"{100 * v:.0f}%") + sub.n.map(
            lambda k: f" ({k})")
        cells.insert(0, "keeper", cells.index)
        blocks.append(_table(cells.reset_index(drop=True)))

    blocks.append(_h(2, "Ratings"))
    ratings = pd.DataFrame(s["ratings"])
    bt = pd.DataFrame(s["bradley_terry"]).rename(columns={"elo": "bradley_terry_elo"})
    if not ratings.empty:
        ratings = ratings.merge(bt, on=["player", "population"], how="left")
        top = ratings.groupby("population", sort=False).head(8)
        ratings = ratings[ratings.index.isin(top.index) | ~ratings["frozen"].astype(bool)]
        for c in ("mu", "sigma", "ordinal", "bradley_terry_elo"):
            ratings[c] = ratings[c].map(lambda v: "" if pd.isna(v) else f"{v:.1f}")
    blocks.append(_p("OpenSkill (Plackett-Luce unless configured), updated trial by trial as "
                     "matches were applied; learners drift, frozen entries do not. Bradley-Terry: "
                     "the batch fit of the payoff matrix (Elo scale, mean 1500). The top 8 of "
                     "each population by ordinal (mu - 3 sigma) and the learners; every player "
                     "is in summary.json."))
    blocks.append(_table(ratings.reset_index(drop=True)))
    if "scenario_check" in s:
        blocks += _scenario_blocks(s["scenario_check"])
    if h.get("latest_keeper"):
        from penaltyzoo.analysis.report import present
        from penaltyzoo.analysis.tables import side_table

        rows = records[(records["keeper"] == h["latest_keeper"]) & (records["kind"] == "eval")]
        blocks.append(_h(2, f"Sides of the latest keeper `{h['latest_keeper']}`"))
        blocks.append(_p(h.get("latest_keeper_side_bias") or ""))
        blocks.append(_table(present(side_table(rows))))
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
    from penaltyzoo.analysis.report import _Block

    return _Block("list", items=tuple(line[2:] if line.startswith("- ") else line
                                      for line in items))


def _scenario_blocks(c: Mapping[str, Any]) -> list:
    from penaltyzoo.analysis.report import _h, _p, _table

    rate = pd.DataFrame(c["rate"], index=c["keepers"], columns=c["kickers"])
    table = rate.map(lambda v: f"{100 * v:.0f}%")
    table.insert(0, "keeper", table.index)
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
        _h(2, f"The `{c['scenario']}` scenario, measured with scripted players"),
        _p(f"The oracle keeper and oracles that guess a side during the run-up (guess[+y]: "
           f"toward +y m) against every pure shot of the scenario (angle deg, power) and the "
           f"thesis's spread kicker, {c['trials_per_pair']} trials a pair; keeper non-goal "
           "rate."),
        _table(table.reset_index(drop=True)),
        _p("Miss rate (wide or post) per kicker: " + ", ".join(
            f"{k} {100 * m:.0f}%" for k, m in miss.items())),
        _p(f"Nash value {100 * c['value']:.1f}%: keeper mixture {keep_mix}; kicker mixture "
           f"{kick_mix}. The best pure keeper (`{k_name}`) guarantees only "
           f"{100 * k_worst:.1f}%, the best pure kicker (`{c_name}`) concedes "
           f"{100 * c_worst:.1f}%: **{mixed}**."),
    ]
