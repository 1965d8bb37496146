"""P-DQN (Xiong et al. 2018) on the continuous dashes: a discrete choice with a continuous
parameter each, CleanRL-style: read top to bottom.

HFO's server rounds a dash's direction to ``dash_angle_step`` (45 degrees), so the dash is a
parameterised action: ``K`` directions (the discrete choice; the server's eight by default),
each with its power (the continuous parameter).  The parameter network ``x(s)`` gives every
direction's power at once; the Q-network ``Q(s, x)`` scores each direction given all the
powers.  The Q-network learns by Q-learning's target ``r + gamma * max_k Q'(s', x'(s'))``;
the parameter network climbs ``sum_k Q(s, x(s))_k`` with the Q-network held fixed.
Exploration: epsilon-greedy over directions (linear decay over ``epsilon_decay_trials``),
Gaussian noise on the powers.  Mirror augmentation maps direction ``d`` to ``-d``.
``multipass`` (MP-DQN: Q_k reads direction k's power alone) and ``double`` (double Q-learning's
target) fix the held-out collapses of the plain P-DQN: docs/notes/pdqn-collapse.md.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import dataclass, field
from typing import Any

import numpy as np
import torch
import torch.nn.functional as F
from torch import nn

from penaltyzoo.agents.continuous.base import ContinuousLearner, mlp, soft_update


def _r(lo: float, hi: float, default: Any) -> Any:
    return field(default=default, metadata={"range": (lo, hi)})


@dataclass(frozen=True)
class PDQNConfig:
    hidden: tuple[int, ...] = (64, 64)
    directions: tuple[float, ...] = ()            # () = multiples of the preset's dash step
    q_lr: float = _r(1e-6, 1.0, 1e-3)
    param_lr: float = _r(1e-6, 1.0, 1e-4)
    gamma: float = _r(0.0, 1.0, 0.99)
    tau: float = _r(1e-4, 1.0, 0.01)
    batch_size: int = _r(1, 4096, 128)
    buffer_size: int = _r(1, 10**7, 100_000)
    learning_starts: int = _r(0, 10**7, 500)
    epsilon_start: float = _r(0.0, 1.0, 1.0)
    epsilon_end: float = _r(0.0, 1.0, 0.05)
    epsilon_decay_trials: int = _r(1, 10**7, 300)
    param_noise: float = _r(0.0, 2.0, 0.2)        # on the powers, in units of [-1, 1]
    updates_per_step: int = _r(1, 100, 1)
    reward_scale: float = _r(1e-6, 1e6, 0.01)
    mirror: bool = True
    multipass: bool = False                       # MP-DQN: Q_k sees only direction k's power
    double: bool = False                          # the target's direction by the online nets


def default_directions(preset: Any) -> tuple[float, ...]:
    step = preset.dash_angle_step or 45.0
    return tuple(float(d) for d in np.arange(-180.0 + step, 180.0 + 1e-9, step))


class PDQNKeeper(ContinuousLearner):
    """A P-DQN keeper on ``keeper_actions = "continuous"`` (options: :class:`PDQNConfig`)."""

    name = "pdqn"
    format_tag = "penaltyzoo-pdqn"
    config_class = PDQNConfig

    def build(self) -> None:
        c, n = self.config, self.obs_dim
        self.directions = np.asarray(c.directions or default_directions(self.context.preset),
                                     np.float32)
        if len(self.directions) < 1 or np.any(np.abs(self.directions) > 180.0):
            raise ValueError(f"directions must be angles in [-180, 180], got {c.directions!r}")
        k = len(self.directions)
        # each direction's mirror image, for augmentation (itself where -d is not in the set)
        where = {float(d): i for i, d in enumerate(self.directions)}
        self.mirror_k = np.array([where.get(float(-d) if abs(d) != 180 else float(d), i)
                                  for i, d in enumerate(self.directions)])
        self.param_net, self.param_target = (mlp(n, c.hidden, k, nn.Tanh()),
                                             mlp(n, c.hidden, k, nn.Tanh()))
        self.q_net, self.q_target = mlp(n + k, c.hidden, k), mlp(n + k, c.hidden, k)
        self.param_target.load_state_dict(self.param_net.state_dict())
        self.q_target.load_state_dict(self.q_net.state_dict())
        self.q_opt = torch.optim.Adam(self.q_net.parameters(), lr=c.q_lr)
        self.param_opt = torch.optim.Adam(self.param_net.parameters(), lr=c.param_lr)
        self.last_k, self.last_x = 0, np.zeros(k, np.float32)

    def replay_fields(self) -> dict[str, tuple[int, ...]]:
        n, k = (self.obs_dim,), (len(self.directions),)
        return {"obs": n, "k": (), "x": k, "r": (), "next_obs": n, "done": ()}

    def replay_indices(self) -> dict[str, int]:
        return {"k": len(self.directions)}      # the direction chosen: an index of the set

    def modules(self) -> dict[str, nn.Module]:
        return {"param_net": self.param_net, "param_target": self.param_target,
                "q_net": self.q_net, "q_target": self.q_target}

    def optimizers(self) -> dict[str, torch.optim.Optimizer]:
        return {"q": self.q_opt, "param": self.param_opt}

    def epsilon(self) -> float:
        c = self.config
        frac = min(1.0, self.trials / c.epsilon_decay_trials)
        return c.epsilon_start + frac * (c.epsilon_end - c.epsilon_start)

    def q_values(self, obs: torch.Tensor, x: torch.Tensor, target: bool = False
                 ) -> torch.Tensor:
        net = self.q_target if target else self.q_net
        if not self.config.multipass:
            return net(torch.cat([obs, x], dim=-1))
        # one pass a direction, the other powers zeroed: Q_k's gradient reaches x_k alone
        k = x.shape[-1]
        xs = x.unsqueeze(-2) * torch.eye(k)                        # [..., pass, power]
        o = obs.unsqueeze(-2).expand(*obs.shape[:-1], k, obs.shape[-1])
        return net(torch.cat([o, xs], dim=-1)).diagonal(dim1=-2, dim2=-1)

    # ------------------------------------------------------------------ acting
    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> np.ndarray:
        with torch.no_grad():
            obs = torch.as_tensor(observation, dtype=torch.float32)
            x = self.param_net(obs)
            q = self.q_values(obs, x).numpy()
        x = x.numpy()
        k = int(np.argmax(q))
        if self.training:
            x = np.clip(x + self.rng.normal(0.0, self.config.param_noise, len(x)), -1.0, 1.0)
            if self.steps < self.config.learning_starts or self.rng.random() < self.epsilon():
                k = int(self.rng.integers(len(self.directions)))
        self.last_k, self.last_x = k, x.astype(np.float32)
        power = (float(self.last_x[k]) + 1.0) / 2.0 * self.max_power
        return np.array([power, self.directions[k]], np.float32)

    # ------------------------------------------------------------------ learning
    def stored_action(self) -> dict[str, Any]:
        return {"k": self.last_k, "x": self.last_x}

    def mirrored_action(self) -> dict[str, Any]:
        m = self.mirror_k
        x_m = np.empty_like(self.last_x)
        x_m[m] = self.last_x               # direction i's power becomes its mirror's
        return {"k": m[self.last_k], "x": x_m}

    def update(self) -> dict[str, float]:
        c = self.config
        b = self.replay.sample(self.rng, c.batch_size)
        # the Q-network: Q-learning at the target networks' parameters
        with torch.no_grad():
            next_q = self.q_values(b["next_obs"], self.param_target(b["next_obs"]), True)
            if c.double:    # double Q-learning: the online nets choose, the targets value
                best = self.q_values(b["next_obs"], self.param_net(b["next_obs"])).argmax(1)
                next_v = next_q.gather(1, best[:, None]).squeeze(1)
            else:
                next_v = next_q.max(dim=1).values
            target = b["r"] + c.gamma * (1.0 - b["done"]) * next_v
        q = self.q_values(b["obs"], b["x"]).gather(1, b["k"].long()[:, None]).squeeze(1)
        q_loss = F.mse_loss(q, target)
        self.q_opt.zero_grad()
        q_loss.backward()
        self.q_opt.step()
        # the parameter network: up the sum of the Q-values, the Q-network held fixed
        param_loss = -self.q_values(b["obs"], self.param_net(b["obs"])).sum(dim=1).mean()
        self.param_opt.zero_grad()
        param_loss.backward()
        self.param_opt.step()
        self.q_opt.zero_grad()                 # the parameter step's gradients on Q: dropped
        soft_update(self.q_target, self.q_net, c.tau)
        soft_update(self.param_target, self.param_net, c.tau)
        self.updates += 1
        return {"q_loss": q_loss.item(), "param_loss": param_loss.item()}
