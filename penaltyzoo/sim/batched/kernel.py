"""One cycle of every live trial: ``Simulator.step`` (a dash) and ``Simulator.step_catch`` (the
goalie's catch, :mod:`penaltyzoo.sim.catch`) on trial ``i``, the loop over the batch, and the
reset (with the drawn start of :mod:`penaltyzoo.sim.start`)."""

from __future__ import annotations

import math

from penaltyzoo.sim.batched.jit import inlined, kernel
from penaltyzoo.sim.batched.judge import extrapolate, judge_end_of_cycle, judge_swept
from penaltyzoo.sim.batched.layout import (
    BVX,
    BVY,
    BX,
    BY,
    CATCH_ALLOWED,
    CROSS_Y,
    CYCLE,
    EV_NONE,
    KICK_CYCLE,
    KICKED,
    KVX,
    KVY,
    KX,
    KY,
    LAST_DX,
    LAST_DY,
    NO_OUTCOME,
    OUTCOME,
    P_BALL_AMAX,
    P_BALL_R,
    P_BALL_RAND,
    P_BALL_VMAX,
    P_CATCH_BAN,
    P_CATCH_L,
    P_CATCH_MAX,
    P_CATCH_MIN,
    P_CATCH_P,
    P_CATCH_W,
    P_DT,
    P_END_OF_CYCLE,
    P_NOISE_BALL,
    P_NOISE_KEEPER,
    P_PLAYER_DECAY,
    P_PLAYER_R,
    P_PLAYER_RAND,
    P_PLAYER_VMAX,
    SAVE,
    SHOT_ANGLE,
    SHOT_POWER,
    SHOT_SET,
    SHOT_SPEED,
    TIMEOUT,
    TOUCHED,
    TRUNCATED,
    U_INDEX,
)
from penaltyzoo.sim.batched.motion import accelerate, confine_keeper, kick_accel, uniform
from penaltyzoo.sim.batched.sweeps import after_event, post_sweep, sweep


@inlined
def ball_velocity(F, Z, U, P, i):
    """The ball's velocity this cycle: the kick, if it is struck now, then motion and noise."""
    ax, ay = 0.0, 0.0
    if Z[SHOT_SET, i] != 0 and Z[KICKED, i] == 0 and Z[CYCLE, i] >= Z[KICK_CYCLE, i]:
        ax, ay = kick_accel(F, Z, U, P, i)
        Z[KICKED, i] = 1
    bvx, bvy = F[BVX, i], F[BVY, i]
    if ax != 0.0 or ay != 0.0 or bvx != 0.0 or bvy != 0.0:
        bvx, bvy = accelerate(U, Z, i, bvx, bvy, ax, ay, P[P_BALL_VMAX], P[P_BALL_RAND],
                              P[P_NOISE_BALL] != 0.0)
    if Z[KICKED, i] != 0 and math.isnan(F[SHOT_SPEED, i]):
        F[SHOT_SPEED, i] = math.hypot(bvx, bvy)
    return bvx, bvy


@inlined
def step_one(F, Z, U, P, i, dash_ax, dash_ay):
    """``Simulator.step``: one cycle of trial ``i`` with the keeper's dash acceleration."""
    bvx, bvy = ball_velocity(F, Z, U, P, i)
    kvx, kvy = accelerate(U, Z, i, F[KVX, i], F[KVY, i], dash_ax, dash_ay, P[P_PLAYER_VMAX],
                          P[P_PLAYER_RAND], P[P_NOISE_KEEPER] != 0.0)
    kvx, kvy = confine_keeper(F, P, i, kvx, kvy)
    end_of_cycle = P[P_END_OF_CYCLE] != 0.0
    t_end, event = 1.0, EV_NONE
    if bvx != 0.0 or bvy != 0.0:
        if end_of_cycle:
            t_end, event = post_sweep(F, P, i, bvx, bvy, 1.0, EV_NONE)
        else:
            t_end, event = sweep(F, Z, U, P, i, bvx, bvy, kvx, kvy)
    # as pymunk moves a kinematic body: position += (displacement / dt) * dt
    dt = P[P_DT]
    px, py = F[BX, i], F[BY, i]
    F[BX, i] = px + (bvx * t_end / dt) * dt
    F[BY, i] = py + (bvy * t_end / dt) * dt
    F[KX, i] = F[KX, i] + (kvx / dt) * dt
    F[KY, i] = F[KY, i] + (kvy / dt) * dt
    Z[CYCLE, i] += 1
    F[BVX, i], F[BVY, i] = after_event(F, Z, P, i, event, bvx, bvy)
    decay = P[P_PLAYER_DECAY]
    F[KVX, i], F[KVY, i] = kvx * decay, kvy * decay
    if end_of_cycle:
        judge_end_of_cycle(F, Z, U, P, i, px, py)
    else:
        judge_swept(F, Z, P, i, event)


@kernel
def catch_rect(P, rx, ry, direction):
    """:func:`catch.direction` and :func:`catch.in_area`: the bounded catch direction, and
    whether the ball at ``(rx, ry)`` from the goalie lies in its rectangle."""
    if math.isnan(direction):
        direction = math.degrees(math.atan2(ry, rx))
    direction = max(P[P_CATCH_MIN], min(P[P_CATCH_MAX], direction))
    th = math.radians(direction)
    c, s = math.cos(th), math.sin(th)
    along = rx * c + ry * s
    across = ry * c - rx * s
    half_width = P[P_CATCH_W] / 2.0
    inside = 0.0 <= along <= P[P_CATCH_L] and -half_width <= across <= half_width
    return direction, inside


