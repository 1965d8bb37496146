"""The DQN keeper: set up from its context, acting epsilon-greedily, learning on a schedule, and
saving and loading everything it is.

Acting: uniformly random in warm-up, then epsilon-greedy with the published schedule
``epsilon = 1 / (trials / 50 + 10)`` (or a linear one), greedy after ``train(False)``.  Greedy
actions are remembered between two weight updates (the thesis's one-hot observation takes 25
values and the weights change every 50 steps, so most are looked up, not computed).  Learning:
every transition goes into the replay, and every ``train_every`` steps after warm-up the
:class:`Learner` takes ``updates_per_train`` gradient steps.
"""

from __future__ import annotations

import dataclasses
from collections.abc import Mapping
from pathlib import Path
from typing import Any

import gymnasium as gym
import numpy as np

from penaltyzoo.agents.dqn.batch_acting import act_rows
from penaltyzoo.agents.dqn.checkpoint import (
    CHECKPOINT_FORMAT,
    CHECKPOINT_VERSION,
    CONTENT_VERSION,
    WHAT,
    checked_counters,
    checked_rng_state,
    checked_td_error,
    content,
    read_checkpoint,
    require_fit,
    restoring,
    write_checkpoint,
)
from penaltyzoo.agents.dqn.config import DQNConfig
from penaltyzoo.agents.dqn.diagnostics import network_health, progress
from penaltyzoo.agents.dqn.learner import Learner
from penaltyzoo.agents.dqn.memory import check_dqn_memory
from penaltyzoo.agents.dqn.network import FlatMLP
from penaltyzoo.agents.dqn.replay import ReplayBuffer
from penaltyzoo.agents.dqn.replay_segments import SegmentError, SegmentLog, check_rows, replay_state
from penaltyzoo.agents.dqn.symmetry import Reflection, context_mirrors
from penaltyzoo.play.agent import AgentContext, BaseAgent, corrupt_checkpoint

GREEDY_CACHE_SIZE = 4096   # observations remembered between two weight updates


def greedy_choice(q: np.ndarray, draw_ties: bool) -> int | tuple[int, ...]:
    """The best action, or with ``draw_ties`` the tuple of exactly tied best ones if several.

    A state that is its own reflection (the ball straight ahead in the thesis's centre bin)
    gives a symmetric network exactly equal Q-values for each dash and its mirror image;
    ``argmax`` would always take the lower index, the same side every time, and the keeper
    would have a weak side after all.  Drawing among the tied actions keeps the policy
    symmetric in distribution.  A plain network has no structural ties, and keeps argmax.
    """
    if not draw_ties:
        return int(np.argmax(q))
    best = np.flatnonzero(q == q.max())
    return int(best[0]) if len(best) == 1 else tuple(int(b) for b in best)


def _segment_rows(path: Path, replay: ReplayBuffer, manifest: Any) -> dict[str, Any]:
    """The inline replay state a checkpoint's manifest stands for: a segment that is missing
    or damaged is named (:class:`SegmentError`); any other fault is the checkpoint's."""
    try:
        return replay_state(path.parent, replay, manifest)
    except SegmentError:
        raise
    except Exception as err:
        raise corrupt_checkpoint(path, WHAT, f"replay: {type(err).__name__}: {err}") from err


