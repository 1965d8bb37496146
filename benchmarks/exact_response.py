"""The exact best responses of ``contested`` at full size, timed: the keeper's best of all
7^6 blind run-ups (then the oracle) against the grid's Nash kicker
(``penaltyzoo/data/game_values/scenarios.json``), re-measured on fresh trials, beside the grid's
value ``V_grid``; then the kicker's best pure shot against the keeper found.

    python benchmarks/exact_response.py [--fresh 20000] [--seed 0]
"""

from __future__ import annotations

import argparse
import json
import time

from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import ExactGame, mix_of_labels
from penaltyzoo.league.equilibrium.exact_keeper import keeper_best_response
from penaltyzoo.league.equilibrium.exact_kicker import kicker_best_response
from penaltyzoo.league.reports.verdict import GAME_VALUES

DOCS = GAME_VALUES / "scenarios.json"


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fresh", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    args = parser.parse_args()
    grid = json.loads(DOCS.read_text())["games"]["contested"]
    game = ExactGame(scenario_env("contested"))
    mix = mix_of_labels(game, grid["kicker_mix"])
    wall, cpu = time.perf_counter(), time.process_time()
    keeper = keeper_best_response(game, mix, seed=args.seed, fresh=args.fresh)
    wall, cpu = time.perf_counter() - wall, time.process_time() - cpu
    lo, hi = keeper.interval
    print(f"keeper best response to the grid's Nash kicker: sequence {keeper.sequence}, fresh "
          f"save rate {keeper.value:.4f} [{lo:.4f}, {hi:.4f}] on {keeper.trials} trials "
          f"(screen mean {keeper.screen_mean:.4f}); V_grid {grid['value']:.4f} "
          f"{grid['value_interval']}; {wall:.1f} s wall, {cpu:.1f} s CPU; rounds "
          f"(candidates, replicates) {keeper.rounds}")
    kicker = kicker_best_response(game, [keeper.sequence], [1.0], fresh=args.fresh,
                                  seed=args.seed)
    klo, khi = kicker.interval
    print(f"kicker best response to that keeper: shot {kicker.shot} "
          f"{game.kicker_actions[kicker.shot]}, fresh goal rate {kicker.value:.4f} "
          f"[{klo:.4f}, {khi:.4f}]")


if __name__ == "__main__":
    main()
