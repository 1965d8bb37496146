"""The keeper's networks and one update: the TD targets, a gradient step, the soft target update.

The TD target is ``r + gamma^k * max_a Q_target(s', a)`` (thesis 3.4; ``gamma^k`` and the
n-step return ``r`` come from the replay), not bootstrapped after a terminal transition; with
``double`` the online network chooses the action and the target network values it.  With
``published_code_defects`` it is the published code's instead: the *index* of the online
network's best next action, as a float, with no target network and no terminal mask.  After
every step the target network moves ``tau`` towards the online one.
"""

from __future__ import annotations

from typing import Any

import numpy as np
import torch
from torch import nn

from agents.dqn.backends import make_backend
from agents.dqn.config import DQNConfig
from agents.dqn.margin import LargeMargin
from agents.dqn.network import FlatMLP, build_networks
from agents.dqn.optimizers import make_torch_optimizer
from agents.dqn.replay import ReplayBuffer
from agents.dqn.symmetry import Reflection, q_numpy


class Learner:
    """The online and target Q-networks (torch modules whose parameters live in the flat numpy
    vectors ``online.theta`` and ``target.theta``), the torch optimiser (whose state holds the
    numpy optimiser's too, for checkpoints) and the backend that steps them."""

    def __init__(self, config: DQNConfig, q_network: nn.Sequential,
                 target_network: nn.Sequential, optimizer: torch.optim.Optimizer,
                 reflection: Reflection | None) -> None:
        self.config, self.reflection = config, reflection
        self.q_network, self.target_network, self.optimizer = q_network, target_network, optimizer
        # the parameters move into flat numpy vectors that the modules then share
        self.online, self.target = FlatMLP(q_network), FlatMLP(target_network)
        self.backend = make_backend(config, q_network, self.online, optimizer, reflection)

    @classmethod
    def fresh(cls, config: DQNConfig, obs_dim: int, n_actions: int, seed: int,
              reflection: Reflection | None) -> Learner:
        """New networks initialised from ``seed``, the target a copy of the online one."""
        q_network, target_network = build_networks(obs_dim, config.hidden, n_actions,
                                                   config.init, seed)
        optimizer = make_torch_optimizer(config.optimizer, q_network, config.lr)
        return cls(config, q_network, target_network, optimizer, reflection)

    @classmethod
    def restored(cls, config: DQNConfig, obs_dim: int, n_actions: int,
                 reflection: Reflection | None, state: dict[str, Any]) -> Learner:
        """Networks and optimiser from a checkpoint's state dicts (``q_network``,
        ``target_network``, ``optimizer`` if it has one), with this config's learning rate."""
        q_network, target_network = build_networks(obs_dim, config.hidden, n_actions,
                                                   config.init, 0)
        q_network.load_state_dict(state["q_network"])
        target_network.load_state_dict(state["target_network"])
        optimizer = make_torch_optimizer(config.optimizer, q_network, config.lr)
        if "optimizer" in state:      # a weights-only checkpoint has none: a fresh one
            optimizer.load_state_dict(state["optimizer"])
        for group in optimizer.param_groups:
            group["lr"] = config.lr  # the keeper's own lr: a run may resume with a new one
        return cls(config, q_network, target_network, optimizer, reflection)

    def __getstate__(self) -> dict[str, Any]:
        # a pickled copy holds separate copies of the modules' tensors and the flat vectors:
        # keep the modules and optimiser only, and share them again on unpickling
        return {"config": self.config, "q_network": self.q_network,
                "target_network": self.target_network, "optimizer": self.optimizer,
                "reflection": self.reflection}

    def __setstate__(self, state: dict[str, Any]) -> None:
        self.__init__(**state)

    @property
    def weights(self) -> list[tuple[np.ndarray, np.ndarray]]:
        """The online network's (W, b) pairs for :func:`numpy_forward`: views of its vector."""
        return self.online.weights

    def q(self, x: np.ndarray) -> np.ndarray:
        """Q of one observation or a batch from the online network."""
        return q_numpy(self.online.weights, x, self.reflection)

    def td_targets(self, rewards: np.ndarray, next_obs: np.ndarray, terminated: np.ndarray,
                   discounts: np.ndarray) -> np.ndarray:
        """The TD targets of a batch (the module docstring)."""
        reflection = self.reflection
        if self.config.published_code_defects:
            best_index = q_numpy(self.online.weights, next_obs, reflection).argmax(axis=1)
            return rewards + discounts * best_index.astype(np.float32)
        next_q_target = q_numpy(self.target.weights, next_obs, reflection)
        if self.config.double:
            best = q_numpy(self.online.weights, next_obs, reflection).argmax(axis=1)
            next_value = next_q_target[np.arange(len(best)), best]
        else:
            next_value = next_q_target.max(axis=1)
        return (rewards + discounts * (~terminated) * next_value).astype(np.float32)

    def batch_targets(self, batch: tuple[np.ndarray, ...]) -> np.ndarray:
        """The TD targets of a sampled batch ``(obs, actions, rewards, next_obs, terminated,
        discounts, ...)``: Q-learning's (:meth:`td_targets`).  The seam of another target rule:
        a learner that bootstraps otherwise (:mod:`agents.dqn.sarsa`) overrides this, and its
        replay may sample more fields after the six."""
        rewards, next_obs, terminated, discounts = batch[2:6]
        return self.td_targets(rewards, next_obs, terminated, discounts)

    def update(self, replay: ReplayBuffer, margin: LargeMargin | None = None) -> float:
        """One gradient step on a batch sampled from ``replay`` (with ``margin``, DQfD's
        large-margin loss of the batch's actions added: :mod:`agents.dqn.margin`), then the
        soft target update; returns the batch's loss."""
        cfg = self.config
        batch = replay.sample(cfg.batch_size)
        targets = self.batch_targets(batch)
        loss = self.backend.step(batch[0], batch[1], targets, margin)
        target, online = self.target.theta, self.online.theta
        target += np.float32(cfg.tau) * (online - target)   # torch.lerp(target, online, tau)
        return loss
