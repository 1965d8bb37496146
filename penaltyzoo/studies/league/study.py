"""The league study (``results/league.md``): each meta-strategy of
:mod:`penaltyzoo.league.run.meta_strategy` run on a league config under several seeds at the same
trial budget, each league's Nash mixtures measured against independent best responses
(:func:`penaltyzoo.league.equilibrium.exploitability.measure_league`), and the figures set beside
the game's value without learning (``V_grid``, shipped in penaltyzoo/data/game_values/:
scenarios.json for ``contested``, watching-both.json for ``watching``,
:func:`penaltyzoo.league.reports.verdict.reference_value`).

    penaltyzoo league-study configs/league.toml --seeds 3

Every league and every measurement is kept under ``--runs``, so the command resumes where it
stopped.  A ``psro`` league snapshots its learners every generation (PSRO adds a policy each
iteration); every meta-strategy plays the same training trials.

Beside the measured NashConv, each league's curve over training is estimated without new
trials: at each generation, the grid's best plan against the league's Nash kicker then (the
grid's rows weighted by each kicker's evaluated shots) less the Nash keeper's worst save rate
against any evaluated kicker (every pure shot, with probes).
"""

from __future__ import annotations

from collections.abc import Callable, Sequence
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pandas as pd
from scipy import stats

from penaltyzoo.analysis import numbers
from penaltyzoo.core.provenance import run_commits
from penaltyzoo.league.equilibrium.exploitability import measure_league, nash_conv_table
from penaltyzoo.league.equilibrium.saved import SavedLeague
from penaltyzoo.league.game.game_solution import GameValue
from penaltyzoo.league.reports.report_equilibrium import (
    best_responses,
    grid_best_response,
    reads_shots,
)
from penaltyzoo.league.run.config import LeagueConfig, load_league_config
from penaltyzoo.league.run.coordinator import League
from penaltyzoo.league.run.meta_strategy import META_STRATEGIES
from penaltyzoo.league.run.metrics import league_game
from penaltyzoo.league.workers.backends import Backend
from penaltyzoo.play.records import read_records


@dataclass(frozen=True)
class Budget:
    """The measurement budget of each league (``penaltyzoo league-eval``'s options)."""

    shot_trials: int = 2000
    plan_trials: int = 2000
    mixture_trials: int = 4000
    dqn_trials: int | None = None        # None: what the league's main keeper learner had
    dqn_eval_trials: int = 2000
    fresh_trials: int | None = None      # None: as many as chose each best response


def study_config(path: str | Path, meta: str, seed: int, generations: int | None = None
                 ) -> LeagueConfig:
    """``path``'s league with meta-strategy ``meta`` and seed ``seed`` (and ``generations``,
    for a smaller study)."""
    base = load_league_config(path)
    overrides: dict[str, Any] = {"seed": seed, "name": f"{base.name}-{meta}",
                                 "matchmaking": {"meta_strategy": meta}}
    if meta == "psro":
        overrides["snapshots"] = {"every": 1}
    if generations is not None:
        overrides["league"] = {"generations": generations}
    return load_league_config(path, overrides)


def nash_conv_curve(league: SavedLeague, records: pd.DataFrame, gv: GameValue
                   ) -> list[dict[str, float]]:
    """The estimated NashConv after each generation an entry joined, against training trials
    so far (see the module's docstring); none for a grid of timed kickers (``watching``), whose
    columns a kicker's shots do not give (:func:`~.report_equilibrium.reads_shots`)."""
    if not reads_shots(gv):
        return []
    entries, payoff = league.state.entries, league.state.payoff
    train = records[records["kind"] == "train"]
    rows = []
    for g in sorted({e.generation for e in entries}):
        game = league_game(entries, payoff, upto=g)
        if not game:
            continue
        _, best = grid_best_response(gv, records, game["kicker_mix"])
        rows.append({"generation": g, "trials": int((train["generation"] < g).sum()),
                     "nash_conv": best - game["keeper_mix_worst_case_all"]})
    return rows


def response_gaps(league: SavedLeague, records: pd.DataFrame, summary: dict[str, Any],
                  gv: GameValue) -> list[dict[str, Any]]:
    """Each psro keeper snapshot's save rate against the mixture it trained against, beside
    the grid's best plan against the same mixture: how good a best response its learner is
    (:func:`~.report_equilibrium.best_responses`; none where the grid's kickers are timed)."""
    if not reads_shots(gv):
        return []
    return [{"learner": r["learner"], "keeper": r["keeper"], "rate": r["rate"],
             "grid_rate": r["grid_rate"], "gap": r["rate"] - r["grid_rate"]}
            for r in best_responses(summary, league.state, records, gv)]


