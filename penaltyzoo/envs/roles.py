"""What the penalty env says about one of its two roles, as one named record.

:meth:`penaltyzoo.envs.aec.raw_env.describe` returns it; players are told the game from it (the
play layer's ``AgentContext`` is built from the two descriptions), so nothing outside the env
reads the env's own attributes to find out what a role sees and does.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

from gymnasium import spaces

from penaltyzoo.envs.actions import Action
from penaltyzoo.envs.observations import SignedPermutation
from penaltyzoo.sim.presets import Preset

ROLES = ("keeper", "kicker")


@dataclass(frozen=True)
class RoleDescription:
    """One role of the game: who plays it, what it sees, what it may do, and the pitch's
    left-right symmetry in its terms."""

    role: str                              # "keeper" or "kicker"
    agent: str                             # its PettingZoo agent id ("keeper_0", "kicker_0")
    observation_space: spaces.Space
    action_space: spaces.Space
    # The role's discrete action table (``action_space`` is Discrete(len(actions))); empty for a
    # continuous action space.
    actions: tuple[Action, ...]
    # The observation of the reflected state, as an explicit signed permutation of the features;
    # None where the encoder has no reflection.
    observation_mirror: SignedPermutation | None
    # action_mirror[a]: the index of the reflection of action a; None for a continuous space or
    # a table whose reflections are not all in it.
    action_mirror: tuple[int, ...] | None
    preset: Preset                         # the simulator's numbers
    config: Mapping[str, Any]              # the env's keyword arguments, as given and defaulted


def check_role(role: Any) -> str:
    """``role`` if it names a role, else a ``ValueError`` listing the valid ones."""
    if role not in ROLES:
        raise ValueError(f"role must be one of {list(ROLES)}, got {role!r}")
    return role
