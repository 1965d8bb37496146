"""Named observation encoders: what the keeper and the kicker see of the simulator's state.

Every encoder keeps the :class:`ObservationEncoder` contract: a gymnasium ``space``,
``encode(state)`` on the simulator's :class:`~penaltyzoo.sim.state.SimState`, and ``mirror``: where
the pitch's left-right symmetry maps observations onto observations, the reflection as an
explicit :class:`SignedPermutation` of the features, else None.
"""

from __future__ import annotations

import math
from bisect import bisect_right
from collections.abc import Sequence
from dataclasses import dataclass
from typing import Protocol, runtime_checkable

import numpy as np
from gymnasium import spaces

from penaltyzoo.core.registry import Registry
from penaltyzoo.sim.presets import Preset
from penaltyzoo.sim.state import SimState


@dataclass(frozen=True, eq=False)
class SignedPermutation:
    """A reflection of flat observations: ``mirror(x)[..., i] = sign[i] * x[..., index[i]]``.

    A left-right reflection of positions, velocities or bins is one, and it is its own inverse;
    the constructor checks both, so a learner can rely on them (e.g. build the matrix once).
    """

    index: np.ndarray
    sign: np.ndarray

    def __post_init__(self) -> None:
        index = np.asarray(self.index, np.int64)
        sign = np.asarray(self.sign, np.float32)
        n = len(index)
        if index.ndim != 1 or sign.shape != (n,) or sorted(index.tolist()) != list(range(n)):
            raise ValueError(f"a signed permutation needs a permutation of range({n}) and {n} "
                             f"signs, got index {self.index!r} and sign {self.sign!r}")
        if not np.all(np.abs(sign) == 1.0):
            raise ValueError(f"signs must be +1 or -1, got {self.sign!r}")
        if not (np.array_equal(index[index], np.arange(n))
                and np.all(sign[index] * sign == 1.0)):
            raise ValueError("a reflection must be its own inverse")
        object.__setattr__(self, "index", index)
        object.__setattr__(self, "sign", sign)

    @classmethod
    def identity(cls, n: int) -> SignedPermutation:
        return cls(np.arange(n), np.ones(n, np.float32))

    def __call__(self, obs: np.ndarray) -> np.ndarray:
        return obs[..., self.index] * self.sign

    def matrix(self) -> np.ndarray:
        """``M`` with ``mirror(x) = x @ M`` for a flat ``x``: a batch reflected in one product."""
        n = len(self.index)
        m = np.zeros((n, n), np.float32)
        m[self.index, np.arange(n)] = self.sign
        return m


@runtime_checkable
class ObservationEncoder(Protocol):
    """What an observation encoder provides (see the module docstring)."""

    name: str
    space: spaces.Box
    mirror: SignedPermutation | None

    def encode(self, state: SimState) -> np.ndarray: ...


def _edges(bins: int | Sequence[float], value_range: Sequence[float] | None, name: str
           ) -> np.ndarray:
    """Bin edges from a count and a range, or explicit (possibly non-uniform) edges."""
    if isinstance(bins, (int, np.integer)) and not isinstance(bins, bool):
        if bins < 1:
            raise ValueError(f"{name}_bins must be at least 1, got {bins}")
        if value_range is None or len(value_range) != 2:
            raise ValueError(f"{name}_range must be [low, high], got {value_range!r}")
        lo, hi = (float(v) for v in value_range)
        if not (math.isfinite(lo) and math.isfinite(hi)) or hi <= lo:
            raise ValueError(f"{name}_range must be increasing, got [{lo}, {hi}]")
        return np.linspace(lo, hi, int(bins) + 1)
    try:
        edges = np.asarray(bins, dtype=float)
    except (TypeError, ValueError):
        raise ValueError(f"{name}_bins must be a count or a list of edges, got {bins!r}") from None
    if edges.ndim != 1 or len(edges) < 2 or not np.all(np.isfinite(edges)) or np.any(
        np.diff(edges) <= 0
    ):
        raise ValueError(f"{name}_bins edges must be at least two increasing numbers, got {bins!r}")
    return edges


