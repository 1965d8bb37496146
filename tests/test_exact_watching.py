"""The watching game's exact best responses (league.equilibrium.exact_watching,
watching_kicker, exact_keeper with the kicker in the loop) on games whose answer is known by
construction: the batched game plays the single env's trials (noise off: outcome for outcome);
against a keeper that dashes one way from the start, the kicker's backward induction waits,
sees the side and shoots the other, well above the best blind timed shot; it is never below a
kicker that watches (the reactive one); against a kicker that looks only at the last cycle,
the keeper's exact response is a feint; bad input is named."""

from __future__ import annotations

import numpy as np
import pytest

from penaltyzoo.envs.aec import KICKER, raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exact_game import WIDTH, ExactGame, Replicates
from penaltyzoo.league.equilibrium.exact_keeper import all_sequences, keeper_best_response
from penaltyzoo.league.equilibrium.exact_watching import WatchingGame
from penaltyzoo.league.equilibrium.watching_kicker import checked_mixture, watching_kicker_response
from penaltyzoo.league.equilibrium.watching_kickers import PrefixPolicy
from penaltyzoo.play.agent import build_agent

STAY = 6


@pytest.fixture(scope="module")
def game() -> WatchingGame:
    return WatchingGame(scenario_env("watching"), chunk=4096)


def _sides(game: WatchingGame) -> tuple[int, int]:
    """The hard shots inside the posts: to -y and to +y."""
    return game.shot_index(-22.6, 70), game.shot_index(22.6, 70)


def _single_env_outcome(env_kwargs: dict, seq: list[int], kicker_spec: str, kicker_args: dict,
                        seed: int) -> str:
    """One trial of the single env: the kicker agent, the keeper playing ``seq`` while the
    ball is at rest and the oracle agent after."""
    env = raw_env(**env_kwargs)
    env.reset(seed=seed)
    kicker = build_agent(kicker_spec, "kicker", env, **kicker_args)
    oracle = build_agent("oracle", "keeper", env)
    wait, cycle = len(env.kicker_action_table) - 1, 0
    while env.agents:
        obs, _, term, trunc, info = env.last()
        if term or trunc:
            env.step(None)
        elif env.agent_selection == KICKER:
            env.step(wait if env.shot_taken else kicker.act(obs, info))
        else:
            state = info["state"]
            at_rest = state[2] == 0.0 and state[3] == 0.0
            env.step(seq[cycle] if cycle < len(seq) and at_rest else oracle.act(obs, info))
            cycle += 1
    return env.last_record["outcome"]


@pytest.mark.parametrize("kicker", ["reactive", "patient", "timed"])
def test_batched_game_plays_the_single_envs_trials(kicker):
    """Noise off, so each trial is one trajectory; shots of 11.8 deg at power 70, which the
    keeper reaches or not by what it did in the run-up."""
    env = {**scenario_env("watching"), "noise": False}
    game = WatchingGame(env, chunk=64)
    right, left = game.shot_index(-11.75, 70), game.shot_index(11.75, 70)
    shot = {"angle": 11.75, "power": 70.0}
    rule, spec, args = {
        "reactive": (game.reactive(right, left, left), "reactive", shot),
        "patient": (game.reactive(right, left, left, patient=True), "reactive",
                    {**shot, "patient": True}),
        "timed": (game.timed(left, 2), "timed", {**shot, "cycle": 2}),
    }[kicker]
    seqs = [[STAY] * 6, [STAY, STAY, STAY, 4, 2, STAY], [2] * 6, [5, 5, STAY, 1, 1, 1],
            [STAY] * 5 + [5], [STAY] * 5 + [2], [STAY] * 4 + [2, 2], [0, 3, 0, 3, 0, 3],
            [5] * 6, [1, 1, 4, 4, STAY, STAY]]
    play = game.with_kickers([rule])
    reps = Replicates(np.zeros(1, np.int64), np.random.default_rng(0).random((1, WIDTH)))
    seen = set()
    for seq in seqs:
        batched = play.saves(np.asarray([seq]), reps, (np.zeros(1, int), np.zeros(1, int)))[0]
        single = _single_env_outcome(env, seq, spec, args, seed=3)
        assert batched == (single != "goal"), (seq, single)
        seen.add(single)
    assert "goal" in seen and len(seen) > 1           # the run-ups tell the outcomes apart


