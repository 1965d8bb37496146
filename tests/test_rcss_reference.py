"""The package against the real rcssserver: every measurement of ``tests/data/rcss/`` (rcssserver
19.0.0 driven over its own UDP protocol, see that folder's README) replayed through the public
env, with the tolerances of issue 11.

The numbers these tests measure are the table of reference checks in ``docs/physics.md``
(``python benchmarks/physics_reference.py`` prints it).
"""

from __future__ import annotations

import math

import pytest

try:
    from tests import rcss_replay as replay
except ImportError:  # pragma: no cover - when tests/ is on sys.path instead
    import rcss_replay as replay

from penaltyzoo.sim.presets import PRESETS

# the print precision of the server's trainer (6 significant digits) bounds what can be checked
ROLL_POSITION, ROLL_VELOCITY = 1e-4, 1e-5
KICK = 1e-3                       # m/cycle, speed and direction (issue 11)
DASH = 1e-4                       # m (issue 11)
CATCH_MARGIN = 0.01               # m (issue 11)
NOISE_ROLLS, NOISE_BAND = 5000, 0.04


def test_the_ball_rolls_as_the_server_rolls_it():
    result = replay.replay_roll()
    assert result["speeds"] == [1.0, 2.0, 2.7, 3.0, 3.5] and result["cycles"] == 40
    # 3.5 m/cycle, above ball_speed_max, is not capped: the server caps only in a cycle with an
    # acceleration, and so does the package
    assert result["pos_error"] < ROLL_POSITION, result
    assert result["vel_error"] < ROLL_VELOCITY, result


@pytest.mark.parametrize("row", replay.rows("kick.csv"),
                         ids=lambda r: f"P{r['power']}-d{r['req_center_dist']}-"
                                       f"a{r['req_angle_deg']}-v{r['ball_v_before']}")
def test_every_kick_of_the_server(row):
    result = replay.replay_kick(row)
    if result["case"] == "not_kickable":
        # the server refuses a kick beyond the kickable area (1.085 m); a preset that puts its
        # kicker there is refused, with the field named
        assert result["server"] == (0.0, 0.0)
        assert "kicker_distance" in result["refused"] and "1.085" in result["refused"]
        return
    # speed and direction: the two velocity vectors within KICK of each other.  For a ball
    # kicked forward from behind the kicker the server's ball then hit the kicker's body (its
    # velocity x -0.1); the package's kicker is no obstacle, so the kick itself is compared.
    assert result["error"] < KICK, result


@pytest.mark.parametrize("name, overrides", [("dash_hfo15params.csv", None),
                                             ("dash.csv", replay.V19_DASH)],
                         ids=["hfo-15.2.2", "rcssserver-19"])
def test_every_dash_of_the_server(name, overrides):
    results = replay.replay_dash(name, overrides)
    assert len(results) == 11
    thesis = [r for r in results if r["through_env"]]
    assert {(r["power"], r["dir"]) for r in thesis} == set(replay.THESIS6_STAY[:6])
    for r in results:
        assert r["pos_error"] < DASH, r
        assert r["vel_error"] < DASH / 10, r
    by_case = {(r["power"], r["dir"]): r for r in results}
    if overrides:      # rcssserver 19.0.0: min_dash_power 0, so a negative power does nothing
        assert by_case[(-100.0, 0.0)]["x15"] == 0.0
    else:              # HFO's 15.2.2: back_dash_rate 0.6 and a backward dash at full rate
        assert by_case[(-100.0, 0.0)]["x15"] == pytest.approx(-14.3333, abs=DASH)
        assert by_case[(100.0, 180.0)]["x15"] == pytest.approx(-8.6, abs=DASH)


def test_the_catch_boundary_of_the_server():
    results = replay.replay_catches(CATCH_MARGIN)
    assert len(results) == 744
    disagree = [r for r in results if r["server"] != r["package"]]
    # the package decides every row as the server did, except balls within 1 cm of the
    # rectangle's boundary, which the server's float rounding decides
    assert all(r["near"] for r in disagree), [r for r in disagree if not r["near"]]
    assert len(disagree) < 10
    server, package = replay.reach(results, "server"), replay.reach(results, "package")
    # the reach of each aim and direction on the fine grid: 1.2 m at the ball, 1.3 m at the
    # rectangle's corner, the same within a grid step of 0.01 m
    for key, (far, _) in server.items():
        if key[0] == "fine_grid_pm90_default":
            assert abs(package[key][0] - far) <= CATCH_MARGIN + 1e-9, key
            assert far == pytest.approx(1.19 if key[1:] == ("at_ball", 0.0) else
                                        (1.2 if key[1] == "at_ball" else 1.29), abs=1e-9), key
    # behind the body: 19.0.0 bounds the catch to +-90 deg, HFO's 15.2.2 does not
    assert package[("catch_angle_pm90_default", "at_ball", 180.0)][0] == 0.0
    assert package[("catch_angle_pm90_default", "at_ball", 135.0)][0] == pytest.approx(0.7)
    assert package[("catch_angle_pm180", "at_ball", 135.0)][0] == pytest.approx(1.2)