class ThesisObservation:
    """The thesis's state: one-hot of (angle bin, distance bin) of the ball seen from the keeper.

    The angle is measured at the keeper from its facing direction (+x), positive toward +y.  The
    text bins angles over [-90, 90] and distance over [0, penalty spot] into 5 x 5; the published
    code used [-120, 120] and [0, 30] m.  Values beyond the outer edges fall in the end bins (the
    code's ``np.digitize`` gave them a sixth bin of their own).  Edges may be non-uniform, e.g.
    finer close to the keeper as the thesis's future work asks.
    """

    name = "thesis"

    def __init__(self, preset: Preset, angle_bins: int | Sequence[float] = 5,
                 angle_range: Sequence[float] = (-90.0, 90.0),
                 distance_bins: int | Sequence[float] = 5,
                 distance_range: Sequence[float] | None = None) -> None:
        self.angle_edges = _edges(angle_bins, angle_range, "angle")
        if distance_range is None:
            distance_range = (0.0, preset.penalty_distance)
        self.distance_edges = _edges(distance_bins, distance_range, "distance")
        if self.distance_edges[0] < 0:
            raise ValueError("distance bins must not be negative")
        self.n_angle = len(self.angle_edges) - 1
        self.n_distance = len(self.distance_edges) - 1
        self._a_inner = self.angle_edges[1:-1].tolist()
        self._d_inner = self.distance_edges[1:-1].tolist()
        self.space = spaces.Box(0.0, 1.0, (self.n_angle * self.n_distance,), np.float32)
        # symmetric angle bins: the reflection reverses the angle bins, keeps the distance bins
        symmetric = np.allclose(self.angle_edges, -self.angle_edges[::-1])
        n = self.space.shape[0]
        self.mirror = SignedPermutation(
            np.arange(n).reshape(self.n_angle, self.n_distance)[::-1].ravel(),
            np.ones(n, np.float32)) if symmetric else None
        # every observation there is, made once: encode hands out a copy of one
        self._one_hot = list(np.eye(n, dtype=np.float32))

    def bins(self, state: SimState) -> tuple[int, int]:
        dx, dy = state.ball_x - state.keeper_x, state.ball_y - state.keeper_y
        angle = math.degrees(math.atan2(dy, dx))
        dist = math.hypot(dx, dy)
        # a bin's index is the number of inner edges at or below the value (the outer bins
        # open-ended; NaN, below none, falls in the last)
        return bisect_right(self._a_inner, angle), bisect_right(self._d_inner, dist)

    def encode(self, state: SimState) -> np.ndarray:
        a, d = self.bins(state)
        return self._one_hot[a * self.n_distance + d].copy()


def _unit(x: float) -> float:
    """``x`` clipped to [-1, 1] (a NaN stays NaN, as under np.clip)."""
    return -1.0 if x < -1.0 else 1.0 if x > 1.0 else x


class KinematicObservation:
    """Ball position and velocity relative to the keeper, keeper position and velocity, and
    whether the ball has been struck; each scaled to about [-1, 1] by the preset's own sizes."""

    name = "kinematic"
    # the features whose sign flips under the left-right reflection y -> -y
    mirror = SignedPermutation(np.arange(9), np.array([1, -1, 1, -1, 1, -1, 1, -1, 1]))

    def __init__(self, preset: Preset) -> None:
        d, hg = preset.penalty_distance, preset.half_goal
        self.scale = np.array([d, d, preset.ball_speed_max, preset.ball_speed_max,
                               d, hg, preset.player_speed_max, preset.player_speed_max],
                              np.float64)
        self.space = spaces.Box(-1.0, 1.0, (9,), np.float32)

    def encode(self, state: SimState) -> np.ndarray:
        bx, by, bvx, bvy, kx, ky, kvx, kvy = state
        raw = np.array([bx - kx, by - ky, bvx, bvy, kx, ky, kvx, kvy]) / self.scale
        obs = np.empty(9, np.float32)
        np.clip(raw, -1.0, 1.0, out=obs[:8])
        obs[8] = 1.0 if (bvx != 0.0 or bvy != 0.0) else -1.0
        return obs


