"""Synthetic trial records with known truth, for testing the analysis and the report.

A keeper is described by its save probability on target per side, a kicker by how it spreads
its shots over the sides and how often it misses; the records follow the schema of
:mod:`penaltyzoo.play.records` so every analysis function takes them as it takes real ones.
"""

from __future__ import annotations

from collections.abc import Mapping

import numpy as np
import pandas as pd

from penaltyzoo.core.sides import CENTRE, LEFT, RIGHT, SIDES, side_of
from penaltyzoo.play.records import ALL_FIELDS, SCHEMA_VERSION

GOAL_WIDTH = 14.02
CENTRE_HALF_WIDTH = 1.0
KICK_DISTANCE = 11.0
DEFAULT_SHOTS = {LEFT: 0.4, CENTRE: 0.2, RIGHT: 0.4}
# How a kept-out shot on target ended: it is never a goal, whichever of these it is.
NON_GOAL_ON_TARGET = {"save": 0.6, "parried": 0.25, "stopped": 0.1, "timeout": 0.05}


def empty_records() -> pd.DataFrame:
    """A frame with every schema column, its dtype, and no rows."""
    return pd.DataFrame({c: pd.Series(dtype=t) for c, t in ALL_FIELDS.items()})


def _per_side(value: float | Mapping[str, float]) -> dict[str, float]:
    if isinstance(value, Mapping):
        return {s: float(value[s]) for s in SIDES}
    return {s: float(value) for s in SIDES}


def make_records(
    n_trials: int,
    save_prob: float | Mapping[str, float] = 0.8,
    shots: Mapping[str, float] | None = None,
    seed: int = 0,
    miss_rate: float = 0.0,
    post_share: float = 0.3,
    none_rate: float = 0.0,
    run: str = "synthetic",
    phase: str = "main",
    keeper: str = "keeper",
    kicker: str = "kicker",
    goal_width: float = GOAL_WIDTH,
    centre_half_width: float = CENTRE_HALF_WIDTH,
    first_trial: int = 0,
) -> pd.DataFrame:
    """``n_trials`` records of a keeper with save probability ``save_prob`` (per side or one
    number) against shots spread as ``shots`` (side -> probability).

    A share ``miss_rate`` of shots misses (a ``post_share`` of the misses off the post, the rest
    wide, always on the left or right); a share ``none_rate`` has no crossing point (side
    ``"none"``, outcome ``stopped``).  The rest are on target, saved with the side's
    probability.  Deterministic given ``seed``.
    """
    rng = np.random.default_rng(seed)
    probs = _per_side(save_prob)
    dist = dict(DEFAULT_SHOTS if shots is None else shots)
    p_side = np.array([dist.get(s, 0.0) for s in SIDES], dtype=float)
    side_idx = rng.choice(3, size=n_trials, p=p_side / p_side.sum())
    kind = rng.choice(3, size=n_trials, p=[1.0 - miss_rate - none_rate, miss_rate, none_rate])
    u = rng.random(n_trials)
    half = goal_width / 2.0
    saved_kinds = list(NON_GOAL_ON_TARGET)
    saved_p = np.array(list(NON_GOAL_ON_TARGET.values()))
    saved_how = rng.choice(len(saved_kinds), size=n_trials, p=saved_p / saved_p.sum())
    outcome, ys = [], []
    for i in range(n_trials):
        side = SIDES[side_idx[i]]
        if kind[i] == 2:
            outcome.append("stopped")
            ys.append(float("nan"))
            continue
        if kind[i] == 1:
            sign = {LEFT: 1.0, RIGHT: -1.0}.get(side, rng.choice([-1.0, 1.0]))
            if rng.random() < post_share:
                outcome.append("post")
                ys.append(sign * (half + rng.uniform(-0.1, 0.1)))
            else:
                outcome.append("wide")
                ys.append(sign * (half + rng.uniform(0.3, 3.0)))
            continue
        if side == LEFT:
            ys.append(rng.uniform(centre_half_width + 1e-6, half - 0.2))
        elif side == RIGHT:
            ys.append(-rng.uniform(centre_half_width + 1e-6, half - 0.2))
        else:
            ys.append(rng.uniform(-centre_half_width, centre_half_width))
        outcome.append(saved_kinds[saved_how[i]] if u[i] < probs[side] else "goal")
    y = np.asarray(ys, dtype=float)
    aim = np.where(np.isnan(y), rng.uniform(-40.0, 40.0, n_trials), y)
    angle = np.degrees(np.arctan2(aim, KICK_DISTANCE)) + rng.normal(0.0, 0.5, n_trials)
    out = np.asarray(outcome, dtype=object)
    frame = pd.DataFrame({
        "schema_version": SCHEMA_VERSION,
        "run": run,
        "phase": phase,
        "trial": np.arange(first_trial, first_trial + n_trials),
        "seed": seed * 1_000_003 + np.arange(n_trials),
        "keeper": keeper,
        "kicker": kicker,
        "keeper_reward": np.where(out == "goal", -1.0, 1.0),
        "kicker_reward": np.where(out == "goal", 1.0, -1.0),
        "keeper_steps": rng.integers(5, 40, n_trials),
        "outcome": out,
        "shot_angle_deg": angle,
        "shot_power": rng.uniform(60.0, 100.0, n_trials),
        "shot_speed": rng.uniform(2.0, 3.0, n_trials),
        "crossing_y": y,
        "side": [side_of(v, centre_half_width) for v in y],
        "keeper_x": rng.uniform(0.0, 1.0, n_trials),
        "keeper_y": rng.uniform(-half, half, n_trials),
        "cycles": rng.integers(20, 80, n_trials),
        "touched": np.isin(out, ["save", "parried", "stopped"]),
        "hit_post": out == "post",
        "truncated": out == "timeout",
        "preset": "thesis",
    })
    return frame.astype(ALL_FIELDS)[list(ALL_FIELDS)]

