"""Gymnasium 1.x vector envs of the single-agent views, on the batched engine:
``gym.make_vec("penaltyzoo/Keeper-v0", num_envs=N, vectorization_mode="vector_entry_point")``
(and ``Kicker-v0``) give :class:`KeeperVectorEnv` (:class:`KickerVectorEnv`): N games of the
single env (:mod:`penaltyzoo.play.gym_views`), the same options, spaces (batched), rewards and
infos (the info contract's keys as arrays of N, each with Gymnasium's ``_key`` mask), with
Gymnasium's next-step autoreset (``metadata["autoreset_mode"]``): the step after a game ends
resets it, returns its first observation, reward 0, and ignores its action.

Seeding is Gymnasium's: ``reset(seed=s)`` seeds game i with ``s + i``, and game i then plays
the trials a single env reset with ``seed=s + i`` plays (its opponent rebuilt from
``derive_seed(s + i, "opponent")``, as the single env's is), noise and all.

Opponents are found by name in the agent registry, one per game, as the single env builds its
own.  A kicker that offers ``shots(n)`` (the actions of its next ``n`` trials, as ``n`` calls
of ``act`` would give them: a scripted kicker whose shots depend on neither what it sees nor
how its trials end, such as ``spread``) is asked for shots in blocks, which keeps the default
kicker off the per-trial path; any other kicker acts on each game's first observation and
hears ``end_trial`` with its record, as in the single env.  ``record(i)`` is game i's latest
record.  ``Keeper-v0`` also takes ``autoreset_mode="same_step"``: an ended game is reset in the
step that ends it, its last observation and info in ``infos["final_obs"]`` and
``infos["final_info"]`` (Gymnasium's same-step convention).

**RLlib** (new API stack) builds its env runners' envs with ``gym.make_vec``, so the registered
id plays on the batched engine as it is (RLlib reads next-step autoresets)::

    config = (PPOConfig().environment("penaltyzoo/Keeper-v0", env_config={...})
              .env_runners(num_envs_per_env_runner=256,
                           gym_env_vectorize_mode=gym.VectorizeMode.VECTOR_ENTRY_POINT))

(``import penaltyzoo`` in the runners registers the id; documented, not tested here.)
**Stable-Baselines3**'s ``VecEnv`` resets a finished env in the same step and hands its last
observation over as ``info["terminal_observation"]``: :class:`penaltyzoo.play.sb3_vec.SB3VecEnv`
is that adapter, on this env made with ``autoreset_mode="same_step"`` (tested against the single
env in ``tests/test_sb3_vec.py``)::

    from penaltyzoo.play.sb3_vec import SB3VecEnv
    PPO("MlpPolicy", SB3VecEnv(num_envs=64, keeper_observation="kinematic")).learn(20_000)
"""

from __future__ import annotations

import itertools
from collections.abc import Mapping
from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.vector import AutoresetMode, VectorEnv
from gymnasium.vector.utils import batch_space

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.batch_actions import kicker_shots
from penaltyzoo.envs.batch_game import BatchedPenalty, seed_list
from penaltyzoo.envs.infos import INFO_KEYS, start_info
from penaltyzoo.play.agent import build_agent
from penaltyzoo.sim.batched import layout as L

_MASK_KEYS = tuple(f"_{key}" for key in INFO_KEYS)
_BLOCK = 64       # shots asked of a kicker at once
_AUTORESET_MODES = {key: mode for mode in (AutoresetMode.NEXT_STEP, AutoresetMode.SAME_STEP)
                    for key in (mode, mode.value, mode.name.lower())}


def _row(infos: Mapping[str, np.ndarray], i: int, state: Any) -> dict[str, Any]:
    """Game i's info as the single env's dict (its state a SimState)."""
    info = {k: v[i].item() for k, v in infos.items() if k != "state"}
    info["state"] = state
    return info


def _with_masks(infos: dict[str, np.ndarray], full: np.ndarray) -> dict[str, np.ndarray]:
    """Gymnasium's vector infos: each key's ``_key`` mask, every game having every key (one
    read-only array of True shared by the masks)."""
    infos.update(zip(_MASK_KEYS, itertools.repeat(full)))
    return infos