def _noise_table(compared: dict) -> str:
    lines = [f"{'':4} {'server sd [95%]':>28} {'package sd [95%]':>28} {'ratio':>7}"]
    for q, c in compared.items():
        s, p = c["server"], c["package"]
        lines.append(f"{q:4} {s[0]:8.4f} [{s[1]:.4f}, {s[2]:.4f}] (n={c['n_server']}) "
                     f"{p[0]:8.4f} [{p[1]:.4f}, {p[2]:.4f}] (n={c['n_package']}) "
                     f"{c['ratio']:7.4f}")
    return "\n".join(lines)


def test_the_ball_noise_spreads_the_ball_as_the_server_does():
    """A 2.7 m/cycle ball rolled with ball_rand 0.05: the lateral spread after 1, 5 and 10
    cycles within 4% of the server's 3000 rolls, over 5000 of the package's."""
    compared = replay.compare_noise(NOISE_ROLLS, seed=0)
    print("\nball noise, sd of the position (m):\n" + _noise_table(compared))
    # the server's 3000 rolls are those its own summary describes
    for row in replay.rows("ball_noise.csv"):
        if row["quantity"] in compared:
            assert compared[row["quantity"]]["server"][0] == pytest.approx(float(row["sd"]),
                                                                          abs=1e-6)
    for q in ("y1", "y5", "y10"):
        assert compared[q]["n_server"] == 3000 and compared[q]["n_package"] >= 2000
        assert abs(compared[q]["ratio"] - 1.0) < NOISE_BAND, (q, compared[q])


def test_the_noise_check_fails_on_a_ball_noise_ten_percent_too_strong():
    compared = replay.compare_noise(2000, seed=1, ball_rand=0.055)
    print("\nball_rand 0.055:\n" + _noise_table(compared))
    assert all(abs(compared[q]["ratio"] - 1.0) > NOISE_BAND for q in ("y1", "y5", "y10"))


# the hfo preset's numbers are the server's, parameter by parameter (HFO's dash defaults are
# the dash_hfo15 run's; the noise run has the default noise)
SERVER_NAMES = {
    "ball_decay": "ball_decay", "ball_speed_max": "ball_speed_max",
    "ball_accel_max": "ball_accel_max", "ball_radius": "ball_size",
    "player_decay": "player_decay", "player_speed_max": "player_speed_max",
    "player_accel_max": "player_accel_max", "player_radius": "player_size",
    "kick_power_rate": "kick_power_rate", "kickable_margin": "kickable_margin",
    "dash_power_rate": "dash_power_rate", "side_dash_rate": "side_dash_rate",
    "back_dash_rate": "back_dash_rate", "dash_angle_step": "dash_angle_step",
    "min_dash_power": "min_dash_power", "catchable_area_l": "catchable_area_l",
    "catchable_area_w": "catchable_area_w", "catch_probability": "catch_probability",
    "catch_ban_cycles": "catch_ban_cycle", "goal_width": "goal_width",
}
NOISE_NAMES = {"ball_rand": "ball_rand", "player_rand": "player_rand", "kick_rand": "kick_rand"}


@pytest.mark.parametrize("preset", ["hfo", "hfo_code", "contested"])
def test_the_hfo_presets_numbers_are_the_servers(preset):
    p = PRESETS[preset]
    effective = replay.params()["effective_params"]
    for field, name in SERVER_NAMES.items():
        assert getattr(p, field) == effective["dash_hfo15"][name], field
    for field, name in NOISE_NAMES.items():
        assert getattr(p, field) == effective["noise"][name], field
    full = replay.params()["server_param_full"]["noise"]
    assert p.max_power == full["maxpower"] == -full["minpower"]
    assert p.stop_speed == full["stopped_ball_vel"]
    assert p.capture_distance == pytest.approx(
        full["player_size"] + full["ball_size"] + full["kickable_margin"], abs=1e-12)
    assert p.capture_rule == "end_of_cycle"
    assert (p.min_catch_angle, p.max_catch_angle) == (-180.0, 180.0)     # 15.2.2: unbounded
    assert math.isclose(p.kicker_distance, 0.1)                          # HFORef::resetField
