"""The game's value measured without learning: ``V_grid``.

A scenario's keeper moves blind during the run-up (the shot stays hidden until the ball is
struck), so what it does before the kick is a plan fixed in advance, and what it does after is a
reaction to a moving ball, whose physical limit is the oracle's.  The grid's keepers are
therefore run-up plans followed by the oracle (the ``plan`` keeper, ``penaltyzoo.agents.plans``):
each dash of the keeper's action set held for 1 to ``run_up_cycles + 1`` cycles from the start
(every cycle in which the keeper acts before it sees the ball move, the kick's own included), and
the oracle alone (no plan).  They span where the keeper stands and how fast it moves when the ball
is struck.  The grid's kickers are the scenario's pure shots, or, for a kicker that may wait
(``kicker_may_wait``), its timed strategies (:mod:`penaltyzoo.league.game.timed_grid`): when it
shoots is its choice too, and the reactive kicker's answer to a keeper that commits early.

Each cell is played until its 95% Wilson interval's half-width is at most ``half_width`` (1.5
points by default): a pilot round, then rounds that give each cell the trials its rate asks
for (fewer near 0 or 1).  The pitch is left-right symmetric and so is every rule and player
here, so a cell and its mirror image (the mirrored plan against the mirrored shot) are one
measurement, played once (``mirror = False`` plays both).  The matrix game is solved by
:func:`penaltyzoo.analysis.gametheory.solve_zero_sum`; its value's interval is the parametric
bootstrap over cells (each cell's count drawn anew from its binomial, the game solved again).

Seeds derive by name from the seed, the scenario, the pair and the round, and the counts are
saved after every round (``store``), so an interrupted measurement resumes where it stopped and
gives what an uninterrupted one would.
"""

from __future__ import annotations

import json
from collections.abc import Mapping, Sequence
from pathlib import Path
from typing import Any

import numpy as np
from tqdm.auto import tqdm

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs import run_up_plans as run_up
from penaltyzoo.envs.actions import shot_label
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.game.cell_counts import CellCounts, cell_key
from penaltyzoo.league.game.game_solution import GameValue, solve_game
from penaltyzoo.league.game.measure import DEFAULT_ENGINE, Cell, play_cells
from penaltyzoo.league.game.timed_grid import mirror_kickers, shots, timed_payloads
from penaltyzoo.league.workers.backends import Backend
from penaltyzoo.league.workers.tasks import AgentPayload

FAMILIES = run_up.FAMILIES
ORACLE = AgentPayload("oracle", "oracle", {}, None)
# env options that change only what a learning keeper sees and is rewarded with: scripted
# players ignore them, so they are not part of the game
LEARNING_ONLY = ("keeper_observation", "observation_options", "keeper_reward", "outcome_rewards",
                 "shaping_scale", "render_mode", "kicker_observation")


def game_of(env_kwargs: Mapping[str, Any]) -> dict[str, Any]:
    """The game an env plays: its options without those that only a learner reads."""
    return {k: v for k, v in env_kwargs.items() if k not in LEARNING_ONLY}


def blind_cycles(env: raw_env) -> int:
    """The keeper's actions chosen before it sees the ball move: the run-up's and the kick's."""
    return run_up.blind_cycles(env.unwrapped.run_up_cycles)


def plan_payloads(env: raw_env, family: str = "hold") -> list[AgentPayload]:
    """The oracle, then the ``plan`` keeper at each of the env's run-up plans of ``family``
    (:func:`penaltyzoo.envs.run_up_plans.run_up_plans`: every dash held for 1..``blind_cycles``
    cycles, from the first cycle or ending at the kick)."""
    plans = run_up.run_up_plans(env.unwrapped.keeper_action_table, env.unwrapped.run_up_cycles,
                                family)
    return [ORACLE] + [AgentPayload(p.label, "plan", {"action": p.action, "hold": p.hold,
                                                      "start": p.start}, None)
                       for p in plans if p.hold > 0]


def shot_payloads(env: raw_env) -> list[AgentPayload]:
    """A fixed kicker at each of the scenario's discrete shots, in table order."""
    if not env.unwrapped.kicker_action_table:
        raise ValueError("the game's value needs a discrete set of shots: kicker_actions = "
                         "'aim' (the env has 'box')")
    return [AgentPayload(shot_label(s.angle, s.power), "fixed",
                         {"angle": s.angle, "power": s.power}, None) for s in shots(env)]


def kicker_payloads(env: raw_env) -> list[AgentPayload]:
    """The grid's kickers: the pure shots, or a waiting kicker's timed strategies."""
    if env.unwrapped.kicker_may_wait:
        return timed_payloads(env)
    return shot_payloads(env)


def mixture_payload(label: str, kickers: Sequence[AgentPayload], weights: Sequence[float]
                    ) -> AgentPayload:
    """A ``mixture`` kicker drawing one of ``kickers`` per trial by ``weights``."""
    comps = [{"spec": k.spec, **dict(k.args), "weight": float(w)}
             for k, w in zip(kickers, weights, strict=True) if w > 1e-9]
    return AgentPayload(label, "mixture", {"components": comps}, None)


