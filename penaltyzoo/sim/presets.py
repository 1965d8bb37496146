"""Presets: the named sets of numbers a simulator runs with.

``hfo`` is the simulator of the thesis (HFO on rcssserver 15); every value and its source is in
``shared/reference/hfo-physics.md``.  ``spl`` puts the same rules at the scale of the RoboCup
Standard Platform League's NAO robots; where no official figure exists the value is a documented
estimate.  Units: metres and cycles (one cycle = ``cycle_seconds``), as rcssserver speaks.
A config overrides a preset field by field with :func:`make_preset`.
"""

from __future__ import annotations

import dataclasses
import math
from collections.abc import Mapping
from dataclasses import dataclass
from typing import Any


@dataclass(frozen=True)
class Preset:
    name: str
    cycle_seconds: float
    # --- geometry (m)
    goal_width: float          # between the post centres
    post_radius: float
    goal_depth: float
    penalty_distance: float    # penalty spot to goal line
    field_length: float        # goal line to the far edge of the (half) field
    field_width: float
    ball_radius: float
    player_radius: float
    kicker_gap: float          # gap between kicker and ball surfaces at the kick
    # --- ball motion (per cycle)
    ball_decay: float
    ball_speed_max: float
    ball_accel_max: float
    ball_rand: float
    # --- player motion
    player_decay: float
    player_speed_max: float
    player_accel_max: float
    player_rand: float
    # --- kick: effective = power * kick_power_rate * (1 - 0.25*dir_diff/pi - 0.25*gap/margin)
    kick_power_rate: float
    kick_rand: float
    kickable_margin: float
    max_power: float
    # --- dash: accel = effort * power * dash_power_rate * dir_rate(dir)
    dash_power_rate: float
    side_dash_rate: float
    back_dash_rate: float
    effort: float
    # --- keeper and ball: capture when centres are within capture_distance
    capture_distance: float
    catch_probability: float   # a failed catch deflects the ball (a parry)
    parry_restitution: float
    post_restitution: float
    # --- referee
    ball_timeout_cycles: int   # the ball untouched this long after the kick: timeout
    max_trial_cycles: int
    stop_speed: float          # slower than this (m/cycle) before the line: stopped

    @property
    def half_goal(self) -> float:
        return self.goal_width / 2.0

    @property
    def goal_limit(self) -> float:
        """The ball's centre crossing the line within this of the middle is a goal (HFO rule)."""
        return self.half_goal + self.post_radius

    @property
    def keeper_y_limit(self) -> float:
        """Inside the goal mouth the posts stop the keeper here."""
        return self.half_goal - self.post_radius - self.player_radius

    def kick_speed(self, power: float) -> float:
        """Ball speed (m/cycle) a kick of ``power`` gives a ball at rest, before noise."""
        rate = self.kick_power_rate * (1.0 - 0.25 * self.kicker_gap / self.kickable_margin)
        return min(power * rate, self.ball_accel_max)

    def dash_rate(self, direction_deg: float) -> float:
        """rcssserver's direction factor of a dash, relative to the body."""
        d = abs(direction_deg)
        if d <= 90.0:
            return self.side_dash_rate + (1.0 - self.side_dash_rate) * (1.0 - d / 90.0)
        return self.back_dash_rate - (self.back_dash_rate - self.side_dash_rate) * (
            1.0 - (d - 90.0) / 90.0
        )

    def dash_steady_speed(self, power: float, direction_deg: float = 90.0) -> float:
        """Speed (m/cycle, as moved each cycle) a keeper settles at under a constant dash."""
        accel = min(abs(power) * self.effort * self.dash_power_rate * self.dash_rate(
            direction_deg), self.player_accel_max)
        return min(accel / (1.0 - self.player_decay), self.player_speed_max)

    def as_dict(self) -> dict[str, Any]:
        return dataclasses.asdict(self)


HFO = Preset(
    name="hfo",
    cycle_seconds=0.1,
    goal_width=14.02,
    post_radius=0.06,
    goal_depth=2.44,
    penalty_distance=11.0,
    field_length=52.5,
    field_width=68.0,
    ball_radius=0.085,
    player_radius=0.3,
    kicker_gap=0.0,
    ball_decay=0.94,
    ball_speed_max=3.0,
    ball_accel_max=2.7,
    ball_rand=0.05,
    player_decay=0.4,
    player_speed_max=1.05,
    player_accel_max=1.0,
    player_rand=0.1,
    kick_power_rate=0.027,
    kick_rand=0.1,
    kickable_margin=0.7,
    max_power=100.0,
    dash_power_rate=0.006,
    side_dash_rate=0.4,
    back_dash_rate=0.6,
    effort=1.0,
    capture_distance=0.3 + 0.7 + 0.085,   # player radius + kickable margin + ball radius
    catch_probability=1.0,
    parry_restitution=0.5,                # unused while catches never fail
    post_restitution=0.5,                 # our choice: rcssserver's post bounce is not modelled
    ball_timeout_cycles=100,
    max_trial_cycles=1000,
    stop_speed=0.01,
)

