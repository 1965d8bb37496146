"""Replays of the real rcssserver's measurements (``tests/data/rcss/``) through the package's
public env, each returning the package's numbers beside the server's.

``test_rcss_reference.py`` asserts on them; ``benchmarks/physics_reference.py`` prints them as
the table of reference checks in ``docs/physics.md``.  Frames: the server's measurements put the
player at the origin facing +x; the package's keeper faces +x too, and its kicker faces the goal
(-x), so a kick's displacement is read in the kicker's frame (``-dx``).
"""

from __future__ import annotations

import csv
import json
import math
from collections.abc import Iterator
from pathlib import Path

import numpy as np

import penaltyzoo
from penaltyzoo.sim import catch

DATA = Path(__file__).parent / "data" / "rcss"
KICKABLE_AREA = 0.3 + 0.085 + 0.7          # player_size + ball_size + kickable_margin
COLLISION_FACTOR = -0.1                    # rcssserver: overlapping objects' velocities x -0.1
THESIS6_STAY = [(33.3, 90.0), (66.6, 90.0), (100.0, 90.0),
                (33.3, -90.0), (66.6, -90.0), (100.0, -90.0), (0.0, 0.0)]
STAY, CATCH = 6, 6                         # indices in thesis6_stay and thesis6_catch
# the dash defaults of rcssserver 19.0.0, where they differ from HFO's 15.2.2 (the hfo preset)
V19_DASH = {"back_dash_rate": 0.7, "dash_angle_step": 1.0, "min_dash_power": 0.0}


def rows(name: str) -> list[dict[str, str]]:
    with open(DATA / name, newline="") as f:
        return list(csv.DictReader(f))


def params() -> dict:
    return json.loads((DATA / "params.json").read_text())


def _env(**kwargs) -> penaltyzoo.raw_env:
    """A noise-free hfo env whose kick never comes (run-up longer than any replay)."""
    kwargs.setdefault("preset", "hfo")
    kwargs.setdefault("noise", False)
    kwargs.setdefault("run_up_cycles", 60)
    env = penaltyzoo.raw_env(**kwargs)
    env.reset(seed=0)
    env.step(np.array([0.0, 40.0], np.float32))       # the kicker's turn: struck at cycle 60
    return env


def _again(env: penaltyzoo.raw_env) -> None:
    env.reset()
    env.step(np.array([0.0, 40.0], np.float32))


# --------------------------------------------------------------------------- ball roll
def replay_roll() -> dict:
    """``ball_roll.csv``: the trainer sets the ball moving at v0; 40 cycles, noise off."""
    env = _env(keeper_actions="thesis6_stay", preset_overrides={"field_length": 120.0})
    by_v0: dict[float, list[dict[str, str]]] = {}
    for row in rows("ball_roll.csv"):
        by_v0.setdefault(float(row["v0"]), []).append(row)
    pos_err = vel_err = 0.0
    for v0, track in by_v0.items():
        _again(env)
        env.sim.place_ball(30.0, 0.0, v0, 0.0)
        x0 = float(track[0]["x"])
        for row in track[1:]:
            env.step(STAY)
            s = env.sim.state()
            pos_err = max(pos_err, abs((s.ball_x - 30.0) - (float(row["x"]) - x0)),
                          abs(s.ball_y - float(row["y"])))
            vel_err = max(vel_err, abs(s.ball_vx - float(row["vx"])),
                          abs(s.ball_vy - float(row["vy"])))
    return {"speeds": sorted(by_v0), "cycles": len(track) - 1, "pos_error": pos_err,
            "vel_error": vel_err}


# --------------------------------------------------------------------------- kick
def kick_case(row: dict[str, str]) -> str:
    """``rest``, ``moving`` (a ball already rolling), ``not_kickable`` (beyond reach), or
    ``through_body`` (the server's ball, kicked forward from behind the kicker, hit its body)."""
    if float(row["pre_center_dist"]) > KICKABLE_AREA:
        return "not_kickable"
    if float(row["dx1"]) > 0.0 and float(row["dx2"]) < 0.0:
        return "through_body"
    return "moving" if float(row["ball_v_before"]) > 0.0 else "rest"


