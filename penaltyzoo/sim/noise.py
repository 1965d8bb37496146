"""rcssserver's noise: which sources are on, and the uniform draws they are made of.

Every draw comes from the env's seeded generator, taken in blocks for speed; the sequence is a
pure function of the generator's state, so a seeded reset replays a trial exactly.  A rule that
is off draws nothing, which keeps the stream of a preset without it what it was.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import numpy as np


@dataclass(frozen=True)
class Noise:
    """Which of rcssserver's noise sources are on (``kick`` also covers a preset's aim error,
    :func:`penaltyzoo.sim.kick.aim_error_sd`)."""

    ball: bool = True
    kick: bool = True
    keeper: bool = True

    @classmethod
    def of(cls, value: bool | Noise | dict) -> Noise:
        if isinstance(value, Noise):
            return value
        if isinstance(value, bool):
            return cls(value, value, value)
        if isinstance(value, dict):
            unknown = set(value) - {"ball", "kick", "keeper"}
            if unknown:
                raise ValueError(
                    f"noise: unknown source(s) {sorted(unknown)}; valid: ball, kick, keeper"
                )
            return cls(**{k: bool(v) for k, v in value.items()})
        raise ValueError(f"noise must be a bool or a dict of ball/kick/keeper, got {value!r}")

    @property
    def off(self) -> bool:
        return not (self.ball or self.kick or self.keeper)


class Uniforms:
    """U(0, 1) draws taken from a generator in blocks: one numpy call per block, not per draw.

    The sequence is a pure function of the generator's state, so a seeded reset replays it.
    """

    BLOCK = 512

    def __init__(self, rng: np.random.Generator) -> None:
        self.rng = rng
        self.buffer: list[float] = []
        self.i = 0

    def __call__(self) -> float:
        if self.i >= len(self.buffer):
            self.buffer = self.rng.random(self.BLOCK).tolist()
            self.i = 0
        u = self.buffer[self.i]
        self.i += 1
        return u

    def polar(self, max_length: float) -> tuple[float, float]:
        """rcssserver's noise vector: length U(0, max_length), direction U(-pi, pi)."""
        i = self.i
        if i + 2 <= len(self.buffer):      # the usual case, without two calls of self()
            u_length, u_angle = self.buffer[i], self.buffer[i + 1]
            self.i = i + 2
        else:
            u_length = self()
            u_angle = self()
        length = u_length * max_length
        angle = (2.0 * u_angle - 1.0) * math.pi
        return length * math.cos(angle), length * math.sin(angle)

    def normal(self) -> float:
        """A standard normal draw from two of the stream's uniforms (Box-Muller), so that it
        stays in the one seeded sequence."""
        u1, u2 = self(), self()
        return math.sqrt(-2.0 * math.log(1.0 - u1)) * math.cos(2.0 * math.pi * u2)
