"""The league report's sections on the equilibrium: the headline in words
(:mod:`penaltyzoo.league.reports.verdict`), the game's value without learning (``V_grid``, its
interval and mixtures), the NashConv of ``penaltyzoo league-eval`` when it has been run, and, for a
``psro`` league, each new keeper against the mixture it was trained against, beside the scripted
grid's best response to the same mixture.

The grid's best response to a mixture of kicker entries needs no new trials: a frozen kicker's
shots are the discrete shots of the scenario, so its shot distribution is read from its
evaluation records, and each plan's save rate against the mixture is its measured row of the
grid (penaltyzoo/data/game_values/scenarios.json) weighted by that distribution.  A grid
whose kickers are the timed strategies of a kicker that may wait (``watching``) cannot be read
that way (a trial's shot does not say when, or in answer to what, it was struck), so there the
estimate is not made.
"""

from __future__ import annotations

import json
import re
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.report_kit import Block, bullets, heading, paragraph, table
from penaltyzoo.league.equilibrium.exploitability import nash_conv_table
from penaltyzoo.league.game.game_solution import GameValue
from penaltyzoo.league.reports.exploitability_report import league_eval_blocks
from penaltyzoo.league.reports.game_value_report import game_value_blocks
from penaltyzoo.league.reports.verdict import verdict_lines
from penaltyzoo.league.run.folder_trust import read_trusted_state
from penaltyzoo.league.run.league_state import LeagueState

_SHOT = re.compile(r"shot\[([-+0-9.]+),([0-9.]+)\]")


def shot_distribution(records: pd.DataFrame, kicker: str, shots: Sequence[str]) -> np.ndarray:
    """The share of each of ``shots`` (grid labels, ``shot[+22.6,70]``) among ``kicker``'s
    evaluation trials, each trial's aim and power matched to the nearest shot."""
    grid = np.array([[float(a), float(p)] for a, p in (_SHOT.fullmatch(s).groups()
                                                      for s in shots)])
    rows = records[(records["kicker"] == kicker) & (records["kind"] == "eval")]
    if rows.empty:
        return np.full(len(shots), np.nan)
    shot = rows[["shot_angle_deg", "shot_power"]].to_numpy(dtype=float)
    nearest = np.argmin(np.abs(shot[:, None, :] - grid[None, :, :]).sum(axis=2), axis=1)
    return np.bincount(nearest, minlength=len(shots)) / len(rows)


def reads_shots(gv: GameValue) -> bool:
    """Whether ``gv``'s kickers are plain shots, so that a kicker entry's evaluation records
    give its distribution over them (not a waiting kicker's timed strategies)."""
    return all(_SHOT.fullmatch(k) for k in gv.kickers)


def grid_best_response(gv: GameValue, records: pd.DataFrame, mixture: Mapping[str, float]
                       ) -> tuple[str, float]:
    """The grid's best plan against a mixture of kicker entries, and its save rate."""
    rate = gv.rate
    shots = np.zeros(len(rate.columns))
    for kicker, w in mixture.items():
        shots += w * shot_distribution(records, kicker, list(rate.columns))
    vs = rate.to_numpy() @ shots
    best = int(np.nanargmax(vs))
    return str(rate.index[best]), float(vs[best])


def _rate(summary: Mapping[str, Any], keeper: str, kicker: str) -> float:
    pay = summary["payoff"]
    i, j = pay["keepers"].index(keeper), pay["kickers"].index(kicker)
    return pay["saves"][i][j] / pay["n"][i][j]


def best_responses(summary: Mapping[str, Any], state: LeagueState, records: pd.DataFrame,
                   gv: GameValue | None) -> list[dict[str, Any]]:
    """One row per snapshot of a psro keeper learner: the learner, the snapshot, the mixture it
    was trained against (in the generation before it was frozen), its save rate against it,
    and the grid's best plan against it with that plan's rate (None where the grid's kickers
    are not plain shots)."""
    rows = []
    for learner, noted in state.training_mixtures.items():
        by_generation = {m["generation"]: m["mixture"] for m in noted}
        for e in state.entries:
            mix = by_generation.get(e.generation - 1)
            if e.source != learner or e.population != "keeper" or mix is None:
                continue
            plan, best = (grid_best_response(gv, records, mix)
                          if gv is not None and reads_shots(gv) else (None, None))
            rows.append({"learner": learner, "keeper": e.name, "mixture": mix,
                         "rate": sum(w * _rate(summary, e.name, c) for c, w in mix.items()),
                         "grid_plan": plan, "grid_rate": best})
    return rows


def psro_rows(summary: Mapping[str, Any], state: LeagueState, records: pd.DataFrame,
              gv: GameValue | None) -> pd.DataFrame:
    """:func:`best_responses` as the report's table."""
    rows = []
    for r in best_responses(summary, state, records, gv):
        row = {"keeper": r["keeper"], "trained against": ", ".join(
            f"{k} {numbers.rate(w)}"
            for k, w in sorted(r["mixture"].items(), key=lambda kv: -kv[1])),
            "its save rate": numbers.rate(r["rate"])}
        if r["grid_plan"] is not None:
            row["grid's best response"] = f"{r['grid_plan']} {numbers.rate(r['grid_rate'])}"
        rows.append(row)
    return pd.DataFrame(rows)


def equilibrium_blocks(run_dir: Path, summary: Mapping[str, Any], records: pd.DataFrame,
                       gv: GameValue | None) -> list[Block]:
    """The sections, in report order."""
    state = read_trusted_state(run_dir)      # checked: the folder is untrusted
    blocks = [heading(2, "In words"), bullets(verdict_lines(summary, gv))]
    psro = psro_rows(summary, state, records, gv)
    if not psro.empty:
        blocks += [heading(2, "PSRO: each new keeper against the mixture it trained against"),
                   paragraph("Each generation the keeper learner trains against kickers drawn "
                             "by the kicker population's Nash mixture of the payoff matrix; "
                             "its snapshot's save rate against that mixture (from the "
                             "evaluation matches) beside the scripted grid's best plan against "
                             "the same mixture (the grid's rows weighted by each kicker's "
                             "evaluated shots). A good best-response learner comes close to the "
                             "grid's figure."), table(psro)]
    evaluated = run_dir / "league-eval.json"
    if evaluated.is_file():
        m = json.loads(evaluated.read_text(encoding="utf-8"))["measurements"]
        blocks += league_eval_blocks(m, nash_conv_table(m))
    if gv is not None:
        blocks += [heading(2, "The game's value without learning")]
        blocks += game_value_blocks(gv, level=3)
    return blocks