def replay_kick(row: dict[str, str]) -> dict:
    """One row of ``kick.csv``: the kicker placed where the server's player stood relative to
    the ball (preset fields kicker_distance and kicker_bearing), a kick of power P along the
    body.  Returns the server's and the package's post-kick velocity in the kicker's frame."""
    case = kick_case(row)
    distance = float(row["pre_center_dist"])
    bearing = math.degrees(math.atan2(abs(float(row["pre_rel_y"])), float(row["pre_rel_x"])))
    overrides = {"kicker_distance": distance, "kicker_bearing": bearing}
    out = {"case": case, "power": float(row["power"]), "distance": distance,
           "bearing": float(row["req_angle_deg"]), "v_before": float(row["ball_v_before"])}
    if case == "not_kickable":
        out["server"] = (float(row["dx1"]), float(row["dy1"]))
        try:
            penaltyzoo.raw_env(preset_overrides=overrides)
        except ValueError as err:
            out["refused"] = str(err)
        return out
    if case == "through_body":       # the kick itself, before the collision reversed it
        speed = float(row["speed1_from_vel"]) / -COLLISION_FACTOR
        out["server"] = (speed, 0.0)
    else:
        out["server"] = (float(row["dx1"]), float(row["dy1"]))
    env = penaltyzoo.raw_env(preset="hfo", noise=False, keeper_actions="thesis6_stay",
                             preset_overrides=overrides)
    env.reset(seed=0)
    if out["v_before"]:                      # rolling along the kicker's body, toward the goal
        env.sim.place_ball(env.preset.penalty_distance, 0.0, -out["v_before"], 0.0)
    x0, y0 = env.sim.ball_pos
    env.step(np.array([0.0, out["power"]], np.float32))
    env.step(STAY)
    x1, y1 = env.sim.ball_pos
    out["package"] = (x0 - x1, y1 - y0)
    out["error"] = math.dist(out["server"], out["package"])
    return out


def replay_kicks() -> list[dict]:
    return [replay_kick(row) for row in rows("kick.csv")]


# --------------------------------------------------------------------------- dash
def _groups(name: str) -> Iterator[tuple[float, float, list[dict[str, str]]]]:
    groups: dict[tuple[float, float], list[dict[str, str]]] = {}
    for row in rows(name):
        groups.setdefault((float(row["power"]), float(row["dir"])), []).append(row)
    for (power, direction), track in groups.items():
        yield power, direction, track


def replay_dash(name: str = "dash_hfo15params.csv", overrides: dict | None = None) -> list[dict]:
    """Each dash of ``name`` from rest for 15 cycles: the thesis's sideways dashes through
    ``env.step``, the others through the env's simulator with the keeper out in the field."""
    env = _env(keeper_actions="thesis6_stay", preset_overrides=overrides)
    out = []
    for power, direction, track in _groups(name):
        _again(env)
        through_env = (power, direction) in THESIS6_STAY
        start = (0.0, 0.0) if through_env else (20.0, 0.0)
        env.sim.place_keeper(*start)
        env.sim.place_ball(40.0, 30.0)
        pos_err = vel_err = 0.0
        for row in track[1:]:
            if through_env:
                env.step(THESIS6_STAY.index((power, direction)))
            else:
                env.sim.step(power, direction)
            s = env.sim.state()
            dx, dy = s.keeper_x - start[0], s.keeper_y - start[1]
            pos_err = max(pos_err, abs(dx - (float(row["x"]) + 40.0)), abs(dy - float(row["y"])))
            vel_err = max(vel_err, abs(s.keeper_vx - float(row["vx"])),
                          abs(s.keeper_vy - float(row["vy"])))
        out.append({"power": power, "dir": direction, "through_env": through_env,
                    "y15": float(track[-1]["y"]), "x15": float(track[-1]["x"]) + 40.0,
                    "pos_error": pos_err, "vel_error": vel_err})
    return out


# --------------------------------------------------------------------------- catch
CATCH_SETTINGS = {"catch_angle_pm90_default": 90.0, "fine_grid_pm90_default": 90.0,
                  "catch_angle_pm180": 180.0}


def _inside(preset, rel_x: float, rel_y: float, aim: float) -> bool:
    return catch.in_area(preset, rel_x, rel_y, catch.direction(preset, rel_x, rel_y, aim))


