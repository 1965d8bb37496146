"""Every number of the DQN keeper, and the checks that reject a bad one by name.

The defaults are the thesis's algorithm (the package docstring); a keeper's keyword arguments,
a TOML file's ``[keeper.args]`` and a checkpoint's ``config`` are all the fields below.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any

import numpy as np

OPTIMIZERS = ("adam", "sgd", "rmsprop")
LOSSES = ("sse", "mse", "huber")
EPSILON_SCHEDULES = ("published", "linear")
BACKENDS = ("numpy", "torch")
INITS = ("torch", "glorot")


def is_int(x: Any) -> bool:
    """An integer, numpy's included, but not a bool."""
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


def is_real(x: Any) -> bool:
    """A finite real number, numpy's included, but not a bool."""
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool) and (
        math.isfinite(x)
    )


@dataclass(frozen=True)
class DQNConfig:
    """Every number of the DQN keeper.  Defaults: the thesis text, with its code's numbers."""

    hidden: tuple[int, ...] = (10, 10)  # widths of the hidden ReLU layers, any depth
    init: str = "torch"                 # "torch" defaults, or "glorot" (Keras, as published)
    lr: float = 0.1                     # the thesis's alpha
    optimizer: str = "adam"             # one of OPTIMIZERS (torch's other defaults)
    loss: str = "sse"                   # sum of squared errors, as published; or mse, huber
    huber_delta: float = 1.0            # only for loss="huber"
    gamma: float = 0.99
    buffer_size: int = 500_000
    batch_size: int = 16
    warmup_steps: int = 4000            # uniformly random actions, no updates, until then
    train_every: int = 50               # steps between rounds of updates
    updates_per_train: int = 1          # gradient steps per round
    tau: float = 0.001                  # soft target update after every gradient step
    double: bool = False                # Double DQN target
    n_step: int = 1                     # n-step returns (computed in the replay)
    grad_clip: float | None = None      # max gradient norm, or None for no clipping
    epsilon_schedule: str = "published"
    # published: epsilon = 1 / (trials / epsilon_published_trials + epsilon_published_offset)
    epsilon_published_trials: float = 50.0
    epsilon_published_offset: float = 10.0
    # linear: from epsilon_start to epsilon_end over epsilon_decay_trials finished trials
    epsilon_start: float = 1.0
    epsilon_end: float = 0.05
    epsilon_decay_trials: int = 1000
    mirror: bool = False                # also store every transition reflected left-right
    # A mirror-equivariant Q-network: Q(s, a) is the mean of the MLP's Q(s, a) and its
    # Q(mirror s, mirror a), so the greedy policy of a reflected state is the reflected action,
    # exactly, whatever the weights: the keeper cannot learn a weak side (agents/dqn/symmetry).
    symmetric: bool = False
    # Rewards are multiplied by this before they are stored: the thesis's +-500 outcome makes
    # Q-values of hundreds, which a regression with a small learning rate fits slowly.
    reward_scale: float = 1.0
    published_code_defects: bool = False  # the published code's TD target (package docstring)
    backend: str = "numpy"              # who computes gradients and steps: numpy, or torch
    device: str = "cpu"

    def __post_init__(self) -> None:
        object.__setattr__(self, "hidden", self._hidden_widths())
        self._check_numbers()
        self._check_choices()

    def _hidden_widths(self) -> tuple[int, ...]:
        hidden = self.hidden
        if isinstance(hidden, (int, np.integer)):
            hidden = (hidden,)
        try:
            hidden = tuple(hidden)
        except TypeError:
            raise ValueError(f"hidden must be a tuple of widths, got {self.hidden!r}") from None
        if not all(is_int(h) and h >= 1 for h in hidden):
            raise ValueError(f"hidden must hold positive integer widths, got {self.hidden!r}")
        return tuple(int(h) for h in hidden)

    def _need(self, ok: bool, name: str, what: str) -> None:
        if not ok:
            raise ValueError(f"DQN option {name} must be {what}, got {getattr(self, name)!r}")

    def _check_numbers(self) -> None:
        need = self._need
        for name in ("lr", "huber_delta", "epsilon_published_trials", "reward_scale"):
            need(is_real(getattr(self, name)) and getattr(self, name) > 0, name, "> 0")
        need(is_real(self.gamma) and 0 <= self.gamma <= 1, "gamma", "in [0, 1]")
        need(is_real(self.tau) and 0 < self.tau <= 1, "tau", "in (0, 1]")
        for name in ("buffer_size", "batch_size", "train_every", "updates_per_train", "n_step",
                     "epsilon_decay_trials"):
            need(is_int(getattr(self, name)) and getattr(self, name) >= 1, name, "an int >= 1")
        need(is_int(self.warmup_steps) and self.warmup_steps >= 0, "warmup_steps", "an int >= 0")
        need(self.n_step <= 255, "n_step", "<= 255")
        need(
            self.grad_clip is None or (is_real(self.grad_clip) and self.grad_clip > 0),
            "grad_clip", "None or > 0",
        )
        for name in ("epsilon_start", "epsilon_end"):
            need(is_real(getattr(self, name)) and 0 <= getattr(self, name) <= 1, name, "in [0, 1]")
        # The published schedule starts at 1 / offset, which must be a probability.
        need(is_real(self.epsilon_published_offset) and self.epsilon_published_offset >= 1,
             "epsilon_published_offset", ">= 1")

    def _check_choices(self) -> None:
        need = self._need
        need(self.optimizer in OPTIMIZERS, "optimizer", f"one of {list(OPTIMIZERS)}")
        need(self.loss in LOSSES, "loss", f"one of {list(LOSSES)}")
        need(self.backend in BACKENDS, "backend", f"one of {list(BACKENDS)}")
        need(self.init in INITS, "init", f"one of {list(INITS)}")
        need(self.epsilon_schedule in EPSILON_SCHEDULES, "epsilon_schedule",
             f"one of {list(EPSILON_SCHEDULES)}")
        for name in ("double", "mirror", "symmetric", "published_code_defects"):
            need(isinstance(getattr(self, name), bool), name, "True or False")
        need(not (self.double and self.published_code_defects), "double",
             "False when published_code_defects is on (the published target has no Double DQN)")
        # The networks are tiny: a GPU would only add transfer latency to every update.
        need(self.device == "cpu", "device", "'cpu'")

    @classmethod
    def check_names(cls, kwargs: Mapping[str, Any]) -> None:
        """``ValueError`` naming any key that is not a field, and listing the valid ones."""
        valid = [f.name for f in dataclasses.fields(cls)]
        unknown = [k for k in kwargs if k not in valid]
        if unknown:
            raise ValueError(
                f"unknown DQN keeper option(s) {', '.join(map(repr, unknown))}; "
                f"valid options: {', '.join(valid)}"
            )

    @classmethod
    def from_kwargs(cls, **kwargs: Any) -> DQNConfig:
        """A config from keyword arguments; ``ValueError`` names an unknown or invalid one."""
        cls.check_names(kwargs)
        return cls(**kwargs)

    def to_dict(self) -> dict[str, Any]:
        """Plain python values only (tuples as lists), for checkpoints and logs."""
        d = dataclasses.asdict(self)
        d["hidden"] = list(self.hidden)
        return d
