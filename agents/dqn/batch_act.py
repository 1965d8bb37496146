"""The DQN keeper's greedy act on a batch of observations: one forward of the network for all
of them (the batched engine's evaluations, :mod:`penaltyzoo.play.batch_match`)."""

from __future__ import annotations

from collections.abc import Callable

import numpy as np


def greedy_actions(q: Callable[[np.ndarray], np.ndarray], observations: np.ndarray,
                   draw_ties: bool, rng: np.random.Generator) -> np.ndarray:
    """The best action of each row of Q ``q(observations)``; with ``draw_ties`` exactly tied
    best actions drawn among from ``rng`` (row by row), as
    :func:`~penaltyzoo.agents.dqn.keeper.greedy_choice` and its ``act`` do."""
    x = np.asarray(observations, np.float32).reshape(len(observations), -1)
    values = q(x)
    best = np.argmax(values, axis=1)
    if draw_ties:
        tied = values == values.max(axis=1, keepdims=True)
        for i in np.flatnonzero(tied.sum(axis=1) > 1):
            options = np.flatnonzero(tied[i])
            best[i] = options[int(rng.random() * len(options))]
    return best.astype(np.int64)