def replay_catches(margin: float = 0.01) -> list[dict]:
    """Every row of ``catch.csv``: the ball where the server's was, moving as it moved, and the
    keeper's catch in the row's direction (at the ball through the env's thesis6_catch action).
    ``near`` marks rows whose ball lies within ``margin`` of the package's catch boundary along
    its direction from the keeper.  The referee's capture is shrunk to touching bodies so that
    only the catch can take the ball."""
    envs = {}
    for setting, bound in CATCH_SETTINGS.items():
        envs[setting] = _env(keeper_actions="thesis6_catch", preset_overrides={
            "capture_distance": 0.386, "min_catch_angle": -bound, "max_catch_angle": bound})
    out = []
    for row in rows("catch.csv"):
        env = envs[row["setting"]]
        _again(env)
        rx, ry = float(row["rel_x"]), float(row["rel_y"])
        env.sim.place_keeper(20.0, 0.0)
        env.sim.place_ball(20.0 + rx, ry, float(row["ball_vx"]), float(row["ball_vy"]))
        at_ball = row["aim"] == "at_ball"
        aim = math.nan if at_ball else float(row["catch_dir"])
        if at_ball:
            env.step(CATCH)
        else:
            env.sim.step_catch(aim)
        d = math.hypot(rx, ry)
        ux, uy = rx / d, ry / d
        p = env.preset
        near = (_inside(p, (d - margin) * ux, (d - margin) * uy, aim)
                != _inside(p, (d + margin) * ux, (d + margin) * uy, aim))
        out.append({"setting": row["setting"], "aim": row["aim"],
                    "angle": float(row["req_angle_deg"]), "dist": float(row["req_dist"]),
                    "server": row["caught"] == "1", "package": env.sim.outcome == "save",
                    "near": near})
    return out


def reach(results: list[dict], who: str) -> dict[tuple[str, str, float], tuple[float, float]]:
    """Per (setting, aim, angle): the farthest distance caught and the nearest one missed
    beyond it, by ``who`` ("server" or "package")."""
    groups: dict[tuple[str, str, float], list[dict]] = {}
    for r in results:
        groups.setdefault((r["setting"], r["aim"], r["angle"]), []).append(r)
    out = {}
    for key, group in groups.items():
        caught = [r["dist"] for r in group if r[who]]
        far = max(caught) if caught else 0.0
        missed = [r["dist"] for r in group if not r[who] and r["dist"] > far]
        out[key] = (far, min(missed) if missed else math.inf)
    return out


# --------------------------------------------------------------------------- noise
QUANTITIES = ("y1", "y5", "y10", "x10")


def sd_interval(values: np.ndarray) -> tuple[float, float, float]:
    """The sample sd and its asymptotic 95% interval, from the sample's own kurtosis (the
    rolls' deviations are not normal, so the chi-square interval would not hold)."""
    n = len(values)
    s = float(np.std(values, ddof=1))
    kurtosis = float(np.mean((values - values.mean()) ** 4)) / s ** 4
    se = s / 2.0 * math.sqrt((kurtosis - (n - 3) / (n - 1)) / n)
    return s, s - 1.96 * se, s + 1.96 * se


def server_noise() -> dict[str, np.ndarray]:
    reps = rows("ball_noise_reps.csv")
    x_nominal = float(reps[0]["x10_nominal"])
    out = {q: np.array([float(r[q]) for r in reps]) for q in ("y1", "y5", "y10")}
    out["x10"] = np.array([float(r["x10"]) for r in reps]) - x_nominal
    return out


def package_noise(rolls: int = 2500, seed: int = 0, ball_rand: float | None = None
                  ) -> dict[str, np.ndarray]:
    """The server's noise run: a 2.7 m/cycle ball set rolling by the trainer, ball noise on
    (default ball_rand 0.05), positions after 1, 5 and 10 cycles; ``rolls`` repetitions."""
    overrides = {"field_length": 120.0}
    if ball_rand is not None:
        overrides["ball_rand"] = ball_rand
    env = penaltyzoo.raw_env(preset="hfo", noise={"ball": True, "kick": False, "keeper": False},
                             run_up_cycles=60, keeper_actions="thesis6_stay",
                             preset_overrides=overrides)
    env.reset(seed=seed)
    v0, n10 = 2.7, 2.7 * (1 - 0.94 ** 10) / 0.06
    out = {q: np.empty(rolls) for q in QUANTITIES}
    for i in range(rolls):
        if i:
            env.reset()
        env.step(np.array([0.0, 40.0], np.float32))
        env.sim.place_ball(30.0, 0.0, v0, 0.0)
        for n in range(1, 11):
            env.step(STAY)
            if n in (1, 5, 10):
                out[f"y{n}"][i] = env.sim.by
        out["x10"][i] = env.sim.bx - 30.0 - n10
    return out


def compare_noise(rolls: int = 2500, seed: int = 0, ball_rand: float | None = None
                  ) -> dict[str, dict]:
    server, package = server_noise(), package_noise(rolls, seed, ball_rand)
    out = {}
    for q in QUANTITIES:
        s_sd, s_lo, s_hi = sd_interval(server[q])
        p_sd, p_lo, p_hi = sd_interval(package[q])
        out[q] = {"server": (s_sd, s_lo, s_hi), "package": (p_sd, p_lo, p_hi),
                  "n_server": len(server[q]), "n_package": len(package[q]),
                  "ratio": p_sd / s_sd}
    return out
