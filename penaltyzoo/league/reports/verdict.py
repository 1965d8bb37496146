"""A finished league's numbers in words: what its value and exploitability mean, set beside the
scenario's value without learning (``V_grid``, measured by ``penaltyzoo game-value`` and shipped
with the package in ``penaltyzoo/data/game_values/``).  ``penaltyzoo league`` prints these lines
and the report opens with them, so that no one has to guess whether "exploitability 0.000" is
broken or perfect.
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from pathlib import Path
from typing import Any

from penaltyzoo.analysis import numbers
from penaltyzoo.league.game.game_solution import GameValue
from penaltyzoo.league.game.game_value import game_of
from penaltyzoo.league.reports.game_value_report import load_game_values

# the measured games that ship with the package (package data, so that an installed wheel has
# them too), the first that holds a game its reference: contested's, then watching's, whose finer
# plan family (``--family both``, the late dashes a watching kicker sees late or not at all)
# contains the other and is the value a keeper can guarantee there
SHIPPED_NAMES = ("scenarios.json", "watching-both.json", "watching.json")
GAME_VALUES = Path(__file__).resolve().parents[2] / "data" / "game_values"
SHIPPED = GAME_VALUES / "scenarios.json"
# a measurement of the user's own (``penaltyzoo game-value`` run in the working directory writes
# docs/NAME.json) comes before the shipped one
REFERENCE_PATHS = (*(Path("docs") / n for n in SHIPPED_NAMES),
                   *(GAME_VALUES / n for n in SHIPPED_NAMES))
# how close to V_grid a league's Nash keeper should come (issue 12's target for league-small)
NEAR = 0.05


def reference_value(env_kwargs: Mapping[str, Any],
                    paths: Iterable[str | Path] = REFERENCE_PATHS) -> GameValue | None:
    """The measured ``V_grid`` of the game ``env_kwargs`` plays, from the first of ``paths``
    that holds it (the same options, less what only a learner reads; by default the working
    directory's docs/, then the shipped ones, :data:`SHIPPED_NAMES` in :data:`GAME_VALUES`);
    None if none does."""
    game = game_of(env_kwargs)
    for path in paths:
        path = Path(path)
        if not path.is_file():
            continue
        try:
            values = load_game_values(path)
        except (ValueError, KeyError, TypeError):
            continue
        for gv in values.values():
            if game_of(gv.env) == game:
                return gv
    return None


def _pct(x: float) -> str:
    return numbers.rate(x)


def _points(x: float) -> str:
    """A gap whose direction the words say: unsigned."""
    return numbers.points(abs(x), signed=False)


def shipped_doc(gv: GameValue) -> str:
    """Where the shipped docs show ``gv``'s game (the first of :data:`SHIPPED_NAMES` for it)."""
    return "docs/watching-both.md" if gv.env.get("kicker_may_wait") else "docs/scenarios.md"


def _nash_keeper(h: Mapping[str, Any], gv: GameValue | None) -> list[str]:
    guaranteed = h.get("keeper_mix_worst_case_all")
    if guaranteed is None:
        return []
    # a kicker that may wait is probed with its timed strategies (state.initial_state)
    probed = ("timed strategy" if gv is not None and gv.env.get("kicker_may_wait")
              else "pure shot")
    lines = [f"Against every kicker evaluated (the pool's, held-out ones and every {probed} "
             f"the league probed), the league's Nash keeper guarantees {_pct(guaranteed)}: a "
             f"kicker from outside the league can take {_points(h['value'] - guaranteed)} off "
             "the league's value."]
    if gv is not None:
        lo, hi = gv.value_interval
        gap = gv.value - guaranteed
        where = (f"{_points(gap)} above it" if gap < 0 else
                 f"{_points(gap)} short of it, within {_points(NEAR)}" if gap <= NEAR else
                 f"{_points(gap)} short of it")
        lines.append(f"Without learning, scripted run-up plans mixed at Nash guarantee "
                     f"V_grid = {numbers.rate_interval(gv.value, lo, hi)} in this game "
                     f"(`{gv.name}`, {shipped_doc(gv)}): the league's Nash keeper is {where}. "
                     "Its guarantee is read from the league's own evaluation trials, which "
                     "also chose its mixture, so it leans high; `penaltyzoo league-eval "
                     f"RUN_DIR` measures it again on fresh trials against every {probed} and "
                     "independent best responses (NashConv).")
    else:
        lines.append("This game's value without learning (V_grid) is not measured: run "
                     "`penaltyzoo game-value CONFIG` to set the league beside it.")
    return lines


def _latest(h: Mapping[str, Any]) -> list[str]:
    lines = []
    keeper = h.get("latest_keeper")
    if keeper and h.get("latest_keeper_worst_case") is not None:
        lines.append(f"The latest keeper {keeper} alone (a frozen keeper plays one pure "
                     f"strategy) saves {_pct(h['latest_keeper_vs_nash'])} against the league's "
                     f"Nash kicker but only {_pct(h['latest_keeper_worst_case'])} against the "
                     f"league kicker best against it: exploitability "
                     f"{_points(h['latest_keeper_exploitability'])}, what that kicker takes off "
                     "the league's value (0: the keeper is as hard to beat as the league's Nash "
                     "keeper).")
    kicker = h.get("latest_kicker")
    if kicker and h.get("latest_kicker_worst_case") is not None:
        lines.append(f"The latest kicker {kicker} alone concedes "
                     f"{_pct(h['latest_kicker_vs_nash'])} saves to the league's Nash keeper and "
                     f"{_pct(h['latest_kicker_worst_case'])} to the league keeper best against "
                     f"it: exploitability {_points(h['latest_kicker_exploitability'])}.")
    return lines


def verdict_lines(summary: Mapping[str, Any], gv: GameValue | None = None) -> list[str]:
    """The summary's headline in sentences (``gv``: the game's measured ``V_grid``)."""
    h = summary.get("headline", {})
    if h.get("value") is None:
        return ["The league has no complete payoff matrix yet: no value to report (every "
                "pair of frozen entries must be evaluated first)."]
    k = len(summary.get("payoff", {}).get("keepers", []))
    c = len(summary.get("payoff", {}).get("kickers", []))
    lines = [f"The league's value is {_pct(h['value'])}: the save rate of its keeper entries "
             f"against its kicker entries, each side mixed at Nash over its pool ({k} keeper and "
             f"{c} kicker entries evaluated; 0% would mean a league kicker scores every time, "
             "100% that a league keeper stops every shot of the league)."]
    return lines + _nash_keeper(h, gv) + _latest(h)
