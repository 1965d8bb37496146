"""The trial loop: the one place that plays "the kicker shoots once, then the keeper acts every
cycle until the referee ends the trial", or, with a kicker that may wait (``kicker_may_wait``),
"the kicker acts each cycle until it shoots, the keeper every cycle until the end".

:class:`Trial` plays a trial one call at a time, so that something driven from outside (the
Gymnasium views) can step it::

    trial = Trial(env, hooks=[...])
    shot_obs, info = trial.reset(seed)            # the kicker's observation
    obs, info = trial.kick(shot)                  # the keeper's first observation
    step = trial.keeper_step(action)              # a Step; repeat until step.done
    trial.record, trial.kicker_result()           # the env's record; the kicker's Step

A kicker that may wait takes its turns through the same calls: its ``kick(action)`` may be the
wait, and then, after a keeper step, ``trial.kicker_to_act`` is True and
``trial.kicker_observation()`` gives what it sees for its next ``kick``; it must shoot by cycle
``run_up_cycles`` (its mask says so).

:func:`play_trial` drives a trial with two agents (what :class:`~penaltyzoo.play.match.Match`
runs), :func:`play_keeper` the keeper's part alone.  They call the agents as the protocol of
:mod:`penaltyzoo.play.agent` says: a learner gets ``learn(obs, action, reward, next_obs,
terminated, truncated)`` after each of its actions, the same values a PettingZoo ``agent_iter``
loop would give it, without the iterator's overhead.

Hooks watch a trial without changing it (Tianshou's collector with step hooks is the model): a
:class:`TrialHook` hears of the kick, of every keeper step and of the end, whoever drives the
trial, after the env has moved and before any agent learns from it.  A frame recorder
(:class:`penaltyzoo.play.frames.FrameRecorder`) is one.  ``on_kick`` is the kicker's shot: a
kicker that waits has it after the keeper's steps of the cycles it waited.
"""

from __future__ import annotations

from collections.abc import Mapping, Sequence
from typing import Any, NamedTuple

import numpy as np
from pettingzoo import AECEnv

from penaltyzoo.envs.aec import KEEPER, KICKER, raw_env
from penaltyzoo.play.agent import Agent

__all__ = ["Step", "Trial", "TrialHook", "play_keeper", "play_trial", "play_watched"]


class Step(NamedTuple):
    """One transition of a role, in the order of its ``learn`` arguments, and the env's info
    after it (:mod:`penaltyzoo.envs.infos`; the record itself is the trial's ``record``)."""

    observation: np.ndarray
    action: Any
    reward: float
    next_observation: np.ndarray
    terminated: bool
    truncated: bool
    info: Mapping[str, Any]

    @property
    def done(self) -> bool:
        return self.terminated or self.truncated


class TrialHook:
    """Something that watches trials: subclass it and override what you need (each call does
    nothing by default).  Hooks are called in the order given, on the trial's own calls."""

    def on_kick(self, trial: Trial) -> None:
        """The kicker has shot (the ball moves after the run-up); the keeper acts next."""

    def on_step(self, trial: Trial, step: Step) -> None:
        """The keeper acted and the env moved one cycle."""

    def on_end(self, trial: Trial, record: Mapping[str, Any]) -> None:
        """The referee ended the trial (after the last step's ``on_step``)."""


_new_tuple = tuple.__new__
_HOOK_METHODS = ("on_kick", "on_step", "on_end")
# what each stage of a trial waits for, for the error of a call out of order
_NEXT = {"new": "reset(seed)", "kick": "kick(action)", "keeper": "keeper_step(action)",
         "over": "reset(seed) (the trial is over)"}