# The ball where the thesis's published code put it: x = 0.80 * 52.5 from the centre line.
HFO_CODE = dataclasses.replace(HFO, name="hfo_code", penalty_distance=10.5)

# NAO scale.  SPL rules: 9 x 6 m field, 1.5 m clear goal width with 0.1 m posts, penalty mark
# 1.3 m, 0.1 m ball, 30 s per penalty.  Estimates: a NAO walks sideways at about 0.25 m/s
# (dash_power_rate gives a 0.025 m/cycle full-power steady speed); a strong NAO kick sends the
# ball at about 4 m/s and it rolls about 4 m at power 40 (decay 0.96); a blocking keeper covers
# about 0.1 m beyond its 0.15 m radius, and one block in five bounces off (catch_probability 0.8).
SPL = Preset(
    name="spl",
    cycle_seconds=0.1,
    goal_width=1.6,
    post_radius=0.05,
    goal_depth=0.5,
    penalty_distance=1.3,
    field_length=4.5,
    field_width=6.0,
    ball_radius=0.05,
    player_radius=0.15,
    kicker_gap=0.0,
    ball_decay=0.96,
    ball_speed_max=1.0,
    ball_accel_max=0.45,
    ball_rand=0.05,
    player_decay=0.4,
    player_speed_max=0.05,
    player_accel_max=0.05,
    player_rand=0.1,
    kick_power_rate=0.004,
    kick_rand=0.04,
    kickable_margin=0.1,
    max_power=100.0,
    dash_power_rate=0.025 * 0.6 / (100 * 0.4),
    side_dash_rate=0.4,
    back_dash_rate=0.6,
    effort=1.0,
    capture_distance=0.15 + 0.1 + 0.05,
    catch_probability=0.8,
    parry_restitution=0.4,
    post_restitution=0.5,
    ball_timeout_cycles=100,
    max_trial_cycles=300,
    stop_speed=0.002,
)

# The league's contested scenario plays on the thesis's physics under its own name, so that its
# records say which game they come from (its rules of play are in penaltyzoo/envs/scenarios.py).
CONTESTED = dataclasses.replace(HFO, name="contested")

PRESETS: dict[str, Preset] = {p.name: p for p in (HFO, HFO_CODE, SPL, CONTESTED)}

_INT_FIELDS = {"ball_timeout_cycles", "max_trial_cycles"}
_PROBABILITIES = {"catch_probability", "ball_decay", "player_decay", "side_dash_rate",
                  "back_dash_rate", "parry_restitution", "post_restitution"}
_MAY_BE_ZERO = {"kicker_gap", "ball_rand", "player_rand", "kick_rand", "goal_depth",
                "parry_restitution", "post_restitution", "stop_speed", "catch_probability"}


def register_preset(preset: Preset) -> None:
    """Make a preset available by name (a league's contested scenario registers one)."""
    validate_preset(preset)
    PRESETS[preset.name] = preset


def make_preset(preset: str | Preset = "hfo", overrides: Mapping[str, Any] | None = None) -> Preset:
    """The named preset with ``overrides`` applied field by field, validated."""
    if isinstance(preset, Preset):
        base = preset
    elif isinstance(preset, str) and preset in PRESETS:
        base = PRESETS[preset]
    else:
        raise ValueError(f"unknown preset {preset!r}; valid presets: {', '.join(PRESETS)}")
    if overrides:
        fields = {f.name for f in dataclasses.fields(Preset)} - {"name"}
        unknown = sorted(set(overrides) - fields)
        if unknown:
            raise ValueError(
                f"unknown preset field(s) {unknown}; valid fields: {', '.join(sorted(fields))}"
            )
        base = dataclasses.replace(base, **dict(overrides))
    validate_preset(base)
    return base


def validate_preset(p: Preset) -> None:
    for f in dataclasses.fields(Preset):
        if f.name == "name":
            continue
        value = getattr(p, f.name)
        if f.name in _INT_FIELDS:
            if not isinstance(value, int) or isinstance(value, bool) or value < 1:
                raise ValueError(f"preset field {f.name} must be a positive integer, got {value!r}")
            continue
        if isinstance(value, bool) or not isinstance(value, (int, float)) or not math.isfinite(
            value
        ):
            raise ValueError(f"preset field {f.name} must be a finite number, got {value!r}")
        if value < 0 or (value == 0 and f.name not in _MAY_BE_ZERO):
            raise ValueError(f"preset field {f.name} must be positive, got {value!r}")
        if f.name in _PROBABILITIES and value > 1:
            raise ValueError(f"preset field {f.name} must be at most 1, got {value!r}")
    if p.penalty_distance >= p.field_length:
        raise ValueError("preset: penalty_distance must be less than field_length")
    if p.keeper_y_limit <= 0:
        raise ValueError("preset: the goal is too narrow for the keeper to stand in it")
