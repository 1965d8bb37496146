"""How much sooner does the package's heavy work play on the batched engine than on the AEC env?

Two workloads, each played on both engines in one run (``scalar``: the AEC env, trial by trial,
as before; ``batched``: ``penaltyzoo.play.batch_match``), serial, with the same seeds, and
checked to give the same counts:

a. game value: ``penaltyzoo game-value``'s measurement of ``contested`` end to end
   (``measure_game_value``: the whole grid of run-up plans then the oracle against the pure
   shots, its rounds until every cell's half-width is ``--half-width`` or it has
   ``--max-trials``; checked to give the same counts and value), and cells of its grid through
   ``league.game.measure.play_cells`` at the pilot's trials a cell and at a later round's;
b. league evaluation: the evaluation tasks of a league generation (``league-small``'s entries:
   the oracle and a frozen DQN keeper against the spread kicker, a frozen bandit kicker and every
   pure shot, its ``eval_trials`` a pair), as the league's coordinator maps them
   (``league.workers.task_groups.map_tasks``: the batched ones packed into large batches).

Each figure is trials per second; the ratio is batched over scalar, measured in the same run.

    python benchmarks/heavy_work.py --cells 24 --pilot 300 --round 2000 --half-width 0.04
"""

from __future__ import annotations

import argparse
import os
import platform
import time

import numpy as np

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.game.game_value import measure_game_value, plan_payloads, shot_payloads
from penaltyzoo.league.game.measure import Cell, play_cells
from penaltyzoo.league.workers.backends import SerialBackend
from penaltyzoo.league.workers.checkpoint_bytes import checkpoint_bytes
from penaltyzoo.league.workers.task_groups import map_tasks
from penaltyzoo.league.workers.tasks import (
    AgentPayload,
    MatchPlan,
    Task,
    build,
)

ENGINES = ("scalar", "batched")
LEAGUE_ENV = {"keeper_observation": "kinematic", "keeper_reward": "shaped", "shaping_scale": 1.0,
              "outcome_rewards": {"goal": -1.0, "save": 1.0, "parried": 1.0}}


def _timed(fn) -> tuple[float, object]:
    start = time.perf_counter()
    out = fn()
    return time.perf_counter() - start, out


def game_value_cells(cells: int, trials: int) -> list[Cell]:
    """``cells`` cells of contested's game-value grid (spread over it), ``trials`` each."""
    env = raw_env(**scenario_env("contested"))
    keepers, shots = plan_payloads(env), shot_payloads(env)
    grid = [(k, s) for k in keepers for s in shots]
    step = max(1, len(grid) // cells)
    return [Cell(k, s, trials, derive_seed(0, "bench", k.label, s.label))
            for k, s in grid[::step][:cells]]


def league_eval_tasks(trials: int, engine: str) -> list[Task]:
    """A league generation's evaluation tasks (module docstring), ``trials`` a pair."""
    env = scenario_env("contested", LEAGUE_ENV)
    aec = raw_env(**env)
    dqn_args = {"hidden": [64, 64]}
    bandit_args = {"policy": "thompson", "discount": 0.995}
    keepers = [AgentPayload("oracle", "oracle"),
               AgentPayload("dqn@v2", "dqn", dqn_args, checkpoint_bytes(
                   build(AgentPayload("dqn", "dqn", dqn_args), "keeper", aec, False)))]
    kickers = [AgentPayload("spread", "spread", {"angle_range": [-30, 30]}),
               AgentPayload("bandit@v2", "bandit", bandit_args, checkpoint_bytes(
                   build(AgentPayload("b", "bandit", bandit_args), "kicker", aec, False))),
               *shot_payloads(aec)]
    return [Task(f"eval/{k.label}/{c.label}", env, "keeper", k, False,
                 (MatchPlan(0, c, derive_seed(0, "eval", k.label, c.label), trials),),
                 engine=engine)
            for k in keepers for c in kickers]


def _row(name: str, trials: int, seconds: dict[str, float], same: bool) -> str:
    rates = {e: trials / seconds[e] for e in ENGINES}
    return (f"{name:<28}{trials:>9,}{rates['scalar']:>12,.0f}{rates['batched']:>12,.0f}"
            f"{rates['batched'] / rates['scalar']:>8.1f}x   same counts: {same}")


def main(argv: list[str] | None = None) -> int:
    parser = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    parser.add_argument("--cells", type=int, default=12, help="game-value cells per workload")
    parser.add_argument("--pilot", type=int, default=300, help="trials a cell, pilot round")
    parser.add_argument("--round", type=int, default=2000, help="trials a cell, a later round")
    parser.add_argument("--eval-trials", type=int, default=100, help="trials a league pair")
    parser.add_argument("--half-width", type=float, default=0.04,
                        help="the end-to-end game value's target half-width (0: skip it)")
    parser.add_argument("--max-trials", type=int, default=2000,
                        help="the end-to-end game value's most trials a cell")
    args = parser.parse_args(argv)
    env = scenario_env("contested")
    play_cells(env, game_value_cells(1, 2), None, engine="batched")     # compile / load kernels
    print(f"machine: {platform.processor() or platform.machine()}, load {os.getloadavg()}")
    print(f"{'workload':<28}{'trials':>9}{'scalar/s':>12}{'batched/s':>12}{'ratio':>9}")
    if args.half_width > 0:
        seconds, values = {}, {}
        for engine in ENGINES:
            seconds[engine], values[engine] = _timed(lambda e=engine: measure_game_value(
                env, "contested", pilot=args.pilot, half_width=args.half_width,
                max_trials=args.max_trials, draws=50, engine=e))
        a, b = values["scalar"], values["batched"]
        same = bool((a.n == b.n).all() and (a.saves == b.saves).all() and a.value == b.value)
        played = sum(int(b.n.flat[np.flatnonzero(b.index.ravel() == k)[0]])
                     for k in np.unique(b.index))          # a mirror pair is one measurement
        print(_row("game-value (end to end)", played, seconds, same))
    for label, trials in (("pilot", args.pilot), ("round", args.round)):
        cells = game_value_cells(args.cells, trials)
        seconds, counts = {}, {}
        for engine in ENGINES:
            seconds[engine], counts[engine] = _timed(
                lambda e=engine, c=cells: play_cells(env, c, None, engine=e))
        print(_row(f"game-value cells, {label}", trials * len(cells), seconds,
                   counts["scalar"] == counts["batched"]))
    seconds, outcomes = {}, {}
    for engine in ENGINES:
        tasks = league_eval_tasks(args.eval_trials, engine)
        seconds[engine], results = _timed(lambda t=tasks: map_tasks(SerialBackend(), t))
        outcomes[engine] = [[r["outcome"] for r in res.matches[0].rows] for res in results]
    same = sum(a == b for a, b in zip(outcomes["scalar"], outcomes["batched"], strict=True))
    print(_row("league evaluation", args.eval_trials * len(outcomes["scalar"]), seconds,
               same == len(outcomes["scalar"])) + f" ({same}/{len(outcomes['scalar'])} pairs)")
    return 0


if __name__ == "__main__":
    raise SystemExit(main())