class KickerObservation:
    """What the kicker sees before it shoots: the keeper's position and the run-up it will get.

    Enough for a kicker that shoots once, at once (the keeper is always on its line then).
    ``cycle`` is the simulator's cycle, unused here (see :class:`WatchingKickerObservation`)."""

    name = "position"
    mirror = SignedPermutation(np.arange(3), np.array([1, -1, 1]))

    def __init__(self, preset: Preset, run_up_cycles: int) -> None:
        self.preset = preset
        self.run_up = min(run_up_cycles / 10.0, 1.0)
        self.space = spaces.Box(-1.0, 1.0, (3,), np.float32)

    def encode(self, state: SimState, cycle: int = 0) -> np.ndarray:
        p = self.preset
        # clipped before the float32 cast, in Python (np.clip costs ~4 us): the same numbers
        return np.array([_unit(state.keeper_x / p.penalty_distance),
                         _unit(state.keeper_y / p.half_goal), _unit(self.run_up)], np.float32)


class WatchingKickerObservation(KickerObservation):
    """What a kicker that may wait (``kicker_may_wait``) sees each cycle of the run-up: the
    keeper's position and velocity, and the cycles it has left to shoot.

    A keeper that commits early shows it first in its velocity (a dash moves it a few
    centimetres in the first cycle but sets it moving at once), so a kicker that is to punish
    it must see the velocity, not only the position; and the value of waiting depends on how
    long it may still wait, which the position alone does not tell."""

    name = "watching"
    mirror = SignedPermutation(np.arange(5), np.array([1, -1, 1, -1, 1]))

    def __init__(self, preset: Preset, run_up_cycles: int) -> None:
        super().__init__(preset, run_up_cycles)
        self.run_up_cycles = int(run_up_cycles)
        self.space = spaces.Box(-1.0, 1.0, (5,), np.float32)

    def encode(self, state: SimState, cycle: int = 0) -> np.ndarray:
        p, vmax = self.preset, self.preset.player_speed_max
        left = max(self.run_up_cycles - cycle, 0) / max(self.run_up_cycles, 1)
        return np.clip(np.array([state.keeper_x / p.penalty_distance, state.keeper_y / p.half_goal,
                                 state.keeper_vx / vmax, state.keeper_vy / vmax, left],
                                np.float32), -1.0, 1.0)


KICKER_OBSERVATIONS: dict[str, type[KickerObservation]] = {
    "position": KickerObservation, "watching": WatchingKickerObservation}


def make_kicker_observation(name: str, preset: Preset, run_up_cycles: int) -> KickerObservation:
    """The kicker's encoder ``name`` (``position``, the default, or ``watching``)."""
    if name not in KICKER_OBSERVATIONS:
        raise ValueError(f"unknown kicker_observation {name!r}; valid: "
                         f"{', '.join(KICKER_OBSERVATIONS)}")
    return KICKER_OBSERVATIONS[name](preset, run_up_cycles)


KEEPER_OBSERVATIONS = {"thesis": ThesisObservation, "kinematic": KinematicObservation}


def _a_factory(name: str, obj: object) -> type:
    if not callable(obj):
        raise ValueError(f"keeper_observation {name!r} is a {type(obj).__name__}, not an "
                         "encoder class (called with the preset and observation_options)")
    return obj  # type: ignore[return-value]


# encoder classes by name: built in, registered, and plug-ins' (group penaltyzoo.observations)
OBSERVATION_REGISTRY: Registry[type] = Registry(
    "keeper_observation", "penaltyzoo.observations", KEEPER_OBSERVATIONS, _a_factory)


def make_keeper_observation(name: str, preset: Preset, **options) -> ObservationEncoder:
    """The encoder ``name`` for ``preset``, checked against the :class:`ObservationEncoder`
    contract."""
    factory = OBSERVATION_REGISTRY.get(name)
    try:
        encoder = factory(preset, **options)
    except TypeError as err:
        raise ValueError(f"keeper_observation {name!r}: bad observation_options: {err}") from err
    if not isinstance(encoder, ObservationEncoder) or not isinstance(encoder.space, spaces.Box):
        raise ValueError(f"keeper_observation {name!r} made a {type(encoder).__name__}, which "
                         "does not keep the ObservationEncoder contract (name, a Box space, "
                         "encode(state), mirror: a SignedPermutation or None)")
    return encoder
