"""Playing trials: any keeper against any kicker through the AEC env, one record per trial.

A :class:`Match` plays each trial through the trial loop (:func:`penaltyzoo.play.loop.
play_trial`): the kicker shoots once (or, when it may wait, acts every cycle until it shoots),
the keeper acts until the end, each learning from what a PettingZoo ``agent_iter`` loop would
give it.  Hooks given to a match watch every trial it plays.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any

from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.play.agent import Agent
from penaltyzoo.play.loop import Trial, TrialHook, play_trial
from penaltyzoo.play.records import SCHEMA_VERSION

__all__ = ["Match", "full_record", "trial_seed"]


class Match:
    """A keeper and a kicker in one environment (``hooks``: :class:`TrialHook` s that watch
    every trial)."""

    def __init__(self, env: raw_env, keeper: Agent, kicker: Agent,
                 hooks: Sequence[TrialHook] = ()) -> None:
        self.env = env.unwrapped
        self.keeper = keeper
        self.kicker = kicker
        self.trial = Trial(self.env, hooks)

    def play(self, seed: int, learn: bool = True, learn_kicker: bool | None = None
             ) -> dict[str, Any]:
        """One trial; returns the env's trial record (outcome, shot, keeper's reward...)."""
        return play_trial(self.trial, self.keeper, self.kicker, seed, learn, learn_kicker)


def full_record(record: Mapping[str, Any], *, run: str, phase: str, trial: int, seed: int,
                keeper: str, kicker: str) -> dict[str, Any]:
    """The env's trial record with the run's fields (records.RUN_FIELDS) in front."""
    return {"schema_version": SCHEMA_VERSION, "run": run, "phase": phase, "trial": trial,
            "seed": seed, "keeper": keeper, "kicker": kicker, **record}
