"""The batched engine: N penalties stepped together, with the scalar
:class:`~penaltyzoo.sim.physics.Simulator`'s rules.

    sim = BatchedSimulator(preset, n=1024, noise=True)
    sim.reset(generators)                   # one numpy Generator a trial (or None: keep them)
    sim.set_shot(angle_deg, power, at_cycle=run_up)   # arrays of N (a mask picks the trials)
    while not sim.done.all():
        sim.step(dash_power, dash_dir)      # or step_accel(ax, ay, catch=..., catch_dir=...)
    sim.outcome, sim.crossing_y, sim.cycles, sim.record(i, centre_half_width)

The state is a structure of arrays (:mod:`.layout`): ``sim.F[BX]`` every trial's ball x.  A
trial that has ended stays as it ended (its row is skipped) until it is reset.

Random streams: every trial owns a numpy ``Generator`` and draws its U(0, 1) in the scalar
simulator's order, from a buffer the engine tops up from that generator between cycles (in
compiled code: numba takes the same Generator objects, as a typed list, and draws from their bit
generators).  ``Generator.random`` yields one double per 64-bit output whatever the block size
or the caller, so the stream is the scalar's ``Uniforms`` exactly: a trial reset with the
generator the scalar simulator is reset with plays the same trajectory, noise on or off, draw
for draw.  That is the equality this engine is held to (``tests/test_batched_sim.py``), rather
than agreement in distribution, because it is the stronger test and costs nothing at run time.

Bulk streams (:meth:`BatchedSimulator.reset_uniforms`): a search over many strategies wants
the same random stream for the same replicate across strategies (common random numbers) and
cannot afford a Generator a trial (~50 us each).  There trial i's stream is a given row of
uniforms, e.g. one replicate's row broadcast over every strategy; a trial that outruns its row
carries on with draws from the engine's own spill generator.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from typing import Any

import numpy as np

from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.core.sides import side_of
from penaltyzoo.sim.batched import jit
from penaltyzoo.sim.batched import layout as L
from penaltyzoo.sim.batched.dash import dash_accels
from penaltyzoo.sim.batched.kernel import step_all, top_up_rows
from penaltyzoo.sim.batched.reset import reset_all
from penaltyzoo.sim.noise import Noise
from penaltyzoo.sim.presets import Preset
from penaltyzoo.sim.state import SimState

# uniforms a trial may draw in one cycle (aim error 2, kick 2, ball 2, keeper 2, a capture or
# a catch 1) or a reset (4), with room to spare
_PER_CYCLE = 12
_NO_LIMIT = np.iinfo(np.int64).max


def _masked(value: Any, mask: np.ndarray, dtype: type) -> Any:
    """``value`` (a scalar, or an array of one per trial) at the trials ``mask``."""
    value = np.asarray(value, dtype)
    return value if value.ndim == 0 else value[mask]


class BatchedSimulator:
    """``n`` penalties of ``preset`` as arrays (see the module docstring)."""

    def __init__(self, preset: Preset, n: int, noise: bool | Noise | dict = True,
                 block: int = 512) -> None:
        if not isinstance(n, (int, np.integer)) or isinstance(n, bool) or n < 1:
            raise ValueError(f"the batch size n must be a positive integer, got {n!r}")
        self.preset, self.n = preset, int(n)
        self.noise = Noise.of(noise)
        self.P = L.preset_params(preset, self.noise)
        self.streams = L.uses_stream(preset, self.noise)
        self.block = max(int(block), 2 * _PER_CYCLE)
        self.refill_at = self.block - _PER_CYCLE     # a buffer read past this is refilled
        self.spill = np.random.default_rng(0)
        self.F = np.zeros((L.NF, self.n), np.float64, order="F")
        self.Z = np.zeros((L.NI, self.n), np.int64, order="F")
        self.U = np.zeros((self.n, self.block if self.streams else 1), np.float64)
        self.Z[L.U_INDEX] = self.block
        self.generators: list[np.random.Generator] = [self.spill] * self.n
        self._typed: Any = None          # numba's list of the generators, made when first used
        self._catch_none = np.zeros(self.n, np.bool_)
        self._nan = np.full(self.n, math.nan)
        self.reset([np.random.default_rng(0) for _ in range(self.n)])

    # ------------------------------------------------------------------ trials
    def reset(self, generators: Sequence[np.random.Generator | None] | None = None,
              mask: np.ndarray | None = None, keeper_y: np.ndarray | float = 0.0) -> None:
        """New trials where ``mask`` (default: all).  ``generators[i]``, where given and not
        None, becomes trial i's stream from its start (as a scalar ``reset(rng)`` with a new
        generator); otherwise trial i's stream carries on (the same generator again)."""
        mask = self._mask(mask)
        if generators is not None:
            if len(generators) != self.n:
                raise ValueError(f"reset needs {self.n} generators (or None), got "
                                 f"{len(generators)}")
            for i in np.flatnonzero(mask):
                if generators[i] is not None:
                    self._set_generator(i, generators[i])
                    self.Z[L.U_INDEX, i] = self.block      # a new stream: nothing buffered
        ys = np.broadcast_to(np.asarray(keeper_y, np.float64), (self.n,))
        self.top_up(mask)
        reset_all(self.F, self.Z, self.U, self.P, mask, np.ascontiguousarray(ys))

    def reset_uniforms(self, uniforms: np.ndarray, mask: np.ndarray | None = None,
                       keeper_y: np.ndarray | float = 0.0,
                       spill: np.random.Generator | None = None) -> None:
        """New trials where ``mask`` (default: all), trial i's stream starting with the row
        ``uniforms[i]`` (an ``(n, w)`` array of U(0, 1), ``w`` at most the block) and going on,
        should it need more, with ``spill`` (default: the engine's spill generator)."""
        mask = self._mask(mask)
        uniforms = np.asarray(uniforms, np.float64)
        if uniforms.ndim != 2 or uniforms.shape[0] != self.n or uniforms.shape[1] > self.block:
            raise ValueError(f"uniforms must have shape ({self.n}, w) with w <= the block "
                             f"{self.block}, got {uniforms.shape}")
        if spill is not None:
            self.spill = spill
        rows = np.flatnonzero(mask)
        if self.streams:
            w = uniforms.shape[1]
            self.U[rows, :w] = uniforms[rows]
            self.U[rows, w:] = self.spill.random((len(rows), self.block - w))
            self.Z[L.U_INDEX, rows] = 0
        for i in rows:
            self._set_generator(i, self.spill)
        ys = np.broadcast_to(np.asarray(keeper_y, np.float64), (self.n,))
        reset_all(self.F, self.Z, self.U, self.P, mask, np.ascontiguousarray(ys))

    def set_shot(self, angle_deg: Any, power: Any, at_cycle: Any = None,
                 mask: np.ndarray | None = None) -> None:
        """Arm the kick of trials ``mask``: struck at the start of cycle ``at_cycle`` (default:
        the next), as ``Simulator.set_shot``."""
        mask = self._mask(mask)
        if np.any(self.Z[L.SHOT_SET][mask] != 0):
            raise RuntimeError("the kicker may touch the ball only once per trial")
        cycle = self.Z[L.CYCLE][mask]
        at = cycle if at_cycle is None else np.maximum(_masked(at_cycle, mask, np.int64), cycle)
        self.F[L.SHOT_ANGLE, mask] = _masked(angle_deg, mask, np.float64)
        self.F[L.SHOT_POWER, mask] = _masked(power, mask, np.float64)
        self.Z[L.KICK_CYCLE, mask] = at
        self.Z[L.SHOT_SET] |= mask

    def step(self, dash_power: Any = 0.0, dash_dir: Any = 0.0, catch: np.ndarray | None = None,
             catch_dir: np.ndarray | None = None, max_cycles: int | None = None,
             mask: np.ndarray | None = None) -> None:
        """One cycle of every trial still on, each keeper dashing ``dash_power`` toward
        ``dash_dir`` degrees off its body (or catching, where ``catch``)."""
        shape = (self.n,)
        ax, ay = dash_accels(self.P, np.broadcast_to(np.asarray(dash_power, float), shape),
                             np.broadcast_to(np.asarray(dash_dir, float), shape))
        self.step_accel(ax, ay, catch, catch_dir, max_cycles, mask)

    def step_accel(self, ax: np.ndarray, ay: np.ndarray, catch: np.ndarray | None = None,
                   catch_dir: np.ndarray | None = None, max_cycles: int | None = None,
                   mask: np.ndarray | None = None) -> None:
        """One cycle of the trials ``mask`` (default: all) still on, with the keepers' dash
        accelerations given (a table's, computed once by :func:`.dash.dash_accels`);
        ``catch[i]`` makes trial i's command a catch ``catch_dir[i]`` degrees off the body
        (NaN: at the ball)."""
        active = self._mask(mask)
        if self.streams:
            self.top_up(active & (self.Z[L.OUTCOME] == L.NO_OUTCOME))
        step_all(self.F, self.Z, self.U, self.P, active, np.ascontiguousarray(ax, np.float64),
                 np.ascontiguousarray(ay, np.float64),
                 self._catch_none if catch is None else np.ascontiguousarray(catch, np.bool_),
                 self._nan if catch_dir is None else np.ascontiguousarray(catch_dir, float),
                 _NO_LIMIT if max_cycles is None else int(max_cycles))

    def _mask(self, mask: np.ndarray | None) -> np.ndarray:
        if mask is None:
            return np.ones(self.n, np.bool_)
        mask = np.asarray(mask, np.bool_)
        if mask.shape != (self.n,):
            raise ValueError(f"mask must have shape ({self.n},), got {mask.shape}")
        return mask

    def top_up(self, mask: np.ndarray) -> None:
        """Every trial of ``mask`` with at least a cycle's uniforms in its buffer: the rest of
        the buffer moved to its front, the tail drawn from the trial's generator (in one
        compiled loop, with numba's view of the same generators)."""
        if self.streams:
            top_up_rows(self.U, self.Z, self.generator_list(), mask, self.refill_at)

    def generator_list(self) -> Any:
        """The trials' generators as the compiled functions take them (:mod:`.jit`)."""
        if self._typed is None:
            self._typed = jit.generator_list(self.generators)
        return self._typed

    def _set_generator(self, i: int, gen: np.random.Generator) -> None:
        self.generators[i] = gen
        self._typed = None               # remade whole at the next top-up (one call, not N)

    # ------------------------------------------------------------------ reading it
    @property
    def done(self) -> np.ndarray:
        return self.Z[L.OUTCOME] != L.NO_OUTCOME

    @property
    def outcome(self) -> np.ndarray:
        """Each trial's outcome as its index in :data:`penaltyzoo.OUTCOMES` (-1: still on)."""
        return self.Z[L.OUTCOME]

    @property
    def cycles(self) -> np.ndarray:
        return self.Z[L.CYCLE]

    @property
    def crossing_y(self) -> np.ndarray:
        return self.F[L.CROSS_Y]

    @property
    def states(self) -> np.ndarray:
        """The SimState of every trial, as an ``(8, N)`` view (rows in SimState's order)."""
        return self.F[:8]

    def state(self, i: int) -> SimState:
        return SimState(*(float(v) for v in self.F[:8, i]))

    def record(self, i: int, centre_half_width: float) -> dict[str, Any]:
        """Trial i's flat record, as ``Simulator.record`` writes it."""
        F, Z = self.F[:, i], self.Z[:, i]
        code, crossing = int(Z[L.OUTCOME]), float(F[L.CROSS_Y])
        return {
            "outcome": OUTCOMES[code] if code >= 0 else "timeout",
            "shot_angle_deg": float(F[L.SHOT_ANGLE]), "shot_power": float(F[L.SHOT_POWER]),
            "shot_speed": float(F[L.SHOT_SPEED]), "crossing_y": crossing,
            "side": side_of(crossing, centre_half_width),
            "keeper_x": float(F[L.KX]), "keeper_y": float(F[L.KY]), "cycles": int(Z[L.CYCLE]),
            "touched": bool(Z[L.TOUCHED]), "hit_post": bool(Z[L.HIT_POST]),
            "truncated": bool(Z[L.TRUNCATED]), "preset": self.preset.name,
        }
