"""What the deep learners see: the env's observation, and optionally the clock.

The keeper's ``kinematic`` observation is the same at every cycle of the run-up while the
keeper stands still (the ball waits on its spot), so a keeper that sees only it cannot tell
"wait three cycles, then dash" from "dash now".  ``clock`` appends the cycle as a one-hot over
the blind cycles ``0 .. blind - 1`` and one slot for every later cycle: the env's info
``cycle``, which the single env and the batched games both report.
"""

from __future__ import annotations

import numpy as np


def clock_width(blind: int, clock: bool) -> int:
    """How many features the clock adds."""
    return blind + 1 if clock else 0


def with_clock(obs: np.ndarray, cycles: np.ndarray, blind: int, clock: bool) -> np.ndarray:
    """``obs`` (n, d) with the one-hot clock of ``cycles`` (n,) appended, as float32."""
    obs = np.asarray(obs, np.float32).reshape(len(cycles), -1)
    if not clock:
        return obs
    hot = np.zeros((len(cycles), blind + 1), np.float32)
    hot[np.arange(len(cycles)), np.minimum(np.asarray(cycles, np.int64), blind)] = 1.0
    return np.concatenate((obs, hot), axis=1)
