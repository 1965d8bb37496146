"""The two-player penalty environment (PettingZoo AEC): ``kicker_0`` shoots once, then
``keeper_0`` acts every cycle until the referee ends the trial.

Each ``keeper_0`` step is one simulator cycle.  With ``run_up_cycles = k`` the keeper moves for
``k`` cycles before the ball is struck, and the kicker's chosen shot stays hidden from it until
the ball moves.  When the trial ends both agents are terminated (or truncated, at ``max_cycles``)
and each takes one last dead step, kicker first, so each sees its final reward through ``last()``.
Infos follow :mod:`penaltyzoo.envs.infos` (the same numeric keys every step); the trial's full
record is ``env.unwrapped.last_record`` once it ends.

    >>> import penaltyzoo
    >>> env = penaltyzoo.env(preset="hfo", keeper_reward="shaped")
    >>> env.reset(seed=1)
    >>> for agent in env.agent_iter():
    ...     obs, reward, terminated, truncated, info = env.last()
    ...     env.step(None if terminated or truncated else env.action_space(agent).sample())
"""

from __future__ import annotations

from typing import Any

import numpy as np
from gymnasium import spaces
from gymnasium.utils import seeding
from pettingzoo import AECEnv
from pettingzoo.utils import wrappers

from penaltyzoo.envs.actions import (
    CATCH,
    Action,
    keeper_action_set,
    mirror_permutation,
)
from penaltyzoo.envs.continuous_actions import is_continuous
from penaltyzoo.envs.infos import record_numbers, start_info
from penaltyzoo.envs.inputs import box_shot, discrete_index, kicker_actions_of
from penaltyzoo.envs.manual import MANUAL
from penaltyzoo.envs.observations import make_keeper_observation, make_kicker_observation
from penaltyzoo.envs.options import RENDER_MODES, EnvOptions, keyword_signature
from penaltyzoo.envs.render import Renderer
from penaltyzoo.envs.rewards import make_keeper_reward
from penaltyzoo.envs.roles import RoleDescription, check_role
from penaltyzoo.envs.timing import WAIT, kicker_mask, may_wait, with_wait
from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import make_preset

KICKER, KEEPER = "kicker_0", "keeper_0"
_PLAIN_INTS = (int, np.int64)


