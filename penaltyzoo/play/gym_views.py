"""Single-agent Gymnasium views of the penalty game, for Stable-Baselines3 and its kin.

``penaltyzoo/Keeper-v0``: the keeper against a fixed kicker (by spec, default the thesis's
``spread`` kicker); one step is one cycle.  ``penaltyzoo/Kicker-v0``: the kicker against a fixed
keeper (default ``oracle``); one step is one shot, played out to the end.  Both take every
keyword argument of :class:`penaltyzoo.envs.aec.raw_env`.
"""

from __future__ import annotations

from collections.abc import Mapping
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.aec import KEEPER, KICKER, raw_env
from penaltyzoo.play.agent import build_agent


class _View(gym.Env):
    metadata = {"render_modes": ["rgb_array", "human"], "render_fps": 10}

    def __init__(self, render_mode: str | None = None, **env_kwargs: Any) -> None:
        self.game = raw_env(render_mode=render_mode, **env_kwargs)
        self.render_mode = render_mode
        self.last_record: dict | None = None

    def render(self):
        return self.game.render()

    def close(self) -> None:
        self.game.close()

    def _opponent_seed(self, seed: int | None) -> int:
        return 0 if seed is None else derive_seed(int(seed), "opponent")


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
        g = self.game
        g.reset(seed=seed)
        g.step(self.kicker.act(g.observe(KICKER), g.infos[KICKER]))
        return g.observe(KEEPER), dict(g.infos[KEEPER])

    def step(self, action):
        g = self.game
        g.step(action)
        terminated, truncated = g.terminations[KEEPER], g.truncations[KEEPER]
        info = dict(g.infos[KEEPER])
        if terminated or truncated:
            self.last_record = info["record"]
            self.kicker.end_trial(self.last_record)
        return g.observe(KEEPER), float(g.rewards[KEEPER]), terminated, truncated, info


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
        self.game.reset(seed=seed)
        return self.game.observe(KICKER), dict(self.game.infos[KICKER])

    def step(self, action):
        g = self.game
        if isinstance(self.action_space, gym.spaces.Box):
            action = np.asarray(action, dtype=np.float32)
        g.step(action)
        while not (g.terminations[KEEPER] or g.truncations[KEEPER]):
            g.step(self.keeper.act(g.observe(KEEPER), g.infos[KEEPER]))
        self.last_record = g.infos[KICKER]["record"]
        self.keeper.end_trial(self.last_record)
        return (g.observe(KICKER), float(g._cumulative_rewards[KICKER]),
                g.terminations[KICKER], g.truncations[KICKER], dict(g.infos[KICKER]))


def _register() -> None:
    for env_id, entry in (("penaltyzoo/Keeper-v0", "penaltyzoo.play.gym_views:KeeperEnv"),
                          ("penaltyzoo/Kicker-v0", "penaltyzoo.play.gym_views:KickerEnv")):
        if env_id not in gym.registry:
            gym.register(id=env_id, entry_point=entry)


_register()
