"""The one naming of sides used by the simulator, the records, the analysis and the plots.

Frame: the origin is the centre of the goal mouth on the goal line, ``x`` points from the goal
toward the kicker, ``y`` runs along the goal line.  Sides are named **from the keeper's point of
view**, standing in its goal and facing the kicker: ``+y`` is the keeper's *left*, ``-y`` its
*right*.  (The kicker, facing the goal, sees the keeper's left on its own right.)  A shot angle is
measured at the ball from the straight line to the goal centre, positive toward ``+y``, so a
positive angle is a shot to the keeper's left.
"""

from __future__ import annotations

import math

LEFT = "left"
CENTRE = "centre"
RIGHT = "right"
SIDES = (LEFT, CENTRE, RIGHT)


def side_of(y: float, centre_half_width: float) -> str:
    """Side of a point on the goal line; ``centre`` within ``centre_half_width`` of the middle.

    A missing crossing point (NaN: the ball was moving away from the goal) has side ``centre``
    only if the caller says so; here it is reported as ``"none"``.
    """
    if math.isnan(y):
        return "none"
    if y > centre_half_width:
        return LEFT
    if y < -centre_half_width:
        return RIGHT
    return CENTRE


def mirror_y(y: float) -> float:
    """The left-right reflection that maps the pitch onto itself."""
    return -y
