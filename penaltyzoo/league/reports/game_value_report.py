"""A measured game's value in words and tables
(:class:`penaltyzoo.league.game.game_solution.GameValue` and the checks of
:mod:`penaltyzoo.league.game.value_checks`), as report blocks: ``docs/scenarios.md`` is made of
them, and the league report can call :func:`game_value_blocks` with a saved measurement
(:func:`load_game_values`)."""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.report_kit import Block, bullets, heading, paragraph, table
from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.league.game.game_solution import GameValue
from penaltyzoo.league.game.timed_grid import describe

ARGUMENT = (
    "Why no keeper can do much better than `V_grid`: until the ball is struck the keeper sees "
    "nothing that depends on the shot (the kick is hidden during the run-up), so whatever it "
    "does then is a plan fixed in advance, possibly drawn at random; all that plan decides is "
    "where the keeper is and how fast it moves when the ball is struck, which the grid's "
    "plans span (every dash, held for every number of the blind cycles). After the kick the "
    "oracle steers, each cycle, to where the ball's line meets its own, which is the physical "
    "limit of a reaction. So `V_grid` is what scripted play guarantees, a lower bound on the "
    "game's value, and against the grid's Nash kicker no keeper should save much more than "
    "`V_grid`: the checks below test that with a finer family of plans (dashing late, still "
    "moving at the kick) and with a DQN keeper trained from scratch against that kicker.")


WATCHING_ARGUMENT = (
    "Here the kicker may wait, so neither side's grid is all its play. The keeper's is as in "
    "a blind run-up: the keeper sees nothing that depends on the kicker's choice until the "
    "ball is struck (the kicker's waits show nothing), so its plans span what it can do, and "
    "the oracle's reaction is the limit after. The kicker's grid is its timed strategies, not "
    "every rule from what it sees to when and where it shoots, so `V_grid` may overstate what "
    "the keeper guarantees. The checks below test both sides: the finer family of keeper "
    "plans against the grid's Nash kicker, and a learning kicker that watches (`watcher`), "
    "trained from scratch against the grid's Nash keeper, which should not score much more "
    "than `1 - V_grid` against it.")


def _mix(weights: Mapping[str, float]) -> str:
    return ", ".join(f"{k} {numbers.rate(w)}"
                     for k, w in sorted(weights.items(), key=lambda kv: -kv[1]) if w > 1e-3)


def matrix_frame(gv: GameValue) -> pd.DataFrame:
    """The save rates in percent, keepers x shots, with the Nash weights of each side."""
    rate = (100 * gv.rate).round(1)
    rate.insert(0, "Nash", [numbers.rate(gv.keeper_mix[k]) if gv.keeper_mix[k] > 1e-3 else ""
                            for k in gv.keepers])
    rate.columns = [c.replace("shot", "") for c in rate.columns]
    out = rate.reset_index()
    nash = ["Nash", ""] + [numbers.rate(gv.kicker_mix[c]) if gv.kicker_mix[c] > 1e-3 else ""
                           for c in gv.kickers]
    misses = ["misses", ""] + [numbers.rate(m) for m in gv.misses.sum(axis=0) / gv.n.sum(axis=0)]
    return pd.concat([out.astype(str), pd.DataFrame([nash, misses], columns=out.columns)],
                     ignore_index=True)



def _saves(counts: dict[str, int]) -> tuple[float, float, float]:
    """A check's save rate and its Wilson interval, from its ``saves`` and ``trials``."""
    lo, hi = wilson_interval(counts["saves"], counts["trials"])
    return counts["saves"] / counts["trials"], lo, hi

