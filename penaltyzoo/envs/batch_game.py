"""N penalty games stepped together on the batched engine: both roles' observations, rewards,
masks and actions as arrays, one row a game (the shape PufferLib and EnvPool users expect).

:class:`BatchedPenalty` takes every keyword argument of :class:`penaltyzoo.envs.aec.raw_env`
(checked by it: one ``raw_env`` is built as the template) and plays each game by the single
env's rules, with its spaces, observations, rewards and infos:

    game = BatchedPenalty(1024, keeper_observation="kinematic")
    game.reset(seed=0)                            # game i seeded seed + i, as raw_env(seed+i)
    game.kicker_observations()                    # (N, ...): what each kicker sees
    game.kick(kicker_actions)                     # every game's shot (its kicker space's)
    keeper_r, kicker_r, terminated, truncated = game.keeper_step(keeper_actions)
    game.keeper_observations(), game.infos()      # the info contract, as arrays of N

A game that has ended stays ended until ``reset(mask=...)`` starts it again, which lets each
caller choose its autoreset.  :meth:`BatchedPenalty.step` is the self-play loop in one call,
with Gymnasium 1.x's next-step autoreset: both agents act every call, the kicker's action
counting where ``kicker_to_act`` (its mask: the first cycle of a trial), the keeper's where
the game is on; a game that ended on one call restarts on the next, whose actions it ignores.

With a built-in reward scheme (``sparse``, ``shaped``) a cycle is one compiled call,
:meth:`BatchedPenalty.play` (:mod:`penaltyzoo.envs.batch_cycle`: restarts, kicks, the keepers'
cycle, rewards, record numbers); ``game.fused = False`` plays it through ``reset``, ``kick``
and ``keeper_step``'s numpy instead, the reference it is tested against.

For one learning role, :mod:`penaltyzoo.play.vector_views` puts this class behind Gymnasium's
``VectorEnv`` (``Keeper-v0``, ``Kicker-v0``; its docstring says how RLlib and SB3's ``VecEnv``
take it).  For two learning policies (self-play), step :meth:`step` with one batch of actions
from each: ``kicker_to_act`` says whose kicker actions count on the next call.
A kicker that may wait (``kicker_may_wait``) is not played here yet.
"""

from __future__ import annotations

from collections.abc import Sequence
from typing import Any, NamedTuple

import numpy as np
from gymnasium.utils import seeding

from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.envs.aec import KEEPER, KICKER, raw_env
from penaltyzoo.envs.batch_actions import KeeperCommands, kicker_shots
from penaltyzoo.envs.batch_cycle import SHAPED, SPARSE, play_cycle
from penaltyzoo.envs.batch_infos import NUMBER_KEYS, fill_numbers, infos_of
from penaltyzoo.envs.batch_observations import encode_keeper, encode_kicker
from penaltyzoo.envs.batch_rewards import BatchReward
from penaltyzoo.envs.rewards import OutcomeReward, ShapedReward, make_keeper_reward
from penaltyzoo.sim.batched import layout as L
from penaltyzoo.sim.batched.engine import BatchedSimulator

_GOAL = OUTCOMES.index("goal")
_NO_LIMIT = np.iinfo(np.int64).max
_REWARD_KINDS = {OutcomeReward: SPARSE, ShapedReward: SHAPED}


class SelfPlayStep(NamedTuple):
    """One call of :meth:`BatchedPenalty.step`: each role's observations and rewards, the
    games' ends, and where each role acts next."""

    kicker_observation: np.ndarray
    keeper_observation: np.ndarray
    kicker_reward: np.ndarray
    keeper_reward: np.ndarray
    terminated: np.ndarray
    truncated: np.ndarray
    kicker_to_act: np.ndarray


def seed_list(seed: int | Sequence[int | None] | None, n: int) -> list[int | None]:
    """Gymnasium's vector seeding: ``seed`` for game 0, ``seed + i`` for game i (or a list)."""
    if seed is None:
        return [None] * n
    if isinstance(seed, (int, np.integer)):
        return [int(seed) + i for i in range(n)]
    seeds = list(seed)
    if len(seeds) != n:
        raise ValueError(f"seed must be an int or a list of {n} seeds, got {len(seeds)}")
    return seeds


