"""One compiled call a cycle for a batch of games: the restarts of ended games, the kicks, the
keepers' cycle, their rewards (``sparse`` and ``shaped``), both roles' returns and the record
numbers of the games that end (:meth:`penaltyzoo.envs.batch_game.BatchedPenalty.play`).

It does what :meth:`~penaltyzoo.envs.batch_game.BatchedPenalty.reset`, ``kick`` and
``keeper_step`` do one numpy operation at a time, game by game in one loop, so that a cycle
of N games costs one call of the engine's compiler (:mod:`penaltyzoo.sim.batched.jit`) and
not some fifty numpy calls around it; those methods stay the reference it is tested against
(``tests/test_batched_cycle.py``).
"""

from __future__ import annotations

import math

from penaltyzoo.envs.batch_infos import numbers_row
from penaltyzoo.sim.batched import layout as L
from penaltyzoo.sim.batched.jit import kernel
from penaltyzoo.sim.batched.kernel import arm_shot, refill, step_trial
from penaltyzoo.sim.batched.reset import reset_one

SPARSE, SHAPED = 0, 1           # the reward kinds the loop pays (BatchReward's vectorised two)


@kernel
def keeper_reward(F, i, outcome, kind, table, scale, previous):
    """``BatchReward`` of live game ``i`` at ``outcome`` (-1 while on: ``table[-1]`` is 0)."""
    reward = table[outcome]
    if kind == SHAPED:
        current = math.nan
        speed = math.hypot(F[L.BVX, i], F[L.BVY, i])
        if outcome != L.SAVE and speed != 0.0:
            current = abs((F[L.KX, i] - F[L.BX, i]) * F[L.BVY, i]
                          - (F[L.KY, i] - F[L.BY, i]) * F[L.BVX, i]) / speed
        shaping = 0.0
        if not (math.isnan(current) or math.isnan(previous[i])):
            shaping = scale * (previous[i] - current)
        reward = shaping + reward
        previous[i] = current
    return reward


@kernel
def restart_game(F, Z, U, P, i, shot_taken, saw_shot, returns, steps, previous, numbers):
    """``BatchedPenalty.reset`` of game ``i`` (its stream carried on)."""
    reset_one(F, Z, U, P, i, 0.0)
    shot_taken[i], saw_shot[i] = False, False
    returns[0, i], returns[1, i] = 0.0, 0.0
    steps[i] = 0
    previous[i] = math.nan
    for k in range(numbers.shape[0]):
        numbers[k, i] = 0.0


@kernel
def valid_indices(actions, size):
    """Whether every action is an index of a table of ``size``."""
    for a in actions:
        if a < 0 or a >= size:
            return False
    return True


@kernel
def play_cycle(F, Z, U, P, generators, refill_at, restart, kick, mask, shots, shot_next,
               shot_step, run_up, actions, table, max_cycles, shot_taken, saw_shot, returns,
               steps, previous, numbers, centre_half_width, reward_kind, reward_table, scale,
               kicker_table, out_reward, out_ended):
    """Game by game: the random stream topped up (``BatchedSimulator.top_up``; ``refill_at``
    -1: the preset draws none), a restart where ``restart``, then the kick where ``kick`` (shot
    ``shots[:, i, shot_next[i]]``, which then moves on by ``shot_step``), then the cycle of the
    games of ``mask`` not restarted and still on, keeper i taking ``actions[i]``, a column
    of ``table`` (dash ax, ay, catch, catch direction).  Writes both roles' rewards
    (``out_reward``: keeper, kicker) and the ends (``out_ended``: terminated, truncated).
    False, and nothing done, if an action is not a column of ``table``."""
    if not valid_indices(actions, table.shape[1]):
        return False
    for i in range(F.shape[1]):
        if refill_at >= 0 and Z[L.U_INDEX, i] > refill_at and (
                restart[i] or Z[L.OUTCOME, i] == L.NO_OUTCOME):
            refill(U, Z, generators, i)
        out_reward[0, i], out_reward[1, i] = 0.0, 0.0
        out_ended[0, i], out_ended[1, i] = False, False
        if restart[i]:
            restart_game(F, Z, U, P, i, shot_taken, saw_shot, returns, steps, previous,
                         numbers)
        if kick[i]:
            j = shot_next[i]
            arm_shot(F, Z, i, shots[0, i, j], shots[1, i, j], run_up)
            shot_next[i] = j + shot_step
            shot_taken[i] = True
        if restart[i] or not mask[i] or Z[L.OUTCOME, i] != L.NO_OUTCOME:
            continue
        a = actions[i]
        step_trial(F, Z, U, P, i, table[0, a], table[1, a], table[2, a] != 0.0, table[3, a],
                   max_cycles)
        outcome = Z[L.OUTCOME, i]
        keeper_r = keeper_reward(F, i, outcome, reward_kind, reward_table, scale, previous)
        kicker_r = kicker_table[outcome] if outcome != L.NO_OUTCOME else 0.0
        returns[0, i] += keeper_r
        returns[1, i] += kicker_r
        steps[i] += 1
        saw_shot[i] = shot_taken[i]
        out_reward[0, i], out_reward[1, i] = keeper_r, kicker_r
        if outcome != L.NO_OUTCOME:
            truncated = Z[L.TRUNCATED, i] != 0
            out_ended[0, i], out_ended[1, i] = not truncated, truncated
            numbers_row(F, Z, i, centre_half_width, returns[0], returns[1], steps, numbers)
    return True
