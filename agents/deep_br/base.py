"""What the deep league learners share: the DQN keeper's network and optimiser
(:class:`penaltyzoo.agents.dqn.learner.Learner`, configured by its
:class:`~penaltyzoo.agents.dqn.config.DQNConfig`), the batched settings, acting greedily on
the env's observation and clock, and checkpoints (array archives: weights, optimiser, counters;
no replay, so that a league's next generation learns from the opponents it meets then, not
from transitions against the ones it met before).

A deep learner trains on batched games (:meth:`learn_against`, which the league's learning
tasks call instead of playing trial by trial); in the trial loop it only acts.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.agents.deep_br.features import clock_width, with_clock
from penaltyzoo.agents.deep_br.settings import BatchSettings
from penaltyzoo.agents.dqn.config import DQNConfig
from penaltyzoo.agents.dqn.learner import Learner
from penaltyzoo.agents.dqn.network import numpy_forward
from penaltyzoo.core.array_archive import dump_archive, is_archive, load_archive
from penaltyzoo.core.files import atomic_write_bytes
from penaltyzoo.play.agent import AgentContext, BaseAgent, corrupt_checkpoint

# the league learners' defaults: a network the size of the league's DQN keeper, learning from
# many games at once (results of issue 24: lr 1e-3, Huber, Double DQN, soft target tau 0.01)
DEFAULTS: dict[str, Any] = {"hidden": (64, 64), "lr": 1e-3, "loss": "huber", "batch_size": 128,
                            "gamma": 0.99, "tau": 0.01, "double": True, "buffer_size": 200_000}


class DeepLearner(BaseAgent):
    """A Q-network player of either role; subclasses say which and how it trains."""

    format_tag = "penaltyzoo-deep-learner"

    def __init__(self, **kwargs: Any) -> None:
        super().__init__()
        self.settings, rest = BatchSettings.split(kwargs)
        dqn = {**DEFAULTS, **rest}
        DQNConfig.check_names(dqn)
        self.config = DQNConfig.from_kwargs(**dqn)
        self.learner: Learner | None = None
        self.blind = 1
        self.trials = 0                 # trials trained on, over every call

    def setup(self, context: AgentContext) -> None:
        super().setup(context)
        if not hasattr(context.action_space, "n"):
            raise ValueError(f"{self.name} needs a discrete action set, got "
                             f"{context.action_space}")
        self.blind = int(context.env_config.get("run_up_cycles", 0)) + 1
        width = int(np.prod(context.observation_space.shape))
        self.obs_dim = width + clock_width(self.blind, self.uses_clock)
        self.learner = Learner.fresh(self.config, self.obs_dim, int(context.action_space.n),
                                     context.seed, None)

    @property
    def uses_clock(self) -> bool:
        return self.settings.clock

    def q(self, x: np.ndarray) -> np.ndarray:
        if self.learner is None:
            raise RuntimeError(f"{self.name}: setup() was not called")
        return numpy_forward(self.learner.online.weights, x)

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        """Greedy on the observation and the clock (``info["cycle"]``)."""
        x = with_clock(np.asarray(observation)[None], np.array([info.get("cycle", 0)]),
                       self.blind, self.uses_clock)
        return int(self.q(x)[0].argmax())

    def learn(self, *args: Any) -> None:
        """Nothing: a deep learner trains on batched games (:meth:`learn_against`)."""

    # ------------------------------------------------------------------ checkpoints
    def _tree(self, optimizer: bool) -> dict[str, Any]:
        assert self.learner is not None
        tree = {"format": self.format_tag, "version": 1, "obs_dim": self.obs_dim,
                "trials": self.trials, "q_network": self.learner.online.state_dict(),
                "target_network": self.learner.target.state_dict(),
                "rng": self.rng.bit_generator.state}
        if optimizer:
            tree["optimizer"] = self.learner.optimizer_state()
        return tree

    def save(self, path: str | Path) -> None:
        atomic_write_bytes(Path(path), dump_archive(self._tree(optimizer=True)))

    def save_weights(self, path: str | Path) -> None:
        """The networks alone, for a frozen snapshot."""
        atomic_write_bytes(Path(path), dump_archive(self._tree(optimizer=False)))

    def load(self, path: str | Path) -> None:
        path = Path(path)
        if not path.is_file():
            raise FileNotFoundError(f"checkpoint {path} does not exist")
        data = path.read_bytes()
        what = f"{self.name} checkpoint"
        if not is_archive(data):
            raise corrupt_checkpoint(path, what, "not an array archive")
        tree = load_archive(data)
        if not isinstance(tree, dict) or tree.get("format") != self.format_tag:
            raise corrupt_checkpoint(path, what, f"format is not {self.format_tag!r}")
        if self.learner is None or tree.get("obs_dim") != self.obs_dim:
            raise ValueError(f"checkpoint {path} is of a network of {tree.get('obs_dim')} "
                             f"inputs; this {self.name} has {getattr(self, 'obs_dim', None)}")
        self.learner = Learner.restored(self.config, self.obs_dim, self.learner.online.layers[-1][0]
                                        .shape[0], None, tree)
        self.trials = int(tree["trials"])
        self.rng.bit_generator.state = tree["rng"]
