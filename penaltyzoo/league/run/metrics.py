"""A league's numbers: its matrix game, headline figures, history and summary, computed from
its state (entries and payoff counts) and records.  The running league computes them here;
the report (:mod:`penaltyzoo.league.reports.report`) only reads what the league saved.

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
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.gametheory import (
    best_response_gain,
    bradley_terry,
    payoff_matrix,
    solve_zero_sum,
)
from penaltyzoo.analysis.tables import side_bias
from penaltyzoo.core.provenance import provenance
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.game.scenario_check import check_scenario
from penaltyzoo.league.run.league_state import LeagueState
from penaltyzoo.play.records import read_records


def _frames(payoff: Mapping[str, Mapping[str, Sequence[int]]], keepers: Sequence[str],
            kickers: Sequence[str]) -> tuple[pd.DataFrame, pd.DataFrame, pd.DataFrame]:
    """(rate, n, saves) keepers x kickers from ``payoff[keeper][kicker] = [n, saves]``."""
    # filled as arrays, then framed once: a frame's cell-by-cell .loc costs ~1 ms a cell, and
    # this runs at every commit of the coordinator (serial)
    rows, cols = list(keepers), list(kickers)
    counts = np.zeros((2, len(rows), len(cols)), dtype=np.int64)
    for i, k in enumerate(rows):
        row = payoff.get(k, {})
        for j, c in enumerate(cols):
            cell = row.get(c)
            if cell:
                counts[:, i, j] = int(cell[0]), int(cell[1])
    index, columns = pd.Index(rows, name="keeper"), pd.Index(cols, name="kicker")
    n = pd.DataFrame(counts[0], index=index, columns=columns)
    saves = pd.DataFrame(counts[1], index=index, columns=columns)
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
    # held-out entries face the league: their rows and columns against the league's members
    full, _, _ = _frames(payoff, list(rate.index) + names("keeper", False),
                         list(rate.columns) + names("kicker", False))
    # the guaranteed save rate of the keeper mixture against every kicker evaluated so far
    every = full.loc[list(rate.index)].dropna(axis=1)
    out["keeper_mix_worst_case_all"] = float(
        (keeper_mix.reindex(every.index).to_numpy() @ every.to_numpy()).min())
    game = _Game(rate, full, keeper_mix, kicker_mix, value)
    for learner in tracked:
        mine = [e for e in entries if _get(e, "source") == learner and alive(e)]
        if not mine:
            continue
        latest = max(mine, key=lambda e: (_get(e, "generation"), _get(e, "version") or 0))
        measured = game.exploitability(_get(latest, "name"), _get(latest, "population"))
        if measured is not None:
            out["tracked"][learner] = {"entry": _get(latest, "name"),
                                       "population": _get(latest, "population"),
                                       "generation": int(_get(latest, "generation")),
                                       **measured}
    return out


@dataclass(frozen=True)
class _Game:
    """A solved league game: the pool's rates, every evaluated rate (``full``, held-out
    entries included), the Nash mixtures and the value."""

    rate: pd.DataFrame
    full: pd.DataFrame
    keeper_mix: pd.Series
    kicker_mix: pd.Series
    value: float

    def exploitability(self, name: str, population: str) -> dict[str, float] | None:
        """How entry ``name`` fares against the league: the best response's gain over the
        value, its worst cases and its rate against the other side's Nash mixture; None
        while a pair of it is not evaluated yet."""
        rate, full = self.rate, self.full
        if population == "keeper":
            row = full.loc[[name], list(rate.columns)] if name in full.index else None
            if row is None or row.isna().to_numpy().any():
                return None
            gain = best_response_gain(row, i_row=name, value=self.value)
            worst = float(row.to_numpy().min())
            worst_all = float(full.loc[name].dropna().min())
            # how it fares against the league's equilibrium kickers (the value, for a Nash
            # keeper; less for a keeper the equilibrium would not play)
            vs_nash = float(row.to_numpy()[0] @ self.kicker_mix.reindex(rate.columns).to_numpy())
        else:
            col = full.loc[list(rate.index), [name]] if name in full.columns else None
            if col is None or col.isna().to_numpy().any():
                return None
            gain = best_response_gain(col, j_col=name, value=self.value)
            worst = float(col.to_numpy().max())
            worst_all = math.nan
            vs_nash = float(self.keeper_mix.reindex(rate.index).to_numpy() @ col.to_numpy()[:, 0])
        return {"exploitability": _clean(gain), "worst_case": worst,
                "worst_case_all": worst_all, "vs_nash": vs_nash}


def league_payoff(run_dir: str | Path) -> Any:
    """A league folder's payoff matrix (:class:`penaltyzoo.analysis.gametheory.Payoff`: save
    rate, trials and non-goals, keepers x kickers) from its evaluation matches."""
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


def summary_text(state: LeagueState, cfg: Any, metrics: Mapping[str, Any]) -> str:
    """The periodic summary ``penaltyzoo league`` prints, from the league's committed state:
    progress, value, exploitability, the top of the ratings."""
    done = state.stage == "done"
    head = (f"[{cfg.name}] " + ("done" if done else
                                f"generation {state.generation}/{cfg.league.generations}")
            + f": {state.trial} trials, {len(state.entries)} entries")
    lines = [head]
    if metrics.get("value") is not None:
        parts = [f"league value (save rate) {numbers.rate(metrics['value'])}"]
        for population in ("keeper", "kicker"):
            e = metrics.get(f"latest_{population}_exploitability")
            if e is not None:
                parts.append(f"latest {population} {metrics[f'latest_{population}']} "
                             f"exploitability {numbers.points(e, signed=False)}")
        lines.append("  " + "; ".join(parts))
    for population in ("keeper", "kicker"):
        top = state.ratings.top(population, cfg.ratings.top_k)
        ranked = ", ".join(f"{r.player} {numbers.rating(r.ordinal)} ({numbers.rating(r.mu)}"
                           f"±{numbers.decimal(r.sigma, 2)})" for r in top.itertuples())
        lines.append(f"  top {population}s by ordinal, mu - 3 sigma (mu±sigma): {ranked}")
    return "\n".join(lines)


# --------------------------------------------------------------------------- the summary


def _side_bias(df: pd.DataFrame, keeper: str) -> dict[str, Any]:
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


def summarise(run_dir: Path, cfg: Any, state: LeagueState, seed: int, command: str = "",
              backend: Any = None) -> dict[str, Any]:
    """The league's summary.json: headline numbers, mixtures, exploitability over the run,
    ratings (OpenSkill and the batch Bradley-Terry fit), provenance."""
    entries, payoff = state.entries, state.payoff
    records = read_records(run_dir)
    game = league_game(entries, payoff, _tracked_learners(cfg))
    keepers = [e.name for e in entries if e.population == "keeper"]
    kickers = [e.name for e in entries if e.population == "kicker"]
    _, n, saves = _frames(payoff, keepers, kickers)
    bt_keep, bt_kick = bradley_terry(saves, n)
    summary: dict[str, Any] = {
        "config": cfg.name, "seed": seed, "run_dir": str(run_dir), "status": state.stage,
        "generations": state.generation, "trials": state.trial,
        "entries": len(entries), "headline": _headline(game, cfg, records),
        "held_out": _held_out(game, cfg, records),
        "keeper_mixture": [{"entry": k, "weight": w} for k, w in
                           game.get("keeper_mix", {}).items() if w > 1e-6],
        "kicker_mixture": [{"entry": k, "weight": w} for k, w in
                           game.get("kicker_mix", {}).items() if w > 1e-6],
        "history": history(entries, payoff, cfg, records),
        "ratings": state.ratings.table().to_dict("records"),
        "bradley_terry": [{"player": k, "population": "keeper", "elo": float(v)}
                          for k, v in bt_keep.items()]
        + [{"player": k, "population": "kicker", "elo": float(v)} for k, v in bt_kick.items()],
        "payoff": {"keepers": keepers, "kickers": kickers,
                   "n": n.to_numpy().tolist(), "saves": saves.to_numpy().tolist()},
        "learner_stats": state.learner_stats,
        "wall_seconds": state.wall_seconds,
        "interruptions": state.interruptions,
        "preset": raw_env(**cfg.resolved_env()).preset.as_dict(),
        "provenance": provenance(command, seed),
    }
    if cfg.scenario and cfg.report.scenario_check_trials > 0:
        summary["scenario_check"] = scenario_check_summary(
            cfg.scenario, cfg.report.scenario_check_trials, seed, backend)
    return summary


def _headline(game: Mapping[str, Any], cfg: Any, records: pd.DataFrame) -> dict[str, Any]:
    """The league's value and the main learners' latest entries: exploitability, worst cases,
    rate against the Nash mixture and, for the keeper, its side bias."""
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
    return headline


def _held_out(game: Mapping[str, Any], cfg: Any, records: pd.DataFrame) -> list[dict[str, Any]]:
    """The held-out learners' latest entries, measured against the league."""
    held_out = []
    for m in (*cfg.keepers, *cfg.kickers):
        t = game.get("tracked", {}).get(m.name)
        if m.learner and not m.in_pool and t:
            item = {"learner": m.name, **t}
            if t["population"] == "keeper":
                item["side_bias"] = _side_bias(records, t["entry"]).get("verdict")
            held_out.append(item)
    return held_out


def scenario_check_summary(name: str, trials: int, seed: int, backend: Any = None
                           ) -> dict[str, Any]:
    """:func:`penaltyzoo.league.game.scenario_check.check_scenario` as plain data."""
    c = check_scenario(name, trials, seed, backend=backend)
    return {"scenario": name, "trials_per_pair": trials, "keepers": list(c.rate.index),
            "kickers": list(c.rate.columns), "rate": c.rate.to_numpy().tolist(),
            "miss_rate": [float(x) for x in c.miss_rate], "value": c.value,
            "keeper_mix": [float(x) for x in c.keeper_mix],
            "kicker_mix": [float(x) for x in c.kicker_mix],
            "best_pure_keeper": list(c.best_pure_keeper),
            "best_pure_kicker": list(c.best_pure_kicker), "mixed": c.mixed}
