"""What a player needs to act in batch (:mod:`penaltyzoo.play.batch_match`), kept light: the
built-in players import it, and nothing here loads the batched engine."""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from penaltyzoo.sim.state import SimState

__all__ = ["ENGINES", "acts_in_batch", "row_info", "shoots_in_batch"]

# where frozen players' trials play: the AEC env, trial by trial (the reference), or the batched
# engine, many trials at once (penaltyzoo.play.batch_match)
ENGINES = ("scalar", "batched")


def acts_in_batch(agent: Any) -> bool:
    """Whether ``agent`` has a batched act (``act_batch``) it can use now (``batch_ready``,
    True unless it says otherwise)."""
    return callable(getattr(agent, "act_batch", None)) and bool(getattr(agent, "batch_ready",
                                                                        True))


def shoots_in_batch(agent: Any) -> bool:
    """Whether a kicker gives its next trials' shots in a block (``shots(n)``)."""
    return callable(getattr(agent, "shots", None)) and bool(getattr(agent, "batch_ready", True))


def row_info(infos: Mapping[str, np.ndarray], i: int) -> dict[str, Any]:
    """Row ``i`` of batched infos as the single env's info dict (its state a SimState)."""
    info = {k: v[i].item() for k, v in infos.items() if k != "state"}
    info["state"] = SimState(*(float(x) for x in infos["state"][i]))
    return info