class BatchedPenalty:
    """``num_envs`` penalty games on the batched engine (see the module docstring)."""

    def __init__(self, num_envs: int, **env_kwargs: Any) -> None:
        self.game = game = raw_env(**env_kwargs)
        if game.kicker_may_wait:
            raise ValueError("the batched games play a kicker that shoots once, at once; a "
                             "kicker that may wait (kicker_may_wait=True) plays in the AEC or "
                             "Parallel env")
        self.n = n = int(num_envs)
        self.sim = BatchedSimulator(game.preset, n, game.sim.noise)
        self.config = dict(game.config)
        self.keeper_space, self.kicker_space = game.action_space(KEEPER), game.action_space(KICKER)
        self.keeper_observation_space = game.observation_space(KEEPER)
        self.kicker_observation_space = game.observation_space(KICKER)
        self.commands = KeeperCommands(game.keeper_action_table, self.sim.P,
                                       game.config["keeper_actions"])
        cfg = game.config
        self.rewards = BatchReward(lambda: make_keeper_reward(
            cfg["keeper_reward"], cfg["outcome_rewards"], cfg["shaping_scale"]), n)
        self.kicker_rewards = np.where(np.arange(len(OUTCOMES) + 1) == _GOAL,
                                       game.kicker_rewards["goal"], game.kicker_rewards["other"])
        self.shot_taken = np.zeros(n, np.bool_)
        self.keeper_saw_shot = np.zeros(n, np.bool_)     # the keeper info's shot_taken
        self.returns = np.zeros((2, n))                  # both roles' returns, as rows
        self.keeper_return, self.kicker_return = self.returns
        self.keeper_steps = np.zeros(n, np.int64)
        self._restart = np.ones(n, np.bool_)
        self._has_generator = np.zeros(n, np.bool_)
        # the record's numbers in the infos: set where a game ends, zeroed where it restarts
        self._numbers = np.zeros((len(NUMBER_KEYS), n))
        # one compiled call a cycle (play): for the vectorised reward schemes; False plays
        # every cycle through reset, kick and keeper_step's numpy (the reference)
        self.fused = self.rewards.kind in _REWARD_KINDS
        self._none = np.zeros(n, np.bool_)
        self._first, self._no_shots = np.zeros(n, np.int64), np.zeros((2, n, 1))
        self._all_seeded = False

    # ------------------------------------------------------------------ the two halves
    def reset(self, seed: int | Sequence[int | None] | None = None,
              mask: np.ndarray | None = None) -> None:
        """New games where ``mask`` (default all), seeded as :func:`seed_list` says (a game
        without a seed carries its generator on, as ``raw_env.reset()`` does)."""
        mask = np.ones(self.n, np.bool_) if mask is None else np.asarray(mask, np.bool_)
        gens = None
        if seed is not None or not self._has_generator[mask].all():
            seeds, gens = seed_list(seed, self.n), [None] * self.n
            for i in np.flatnonzero(mask):
                if seeds[i] is not None or not self._has_generator[i]:
                    gens[i] = seeding.np_random(seeds[i])[0]
                    self._has_generator[i] = True
        self.sim.reset(gens, mask)
        self.rewards.reset(mask)
        for arr in (self.shot_taken, self.keeper_saw_shot, self.keeper_return,
                    self.kicker_return, self.keeper_steps):
            arr[mask] = 0
        self._numbers[:, mask] = 0.0
        self._restart[mask] = False
        self._all_seeded = bool(self._has_generator.all())

    def kick(self, actions: Any, mask: np.ndarray | None = None) -> None:
        """The shots of the games ``mask`` (default: all), struck after the run-up (``actions``
        one a game; the others' are not read)."""
        mask = np.ones(self.n, np.bool_) if mask is None else np.asarray(mask, np.bool_)
        self.strike(*self.shot_values(actions, mask), mask)

    def shot_values(self, actions: Any, mask: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """The kicker actions of the games ``mask`` checked, as ``(angle_deg, power)`` arrays
        of N (zero elsewhere)."""
        rows = np.flatnonzero(mask)
        actions = np.asarray(actions)
        if len(actions) != self.n:
            raise ValueError(f"kick needs {self.n} kicker actions, one a game, got "
                             f"{len(actions)}")
        angle, power = np.zeros(self.n), np.zeros(self.n)
        angle[rows], power[rows] = kicker_shots(actions[rows], self.kicker_space,
                                                self.game.kicker_action_table, len(rows))
        return angle, power

    def strike(self, angle: np.ndarray, power: np.ndarray, mask: np.ndarray) -> None:
        """The shots ``(angle_deg, power)`` (checked: :meth:`shot_values`) of the games
        ``mask``, struck after the run-up."""
        if np.any(self.shot_taken[mask]):
            raise RuntimeError("the kicker shoots once per trial: reset the game first")
        self.sim.set_shot(angle, power, at_cycle=self.game.run_up_cycles, mask=mask)
        self.shot_taken |= mask

    def keeper_step(self, actions: Any, mask: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        """One cycle of every game of ``mask`` (default: all) still on, each keeper taking its
        action (the others' actions are ignored but must be valid); returns both roles'
        rewards and the games' terminations and truncations."""
        if self.fused:
            return self.play(actions, self._none, self._none, self._no_shots, self._first, 0,
                             mask)
        live = ~self.sim.done if mask is None else ~self.sim.done & np.asarray(mask, np.bool_)
        cmd = self.commands(actions, self.n)
        self.sim.step_accel(cmd.ax, cmd.ay, cmd.catch, cmd.catch_dir,
                            max_cycles=self.game.max_cycles, mask=live)
        ended = live & self.sim.done
        outcomes = np.where(live, self.sim.outcome, -1)
        keeper_r = self.rewards(self.sim.states, outcomes, live)
        kicker_r = np.where(ended, self.kicker_rewards[outcomes], 0.0)
        self.keeper_return += keeper_r
        self.kicker_return += kicker_r
        self.keeper_steps += live
        self.keeper_saw_shot[live] = self.shot_taken[live]
        truncated = ended & (self.sim.Z[L.TRUNCATED] != 0)
        if ended.any():
            fill_numbers(self.sim.F, self.sim.Z, np.flatnonzero(ended),
                         self.game.centre_half_width, self.keeper_return, self.kicker_return,
                         self.keeper_steps, self._numbers)
        return keeper_r, kicker_r, ended & ~truncated, truncated

    def play(self, keeper_actions: Any, restart: np.ndarray, kick: np.ndarray,
             shots: np.ndarray, shot_next: np.ndarray, shot_step: int,
             mask: np.ndarray | None = None) -> tuple[np.ndarray, ...]:
        """``reset(None, restart)``, then the shots of the games ``kick`` (game i's
        ``shots[:, i, shot_next[i]]``, angle and power already checked; ``shot_next[i]`` then
        moves on by ``shot_step``), then ``keeper_step(keeper_actions, mask)`` of the games not
        restarted, all in one compiled call (:mod:`.batch_cycle`); returns what keeper_step
        returns.  Only with ``fused`` (a vectorised reward scheme)."""
        mask = ~restart if mask is None else np.asarray(mask, np.bool_) & ~restart
        if not self._all_seeded and restart.any():
            self.reset(None, restart)          # a game's first reset seeds its generator
            restart = self._none
        sim, game = self.sim, self.game
        index, table = self.commands.as_rows(keeper_actions, self.n)
        reward, ends = np.empty((2, self.n)), np.empty((2, self.n), np.bool_)
        limit = _NO_LIMIT if game.max_cycles is None else int(game.max_cycles)
        ok = play_cycle(sim.F, sim.Z, sim.U, sim.P, sim.generator_list(),
                        sim.refill_at if sim.streams else -1, restart, kick, mask, shots,
                        shot_next, shot_step, game.run_up_cycles, index, table, limit,
                        self.shot_taken, self.keeper_saw_shot, self.returns, self.keeper_steps,
                        self.rewards.previous, self._numbers, game.centre_half_width,
                        _REWARD_KINDS[self.rewards.kind], self.rewards.table,
                        self.rewards.scale, self.kicker_rewards, reward, ends)
        if not ok:
            raise self.commands.bad(index)
        if restart is not self._none:
            self._restart &= ~restart
        return reward[0], reward[1], ends[0], ends[1]

    # ------------------------------------------------------------------ self-play
    def step(self, kicker_actions: Any, keeper_actions: Any) -> SelfPlayStep:
        """One cycle of self-play (see the module docstring): games that ended last call
        restart (their actions ignored); elsewhere a kicker that has not shot shoots, and
        every keeper acts."""
        restart = self._restart.copy()
        shoot = ~self.shot_taken & ~restart
        if self.fused:
            shots = self._no_shots
            if shoot.any():
                shots = np.stack(self.shot_values(kicker_actions, shoot))[:, :, None]
            keeper_r, kicker_r, term, trunc = self.play(keeper_actions, restart, shoot, shots,
                                                        self._first, 0)
        else:
            if restart.any():
                self.reset(None, restart)
            if shoot.any():
                self.kick(kicker_actions, shoot)
            keeper_r, kicker_r, term, trunc = self.keeper_step(keeper_actions, ~restart)
        self._restart = term | trunc
        return SelfPlayStep(self.kicker_observations(), self.keeper_observations(), kicker_r,
                            keeper_r, term, trunc, ~self.shot_taken | self._restart)

    # ------------------------------------------------------------------ what they see
    def keeper_observations(self) -> np.ndarray:
        return encode_keeper(self.game.keeper_obs, self.sim.states)

    def kicker_observations(self) -> np.ndarray:
        return encode_kicker(self.game.kicker_obs, self.sim.states, self.sim.cycles)

    def infos(self, role: str = "keeper") -> dict[str, np.ndarray]:
        """Every game's info (:mod:`penaltyzoo.envs.infos`) as arrays: the record's numbers
        where a game has ended, their zeros elsewhere.  ``shot_taken`` is, as in the single
        env, the keeper's view of it as of its last step (the kicker's: as of its shot)."""
        shot = self.keeper_saw_shot if role == "keeper" else self.shot_taken
        return infos_of(self.sim.F, self.sim.Z, shot, self._numbers)

    def record(self, i: int) -> dict[str, Any]:
        """Game i's trial record, as ``raw_env.last_record`` has it, once the game has ended."""
        record = self.sim.record(i, self.game.centre_half_width)
        record.update(keeper_reward=float(self.keeper_return[i]),
                      kicker_reward=float(self.kicker_return[i]),
                      keeper_steps=int(self.keeper_steps[i]))
        return record
