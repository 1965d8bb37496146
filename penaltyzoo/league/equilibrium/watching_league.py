"""The watching kicker's exact best reply to any keeper a league names (an ``AgentPayload``):
the backward induction of :mod:`.watching_kicker` over the keeper's run-ups sampled from it.

A keeper cannot see a kicker that waits (the ball is at rest either way), so its run-up is
the same whenever the kicker shoots: ``trials`` trials against a kicker that shoots at the last
cycle sample the mixture of its blind 6-cycle sequences.  The backward induction answers that
mixture, each sequence then the oracle's reaction (the physical limit of a keeper's reaction;
a learnt keeper reacts worse, so the policy found is, if anything, cautious).  The policy is
then measured where it counts: on ``fresh`` trials in the single env against the keeper itself,
the kicker seeing the keeper's actions as they are taken (:class:`PrefixKicker`), beside the
best blind timed shot measured the same way.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import numpy as np

from penaltyzoo.analysis.stats import wilson_interval
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.league.equilibrium.exact_watching import KickerRule, WatchingGame
from penaltyzoo.league.equilibrium.watching_kicker import watching_kicker_response
from penaltyzoo.league.equilibrium.watching_kickers import TimedShot, prefix_code
from penaltyzoo.league.workers.tasks import AgentPayload
from penaltyzoo.play.agent import BaseAgent, build_agent
from penaltyzoo.play.loop import Step, Trial, TrialHook, play_trial


class RunUpRecorder(TrialHook):
    """The keeper's actions in each trial's first ``blind`` cycles."""

    def __init__(self, blind: int) -> None:
        self.blind, self.current, self.sequences = blind, [], []

    def on_step(self, trial: Trial, step: Step) -> None:
        if len(self.current) < self.blind:
            self.current.append(int(step.action))

    def on_end(self, trial: Trial, record: Mapping[str, Any]) -> None:
        self.sequences.append(tuple(self.current))
        self.current = []


class PrefixKicker(BaseAgent):
    """A batched kicker rule played in the single env: it sees the keeper's actions so far
    (from ``recorder``) as the rule's prefix code, and the env's state as its columns."""

    role = "kicker"
    name = "prefix-kicker"

    def __init__(self, rule: KickerRule, recorder: RunUpRecorder, n_actions: int) -> None:
        super().__init__()
        self.rule, self.recorder, self.n_actions = rule, recorder, n_actions

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        state = np.asarray(tuple(info["state"]), np.float64)[:, None]
        code = prefix_code(self.recorder.current, self.n_actions)
        return int(self.rule(state, int(info["cycle"]), np.array([code]))[0])


def _keeper(env: raw_env, keeper: AgentPayload, seed: int) -> Any:
    return build_agent(keeper.spec, "keeper", env, seed=seed, **dict(keeper.args))


def play_against(env_kwargs: Mapping[str, Any], keeper: AgentPayload, rule: KickerRule,
                 trials: int, seed: int) -> tuple[int, list[tuple[int, ...]]]:
    """Goals of ``rule`` against ``keeper`` in ``trials`` single-env trials, and the keeper's
    run-ups."""
    env = raw_env(**dict(env_kwargs))
    recorder = RunUpRecorder(int(env.run_up_cycles) + 1)
    agent = _keeper(env, keeper, seed)
    kicker = PrefixKicker(rule, recorder, len(env.keeper_action_table))
    trial = Trial(env, hooks=[recorder])
    seeds = np.random.SeedSequence(seed).generate_state(int(trials))
    goals = sum(play_trial(trial, agent, kicker, int(s), learn=False)["outcome"] == "goal"
                for s in seeds)
    env.close()
    return int(goals), recorder.sequences


def exact_kicker_record(env_kwargs: Mapping[str, Any], keeper: AgentPayload, fresh: int,
                        seed: int = 0, cell_trials: int = 300) -> dict[str, Any]:
    """The watching kicker's exact reply to ``keeper`` as league-eval saves it: the fresh
    ``[trials, saves]`` of the backward induction's policy and of the best blind timed shot
    against the keeper itself, the figures they were chosen on, and the run-ups answered."""
    game = WatchingGame(env_kwargs)
    last = TimedShot(0, game.run_up, game.wait)
    _, runs = play_against(env_kwargs, keeper, last, fresh, seed)
    seqs, counts = np.unique(np.asarray(runs, np.int64), axis=0, return_counts=True)
    r = watching_kicker_response(game, seqs, counts, cell_trials, fresh, seed)
    tree_goals, _ = play_against(env_kwargs, keeper, r.policy, fresh, seed + 1)
    shot, cycle = r.timed
    blind_goals, _ = play_against(env_kwargs, keeper, game.timed(shot, cycle), fresh, seed + 2)
    a = game.kicker_actions[shot]
    return {"label": "exact[backward induction over the keeper's run-up]",
            "counts": [fresh, fresh - tree_goals], "chosen_on": r.tree.chosen_on,
            "against_oracle_reaction": [r.tree.trials, r.tree.trials - r.tree.goals],
            "blind": {"label": f"timed[{a.angle:+.1f},{a.power:g}@{cycle}]",
                      "counts": [fresh, fresh - blind_goals], "chosen_on": r.blind.chosen_on},
            "run_ups": [[int(v) for v in s] for s in seqs], "run_up_counts":
                [int(c) for c in counts]}


def goal_interval(record: Mapping[str, Any]) -> tuple[float, float, float]:
    """A record's fresh goal rate and its Wilson interval."""
    trials, saves = record["counts"]
    lo, hi = wilson_interval(trials - saves, trials)
    return (trials - saves) / trials, float(lo), float(hi)
