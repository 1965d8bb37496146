"""The two rules by which the referee reads a cycle (a preset's ``capture_rule``).

``end_of_cycle`` is HFO's referee, ``HFORef::analyse`` in HFO's rcssserver fork 15.2.2
(``src/referee.cpp``).  It looks at the positions at the end of each cycle only, in this order:

1. **goal**: ``Referee::crossGoalLine(RIGHT, M_prev_ball_pos)``: the segment from the ball's
   previous position to its present one crosses the line ``goal_line + ball_size`` (the whole
   ball over the goal line), and where it crosses is within ``goal_width/2 + goal_post_radius``
   of the middle (``goal_limit`` here);
2. **out of bounds**: ``!inHFOArea(M_prev_ball_pos)``: the ball's *previous* position lies
   outside the half field, so a ball is called out one cycle after it left;
3. captured after ``TURNOVER_TIME`` = 2 cycles of possession by a defender other than the goalie
   (no such player here);
4. **out of time**: the ball untouched for ``hfo_max_untouched_time``, or the trial too long;
5. **captured**: a defender's centre within ``kickable_area`` of the ball's
   (``distance2 < kickable_area**2``); the goalie (unum 1) captures at once.

A ball can therefore pass through the goalie's circle between two checks and HFO lets it through.
After HFO's rules the package adds the RoboCup rule that a ball that stops counts for the keeper.

``swept`` finds the first moment within the cycle at which the ball reaches the keeper's capture
circle or its centre the goal line, so nothing passes between two checks: the rule for bodies that
block a ball (the robots' scale) and for the physics tests that need it.

The functions below are HFO's tests in the package's frame: the goal line is ``x = 0``, the goal
at ``x < 0`` and the field at ``0 <= x <= field_length``.
"""

from __future__ import annotations

import math
from typing import TYPE_CHECKING

if TYPE_CHECKING:
    from penaltyzoo.sim.physics import Simulator

CAPTURE_RULES = ("end_of_cycle", "swept")


def hfo_goal(prev_x: float, prev_y: float, x: float, y: float, ball_radius: float,
             goal_limit: float) -> bool:
    """``Referee::crossGoalLine``: the ball went wholly over the line, between the posts, this
    cycle (from ``(prev_x, prev_y)`` to ``(x, y)``)."""
    line = -ball_radius
    if prev_x == x or x >= line or prev_x < line:      # not moving across, not over, or over before
        return False
    if prev_x < 0.0 and abs(prev_y) > goal_limit:      # already behind the line, beside the goal
        return False
    y_at_line = prev_y + (y - prev_y) * (line - prev_x) / (x - prev_x)
    return abs(y_at_line) <= goal_limit


def in_field(x: float, y: float, field_length: float, half_width: float) -> bool:
    """``HFORef::inHFOArea``: from the goal line to the far end, touchline to touchline."""
    return 0.0 <= x <= field_length and abs(y) <= half_width


def line_crossing_y(prev_x: float, prev_y: float, x: float, y: float) -> float:
    """Where the segment from ``(prev_x, prev_y)`` to ``(x, y)`` crosses the goal line; the
    caller knows that it does (``prev_x > 0 >= x``)."""
    return prev_y + (y - prev_y) * prev_x / (prev_x - x)


def judge_swept(sim: Simulator, event: str | None) -> None:
    """The swept rule on ``sim``'s cycle, whose sweep ended it at ``event`` ("line", "capture",
    "out", or None for none)."""
    p = sim.preset
    bx, by = sim.bx, sim.by
    if event == "line":
        sim.crossing_y = by
        sim.outcome = "goal" if abs(by) <= p.goal_limit else sim._not_goal("wide")
    elif event == "capture":
        # a catch after an earlier parry is still a save: the keeper ends holding the ball
        sim.outcome = "save"
        sim.touched = True
        sim.crossing_y = sim._extrapolate()
    elif event == "out" or not (-p.goal_depth <= bx <= p.field_length
                                and abs(by) <= p.field_width / 2):
        sim.outcome = sim._not_goal("wide")
        sim.crossing_y = sim._extrapolate()
    elif not sim.kicked:
        if sim.cycle >= p.max_trial_cycles:
            sim.outcome = "timeout"
    elif math.hypot(*sim.ball_vel) < p.stop_speed:
        sim.outcome = sim._not_goal("stopped")
        sim.crossing_y = sim._extrapolate()
    elif (sim.cycle - sim.kick_cycle >= p.ball_timeout_cycles
          or sim.cycle >= p.max_trial_cycles):
        sim.outcome = sim._not_goal("timeout")
        sim.crossing_y = sim._extrapolate()


def judge_end_of_cycle(sim: Simulator, px: float, py: float) -> None:
    """HFO's referee on where ``sim``'s cycle ended, its ball having come from ``(px, py)``:
    sets the outcome (if the trial ends) and the crossing point."""
    p = sim.preset
    bx, by = sim.bx, sim.by
    if px > 0.0 >= bx:
        sim.crossing_y = line_crossing_y(px, py, bx, by)
    rx, ry = bx - sim.kx, by - sim.ky
    inside = rx * rx + ry * ry < p.capture_distance * p.capture_distance
    # (the cheap tests first, on the hot path: hfo_goal only once the ball is over the line)
    if bx < -p.ball_radius and hfo_goal(px, py, bx, by, p.ball_radius, p.goal_limit):
        sim.outcome = "goal"
    elif not in_field(px, py, p.field_length, sim._half_width):
        sim.outcome = sim._not_goal("wide")
        if math.isnan(sim.crossing_y):               # it left by a touchline or the far end
            sim.crossing_y = sim._extrapolate()
    elif sim.cycle >= p.max_trial_cycles or (
            sim.kicked and sim.cycle - sim.kick_cycle >= p.ball_timeout_cycles):
        sim.outcome = sim._not_goal("timeout") if sim.kicked else "timeout"
        sim.crossing_y = sim._extrapolate()
    elif inside and _captured(sim, rx, ry):
        sim.outcome = "save"
        sim.touched = True
        sim.ball_vel = (0.0, 0.0)                    # the goalie holds it
        sim.crossing_y = sim._extrapolate()
    elif sim.kicked and math.hypot(*sim.ball_vel) < p.stop_speed:
        sim.outcome = sim._not_goal("stopped")
        sim.crossing_y = sim._extrapolate()
    if not inside:
        sim.inside_capture = False


def _captured(sim: Simulator, rx: float, ry: float) -> bool:
    """The ball, at ``(rx, ry)`` from the keeper, is within the capture distance.  A capture
    that fails its ``catch_probability`` roll deflects the ball away from the keeper (a parry),
    and the keeper cannot try again until the ball has left its circle."""
    p = sim.preset
    if sim.inside_capture:
        return False
    if p.catch_probability >= 1.0 or sim.uniform() < p.catch_probability:
        return True
    d = math.hypot(rx, ry) or 1.0
    nx, ny = rx / d, ry / d
    vx, vy = sim.ball_vel
    dot = vx * nx + vy * ny
    if dot < 0.0:
        e = p.parry_restitution
        sim.ball_vel = (vx - (1.0 + e) * dot * nx, vy - (1.0 + e) * dot * ny)
    sim.touched = True
    sim.inside_capture = True
    return False
