"""The observation encoders of :mod:`penaltyzoo.envs.observations` on a batch of states: the
same features by the encoder's own formula, one row a trial.

``states`` is the batched engine's ``(8, N)`` state (rows in :class:`SimState`'s order).  The
built-in keeper encoders are loops compiled with the engine's kernel (:mod:`penaltyzoo.sim.
batched.jit`), the kicker's vectorised; any other encoder (a plug-in) is called row by row
through its own ``encode``, so every encoder works, the built-in ones fast.
"""

from __future__ import annotations

import math

import numpy as np

from penaltyzoo.envs.observations import (
    KickerObservation,
    KinematicObservation,
    ThesisObservation,
    WatchingKickerObservation,
)
from penaltyzoo.sim.batched.jit import kernel
from penaltyzoo.sim.state import SimState


@kernel
def _bin(inner_edges, value):
    """``observations._bisect``: the number of inner edges at or below ``value``."""
    k = 0
    for edge in inner_edges:
        if value < edge:
            return k
        k += 1
    return k


@kernel
def _thesis_fill(s, angle_inner, distance_inner, n_distance, out):
    for i in range(s.shape[1]):
        dx, dy = s[0, i] - s[4, i], s[1, i] - s[5, i]
        a = _bin(angle_inner, math.degrees(math.atan2(dy, dx)))
        d = _bin(distance_inner, math.hypot(dx, dy))
        out[i, a * n_distance + d] = 1.0


@kernel
def _kinematic_fill(s, scale, out):
    for i in range(s.shape[1]):
        raw = (s[0, i] - s[4, i], s[1, i] - s[5, i], s[2, i], s[3, i], s[4, i], s[5, i],
               s[6, i], s[7, i])
        for k in range(8):
            out[i, k] = min(1.0, max(-1.0, raw[k] / scale[k]))
        out[i, 8] = 1.0 if (s[2, i] != 0.0 or s[3, i] != 0.0) else -1.0


def _thesis(encoder: ThesisObservation, s: np.ndarray) -> np.ndarray:
    obs = np.zeros((s.shape[1], encoder.space.shape[0]), np.float32)
    _thesis_fill(s, encoder.angle_edges[1:-1].copy(), encoder.distance_edges[1:-1].copy(),
                 encoder.n_distance, obs)
    return obs


def _kinematic(encoder: KinematicObservation, s: np.ndarray) -> np.ndarray:
    obs = np.empty((s.shape[1], 9), np.float32)
    _kinematic_fill(s, encoder.scale, obs)
    return obs


def encode_keeper(encoder, states: np.ndarray) -> np.ndarray:
    """The keeper's observations of every state: ``(N, *space.shape)``, the encoder's dtype."""
    kind = type(encoder)
    if kind is ThesisObservation:
        return _thesis(encoder, states)
    if kind is KinematicObservation:
        return _kinematic(encoder, states)
    return np.stack([encoder.encode(SimState(*map(float, col))) for col in states.T])


def encode_kicker(encoder, states: np.ndarray, cycles: np.ndarray) -> np.ndarray:
    """The kicker's observations of every state at its cycle: ``(N, *space.shape)``."""
    kind, p = type(encoder), getattr(encoder, "preset", None)
    n = states.shape[1]
    if kind is KickerObservation:
        cols = [states[4] / p.penalty_distance, states[5] / p.half_goal,
                np.full(n, encoder.run_up)]
    elif kind is WatchingKickerObservation:
        vmax, run_up = p.player_speed_max, encoder.run_up_cycles
        left = np.maximum(run_up - cycles, 0) / max(run_up, 1)
        cols = [states[4] / p.penalty_distance, states[5] / p.half_goal, states[6] / vmax,
                states[7] / vmax, left]
    else:
        return np.stack([encoder.encode(SimState(*map(float, col)), int(c))
                         for col, c in zip(states.T, cycles, strict=True)])
    obs = np.stack(cols, 1).astype(np.float32)
    return np.minimum(np.maximum(obs, -1.0, out=obs), 1.0, out=obs)     # np.clip's
