"""Single-agent Gymnasium views of the penalty game, for Stable-Baselines3 and its kin.

``penaltyzoo/Keeper-v0``: the keeper against a fixed kicker (by spec, default the thesis's
``spread`` kicker); one step is one cycle.  ``penaltyzoo/Kicker-v0``: the kicker against a fixed
keeper (default ``oracle``); one step is one shot, played out to the end.  Both take every
env option (:class:`penaltyzoo.envs.options.EnvOptions`, as :class:`penaltyzoo.envs.aec.raw_env`
does) besides their opponent's spec.  Both play the AEC game through the
trial loop (:class:`penaltyzoo.play.loop.Trial`), stepped one call at a time from outside.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import KEEPER, KICKER, raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.loop import Step, Trial, play_keeper


class _View(gym.Env):
    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **env_kwargs: Any) -> None:
        self.game = raw_env(render_mode=render_mode, **env_kwargs)   # the options checked
        if self.game.options.kicker_may_wait:
            raise ValueError("the Gymnasium views play a kicker that shoots once, at once; a "
                             "kicker that may wait (kicker_may_wait=True) plays in the AEC or "
                             "Parallel env, or the trial loop (penaltyzoo.play.loop)")
        self.trial = Trial(self.game)
        self.render_mode = render_mode
        self.last_record: dict | None = None

    def render(self):
        return self.game.render()

    def close(self) -> None:
        self.game.close()

    def _opponent_seed(self, seed: int | None) -> int:
        return 0 if seed is None else derive_seed(int(seed), "opponent")

    @staticmethod
    def _result(step: Step) -> tuple[np.ndarray, float, bool, bool, dict]:
        return (step.next_observation, float(step.reward), step.terminated, step.truncated,
                dict(step.info))


class KeeperEnv(_View):
    """The keeper's view: observations, actions and rewards of ``keeper_0``."""

    def __init__(self, kicker: str = "spread", kicker_kwargs: Mapping[str, Any] | None = None,
                 render_mode: str | None = None, **env_kwargs: Any) -> None:
        super().__init__(render_mode, **env_kwargs)
        self.kicker_spec = (kicker, dict(kicker_kwargs or {}))
        self.kicker = build_agent(kicker, "kicker", self.game, 0, **self.kicker_spec[1])
        self.observation_space = self.game.observation_space(KEEPER)
        self.action_space = self.game.action_space(KEEPER)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.kicker = build_agent(self.kicker_spec[0], "kicker", self.game,
                                      self._opponent_seed(seed), **self.kicker_spec[1])
        shot_obs, info = self.trial.reset(seed)
        obs, info = self.trial.kick(self.kicker.act(shot_obs, info))
        return obs, dict(info)

    def step(self, action):
        step = self.trial.keeper_step(action)
        _obs, _action, reward, next_obs, terminated, truncated, info = step
        if terminated or truncated:
            self.last_record = self.trial.record
            self.kicker.end_trial(self.last_record)
        # _result(step), inline: this runs every cycle (the info copied, as the env reuses it)
        return next_obs, float(reward), terminated, truncated, dict(info)


class KickerEnv(_View):
    """The kicker's view: one shot per episode against a fixed keeper."""

    def __init__(self, keeper: str = "oracle", keeper_kwargs: Mapping[str, Any] | None = None,
                 render_mode: str | None = None, **env_kwargs: Any) -> None:
        super().__init__(render_mode, **env_kwargs)
        self.keeper_spec = (keeper, dict(keeper_kwargs or {}))
        self.keeper = build_agent(keeper, "keeper", self.game, 0, **self.keeper_spec[1])
        self.keeper.train(False)
        self.observation_space = self.game.observation_space(KICKER)
        self.action_space = self.game.action_space(KICKER)

    def reset(self, *, seed: int | None = None, options: dict | None = None):
        super().reset(seed=seed)
        if seed is not None:
            self.keeper = build_agent(self.keeper_spec[0], "keeper", self.game,
                                      self._opponent_seed(seed), **self.keeper_spec[1])
            self.keeper.train(False)
        obs, info = self.trial.reset(seed)
        return obs, dict(info)

    def step(self, action):
        if isinstance(self.action_space, gym.spaces.Box):
            action = np.asarray(action, dtype=np.float32)
        obs, info = self.trial.kick(action)
        play_keeper(self.trial, self.keeper, obs, info)
        self.last_record = self.trial.record
        self.keeper.end_trial(self.last_record)
        return self._result(self.trial.kicker_result())


def _register() -> None:
    # vector_entry_point: gym.make_vec(..., vectorization_mode="vector_entry_point") plays N
    # games on the batched engine (penaltyzoo.play.vector_views)
    for env_id, name in (("penaltyzoo/Keeper-v0", "Keeper"), ("penaltyzoo/Kicker-v0", "Kicker")):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=f"penaltyzoo.play.gym_views:{name}Env",
                         vector_entry_point=f"penaltyzoo.play.vector_views:{name}VectorEnv")


_register()