@kernel
def punch(F, P, i, direction):
    """:func:`catch.punched`: the ball's velocity mirrored along the catch direction."""
    amax, vmax = P[P_BALL_AMAX], P[P_BALL_VMAX]
    th = math.radians(direction)
    c, s = math.cos(th), math.sin(th)
    vx, vy = F[BVX, i], F[BVY, i]
    along = vx * c + vy * s
    ax, ay = -2.0 * along * c, -2.0 * along * s
    norm = math.hypot(ax, ay)
    if norm > amax:
        ax, ay = ax * amax / norm, ay * amax / norm
    vx, vy = vx + ax, vy + ay
    speed = math.hypot(vx, vy)
    if speed > vmax:
        vx, vy = vx * vmax / speed, vy * vmax / speed
    F[BVX, i], F[BVY, i] = vx, vy


@kernel
def hold(F, Z, P, i):
    """``catch._hold``: the keeper steps to the ball and holds it; the trial is a save."""
    vx, vy = F[BVX, i], F[BVY, i]
    if vx != 0.0 or vy != 0.0:
        F[LAST_DX, i], F[LAST_DY, i] = vx, vy
    kx, ky = F[KX, i], F[KY, i]
    dx, dy = F[BX, i] - kx, F[BY, i] - ky
    d = math.hypot(dx, dy)
    if d != 0.0:
        move = (d - P[P_BALL_R] - P[P_PLAYER_R]) / d
        F[KX, i], F[KY, i] = kx + dx * move, ky + dy * move
    F[BVX, i], F[BVY, i], F[KVX, i], F[KVY, i] = 0.0, 0.0, 0.0, 0.0
    Z[CYCLE, i] += 1
    Z[OUTCOME, i] = SAVE
    Z[TOUCHED, i] = 1
    F[CROSS_Y, i] = extrapolate(F, Z, i)


@kernel
def catch_one(F, Z, U, P, i, direction):
    """``catch.step_catch``: the catch command (banned: nothing), a catch that holds the ball,
    or a failed roll that punches it; then the cycle, the keeper not dashing."""
    if Z[CYCLE, i] >= Z[CATCH_ALLOWED, i]:
        Z[CATCH_ALLOWED, i] = Z[CYCLE, i] + int(P[P_CATCH_BAN])
        rx, ry = F[BX, i] - F[KX, i], F[BY, i] - F[KY, i]
        aim, inside = catch_rect(P, rx, ry, direction)
        if inside:
            if P[P_CATCH_P] >= 1.0 or uniform(U, Z, i) < P[P_CATCH_P]:
                hold(F, Z, P, i)
                return
            punch(F, P, i, aim)
            Z[TOUCHED, i] = 1
    step_one(F, Z, U, P, i, 0.0, 0.0)


@kernel
def step_trial(F, Z, U, P, i, dash_ax, dash_ay, catch, catch_dir, max_cycles):
    """One cycle of live trial ``i`` with its keeper's command (a dash acceleration, or a catch
    ``catch_dir`` off the body); at ``max_cycles`` (the env's limit) a truncated timeout."""
    if catch:
        catch_one(F, Z, U, P, i, catch_dir)
    else:
        step_one(F, Z, U, P, i, dash_ax, dash_ay)
    if Z[OUTCOME, i] == NO_OUTCOME and Z[CYCLE, i] >= max_cycles:
        Z[OUTCOME, i] = TIMEOUT
        Z[TRUNCATED, i] = 1
        F[CROSS_Y, i] = extrapolate(F, Z, i)


@kernel
def step_all(F, Z, U, P, active, dash_ax, dash_ay, catch, catch_dir, max_cycles):
    """One cycle of every trial of ``active`` still on (outcome not yet set), each with its
    keeper's command (:func:`step_trial`)."""
    for i in range(F.shape[1]):
        if Z[OUTCOME, i] == NO_OUTCOME and active[i]:
            step_trial(F, Z, U, P, i, dash_ax[i], dash_ay[i], catch[i], catch_dir[i],
                       max_cycles)


@kernel
def arm_shot(F, Z, i, angle_deg, power, at_cycle):
    """``set_shot`` of trial ``i``: struck at the start of cycle ``at_cycle`` (or now)."""
    F[SHOT_ANGLE, i] = angle_deg
    F[SHOT_POWER, i] = power
    Z[KICK_CYCLE, i] = max(at_cycle, Z[CYCLE, i])
    Z[SHOT_SET, i] = 1


@kernel
def refill(U, Z, generators, i):
    """Trial ``i``'s buffer: the rest moved to its front, the tail drawn from its generator."""
    j = Z[U_INDEX, i]
    kept = U.shape[1] - j
    for k in range(kept):
        U[i, k] = U[i, j + k]
    U[i, kept:] = generators[i].random(j)
    Z[U_INDEX, i] = 0


@kernel
def top_up_rows(U, Z, generators, mask, limit):
    """``BatchedSimulator.top_up``: each trial of ``mask`` that has read past ``limit`` of its
    buffer refills it."""
    for i in range(U.shape[0]):
        if mask[i] and Z[U_INDEX, i] > limit:
            refill(U, Z, generators, i)
