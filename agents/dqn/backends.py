"""The two learning backends: one gradient step of the Q-network towards a batch's TD targets.

``backend="numpy"`` (the default) takes the loss's gradient by hand (:meth:`FlatMLP.backward`)
and steps a numpy optimiser, with torch's arithmetic; ``backend="torch"`` takes it with autograd
and steps the torch optimiser.  Both give the same update to float32 precision (a test checks
it); numpy is ten times faster at the thesis's sizes, where torch is all per-call overhead.
"""

from __future__ import annotations

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from agents.dqn.config import DQNConfig
from agents.dqn.margin import LargeMargin
from agents.dqn.network import FlatMLP
from agents.dqn.optimizers import NUMPY_OPTIMIZERS, clip_grad_norm
from agents.dqn.symmetry import Reflection, q_torch


def loss_and_gradient(err: np.ndarray, loss: str, huber_delta: float) -> tuple[float, np.ndarray]:
    """The loss of the TD errors ``err = q - target`` and its gradient d loss / d q."""
    n = len(err)
    if loss == "sse":
        return float(np.dot(err, err)), 2.0 * err
    if loss == "mse":
        return float(np.dot(err, err)) / n, err * np.float32(2.0 / n)
    delta = np.float32(huber_delta)
    a = np.abs(err)
    value = float(np.where(a < delta, 0.5 * err * err, delta * (a - 0.5 * delta)).mean())
    return value, np.clip(err, -delta, delta) / np.float32(n)


class NumpyBackend:
    """The loss's gradient by hand and a numpy optimiser's step on the online network's vector.

    The optimiser keeps its state in ``torch_optimizer``'s, so checkpoints hold it.
    """

    def __init__(self, config: DQNConfig, online: FlatMLP, torch_optimizer: torch.optim.Optimizer,
                 reflection: Reflection | None) -> None:
        self.config, self.online, self.reflection = config, online, reflection
        self.optimizer = NUMPY_OPTIMIZERS[config.optimizer](online, torch_optimizer)
        self.td_errors: np.ndarray | None = None     # the last batch's q - target

    def step(self, obs: np.ndarray, actions: np.ndarray, targets: np.ndarray,
             margin: LargeMargin | None = None) -> float:
        """One step towards ``targets`` on the batch (with ``margin``'s loss of the batch's
        actions added); returns the loss before it."""
        cfg, reflection = self.config, self.reflection
        n = len(obs)
        rows = np.arange(n)
        x = obs if reflection is None else np.concatenate((obs, reflection(obs)))
        out, inputs = self.online.forward(x)
        if reflection is None:
            q = out[rows, actions]
        else:
            reflected = reflection.actions[actions]
            q = 0.5 * (out[rows, actions] + out[n + rows, reflected])
        self.td_errors = q - targets
        loss, dq = loss_and_gradient(self.td_errors, cfg.loss, cfg.huber_delta)
        grad_out = np.zeros_like(out)
        if reflection is None:
            grad_out[rows, actions] = dq
        else:
            grad_out[rows, actions] = 0.5 * dq
            grad_out[n + rows, reflected] = 0.5 * dq
        if margin is not None:
            loss += self._margin(margin, out, grad_out, actions)
        grad = self.online.backward(inputs, grad_out)
        if cfg.grad_clip is not None:
            clip_grad_norm(grad, cfg.grad_clip)
        self.optimizer.step()
        return loss

    def _margin(self, margin: LargeMargin, out: np.ndarray, grad_out: np.ndarray,
                actions: np.ndarray) -> float:
        """The margin loss of the batch's Q, its gradient added to ``grad_out`` (d loss / d
        output of the forward pass, the doubled batch for the equivariant network)."""
        reflection = self.reflection
        if reflection is None:
            value, dq = margin.numpy(out, actions)
            grad_out += dq
            return value
        n, mirrored = len(actions), reflection.actions
        value, dq = margin.numpy(0.5 * (out[:n] + out[n:, mirrored]), actions)
        grad_out[:n] += 0.5 * dq
        grad_out[n:, mirrored] += 0.5 * dq       # a permutation: no index repeats
        return value


class TorchBackend:
    """The same step with torch's autograd and optimiser."""

    def __init__(self, config: DQNConfig, network: nn.Module,
                 torch_optimizer: torch.optim.Optimizer, reflection: Reflection | None) -> None:
        self.config, self.optimizer, self.reflection = config, torch_optimizer, reflection
        # Cached: Module.parameters() walks the module tree, 10 us a call.
        self.params = list(network.parameters())
        self.td_errors: np.ndarray | None = None     # the last batch's q - target

    def step(self, obs: np.ndarray, actions: np.ndarray, targets: np.ndarray,
             margin: LargeMargin | None = None) -> float:
        """One step towards ``targets`` on the batch (with ``margin``'s loss of the batch's
        actions added); returns the loss before it."""
        cfg = self.config
        q_all = q_torch(self.params, obs, self.reflection)
        q = q_all.gather(1, torch.from_numpy(actions).unsqueeze(1)).squeeze(1)
        target = torch.from_numpy(targets)
        self.td_errors = (q - target).detach().numpy()
        if cfg.loss == "sse":
            loss = (q - target).pow(2).sum()
        elif cfg.loss == "mse":
            loss = F.mse_loss(q, target)
        else:
            loss = F.huber_loss(q, target, delta=cfg.huber_delta)
        if margin is not None:
            loss = loss + margin.torch(q_all, torch.from_numpy(actions))
        for p in self.params:  # = optimizer.zero_grad(set_to_none=True), faster
            p.grad = None
        loss.backward()
        if cfg.grad_clip is not None:
            nn.utils.clip_grad_norm_(self.params, cfg.grad_clip)
        self.optimizer.step()
        return float(loss.item())


def make_backend(config: DQNConfig, network: nn.Module, online: FlatMLP,
                 torch_optimizer: torch.optim.Optimizer,
                 reflection: Reflection | None) -> NumpyBackend | TorchBackend:
    """The backend ``config.backend`` names, stepping ``network`` (whose vector is ``online``)."""
    if config.backend == "numpy":
        return NumpyBackend(config, online, torch_optimizer, reflection)
    return TorchBackend(config, network, torch_optimizer, reflection)