class _VectorView(VectorEnv):
    metadata = {"autoreset_mode": AutoresetMode.NEXT_STEP, "render_modes": []}

    def __init__(self, num_envs: int, role: str, opponent: str, opponent_kwargs: Mapping,
                 render_mode: str | None, env_kwargs: Mapping[str, Any]) -> None:
        if render_mode is not None:
            raise ValueError("the vector envs do not render; render a single env "
                             "(gym.make('penaltyzoo/Keeper-v0', render_mode=...))")
        self.games = BatchedPenalty(num_envs, **env_kwargs)
        self.num_envs, self.role = self.games.n, role
        self.opponent_role = "kicker" if role == "keeper" else "keeper"
        self.opponent_spec = (opponent, dict(opponent_kwargs or {}))
        self.opponents = [self._opponent(0) for _ in range(self.num_envs)]
        g = self.games
        if role == "keeper":
            self.single_observation_space = g.keeper_observation_space
            self.single_action_space = g.keeper_space
        else:
            self.single_observation_space = g.kicker_observation_space
            self.single_action_space = g.kicker_space
        self.observation_space = batch_space(self.single_observation_space, self.num_envs)
        self.action_space = batch_space(self.single_action_space, self.num_envs)
        self.render_mode = None
        self._autoreset = np.zeros(self.num_envs, np.bool_)
        self._full = np.ones(self.num_envs, np.bool_)
        self._full.flags.writeable = False

    def _opponent(self, seed: int) -> Any:
        agent = build_agent(self.opponent_spec[0], self.opponent_role, self.games.game, seed,
                            **self.opponent_spec[1])
        if self.opponent_role == "keeper":
            agent.train(False)
        return agent

    def _seed(self, seed: Any) -> None:
        """Gymnasium's vector seeding, and the opponents of seeded games rebuilt."""
        if isinstance(seed, (int, np.integer)):
            super().reset(seed=int(seed))
        for i, s in enumerate(seed_list(seed, self.num_envs)):
            if s is not None:
                self.opponents[i] = self._opponent(derive_seed(int(s), "opponent"))
        self.games.reset(seed)
        self._autoreset[:] = False

    def _infos(self) -> dict[str, np.ndarray]:
        return _with_masks(self.games.infos(self.role), self._full)

    def record(self, i: int) -> dict[str, Any]:
        """Game i's trial record (``last_record`` of the single env), once it has ended."""
        return self.games.record(i)


