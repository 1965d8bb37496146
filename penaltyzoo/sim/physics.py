"""The penalty simulator: one pymunk ``Space`` holding ball, keeper, kicker, posts and field.

Motion follows rcssserver, once per cycle and in its order: ``vel += accel`` (accel capped),
``|vel|`` capped, noise ``vel += polar(U(0, rand*|vel|), U(-pi, pi))``, ``pos += vel``,
``vel *= decay``.  Velocities here are in metres per cycle; the pymunk bodies are kinematic, so
SI units hold inside the space with ``dt`` = one cycle in seconds.  Only ``p += (v + v_bias) *
dt`` (Chipmunk's ``cpBodyUpdatePosition``) moves a kinematic body: the simulator sums it on its
own floats, bit for bit (``tests/test_kinematic.py``), and a body stands there when read.

pymunk has no continuous collision detection and a ball at the 3 m/cycle cap moves 35 ball radii
a cycle, so the ball is never left to pymunk's contact solver: each cycle its path is swept
against the posts with ``Space.segment_query``, as rcssserver sweeps it.  The referee reads the
cycle by the preset's ``capture_rule`` (:mod:`penaltyzoo.sim.referee`): ``end_of_cycle``, HFO's, on
the positions at the end of the cycle; or ``swept``, where the ball's path is also swept against
the keeper's capture circle (the relative motion of the two centres, solved exactly) and the goal
line, and the earliest event in the cycle wins.  The kick is :mod:`penaltyzoo.sim.kick`'s, the
goalie's catch :mod:`penaltyzoo.sim.catch`'s.

Outcomes follow HFO's referee and the RoboCup rule that a miss, a stopped ball or a ball that never
arrives counts for the keeper.  Nothing in this module knows about learning.
"""

from __future__ import annotations

import math

import numpy as np
import pymunk

from penaltyzoo.core.sides import side_of
from penaltyzoo.sim import catch, kick, referee, start
from penaltyzoo.sim.noise import Noise, Uniforms
from penaltyzoo.sim.preset import Preset
from penaltyzoo.sim.state import SimState

_POSTS = 0b1
_MOVERS = 0b10
_new_tuple = tuple.__new__


