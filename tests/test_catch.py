"""The goalie's catch (rcssserver's ``Player::goalieCatch``): its rectangle, its direction bound,
its ban, a failed roll's punch, and the ``thesis6_catch`` action set through the env.

The reach is checked against the server's own measurements in ``test_rcss_reference.py``; here
the rules around it, with numbers typed in from the server's parameters (catchable_area_l 1.2,
catchable_area_w 1.0, catch_ban_cycle 5).
"""

from __future__ import annotations

import math

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo.envs.actions import CATCH, KEEPER_ACTION_SETS, mirror_permutation
from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import make_preset

AREA_L, AREA_W, BAN = 1.2, 1.0, 5
CATCH_INDEX = 6                      # the catch of thesis6_catch


def staged(rel, ball_vel=(0.0, 0.0), **overrides) -> Simulator:
    """The keeper at (20, 0) facing +x, the ball at ``rel`` from it, noise off; the referee's
    capture shrunk to touching bodies, so that only the catch takes the ball."""
    sim = Simulator(make_preset("hfo", {"capture_distance": 0.386, **overrides}), noise=False)
    sim.reset(np.random.default_rng(0))
    sim.place_keeper(20.0, 0.0)
    sim.place_ball(20.0 + rel[0], rel[1], *ball_vel)
    return sim


@pytest.mark.parametrize("angle", [0.0, 45.0, 90.0, 135.0, 180.0, -90.0])
def test_a_catch_at_the_ball_reaches_the_rectangle_length(angle):
    for dist, caught in ((AREA_L - 0.01, True), (AREA_L + 0.01, False)):
        th = math.radians(angle)
        sim = staged((dist * math.cos(th), dist * math.sin(th)))
        assert sim.step_catch() is caught
        assert (sim.outcome == "save") is caught
        if caught:
            # the keeper steps to the ball until they touch, and both stop
            assert math.dist(sim.keeper_pos, sim.ball_pos) == pytest.approx(0.385, abs=1e-12)
            assert sim.state().keeper_vx == sim.state().ball_vx == 0.0
            assert sim.touched and sim.cycle == 1


def test_the_corner_of_the_rectangle_reaches_1_3():
    corner = math.hypot(AREA_L, AREA_W / 2)
    offset = math.degrees(math.atan2(AREA_W / 2, AREA_L))
    for dist, caught in ((corner - 0.01, True), (corner + 0.01, False)):
        assert staged((dist, 0.0)).step_catch(-offset) is caught
    # and aimed at the ball from there it is out of reach
    assert staged((corner - 0.01, 0.0)).step_catch() is False


def test_the_catch_direction_is_bounded_by_min_and_max_catch_angle():
    behind = (-1.0, 0.0)
    assert staged(behind).step_catch() is True                        # hfo: unbounded
    pm90 = {"min_catch_angle": -90.0, "max_catch_angle": 90.0}
    assert staged(behind, **pm90).step_catch() is False                # 19.0.0: +-90
    # at 135 deg, a catch bounded to 90 deg reaches only the part of the ball's direction that
    # the 1.0 m wide rectangle covers: 0.5 / sin(45 deg) = 0.707 m
    for dist, caught in ((0.69, True), (0.72, False)):
        th = math.radians(135.0)
        assert staged((dist * math.cos(th), dist * math.sin(th)), **pm90).step_catch() is caught


def first_cycle_in_reach(start: float, v: float) -> int:
    """The first cycle at whose start a ball rolling from ``start`` m toward the keeper at ``v``
    m/cycle (decay 0.94) lies within the catch's reach."""
    return next(n for n in range(200) if start - v * (1 - 0.94 ** n) / 0.06 <= AREA_L)


