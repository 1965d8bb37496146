"""The protocol every keeper and kicker implements, and how agents are named by a spec.

An agent is any object with the methods of :class:`Agent`.  The runner calls them in this order
for each trial::

    agent.act(observation, info)                  # each time it is the agent's turn
    agent.learn(obs, action, reward, next_obs,    # after each of its actions, once the outcome
                terminated, truncated)            # of that action is known
    agent.end_trial(record)                       # with the finished trial's record (a dict)

``setup(context)`` is called once before the first trial, with the spaces and the physics preset;
``train(False)`` switches exploration and learning off for evaluation.  A frozen player may also
act on many games at once, ``act_batch(observations, infos)`` (a kicker: or ``shots(n)``), which
the batched engine's evaluations use (:mod:`penaltyzoo.play.batch_match`); it is optional.
:class:`BaseAgent` gives every method a sensible default, so a scripted kicker only writes
``act``.

A spec names an agent: a registered short name (``spread``, ``oracle``, ``dqn``...) or
``module:Class``, with keyword arguments given apart.  Registered names come from the entry-point
groups ``penaltyzoo.kickers`` and ``penaltyzoo.keepers`` (the built-in players, the
repository's ``agents/`` installed as ``penaltyzoo.agents``, are declared there too, which is how
this package finds them without importing them) and from :func:`register`.  A spec written with
the players' old top-level name (``agents.keepers:OracleKeeper``) still loads, with a
``DeprecationWarning``, until the next release.
"""

from __future__ import annotations

import functools
import inspect
import json
from collections.abc import Callable, Mapping
from dataclasses import dataclass, field
from pathlib import Path
from typing import Any, Protocol, runtime_checkable

import gymnasium as gym
import numpy as np
from pettingzoo import AECEnv

from penaltyzoo.core.files import atomic_write_text  # public here too: agents save with it
from penaltyzoo.core.registry import Registry
from penaltyzoo.envs.actions import Action
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.observations import SignedPermutation

__all__ = [
    "REQUIRED_METHODS", "ROLES", "Agent", "AgentContext", "BaseAgent", "Factories",
    "agent_context", "atomic_write_text", "build_agent", "corrupt_checkpoint", "instantiate",
    "make_agent", "read_json_checkpoint",
    "agent_registry", "player_env", "register", "registered_names", "resolve",
]

ROLES = ("keeper", "kicker")
REQUIRED_METHODS = ("act", "learn", "end_trial", "setup", "train", "save", "load")


@dataclass(frozen=True)
class AgentContext:
    """What an agent is told about the game before it plays."""

    role: str
    observation_space: gym.Space
    action_space: gym.Space
    preset: Any                      # physics.Preset: the numbers of the simulator
    env_config: Mapping[str, Any] = field(default_factory=dict)  # the env's keyword arguments
    seed: int = 0
    # The action table of each role (discrete sets; empty for a continuous one).
    keeper_actions: tuple[Action, ...] = ()
    kicker_actions: tuple[Action, ...] = ()
    # The pitch is left-right symmetric.  mirror_observation(obs) is the observation of the
    # reflected state, as an explicit signed permutation of the features; mirror_action[a] the
    # reflected action (discrete sets only).  None where there is no reflection.
    mirror_observation: SignedPermutation | None = None
    mirror_action: tuple[int, ...] | None = None


@runtime_checkable
class Agent(Protocol):
    """A keeper or a kicker."""

    name: str

    def setup(self, context: AgentContext) -> None: ...

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any: ...

    def learn(
        self,
        observation: np.ndarray,
        action: Any,
        reward: float,
        next_observation: np.ndarray,
        terminated: bool,
        truncated: bool,
    ) -> None: ...

    def end_trial(self, record: Mapping[str, Any]) -> None: ...

    def train(self, mode: bool = True) -> None: ...

    def save(self, path: str | Path) -> None: ...

    def load(self, path: str | Path) -> None: ...


