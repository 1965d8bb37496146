"""The simulator's state as one named record: what every observation encoder, reward and
scripted player reads, and what the env hands out as ``info["state"]``."""

from __future__ import annotations

from typing import NamedTuple


class SimState(NamedTuple):
    """Ball and keeper at the end of a cycle.  Positions in metres in the pitch frame (origin at
    the centre of the goal mouth on the goal line, ``x`` toward the kicker, ``+y`` the keeper's
    left); velocities in metres per cycle, after the cycle's decay (as rcssserver reports them).

    A ``NamedTuple``, so that it is as cheap to make as the tuple it replaces and unpacks the
    same way; read it by name.
    """

    ball_x: float
    ball_y: float
    ball_vx: float
    ball_vy: float
    keeper_x: float
    keeper_y: float
    keeper_vx: float
    keeper_vy: float

    @property
    def ball_moving(self) -> bool:
        return self.ball_vx != 0.0 or self.ball_vy != 0.0

    def mirrored(self) -> SimState:
        """The left-right reflection (``y -> -y``) of this state."""
        return SimState(self.ball_x, -self.ball_y, self.ball_vx, -self.ball_vy,
                        self.keeper_x, -self.keeper_y, self.keeper_vx, -self.keeper_vy)
