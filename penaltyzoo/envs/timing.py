"""When the kicker decides, and what it may do at each cycle.

By default the kicker decides once, at once: its shot is chosen before the first cycle and
struck at cycle ``run_up_cycles``, unseen by the keeper until the ball moves.  With
``kicker_may_wait=True`` it acts every cycle until it shoots, seeing the keeper move: each cycle
it either shoots (struck that very cycle) or takes :data:`WAIT`, the last entry of its action
table, and at cycle ``run_up_cycles`` it must shoot (the wait is masked).  The wait needs a
discrete kicker (``kicker_actions="aim"``).

The parallel env (:mod:`penaltyzoo.envs.parallel`) has every agent act every cycle, so its kicker
always has the wait, as its no-op: the only valid action once it has shot.
"""

from __future__ import annotations

from typing import Any

import numpy as np

from penaltyzoo.envs.actions import Action

# "Not this cycle": the kicker's wait, and its no-op once it has shot.
WAIT = Action("wait", 0.0, 0.0)


def checked_may_wait(value: Any, kicker_actions: str) -> bool:
    """``kicker_may_wait`` as a bool, or a ValueError naming what is wrong."""
    if not isinstance(value, (bool, np.bool_)):
        raise ValueError(f"kicker_may_wait must be True or False, got {value!r}")
    if value and kicker_actions != "aim":
        raise ValueError("kicker_may_wait needs kicker_actions='aim': the wait is a discrete "
                         f"action, and kicker_actions is {kicker_actions!r}")
    return bool(value)


def with_wait(table: tuple[Action, ...]) -> tuple[Action, ...]:
    """The kicker's action table with :data:`WAIT` as its last entry."""
    return tuple(table) + (WAIT,)


def may_wait(waiting: bool, shot_taken: bool, cycle: int, run_up_cycles: int) -> bool:
    """Whether a kicker that has not shot may wait this cycle (a kicker that has shot only
    waits)."""
    return waiting and not shot_taken and cycle < run_up_cycles


def kicker_mask(size: int, shots: int, shot_taken: bool, can_wait: bool) -> np.ndarray:
    """The kicker's int8 action mask over ``size`` indices: the ``shots`` shots (indices
    ``0..shots-1``) until it has shot, the wait (index ``shots``) when it may wait or has shot;
    any index past the wait is padding, never valid."""
    mask = np.zeros(size, np.int8)
    if not shot_taken:
        mask[:shots] = 1
    if shot_taken or can_wait:
        mask[shots] = 1
    return mask