class raw_env(AECEnv):
    # the env's manual (PettingZoo style: spaces, rewards, start, end, arguments, versions)
    __doc__ = MANUAL

    metadata = {
        "name": "penaltyzoo/Penalty-v0",
        "render_modes": list(RENDER_MODES),
        "render_fps": 10,
        "is_parallelizable": False,
    }
    KICKER_ID, KEEPER_ID = KICKER, KEEPER

    def __init__(self, **kwargs: Any) -> None:
        super().__init__()
        # once, in order: the options checked, the preset, the simulator, then what each
        # player sees, may do and is paid, built from the preset
        opts = self.options = EnvOptions.from_kwargs(kwargs)
        p = self.preset = make_preset(opts.preset, opts.preset_overrides)
        self.sim = Simulator(p, opts.noise)
        # the ball's trail is drawn only; an env that never renders does not keep it
        self.sim.keep_trail = opts.render_mode is not None
        self.run_up_cycles, self.max_cycles = int(opts.run_up_cycles), int(opts.max_cycles)
        self.centre_half_width = opts.centre_half_width_of(p)
        self.render_mode = opts.render_mode
        self.keeper_obs = make_keeper_observation(
            opts.keeper_observation, p, **(opts.observation_options or {}))
        self.kicker_obs = make_kicker_observation(opts.kicker_observation, p, self.run_up_cycles)
        self.keeper_action_table = keeper_action_set(opts.keeper_actions, opts.keeper_stay)
        self.reward_fn = make_keeper_reward(opts.keeper_reward, opts.outcome_rewards,
                                            opts.shaping_scale)
        kicker_space = self._set_kicker(opts)
        # the env's options as played (the record of what was played; configs compare them)
        self.config = opts.record(p)
        self._set_spaces(kicker_space)
        self._renderer, (self.np_random, _) = None, seeding.np_random(None)
        self.agents: list[str] = []
        self.last_record: dict[str, Any] | None = None   # the latest ended trial's record

    __init__.__signature__ = keyword_signature(EnvOptions)  # type: ignore[attr-defined]

    def _set_kicker(self, opts: EnvOptions) -> spaces.Space:
        """The kicker's rewards, action table and timing; returns its action space."""
        self.kicker_rewards = opts.kicker_reward_table()
        self.kicker_mode = opts.kicker_actions
        self.kicker_may_wait = opts.kicker_may_wait
        self.kicker_action_table, space = kicker_actions_of(
            self.preset, opts.kicker_actions, opts.kicker_aims, opts.kicker_powers,
            opts.kicker_aim_margin, opts.max_shot_angle)
        if self.kicker_may_wait:
            self.kicker_action_table = with_wait(self.kicker_action_table)
            space = spaces.Discrete(len(self.kicker_action_table))
        return space

    def _set_spaces(self, kicker_space: spaces.Space) -> None:
        self.possible_agents = [KICKER, KEEPER]
        self.observation_spaces = {KICKER: self.kicker_obs.space,
                                   KEEPER: self.keeper_obs.space}
        table = self.keeper_action_table
        continuous = self._keeper_continuous = is_continuous(table)
        self.action_spaces = {KICKER: kicker_space,
                              KEEPER: table.space if continuous else spaces.Discrete(len(table))}
        self.keeper_mirror_action = None if continuous else mirror_permutation(table)

    # PettingZoo asks for the same space object on every call: these read fixed dicts
    def observation_space(self, agent: str) -> spaces.Space:
        return self.observation_spaces[agent]

    def action_space(self, agent: str) -> spaces.Space:
        return self.action_spaces[agent]

    def describe(self, role: str) -> RoleDescription:
        """What a player of ``role`` ("keeper" or "kicker") is told about this game: its agent
        id, spaces, action table, the left-right mirrors of its observations and actions, the
        preset and the env's configuration."""
        if check_role(role) == "keeper":
            agent, encoder, table = KEEPER, self.keeper_obs, self.keeper_action_table
            table = () if is_continuous(table) else table
            action_mirror = self.keeper_mirror_action
        else:
            agent, encoder, table = KICKER, self.kicker_obs, self.kicker_action_table
            action_mirror = mirror_permutation(table) if table else None
        return RoleDescription(
            role=role, agent=agent, observation_space=self.observation_spaces[agent],
            action_space=self.action_spaces[agent], actions=tuple(table),
            observation_mirror=encoder.mirror, action_mirror=action_mirror,
            preset=self.preset, config=dict(self.config))

    # ------------------------------------------------------------------ reset
    def reset(self, seed: int | None = None, options: dict | None = None) -> None:
        if seed is not None:
            self.np_random, _ = seeding.np_random(seed)
        self.sim.reset(self.np_random)
        self.reward_fn.reset()
        agents = self.agents = self.possible_agents[:]
        # new dicts every trial (a caller may keep the last trial's), made in C
        self.rewards = dict.fromkeys(agents, 0.0)
        self._cumulative_rewards = dict.fromkeys(agents, 0.0)
        self.terminations = dict.fromkeys(agents, False)
        self.truncations = dict.fromkeys(agents, False)
        state = self._state = self.sim.state()
        self.infos = {KICKER: start_info(state), KEEPER: start_info(state)}
        self.agent_selection = KICKER
        self._shot_taken = False
        if self.kicker_may_wait:
            self.infos[KICKER]["action_mask"] = self.kicker_mask()
        self._keeper_steps = 0
        self._keeper_return = 0.0
        self._kicker_return = 0.0
        if self.render_mode == "human":
            self.render()

    # ------------------------------------------------------------------ observe
    def observe(self, agent: str) -> np.ndarray:
        if agent == KEEPER:
            return self.keeper_obs.encode(self._state)
        return self.kicker_obs.encode(self._state, self.sim.cycle)

    # ------------------------------------------------------------------ step
    def step(self, action: Any) -> None:
        agent = self.agent_selection
        if self.terminations[agent] or self.truncations[agent]:
            self._was_dead_step(action)
            return
        self._cumulative_rewards[agent] = 0.0
        if agent == KICKER:
            self.kicker_step(action)
            self.agent_selection = KEEPER
            return
        table = self.keeper_action_table
        self.cycle_step(table.action(action) if self._keeper_continuous
                        else table[self._keeper_index(action)])

    # The two halves of a step.  ``step`` takes turns through them; the parallel env
    # (envs/parallel.py), where both agents act every cycle, calls them itself.
    def kicker_step(self, action: Any) -> None:
        """The kicker's turn: its shot (an index into its action table, or a Box
        ``[angle_deg, power]``), or, with ``kicker_may_wait``, the wait (``timing.WAIT``)."""
        if self.kicker_mode == "aim":
            index = discrete_index(action, len(self.kicker_action_table), "kicker action",
                                   "kicker_actions 'aim'")
            shot = self.kicker_action_table[index]
            if shot.kind == WAIT.kind:
                if not self.kicker_may_wait_now():
                    raise ValueError(
                        f"kicker action {index} is the wait, which is masked now: the kicker "
                        f"must shoot by cycle run_up_cycles={self.run_up_cycles}")
            else:
                self._shoot(shot.angle, shot.power)
        else:
            self._shoot(*box_shot(action, self.action_spaces[KICKER]))
        # nobody is paid for the kick: the rewards are zeros, which add nothing to the
        # cumulative rewards (AECEnv._accumulate_rewards of zeros)
        self.rewards = dict.fromkeys(self.agents, 0.0)

    def _shoot(self, angle: float, power: float) -> None:
        # a kicker that may wait shoots now; one that may not shoots at once, struck after the
        # run-up
        at_cycle = self.sim.cycle if self.kicker_may_wait else self.run_up_cycles
        self.sim.set_shot(angle, power, at_cycle=at_cycle)
        self._shot_taken = True
        info = self.infos[KICKER]
        info["shot_taken"] = True
        if self.kicker_may_wait:
            info["action_mask"] = self.kicker_mask()

    @property
    def shot_taken(self) -> bool:
        """Whether the kicker has chosen its shot this trial."""
        return self._shot_taken

    @property
    def sim_state(self) -> Any:
        """The simulator's :class:`~penaltyzoo.sim.state.SimState` at the end of the last cycle."""
        return self._state

    def kicker_may_wait_now(self) -> bool:
        """Whether the kicker may take the wait this cycle (``kicker_may_wait``, not yet shot,
        before cycle ``run_up_cycles``)."""
        return may_wait(self.kicker_may_wait, self._shot_taken, self.sim.cycle,
                        self.run_up_cycles)

    def kicker_mask(self) -> np.ndarray:
        """The kicker's action mask now (``kicker_may_wait``: its shots until it shoots, the
        wait until cycle ``run_up_cycles``)."""
        n = len(self.kicker_action_table)
        return kicker_mask(n, n - 1, self._shot_taken, self.kicker_may_wait_now())

    def cycle_step(self, keeper_action: Action) -> None:
        """One simulator cycle with the keeper taking ``keeper_action`` (an entry of its table,
        or ``actions.STAY``, the no-dash): physics, rewards, infos and, at the end, the record."""
        sim = self.sim
        if keeper_action.kind == CATCH:
            ended = sim.step_catch(keeper_action.angle)
        else:
            ended = sim.step(keeper_action.power, keeper_action.angle)
        self._keeper_steps += 1
        state = self._state = sim.state()
        truncated = not ended and sim.cycle >= self.max_cycles
        if truncated:
            sim.end("timeout")
        outcome = sim.outcome
        keeper_r = self.reward_fn(state, outcome)
        self.rewards[KEEPER] = keeper_r
        self._keeper_return += keeper_r
        # the info dict is the same object every step: only its live keys change
        info = self.infos[KEEPER]
        info["cycle"] = sim.cycle
        info["kicked"] = sim.kicked
        info["shot_taken"] = self._shot_taken
        info["state"] = state
        if outcome is not None:
            kicker_r = self.kicker_rewards["goal" if outcome == "goal" else "other"]
            self.rewards[KICKER] = kicker_r
            self._kicker_return += kicker_r
            self._finish(truncated)
        else:
            kicker_r = self.rewards[KICKER] = 0.0
            if not self._shot_taken:
                self._kicker_turn()
        # AECEnv._accumulate_rewards of the two rewards, inline: this runs every cycle
        cumulative = self._cumulative_rewards
        cumulative[KEEPER] += keeper_r
        cumulative[KICKER] += kicker_r
        if self.render_mode == "human":
            self.render()

    def _kicker_turn(self) -> None:
        """A kicker that may wait and has not shot acts again, seeing this cycle."""
        self.agent_selection = KICKER
        info = self.infos[KICKER]
        info["cycle"] = self.sim.cycle
        info["kicked"] = self.sim.kicked
        info["state"] = self._state
        info["action_mask"] = self.kicker_mask()

    def _finish(self, truncated: bool) -> None:
        record = self.sim.record(self.centre_half_width, truncated)
        record["keeper_reward"] = self._keeper_return
        record["kicker_reward"] = self._kicker_return
        record["keeper_steps"] = self._keeper_steps
        self.last_record = record
        numbers = record_numbers(record)
        for a in self.agents:
            if truncated:
                self.truncations[a] = True
            else:
                self.terminations[a] = True
            info = self.infos[a]
            info["cycle"] = self.sim.cycle
            info["kicked"] = self.sim.kicked
            info["shot_taken"] = self._shot_taken
            info["state"] = self._state
            info.update(numbers)
        self.agent_selection = KICKER

    def _keeper_index(self, action: Any) -> int:
        n = len(self.keeper_action_table)
        if type(action) in _PLAIN_INTS and 0 <= action < n:      # the usual case, quickly
            return int(action)
        return discrete_index(action, n, "keeper action",
                              f"keeper_actions {self.options.keeper_actions!r}")

    # ------------------------------------------------------------------ render
    def render(self) -> np.ndarray | None:
        if self.render_mode is None:
            import gymnasium

            gymnasium.logger.warn("render() called without a render_mode; set render_mode.")
            return None
        if self._renderer is None:
            self._renderer = Renderer(self.preset, self.render_mode, self.metadata["render_fps"])
            self.sim.keep_trail = True        # a render_mode set after the env was made
        return self._renderer.draw(self.sim)

    def close(self) -> None:
        if self._renderer is not None:
            self._renderer.close()
            self._renderer = None


