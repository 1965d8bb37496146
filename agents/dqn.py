"""The thesis's goalkeeper: deep Q-learning with experience replay and a soft target network.

Read top to bottom, like CleanRL's ``dqn.py``: the config, the network, the keeper's acting,
learning, and checkpoints.  The defaults are the algorithm the thesis *text* describes (sections
2.3 and 3.3-3.4), with the numbers of its published code:

* a Q-network with two hidden layers of 10 ReLU units and a linear output, one Q-value per action;
* experience replay of 500 000 transitions, filled by 4000 uniformly random warm-up steps;
* then one update every 50 steps on a batch of 16, Adam with learning rate 0.1 (the thesis's
  alpha), loss the *sum* of squared TD errors (as the published code);
* a target network, a copy of the Q-network at the start, moved ``tau = 0.001`` towards it after
  every update and used for the TD target ``r + gamma * max_a Q_target(s', a)``, gamma 0.99;
* terminal transitions are not bootstrapped (truncated ones are);
* epsilon-greedy with the published schedule ``epsilon = 1 / (trials / 50 + 10)``, where
  ``trials`` counts finished training trials (0.1 at the start, 0.05 after 500 trials).

``published_code_defects=True`` reproduces, for comparison, the TD target of the published code,
which differs from its text in three ways:

1. the target is ``r + gamma * i*`` where ``i* = argmax_a Q_online(s', a)`` is the *index* of the
   best next action, as a float, instead of its Q-value;
2. the target network is still soft-updated but never used;
3. terminal transitions are not masked (the index is added after a goal or a save too).

Options beyond the thesis: Double DQN, n-step returns, gradient clipping, other losses and
optimisers, a linear epsilon schedule, mirror augmentation (every transition stored also as
its left-right reflection) and a mirror-equivariant Q-network (``symmetric``).  Augmentation
only teaches the network the pitch's symmetry, and a keeper trained with it can still end with a
weak side; the equivariant network has it by construction:
``Q(s, a) = (f(s)[a] + f(mirror s)[mirror a]) / 2`` for the MLP ``f``, so
``Q(mirror s, mirror a) = Q(s, a)`` for every weight, and against a symmetric kicker the left and
right save rates can differ only by chance.  In a state that is its own reflection a dash and
its mirror image tie exactly, and the keeper draws between them (``_greedy``).

Speed: a simulator step costs about 10 us, a torch forward call about 100 us and a torch update
of the thesis's network about 400 us, nearly all of it per-call overhead.  So the networks'
parameters live in flat numpy vectors that the torch modules share (``agents/numpy_net.py``):
the keeper acts with a numpy forward pass (``np.maximum(x @ W + b, 0)`` per layer), computes TD
targets and the soft target update (one ``lerp`` of two vectors) in numpy, and with
``backend="numpy"`` (the default) also the loss's gradient and the optimiser step, with torch's
arithmetic.  ``backend="torch"`` takes the gradient with autograd and steps the torch optimiser
instead: the same update to float32 precision (a test checks it), ten times slower here.

Checkpoints (``save``/``load``) hold only tensors and python primitives, are written atomically
and restore everything, replay and random state included, so a resumed run continues
bit-identically.
"""

from __future__ import annotations

import copy
import dataclasses
import math
import os
import tempfile
from collections.abc import Mapping
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from agents import numpy_net
from agents.numpy_net import FlatMLP, numpy_forward
from agents.replay import ReplayBuffer
from penaltyzoo.envs.observations import SignedPermutation
from penaltyzoo.play.agent import AgentContext, BaseAgent

# Subnormal floats: when ReLU units die (the thesis's lr 0.1 kills most of a 10-unit layer),
# their gradients are exactly zero and Adam's moment estimates decay geometrically into the
# subnormal range, where x86 arithmetic is ~100x slower (an update took 30 ms instead of 0.3).
# Flushing them to zero changes no result that matters and keeps the cost flat.
torch.set_flush_denormal(True)

_GREEDY_CACHE_SIZE = 4096   # observations remembered between two weight updates