def _check_lines(checks: Mapping[str, Any], gv: GameValue) -> list[str]:
    lines = []
    late = checks.get("late")
    if late:
        label, n, saves = late["confirmed"]
        lo, hi = wilson_interval(saves, n)
        lines.append(f"the finer family, every dash held for the last 1 to {late['blind']} "
                     f"blind cycles (still moving at the kick), {len(late['rows'])} plans "
                     f"against the grid's Nash kicker, {numbers.count(late['trials'])} trials "
                     f"each: the best, "
                     f"{label}, played again on fresh seeds ({n} trials), saves "
                     f"{numbers.rate_interval(saves / n, lo, hi)}, "
                     f"{numbers.points(saves / n - gv.value)} against `V_grid`")
    watcher = checks.get("watcher")
    if watcher:
        e = watcher["eval"]
        rate, lo, hi = _saves(e)
        lines.append(f"a {watcher['kicker']} kicker trained from scratch against the grid's "
                     f"Nash keeper for {numbers.count(watcher['train_trials'])} trials, then "
                     f"{numbers.count(e['trials'])} "
                     f"greedy trials: the keeper saves {numbers.rate_interval(rate, lo, hi)}, "
                     f"{numbers.points(rate - gv.value)} against `V_grid`")
    dqn = checks.get("dqn")
    if dqn:
        e = dqn["eval"]
        rate, lo, hi = _saves(e)
        lines.append(f"a {dqn['keeper']} keeper trained from scratch against the grid's Nash "
                     f"kicker for {numbers.count(dqn['train_trials'])} trials "
                     f"({dqn['observation']} "
                     f"observation, the settings of {dqn['settings']}), then "
                     f"{numbers.count(e['trials'])} "
                     f"greedy trials: it saves {numbers.rate_interval(rate, lo, hi)}, "
                     f"{numbers.points(rate - gv.value)} against `V_grid`")
        lines.append("its save rate over training, per stretch of "
                     f"{numbers.count(dqn['curve'][0][0])} trials: "
                     + ", ".join(numbers.rate(s / n, 0) for n, s in dqn["curve"]))
    return lines


def game_value_blocks(gv: GameValue, configs: Sequence[str] = (), level: int = 2
                      ) -> list[Block]:
    """Blocks for one measured game: the value, the mixtures, the pure strategies, the matrix,
    and the checks of the value."""
    lo, hi = gv.value_interval
    blind = gv.env.get("run_up_cycles", 0) + 1
    late = (f" or for the last 1 to {blind - 1} of them (`@start`)"
            if any("@" in k for k in gv.keepers) else "")
    used = f" (used by {', '.join(f'`{c}`' for c in configs)})" if configs else ""
    head = [heading(level, f"`{gv.name}`{used}"),
            paragraph(f"`V_grid` = **{numbers.rate_interval(gv.value, lo, hi)}**: the value of the "
                      f"matrix game of {len(gv.keepers)} scripted keepers (the oracle, and each "
                      f"dash held for 1 to {blind} cycles from the start of the run-up"
                      f"{late}, then the oracle) against "
                      f"{describe(len(gv.kickers), gv.env)}; {numbers.count(gv.trials)} trials "
                      f"in {gv.rounds} "
                      f"rounds, each cell played "
                      f"until its 95% Wilson interval's half-width was at most "
                      f"{numbers.points(gv.half_width, signed=False)} (widest: "
                      f"{numbers.points(gv.max_half_width, 2, signed=False)}); the interval is "
                      "the 2.5-97.5 "
                      f"percentiles of {gv.draws} bootstrap resamples over cells; seed "
                      f"{gv.seed}. Save rate: every trial that is not a goal counts for the "
                      "keeper (misses too).")]
    kg, cg = gv.keeper_pure_gap, gv.kicker_pure_gap
    facts = [f"the keeper's Nash mixture: {_mix(gv.keeper_mix)}",
             f"the kicker's Nash mixture: {_mix(gv.kicker_mix)}",
             f"the best pure keeper, {gv.best_pure_keeper[0]}, guarantees "
             f"{numbers.rate(gv.best_pure_keeper[1])}: "
             f"{numbers.points_interval(*kg, signed=False)} below the value",
             f"the best pure kicker, {gv.best_pure_kicker[0]}, concedes "
             f"{numbers.rate(gv.best_pure_kicker[1])}: "
             f"{numbers.points_interval(*cg, signed=False)} above the value",
             "neither side has a pure best strategy (both gaps' intervals above 0)" if gv.mixed
             else "one side's best pure strategy is within the interval of the value: the game "
                  "is not clearly mixed"]
    column = "kicker" if gv.env.get("kicker_may_wait") else "shot"
    blocks = head + [bullets(facts), paragraph(f"Save rates (%), keeper x {column} "
                                               "(`[aim, power]`), with each side's Nash "
                                               "weights:"),
                     table(matrix_frame(gv))]
    lines = _check_lines(gv.checks, gv)
    if lines:
        argument = WATCHING_ARGUMENT if gv.env.get("kicker_may_wait") else ARGUMENT
        blocks += [paragraph(argument), bullets(lines)]
    return blocks


def load_game_values(path: str | Path) -> dict[str, GameValue]:
    """The measured games of a JSON file written by ``penaltyzoo game-value``, by name."""
    data = json.loads(Path(path).read_text(encoding="utf-8"))
    return {name: GameValue.from_dict(d) for name, d in data["games"].items()}