def mirror_indices(env: raw_env, keepers: Sequence[AgentPayload],
                   kickers: Sequence[AgentPayload] | None = None
                   ) -> tuple[list[int], list[int]]:
    """For each keeper and each kicker (default: the pure shots), the index of its left-right
    mirror image."""
    actions = env.unwrapped.keeper_mirror_action
    if actions is None:
        raise ValueError("the action sets are not mirror symmetric; measure with mirror = False")
    try:
        columns = mirror_kickers(shot_payloads(env) if kickers is None else kickers)
    except ValueError:
        raise ValueError("the action sets are not mirror symmetric; measure with mirror = "
                         "False") from None
    key = {(k.spec, json.dumps(dict(k.args), sort_keys=True)): i for i, k in enumerate(keepers)}
    out = []
    for k in keepers:
        args = dict(k.args)
        if "action" in args:
            args["action"] = actions[args["action"]]
        out.append(key[(k.spec, json.dumps(args, sort_keys=True))])
    return out, columns


def cell_index(rows: int, cols: int, mirror_rows: Sequence[int] | None,
               mirror_cols: Sequence[int] | None) -> tuple[np.ndarray, list[tuple[int, int]]]:
    """``(index, measured)``: the measurement each cell of the matrix reads (``index[i, j]``)
    and the cells measured, one of each mirror pair (the first in row-major order)."""
    index = np.full((rows, cols), -1, dtype=np.int64)
    measured: list[tuple[int, int]] = []
    for i in range(rows):
        for j in range(cols):
            if index[i, j] >= 0:
                continue
            index[i, j] = len(measured)
            if mirror_rows is not None:
                index[mirror_rows[i], mirror_cols[j]] = len(measured)
            measured.append((i, j))
    return index, measured


def _play_round(env_kwargs: Mapping[str, Any], name: str, seed: int, tally: CellCounts,
                add: np.ndarray, cells: Sequence[tuple[int, int]],
                keepers: Sequence[AgentPayload], kickers: Sequence[AgentPayload],
                backend: Backend | None, progress: bool | None, engine: str) -> None:
    todo = [k for k in range(len(cells)) if add[k] > 0]
    # each cell's seed from the rounds it has played (cell_counts: what an uninterrupted
    # measurement gives it, in a grid that grew too)
    plan = [Cell(keepers[cells[k][0]], kickers[cells[k][1]], int(add[k]),
                 derive_seed(seed, "game-value", name, keepers[cells[k][0]].label,
                             kickers[cells[k][1]].label, int(tally.played[k]))) for k in todo]
    with tqdm(total=int(add.sum()), desc=f"{name} round {tally.rounds + 1}", unit="trial",
              disable=None if progress else True, leave=False) as bar:
        counts = play_cells(env_kwargs, plan, backend, bar.update, engine)
    for k, c in zip(todo, counts, strict=True):
        tally.n[k] += c.trials
        tally.saves[k] += c.saves
        tally.misses[k] += c.misses
        tally.played[k] += 1
    tally.save()


def measure_game_value(env_kwargs: Mapping[str, Any], name: str, *, seed: int = 0,
                       half_width: float = 0.015, pilot: int = 300, max_trials: int = 20000,
                       max_rounds: int = 4, mirror: bool = True, family: str = "hold",
                       draws: int = 1000, backend: Backend | None = None,
                       store: str | Path | None = None, progress: bool | None = None,
                       engine: str = DEFAULT_ENGINE) -> GameValue:
    """``V_grid`` of the game ``env_kwargs`` (named ``name`` in seeds and tables): the plan grid
    against every pure shot (or timed strategy, :func:`kicker_payloads`), each cell to a 95%
    half-width of ``half_width`` (or ``max_trials``), solved, with a ``draws``-fold bootstrap
    interval.  The cells play on ``engine`` (the batched one by default: the same counts as the
    AEC env's, trial for trial, ``tests/test_batch_match.py``)."""
    env = raw_env(**dict(env_kwargs))
    keepers, kickers = plan_payloads(env, family), kicker_payloads(env)
    mirrors = mirror_indices(env, keepers, kickers) if mirror else (None, None)
    env.close()
    index, cells = cell_index(len(keepers), len(kickers), *mirrors)
    identity = {"name": name, "env": dict(env_kwargs), "seed": seed, "mirror": mirror,
                "family": family, "pilot": pilot, "half_width": half_width,
                "max_trials": max_trials, "keepers": [k.label for k in keepers],
                "kickers": [k.label for k in kickers]}
    folder = Path(store) if store is not None else None
    if folder is not None:
        folder.mkdir(parents=True, exist_ok=True)
    twins = mirrors if mirror else ([*range(len(keepers))], [*range(len(kickers))])
    keys = [cell_key(keepers[i].label, kickers[j].label) for i, j in cells]
    twin_keys = [cell_key(keepers[twins[0][i]].label, kickers[twins[1][j]].label)
                 for i, j in cells]
    tally = CellCounts(keys, twin_keys, identity, folder)
    while True:
        add = tally.wanted(half_width, pilot, max_trials, max_rounds)
        if not add.any():
            break
        _play_round(env_kwargs, name, seed, tally, add, cells, keepers, kickers, backend,
                    progress, engine)
    return solve_game(name, dict(env_kwargs), [k.label for k in keepers],
                      [k.label for k in kickers], tally.n, tally.saves, tally.misses, index,
                      half_width=half_width, seed=seed,
                      rounds=tally.rounds, draws=draws)
