"""The DQN keeper's actions for N games at once (the batched training of
:mod:`penaltyzoo.train.batched`, the batched engine's evaluations of
:mod:`penaltyzoo.play.batch_match`): each row as :meth:`DQNKeeper.act` chooses it, the greedy rows
from one forward pass of the Q-network.

Uniformly random in warm-up, else a random action with probability ``epsilon`` per row and the
greedy one otherwise (exact ties among the best drawn at random when the network is the
symmetric one, as :func:`penaltyzoo.agents.dqn.keeper.greedy_choice` draws them).
"""

from __future__ import annotations

from collections.abc import Callable
from typing import Any

import numpy as np


def greedy_actions(q: Callable[[np.ndarray], np.ndarray], observations: np.ndarray,
                   draw_ties: bool, rng: np.random.Generator) -> np.ndarray:
    """The best action of each row of Q ``q(observations)``, one forward for all rows; with
    ``draw_ties`` exactly tied best actions drawn from ``rng`` row by row, one draw a tied row,
    as :func:`~penaltyzoo.agents.dqn.keeper.greedy_choice` and ``act`` draw them."""
    x = np.asarray(observations, np.float32).reshape(len(observations), -1)
    values = q(x)
    best = np.argmax(values, axis=1)
    if draw_ties:
        tied = values == values.max(axis=1, keepdims=True)
        for i in np.flatnonzero(tied.sum(axis=1) > 1):
            options = np.flatnonzero(tied[i])
            best[i] = options[int(rng.random() * len(options))]
    return best.astype(np.int64)


def act_rows(keeper: Any, observations: np.ndarray) -> np.ndarray:
    """``keeper``'s action for every row of ``observations`` (N games' observations): a frozen
    keeper's greedy rows draw only where Q ties, a training one's as described above."""
    if keeper.learner is None:
        raise RuntimeError("DQN keeper: setup() was not called")
    obs = np.asarray(observations, np.float32).reshape(len(observations), -1)
    n, rng, symmetric = len(obs), keeper.rng, keeper.config.symmetric
    if not keeper.training:
        return greedy_actions(keeper.learner.q, obs, symmetric, rng)
    if keeper.steps < keeper.config.warmup_steps:
        explore = np.ones(n, np.bool_)
    else:
        explore = rng.random(n) < keeper.epsilon
    actions = (rng.random(n) * keeper.n_actions).astype(np.int64)
    greedy = np.flatnonzero(~explore)
    if len(greedy):
        actions[greedy] = greedy_actions(keeper.learner.q, obs[greedy], symmetric, rng)
    return actions
