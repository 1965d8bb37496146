"""The Q-network: an MLP, its torch forward, its numpy forward, and its parameters in one vector.

The network is ``nn.Sequential(Linear, ReLU, ..., Linear)``, one Q-value per action
(:func:`build_q_network`); the target network starts as its copy (:func:`build_networks`).

At the thesis's sizes (two hidden layers of 10 units, batches of 16) a torch call is nearly all
per-call overhead: some 25 dispatches, autograd's graph and the optimiser's bookkeeping cost about
0.4 ms an update, against a few microseconds of arithmetic.  So the torch modules stay the model
of record but the arithmetic runs in numpy: :class:`FlatMLP` moves a network's parameters into
one float32 vector and points every ``nn.Parameter`` at a view of it (``param.data =
torch.from_numpy(view)``), so numpy and torch read and write the same memory: a torch forward,
``state_dict()`` and a checkpoint see what numpy computed, and a torch optimiser's in-place step
is seen by numpy.  :func:`numpy_forward` is the one numpy forward pass, :func:`mlp_forward` the
torch one without the modules' call overhead.
"""

from __future__ import annotations

import copy

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn


def build_q_network(obs_dim: int, hidden: tuple[int, ...], n_actions: int,
                    init: str = "torch") -> nn.Sequential:
    """An MLP: ReLU after every hidden layer, a linear output with one Q-value per action.

    ``init="torch"`` keeps torch's default initialisation; ``"glorot"`` is Keras's Dense
    default (Glorot-uniform weights, zero biases), which the thesis's published code used.
    """
    layers: list[nn.Module] = []
    width = obs_dim
    for h in hidden:
        layers += [nn.Linear(width, h), nn.ReLU()]
        width = h
    layers.append(nn.Linear(width, n_actions))
    if init == "glorot":
        for layer in layers:
            if isinstance(layer, nn.Linear):
                nn.init.xavier_uniform_(layer.weight)
                nn.init.zeros_(layer.bias)
    return nn.Sequential(*layers)


def build_networks(obs_dim: int, hidden: tuple[int, ...], n_actions: int, init: str,
                   seed: int) -> tuple[nn.Sequential, nn.Sequential]:
    """The Q-network, initialised from ``seed``, and the target network, its copy (thesis 3.4).

    The seeded initialisation leaves torch's global random generator as it found it.
    """
    with torch.random.fork_rng(devices=[]):
        torch.manual_seed(seed)
        q_network = build_q_network(obs_dim, hidden, n_actions, init)
    target_network = copy.deepcopy(q_network)
    target_network.requires_grad_(False)
    return q_network, target_network


def mlp_forward(params: list[torch.Tensor], x: torch.Tensor) -> torch.Tensor:
    """The network's forward from its parameter list (W0, b0, W1, b1, ...): the same arithmetic
    as calling the nn.Sequential, without its per-module call overhead (an update calls it three
    times, and at the thesis's batch of 16 that overhead is most of an update's cost)."""
    n = len(params)
    for i in range(0, n - 2, 2):
        x = F.relu(F.linear(x, params[i], params[i + 1]))
    return F.linear(x, params[n - 2], params[n - 1])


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
        x = np.maximum(x @ W + b, 0.0)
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
