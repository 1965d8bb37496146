"""How good a best response each deep league learner is, against a fixed opponent, beside the
exact best response (issue 24).

* ``--role keeper``: ``deep-keeper`` trained against a fixed kicker mixture (default: the
  grid's Nash kicker, ``docs/scenarios.json``), then greedy on ``--eval`` fresh trials,
  beside the exact keeper best response (every blind run-up then the oracle) to the same
  mixture, measured on ``--fresh`` trials; and the greedy keeper's run-up;
* ``--role kicker``: ``deep-kicker`` trained against a fixed keeper mixture of blind run-ups
  then the oracle (default: the oracle 0.5, full dash to +y 0.3, to -y 0.2), beside the exact
  kicker best response (the best pure shot, re-measured on fresh trials).

The diagnosis switches: ``--reward shaped`` (the league's distance-to-the-ball's-line shaping),
``--no-clock``, ``--explore hold``, ``--updates N`` per cycle of the batch, ``--trials``.

    python benchmarks/deep_br.py --role keeper --trials 120000 --seed 0
    python benchmarks/deep_br.py --role kicker --trials 30000 --seed 0
"""

from __future__ import annotations

import argparse
import json
import time
from collections import Counter
from pathlib import Path

import numpy as np

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import ExactGame, mix_of_labels
from penaltyzoo.league.equilibrium.exact_keeper import keeper_best_response
from penaltyzoo.league.equilibrium.exact_kicker import kicker_best_response
from penaltyzoo.play.agent import build_agent
from penaltyzoo.sim.batched import layout as L

DOCS = Path(__file__).resolve().parents[1] / "docs" / "scenarios.json"
KEEPER_MIX = ([[-1] * 6, [2] * 6, [5] * 6], [0.5, 0.3, 0.2])


def env_of(reward: str) -> dict:
    return scenario_env("contested", {"keeper_observation": "kinematic", "keeper_reward": reward,
                                      "shaping_scale": 1.0, "outcome_rewards": {
                                          "goal": -1.0, "save": 1.0, "parried": 1.0}})


def run_ups(keeper, env: dict, shooter) -> list:
    """The greedy keeper's blind run-ups over its batch of games, most common first."""
    games = keeper.games(env).games
    games.reset(seed=list(range(77_000, 77_000 + games.n)))
    games.kick(shooter(np.arange(games.n)))
    seen = []
    for _ in range(int(games.game.run_up_cycles) + 1):
        action = keeper.act_batch(games.keeper_observations(), games.infos("keeper"))
        seen.append(action)
        games.keeper_step(action)
    return Counter("".join(map(str, r)) for r in np.array(seen).T).most_common(3)


def keeper_case(a: argparse.Namespace) -> dict:
    env = env_of(a.reward)
    game = ExactGame(env)
    mix = mix_of_labels(game, json.loads(DOCS.read_text())["games"]["contested"]["kicker_mix"])
    rng = np.random.default_rng(a.seed + 1000)

    def shooter(rows):
        return rng.choice(len(mix), len(rows), p=mix)

    keeper = build_agent("deep-keeper", "keeper", raw_env(**env), a.seed, clock=not a.no_clock,
                         explore=a.explore, updates_per_step=a.updates,
                         decay_trials=int(0.6 * a.trials))
    t = time.perf_counter()
    keeper.train_on(env, shooter, a.trials, seed=a.seed)
    seconds = time.perf_counter() - t
    ev = keeper.games(env).play(shooter, a.eval, seed=10_000 + a.seed, learn=False)
    exact = keeper_best_response(game, mix, seed=a.seed, fresh=a.fresh, start=4)
    return {"rate": ev.rate, "interval": wilson_interval(ev.saves, ev.trials),
            "exact": exact.value, "exact_interval": exact.interval,
            "exact_sequence": exact.sequence, "run_ups": run_ups(keeper, env, shooter),
            "train_seconds": seconds}


def kicker_case(a: argparse.Namespace) -> dict:
    env = env_of("sparse")
    game = ExactGame(env)
    seqs, weights = (np.asarray(x) for x in KEEPER_MIX)
    rng = np.random.default_rng(a.seed + 7)
    kicker = build_agent("deep-kicker", "kicker", raw_env(**env), a.seed,
                         updates_per_step=a.updates)
    games = kicker.games(env).games
    which = np.zeros(games.n, np.int64)

    def keeper(live):
        cycle = games.sim.Z[L.CYCLE]
        new = live & (cycle == 0)
        which[new] = rng.choice(len(seqs), int(new.sum()), p=weights)
        blind = seqs[which, np.minimum(cycle, seqs.shape[1] - 1)]
        return np.where((cycle < seqs.shape[1]) & (blind >= 0), blind, game.reaction(games.sim.F))

    t = time.perf_counter()
    kicker.train_on(env, keeper, a.trials, seed=a.seed)
    seconds = time.perf_counter() - t
    ev = kicker.games(env).play(keeper, a.eval, seed=10_000 + a.seed, learn=False)
    goals = ev.trials - ev.saves
    exact = kicker_best_response(game, seqs, weights, trials=4000, fresh=a.fresh, seed=a.seed)
    shot = kicker.act(games.kicker_observations()[0], {"cycle": 0})
    return {"rate": goals / ev.trials, "interval": wilson_interval(goals, ev.trials),
            "shot": int(shot), "exact": exact.value, "exact_interval": exact.interval,
            "exact_shot": exact.shot, "train_seconds": seconds}


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--role", choices=["keeper", "kicker"], default="keeper")
    parser.add_argument("--trials", type=int, default=120_000)
    parser.add_argument("--seed", type=int, default=0)
    parser.add_argument("--reward", choices=["sparse", "shaped"], default="sparse")
    parser.add_argument("--no-clock", action="store_true")
    parser.add_argument("--explore", choices=["step", "hold"], default="step")
    parser.add_argument("--updates", type=int, default=None)
    parser.add_argument("--eval", type=int, default=20_000)
    parser.add_argument("--fresh", type=int, default=20_000)
    a = parser.parse_args()
    if a.updates is None:
        a.updates = 4 if a.role == "keeper" else 1
    cpu = time.process_time()
    out = keeper_case(a) if a.role == "keeper" else kicker_case(a)
    out = {**vars(a), **out, "gap_points": 100 * (out["rate"] - out["exact"]),
           "cpu_seconds": time.process_time() - cpu}
    print(json.dumps(out, default=lambda x: [float(v) for v in x]))


if __name__ == "__main__":
    main()