def _row(cfg: LeagueConfig, meta: str, seed: int, run_dir: Path, t: dict[str, Any],
         summary: dict[str, Any]) -> dict[str, Any]:
    return {"config": cfg.name.removesuffix(f"-{meta}"), "scenario": cfg.scenario or "",
            "meta": meta, "seed": seed, "run_dir": str(run_dir),
            "trials": summary["trials"], "wall_seconds": summary.get("wall_seconds"),
            "league_value": summary["headline"]["value"],
            **{f"{k}{suffix}": t[k][part] for k in ("nash_conv", "kicker_best_response",
                                                      "keeper_best_response", "mixture_value",
                                                      "kicker_gain", "keeper_gain")
               for suffix, part in (("", "value"), ("_low", "low"), ("_high", "high"))}}


def run_league_study(configs: Sequence[str | Path], seeds: Sequence[int], runs: Path,
                     metas: Sequence[str] = META_STRATEGIES, generations: int | None = None,
                     budget: Budget = Budget(), backend: Backend | None = None,
                     reference: Callable[[LeagueConfig], GameValue | None] = lambda c: None,
                     progress: bool = True, command: str = "",
                     echo: Callable[[str], None] = print) -> dict[str, Any]:
    """Every (config, meta, seed) league, its measurements and its curve; resumes from
    ``runs``.  ``reference`` gives a config's measured ``V_grid`` (None: no curve).  Also the
    commits the leagues were trained at (each league's summary names the commit it finished
    at), for the report's header."""
    rows, curves, responses, summaries = [], [], [], []
    for path in configs:
        for meta in metas:
            if meta not in META_STRATEGIES:
                raise ValueError(f"unknown meta-strategy {meta!r}; valid: "
                                 f"{', '.join(META_STRATEGIES)}")
            for seed in seeds:
                cfg = study_config(path, meta, seed, generations)
                run_dir = runs / f"{cfg.name}-seed{seed}"
                summary = League(cfg, run_dir, progress=progress, command=command,
                                 backend=backend).run()
                summaries.append(summary)
                m = measure_league(run_dir, shot_trials=budget.shot_trials,
                                   plan_trials=budget.plan_trials,
                                   mixture_trials=budget.mixture_trials,
                                   dqn_trials=budget.dqn_trials,
                                   dqn_eval_trials=budget.dqn_eval_trials, seed=seed,
                                   fresh_trials=budget.fresh_trials,
                                   backend=backend, progress=progress)
                row = _row(cfg, meta, seed, run_dir, nash_conv_table(m), summary)
                rows.append(row)
                echo(f"{cfg.name} seed {seed}: NashConv "
                     f"{numbers.points(row['nash_conv'], signed=False)}, guaranteed "
                     f"{numbers.rate(row['kicker_best_response'])}")
                gv = reference(cfg)
                if gv is not None:
                    league, records = SavedLeague(run_dir), read_records(run_dir)
                    tag = {"config": row["config"], "meta": meta, "seed": seed}
                    curves += [{**tag, **c} for c in nash_conv_curve(league, records, gv)]
                    responses += [{**tag, **r}
                                  for r in response_gaps(league, records, summary, gv)]
    return {"rows": rows, "curves": curves, "responses": responses, "runs": str(runs),
            "run_commits": run_commits(summaries)}


def over_seeds(rows: pd.DataFrame, column: str,
               bounds: tuple[float, float] = (-np.inf, np.inf)) -> pd.DataFrame:
    """Mean and 95% t-interval over seeds of ``column``, per (config, meta), the interval cut
    to ``bounds``, the values the figure can take (a t-interval from 2 or 3 seeds is wide, and
    a save rate's must not run below 0 or above 100%)."""
    def one(x: pd.Series) -> pd.Series:
        x = x.dropna().to_numpy(dtype=float)
        n = len(x)
        half = (stats.t.ppf(0.975, n - 1) * x.std(ddof=1) / np.sqrt(n)) if n > 1 else np.nan
        low, high = np.clip([x.mean() - half, x.mean() + half], *bounds)
        return pd.Series({"mean": x.mean(), "low": low, "high": high,
                          "seeds": n, "min": x.min(), "max": x.max()})

    return rows.groupby(["config", "meta"], sort=False)[column].apply(one).unstack()