class BaseAgent:
    """Defaults for every method of :class:`Agent`: acts randomly, learns nothing, saves nothing."""

    name = "agent"
    role = ""

    def __init__(self) -> None:
        self.context: AgentContext | None = None
        self.training = True
        self.rng = np.random.default_rng(0)

    def setup(self, context: AgentContext) -> None:
        self.context = context
        self.rng = np.random.default_rng(context.seed)

    def act(self, observation: np.ndarray, info: Mapping[str, Any]) -> Any:
        assert self.context is not None, f"{self.name}: setup() was not called"
        space = self.context.action_space
        if isinstance(space, gym.spaces.Discrete):
            return int(self.rng.integers(space.n))
        return self.rng.uniform(space.low, space.high).astype(space.dtype)

    def learn(self, observation, action, reward, next_observation, terminated, truncated) -> None:
        return None

    def end_trial(self, record: Mapping[str, Any]) -> None:
        return None

    def train(self, mode: bool = True) -> None:
        self.training = mode

    def new_phase(self, carry_replay: bool = True, carry_exploration: bool = True) -> None:
        """A curriculum moved on; learners may forget their replay or restart exploring."""
        return None

    def save(self, path: str | Path) -> None:
        """A scripted agent's state is its random generator: enough to resume a run exactly.
        Learners override this with their weights and the rest."""
        payload = {"format": "penaltyzoo-agent-rng", "name": self.name,
                   "rng": self.rng.bit_generator.state}
        atomic_write_text(Path(path), json.dumps(payload))

    def load(self, path: str | Path) -> None:
        what = f"{self.name} checkpoint"
        payload = read_json_checkpoint(path, "penaltyzoo-agent-rng", what)
        try:
            self.rng.bit_generator.state = payload["rng"]
        except (ValueError, KeyError, TypeError, AttributeError) as err:
            raise corrupt_checkpoint(path, what, err) from None


def corrupt_checkpoint(path: str | Path, what: str, reason: object) -> ValueError:
    """The error for a checkpoint that cannot be used, naming the file and what it should be."""
    return ValueError(f"checkpoint {path} is corrupt or not a {what}: {reason}")


def read_json_checkpoint(path: str | Path, format_tag: str, what: str) -> dict[str, Any]:
    """A JSON checkpoint's payload: ``FileNotFoundError`` if there is no file, the
    :func:`corrupt_checkpoint` error if it is not JSON or carries another format tag."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint {path} does not exist")
    try:
        payload = json.loads(path.read_text(encoding="utf-8"))
    except (ValueError, UnicodeDecodeError) as err:
        raise corrupt_checkpoint(path, what, err) from None
    if not isinstance(payload, dict) or payload.get("format") != format_tag:
        tag = payload.get("format") if isinstance(payload, dict) else None
        raise corrupt_checkpoint(path, what, f"format tag {tag!r}, expected {format_tag!r}")
    return payload


# --------------------------------------------------------------------------- the registry


def _factory(role: str) -> Callable[[str, object], Callable[..., Any]]:
    """The registry's check: a spec must name a class that implements the protocol, checked
    before anything is called (``os:system`` names a function: refused, never run)."""

    def check(name: str, obj: object) -> Callable[..., Any]:
        if not inspect.isclass(obj):
            what = "function" if callable(obj) else type(obj).__name__
            raise TypeError(f"{role} spec {name!r} names a {what} ({obj!r}), not an agent "
                            "class; a spec must name a class with the agent protocol "
                            "(subclass penaltyzoo.BaseAgent)")
        missing = [m for m in REQUIRED_METHODS if not callable(getattr(obj, m, None))]
        if missing:
            raise TypeError(
                f"{role} spec {name!r}: {obj.__qualname__} does not implement the agent "
                f"protocol (missing {', '.join(missing)}); subclass penaltyzoo.BaseAgent")
        return obj  # type: ignore[return-value]

    return check


# The built-in players' top-level name before they were installed under the package: specs
# written with it (configs, run folders, league states) load for one more release, with a
# DeprecationWarning.
RENAMED_MODULES = {"agents": "penaltyzoo.agents"}

_REGISTRIES: dict[str, Registry[Callable[..., Any]]] = {
    role: Registry(role, f"penaltyzoo.{role}s", check=_factory(role), allow_module_path=True,
                   listing=f"registered {role}s", renamed_modules=RENAMED_MODULES)
    for role in ROLES
}


def agent_registry(role: str) -> Registry[Callable[..., Any]]:
    """The registry of ``role``'s players (entry-point group ``penaltyzoo.<role>s``)."""
    _check_role(role)
    return _REGISTRIES[role]


def register(role: str, name: str, factory: Callable[..., Any]) -> None:
    """Register ``factory`` (usually a class) under a short ``name`` for ``role``."""
    agent_registry(role).register(name, factory, replace=True)


