"""The simulator moves its kinematic bodies on its own floats (``sim/physics.py``): the sum is
the one pymunk's ``Space.step`` makes (Chipmunk's ``cpBodyUpdatePosition``), bit for bit, signs
of zero included, and the bodies stand where the simulator says when they are read."""

from __future__ import annotations

import math

import numpy as np
import pymunk

from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import make_preset


def _pymunk_move(x: float, y: float, vx: float, vy: float, dt: float) -> tuple[float, float]:
    """Where pymunk puts a kinematic body at (x, y) given the velocity the simulator gave
    its bodies before (``(v * t_end) / dt`` m/s, ``t_end`` = 1 in a cycle without an event)."""
    space = pymunk.Space()
    body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
    space.add(body, pymunk.Circle(body, 0.1))
    body.position = (x, y)
    body.velocity = (vx * 1.0 / dt, vy * 1.0 / dt)
    space.step(dt)
    return tuple(body.position)


def _same(a: float, b: float) -> bool:
    return a == b and math.copysign(1.0, a) == math.copysign(1.0, b)


def _cases(rng: np.random.Generator, n: int):
    special = [0.0, -0.0, 1e-300, -1e-17, 0.1, -0.1, 2.7, -3.0]
    for i in range(n):
        ball = [rng.uniform(8.0, 40.0), rng.uniform(-20.0, 20.0)]
        bvel = list(rng.uniform(-0.5, 0.5, 2))
        keeper = [rng.uniform(4.0, 8.0), rng.uniform(-8.0, 8.0)]   # clear of the mouth
        kvel = list(rng.uniform(-0.4, 0.4, 2))
        if i < len(special) ** 2:            # every pair of special values, once
            bvel[1] = kvel[1] = special[i % len(special)]
            keeper[1] = special[i // len(special)] * 0.0 if i % 3 == 0 else keeper[1]
            bvel[0] = -0.0 if i % 2 else bvel[0]
        yield ball, bvel, keeper, kvel


def test_a_cycle_moves_the_bodies_as_pymunk_does():
    sim = Simulator(make_preset("hfo"), noise=False)
    dt = sim.dt
    for ball, bvel, keeper, kvel in _cases(np.random.default_rng(7), 3000):
        sim.reset(sim.rng)
        sim.place_ball(*ball, *bvel)
        sim.place_keeper(*keeper, *kvel)
        want_ball = _pymunk_move(*ball, *bvel, dt)
        want_keeper = _pymunk_move(*keeper, *kvel, dt)
        sim.step(0.0, 0.0)
        got = (sim.bx, sim.by, sim.kx, sim.ky)
        assert all(map(_same, got, want_ball + want_keeper)), (ball, bvel, keeper, kvel, got)


def test_the_bodies_stand_where_the_simulator_says():
    sim = Simulator(make_preset("hfo"))
    sim.set_shot(10.0, 60.0)
    for _ in range(6):
        if sim.step(100.0, 90.0):
            break
    assert sim.ky > 0.0 and sim.bx < sim.preset.penalty_distance      # both have moved
    assert tuple(sim.ball_body.position) == (sim.bx, sim.by)
    assert tuple(sim.keeper_body.position) == (sim.kx, sim.ky)
    assert sim.ball_body in sim.space.bodies and sim.keeper_body in sim.space.bodies
