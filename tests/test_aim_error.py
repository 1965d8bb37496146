"""The contested scenario's speed-accuracy rule: a Gaussian aim error whose sd grows with power,
drawn from the env's seeded stream, mirror-symmetric, and off in the presets that follow
rcssserver (whose draws it must leave untouched)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from penaltyzoo.sim import kick
from penaltyzoo.sim.noise import Uniforms
from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import PRESETS, make_preset

KICK_ONLY = {"ball": False, "kick": True, "keeper": False}


def departures(preset, angle: float, power: float, trials: int, seed: int = 0) -> np.ndarray:
    """The ball's direction (deg, + toward the keeper's left) after the kick, one per trial."""
    sim = Simulator(preset, KICK_ONLY)
    rng = np.random.default_rng(seed)
    out = []
    for _ in range(trials):
        sim.reset(rng)
        sim.set_shot(angle, power)
        sim.step()
        vx, vy = sim.state().ball_vx, sim.state().ball_vy
        out.append(math.degrees(math.atan2(vy, -vx)))
    return np.asarray(out)


def test_the_sd_grows_with_power_and_is_off_in_hfo():
    contested = PRESETS["contested"]
    sds = [kick.aim_error_sd(contested, p) for p in (20.0, 40.0, 70.0, 100.0)]
    assert all(a < b for a, b in zip(sds, sds[1:], strict=False))
    assert sds[-1] == contested.aim_error_sd > 0
    assert kick.aim_error_sd(contested, 150.0) == sds[-1]      # power is bounded first
    for name in ("hfo", "hfo_code", "spl"):
        assert all(kick.aim_error_sd(PRESETS[name], p) == 0.0 for p in (40.0, 100.0))


def test_the_measured_error_has_the_rules_sd():
    """The departure's spread over the kick noise alone is the rule's sd, at each power."""
    base = make_preset("hfo")
    rule = make_preset("hfo", {"aim_error_sd": 12.0, "aim_error_exponent": 1.0})
    for power in (40.0, 100.0):
        noise_only = departures(base, 10.0, power, 3000).var()
        with_rule = departures(rule, 10.0, power, 3000).var()
        expected = kick.aim_error_sd(rule, power)
        assert math.sqrt(with_rule - noise_only) == pytest.approx(expected, rel=0.06), power


def test_a_harder_kick_is_less_accurate_with_the_rule_and_not_without():
    hfo, contested = PRESETS["hfo"], PRESETS["contested"]
    soft, hard = departures(contested, 0.0, 40.0, 2000), departures(contested, 0.0, 70.0, 2000)
    assert hard.std() > 1.4 * soft.std()
    soft, hard = departures(hfo, 0.0, 40.0, 2000), departures(hfo, 0.0, 70.0, 2000)
    assert hard.std() == pytest.approx(soft.std(), rel=0.1)   # rcssserver's: alike


def test_the_error_is_seeded():
    contested = PRESETS["contested"]
    a = departures(contested, 5.0, 70.0, 50, seed=3)
    assert np.array_equal(a, departures(contested, 5.0, 70.0, 50, seed=3))
    assert not np.array_equal(a, departures(contested, 5.0, 70.0, 50, seed=4))


def test_the_error_is_mirror_symmetric():
    """A shot at -a errs as the shot at +a reflected: mean and spread of the departure."""
    contested = PRESETS["contested"]
    left = departures(contested, 20.0, 70.0, 4000, seed=1)
    right = departures(contested, -20.0, 70.0, 4000, seed=2)
    se = math.hypot(left.std(), right.std()) / math.sqrt(4000)
    assert abs(left.mean() + right.mean()) < 4 * se
    assert left.std() == pytest.approx(right.std(), rel=0.06)
    assert abs(left.mean() - 20.0) < 4 * left.std() / math.sqrt(4000)       # unbiased


def _kick_as_the_server_draws_it(preset, angle: float, power: float, seed: int):
    """(simulated, expected): the ball's velocity after the kick, and rcssserver's kick with the
    first two draws of the seeded stream as its noise and no other draw before them."""
    sim = Simulator(preset, KICK_ONLY)
    sim.reset(np.random.default_rng(seed))
    sim.set_shot(angle, power)
    sim.step()
    ax, ay = kick.kick_accel(preset, angle, power, (0.0, 0.0),
                             Uniforms(np.random.default_rng(seed)).polar)
    return sim.ball_vel, (ax * preset.ball_decay, ay * preset.ball_decay)


def test_a_preset_without_the_rule_draws_nothing_for_it():
    """hfo's random stream is what it was: its kick noise takes the stream's first draws."""
    for seed in range(20):
        simulated, expected = _kick_as_the_server_draws_it(PRESETS["hfo"], 12.0, 70.0, seed)
        assert simulated == pytest.approx(expected, abs=1e-12)
    # the same check fails where the rule is on: it draws the error first
    simulated, expected = _kick_as_the_server_draws_it(PRESETS["contested"], 12.0, 70.0, 0)
    assert simulated != pytest.approx(expected, abs=1e-6)
    assert "aim_error_sd" not in PRESETS["hfo"].as_dict()
    assert PRESETS["contested"].as_dict()["aim_error_sd"] == PRESETS["contested"].aim_error_sd


@pytest.mark.parametrize("override, message", [
    ({"aim_error_sd": -1.0}, "aim_error_sd must be in [0, 90]"),
    ({"aim_error_sd": "big"}, "aim_error_sd must be a finite number"),
    ({"aim_error_exponent": 0.0}, "aim_error_exponent must be positive"),
])
def test_its_fields_are_validated(override, message):
    with pytest.raises(ValueError, match=message.replace("[", r"\[").replace("]", r"\]")):
        make_preset("contested", override)