class Simulator:
    """One penalty at a time.  ``reset``, then ``set_shot`` and ``step`` once per cycle."""

    def __init__(self, preset: Preset, noise: bool | Noise | dict = True) -> None:
        self.preset = preset
        self.noise = Noise.of(noise)
        self.space = pymunk.Space()
        self.space.gravity = (0.0, 0.0)
        self.dt = preset.cycle_seconds
        p = preset
        self._ball_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self._keeper_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        self.kicker_body = pymunk.Body(body_type=pymunk.Body.KINEMATIC)
        movers = pymunk.ShapeFilter(categories=_MOVERS, mask=0)
        for body, radius in ((self._ball_body, p.ball_radius),
                             (self._keeper_body, p.player_radius),
                             (self.kicker_body, p.player_radius)):
            shape = pymunk.Circle(body, radius)
            shape.filter = movers      # contacts are resolved by the sweeps, not the solver
            self.space.add(body, shape)
        static = self.space.static_body
        self.posts = []
        for sign in (1.0, -1.0):
            post = pymunk.Circle(static, p.post_radius, offset=(0.0, sign * p.half_goal))
            post.filter = pymunk.ShapeFilter(categories=_POSTS)
            self.posts.append(post)
        half_w = p.field_width / 2
        lines = [
            pymunk.Segment(static, (0.0, -half_w), (0.0, half_w), 0.0),      # goal line
            pymunk.Segment(static, (p.field_length, -half_w), (p.field_length, half_w), 0.0),
            pymunk.Segment(static, (-p.goal_depth, half_w), (p.field_length, half_w), 0.0),
            pymunk.Segment(static, (-p.goal_depth, -half_w), (p.field_length, -half_w), 0.0),
        ]
        for line in lines:
            line.sensor = True
            line.filter = pymunk.ShapeFilter(categories=0, mask=0)
        self.space.add(*self.posts, *lines)
        self._post_filter = pymunk.ShapeFilter(mask=_POSTS)
        # per-cycle constants, computed once (the same expressions as their uses had)
        self._keeper_y_limit = p.keeper_y_limit
        self._mouth_x = p.post_radius + p.player_radius
        self._back_x = -p.goal_depth + p.player_radius
        self._half_width = p.field_width / 2
        self._half_goal, self._post_reach = p.half_goal, p.ball_radius + p.post_radius
        self._end_of_cycle = p.capture_rule == "end_of_cycle"
        # the kicker stands at the preset's spot, facing the goal (-x), unless the start is drawn
        self._drawn_start = p.drawn_start
        bearing = math.radians(p.kicker_bearing)
        self.kicker_body.position = (p.penalty_distance + p.kicker_distance * math.cos(bearing),
                                     p.kicker_distance * math.sin(bearing))
        self._dashes: dict[tuple[float, float], tuple[float, float]] = {}
        # keep_trail: the ball's path for the renderer (and tests), off in an env that never renders
        self.keep_trail, self.rng = True, None
        self.reset(np.random.default_rng(0))

    # ------------------------------------------------------------------ state
    def reset(self, rng: np.random.Generator, keeper_y: float = 0.0) -> None:
        p = self.preset
        if rng is not self.rng or not hasattr(self, "uniform"):
            self.uniform = Uniforms(rng)
        self.rng = rng
        self.cycle = 0
        # the moving bodies' positions are these floats (the bodies take them when read)
        self.bx, self.by = p.penalty_distance, 0.0
        self.kx, self.ky = 0.0, float(keeper_y)
        self.ball_vel = (0.0, 0.0)
        self.keeper_vel = (0.0, 0.0)
        self.shot: tuple[float, float] | None = None   # (angle_deg, power)
        self.kick_cycle = 0
        self.kicked = False
        self.shot_speed = math.nan
        self.touched = False
        self.hit_post = False
        self.inside_capture = False
        self.catch_allowed_cycle = 0      # rcssserver's catch ban: no catch before this cycle
        self.outcome: str | None = None
        self.crossing_y = math.nan
        self.last_dir = (-1.0, 0.0)
        self._post_normal = (1.0, 0.0)
        self.trail: list[tuple[float, float]] = [(self.bx, self.by)]
        # a shot's angle is measured from the line to the goal centre: 0 from the penalty spot
        self.shot_bearing = 0.0
        if self._drawn_start:
            x, y, vx, vy = start.draw_start(p, self.uniform)
            self.place_ball(x, y, vx, vy)
            self.kicker_body.position = start.kicker_position(p, x, y)
            self.shot_bearing = start.goal_bearing(self.bx, self.by)

    def place_ball(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Put the ball at ``(x, y)`` moving ``(vx, vy)`` m/cycle, as rcssserver's trainer moves
        it (no speed cap: the server caps a speed only in a cycle with an acceleration).  For
        replaying reference measurements and staged situations; the kick's geometry stays the
        preset's."""
        self.bx, self.by = float(x), float(y)
        self.ball_vel = (float(vx), float(vy))
        self.trail = [(self.bx, self.by)]

    def place_keeper(self, x: float, y: float, vx: float = 0.0, vy: float = 0.0) -> None:
        """Put the keeper at ``(x, y)`` moving ``(vx, vy)`` m/cycle (the trainer's move)."""
        self.kx, self.ky = float(x), float(y)
        self.keeper_vel = (float(vx), float(vy))

    @property
    def ball_body(self) -> pymunk.Body:
        """The ball's kinematic body in the space, at the ball's position now."""
        self._ball_body.position = (self.bx, self.by)
        return self._ball_body

    @property
    def keeper_body(self) -> pymunk.Body:
        """The keeper's kinematic body in the space, at the keeper's position now."""
        self._keeper_body.position = (self.kx, self.ky)
        return self._keeper_body

    @property
    def ball_pos(self) -> tuple[float, float]:
        return (self.bx, self.by)

    @property
    def keeper_pos(self) -> tuple[float, float]:
        return (self.kx, self.ky)

    @property
    def done(self) -> bool:
        return self.outcome is not None

    def state(self) -> SimState:
        """Ball and keeper now: positions in m, velocities in m/cycle."""
        bv, kv = self.ball_vel, self.keeper_vel
        # SimState(...) without its Python-level __new__: this runs every cycle
        return _new_tuple(SimState, (self.bx, self.by, bv[0], bv[1], self.kx, self.ky, kv[0],
                                     kv[1]))

    # ------------------------------------------------------------------ actions
    def set_shot(self, angle_deg: float, power: float, at_cycle: int | None = None) -> None:
        """Arm the kick: struck at the start of cycle ``at_cycle`` (default: the next cycle)."""
        if self.kicked or self.shot is not None:
            raise RuntimeError("the kicker may touch the ball only once per trial")
        self.shot = (float(angle_deg), float(power))
        self.kick_cycle = self.cycle if at_cycle is None else max(at_cycle, self.cycle)

    def _kick_accel(self) -> tuple[float, float]:
        angle_deg, power = self.shot
        if self.shot_bearing:
            angle_deg += self.shot_bearing
        polar = self.uniform.polar if self.noise.kick else None
        sd = kick.aim_error_sd(self.preset, power)
        if polar is not None and sd > 0.0:
            # a preset's speed-accuracy rule (off in hfo, which then draws nothing here)
            angle_deg += sd * self.uniform.normal()
        return kick.kick_accel(self.preset, angle_deg, power, self.ball_vel, polar)

    def dash_accel(self, power: float, direction_deg: float) -> tuple[float, float]:
        """The acceleration a dash gives, relative to a body facing +x (the kicker), kept for
        the next cycles' lookups (a table's few dashes; a continuous set's forgotten past 64)."""
        if len(self._dashes) >= 64:
            self._dashes.clear()
        dash = self._dashes[power, direction_deg] = self.preset.dash_accel(power, direction_deg)
        return dash

    def _accelerate(self, vel, accel, speed_max, rand, noisy):
        vx, vy = vel
        if accel[0] != 0.0 or accel[1] != 0.0:     # the server caps only an accelerated speed
            vx, vy = vx + accel[0], vy + accel[1]
            speed = math.hypot(vx, vy)
            if speed > speed_max:
                vx, vy = vx * speed_max / speed, vy * speed_max / speed
                speed = speed_max
        else:
            speed = math.hypot(vx, vy) if noisy else 0.0
        if noisy and speed > 0.0:
            nx, ny = self.uniform.polar(rand * speed)
            vx, vy = vx + nx, vy + ny
        return vx, vy

    # ------------------------------------------------------------------ one cycle
    def step(self, keeper_power: float = 0.0, keeper_dir_deg: float = 0.0) -> bool:
        """Advance one cycle with the keeper dashing; returns True when the trial has ended."""
        if self.outcome is not None:
            raise RuntimeError("the trial has ended; reset() first")
        p = self.preset
        ball_accel = (0.0, 0.0)
        if self.shot is not None and not self.kicked and self.cycle >= self.kick_cycle:
            ball_accel = self._kick_accel()
            self.kicked = True
        bv = self.ball_vel
        if ball_accel[0] != 0.0 or ball_accel[1] != 0.0 or bv[0] != 0.0 or bv[1] != 0.0:
            bv = self._accelerate(bv, ball_accel, p.ball_speed_max, p.ball_rand,
                                  self.noise.ball)
        if self.kicked and self.shot_speed != self.shot_speed:     # NaN: the kick cycle
            self.shot_speed = math.hypot(*bv)
        dash = self._dashes.get((keeper_power, keeper_dir_deg)) or self.dash_accel(
            keeper_power, keeper_dir_deg)
        kv = self._accelerate(self.keeper_vel, dash, p.player_speed_max, p.player_rand,
                              self.noise.keeper)
        kv = self._confine_keeper(kv)
        t_end, event = 1.0, None
        if bv[0] != 0.0 or bv[1] != 0.0:
            t_end, event = self._post_sweep(bv) if self._end_of_cycle else self._sweep(bv, kv)
        # kinematic bodies: each moves by velocity * dt, one cycle's displacement, summed as
        # cpBodyUpdatePosition sums it (the + 0.0 is its zero v_bias: it keeps the zeros' signs)
        dt = self.dt
        px, py = self.bx, self.by
        self.bx = px + (bv[0] * t_end / dt + 0.0) * dt
        self.by = py + (bv[1] * t_end / dt + 0.0) * dt
        self.kx, self.ky = self.kx + (kv[0] / dt + 0.0) * dt, self.ky + (kv[1] / dt + 0.0) * dt
        self.cycle += 1
        if self.keep_trail:
            self.trail.append((self.bx, self.by))
        if event is None:       # the usual cycle: _post_event_velocity's last lines, inline
            if bv[0] != 0.0 or bv[1] != 0.0:
                self.last_dir = bv
            self.ball_vel = (bv[0] * p.ball_decay, bv[1] * p.ball_decay)
        else:
            self.ball_vel = self._post_event_velocity(event, bv)
        self.keeper_vel = (kv[0] * p.player_decay, kv[1] * p.player_decay)
        # the referee reads this cycle's end (self, read-only) and says what changes
        if self._end_of_cycle:
            v = referee.judge_end_of_cycle(p, self, px, py, self.uniform)
        else:
            v = referee.judge_swept(p, self, event)
        if v is None:
            return False
        self.outcome, self.crossing_y, self.touched = v.outcome, v.crossing_y, v.touched
        self.ball_vel, self.inside_capture = v.ball_vel, v.inside_capture
        return self.outcome is not None

    def step_catch(self, direction_deg: float = math.nan) -> bool:
        """Advance one cycle with the keeper's command a catch ``direction_deg`` off its body
        (NaN: at the ball), as :func:`penaltyzoo.sim.catch.judge_catch` judges it; returns True
        when the trial has ended (a catch that takes the ball ends it, a save).  A command the
        ban refuses does nothing; every other attempt starts a new ban, caught or not."""
        if self.outcome is not None:
            raise RuntimeError("the trial has ended; reset() first")
        if self.cycle >= self.catch_allowed_cycle:
            self.catch_allowed_cycle = self.cycle + self.preset.catch_ban_cycles
            c = catch.judge_catch(self.preset, (self.bx, self.by), (self.kx, self.ky),
                                  self.ball_vel, self.last_dir, self.kicked, direction_deg,
                                  self.uniform)
            self.ball_vel, self.touched = c.ball_vel, self.touched or c.touched
            if c.outcome is not None:
                self._hold(c)
                return True
        return self.step(0.0, 0.0)

    def _hold(self, c: catch.Catch) -> None:
        """The keeper has caught the ball: it stands holding it, and the cycle ends there."""
        self.kx, self.ky = c.keeper_pos
        self.keeper_vel = (0.0, 0.0)
        self.cycle += 1
        if self.keep_trail:
            self.trail.append((self.bx, self.by))
        self.outcome, self.crossing_y, self.last_dir = c.outcome, c.crossing_y, c.last_dir

    def _confine_keeper(self, kv: tuple[float, float]) -> tuple[float, float]:
        """The posts stop a keeper that stands in its goal mouth; the field edges stop it too."""
        kx, ky = self.kx, self.ky
        vx, vy = kv
        ny = ky + vy
        limit = self._keeper_y_limit
        if kx + vx < self._mouth_x and abs(ny) > limit >= abs(ky):
            vy = math.copysign(limit, ny) - ky
        if kx + vx < self._back_x:
            vx = self._back_x - kx
        return vx, vy

    def _sweep(self, bv, kv):
        """The earliest of capture, post and goal-line crossing within this cycle."""
        p = self.preset
        t_end, event = 1.0, None
        bx, by = self.bx, self.by
        # keeper capture: relative motion of the centres, exact
        rx, ry = bx - self.kx, by - self.ky
        R = p.capture_distance
        inside = rx * rx + ry * ry <= R * R
        if inside and not self.inside_capture:
            t_end, event = 0.0, "capture"
        elif not inside:
            self.inside_capture = False
            t = referee.first_contact(rx, ry, bv[0] - kv[0], bv[1] - kv[1], R)
            if t is not None:
                t_end, event = t, "capture"
        t_end, event = self._post_sweep(bv, t_end, event)
        x1, y1 = bx + bv[0], by + bv[1]
        # goal line: the ball's centre crossing x = 0
        if bx > 0.0 >= x1:
            t = bx / (bx - x1)
            if t < t_end:
                t_end, event = t, "line"
        elif event is None and not (0.0 <= x1 <= p.field_length
                                    and abs(y1) <= self._half_width):
            event = "out"
        if event == "capture" and p.catch_probability < 1.0 and (
                self.uniform() >= p.catch_probability):
            event = "parry"
        return t_end, event

    def _post_sweep(self, bv, t_end=1.0, event=None):
        """A post hit earlier than ``t_end`` in this cycle: a swept circle against the static
        post shapes, once the ball is near the line (rcssserver too sweeps the posts)."""
        bx, by = self.bx, self.by
        x1, y1 = bx + bv[0], by + bv[1]
        # pymunk is asked only of a path that passes near a post: within reach of the line and
        # of a post's y (the margin keeps the cull clear of rounding; pymunk decides the hit)
        reach, hg = self._post_reach, self._half_goal
        lo, hi = (by, y1) if by <= y1 else (y1, by)
        if min(bx, x1) <= reach and (lo - hg <= reach + 1e-6 and hg - hi <= reach + 1e-6
                                     or lo + hg <= reach + 1e-6 and -hg - hi <= reach + 1e-6):
            # only a hit the ball moves into counts: a ball that left a post last cycle starts
            # touching it (alpha 0) and would otherwise stick there
            for hit in self.space.segment_query((bx, by), (x1, y1), self.preset.ball_radius,
                                                self._post_filter):
                nx, ny = hit.normal
                if hit.alpha < t_end and bv[0] * nx + bv[1] * ny < 0.0:
                    t_end, event = hit.alpha, "post"
                    self._post_normal = (nx, ny)
        return t_end, event

    def _post_event_velocity(self, event, bv):
        p = self.preset
        vx, vy = bv
        if event == "capture":
            self.last_dir = (vx, vy)
            return (0.0, 0.0)
        if event in ("post", "parry"):
            if event == "post":
                nx, ny = self._post_normal
                e = p.post_restitution
                self.hit_post = True
            else:
                d = math.hypot(self.bx - self.kx, self.by - self.ky) or 1.0
                nx, ny = (self.bx - self.kx) / d, (self.by - self.ky) / d
                e = p.parry_restitution
                self.touched = True
                self.inside_capture = True
            dot = vx * nx + vy * ny
            if dot < 0.0:
                vx, vy = vx - (1.0 + e) * dot * nx, vy - (1.0 + e) * dot * ny
        if vx != 0.0 or vy != 0.0:
            self.last_dir = (vx, vy)
        return (vx * p.ball_decay, vy * p.ball_decay)

    def end(self, outcome: str = "timeout") -> None:
        """End the trial from outside (the env's max_cycles)."""
        if self.outcome is None:
            self.outcome = outcome
            self.crossing_y = referee.extrapolate(self.bx, self.by, self.last_dir, self.kicked)

    def record(self, centre_half_width: float, truncated: bool = False) -> dict:
        """The flat trial record of records.TRIAL_FIELDS."""
        angle, power = self.shot if self.shot is not None else (math.nan, math.nan)
        return {   # (in TRIAL_FIELDS's order)
            "outcome": self.outcome or "timeout", "shot_angle_deg": angle, "shot_power": power,
            "shot_speed": self.shot_speed, "crossing_y": self.crossing_y,
            "side": side_of(self.crossing_y, centre_half_width),
            "keeper_x": self.kx, "keeper_y": self.ky, "cycles": self.cycle,
            "touched": self.touched, "hit_post": self.hit_post, "truncated": truncated,
            "preset": self.preset.name,
        }
