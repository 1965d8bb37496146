"""A replay ring that takes one transition from each of N games at once.

The DQN keeper's :class:`penaltyzoo.agents.dqn.replay.ReplayBuffer` adds one transition a call,
which costs a Python call per game and cycle; a learner stepping hundreds of games together
writes a whole batch with one slice.  Its samples are the same six arrays, so
:meth:`penaltyzoo.agents.dqn.learner.Learner.update` takes it as it takes the DQN's replay.
One-step returns only: the TD target bootstraps from the next cycle (``discount = gamma``),
never after a terminal transition; a truncated one is bootstrapped.
"""

from __future__ import annotations

from typing import Any

import numpy as np


class BatchReplay:
    """``capacity`` transitions of ``obs_dim`` features, sampled uniformly with ``rng``."""

    def __init__(self, capacity: int, obs_dim: int, gamma: float,
                 rng: np.random.Generator) -> None:
        if capacity < 1 or obs_dim < 1:
            raise ValueError(f"capacity and obs_dim must be >= 1, got {capacity}, {obs_dim}")
        self.capacity, self.gamma, self.rng = int(capacity), float(gamma), rng
        self.obs = np.zeros((capacity, obs_dim), np.float32)
        self.next_obs = np.zeros((capacity, obs_dim), np.float32)
        self.actions = np.zeros(capacity, np.int64)
        self.rewards = np.zeros(capacity, np.float32)
        self.terminated = np.zeros(capacity, np.bool_)
        self.pos = 0
        self.size = 0

    def __len__(self) -> int:
        return self.size

    def add(self, obs: np.ndarray, actions: np.ndarray, rewards: np.ndarray,
            next_obs: np.ndarray, terminated: np.ndarray) -> None:
        """One transition a row (all arrays of the same length)."""
        n = len(actions)
        if n > self.capacity:
            raise ValueError(f"{n} transitions at once exceed the capacity {self.capacity}")
        slots = (self.pos + np.arange(n)) % self.capacity
        self.obs[slots], self.next_obs[slots] = obs, next_obs
        self.actions[slots], self.rewards[slots] = actions, rewards
        self.terminated[slots] = terminated
        self.pos = int((self.pos + n) % self.capacity)
        self.size = min(self.capacity, self.size + n)

    def sample(self, batch: int) -> tuple[np.ndarray, ...]:
        """``(obs, actions, rewards, next_obs, terminated, discounts)`` of ``batch`` draws."""
        if self.size == 0:
            raise ValueError("cannot sample from an empty replay")
        idx = self.rng.integers(self.size, size=batch)
        discounts = np.full(batch, self.gamma, np.float32)
        return (self.obs[idx], self.actions[idx], self.rewards[idx], self.next_obs[idx],
                self.terminated[idx], discounts)

    def train(self, learner: Any, settings: Any, batch_size: int) -> None:
        """``settings.updates_per_step`` updates of ``learner`` from this replay, once it holds
        at least the warm-up and a batch."""
        if len(self) < max(settings.warmup, batch_size):
            return
        for _ in range(settings.updates_per_step):
            learner.update(self)
