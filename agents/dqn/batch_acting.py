"""The DQN keeper's actions for N games at once (the batched training of
:mod:`penaltyzoo.train.batched`): each row as :meth:`DQNKeeper.act` chooses it, the greedy rows
from one forward pass of the Q-network.

Uniformly random in warm-up, else a random action with probability ``epsilon`` per row and the
greedy one otherwise (exact ties among the best drawn at random when the network is the
symmetric one, as :func:`penaltyzoo.agents.dqn.keeper.greedy_choice` draws them).
"""

from __future__ import annotations

from typing import Any

import numpy as np


def greedy_rows(q: np.ndarray, draw_ties: bool, rng: np.random.Generator) -> np.ndarray:
    """Each row's best action of ``q`` (rows x actions); with ``draw_ties`` one of the exactly
    tied best, drawn uniformly."""
    if not draw_ties:
        return q.argmax(axis=1)
    best = q == q.max(axis=1, keepdims=True)
    # a uniform key per tied entry: its argmax is a uniform draw among the ties
    return np.where(best, rng.random(q.shape), -1.0).argmax(axis=1)


def act_rows(keeper: Any, observations: np.ndarray) -> np.ndarray:
    """``keeper``'s action for every row of ``observations`` (N games' observations)."""
    if keeper.learner is None:
        raise RuntimeError("DQN keeper: setup() was not called")
    obs = np.asarray(observations, np.float32).reshape(len(observations), -1)
    n, rng = len(obs), keeper.rng
    explore = np.zeros(n, np.bool_)
    if keeper.training:
        if keeper.steps < keeper.config.warmup_steps:
            explore[:] = True
        else:
            explore = rng.random(n) < keeper.epsilon
    actions = (rng.random(n) * keeper.n_actions).astype(np.int64)
    greedy = np.flatnonzero(~explore)
    if len(greedy):
        q = keeper.learner.q(obs[greedy])
        actions[greedy] = greedy_rows(q, keeper.config.symmetric, rng)
    return actions
