"""Playing trials: any keeper against any kicker through the AEC env, one record per trial.

The loop is the AEC loop written out for the two known agents (the kicker shoots once, the keeper
acts until the end), so a learner sees exactly the ``(obs, action, reward, next_obs, terminated,
truncated)`` a PettingZoo ``agent_iter`` loop would give it, without the iterator's overhead.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.aec import KEEPER, KICKER, raw_env
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.records import SCHEMA_VERSION

__all__ = ["Match", "full_record", "trial_seed"]


class Match:
    """A keeper and a kicker in one environment."""

    def __init__(self, env: raw_env, keeper: Agent, kicker: Agent) -> None:
        self.env = env.unwrapped
        self.keeper = keeper
        self.kicker = kicker

    def play(self, seed: int, learn: bool = True, learn_kicker: bool | None = None
             ) -> dict[str, Any]:
        """One trial; returns the env's trial record (outcome, shot, keeper's reward...)."""
        env, keeper, kicker = self.env, self.keeper, self.kicker
        learn_kicker = learn if learn_kicker is None else learn_kicker
        env.reset(seed=seed)
        kick_obs = env.observe(KICKER)
        kick = kicker.act(kick_obs, env.infos[KICKER])
        env.step(kick)
        obs, info = env.observe(KEEPER), env.infos[KEEPER]
        terminations, truncations, rewards = env.terminations, env.truncations, env.rewards
        while True:
            action = keeper.act(obs, info)
            env.step(action)
            next_obs = env.observe(KEEPER)
            terminated, truncated = terminations[KEEPER], truncations[KEEPER]
            if learn:
                keeper.learn(obs, action, rewards[KEEPER], next_obs, terminated, truncated)
            if terminated or truncated:
                break
            obs, info = next_obs, env.infos[KEEPER]
        record = env.infos[KEEPER]["record"]
        if learn_kicker:
            kicker.learn(kick_obs, kick, record["kicker_reward"], env.observe(KICKER),
                         terminations[KICKER], truncations[KICKER])
        keeper.end_trial(record)
        kicker.end_trial(record)
        return record


def full_record(record: Mapping[str, Any], *, run: str, phase: str, trial: int, seed: int,
                keeper: str, kicker: str) -> dict[str, Any]:
    """The env's trial record with the run's fields (records.RUN_FIELDS) in front."""
    return {"schema_version": SCHEMA_VERSION, "run": run, "phase": phase, "trial": trial,
            "seed": seed, "keeper": keeper, "kicker": kicker, **record}
