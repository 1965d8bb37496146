"""A new trial in the batched arrays: ``Simulator.reset`` on the trials of a mask, with the
ball's drawn start (:func:`penaltyzoo.sim.start.draw_start`) from each trial's own stream."""

from __future__ import annotations

import math

from penaltyzoo.sim.batched.jit import kernel
from penaltyzoo.sim.batched.layout import (
    BEARING,
    BVX,
    BVY,
    BX,
    BY,
    CROSS_Y,
    KX,
    KY,
    LAST_DX,
    LAST_DY,
    NF,
    NI,
    NO_OUTCOME,
    OUTCOME,
    P_DRAWN,
    P_PENALTY_D,
    P_START_AMAX,
    P_START_DMAX,
    P_START_DMIN,
    P_START_VMAX,
    P_START_VMIN,
    POST_NX,
    SHOT_ANGLE,
    SHOT_POWER,
    SHOT_SPEED,
    U_INDEX,
)
from penaltyzoo.sim.batched.motion import uniform


@kernel
def draw_start(Z, U, P, i):
    """``start.draw_start``: ``(x, y, vx, vy)`` of the ball from four uniforms."""
    u_radius, u_angle = uniform(U, Z, i), uniform(U, Z, i)
    u_speed, u_heading = uniform(U, Z, i), uniform(U, Z, i)
    x, y = P[P_PENALTY_D], 0.0
    if P[P_START_DMAX] > 0.0:
        lo2, hi2 = P[P_START_DMIN] ** 2, P[P_START_DMAX] ** 2
        radius = math.sqrt(lo2 + u_radius * (hi2 - lo2))
        angle = math.radians(P[P_START_AMAX] * (2.0 * u_angle - 1.0))
        x, y = radius * math.cos(angle), radius * math.sin(angle)
    vx = vy = 0.0
    if P[P_START_VMAX] > 0.0:
        speed = P[P_START_VMIN] + u_speed * (P[P_START_VMAX] - P[P_START_VMIN])
        heading = (2.0 * u_heading - 1.0) * math.pi
        vx, vy = speed * math.cos(heading), speed * math.sin(heading)
    return x, y, vx, vy


@kernel
def reset_one(F, Z, U, P, i, keeper_y):
    """Trial ``i`` starts again: ball on the spot (or drawn), keeper at ``keeper_y`` on its
    line, nothing kicked, no outcome.  Its stream stays where it was."""
    u_index = Z[U_INDEX, i]
    for k in range(NF):
        F[k, i] = 0.0
    for k in range(NI):
        Z[k, i] = 0
    Z[U_INDEX, i] = u_index
    Z[OUTCOME, i] = NO_OUTCOME
    F[BX, i] = P[P_PENALTY_D]
    F[KX, i], F[KY, i] = 0.0, keeper_y
    F[SHOT_ANGLE, i], F[SHOT_POWER, i] = math.nan, math.nan
    F[SHOT_SPEED, i], F[CROSS_Y, i] = math.nan, math.nan
    F[LAST_DX, i], F[LAST_DY, i] = -1.0, 0.0
    F[POST_NX, i] = 1.0
    if P[P_DRAWN] != 0.0:
        x, y, vx, vy = draw_start(Z, U, P, i)
        F[BX, i], F[BY, i], F[BVX, i], F[BVY, i] = x, y, vx, vy
        F[BEARING, i] = math.degrees(math.atan2(-y, x))


@kernel
def reset_all(F, Z, U, P, mask, keeper_y):
    """Trials ``mask`` start again (:func:`reset_one`), trial i's keeper at ``keeper_y[i]``."""
    for i in range(F.shape[1]):
        if mask[i]:
            reset_one(F, Z, U, P, i, keeper_y[i])
