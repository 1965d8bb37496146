"""A torch MLP's parameters as one flat numpy vector, with its forward, backward and optimisers.

At the thesis's sizes (two hidden layers of 10 units, batches of 16) a torch update is nearly all
per-call overhead: some 25 dispatches, autograd's graph and the optimiser's bookkeeping cost about
0.4 ms, against a few microseconds of arithmetic.  The same update in numpy is about 20 array
operations on arrays of a few hundred floats.

The torch modules stay the model of record.  :class:`FlatMLP` moves a network's parameters into
one float32 vector and points every ``nn.Parameter`` at a view of it (``param.data =
torch.from_numpy(view)``), so numpy and torch read and write the same memory: a torch forward,
``state_dict()`` and a checkpoint see what numpy computed, and a torch optimiser's in-place step
is seen by numpy.  The optimisers here do the arithmetic of torch's Adam, RMSprop and SGD (with
torch's defaults) and keep their state in the torch optimiser's own ``state``, as views too, so a
checkpoint is the same whichever side did the updates.  ``tests/test_dqn.py`` checks numpy
updates against torch's autograd and optimisers, step by step.
"""

from __future__ import annotations

import numpy as np
import torch
from torch import nn


def numpy_forward(weights: list[tuple[np.ndarray, np.ndarray]], x: np.ndarray,
                  activations: list[np.ndarray] | None = None) -> np.ndarray:
    """The MLP's output for one observation or a batch, in numpy: ``max(x @ W + b, 0)`` for
    every hidden layer, then ``x @ W + b``; ``weights`` are the (W, b) pairs, W laid out (in, out).

    Given a list, ``activations`` receives every layer's input, ``x`` first (the backward pass
    and the dead-unit count need them).  The one numpy forward of the package: acting, TD
    targets, updates and diagnostics all go through it, so they all compute the same floats.
    """
    if activations is not None:
        activations.append(x)
    for W, b in weights[:-1]:
        x = x @ W
        x += b                        # in place: x is this function's own array by now
        np.maximum(x, 0.0, out=x)
        if activations is not None:
            activations.append(x)
    W, b = weights[-1]
    return x @ W + b


class FlatMLP:
    """The linear layers of an ``nn.Sequential`` of Linear and ReLU modules, in one vector.

    ``theta`` holds W0, b0, W1, b1, ... in ``network.parameters()`` order, each W as torch lays
    it out, (out, in); ``grad`` has the same layout.
    """

    def __init__(self, network: nn.Sequential) -> None:
        linears = [m for m in network if isinstance(m, nn.Linear)]
        params = [p for m in linears for p in (m.weight, m.bias)]
        if len(params) != len(list(network.parameters())):
            raise ValueError("FlatMLP takes a network of Linear and parameter-free layers only")
        self.params: list[nn.Parameter] = params
        self.theta = np.empty(sum(p.numel() for p in params), np.float32)
        self.grad = np.zeros_like(self.theta)
        self.slices: list[slice] = []
        offset = 0
        for p in params:
            s = slice(offset, offset + p.numel())
            offset = s.stop
            view = self.theta[s].reshape(tuple(p.shape))
            view[...] = p.detach().cpu().numpy()
            p.data = torch.from_numpy(view)      # the parameter now lives in theta
            self.slices.append(s)
        self.layers = [(self.view(self.theta, 2 * i), self.view(self.theta, 2 * i + 1))
                       for i in range(len(linears))]
        self.grad_layers = [(self.view(self.grad, 2 * i), self.view(self.grad, 2 * i + 1))
                            for i in range(len(linears))]
        # (W.T, b) per layer: the (in, out) layout of numpy_forward, still views of theta
        self.weights = [(w.T, b) for w, b in self.layers]

    def view(self, flat: np.ndarray, i: int) -> np.ndarray:
        """Parameter ``i``'s part of a vector laid out like ``theta``, in the parameter's shape."""
        return flat[self.slices[i]].reshape(tuple(self.params[i].shape))

    def forward(self, x: np.ndarray) -> tuple[np.ndarray, list[np.ndarray]]:
        """The output of a batch and every layer's input (for :meth:`backward`)."""
        inputs: list[np.ndarray] = []
        return numpy_forward(self.weights, x, inputs), inputs

    def backward(self, inputs: list[np.ndarray], grad_out: np.ndarray) -> np.ndarray:
        """``grad`` filled with d loss / d theta, given d loss / d output of the batch."""
        g = grad_out
        for k in range(len(self.layers) - 1, -1, -1):
            gw, gb = self.grad_layers[k]
            x = inputs[k]
            np.matmul(g.T, x, out=gw)
            g.sum(axis=0, out=gb)
            if k:
                g = g @ self.layers[k][0]
                g *= x > 0.0            # ReLU: x is the layer's input, the previous ReLU's output
        return self.grad


def clip_grad_norm(grad: np.ndarray, max_norm: float) -> None:
    """torch.nn.utils.clip_grad_norm_ on a flat gradient, in place."""
    norm = float(np.sqrt(np.dot(grad, grad)))
    grad *= np.float32(min(max_norm / (norm + 1e-6), 1.0))


class _Optimizer:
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


class Adam(_Optimizer):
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


class RMSprop(_Optimizer):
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


OPTIMIZERS = {"adam": Adam, "rmsprop": RMSprop, "sgd": SGD}
