"""The check that a scenario is genuinely mixed: scripted keepers (the oracle and guessing
oracles) against every pure shot of the scenario, played as league evaluation tasks, and the
matrix game they make."""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from dataclasses import dataclass
from typing import Any

import numpy as np
import pandas as pd

from penaltyzoo.analysis.gametheory import Payoff, solve_zero_sum
from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.actions import shot_label
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.game.measure import Cell, play_cells
from penaltyzoo.league.workers.tasks import AgentPayload
from penaltyzoo.play.agent import build_agent


@dataclass(frozen=True)
class ScenarioCheck:
    """Scripted keepers x scripted kickers in one scenario, and the matrix game they make."""

    scenario: str
    rate: pd.DataFrame          # keeper save rate (all trials), keepers x kickers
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


def check_scenario(name: str = "contested", trials: int = 200, seed: int = 0,
                   guesses: Sequence[float] = (-4.0, -2.0, 2.0, 4.0), backend: Any = None,
                   env_overrides: Mapping[str, Any] | None = None) -> ScenarioCheck:
    """Play the oracle and guessing oracles against every pure shot of the scenario (and the
    thesis's spread kicker), ``trials`` trials a pair, and solve the matrix game."""
    env_kwargs = scenario_env(name, env_overrides)
    env = raw_env(**env_kwargs)
    shots = list(env.kicker_action_table)
    keepers = [AgentPayload("oracle", "oracle", {}, None)] + [
        AgentPayload(f"guess[{g:+g}]", "guess", {"guess_y": g}, None) for g in guesses]
    kickers = [AgentPayload(shot_label(s.angle, s.power), "fixed",
                            {"angle": s.angle, "power": s.power}, None) for s in shots]
    kickers.append(AgentPayload("spread[-30,30]", "spread", {"angle_range": [-30, 30]}, None))
    for payload in keepers:                 # fail here, not in a worker, on a bad spec
        build_agent(payload.spec, "keeper", env, 0, **payload.args)
    cells = [Cell(keeper, kicker, trials, derive_seed(seed, "scenario", name, i, j))
             for i, keeper in enumerate(keepers) for j, kicker in enumerate(kickers)]
    counts = play_cells(env_kwargs, cells, backend)
    shape = (len(keepers), len(kickers))
    frame = {"index": pd.Index([k.label for k in keepers], name="keeper"),
             "columns": pd.Index([k.label for k in kickers], name="kicker")}
    n = pd.DataFrame(np.reshape([c.trials for c in counts], shape), **frame)
    saves = pd.DataFrame(np.reshape([c.saves for c in counts], shape), **frame)
    misses = np.reshape([c.misses for c in counts], shape).sum(axis=0)
    payoff = Payoff(rate=(saves / n).astype(float), n=n, saves=saves)
    miss = pd.Series(misses / n.sum(axis=0).to_numpy(), index=frame["columns"])
    keeper_mix, kicker_mix, value = solve_zero_sum(payoff.rate)
    worst_for_keeper = payoff.rate.min(axis=1)
    worst_for_kicker = payoff.rate.max(axis=0)
    return ScenarioCheck(
        scenario=name, rate=payoff.rate, n=payoff.n, miss_rate=miss,
        keeper_mix=keeper_mix, kicker_mix=kicker_mix, value=float(value),
        best_pure_keeper=(str(worst_for_keeper.idxmax()), float(worst_for_keeper.max())),
        best_pure_kicker=(str(worst_for_kicker.idxmin()), float(worst_for_kicker.min())),
    )