@pytest.mark.parametrize("ban", [0, BAN])
def test_every_attempt_starts_a_ban_of_catch_ban_cycles(ban):
    # a ball rolling slowly toward a keeper that tries to catch it every cycle
    start, v = 1.5, 0.05
    sim = staged((start, 0.0), ball_vel=(-v, 0.0), catch_ban_cycles=ban)
    while not sim.done:
        sim.step_catch()
    in_reach = first_cycle_in_reach(start, v)           # 8
    # the attempts fall on cycles 0, ban, 2 ban...: the first of them with the ball in reach
    expected = in_reach if ban == 0 else -(-in_reach // ban) * ban
    assert sim.outcome == "save"
    assert sim.cycle == expected + 1
    assert (ban == 0) or expected > in_reach


def test_a_failed_roll_punches_the_ball_back():
    sim = staged((1.0, 0.0), ball_vel=(-0.8, 0.0), catch_probability=0.0)
    assert not sim.step_catch()
    assert sim.touched and sim.outcome is None
    # the velocity mirrored along the catch direction (+x), then the cycle's decay
    assert sim.state().ball_vx == pytest.approx(0.8 * 0.94, abs=1e-12)
    # a punch is an acceleration: the accel cap bounds it
    sim = staged((1.0, 0.0), ball_vel=(-2.0, 0.0), catch_probability=0.0)
    sim.step_catch()
    assert sim.state().ball_vx == pytest.approx((-2.0 + 2.7) * 0.94, abs=1e-12)


def test_a_catch_of_a_shot_is_a_save_with_its_crossing_point():
    # a thesis kick at 20 deg; the keeper stands on its path where, at the start of cycle 8,
    # the ball is 1.15 m away: beyond HFO's capture circle (1.085) and within the catch's reach
    env = penaltyzoo.raw_env(preset="hfo", noise=False, keeper_actions="thesis6_catch",
                             keeper_stay=True)
    stay = len(env.keeper_action_table) - 1
    env.reset(seed=0)
    th = math.radians(20.0)
    ux, uy = -math.cos(th), math.sin(th)
    v0 = 40 * 0.027 * (1 + 0.25 * 0.285 / 0.7)
    along = v0 * (1 - 0.94 ** 8) / 0.06 + 1.15
    env.sim.place_keeper(11.0 + along * ux, along * uy)
    env.step(np.array([20.0, 40.0], np.float32))
    for _ in range(8):
        env.step(stay)
    assert math.dist(env.sim.ball_pos, env.sim.keeper_pos) == pytest.approx(1.15, abs=1e-9)
    env.step(CATCH_INDEX)
    record = env.last_record
    assert record["outcome"] == "save" and record["touched"] and record["cycles"] == 9
    assert math.dist(env.sim.ball_pos, env.sim.keeper_pos) == pytest.approx(0.385, abs=1e-12)
    assert record["crossing_y"] == pytest.approx(11.0 * math.tan(th), abs=1e-9)


def test_thesis6_catch_mirror_maps_the_catch_to_itself():
    actions = KEEPER_ACTION_SETS["thesis6_catch"]
    assert actions[:6] == KEEPER_ACTION_SETS["thesis6"]
    assert actions[CATCH_INDEX].kind == CATCH and math.isnan(actions[CATCH_INDEX].angle)
    perm = mirror_permutation(actions)
    assert perm is not None and perm[CATCH_INDEX] == CATCH_INDEX
    assert perm[:6] == mirror_permutation(KEEPER_ACTION_SETS["thesis6"])
    env = penaltyzoo.raw_env(keeper_actions="thesis6_catch", keeper_stay=True)
    assert env.action_space(penaltyzoo.KEEPER).n == 8
    assert env.keeper_mirror_action[CATCH_INDEX] == CATCH_INDEX


def test_a_catch_through_the_env_on_a_ball_out_of_reach_is_a_cycle_without_a_dash():
    env = penaltyzoo.raw_env(noise=False, keeper_actions="thesis6_catch")
    env.reset(seed=0)
    env.step(np.array([0.0, 40.0], np.float32))
    env.step(CATCH_INDEX)
    assert env.sim.cycle == 1 and env.sim.keeper_pos == (0.0, 0.0)
    assert env.sim.catch_allowed_cycle == BAN


@pytest.mark.parametrize("keeper", ["still", "oracle", "random"])
def test_the_scripted_keepers_play_with_a_catch_in_their_set(keeper):
    from penaltyzoo.play.agent import build_agent
    from penaltyzoo.play.match import Match

    env = penaltyzoo.raw_env(preset="hfo_code", keeper_actions="thesis6_catch")
    match = Match(env, build_agent(keeper, "keeper", env, 1),
                  build_agent("spread", "kicker", env, 2))
    outcomes = [match.play(t, learn=False)["outcome"] for t in range(30)]
    assert len(outcomes) == 30
    if keeper == "still":
        # it never catches: the still keeper's moves are the two gentlest dashes
        assert match.keeper.cycle_actions == [0, 3]