CHECKPOINT_FORMAT = "penaltyzoo-dqn"
CHECKPOINT_VERSION = 1

OPTIMIZERS = ("adam", "sgd", "rmsprop")
LOSSES = ("sse", "mse", "huber")
EPSILON_SCHEDULES = ("published", "linear")
BACKENDS = ("numpy", "torch")


# --------------------------------------------------------------------------- config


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
    # exactly, whatever the weights: the keeper cannot learn a weak side (module docstring).
    symmetric: bool = False
    # Rewards are multiplied by this before they are stored: the thesis's +-500 outcome makes
    # Q-values of hundreds, which a regression with a small learning rate fits slowly.
    reward_scale: float = 1.0
    published_code_defects: bool = False  # the published code's TD target (module docstring)
    backend: str = "numpy"              # who computes gradients and steps: numpy, or torch
    device: str = "cpu"

    def __post_init__(self) -> None:
        hidden = self.hidden
        if isinstance(hidden, (int, np.integer)):
            hidden = (hidden,)
        try:
            hidden = tuple(hidden)
        except TypeError:
            raise ValueError(f"hidden must be a tuple of widths, got {self.hidden!r}") from None
        if not all(_is_int(h) and h >= 1 for h in hidden):
            raise ValueError(f"hidden must hold positive integer widths, got {self.hidden!r}")
        object.__setattr__(self, "hidden", tuple(int(h) for h in hidden))

        def need(ok: bool, name: str, what: str) -> None:
            if not ok:
                raise ValueError(f"DQN option {name} must be {what}, got {getattr(self, name)!r}")

        for name in ("lr", "huber_delta", "epsilon_published_trials", "reward_scale"):
            need(_is_real(getattr(self, name)) and getattr(self, name) > 0, name, "> 0")
        need(_is_real(self.gamma) and 0 <= self.gamma <= 1, "gamma", "in [0, 1]")
        need(_is_real(self.tau) and 0 < self.tau <= 1, "tau", "in (0, 1]")
        for name in ("buffer_size", "batch_size", "train_every", "updates_per_train", "n_step",
                     "epsilon_decay_trials"):
            need(_is_int(getattr(self, name)) and getattr(self, name) >= 1, name, "an int >= 1")
        need(_is_int(self.warmup_steps) and self.warmup_steps >= 0, "warmup_steps", "an int >= 0")
        need(self.n_step <= 255, "n_step", "<= 255")
        need(
            self.grad_clip is None or (_is_real(self.grad_clip) and self.grad_clip > 0),
            "grad_clip", "None or > 0",
        )
        for name in ("epsilon_start", "epsilon_end"):
            need(_is_real(getattr(self, name)) and 0 <= getattr(self, name) <= 1, name, "in [0, 1]")
        # The published schedule starts at 1 / offset, which must be a probability.
        need(_is_real(self.epsilon_published_offset) and self.epsilon_published_offset >= 1,
             "epsilon_published_offset", ">= 1")
        need(self.optimizer in OPTIMIZERS, "optimizer", f"one of {list(OPTIMIZERS)}")
        need(self.loss in LOSSES, "loss", f"one of {list(LOSSES)}")
        need(self.backend in BACKENDS, "backend", f"one of {list(BACKENDS)}")
        need(self.init in ("torch", "glorot"), "init", "one of ['torch', 'glorot']")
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


def _is_int(x: Any) -> bool:
    return isinstance(x, (int, np.integer)) and not isinstance(x, bool)


def _is_real(x: Any) -> bool:
    return isinstance(x, (int, float, np.integer, np.floating)) and not isinstance(x, bool) and (
        math.isfinite(x)
    )


# --------------------------------------------------------------------------- the network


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


def mlp_forward(params: list[torch.Tensor], x: torch.Tensor) -> torch.Tensor:
    """The network's forward from its parameter list (W0, b0, W1, b1, ...): the same arithmetic
    as calling the nn.Sequential, without its per-module call overhead (an update calls it three
    times, and at the thesis's batch of 16 that overhead is most of an update's cost)."""
    n = len(params)
    for i in range(0, n - 2, 2):
        x = F.relu(F.linear(x, params[i], params[i + 1]))
    return F.linear(x, params[n - 2], params[n - 1])