def test_kicker_waits_sees_the_side_and_shoots_away(game):
    left_dash, right_dash = int(np.argmax(game.ay)), int(np.argmin(game.ay))
    S = np.array([[left_dash] * 6, [right_dash] * 6])
    r = watching_kicker_response(game, S, [0.5, 0.5], trials=200, fresh=1500, seed=1)
    assert np.all(r.shot_cycles >= 1)                  # it waits to see
    for k, row in enumerate(S):
        code = sum(int(a) * 7 ** i for i, a in enumerate(row[:r.shot_cycles[k]]))
        shot = r.policy.actions[r.shot_cycles[k]][code]
        assert np.sign(game.angles[shot]) == -np.sign(game.ay[row[0]])    # the other side
    assert r.tree.value > r.blind.value + 0.05         # seeing is worth it here
    lo, hi = r.tree.interval
    assert lo <= r.tree.value <= hi and r.tree.trials == 1500


def test_backward_induction_bounds_a_watching_kicker(game):
    right, left = _sides(game)
    S = np.array([[STAY] * 6, [STAY] * 3 + [2] * 3, [STAY] * 3 + [5] * 3, [STAY] * 5 + [2]])
    w = np.array([0.4, 0.2, 0.2, 0.2])
    r = watching_kicker_response(game, S, w, trials=300, fresh=3000, seed=2)
    n = 3000
    rng = np.random.default_rng(9)
    reactive = game.with_kickers([game.reactive(right, left, left)])
    reps = Replicates(np.zeros(n, np.int64), rng.random((n, WIDTH)))
    goals = 1.0 - reactive.saves(S, reps, (rng.choice(len(S), n, p=w), np.arange(n))).mean()
    assert r.tree.value >= goals - 2.5 * np.sqrt(2 * 0.25 / n)


def test_keeper_feints_a_kicker_that_looks_at_the_last_cycle(game):
    right, left = _sides(game)
    play = game.with_kickers([game.reactive(right, left, left, patient=True),
                              game.reactive(right, left, right, patient=True)])
    seqs = np.array([STAY, 2, 5])[all_sequences(3, game.blind)]
    r = keeper_best_response(play, [0.5, 0.5], seed=3, sequences=seqs, fresh=3000)
    moves = game.ay[list(r.sequence)]
    assert moves.max() > 0 > moves.min()               # both ways: a feint
    stand = keeper_best_response(play, [0.5, 0.5], seed=4, sequences=seqs[:1], fresh=3000)
    assert r.value > stand.value + 0.03


def test_bad_input_is_named(game):
    with pytest.raises(ValueError, match="WatchingGame one that may wait"):
        WatchingGame(scenario_env("contested"))
    with pytest.raises(ValueError, match="cannot see the keeper"):
        ExactGame(scenario_env("watching"))
    with pytest.raises(ValueError, match="no kickers"):
        game.mix([1.0])
    with pytest.raises(ValueError, match="kicker_mix must be 1"):
        game.with_kickers([game.timed(0, 5)]).mix([1.0, 1.0])
    with pytest.raises(ValueError, match="the oracle's -1 is not one"):
        checked_mixture(game, [[-1] * 6], [1.0])
    with pytest.raises(ValueError, match="weights must be 1"):
        checked_mixture(game, [[STAY] * 6], [1.0, 0.0])
    with pytest.raises(ValueError, match="must know the empty prefix"):
        PrefixPolicy([{}] * 6, [{}] * 6, 7, game.wait)(np.zeros((8, 1)), 0, np.zeros(1, int))
    late = game.with_kickers([game.timed(0, 9)])
    reps = Replicates(np.zeros(1, np.int64), np.random.default_rng(0).random((1, WIDTH)))
    with pytest.raises(ValueError, match="must shoot"):
        late.saves(np.full((1, 6), STAY), reps, (np.zeros(1, int), np.zeros(1, int)))
