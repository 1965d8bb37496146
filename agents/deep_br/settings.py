"""The deep learners' numbers beyond the network's (which are the DQN keeper's
:class:`penaltyzoo.agents.dqn.config.DQNConfig`): how many games are stepped at once, how it
explores, how often it updates, and whether it sees the clock."""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, fields
from typing import Any

EXPLORATIONS = ("step", "hold")


@dataclass(frozen=True)
class BatchSettings:
    """``explore="step"``: epsilon-greedy every cycle; ``"hold"``: an exploring trial draws one
    action and a cycle and holds that action through the run-up up to that cycle (a random
    commitment, which per-cycle noise almost never makes), greedy elsewhere and after.
    Epsilon falls linearly from ``epsilon_start`` to ``epsilon_end`` over the first
    ``decay_trials`` trials a replay is filled with (a league task's matches share one)."""

    num_envs: int = 256
    clock: bool = True
    explore: str = "step"
    epsilon_start: float = 1.0
    epsilon_end: float = 0.02
    decay_trials: int = 72_000
    updates_per_step: int = 4
    warmup: int = 2000            # transitions stored before the first update

    def __post_init__(self) -> None:
        if self.explore not in EXPLORATIONS:
            raise ValueError(f"explore must be one of {list(EXPLORATIONS)}, got "
                             f"{self.explore!r}")
        if min(self.num_envs, self.decay_trials) < 1 or min(self.updates_per_step,
                                                            self.warmup) < 0:
            raise ValueError("num_envs and decay_trials must be >= 1, updates_per_step and "
                             f"warmup >= 0; got {self.num_envs}, {self.decay_trials}, "
                             f"{self.updates_per_step}, {self.warmup}")
        for name in ("epsilon_start", "epsilon_end"):
            if not 0.0 <= getattr(self, name) <= 1.0:
                raise ValueError(f"{name} must be in [0, 1], got {getattr(self, name)!r}")

    @classmethod
    def names(cls) -> tuple[str, ...]:
        return tuple(f.name for f in fields(cls))

    @classmethod
    def split(cls, kwargs: Mapping[str, Any]) -> tuple[BatchSettings, dict[str, Any]]:
        """These settings out of an agent's keyword arguments, and the rest (the DQN's)."""
        mine = {k: v for k, v in kwargs.items() if k in cls.names()}
        return cls(**mine), {k: v for k, v in kwargs.items() if k not in mine}

    def to_dict(self) -> dict[str, Any]:
        return asdict(self)


def epsilon_at(s: BatchSettings, done: int) -> float:
    """Epsilon after ``done`` trials."""
    frac = min(1.0, done / s.decay_trials)
    return s.epsilon_start + frac * (s.epsilon_end - s.epsilon_start)
