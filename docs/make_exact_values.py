"""Writes docs/exact-values.json (the measurement) and docs/exact-values.md (its page): each
league scenario's value and both sides' equilibrium strategies from exact best responses, the
double oracle of penaltyzoo.league.equilibrium.exact_solution (every blind 6-cycle run-up of
the keeper then the oracle; the kicker's best pure shot, or in ``watching`` its backward
induction over the keeper's run-up), judged on fresh trials.

    python docs/make_exact_values.py                       # both scenarios (~30 min, 2 cores)
    python docs/make_exact_values.py --scenario watching   # one, merged into the JSON
    python docs/make_exact_values.py --kicker-reply        # + watching's blind-shot comparison
    python docs/make_exact_values.py --page-only           # the page from the JSON as it is
"""

from __future__ import annotations

import argparse
import json
import sys
import time
from pathlib import Path

import numpy as np

from penaltyzoo.core.files import atomic_write_json, atomic_write_text
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import ExactGame
from penaltyzoo.league.equilibrium.exact_solution import Solution, solve_exact
from penaltyzoo.league.equilibrium.exact_watching import WatchingGame
from penaltyzoo.league.equilibrium.watching_kicker import shot_of, watching_kicker_response
from penaltyzoo.league.equilibrium.watching_kickers import PrefixPolicy

sys.path.insert(0, str(Path(__file__).resolve().parent))
from exact_values_page import render  # noqa: E402  (docs/ is not a package)

DOCS = Path(__file__).resolve().parent
JSON, PAGE = DOCS / "exact-values.json", DOCS / "exact-values.md"
STAY, LAST = 6, 5


def _start(scenario: str) -> tuple[object, list, list]:
    env = scenario_env(scenario)
    if scenario == "contested":
        game = ExactGame(env)
        return game, [[STAY] * game.blind], [8, 12]       # shot[-22.6,70], shot[+22.6,70]
    game = WatchingGame(env)
    right, left = game.shot_index(-22.6, 70), game.shot_index(22.6, 70)
    kickers = [game.timed(right, game.run_up), game.timed(left, game.run_up),
               game.reactive(right, left, left)]
    return game, [[STAY] * game.blind], kickers


def _kicker_record(game: ExactGame, kicker: object, keepers: list) -> dict:
    if isinstance(kicker, (int, np.integer)):
        a = game.kicker_actions[int(kicker)]
        return {"label": f"shot {a.angle:+.1f} deg, power {a.power:g}", "cycle": game.run_up}
    out: dict = {"label": getattr(kicker, "label", str(kicker))}
    if isinstance(kicker, PrefixPolicy):
        out["against_support"] = [list(shot_of(kicker, np.asarray(s))) for s in keepers]
    return out


def record(game: ExactGame, sol: Solution, wall: float) -> dict:
    o = sol.oracle
    keepers = [list(k) for k in o.keepers]
    return {
        "keepers": keepers, "x": [float(v) for v in o.x],
        "kickers": [_kicker_record(game, k, keepers) for k in o.kickers],
        "y": [float(v) for v in o.y], "restricted_value": o.value,
        "history": [list(h) for h in o.history], "counts": sol.counts, "gains": sol.gains,
        "keeper_actions": [[a.kind, a.power, a.angle] for a in game.keeper_actions],
        "kicker_actions": [[a.power, a.angle] for a in game.kicker_actions],
        "run_up_cycles": game.run_up, "wall_seconds": wall}


def kicker_reply(game: WatchingGame, entry: dict, trials: int, seed: int) -> dict:
    """The watching kicker's backward induction against the equilibrium keeper, beside the
    best blind timed shot (the kicker that sees only its own observation), both fresh."""
    r = watching_kicker_response(game, entry["keepers"], entry["x"], fresh=trials,
                                 seed=seed + 31)
    shot, cycle = r.timed

    def of(m) -> dict:
        return {"trials": m.trials, "goals": m.goals, "interval": list(m.interval)}

    return {"tree": of(r.tree), "blind": {**of(r.blind), "shot": shot, "cycle": cycle},
            "shot_cycles": [int(c) for c in r.shot_cycles]}


def main() -> None:
    p = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    p.add_argument("--scenario", choices=("contested", "watching"), action="append")
    p.add_argument("--fresh", type=int, default=4000, help="trials that re-measure each "
                   "best response inside the loop (default 4000)")
    p.add_argument("--judge-trials", type=int, default=20_000, help="fresh trials of each "
                   "figure of the final judgement (default 20000: intervals within +-1 point)")
    p.add_argument("--cell-trials", type=int, default=1000)
    p.add_argument("--screen-start", type=int, default=16, help="replicates of each run-up "
                   "in the keeper's first screening round (default 16)")
    p.add_argument("--iterations", type=int, default=8)
    p.add_argument("--seed", type=int, default=0)
    p.add_argument("--page-only", action="store_true")
    p.add_argument("--kicker-reply", action="store_true", help="only add, to the watching "
                   "game already measured, the kicker's reply beside the best blind shot")
    args = p.parse_args()
    data = json.loads(JSON.read_text()) if JSON.is_file() else {"games": {}}
    if args.kicker_reply:
        entry = data["games"]["watching"]
        entry["kicker_reply"] = kicker_reply(WatchingGame(scenario_env("watching")), entry,
                                             args.judge_trials, args.seed)
        atomic_write_json(JSON, data)
        args.page_only = True
    for scenario in ([] if args.page_only else args.scenario or ["contested", "watching"]):
        game, keepers, kickers = _start(scenario)
        wall = time.perf_counter()
        sol = solve_exact(game, keepers, kickers, iterations=args.iterations,
                          cell_trials=args.cell_trials, fresh=args.fresh, seed=args.seed,
                          judge_trials=args.judge_trials, start=args.screen_start)
        # read again: another run of this command may have written another scenario since
        data = json.loads(JSON.read_text()) if JSON.is_file() else {"games": {}}
        data["games"][scenario] = record(game, sol, time.perf_counter() - wall)
        data["games"][scenario]["command"] = ("python docs/make_exact_values.py "
                                              + " ".join(sys.argv[1:]))
        atomic_write_json(JSON, data)
        print(scenario, sol.gains, f"{time.perf_counter() - wall:.0f} s", flush=True)
    atomic_write_text(PAGE, render(data))


if __name__ == "__main__":
    main()
