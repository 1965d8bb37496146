"""How a Beta-Bernoulli bandit picks an arm and learns from it: shared by the bandit kicker
(arms = shots, success = a goal) and the plan-bandit keeper (arms = run-up plans, success = no
goal).  Each arm keeps a (discounted) count of pulls and of successes, a ``table`` of shape
``(2, arms)``; :class:`ArmPolicy` turns the counts into a choice:

* ``thompson``: draw a success rate for every arm from its Beta posterior, pull the best draw;
* ``ucb``: the arm with the highest mean plus ``ucb_c * sqrt(2 ln N / n)`` (untried arms first);
* ``epsilon``: a uniformly random arm with probability ``epsilon``, else the best mean.

Frozen (not training), it pulls its best arm by posterior mean (``frozen_policy="greedy"``, a
pure strategy: a league's Nash mixture does the mixing) or keeps sampling (``"sample"``).
"""

from __future__ import annotations

import math
from dataclasses import dataclass, replace

import numpy as np

POLICIES = ("thompson", "ucb", "epsilon")
FROZEN_POLICIES = ("greedy", "sample")


@dataclass(frozen=True)
class ArmPolicy:
    """A bandit's settings; ``owner`` names it in errors ("bandit", "plan-bandit")."""

    policy: str = "thompson"
    epsilon: float = 0.1
    ucb_c: float = 1.0
    discount: float = 1.0
    prior: tuple[float, float] = (1.0, 1.0)
    frozen_policy: str = "greedy"
    owner: str = "bandit"

    def __post_init__(self) -> None:
        who = self.owner
        if self.policy not in POLICIES:
            raise ValueError(f"{who} policy must be one of {list(POLICIES)}, got {self.policy!r}")
        if self.frozen_policy not in FROZEN_POLICIES:
            raise ValueError(f"{who} frozen_policy must be one of {list(FROZEN_POLICIES)}, "
                             f"got {self.frozen_policy!r}")
        if not 0.0 <= float(self.epsilon) <= 1.0:
            raise ValueError(f"{who} epsilon must be in [0, 1], got {self.epsilon!r}")
        if not float(self.ucb_c) >= 0.0:
            raise ValueError(f"{who} ucb_c must be >= 0, got {self.ucb_c!r}")
        if not 0.0 < float(self.discount) <= 1.0:
            raise ValueError(f"{who} discount must be in (0, 1], got {self.discount!r}")
        try:
            a0, b0 = (float(v) for v in self.prior)
        except (TypeError, ValueError):
            raise ValueError(f"{who} prior must be [alpha, beta], got {self.prior!r}") from None
        if not (a0 > 0 and b0 > 0):
            raise ValueError(f"{who} prior must be two positive numbers, got {self.prior!r}")
        for name, value in (("epsilon", float(self.epsilon)), ("ucb_c", float(self.ucb_c)),
                            ("discount", float(self.discount)), ("prior", (a0, b0))):
            object.__setattr__(self, name, value)

    def means(self, table: np.ndarray) -> np.ndarray:
        """Posterior mean success rate of every arm (the prior's mean for untried arms)."""
        shots, wins = table
        a0, b0 = self.prior
        return (wins + a0) / (shots + a0 + b0)

    def choose(self, table: np.ndarray, rng: np.random.Generator, training: bool) -> int:
        """The arm to pull, given the counts ``table``."""
        shots, wins = table
        a0, b0 = self.prior
        mean = (wins + a0) / (shots + a0 + b0)
        if not training and self.frozen_policy == "greedy":
            return argmax(mean, rng)
        if self.policy == "thompson":
            return argmax(rng.beta(wins + a0, np.maximum(shots - wins, 0.0) + b0), rng)
        if self.policy == "ucb":
            untried = np.flatnonzero(shots < 1e-9)
            if len(untried):
                return int(rng.choice(untried))
            bonus = self.ucb_c * np.sqrt(2.0 * math.log(shots.sum()) / shots)
            return argmax(mean + bonus, rng)
        if rng.random() < self.epsilon:
            return int(rng.integers(table.shape[1]))
        return argmax(mean, rng)

    def update(self, table: np.ndarray, arm: int, success: bool) -> None:
        """Count one pull of ``arm`` in place, after discounting every count."""
        if self.discount < 1.0:
            table *= self.discount
        table[0, arm] += 1.0
        table[1, arm] += 1.0 if success else 0.0


class ArmPolicyHolder:
    """An agent whose choices an :class:`ArmPolicy` (``self.arms``) makes: ``frozen_policy``
    reads and sets the policy's frozen play (``keeper.frozen_policy = "sample"``)."""

    arms: ArmPolicy

    @property
    def frozen_policy(self) -> str:
        return self.arms.frozen_policy

    @frozen_policy.setter
    def frozen_policy(self, value: str) -> None:
        self.arms = replace(self.arms, frozen_policy=value)


def argmax(values: np.ndarray, rng: np.random.Generator) -> int:
    """The best arm; ties are broken at random."""
    best = np.flatnonzero(values >= values.max() - 1e-12)
    return int(best[0] if len(best) == 1 else rng.choice(best))