def _check_role(role: str) -> None:
    if role not in ROLES:
        raise ValueError(f"role must be one of {list(ROLES)}, got {role!r}")


def registered_names(role: str) -> list[str]:
    """Every short name a spec may use for ``role``."""
    return agent_registry(role).names()


def resolve(spec: str, role: str) -> Callable[..., Any]:
    """The factory a spec names (a registered name, ``module:Class``, or a registered name that
    takes an argument, a colon and the argument: ``league:RUN_DIR``), or a ``ValueError`` that
    lists the valid names."""
    registry = agent_registry(role)
    if not isinstance(spec, str) or not spec:
        raise ValueError(f"{role} spec must be a non-empty string, got {spec!r}")
    return registry.get(spec)


def player_env(spec: str, role: str, **kwargs: Any) -> dict[str, Any] | None:
    """The env keyword arguments the player a spec names was made for, if its class says so
    with a ``env_of(**arguments)`` classmethod (a league's Nash mixture plays only in its
    league's env); None for every other player."""
    factory = resolve(spec, role)
    bound: dict[str, Any] = {}
    if isinstance(factory, functools.partial):       # name:argument
        factory, bound = factory.func, dict(factory.keywords)
    env_of = getattr(factory, "env_of", None)
    return None if env_of is None else dict(env_of(**bound, **kwargs))


def make_agent(spec: str, role: str, **kwargs: Any) -> Agent:
    """Build the agent a spec names, with keyword arguments, and check it keeps the protocol."""
    return instantiate(resolve(spec, role), spec, role, kwargs)


def instantiate(factory: Callable[..., Any], spec: str, role: str, kwargs: Mapping[str, Any]
                ) -> Agent:
    """:func:`make_agent` from the factory ``spec`` resolves to (a class with the protocol's
    methods, as :func:`resolve` returns it)."""
    try:
        agent = factory(**kwargs)
    except TypeError as err:
        raise ValueError(f"{role} spec {spec!r}: bad keyword arguments {dict(kwargs)}: {err}"
                         ) from err
    if not isinstance(agent, Agent):
        missing = [m for m in REQUIRED_METHODS if not callable(getattr(agent, m, None))]
        raise TypeError(
            f"{role} spec {spec!r} made a {type(agent).__qualname__}, which does not implement "
            f"the agent protocol (missing {', '.join(missing) or 'name'})"
        )
    return agent


class Factories:
    """:func:`resolve`, remembered for one job: a batch of evaluations builds the same few
    players many times, and each resolve of an installed player reads every installed
    package's entry points (tens of milliseconds)."""

    def __init__(self) -> None:
        self.found: dict[tuple[str, str], Callable[..., Any]] = {}

    def __call__(self, spec: str, role: str) -> Callable[..., Any]:
        key = (spec, role)
        if key not in self.found:
            self.found[key] = resolve(spec, role)
        return self.found[key]


def agent_context(env: AECEnv, role: str, seed: int = 0) -> AgentContext:
    """What an agent of ``role`` is told about a penalty env (``penaltyzoo.env()`` or
    ``raw_env``, wrapped or not): the env's descriptions of the two roles
    (:meth:`~penaltyzoo.envs.aec.raw_env.describe`) in the agent's terms."""
    _check_role(role)
    if not (isinstance(env, AECEnv) and isinstance(env.unwrapped, raw_env)):
        raise TypeError(f"agents are set up against a penaltyzoo env (penaltyzoo.env() or "
                        f"raw_env, wrapped or not), got {type(env).__qualname__}")
    raw = env.unwrapped
    own, keeper, kicker = raw.describe(role), raw.describe("keeper"), raw.describe("kicker")
    return AgentContext(
        role=role,
        observation_space=own.observation_space,
        action_space=own.action_space,
        preset=own.preset,
        env_config=dict(own.config),
        seed=int(seed),
        keeper_actions=keeper.actions,
        kicker_actions=kicker.actions,
        mirror_observation=own.observation_mirror,
        mirror_action=own.action_mirror,
    )


def build_agent(spec: str, role: str, env: Any, seed: int = 0, **kwargs: Any) -> Agent:
    """make_agent, then setup against ``env``: the one call runners and views use."""
    agent = make_agent(spec, role, **kwargs)
    agent.setup(agent_context(env, role, seed))
    return agent
