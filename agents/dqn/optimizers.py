"""The optimisers: torch's, and the same arithmetic in numpy on a :class:`FlatMLP`'s vectors.

The numpy optimisers do the arithmetic of torch's Adam, RMSprop and SGD (with torch's defaults)
and keep their state in the torch optimiser's own ``state``, as views of flat numpy buffers, so a
checkpoint is the same whichever side did the updates.  ``tests/test_dqn.py`` checks numpy
updates against torch's autograd and optimisers, step by step.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn

from agents.dqn.network import FlatMLP

# Subnormal floats: when ReLU units die (the thesis's lr 0.1 kills most of a 10-unit layer),
# their gradients are exactly zero and Adam's moment estimates decay geometrically into the
# subnormal range, where x86 arithmetic is ~100x slower (an update took 30 ms instead of 0.3).
# Flushing them to zero (the CPU's flag: numpy's arithmetic too) changes no result that
# matters and keeps the cost flat.
torch.set_flush_denormal(True)


def make_torch_optimizer(name: str, network: nn.Module, lr: float) -> torch.optim.Optimizer:
    """The torch optimiser ``name`` (one of config.OPTIMIZERS) with torch's defaults but ``lr``."""
    # fused/foreach: the same arithmetic in fewer kernel calls (Adam 150 -> 50 us a step).
    params = network.parameters()
    if name == "adam":
        return torch.optim.Adam(params, lr=lr, fused=True)
    if name == "rmsprop":
        return torch.optim.RMSprop(params, lr=lr, foreach=True)
    return torch.optim.SGD(params, lr=lr)


def clip_grad_norm(grad: np.ndarray, max_norm: float) -> None:
    """torch.nn.utils.clip_grad_norm_ on a flat gradient, in place."""
    norm = float(np.sqrt(np.dot(grad, grad)))
    grad *= np.float32(min(max_norm / (norm + 1e-6), 1.0))


class _FlatOptimizer:
    """Base: binds per-parameter state arrays into a torch optimiser's ``state``."""

    def __init__(self, net: FlatMLP, torch_optimizer: torch.optim.Optimizer,
                 names: tuple[str, ...]) -> None:
        self.net, self.torch_optimizer = net, torch_optimizer
        self.group = torch_optimizer.param_groups[0]
        n = len(net.params)
        self.buffers = {name: np.zeros_like(net.theta) for name in names}
        self.steps = np.zeros(n, np.float32)  # torch keeps one step tensor per parameter
        for i, p in enumerate(net.params):
            state = torch_optimizer.state.get(p)
            if state:  # a loaded checkpoint's state: copy it into the flat buffers
                self.steps[i] = float(state["step"])
                for name, flat in self.buffers.items():
                    net.view(flat, i)[...] = state[name].detach().cpu().numpy()
            torch_optimizer.state[p] = {
                "step": torch.from_numpy(self.steps[i:i + 1].reshape(())),
                **{name: torch.from_numpy(net.view(flat, i))
                   for name, flat in self.buffers.items()},
            }


class Adam(_FlatOptimizer):
    """torch.optim.Adam's arithmetic (no weight decay, no amsgrad)."""

    def __init__(self, net: FlatMLP, torch_optimizer: torch.optim.Optimizer) -> None:
        super().__init__(net, torch_optimizer, ("exp_avg", "exp_avg_sq"))

    def step(self) -> None:
        g, group = self.net.grad, self.group
        beta1, beta2 = group["betas"]
        m, v = self.buffers["exp_avg"], self.buffers["exp_avg_sq"]
        self.steps += 1.0
        t = float(self.steps[0])
        m += np.float32(1.0 - beta1) * (g - m)           # exp_avg.lerp_(grad, 1 - beta1)
        v *= np.float32(beta2)
        v += np.float32(1.0 - beta2) * g * g
        step_size = group["lr"] / (1.0 - beta1 ** t)
        denom = np.sqrt(v)
        denom /= np.float32((1.0 - beta2 ** t) ** 0.5)
        denom += np.float32(group["eps"])
        self.net.theta -= np.float32(step_size) * m / denom


class RMSprop(_FlatOptimizer):
    """torch.optim.RMSprop's arithmetic (no momentum, not centred, no weight decay)."""

    def __init__(self, net: FlatMLP, torch_optimizer: torch.optim.Optimizer) -> None:
        super().__init__(net, torch_optimizer, ("square_avg",))

    def step(self) -> None:
        g, group = self.net.grad, self.group
        alpha = group["alpha"]
        sq = self.buffers["square_avg"]
        self.steps += 1.0
        sq *= np.float32(alpha)
        sq += np.float32(1.0 - alpha) * g * g
        self.net.theta -= np.float32(group["lr"]) * g / (np.sqrt(sq) + np.float32(group["eps"]))


class SGD:
    """torch.optim.SGD's arithmetic (no momentum): no state."""

    def __init__(self, net: FlatMLP, torch_optimizer: torch.optim.Optimizer) -> None:
        self.net, self.group = net, torch_optimizer.param_groups[0]

    def step(self) -> None:
        self.net.theta -= np.float32(self.group["lr"]) * self.net.grad


NUMPY_OPTIMIZERS = {"adam": Adam, "rmsprop": RMSprop, "sgd": SGD}
