"""The ball's start (penaltyzoo.sim.start): the penalty spot draws nothing, a drawn start stays
in its area and is aimed from where it lies, and bad start fields are refused by name."""

from __future__ import annotations

import math

import numpy as np
import pytest

from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import make_preset
from penaltyzoo.sim.start import START_FIELDS, draw_start, goal_bearing


def test_a_penalty_spot_preset_draws_nothing_and_reads_as_before():
    sim = Simulator(make_preset("hfo"))
    rng = np.random.default_rng(5)
    before = rng.bit_generator.state
    sim.reset(rng)
    assert rng.bit_generator.state == before
    assert sim.ball_pos == (11.0, 0.0) and sim.shot_bearing == 0.0
    assert not set(START_FIELDS) & set(make_preset("hfo").as_dict())
    assert set(START_FIELDS) <= set(make_preset("general").as_dict())


def test_drawn_positions_fill_the_area_symmetrically():
    p = make_preset("general")
    rng = np.random.default_rng(0)
    pts = np.array([draw_start(p, rng.random) for _ in range(4000)])
    r, ang = np.hypot(pts[:, 0], pts[:, 1]), np.degrees(np.arctan2(pts[:, 1], pts[:, 0]))
    assert r.min() >= 6.0 and r.max() <= 20.0 and np.abs(ang).max() <= 60.0
    assert np.all(pts[:, 2:] == 0.0)                       # at rest
    assert abs(np.mean(pts[:, 1] > 0) - 0.5) < 0.03        # neither side favoured
    # uniform over the area: the median radius is sqrt((6^2 + 20^2) / 2)
    assert abs(np.median(r) - math.sqrt((36 + 400) / 2)) < 0.4


def test_a_moving_start_rolls_within_its_speeds():
    p = make_preset("general_moving")
    rng = np.random.default_rng(1)
    speeds = [math.hypot(*draw_start(p, rng.random)[2:]) for _ in range(500)]
    assert min(speeds) >= 0.3 and max(speeds) <= 1.0


@pytest.mark.parametrize("seed", range(5))
def test_a_shot_at_angle_zero_goes_to_the_goal_centre_from_anywhere(seed):
    sim = Simulator(make_preset("general"), noise=False)
    sim.reset(np.random.default_rng(seed), keeper_y=30.0)   # the keeper out of the way
    sim.place_keeper(-2.0, 30.0)
    bx, by = sim.ball_pos
    assert sim.shot_bearing == pytest.approx(goal_bearing(bx, by))
    sim.set_shot(0.0, 100.0)
    while not sim.step():
        pass
    assert sim.outcome == "goal" and abs(sim.crossing_y) < 0.05


@pytest.mark.parametrize(("overrides", "named"), [
    ({"start_distance_min": 8.0, "start_distance_max": 6.0}, "start_distance_min"),
    ({"start_angle_max": 30.0}, "start_distance_max > 0"),
    ({"start_distance_min": 0.0, "start_distance_max": 10.0}, "start_distance_min"),
    ({"start_distance_min": 6.0, "start_distance_max": 50.0, "start_angle_max": 80.0},
     "touchline"),
    ({"start_speed_min": 0.5, "start_speed_max": 0.2}, "start_speed_min"),
    ({"start_speed_max": 9.0}, "ball_speed_max"),
    ({"start_angle_max": 95.0, "start_distance_min": 6.0, "start_distance_max": 10.0},
     "start_angle_max"),
])
def test_bad_start_fields_are_refused_by_name(overrides, named):
    with pytest.raises(ValueError, match=named):
        make_preset("hfo", overrides)
