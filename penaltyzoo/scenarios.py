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
Neither side has a pure best strategy: :func:`check_scenario` measures it.

A note on power: rcssserver's kick noise grows with power, but so does the kick's speed, in
the same proportion (both are linear in power below ``ball_accel_max``), so a harder shot is not
less accurate in direction; a soft one even collects more of the per-cycle ball noise on its
longer way (aimed at 22.6 deg past a keeper that stands still, the crossing point spreads with a
standard deviation of 0.62 m at power 40 and 0.43 m at power 100; at the corner, 32 deg, 45% and
41% miss).  The price of a soft shot is time: the keeper reaches it.

:class:`GuessingKeeper` is the scripted keeper that guesses: any keeper that reads the true
state (the oracle by default) shown, before the ball moves, a phantom shot at ``guess_y``.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from .agent import AgentContext, BaseAgent, make_agent
from .presets import CONTESTED as CONTESTED_PRESET  # noqa: F401  (kept for importers)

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


def scenario_env(name: str, overrides: Mapping[str, Any] | None = None) -> dict[str, Any]:
    """The env keyword arguments of scenario ``name``, with ``overrides`` on top."""
    if name not in SCENARIOS:
        raise ValueError(f"unknown scenario {name!r}; valid scenarios: {', '.join(SCENARIOS)}")
    return {**SCENARIOS[name], **dict(overrides or {})}


class GuessingKeeper(BaseAgent):
    """A keeper that commits to ``guess_y`` (m, + = its left) during the run-up, then reacts.

    Until the ball moves, its base keeper (``base``, a spec; it must steer by
    ``info["state"]``, as the oracle does) is shown the ball already travelling toward
    ``(keeper_x, guess_y)``, so the base's own choice of dash carries it there; once the ball is
    struck the base sees the truth.  ``guess_y = 0`` is the base keeper itself.
    """

    role = "keeper"

    def __init__(self, guess_y: float = 0.0, base: str = "oracle",
                 base_args: Mapping[str, Any] | None = None) -> None:
        super().__init__()
        self.guess_y = float(guess_y)
        self.base = make_agent(base, "keeper", **dict(base_args or {}))
        self.name = f"guess[{self.guess_y:+g}]" if self.guess_y else self.base.name

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        self.base.setup(context)

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        state = info["state"]
        bx, by, bvx, bvy, kx = state[:5]
        if self.guess_y and bvx == 0.0 and bvy == 0.0 and bx > kx:
            # a phantom ball one metre a cycle toward the guessed point on the keeper's line
            phantom = (bx, by, -1.0, -(self.guess_y - by) / (kx - bx), *state[4:])
            info = {**info, "state": phantom}
        return self.base.act(observation, info)

    def end_trial(self, record: Mapping[str, Any]) -> None:
        self.base.end_trial(record)


# --------------------------------------------------------------------------- the check


@dataclass(frozen=True)
class ScenarioCheck:
    """Scripted keepers x scripted kickers in one scenario, and the matrix game they make."""

    scenario: str
    rate: pd.DataFrame          # keeper non-goal rate, keepers x kickers
    n: pd.DataFrame             # trials per cell
    miss_rate: pd.Series        # per kicker: wide or off the post, over all its trials
    keeper_mix: pd.Series
    kicker_mix: pd.Series
    value: float
    best_pure_keeper: tuple[str, float]    # the keeper whose worst case is best, and that worst
    best_pure_kicker: tuple[str, float]    # the kicker whose worst case is best (keeper's rate)

    @property
    def mixed(self) -> bool:
        """True when neither side has a pure best strategy: the best pure keeper guarantees
        less than the value, and the best pure kicker concedes more than it."""
        return (self.best_pure_keeper[1] < self.value - 1e-9
                and self.best_pure_kicker[1] > self.value + 1e-9)


def shot_label(angle: float, power: float) -> str:
    return f"shot[{angle:+.1f},{power:g}]"


def check_scenario(name: str = "contested", trials: int = 200, seed: int = 0,
                   guesses: Sequence[float] = (-4.0, -2.0, 2.0, 4.0), backend: Any = None,
                   env_overrides: Mapping[str, Any] | None = None) -> ScenarioCheck:
    """Play the oracle and guessing oracles against every pure shot of the scenario (and the
    thesis's spread kicker), ``trials`` trials a pair, and solve the matrix game."""
    from .agent import build_agent
    from .backends import SerialBackend
    from .env import raw_env
    from .gametheory import payoff_matrix, solve_zero_sum
    from .league_tasks import AgentPayload, MatchPlan, Task, run_task
    from .training import derive_seed

    env_kwargs = scenario_env(name, env_overrides)
    env = raw_env(**env_kwargs)
    shots = list(env.kicker_action_table)
    keepers = [AgentPayload("oracle", "oracle", {}, None)] + [
        AgentPayload(f"guess[{g:+g}]", "penaltyzoo.scenarios:GuessingKeeper", {"guess_y": g},
                     None) for g in guesses]
    kickers = [AgentPayload(shot_label(s.angle, s.power), "fixed",
                            {"angle": s.angle, "power": s.power}, None) for s in shots]
    kickers.append(AgentPayload("spread[-30,30]", "spread", {"angle_range": [-30, 30]}, None))
    for payload in keepers:                 # fail here, not in a worker, on a bad spec
        build_agent(payload.spec, "keeper", env, 0, **payload.args)
    tasks = []
    for i, keeper in enumerate(keepers):
        matches = tuple(MatchPlan(j, kicker, derive_seed(seed, "scenario", name, i, j), trials)
                        for j, kicker in enumerate(kickers))
        tasks.append(Task(f"scenario/{i}", env_kwargs, "keeper", keeper, False, matches))
    results = (backend or SerialBackend()).map(run_task, tasks)
    rows = [{**row, "keeper": match.keeper, "kicker": match.kicker}
            for result in results for match in result.matches for row in match.rows]
    df = pd.DataFrame(rows)
    payoff = payoff_matrix(df)
    missed = df["outcome"].isin(["wide", "post"])
    miss = missed.groupby(df["kicker"], sort=False).mean().reindex(payoff.rate.columns)
    keeper_mix, kicker_mix, value = solve_zero_sum(payoff.rate)
    worst_for_keeper = payoff.rate.min(axis=1)
    worst_for_kicker = payoff.rate.max(axis=0)
    return ScenarioCheck(
        scenario=name, rate=payoff.rate, n=payoff.n, miss_rate=miss,
        keeper_mix=keeper_mix, kicker_mix=kicker_mix, value=float(value),
        best_pure_keeper=(str(worst_for_keeper.idxmax()), float(worst_for_keeper.max())),
        best_pure_kicker=(str(worst_for_kicker.idxmin()), float(worst_for_kicker.min())),
    )