def _forwarded(name: str, checked: bool = True) -> property:
    def get(self):
        if checked and not self._has_reset:
            raise AttributeError(f"{name} cannot be accessed before reset")
        return getattr(self.env, name)

    return property(get, doc=f"The wrapped env's {name}.")


class _OrderEnforcingWrapper(wrappers.OrderEnforcingWrapper):
    """PettingZoo's OrderEnforcingWrapper with the attributes an agent loop reads every cycle
    as properties: the same values and the same errors before reset as the wrapper's
    ``__getattr__``, which costs ~0.6 us a read (a wrapped ``last()`` reads six of them)."""

    agents = _forwarded("agents")
    agent_selection = _forwarded("agent_selection")
    terminations = _forwarded("terminations")
    truncations = _forwarded("truncations")
    rewards = _forwarded("rewards")
    infos = _forwarded("infos")
    _cumulative_rewards = _forwarded("_cumulative_rewards", checked=False)

    def __str__(self) -> str:
        return str(self.env)


def env(**kwargs: Any) -> AECEnv:
    """The penalty environment with PettingZoo's standard safety wrappers."""
    # raw_env validates actions itself (a ValueError naming the valid range), so only the
    # order-enforcing wrapper is needed.
    return _OrderEnforcingWrapper(raw_env(**kwargs))


# help(penaltyzoo.env) is where a user looks first: the whole manual, not one line
env.__doc__ = f"{env.__doc__}\n\n{MANUAL}"
