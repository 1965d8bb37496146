"""The package against the real rcssserver: the table of reference checks of docs/physics.md.

Replays every measurement of tests/data/rcss/ through the public env (the replays of
tests/rcss_replay.py, which tests/test_rcss_reference.py asserts on) and prints, per check, the
tolerance and the largest error measured, as a Markdown table.

    python benchmarks/physics_reference.py [--rolls 5000]
"""

from __future__ import annotations

import argparse
import sys
from pathlib import Path

sys.path.insert(0, str(Path(__file__).resolve().parents[1] / "tests"))

import rcss_replay as replay  # noqa: E402


def _kick_rows() -> list[str]:
    kicks = replay.replay_kicks()
    out = []
    for case, label in (("rest", "kick of a ball at rest"), ("moving", "kick of a moving ball"),
                        ("through_body", "kick through the kicker's body (before the bounce)")):
        rows = [k for k in kicks if k["case"] == case]
        worst = max(k["error"] for k in rows)
        out.append(f"| {label} | kick.csv, {len(rows)} rows | 1e-3 m/cycle (speed and "
                   f"direction) | {worst:.1e} m/cycle |")
    refused = [k for k in kicks if k["case"] == "not_kickable"]
    ok = all("kicker_distance" in k.get("refused", "") for k in refused)
    out.append(f"| kick beyond the kickable area (1.1 m) | kick.csv, {len(refused)} rows | the "
               f"server does not kick | {'refused, naming kicker_distance' if ok else 'NOT'} |")
    return out


def _dash_rows() -> list[str]:
    out = []
    for name, overrides, label in (("dash_hfo15params.csv", None, "HFO 15.2.2 defaults (hfo)"),
                                   ("dash.csv", replay.V19_DASH, "19.0.0 defaults")):
        results = replay.replay_dash(name, overrides)
        for through, what in ((True, "the thesis's dashes, +-90, through env.step"),
                              (False, "0, 45, 180 and negative power, through env.sim")):
            rows = [r for r in results if r["through_env"] is through]
            pos = max(r["pos_error"] for r in rows)
            vel = max(r["vel_error"] for r in rows)
            out.append(f"| dash, {label}: {what} | {name}, {len(rows)} x 15 cycles | 1e-4 m | "
                       f"{pos:.1e} m, {vel:.1e} m/cycle |")
    return out


def _catch_rows() -> list[str]:
    results = replay.replay_catches(0.01)
    differ = [r for r in results if r["server"] != r["package"]]
    near = all(r["near"] for r in differ)
    server, package = replay.reach(results, "server"), replay.reach(results, "package")
    lines = [f"| catch, every row | catch.csv, {len(results)} rows | the same verdict unless "
             f"within 0.01 m of the boundary | {len(differ)} rows differ, "
             f"{'all' if near else 'NOT all'} within 0.01 m |"]
    for aim, label in (("at_ball", "catch reach aimed at the ball, 0 deg"),
                       ("corner_inside", "catch reach at the rectangle's corner, 0 deg")):
        key = ("fine_grid_pm90_default", aim, 0.0)
        lines.append(f"| {label} | fine grid, 0.01 m steps | 0.01 m | server caught at "
                     f"{server[key][0]:.2f}, missed at {server[key][1]:.2f}; package "
                     f"{package[key][0]:.2f} / {package[key][1]:.2f} |")
    return lines


def _noise_rows(rolls: int) -> list[str]:
    compared = replay.compare_noise(rolls, seed=0)
    out = []
    for q, c in compared.items():
        s, p = c["server"], c["package"]
        band = "4%" if q != "x10" else "(not asserted)"
        out.append(f"| ball noise, sd of {q} | ball_noise_reps.csv, {c['n_server']} rolls; "
                   f"package {c['n_package']} rolls | {band} | server {s[0]:.4f} "
                   f"[{s[1]:.4f}, {s[2]:.4f}], package {p[0]:.4f} [{p[1]:.4f}, {p[2]:.4f}]: "
                   f"{100 * (c['ratio'] - 1):+.1f}% |")
    return out


def main(argv: list[str] | None = None) -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--rolls", type=int, default=5000,
                        help="the package's noisy rolls (the server has 3000)")
    args = parser.parse_args(argv)
    if args.rolls < 2:
        parser.error("--rolls must be at least 2")
    roll = replay.replay_roll()
    lines = ["| check | data | tolerance | measured |", "|---|---|---|---|",
             f"| ball roll, v0 {', '.join(f'{v:g}' for v in roll['speeds'])} m/cycle | "
             f"ball_roll.csv, {roll['cycles']} cycles each | 1e-4 m, 1e-5 m/cycle | "
             f"{roll['pos_error']:.1e} m, {roll['vel_error']:.1e} m/cycle |"]
    lines += _kick_rows() + _dash_rows() + _catch_rows() + _noise_rows(args.rolls)
    print("\n".join(lines))


if __name__ == "__main__":
    main()