class DQNKeeper(BaseAgent):
    """The thesis's DQN goalkeeper; keyword arguments are the fields of :class:`DQNConfig`."""

    name = "dqn"
    role = "keeper"
    # The seam of another learning rule on the same network and schedule: a subclass names its
    # own learner (a TD target: Learner.batch_targets) and replay (what a transition holds).
    learner_class: type[Learner] = Learner
    replay_class: type[ReplayBuffer] = ReplayBuffer

    def __init__(self, config: DQNConfig | None = None, **kwargs: Any) -> None:
        super().__init__()
        DQNConfig.check_names(kwargs)
        # Keyword arguments override the fields of a given config.
        base = DQNConfig() if config is None else config
        self.config = dataclasses.replace(base, **kwargs)
        self.obs_dim = 0
        self.n_actions = 0
        self.steps = 0        # learn() calls while training
        self.trials = 0       # finished training trials (drive epsilon)
        self.updates = 0      # gradient steps
        self.last_loss: float | None = None
        self.last_td_error: float | None = None   # mean |q - target| of the last batch
        self.learner: Learner | None = None
        self.replay: ReplayBuffer | None = None
        self._segments = SegmentLog()      # what save_incremental wrote so far
        self._greedy_cache: dict[bytes, int | tuple[int, ...]] = {}

    # ------------------------------------------------------------------ setup

    def setup(self, context: AgentContext) -> None:
        """Build the networks, optimiser and replay for the context's spaces; reset counters."""
        cfg = self.config
        if not isinstance(context.action_space, gym.spaces.Discrete):
            raise ValueError(
                "the DQN keeper needs a discrete keeper action set, got action space "
                f"{context.action_space}"
            )
        if not isinstance(context.observation_space, gym.spaces.Box):
            raise ValueError(
                f"the DQN keeper needs a Box observation space, got {context.observation_space}"
            )
        n_actions = int(context.action_space.n)
        mirror_obs, mirror_act = context_mirrors(context, cfg, n_actions)
        super().setup(context)  # self.context, self.rng = default_rng(context.seed)
        self.obs_dim = int(gym.spaces.flatdim(context.observation_space))
        self.n_actions = n_actions
        check_dqn_memory(cfg, self.obs_dim, n_actions)   # before anything is allocated
        # The reflections the equivariant network averages over (None: a plain MLP).
        reflection = (Reflection(mirror_obs, mirror_act, self.obs_dim) if cfg.symmetric
                      else None)
        learner = self.learner_class.fresh(cfg, self.obs_dim, n_actions, context.seed, reflection)
        replay = self.replay_class(
            cfg.buffer_size, self.obs_dim, cfg.n_step, cfg.gamma, self.rng,
            mirror_observation=mirror_obs if cfg.mirror else None,
            mirror_action=mirror_act if cfg.mirror else None,
        )
        self._attach(learner, replay)
        self.steps = self.trials = self.updates = 0
        self.last_loss = self.last_td_error = None

    def _attach(self, learner: Learner, replay: ReplayBuffer) -> None:
        self.learner, self.replay = learner, replay
        self._forget_greedy_actions()

    def _forget_greedy_actions(self) -> None:
        """The weights changed: forget the greedy actions computed with the old ones."""
        self._greedy_cache = {}

    def __setstate__(self, state: dict[str, Any]) -> None:
        # the learner shares its modules' tensors with its vectors again as it is unpickled;
        # the greedy actions are recomputed with them
        self.__dict__.update(state)
        self._forget_greedy_actions()

    def _require_setup(self) -> None:
        if self.learner is None:
            raise RuntimeError("DQN keeper: setup() was not called")

    # The learner's parts, for inspection (None before setup).  The torch views import torch
    # on first use; the keeper itself never does (but with backend="torch").

    @property
    def q_network(self) -> Any:
        """The online network as a torch ``nn.Sequential`` sharing its parameters."""
        return None if self.learner is None else self.learner.q_network

    @property
    def target_network(self) -> Any:
        """The target network as a torch ``nn.Sequential`` sharing its parameters."""
        return None if self.learner is None else self.learner.target_network

    @property
    def optimizer(self) -> Any:
        """The optimiser (:mod:`penaltyzoo.agents.dqn.optimizers`'s, or torch's with
        backend="torch")."""
        return None if self.learner is None else self.learner.optimizer

    @property
    def online(self) -> FlatMLP | None:
        return None if self.learner is None else self.learner.online

    @property
    def target(self) -> FlatMLP | None:
        return None if self.learner is None else self.learner.target

    # ------------------------------------------------------------------ acting

    @property
    def epsilon(self) -> float:
        """The probability of a random action now: 1 in warm-up, 0 when not training."""
        cfg = self.config
        if not self.training:
            return 0.0
        if self.steps < cfg.warmup_steps:
            return 1.0
        if cfg.epsilon_schedule == "published":
            return 1.0 / (self.trials / cfg.epsilon_published_trials + cfg.epsilon_published_offset)
        frac = min(1.0, self.trials / cfg.epsilon_decay_trials)
        return cfg.epsilon_start + frac * (cfg.epsilon_end - cfg.epsilon_start)

    def q_values(self, observation: np.ndarray) -> np.ndarray:
        """Q(s, .) from the numpy copy of the Q-network."""
        self._require_setup()
        return self.learner.q(np.asarray(observation, dtype=np.float32).reshape(-1))

    def act(self, observation: np.ndarray, info: Mapping[str, Any] | None = None) -> int:
        """Epsilon-greedy while training (uniform in warm-up), greedy after ``train(False)``."""
        if not self.n_actions:
            self._require_setup()
        if self.training and (
            self.steps < self.config.warmup_steps or self.rng.random() < self.epsilon
        ):
            # = rng.integers(n), without its ~2 us of argument handling per call
            return int(self.rng.random() * self.n_actions)
        key = observation.tobytes() if isinstance(observation, np.ndarray) else None
        cached = self._greedy_cache.get(key) if key is not None else None
        if cached is None:
            cached = greedy_choice(self.q_values(observation), self.config.symmetric)
            if key is not None and len(self._greedy_cache) < GREEDY_CACHE_SIZE:
                self._greedy_cache[key] = cached
        if cached.__class__ is tuple:   # tied best actions: draw one each time
            return cached[int(self.rng.random() * len(cached))]
        return cached

    def act_batch(self, observations: np.ndarray, infos: Any = None) -> np.ndarray:
        """:meth:`act` for each row of N games' observations, one forward for all (a frozen
        keeper draws only where Q ties, as :meth:`act` does)."""
        return act_rows(self, observations)

    # ------------------------------------------------------------------ learning

    def learn(
        self,
        observation: np.ndarray,
        action: int,
        reward: float,
        next_observation: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None:
        """Store the transition and, every ``train_every`` steps after warm-up, update."""
        if not self.training:
            return
        self._require_setup()
        action = int(action)
        if not 0 <= action < self.n_actions:
            raise ValueError(f"action {action} is not one of the {self.n_actions} keeper actions")
        self.replay.add(observation, action, reward * self.config.reward_scale, next_observation,
                        terminated, truncated)
        self.steps += 1
        cfg = self.config
        if (
            self.steps >= cfg.warmup_steps
            and self.steps % cfg.train_every == 0
            and len(self.replay) > 0
        ):
            for _ in range(cfg.updates_per_train):
                self._update()
            self._forget_greedy_actions()

    def _update(self) -> None:
        """One gradient step on a sampled batch, then the soft target update."""
        self.last_loss = self.learner.update(self.replay)
        self.last_td_error = float(np.abs(self.learner.backend.td_errors).mean())
        self.updates += 1

    def td_targets(
        self,
        rewards: np.ndarray,
        next_obs: np.ndarray,
        terminated: np.ndarray,
        discounts: np.ndarray,
    ) -> np.ndarray:
        """The TD targets of a batch (as the updates compute them), for inspection and tests."""
        self._require_setup()
        return self.learner.td_targets(
            np.asarray(rewards, np.float32),
            np.asarray(next_obs, np.float32),
            np.asarray(terminated, np.bool_),
            np.asarray(discounts, np.float32),
        )

    def end_trial(self, record: Mapping[str, Any]) -> None:
        """Count a finished training trial (epsilon decays with these)."""
        if not self.training:
            return
        if self.replay is not None:
            self.replay.flush()  # an n-step return never runs into the next trial
        self.trials += 1

    # ------------------------------------------------------------------ diagnostics

    def stats(self) -> dict[str, Any]:
        """Progress numbers for the runner's progress bar and logs."""
        return progress(self.epsilon, self.steps, self.trials, self.updates, self.last_loss,
                        self.replay, self.last_td_error)

    def diagnostics(self, sample: int = 2000) -> dict[str, Any]:
        """Dead ReLU units and a collapsed policy, measured on ``sample`` replay observations
        (:func:`penaltyzoo.agents.dqn.diagnostics.network_health`)."""
        self._require_setup()
        return network_health(self.learner.weights, self.learner.reflection, self.replay,
                              self.n_actions, sample)

    # ------------------------------------------------------------------ checkpoints

    def _checkpoint_dict(self, content: str | None) -> dict[str, Any]:
        """The checkpoint's parts but the replay and optimiser (``content``: None for a
        version-1 checkpoint, else version 2's ``content``)."""
        learner = self.learner
        ckpt: dict[str, Any] = {"format": CHECKPOINT_FORMAT}
        if content is None:
            ckpt["version"] = CHECKPOINT_VERSION
        else:
            ckpt.update(version=CONTENT_VERSION, content=content)
        ckpt.update({
            "config": self.config.to_dict(),
            "obs_dim": self.obs_dim,
            "n_actions": self.n_actions,
            "q_network": learner.online.state_dict(),
            "target_network": learner.target.state_dict(),
            "rng": self.rng.bit_generator.state,
            "steps": self.steps,
            "trials": self.trials,
            "updates": self.updates,
            "last_loss": self.last_loss,
            "last_td_error": self.last_td_error,
        })
        return ckpt

    def save(self, path: str | Path) -> None:
        """Write everything needed to resume bit-identically, atomically and durably, in one
        self-contained file (the replay inline)."""
        self._require_setup()
        write_checkpoint(path, {**self._checkpoint_dict(None),
                                "optimizer": self.learner.optimizer_state(),
                                "replay": self.replay.state_dict()})

    def save_incremental(self, path: str | Path) -> dict[str, str]:
        """:meth:`save`, with the replay as segment files beside ``path`` of which only the
        one holding the transitions added since the last call is written
        (:mod:`penaltyzoo.agents.dqn.replay_segments`): a checkpoint costs what is new.  Returns the
        segments the checkpoint needs (file name -> SHA-256); a caller that keeps a folder of
        checkpoints deletes the others once this one is committed."""
        self._require_setup()
        path = Path(path)
        path.parent.mkdir(parents=True, exist_ok=True)
        replay = self._segments.write(self.replay, path)
        write_checkpoint(path, {**self._checkpoint_dict("segmented"),
                                "optimizer": self.learner.optimizer_state(),
                                "replay": replay})
        return self._segments.files()

    def save_weights(self, path: str | Path) -> None:
        """The networks, generator and counters only: a frozen snapshot, enough to play (and
        small); training on from it starts with an empty replay and a fresh optimiser."""
        self._require_setup()
        write_checkpoint(path, self._checkpoint_dict("weights"))

    def load(self, path: str | Path) -> None:
        """Restore a :meth:`save`, :meth:`save_incremental` or :meth:`save_weights`
        checkpoint into this set-up keeper.

        ``FileNotFoundError`` if there is no file; ``ValueError`` if it is corrupt or not a DQN
        checkpoint, if a replay segment it names is missing or damaged (the message names the
        segment's file), or if its network (obs_dim, n_actions, hidden, symmetric), optimiser or
        replay (buffer_size, n_step, gamma) differ from this keeper's.  Other options (lr,
        epsilon...) are this keeper's own, so a run may resume with new ones.  Nothing changes
        on error.
        """
        self._require_setup()
        cfg, path = self.config, Path(path)
        ckpt = read_checkpoint(path)
        require_fit(path, ckpt, cfg, self.obs_dim, self.n_actions)
        kind = content(ckpt)
        replay = self.replay_class(
            cfg.buffer_size, self.obs_dim, cfg.n_step, cfg.gamma, self.rng,
            mirror_observation=self.replay.mirror_observation,
            mirror_action=self.replay.mirror_action,
        )
        manifest = ckpt["replay"] if kind == "segmented" else None
        rows = ckpt.get("replay") if manifest is None else _segment_rows(path, replay, manifest)
        # Into fresh objects first, so that a bad checkpoint leaves this keeper untouched.
        with restoring(path):
            learner = self.learner_class.restored(cfg, self.obs_dim, self.n_actions,
                                                  self.learner.reflection, ckpt)
            if rows is not None:         # a weights-only checkpoint starts with an empty one
                check_rows(rows, self.n_actions)
                replay.load_state_dict(rows)
            if manifest is not None:
                replay.total = int(manifest["total"])
            rng_state = checked_rng_state(ckpt["rng"])
            counters, last_loss = checked_counters(ckpt)
            last_td_error = checked_td_error(ckpt)
        self._attach(learner, replay)
        self._segments = SegmentLog()
        if manifest is not None:
            self._segments.restore(path.parent, replay, manifest)
        self.rng.bit_generator.state = rng_state  # in place: the replay shares this generator
        self.steps, self.trials, self.updates = counters
        self.last_loss, self.last_td_error = last_loss, last_td_error
