"""The penalty game as a PettingZoo Parallel env: both agents act every cycle.

``penaltyzoo.parallel_env(**kwargs)`` (also ``pettingzoo.make("parallel",
"penaltyzoo/Penalty-v0")`` once penaltyzoo is imported) takes every keyword of
:class:`penaltyzoo.envs.aec.raw_env` and plays the same game through the AEC env's two halves
of a step (``kicker_step``, ``cycle_step``): the same physics, rewards, records and, with the same
seed and actions, the same trials.  One ``step`` is one 100 ms cycle.

* ``keeper_0`` acts every cycle, as in the AEC env: an index of its table, or with
  ``keeper_actions="continuous"`` a ``Box`` dash ``[power, direction_deg]``, which has no mask
  (so ``homogeneous`` and ``action_mask="observation"`` need a table).
* ``kicker_0`` acts every cycle too.  By default it shoots at the first step (struck at cycle
  ``run_up_cycles``, unseen by the keeper until the ball moves); with ``kicker_may_wait=True``
  it may take the **wait** each cycle, watching the run-up, and must shoot by cycle
  ``run_up_cycles``.  Once it has shot its only valid action is the wait, its **no-op**.  With
  ``kicker_actions="aim"`` the wait is the last index of its ``Discrete`` space (``n_shots``,
  :data:`penaltyzoo.envs.timing.WAIT`); with the ``Box`` kicker every action after the first
  step is ignored (a Box has no mask).
* Both agents end on the same step (terminated, or truncated at ``max_cycles``), after which
  ``agents`` is empty.

Options of this env only (:class:`penaltyzoo.envs.options.ParallelOptions`; a ``step`` whose
actions name an agent that is not in ``env.agents``, or miss one, is refused naming them):

``homogeneous`` (False): one observation space and one ``Discrete`` action space for both agents
(:mod:`penaltyzoo.envs.homogeneous`), for Tianshou's ``PettingZooEnv``, SuperSuit's vector envs
and one policy shared by both roles.  Needs ``kicker_actions="aim"`` (the default under it).

``action_mask`` ("observation" when homogeneous, else "info"): where an agent's int8 mask of
valid actions goes, PettingZoo's convention: ``"observation"`` makes each observation
``{"observation": ..., "action_mask": ...}``; ``"info"`` puts it in ``info["action_mask"]``
(Discrete agents only); ``"none"`` leaves it out.  Never both (TorchRL's wrapper fails on that).

``masked_actions`` ("noop"): what a masked action does.  ``"noop"`` (for learners that ignore
masks: SB3, RLlib's default PPO): the keeper's padding index is no dash
(:data:`penaltyzoo.envs.actions.STAY`); a kicker that must shoot shoots a shot drawn uniformly
from the env's own seeded generator; a kicker that has shot does nothing.  ``"raise"``: a
ValueError naming the valid indices.

Infos follow :mod:`penaltyzoo.envs.infos` (the same numeric keys every step, for both agents);
the trial's full record is ``env.last_record`` once it ends.  ``penaltyzoo.aec_env(**kwargs)``
is this env as an every-cycle AEC env (``parallel_to_aec``: kicker then keeper each cycle).
"""

from __future__ import annotations

import functools
from typing import Any

import numpy as np
from gymnasium import spaces
from pettingzoo import ParallelEnv
from pettingzoo.utils.conversions import parallel_to_aec

from penaltyzoo.core.seeds import derive_seed
from penaltyzoo.envs.actions import STAY, Action
from penaltyzoo.envs.aec import KEEPER, KICKER, raw_env
from penaltyzoo.envs.homogeneous import HomogeneousSpaces
from penaltyzoo.envs.inputs import discrete_index
from penaltyzoo.envs.manual import MANUAL
from penaltyzoo.envs.options import RENDER_MODES, EnvOptions, ParallelOptions, keyword_signature
from penaltyzoo.envs.timing import kicker_mask

_ROLE = {KICKER: "kicker", KEEPER: "keeper"}


