"""Preset scenarios: named games (physics plus the rules of play), and the check that one is
genuinely mixed.

``contested``: the thesis's physics (preset ``hfo``, registered again under the name
``contested`` so its records say which game they come from) with two changes of rules:

* the kicker chooses power as well as aim: 7 aim points across the goal x powers 40 (the
  thesis's kick) and 100;
* the keeper has 5 run-up cycles to move before the ball is struck, without seeing the aim
  (``run_up_cycles``), and may stand still (``keeper_stay``).

A power-100 shot reaches the line in about 4.5 cycles; a keeper standing in the middle then
covers about 2.6 m of each side of its 7 m half-goal, so the oracle cannot reach a hard shot
placed wide of it, while a keeper that guessed that side during the run-up can.  Aiming at the
corners themselves risks the post and the outside of it (rcssserver's kick and ball noise).
Neither side has a pure best strategy: :func:`penaltyzoo.league.scenario_check.check_scenario`
measures it.

A note on power: rcssserver's kick noise grows with power, but so does the kick's speed, in
the same proportion (both are linear in power below ``ball_accel_max``), so a harder shot is not
less accurate in direction; a soft one even collects more of the per-cycle ball noise on its
longer way (aimed at 22.6 deg past a keeper that stands still, the crossing point spreads with a
standard deviation of 0.62 m at power 40 and 0.43 m at power 100; at the corner, 32 deg, 45% and
41% miss).  The price of a soft shot is time: the keeper reaches it.

The scripted keeper that guesses (``guess``: ``agents.keepers.GuessingKeeper``) is any keeper
that reads the true state (the oracle by default) shown, before the ball moves, a phantom shot
at ``guess_y``.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from penaltyzoo.core.registry import Registry

SCENARIOS: dict[str, dict[str, Any]] = {
    "contested": {
        "preset": "contested",
        "run_up_cycles": 5,
        "kicker_actions": "aim",
        "kicker_aims": 7,
        "kicker_powers": [40.0, 100.0],
        "keeper_stay": True,
    },
}


def _a_scenario(name: str, obj: object) -> dict[str, Any]:
    if not isinstance(obj, Mapping):
        raise ValueError(f"scenario {name!r} is a {type(obj).__name__}, not a mapping of env "
                         "keyword arguments")
    return dict(obj)


# scenarios by name: built in, registered, and plug-ins' (group penaltyzoo.scenarios)
SCENARIO_REGISTRY: Registry[dict[str, Any]] = Registry("scenario", "penaltyzoo.scenarios",
                                                       SCENARIOS, _a_scenario)


def scenario_env(name: str, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The env keyword arguments of scenario ``name``, with ``overrides`` on top."""
    return {**SCENARIO_REGISTRY.get(name), **dict(overrides or {})}