class KeeperVectorEnv(_VectorView):
    """N keepers against a fixed kicker (default ``spread``); one step is one cycle."""

    def __init__(self, num_envs: int = 1, kicker: str = "spread",
                 kicker_kwargs: Mapping[str, Any] | None = None, render_mode: str | None = None,
                 autoreset_mode: str | AutoresetMode = AutoresetMode.NEXT_STEP,
                 **env_kwargs: Any) -> None:
        super().__init__(num_envs, "keeper", kicker, kicker_kwargs, render_mode, env_kwargs)
        mode = _AUTORESET_MODES.get(autoreset_mode)
        if mode is None:
            raise ValueError(f"autoreset_mode must be 'next_step' or 'same_step' (or a "
                             f"gymnasium AutoresetMode of the two), got {autoreset_mode!r}")
        self.same_step = mode == AutoresetMode.SAME_STEP
        self.metadata = {**self.metadata, "autoreset_mode": mode}
        n = self.num_envs
        self._queue = np.zeros((2, n, _BLOCK))       # shots drawn ahead (angle, power), per game
        self._next = np.full(n, _BLOCK)              # the next one's index
        self._ahead = np.array([callable(getattr(k, "shots", None)) for k in self.opponents])
        self._all_ahead = bool(self._ahead.all())

    def reset(self, *, seed: Any = None, options: dict | None = None):
        self._seed(seed)
        for i, s in enumerate(seed_list(seed, self.num_envs)):
            if s is not None:
                self._next[i] = _BLOCK               # a rebuilt kicker: its shots anew
        every = np.ones(self.num_envs, np.bool_)
        self.games.strike(*self._shots(every), every)
        return self.games.keeper_observations(), self._infos()

    def step(self, actions: Any):
        if self.same_step:
            return self._step_same(actions)
        restart, g = self._autoreset, self.games
        if g.fused and self._all_ahead:            # one compiled call: see BatchedPenalty.play
            self._draw(np.flatnonzero(restart & (self._next >= _BLOCK)))
            reward, _, terminated, truncated = g.play(actions, restart, restart, self._queue,
                                                      self._next, 1)
            self._autoreset = terminated | truncated
            return g.keeper_observations(), reward, terminated, truncated, self._infos()
        reward, _, terminated, truncated = g.keeper_step(actions, ~restart)
        if restart.any():
            g.reset(None, restart)
            g.strike(*self._shots(restart), restart)
        obs = g.keeper_observations()
        ended = terminated | truncated
        for i in np.flatnonzero(ended & ~self._ahead):
            self.opponents[i].end_trial(g.record(i))
        self._autoreset = ended
        return obs, reward, terminated, truncated, self._infos()

    def _step_same(self, actions: Any):
        """Gymnasium's same-step autoreset: a game that ends is reset at once; its last
        observation and info are ``infos["final_obs"]`` and ``infos["final_info"]``."""
        g = self.games
        reward, _, terminated, truncated = g.keeper_step(actions)
        ended = terminated | truncated
        if not ended.any():
            return g.keeper_observations(), reward, terminated, truncated, self._infos()
        final_obs = np.empty(self.num_envs, object)
        last = g.keeper_observations()
        for i in np.flatnonzero(ended):
            final_obs[i] = last[i]
            if not self._ahead[i]:
                self.opponents[i].end_trial(g.record(i))
        final_info = g.infos(self.role)
        final_info.update({f"_{k}": ended for k in list(final_info)})
        g.reset(None, ended)
        g.strike(*self._shots(ended), ended)
        infos = self._infos()
        infos.update(final_obs=final_obs, _final_obs=ended, final_info=final_info,
                     _final_info=ended)
        return g.keeper_observations(), reward, terminated, truncated, infos

    def _draw(self, rows: np.ndarray) -> None:
        """A new block of shots for the games ``rows`` (kickers with ``shots``), checked."""
        g = self.games
        for i in rows:
            shots = self.opponents[i].shots(_BLOCK)
            self._queue[:, i] = kicker_shots(np.asarray(shots), g.kicker_space,
                                             g.game.kicker_action_table, _BLOCK)
            self._next[i] = 0

    def _shots(self, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The kickers' shots ``(angle_deg, power)`` for the games ``mask`` (0 elsewhere)."""
        rows = np.flatnonzero(mask)
        angle, power = np.zeros(self.num_envs), np.zeros(self.num_envs)
        ahead = rows[self._ahead[rows]]
        self._draw(ahead[self._next[ahead] >= _BLOCK])
        angle[ahead], power[ahead] = self._queue[:, ahead, self._next[ahead]]
        self._next[ahead] += 1
        others = rows[~self._ahead[rows]]
        if len(others):
            obs, states = self.games.kicker_observations(), self.games.sim
            actions = [self.opponents[i].act(obs[i], start_info(states.state(i)))
                       for i in others]
            angle[others], power[others] = kicker_shots(
                np.asarray(actions), self.games.kicker_space,
                self.games.game.kicker_action_table, len(others))
        return angle, power


class KickerVectorEnv(_VectorView):
    """N kickers against a fixed keeper (default ``oracle``); one step is one shot, played out
    to the end (every step ends a game: the next one resets it)."""

    def __init__(self, num_envs: int = 1, keeper: str = "oracle",
                 keeper_kwargs: Mapping[str, Any] | None = None, render_mode: str | None = None,
                 **env_kwargs: Any) -> None:
        super().__init__(num_envs, "kicker", keeper, keeper_kwargs, render_mode, env_kwargs)

    def reset(self, *, seed: Any = None, options: dict | None = None):
        self._seed(seed)
        return self.games.kicker_observations(), self._infos()

    def step(self, actions: Any):
        restart, g = self._autoreset.copy(), self.games
        play = ~restart
        if isinstance(self.single_action_space, spaces.Box):
            actions = np.asarray(actions, np.float32)
        if play.any():
            g.kick(actions, play)
            self._play_keepers(play)
        if restart.any():
            g.reset(None, restart)
        done, truncated = g.sim.done & play, (g.sim.Z[L.TRUNCATED] != 0) & play
        reward = np.where(play, g.kicker_return, 0.0)
        self._autoreset = play
        return g.kicker_observations(), reward, done & ~truncated, truncated, self._infos()

    def _play_keepers(self, mask: np.ndarray) -> None:
        """The keepers of the games ``mask`` act every cycle until their games end."""
        g = self.games
        obs, live = g.keeper_observations(), mask & ~g.sim.done
        filler = np.zeros((self.num_envs,) + g.keeper_space.shape, g.keeper_space.dtype)
        while live.any():
            infos, actions = g.infos("keeper"), filler.copy()
            for i in np.flatnonzero(live):
                actions[i] = self.opponents[i].act(obs[i], _row(infos, i, g.sim.state(i)))
            g.keeper_step(actions, live)
            obs = g.keeper_observations()
            live &= ~g.sim.done
        for i in np.flatnonzero(mask):
            self.opponents[i].end_trial(g.record(i))