class PenaltyParallelEnv(ParallelEnv):
    # the env's manual; this module's docstring has the Parallel API's details
    __doc__ = MANUAL

    metadata = {
        "name": "penaltyzoo/Penalty-v0",
        "render_modes": list(RENDER_MODES),
        "render_fps": 10,
        "is_parallelizable": True,
    }

    def __init__(self, **kwargs: Any) -> None:
        unknown = EnvOptions.unknown(ParallelOptions.unknown(kwargs))
        if unknown:
            raise TypeError(f"unknown Parallel env option(s) {unknown}; valid: "
                            f"{', '.join(ParallelOptions.names() + EnvOptions.names())}")
        own = {k: kwargs.pop(k) for k in ParallelOptions.names() if k in kwargs}
        self.options = ParallelOptions.from_kwargs(own)
        self.game = raw_env(**self.options.env_kwargs(kwargs))
        self.render_mode = self.game.render_mode
        self.homogeneous = self.options.homogeneous
        self.action_mask = self.options.action_mask
        self.masked_actions = self.options.masked_actions
        self.possible_agents = [KICKER, KEEPER]
        self.agents: list[str] = []
        self._set_spaces()
        self._noop_rng = np.random.default_rng()

    __init__.__signature__ = keyword_signature(ParallelOptions, EnvOptions)  # type: ignore

    # ------------------------------------------------------------------ spaces
    def _set_spaces(self) -> None:
        g = self.game
        self.kicker_discrete = g.kicker_mode == "aim"
        # the kicker's shots, then the wait (its no-op); a kicker that may wait has it already
        self.n_shots = (len(g.kicker_action_table) - int(g.kicker_may_wait)
                        if self.kicker_discrete else 0)
        self.wait_index = self.n_shots
        n_kicker = self.n_shots + 1 if self.kicker_discrete else 0
        # a continuous keeper (a Box, like the Box kicker) has no index and no mask
        self.keeper_discrete = isinstance(g.action_space(KEEPER), spaces.Discrete)
        self.n_keeper = int(g.action_space(KEEPER).n) if self.keeper_discrete else 0
        self._check_discrete()
        obs = {a: g.observation_space(a) for a in self.possible_agents}
        if self.homogeneous:
            self.shared = HomogeneousSpaces(obs[KICKER], obs[KEEPER], n_kicker, self.n_keeper)
            obs = dict.fromkeys(self.possible_agents, self.shared.observation)
            acts = dict.fromkeys(self.possible_agents, self.shared.action)
            self._n = dict.fromkeys(self.possible_agents, self.shared.n_actions)
        else:
            acts = {KICKER: spaces.Discrete(n_kicker) if self.kicker_discrete
                    else g.action_space(KICKER), KEEPER: g.action_space(KEEPER)}
            self._n = {KICKER: n_kicker, KEEPER: self.n_keeper}
        if self.action_mask == "observation":
            obs = {a: spaces.Dict({"observation": s, "action_mask": spaces.Box(
                0, 1, (self._n[a],), np.int8)}) for a, s in obs.items()}
        self.observation_spaces, self.action_spaces = obs, acts

    def _check_discrete(self) -> None:
        """What needs Discrete agents: the homogeneous spaces, masks in the observations."""
        keeper = self.game.options.keeper_actions
        if self.homogeneous and not self.keeper_discrete:
            raise ValueError("homogeneous=True needs a Discrete keeper (one Discrete action "
                             f"space for both agents); keeper_actions {keeper!r} is a Box")
        if self.action_mask != "observation":
            return
        if not self.kicker_discrete:
            raise ValueError("action_mask='observation' needs a Discrete kicker "
                             "(kicker_actions='aim'): the Box kicker has no mask")
        if not self.keeper_discrete:
            raise ValueError("action_mask='observation' needs a Discrete keeper: keeper_actions "
                             f"{keeper!r} is a Box, which has no mask; use 'info' or 'none'")

    # PettingZoo asks for the same space object on every call: these read fixed dicts
    def observation_space(self, agent: str) -> spaces.Space:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self.action_spaces[agent]

    @property
    def last_record(self) -> dict[str, Any] | None:
        """The record of the most recent trial that ended (strings and NaNs as records keep
        them), None before the first."""
        return self.game.last_record

    # ------------------------------------------------------------------ masks
    def _kicker_must_shoot(self) -> bool:
        g = self.game
        return not g.shot_taken and not g.kicker_may_wait_now()

    def mask(self, agent: str) -> np.ndarray | None:
        """``agent``'s int8 mask of valid actions now (None for a Box agent)."""
        n = self._n[agent]
        if agent == KEEPER:
            if not self.keeper_discrete:
                return None
            out = np.zeros(n, np.int8)
            out[:self.n_keeper] = 1
            return out
        if not self.kicker_discrete:
            return None
        g = self.game
        return kicker_mask(n, self.n_shots, g.shot_taken, g.kicker_may_wait_now())

    # ------------------------------------------------------------------ observations, infos
    def _observe(self, agent: str) -> Any:
        obs = self.game.observe(agent)
        if self.homogeneous:
            obs = self.shared.pad(_ROLE[agent], obs)
        if self.action_mask == "observation":
            return {"observation": obs, "action_mask": self.mask(agent)}
        return obs

    def _infos(self) -> dict[str, dict[str, Any]]:
        # the keeper's info is the AEC env's live one; both agents see the same numbers
        base = dict(self.game.infos[KEEPER])
        base.pop("action_mask", None)
        infos = {a: dict(base) for a in self.possible_agents}
        if self.action_mask == "info":
            for a in self.possible_agents:
                m = self.mask(a)
                if m is not None:
                    infos[a]["action_mask"] = m
        return infos

    # ------------------------------------------------------------------ the API
    def reset(self, seed: int | None = None, options: dict | None = None
              ) -> tuple[dict[str, Any], dict[str, dict[str, Any]]]:
        self.game.reset(seed=seed, options=options)
        if seed is not None:         # the no-op draws have their own stream, seeded with the env
            self._noop_rng = np.random.default_rng(derive_seed(int(seed), "masked actions"))
        self.agents = self.possible_agents[:]
        return {a: self._observe(a) for a in self.agents}, self._infos()

    def step(self, actions: dict[str, Any]) -> tuple[dict, dict, dict, dict, dict]:
        if not self.agents:
            raise RuntimeError("step() after the trial ended: call reset() first")
        missing = [a for a in self.agents if a not in actions]
        unknown = [a for a in actions if a not in self.agents]
        if missing or unknown:
            wrong = (f"missing {missing}" if missing else "") + ("; " if missing and unknown
                                                                else "")
            wrong += f"no live agent is called {unknown}" if unknown else ""
            raise ValueError(f"step() needs one action for each agent in env.agents "
                             f"{self.agents} and no other; {wrong}")
        g = self.game
        kick = self._kicker_action(actions[KICKER])
        keep = self._keeper_action(actions[KEEPER])
        if kick is not None:
            g.kicker_step(kick)
        g.cycle_step(keep)
        rewards = {a: float(g.rewards[a]) for a in self.agents}
        terms = {a: bool(g.terminations[a]) for a in self.agents}
        truncs = {a: bool(g.truncations[a]) for a in self.agents}
        obs = {a: self._observe(a) for a in self.agents}
        infos = self._infos()
        if any(terms.values()) or any(truncs.values()):
            self.agents = []
        return obs, rewards, terms, truncs, infos

    def _index(self, agent: str, action: Any) -> int | None:
        """A Discrete action as an index, or None where it is masked under ``"noop"``."""
        n = self._n[agent]
        index = discrete_index(np.asarray(action).item() if isinstance(action, np.ndarray)
                               else action, n, f"{agent} action", f"Discrete({n})")
        if self.mask(agent)[index]:
            return index
        if self.masked_actions == "raise":
            valid = np.flatnonzero(self.mask(agent)).tolist()
            raise ValueError(f"{agent} action {index} is masked now; valid actions: {valid}")
        return None

    def _keeper_action(self, action: Any) -> Action:
        if not self.keeper_discrete:
            return self.game.keeper_action_table.action(action)
        index = self._index(KEEPER, action)
        return STAY if index is None else self.game.keeper_action_table[index]

    def _kicker_action(self, action: Any) -> Any:
        """What the AEC env's ``kicker_step`` is given, or None: the kicker does nothing."""
        g = self.game
        if g.shot_taken:
            if self.kicker_discrete and self.masked_actions == "raise":
                self._index(KICKER, action)         # refuses anything but the wait
            return None
        if not self.kicker_discrete:
            return action
        index = self._index(KICKER, action)
        if index is None:                           # masked: a shot drawn, or the wait
            if not self._kicker_must_shoot():
                return self.wait_index
            index = int(self._noop_rng.integers(self.n_shots))
        return index

    def render(self) -> np.ndarray | None:
        return self.game.render()

    def close(self) -> None:
        self.game.close()

    def state(self) -> np.ndarray:
        """The true state (ball x, y, vx, vy, keeper x, y, vx, vy), for centralised critics."""
        return np.asarray(self.game.sim_state, np.float32)

    @functools.cached_property
    def state_space(self) -> spaces.Box:
        return spaces.Box(-np.inf, np.inf, (8,), np.float32)


def parallel_env(**kwargs: Any) -> PenaltyParallelEnv:
    """The penalty game as a PettingZoo Parallel env (:class:`PenaltyParallelEnv`)."""
    return PenaltyParallelEnv(**kwargs)


parallel_env.__doc__ = f"{parallel_env.__doc__}\n\n{MANUAL}"     # help() shows the manual


def aec_env(**kwargs: Any) -> Any:
    """The parallel env as an every-cycle AEC env (kicker, then keeper, each cycle): what
    Tianshou's and RLlib's AEC ``PettingZooEnv`` take.  ``penaltyzoo.env()`` is the turn-based
    AEC env, where the kicker acts once."""
    return parallel_to_aec(parallel_env(**kwargs))
