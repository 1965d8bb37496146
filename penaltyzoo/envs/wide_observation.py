"""``kinematic_wide``: the kinematic observation with the ball's position scaled by ``reach``
metres (20 by default) rather than the penalty distance, so that a ball anywhere over the penalty
area -- the general keeper's shots (:mod:`penaltyzoo.sim.start`) -- is seen unclipped, and the
same ball reads the same on every preset (the thesis's penalties included)."""

from __future__ import annotations

from penaltyzoo.envs.inputs import check_number
from penaltyzoo.envs.observations import KinematicObservation
from penaltyzoo.sim.presets import Preset


class WideKinematicObservation(KinematicObservation):
    """:class:`KinematicObservation` with the ball's offsets scaled by ``reach`` (m)."""

    name = "kinematic_wide"

    def __init__(self, preset: Preset, reach: float = 20.0) -> None:
        super().__init__(preset)
        check_number("observation_options.reach", reach, 1e-3)
        self.scale[0] = self.scale[1] = float(reach)