class Trial:
    """One penalty at a time in a penaltyzoo AEC env (``raw_env`` or ``penaltyzoo.env()``),
    played through the calls of the module's example; ``reset`` starts the next.  A call out of
    that order is a ``RuntimeError`` naming the call that comes next."""

    def __init__(self, env: AECEnv, hooks: Sequence[TrialHook] = ()) -> None:
        if not (isinstance(env, AECEnv) and isinstance(env.unwrapped, raw_env)):
            raise TypeError(f"a trial is played in a penaltyzoo env (penaltyzoo.env() or "
                            f"raw_env), got {type(env).__qualname__}")
        for hook in hooks:
            missing = [m for m in _HOOK_METHODS if not callable(getattr(hook, m, None))]
            if missing:
                raise TypeError(f"trial hook {hook!r} has no {', '.join(missing)}; subclass "
                                "penaltyzoo.play.loop.TrialHook")
        self.env: raw_env = env.unwrapped
        self.waiting = self.env.kicker_may_wait          # the kicker acts until it shoots
        self.hooks = tuple(hooks)
        self.record: dict[str, Any] | None = None
        self._stage = "new"
        self._shot_obs: np.ndarray | None = None
        self._shot: Any = None
        self._obs: np.ndarray | None = None

    @property
    def done(self) -> bool:
        """The referee has ended the trial (``record`` is its record)."""
        return self._stage == "over"

    @property
    def kicker_to_act(self) -> bool:
        """The kicker acts next (``kick``): after ``reset``, and after a keeper step while a
        kicker that may wait has not shot."""
        return self._stage == "kick"

    def kicker_observation(self) -> tuple[np.ndarray, Mapping[str, Any]]:
        """What the kicker sees for its next ``kick``: its observation and info (its
        ``action_mask`` among them when it may wait)."""
        self._expect("kick", "kicker_observation")
        return self._shot_obs, self.env.infos[KICKER]

    def reset(self, seed: int | None = None) -> tuple[np.ndarray, Mapping[str, Any]]:
        """A new trial (``seed`` as for the env's ``reset``): the kicker's observation and info."""
        env = self.env
        env.reset(seed=seed)
        self.record, self._shot, self._stage = None, None, "kick"
        self._shot_obs = env.observe(KICKER)
        return self._shot_obs, env.infos[KICKER]

    def kick(self, action: Any) -> tuple[np.ndarray, Mapping[str, Any]]:
        """The kicker's shot (or, when it may wait, its wait): the keeper's observation and info
        for its next step."""
        self._expect("kick", "kick")
        env = self.env
        env.step(action)                   # a bad shot raises here and leaves the trial as it was
        self._shot, self._stage = action, "keeper"
        self._obs = env.observe(KEEPER)
        if env.shot_taken:
            for hook in self.hooks:
                hook.on_kick(self)
        return self._obs, env.infos[KEEPER]

    def keeper_step(self, action: Any) -> Step:
        """One keeper action, one simulator cycle: the keeper's :class:`Step`."""
        if self._stage != "keeper":
            self._expect("keeper", "keeper_step")
        env = self.env
        env.step(action)
        next_obs = env.observe(KEEPER)
        terminated, truncated = env.terminations[KEEPER], env.truncations[KEEPER]
        # Step(...) without its Python-level __new__: this runs every cycle of training
        step = _new_tuple(Step, (self._obs, action, env.rewards[KEEPER], next_obs, terminated,
                                 truncated, env.infos[KEEPER]))
        self._obs = next_obs
        if self.hooks:
            for hook in self.hooks:
                hook.on_step(self, step)
        if terminated or truncated:
            self._stage = "over"
            self.record = env.last_record
            for hook in self.hooks:
                hook.on_end(self, self.record)
        elif self.waiting and env.agent_selection == KICKER:     # it waited: its turn again
            self._stage, self._shot_obs = "kick", env.observe(KICKER)
        return step

    def kicker_result(self) -> Step:
        """The kicker's last transition, once the trial is over: the observation it shot from, its
        shot, its reward for the outcome (the record's ``kicker_reward``), its last observation."""
        self._expect("over", "kicker_result")
        env = self.env
        return Step(self._shot_obs, self._shot, self.record["kicker_reward"], env.observe(KICKER),
                    env.terminations[KICKER], env.truncations[KICKER], env.infos[KICKER])

    def _expect(self, stage: str, call: str) -> None:
        if self._stage != stage:
            raise RuntimeError(f"{call}() out of order: the trial waits for {_NEXT[self._stage]}")


def play_keeper(trial: Trial, keeper: Agent, observation: np.ndarray, info: Mapping[str, Any],
                learn: bool = False) -> Step:
    """The keeper acts on ``observation`` and ``info`` (those the kick returned), then on what
    each step returns, until the referee ends the trial (a kicker that shoots once; one that may
    wait plays through :func:`play_watched`); learning after each action if
    ``learn``.  Returns the last step."""
    while True:
        step = trial.keeper_step(keeper.act(observation, info))
        # unpacked once (the hot path of training): the next action is chosen on the step's
        # next observation and info
        before, action, reward, observation, terminated, truncated, info = step
        if learn:
            keeper.learn(before, action, reward, observation, terminated, truncated)
        if terminated or truncated:
            return step


def play_watched(trial: Trial, keeper: Agent, kicker: Agent, observation: np.ndarray,
                 info: Mapping[str, Any], learn: bool, learn_kicker: bool) -> None:
    """A kicker that may wait, from its first ``observation`` and ``info`` (those the reset
    returned), acting on each of its turns until it shoots, the keeper every cycle until the
    end.  Each wait is learnt from (reward 0, not terminal) when the kicker sees the next
    cycle, if ``learn_kicker``; the shot is left to :meth:`Trial.kicker_result`."""
    kicker_obs, action = observation, kicker.act(observation, info)
    observation, info = trial.kick(action)
    while True:
        step = trial.keeper_step(keeper.act(observation, info))
        before, act, reward, observation, terminated, truncated, info = step
        if learn:
            keeper.learn(before, act, reward, observation, terminated, truncated)
        if terminated or truncated:
            return
        if trial.kicker_to_act:
            seen, kicker_info = trial.kicker_observation()
            if learn_kicker:
                kicker.learn(kicker_obs, action, trial.env.rewards[KICKER], seen, False, False)
            kicker_obs, action = seen, kicker.act(seen, kicker_info)
            observation, info = trial.kick(action)


def play_trial(trial: Trial, keeper: Agent, kicker: Agent, seed: int | None,
               learn: bool = True, learn_kicker: bool | None = None) -> dict[str, Any]:
    """One trial between two agents; returns the env's trial record.  The keeper learns after
    each of its actions if ``learn``, the kicker once the outcome of each of its actions is known
    if ``learn_kicker`` (default: as ``learn``); then both hear ``end_trial(record)``, keeper
    first.  A kicker that may wait acts every cycle until it shoots (:func:`play_watched`)."""
    learn_kicker = learn if learn_kicker is None else learn_kicker
    shot_obs, info = trial.reset(seed)
    if trial.waiting:
        play_watched(trial, keeper, kicker, shot_obs, info, learn, learn_kicker)
    else:
        observation, info = trial.kick(kicker.act(shot_obs, info))
        play_keeper(trial, keeper, observation, info, learn)
    record = trial.record
    if learn_kicker:
        obs, shot, reward, next_obs, terminated, truncated, _ = trial.kicker_result()
        kicker.learn(obs, shot, reward, next_obs, terminated, truncated)
    keeper.end_trial(record)
    kicker.end_trial(record)
    return record
