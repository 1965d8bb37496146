"""One observation space and one action space for both agents (the parallel env's
``homogeneous=True``), for libraries that take only identical spaces (Tianshou's
``PettingZooEnv``, SuperSuit's vector envs, one policy shared by both roles).

The observation is ``[is_kicker, is_keeper, kicker block, keeper block]``: the role flags, then
the kicker's observation, then the keeper's, with the other role's block at its neutral value (0,
or the nearest bound where 0 lies outside it).  Separate blocks rather than one zero-padded
vector, so that a network shared by both roles can tell them apart and never mixes one role's
features with the other's.  The action space is ``Discrete(max(kicker actions, keeper
actions))``; the indices past an agent's own actions are masked (the mask says which are valid).
"""

from __future__ import annotations

import numpy as np
from gymnasium import spaces

ROLE_FLAGS = 2


class HomogeneousSpaces:
    """The shared spaces of a kicker and a keeper, and the padding of each one's observation."""

    def __init__(self, kicker_obs: spaces.Box, keeper_obs: spaces.Box, n_kicker: int,
                 n_keeper: int) -> None:
        for name, box in (("kicker", kicker_obs), ("keeper", keeper_obs)):
            if not isinstance(box, spaces.Box) or len(box.shape) != 1:
                raise ValueError(f"homogeneous spaces need flat Box observations; the {name}'s "
                                 f"is {box}")
        k = kicker_obs.shape[0]
        low = np.concatenate([[0.0, 0.0], kicker_obs.low, keeper_obs.low]).astype(np.float32)
        high = np.concatenate([[1.0, 1.0], kicker_obs.high, keeper_obs.high]).astype(np.float32)
        self.observation = spaces.Box(low, high, dtype=np.float32)
        self.n_actions = max(n_kicker, n_keeper)
        self.action = spaces.Discrete(self.n_actions)
        neutral = np.clip(0.0, low, high).astype(np.float32)
        # each role's observation before its own block is written in: its flag on, the other
        # role's block neutral
        self._template = {"kicker": neutral.copy(), "keeper": neutral.copy()}
        self._template["kicker"][0] = 1.0
        self._template["keeper"][1] = 1.0
        self._block = {"kicker": slice(ROLE_FLAGS, ROLE_FLAGS + k),
                       "keeper": slice(ROLE_FLAGS + k, None)}

    def pad(self, role: str, observation: np.ndarray) -> np.ndarray:
        """``observation`` of ``role`` ("kicker" or "keeper") in the shared space."""
        out = self._template[role].copy()
        out[self._block[role]] = observation
        return out

    def unpad(self, role: str, observation: np.ndarray) -> np.ndarray:
        """The role's own observation from a shared one (the inverse of :meth:`pad`)."""
        return np.asarray(observation)[..., self._block[role]]
