"""Each deep learner's best-response gap, generation by generation: for every snapshot of a
``psro`` learner that trains on batched games (``deep-keeper``, ``deep-kicker``), its rate
against the mixture it was trained against (the generation before it was frozen), less the
exact best response's rate against the same mixture.

* a keeper snapshot: its save rate against the kicker mixture, from the evaluation matches,
  less the exact keeper best response's (every blind run-up then the oracle,
  :func:`penaltyzoo.league.equilibrium.exact_keeper.keeper_best_response`) against the
  mixture's shots (each kicker entry's evaluated shot distribution, weighted, each trial's
  shot matched to the nearest shot of the table, as the grid's response reads them: a kicker
  off the table, ``spread``, is answered as its nearest table shots), measured on ``fresh``
  trials that did not choose it;
* a kicker snapshot: its goal rate against the keeper mixture, less the best pure shot's (the
  exact best response of a kicker that cannot see the keeper), from the league's held-out
  probe shots (``probe_shots``) against the same keepers.  That choice and its value come
  from the same probe trials, so the best shot's rate leans high by up to its noise.

Where the kicker may wait (``watching``) the exact responses of that game are not here; the
rows then say so (``exact`` None) and keep the learners' own rates.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.report_kit import Block, heading, paragraph, table
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.actions import shot_label
from penaltyzoo.league.equilibrium.exact_game import ExactGame
from penaltyzoo.league.equilibrium.exact_keeper import keeper_best_response
from penaltyzoo.league.reports.report_equilibrium import shot_distribution
from penaltyzoo.league.run.config import LeagueConfig
from penaltyzoo.league.run.league_state import LeagueState

DEEP_SPECS = ("deep-keeper", "deep-kicker")


def _save_rate(payoff: Mapping[str, Any], keeper: str, kicker: str) -> float:
    i, j = payoff["keepers"].index(keeper), payoff["kickers"].index(kicker)
    return payoff["saves"][i][j] / payoff["n"][i][j]


def keeper_row(game: ExactGame | None, payoff: Mapping[str, Any], records: pd.DataFrame,
               name: str, mix: Mapping[str, float], fresh: int, seed: int) -> dict[str, Any]:
    """A keeper snapshot's save rate against ``mix`` and the exact keeper response's."""
    rate = sum(w * _save_rate(payoff, name, c) for c, w in mix.items())
    row: dict[str, Any] = {"rate": rate, "exact": None, "interval": None, "response": None}
    if game is None:
        return row
    labels = [shot_label(a.angle, a.power) for a in game.kicker_actions]
    shots = sum(w * shot_distribution(records, c, labels) for c, w in mix.items())
    response = keeper_best_response(game, shots, seed=derive_seed(seed, "deep-gap", name),
                                    fresh=fresh, start=4)
    row.update(exact=response.value, interval=response.interval,
               response="".join(str(a) for a in response.sequence) + "+oracle")
    return row


def kicker_row(payoff: Mapping[str, Any], probes: list[str], name: str,
               mix: Mapping[str, float]) -> dict[str, Any]:
    """A kicker snapshot's goal rate against ``mix`` and the best probe shot's."""
    def goals(kicker: str) -> float:
        return sum(w * (1.0 - _save_rate(payoff, k, kicker)) for k, w in mix.items())

    rates = {p: goals(p) for p in probes}
    best = max(rates, key=rates.get) if rates else None
    return {"rate": goals(name), "exact": rates.get(best), "interval": None, "response": best}


def deep_gap_rows(cfg: LeagueConfig, summary: Mapping[str, Any], state: LeagueState,
                  records: pd.DataFrame, fresh: int = 4000, seed: int = 0
                  ) -> list[dict[str, Any]]:
    """One row per snapshot of a deep psro learner (the module docstring)."""
    env = cfg.resolved_env()
    deep = {m.name for m in (*cfg.keepers, *cfg.kickers) if m.learner and m.spec in DEEP_SPECS}
    game = None if env.get("kicker_may_wait") else ExactGame(env)
    payoff = summary["payoff"]
    probes = [e.name for e in state.entries if e.source == "probe_shots"]
    rows = []
    for learner, noted in state.training_mixtures.items():
        if learner not in deep:
            continue
        by_generation = {m["generation"]: m["mixture"] for m in noted}
        for e in state.entries:
            mix = by_generation.get(e.generation - 1)
            if e.source != learner or mix is None:
                continue
            row = (keeper_row(game, payoff, records, e.name, mix, fresh, seed)
                   if e.population == "keeper" else kicker_row(payoff, probes, e.name, mix))
            gap = None if row["exact"] is None else row["rate"] - row["exact"]
            rows.append({"learner": learner, "population": e.population, "snapshot": e.name,
                         "generation": e.generation, "mixture": mix, "gap": gap, **row})
    return rows


def deep_gap_blocks(rows: list[dict[str, Any]]) -> list[Block]:
    """The report's section (none without deep psro learners)."""
    if not rows:
        return []
    shown = [{"snapshot": r["snapshot"], "generation": r["generation"],
              "trained against": ", ".join(f"{k} {numbers.rate(w, 0)}" for k, w in sorted(
                  r["mixture"].items(), key=lambda kv: -kv[1])),
              "its rate": numbers.rate(r["rate"]),
              "exact best response": ("not computed (watching)" if r["exact"] is None else
                                      f"{r['response']} {numbers.rate(r['exact'])}"),
              "gap": "" if r["gap"] is None else numbers.points(r["gap"])}
             for r in rows]
    return [heading(2, "Deep learners: best-response gap by generation"),
            paragraph("Each snapshot of a deep PSRO learner against the mixture it trained "
                      "against: its save rate (a keeper) or goal rate (a kicker), from the "
                      "evaluation matches, less the exact best response's against the same "
                      "mixture (the keeper's: every blind run-up then the oracle, measured "
                      "on fresh trials; the kicker's: the best held-out probe shot). A gap "
                      "near 0 is a learner that finds the best response."),
            table(pd.DataFrame(shown))]


def worst_gap(rows: list[dict[str, Any]], population: str) -> float | None:
    """The most negative gap of ``population``'s rows (None if none was computed)."""
    gaps = [r["gap"] for r in rows if r["population"] == population and r["gap"] is not None]
    return float(np.min(gaps)) if gaps else None