def _reflection_matrix(mirror: Any, dim: int) -> np.ndarray:
    """The reflection of flattened observations as a matrix ``M`` (``mirror(x) = x @ M``), so a
    whole batch is reflected in one product: the context's explicit signed permutation."""
    if not isinstance(mirror, SignedPermutation) or len(mirror.index) != dim:
        raise ValueError("symmetric=True needs the observation's reflection as a "
                         f"SignedPermutation of its {dim} flattened features (an observation "
                         "encoder's mirror); this context's mirror_observation is "
                         f"{mirror!r}")
    return mirror.matrix()


# --------------------------------------------------------------------------- the keeper


class DQNKeeper(BaseAgent):
    """The thesis's DQN goalkeeper; keyword arguments are the fields of :class:`DQNConfig`."""

    name = "dqn"
    role = "keeper"

    def __init__(self, config: DQNConfig | None = None, **kwargs: Any) -> None:
        super().__init__()
        DQNConfig.check_names(kwargs)
        # Keyword arguments override the fields of a given config.
        base = DQNConfig() if config is None else config
        self.config = dataclasses.replace(base, **kwargs)
        self.obs_dim = 0
        self.n_actions = 0
        self.steps = 0        # learn() calls while training
        self.trials = 0       # finished training trials (drive epsilon)
        self.updates = 0      # gradient steps
        self.last_loss: float | None = None
        self.q_network: nn.Sequential | None = None
        self.target_network: nn.Sequential | None = None
        self.optimizer: torch.optim.Optimizer | None = None
        self.replay: ReplayBuffer | None = None
        self._weights: list[tuple[np.ndarray, np.ndarray]] = []
        self._online_params: list[nn.Parameter] = []
        self._target_params: list[nn.Parameter] = []
        self._reflect = None
        self._reflect_action: np.ndarray | None = None
        self._reflect_action_t: torch.Tensor | None = None

    # ------------------------------------------------------------------ setup

    def setup(self, context: AgentContext) -> None:
        """Build the networks, optimiser and replay for the context's spaces; reset counters."""
        cfg = self.config
        if not isinstance(context.action_space, gym.spaces.Discrete):
            raise ValueError(
                "the DQN keeper needs a discrete keeper action set, got action space "
                f"{context.action_space}"
            )
        if not isinstance(context.observation_space, gym.spaces.Box):
            raise ValueError(
                f"the DQN keeper needs a Box observation space, got {context.observation_space}"
            )
        n_actions = int(context.action_space.n)
        mirror_obs = mirror_act = None
        if cfg.mirror or cfg.symmetric:
            mirror_obs, mirror_act = context.mirror_observation, context.mirror_action
            option = "mirror" if cfg.mirror else "symmetric"
            if mirror_obs is None or mirror_act is None:
                raise ValueError(
                    f"{option}=True needs context.mirror_observation and "
                    "context.mirror_action; this environment gives none"
                )
            if sorted(int(a) for a in mirror_act) != list(range(n_actions)):
                raise ValueError(
                    f"context.mirror_action must be a permutation of the {n_actions} actions, "
                    f"got {mirror_act}"
                )
        super().setup(context)  # self.context, self.rng = default_rng(context.seed)
        # A network this small gains nothing from intra-op threads and loses up to 15x to their
        # contention when another process (a parallel experiment's worker) holds the other core.
        if torch.get_num_threads() > 1:
            torch.set_num_threads(1)
        self.obs_dim = int(gym.spaces.flatdim(context.observation_space))
        self.n_actions = n_actions
        q_network, target_network = self._build_networks(context.seed)
        replay = ReplayBuffer(
            cfg.buffer_size, self.obs_dim, cfg.n_step, cfg.gamma, self.rng,
            mirror_observation=mirror_obs if cfg.mirror else None,
            mirror_action=mirror_act if cfg.mirror else None,
        )
        # The reflections the equivariant network averages over (None: a plain MLP).
        self._reflect = None
        if cfg.symmetric:
            matrix = _reflection_matrix(mirror_obs, self.obs_dim)
            self._reflect = lambda x: x @ matrix
        self._reflect_action = (np.asarray(mirror_act, np.int64) if cfg.symmetric else None)
        self._reflect_action_t = (None if self._reflect_action is None
                                  else torch.from_numpy(self._reflect_action))
        self._attach(q_network, target_network, self._make_optimizer(q_network), replay)
        self.steps = self.trials = self.updates = 0
        self.last_loss = None

    def _build_networks(self, seed: int) -> tuple[nn.Sequential, nn.Sequential]:
        # Seeded weight init that leaves torch's global RNG as it found it.
        with torch.random.fork_rng(devices=[]):
            torch.manual_seed(seed)
            q_network = build_q_network(self.obs_dim, self.config.hidden, self.n_actions,
                                        self.config.init)
        target_network = copy.deepcopy(q_network)  # starts equal (thesis 3.4)
        target_network.requires_grad_(False)
        return q_network, target_network

    def _make_optimizer(self, network: nn.Module) -> torch.optim.Optimizer:
        # fused/foreach: the same arithmetic in fewer kernel calls (Adam 150 -> 50 us a step).
        params, lr = network.parameters(), self.config.lr
        if self.config.optimizer == "adam":
            return torch.optim.Adam(params, lr=lr, fused=True)
        if self.config.optimizer == "rmsprop":
            return torch.optim.RMSprop(params, lr=lr, foreach=True)
        return torch.optim.SGD(params, lr=lr)

    def _attach(self, q_network, target_network, optimizer, replay) -> None:
        self.q_network, self.target_network = q_network, target_network
        self.optimizer, self.replay = optimizer, replay
        # the parameters move into flat numpy vectors that the modules then share
        self.online, self.target = FlatMLP(q_network), FlatMLP(target_network)
        self._weights = self.online.weights
        # the numpy optimiser keeps its state in the torch optimiser's, for checkpoints
        self._numpy_optimizer = (numpy_net.OPTIMIZERS[self.config.optimizer](self.online,
                                                                              optimizer)
                                 if self.config.backend == "numpy" else None)
        # Cached: Module.parameters() walks the module tree, 10 us a call.
        self._online_params = list(q_network.parameters())
        self._target_params = list(target_network.parameters())
        self._forget_greedy_actions()

    def _forget_greedy_actions(self) -> None:
        """The weights changed: forget the greedy actions computed with the old ones."""
        # greedy actions of observations seen since the last update: the thesis's one-hot
        # observation takes 25 values and the weights change every 50 steps, so most greedy
        # actions are looked up, not computed
        self._greedy_cache: dict[bytes, int] = {}

    def __setstate__(self, state: dict[str, Any]) -> None:
        # a pickled copy holds separate copies of the modules' tensors and the flat vectors:
        # share them again
        self.__dict__.update(state)
        if self.q_network is not None:
            self._attach(self.q_network, self.target_network, self.optimizer, self.replay)

    def _require_setup(self) -> None:
        if self.q_network is None:
            raise RuntimeError("DQN keeper: setup() was not called")

    # ------------------------------------------------------------------ acting

    @property
    def epsilon(self) -> float:
        """The probability of a random action now: 1 in warm-up, 0 when not training."""
        cfg = self.config
        if not self.training:
            return 0.0
        if self.steps < cfg.warmup_steps:
            return 1.0
        if cfg.epsilon_schedule == "published":
            return 1.0 / (self.trials / cfg.epsilon_published_trials + cfg.epsilon_published_offset)
        frac = min(1.0, self.trials / cfg.epsilon_decay_trials)
        return cfg.epsilon_start + frac * (cfg.epsilon_end - cfg.epsilon_start)

    def q_values(self, observation: np.ndarray) -> np.ndarray:
        """Q(s, .) from the numpy copy of the Q-network."""
        self._require_setup()
        x = np.asarray(observation, dtype=np.float32).reshape(-1)
        return self._numpy_q(x)

    def _numpy_q(self, x: np.ndarray) -> np.ndarray:
        """Q of one observation or a batch from the online network; equivariant if symmetric."""
        if self._reflect is None:
            return numpy_forward(self._weights, x)
        return self._q(self.online, x.reshape(1, -1))[0] if x.ndim == 1 else self._q(
            self.online, x)

    def _q(self, net: FlatMLP, x: np.ndarray) -> np.ndarray:
        """Q of a batch from a network; with symmetric, the equivariant mean (one forward)."""
        if self._reflect is None:
            return numpy_forward(net.weights, x)
        n = len(x)
        out = numpy_forward(net.weights, np.concatenate((x, self._reflect(x))))
        return 0.5 * (out[:n] + out[n:, self._reflect_action])

    def _torch_q(self, params: list[torch.Tensor], x: torch.Tensor,
                 x_reflected: torch.Tensor | None) -> torch.Tensor:
        """Q of a batch; with the reflected batch given, the equivariant mean (one forward)."""
        if x_reflected is None:
            return mlp_forward(params, x)
        both = mlp_forward(params, torch.cat((x, x_reflected)))
        n = x.shape[0]
        return 0.5 * (both[:n] + both[n:][:, self._reflect_action_t])

    def _reflected(self, x: np.ndarray) -> torch.Tensor | None:
        if self._reflect is None:
            return None
        return torch.from_numpy(np.ascontiguousarray(self._reflect(x), dtype=np.float32))

    def act(self, observation: np.ndarray, info: Mapping[str, Any] | None = None) -> int:
        """Epsilon-greedy while training (uniform in warm-up), greedy after ``train(False)``."""
        if not self.n_actions:
            self._require_setup()
        if self.training and (
            self.steps < self.config.warmup_steps or self.rng.random() < self.epsilon
        ):
            # = rng.integers(n), without its ~2 us of argument handling per call
            return int(self.rng.random() * self.n_actions)
        key = observation.tobytes() if isinstance(observation, np.ndarray) else None
        cached = self._greedy_cache.get(key) if key is not None else None
        if cached is None:
            cached = self._greedy(observation)
            if key is not None and len(self._greedy_cache) < _GREEDY_CACHE_SIZE:
                self._greedy_cache[key] = cached
        if cached.__class__ is tuple:   # tied best actions: draw one each time
            return cached[int(self.rng.random() * len(cached))]
        return cached

    def _greedy(self, observation: np.ndarray) -> int | tuple[int, ...]:
        """The best action, or for a symmetric network the tuple of exactly tied best ones.

        A state that is its own reflection (the ball straight ahead in the thesis's centre bin)
        gives a symmetric network exactly equal Q-values for each dash and its mirror image;
        ``argmax`` would always take the lower index, the same side every time, and the keeper
        would have a weak side after all.  Drawing among the tied actions keeps the policy
        symmetric in distribution.  A plain network has no structural ties, and keeps argmax.
        """
        q = self.q_values(observation)
        if self._reflect is None:
            return int(np.argmax(q))
        best = np.flatnonzero(q == q.max())
        return int(best[0]) if len(best) == 1 else tuple(int(b) for b in best)

    # ------------------------------------------------------------------ learning

    def learn(
        self,
        observation: np.ndarray,
        action: int,
        reward: float,
        next_observation: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Store the transition and, every ``train_every`` steps after warm-up, update."""
        if not self.training:
            return
        self._require_setup()
        action = int(action)
        if not 0 <= action < self.n_actions:
            raise ValueError(f"action {action} is not one of the {self.n_actions} keeper actions")
        self.replay.add(observation, action, reward * self.config.reward_scale, next_observation,
                        terminated, truncated)
        self.steps += 1
        cfg = self.config
        if (
            self.steps >= cfg.warmup_steps
            and self.steps % cfg.train_every == 0
            and len(self.replay) > 0
        ):
            for _ in range(cfg.updates_per_train):
                self._update()
            self._forget_greedy_actions()

    def _update(self) -> None:
        """One gradient step on a sampled batch, then the soft target update."""
        cfg = self.config
        obs, actions, rewards, next_obs, terminated, discounts = self.replay.sample(
            cfg.batch_size)
        targets = self._td_targets(rewards, next_obs, terminated, discounts)
        if self._numpy_optimizer is not None:
            loss = self._numpy_step(obs, actions, targets)
        else:
            loss = self._torch_step(obs, actions, targets)
        target, online = self.target.theta, self.online.theta
        target += np.float32(cfg.tau) * (online - target)   # torch.lerp(target, online, tau)
        self.updates += 1
        self.last_loss = loss

    def _numpy_step(self, obs: np.ndarray, actions: np.ndarray, targets: np.ndarray) -> float:
        """The loss's gradient by hand and the optimiser's step, in numpy (module docstring)."""
        cfg = self.config
        n = len(obs)
        rows = np.arange(n)
        x = obs if self._reflect is None else np.concatenate((obs, self._reflect(obs)))
        out, inputs = self.online.forward(x)
        if self._reflect is None:
            q = out[rows, actions]
        else:
            reflected = self._reflect_action[actions]
            q = 0.5 * (out[rows, actions] + out[n + rows, reflected])
        err = q - targets
        if cfg.loss == "sse":
            loss, dq = float(np.dot(err, err)), 2.0 * err
        elif cfg.loss == "mse":
            loss, dq = float(np.dot(err, err)) / n, err * np.float32(2.0 / n)
        else:
            delta = np.float32(cfg.huber_delta)
            a = np.abs(err)
            loss = float(np.where(a < delta, 0.5 * err * err, delta * (a - 0.5 * delta)).mean())
            dq = np.clip(err, -delta, delta) / np.float32(n)
        grad_out = np.zeros_like(out)
        if self._reflect is None:
            grad_out[rows, actions] = dq
        else:
            grad_out[rows, actions] = 0.5 * dq
            grad_out[n + rows, reflected] = 0.5 * dq
        grad = self.online.backward(inputs, grad_out)
        if cfg.grad_clip is not None:
            numpy_net.clip_grad_norm(grad, cfg.grad_clip)
        self._numpy_optimizer.step()
        return loss

    def _torch_step(self, obs: np.ndarray, actions: np.ndarray, targets: np.ndarray) -> float:
        """The same step with torch's autograd and optimiser (``backend="torch"``)."""
        cfg = self.config
        q = self._torch_q(self._online_params, torch.from_numpy(obs), self._reflected(obs))
        q = q.gather(1, torch.from_numpy(actions).unsqueeze(1)).squeeze(1)
        target = torch.from_numpy(targets)
        if cfg.loss == "sse":
            loss = (q - target).pow(2).sum()
        elif cfg.loss == "mse":
            loss = F.mse_loss(q, target)
        else:
            loss = F.huber_loss(q, target, delta=cfg.huber_delta)
        for p in self._online_params:  # = optimizer.zero_grad(set_to_none=True), faster
            p.grad = None
        loss.backward()
        if cfg.grad_clip is not None:
            nn.utils.clip_grad_norm_(self._online_params, cfg.grad_clip)
        self.optimizer.step()
        return float(loss.item())

    def _td_targets(
        self,
        rewards: np.ndarray,
        next_obs: np.ndarray,
        terminated: np.ndarray,
        discounts: np.ndarray,
    ) -> np.ndarray:
        if self.config.published_code_defects:
            # The published code: the index of the online network's best next action, as a
            # float, instead of its value; no target network; no terminal mask.
            best_index = self._q(self.online, next_obs).argmax(axis=1).astype(np.float32)
            return rewards + discounts * best_index
        next_q_target = self._q(self.target, next_obs)
        if self.config.double:
            # Double DQN: the online network chooses, the target network evaluates.
            best = self._q(self.online, next_obs).argmax(axis=1)
            next_value = next_q_target[np.arange(len(best)), best]
        else:
            next_value = next_q_target.max(axis=1)
        return (rewards + discounts * (~terminated) * next_value).astype(np.float32)

    def td_targets(
        self,
        rewards: np.ndarray,
        next_obs: np.ndarray,
        terminated: np.ndarray,
        discounts: np.ndarray,
    ) -> np.ndarray:
        """The TD targets of a batch (as the updates compute them), for inspection and tests."""
        self._require_setup()
        return self._td_targets(
            np.asarray(rewards, np.float32),
            np.asarray(next_obs, np.float32),
            np.asarray(terminated, np.bool_),
            np.asarray(discounts, np.float32),
        )

    def end_trial(self, record: Mapping[str, Any]) -> None:
        """Count a finished training trial (epsilon decays with these)."""
        if not self.training:
            return
        if self.replay is not None:
            self.replay.flush()  # an n-step return never runs into the next trial
        self.trials += 1

    def stats(self) -> dict[str, Any]:
        """Progress numbers for the runner's progress bar and logs."""
        return {
            "epsilon": self.epsilon,
            "steps": self.steps,
            "trials": self.trials,
            "updates": self.updates,
            "loss": self.last_loss,
            "replay": 0 if self.replay is None else len(self.replay),
        }

    def diagnostics(self, sample: int = 2000) -> dict[str, Any]:
        """Dead ReLU units: the share of each hidden layer's units that are zero on every one of
        ``sample`` observations from the replay (the thesis's lr 0.1 kills most of them)."""
        self._require_setup()
        n = len(self.replay)
        if n == 0:
            return {"dead_units": None}
        obs = self.replay.observations(min(sample, n))
        layers: list[np.ndarray] = []
        numpy_forward(self._weights, obs, layers)
        dead = [float((x.max(axis=0) <= 0.0).mean()) for x in layers[1:]]
        # a collapsed policy answers every state with the same action
        greedy = np.argmax(self._numpy_q(obs), axis=1)
        top_share = float(np.bincount(greedy, minlength=self.n_actions).max() / len(greedy))
        return {"dead_units": dead, "greedy_top_action_share": top_share,
                "sampled": int(len(obs))}

    # ------------------------------------------------------------------ checkpoints

    def save(self, path: str | Path) -> None:
        """Write everything needed to resume bit-identically; atomic (tmp file + os.replace)."""
        self._require_setup()
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        checkpoint = {
            "format": CHECKPOINT_FORMAT,
            "version": CHECKPOINT_VERSION,
            "config": self.config.to_dict(),
            "obs_dim": self.obs_dim,
            "n_actions": self.n_actions,
            "q_network": self.q_network.state_dict(),
            "target_network": self.target_network.state_dict(),
            "optimizer": self.optimizer.state_dict(),
            "replay": self.replay.state_dict(),
            "rng": self.rng.bit_generator.state,
            "steps": self.steps,
            "trials": self.trials,
            "updates": self.updates,
            "last_loss": self.last_loss,
        }
        fd, tmp = tempfile.mkstemp(prefix=f".{path.name}.", suffix=".tmp", dir=path.parent)
        try:
            with os.fdopen(fd, "wb") as f:
                torch.save(checkpoint, f)
                f.flush()
                os.fsync(f.fileno())
            os.replace(tmp, path)
        except BaseException:
            Path(tmp).unlink(missing_ok=True)
            raise

    def load(self, path: str | Path) -> None:
        """Restore a :meth:`save` checkpoint into this set-up keeper.

        ``FileNotFoundError`` if there is no file; ``ValueError`` if it is corrupt or not a DQN
        checkpoint, or if its network (obs_dim, n_actions, hidden), optimiser or replay
        (buffer_size, n_step, gamma) differ from this keeper's.  Other options (lr, epsilon...)
        are this keeper's own, so a run may resume with new ones.  Nothing changes on error.
        """
        self._require_setup()
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"checkpoint {path} does not exist")

        def corrupt(reason: str) -> ValueError:
            return ValueError(
                f"checkpoint {path} is corrupt or not a penaltyzoo DQN checkpoint: {reason}"
            )

        try:
            ckpt = torch.load(path, weights_only=True, map_location="cpu")
        except Exception as err:
            raise corrupt(f"cannot be read ({type(err).__name__}: {err})") from err
        if not isinstance(ckpt, dict):
            raise corrupt(f"holds a {type(ckpt).__name__}, not a dict")
        if ckpt.get("format") != CHECKPOINT_FORMAT:
            raise corrupt(f"format tag {ckpt.get('format')!r}, expected {CHECKPOINT_FORMAT!r}")
        required = ("version", "config", "obs_dim", "n_actions", "q_network", "target_network",
                    "optimizer", "replay", "rng", "steps", "trials", "updates", "last_loss")
        missing = [k for k in required if k not in ckpt]
        if missing:
            raise corrupt(f"missing {', '.join(missing)}")
        if ckpt["version"] != CHECKPOINT_VERSION:
            raise corrupt(f"version {ckpt['version']!r}, this code reads {CHECKPOINT_VERSION}")
        saved = ckpt["config"]
        if not isinstance(saved, dict):
            raise corrupt("config is not a dict")

        # A checkpoint of another shape of keeper: say what differs.
        cfg = self.config
        mine = {"obs_dim": self.obs_dim, "n_actions": self.n_actions, "hidden": list(cfg.hidden),
                "optimizer": cfg.optimizer, "buffer_size": cfg.buffer_size,
                "n_step": cfg.n_step, "gamma": cfg.gamma, "symmetric": cfg.symmetric}
        # symmetric changes what the weights mean; checkpoints from before it have none
        theirs = {"obs_dim": ckpt["obs_dim"], "n_actions": ckpt["n_actions"],
                  "symmetric": saved.get("symmetric", False)}
        theirs.update({k: saved.get(k) for k in mine if k not in theirs})
        if isinstance(theirs["hidden"], tuple):
            theirs["hidden"] = list(theirs["hidden"])
        differ = [f"{k} {theirs[k]!r} (this keeper: {mine[k]!r})" for k in mine
                  if theirs[k] != mine[k]]
        if differ:
            raise ValueError(f"checkpoint {path} does not fit this keeper: {'; '.join(differ)}")

        # Load into fresh objects first, so a bad checkpoint leaves this keeper untouched.
        try:
            q_network, target_network = self._build_networks(0)
            q_network.load_state_dict(ckpt["q_network"])
            target_network.load_state_dict(ckpt["target_network"])
            optimizer = self._make_optimizer(q_network)
            optimizer.load_state_dict(ckpt["optimizer"])
            for group in optimizer.param_groups:
                group["lr"] = cfg.lr  # this keeper's lr, as documented
            replay = ReplayBuffer(
                cfg.buffer_size, self.obs_dim, cfg.n_step, cfg.gamma, self.rng,
                mirror_observation=self.replay.mirror_observation,
                mirror_action=self.replay.mirror_action,
            )
            replay.load_state_dict(ckpt["replay"])
            probe = np.random.default_rng()
            probe.bit_generator.state = ckpt["rng"]
            counters = [ckpt[k] for k in ("steps", "trials", "updates")]
            if not all(_is_int(c) and c >= 0 for c in counters):
                raise ValueError(f"counters steps/trials/updates are {counters}")
            last_loss = ckpt["last_loss"]
            if last_loss is not None and not isinstance(last_loss, float):
                raise ValueError(f"last_loss is {last_loss!r}")
        except Exception as err:
            raise corrupt(f"{type(err).__name__}: {err}") from err

        self._attach(q_network, target_network, optimizer, replay)
        self.rng.bit_generator.state = ckpt["rng"]  # in place: the replay shares this generator
        self.steps, self.trials, self.updates = (int(c) for c in counters)
        self.last_loss = last_loss
