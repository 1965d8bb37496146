"""The keeper's exact best response in ``watching`` at full size, timed: every blind 6-cycle
run-up (7^6) then the oracle, against a kicker in the loop that is fooled by feints (the
patient reactive kicker: it looks only at the last cycle and shoots away from where the keeper
is then, its fallback shot either way with even odds), re-measured on fresh trials beside
standing still; then the kicker's backward induction against the keeper found, beside the
best blind timed shot.  Prints the wall time of the keeper's screen and its ratio to the same
screen in ``contested`` against the kicker's two hard shots (measured in this run).

    python benchmarks/watching_exact.py [--fresh 20000] [--seed 0] [--no-contested]
"""

from __future__ import annotations

import argparse
import time

import numpy as np

from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import ExactGame
from penaltyzoo.league.equilibrium.exact_keeper import keeper_best_response
from penaltyzoo.league.equilibrium.exact_watching import WatchingGame
from penaltyzoo.league.equilibrium.watching_kicker import watching_kicker_response


def _timed(call):
    wall, cpu = time.perf_counter(), time.process_time()
    out = call()
    return out, time.perf_counter() - wall, time.process_time() - cpu


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--fresh", type=int, default=20_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--no-contested", action="store_true")
    args = parser.parse_args()
    game = WatchingGame(scenario_env("watching"))
    right, left = game.shot_index(-22.6, 70), game.shot_index(22.6, 70)
    play = game.with_kickers([game.reactive(right, left, left, patient=True),
                              game.reactive(right, left, right, patient=True)])
    keeper, wall, cpu = _timed(lambda: keeper_best_response(play, [0.5, 0.5], seed=args.seed,
                                                            fresh=args.fresh))
    stand = keeper_best_response(play, [0.5, 0.5], seed=args.seed + 1, fresh=args.fresh,
                                 sequences=np.full((1, game.blind), 6))
    lo, hi = keeper.interval
    print(f"watching, keeper's exact response to the patient reactive kickers: "
          f"{''.join(map(str, keeper.sequence))}+oracle saves {keeper.value:.4f} [{lo:.4f}, "
          f"{hi:.4f}] on {keeper.trials} fresh trials (standing still {stand.value:.4f}); "
          f"screen {wall:.1f} s wall, {cpu:.1f} s CPU, rounds {keeper.rounds}")
    kicker = watching_kicker_response(game, [keeper.sequence], [1.0], fresh=args.fresh,
                                      seed=args.seed)
    print(f"the kicker's backward induction against it: {kicker.tree.value:.4f} goals "
          f"{kicker.tree.interval}, shooting at cycle {kicker.shot_cycles[0]}; best blind timed "
          f"shot {kicker.timed} {kicker.blind.value:.4f} {kicker.blind.interval}")
    if args.no_contested:
        return
    contested = ExactGame(scenario_env("contested"))
    mix = np.zeros(len(contested.kicker_actions))
    mix[[right, left]] = 0.5
    _, c_wall, _ = _timed(lambda: keeper_best_response(contested, mix, seed=args.seed,
                                                       fresh=args.fresh))
    print(f"contested's screen {c_wall:.1f} s wall: watching / contested = "
          f"{wall / c_wall:.2f}")


if __name__ == "__main__":
    main()
