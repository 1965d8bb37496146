"""Experiment configs: TOML files in ``configs/``, validated on load.

A config names the environment (the options of :class:`penaltyzoo.envs.options.EnvOptions`), the
keeper (an agent spec and its arguments), and an ordered list of phases, each against a kicker,
with a promotion rule and a trial budget: one phase is plain training, several are the thesis's
transfer-learning curriculum.  An unknown key, a wrong type or an impossible value is an error
that names the key.  See ``configs/thesis-shaped.toml`` for a commented example.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Annotated, Any, Literal

from pydantic import (
    AfterValidator,
    BaseModel,
    ConfigDict,
    Field,
    StrictBool,
    StrictInt,
    ValidationError,
    field_validator,
    model_validator,
)

from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.core.shipped_configs import find_config
from penaltyzoo.core.toml import dump_toml, read_toml
from penaltyzoo.envs.aec import raw_env
from penaltyzoo.envs.options import check_env_keys
from penaltyzoo.play.agent import build_agent
from penaltyzoo.train.hooks import NO_HOOK, PHASE_HOOKS, hook_names, phase_hook

__all__ = [
    "RUN_NAME_PATTERN", "AgentSpec", "Carry", "Config", "EnvTable", "Evaluation", "Phase",
    "Promotion", "RunSettings", "TrainSettings", "check_env_keys", "check_kickers", "checked_env",
    "config_to_dict", "dump_toml", "format_validation_errors", "load_config", "parse_config",
]


# A config's ``env`` table (train and league configs alike): the keys of EnvOptions,
# render_mode excepted, checked here; the values are checked when the env is built
# (checked_env), as the checks that need the preset can only be made then.
EnvTable = Annotated[dict[str, Any], AfterValidator(check_env_keys)]


def checked_env(env_kwargs: Mapping[str, Any], where: str) -> raw_env:
    """The env a config describes, or a ValueError ``"<where>: env: <what is wrong>"``."""
    try:
        return raw_env(**env_kwargs)
    except (ValueError, TypeError) as err:
        raise ValueError(f"{where}: env: {err}") from None


# A run's name becomes its folder's (``<name>-seed<seed>`` under ``--runs``): a plain name,
# like a league member's, so that it cannot lead out of the runs root (no "/", no "..").
RUN_NAME_PATTERN = r"^[A-Za-z0-9_\-\[\],+][A-Za-z0-9_.\-\[\],+]*$"


class _Strict(BaseModel):
    # counts and switches are StrictInt / StrictBool: a TOML true, "40" or 1e11 is refused by
    # name, never taken as 1, 40 or 100000000000
    model_config = ConfigDict(extra="forbid", frozen=True)


class AgentSpec(_Strict):
    """``spec``: a registered name or ``module:Class``; ``args``: its keyword arguments."""

    spec: str = Field(min_length=1)
    args: dict[str, Any] = Field(default_factory=dict)


class Promotion(_Strict):
    """When a phase is passed.

    ``streak``: ``k`` trials in a row whose outcome is in ``counts`` (the thesis: 25 saves; its
    published code counted every trial that was not a goal: ``counts = ["save", "parried",
    "post", "wide", "stopped", "timeout"]``).  ``rate``: a share of ``counts`` outcomes of at least
    ``rate`` over the last ``window`` trials.  ``never``: train for the whole budget.
    """

    rule: Literal["streak", "rate", "never"] = "streak"
    k: StrictInt = Field(25, ge=1)
    counts: tuple[str, ...] = ("save",)
    rate: float = Field(0.9, gt=0.0, le=1.0)
    window: StrictInt = Field(100, ge=1)

    @field_validator("counts")
    @classmethod
    def _outcomes(cls, value: tuple[str, ...]) -> tuple[str, ...]:
        bad = [v for v in value if v not in OUTCOMES]
        if bad or not value:
            raise ValueError(f"counts must be outcomes from {list(OUTCOMES)}, got {list(value)}")
        return value


class Carry(_Strict):
    """What a phase hands to the next besides the network weights (always carried)."""

    replay: StrictBool = True
    exploration: StrictBool = True


class Phase(_Strict):
    """One stage of training against one kicker.

    ``remedy`` names a phase hook (:mod:`penaltyzoo.train.hooks`) run before the phase.
    ``"weak_side"`` is the thesis's remedy (section 4.2.1): before the phase the keeper plays
    ``probe_trials`` greedy trials against the previous phase's kicker, its weak side is
    measured (side_bias; the lower save rate where the test is not significant), and the
    phase's kicker is built with ``side`` set to it (e.g. the ``corner`` kicker).
    """

    name: str = Field(min_length=1)
    kicker: AgentSpec
    promotion: Promotion = Promotion()
    max_trials: StrictInt = Field(10_000, ge=1)
    carry: Carry = Carry()
    remedy: str = NO_HOOK
    probe_trials: StrictInt = Field(200, ge=10)

    @field_validator("remedy")
    @classmethod
    def _known_hook(cls, value: str) -> str:
        if value != NO_HOOK and value not in PHASE_HOOKS:
            raise ValueError(f"unknown remedy {value!r}; valid: {', '.join(hook_names())}")
        return value


class Evaluation(_Strict):
    """The final greedy evaluation: against the last phase's kicker unless ``kicker`` is given."""

    trials: StrictInt = Field(1000, ge=0)
    kicker: AgentSpec | None = None


class RunSettings(_Strict):
    checkpoint_every: StrictInt = Field(250, ge=1)   # trials between checkpoints
    flush_every: StrictInt = Field(200, ge=1)        # trials between Parquet parts
    tensorboard: StrictBool = True                   # curves in RUN_DIR/tensorboard


class TrainSettings(_Strict):
    """How the trials are played.  ``envs``: games played at once, 1 (the default) the scalar
    env one trial at a time; more plays them on the batched engine
    (:mod:`penaltyzoo.train.batched`), the keeper acting for all games with one call a cycle
    (it needs ``act_batch``: the DQN keepers have it) and learning from the trials in order;
    the records, checkpoints and summary are the scalar run's.  ``eval_envs``: the same for
    the final greedy evaluation (default ``envs``), whose records do not depend on it (a
    greedy keeper plays trial t alike in any game).  A phase's ``remedy`` probes are still
    played one at a time."""

    envs: StrictInt = Field(1, ge=1, le=4096, description="games trained at once (1: scalar)")
    eval_envs: StrictInt | None = Field(None, ge=1, le=4096,
                                        description="games evaluated at once (default: envs)")


class Config(_Strict):
    name: str = Field(min_length=1, pattern=RUN_NAME_PATTERN)
    description: str = ""
    seed: StrictInt = Field(0, ge=0)
    env: EnvTable = Field(default_factory=dict)
    keeper: AgentSpec
    phases: tuple[Phase, ...] = Field(min_length=1)
    evaluation: Evaluation = Evaluation()
    run: RunSettings = RunSettings()
    # absent from a config that does not set it, so that its resolved config.toml is unchanged
    train: TrainSettings | None = None

    @model_validator(mode="after")
    def _unique_phase_names(self) -> Config:
        names = [p.name for p in self.phases]
        if len(set(names)) != len(names):
            raise ValueError(f"phase names must be unique, got {names}")
        hook = phase_hook(self.phases[0].remedy)
        if hook is not None and hook.needs_previous_phase:
            raise ValueError("phases.0.remedy: the first phase has no earlier phase to probe")
        return self

    @property
    def envs(self) -> int:
        """Games played at once (``[train] envs``; 1 without a ``[train]`` table)."""
        return 1 if self.train is None else self.train.envs

    @property
    def eval_envs(self) -> int:
        """Games evaluated at once (``[train] eval_envs``, default ``envs``)."""
        return self.envs if self.train is None or self.train.eval_envs is None else (
            self.train.eval_envs)

    def eval_kicker(self) -> AgentSpec:
        return self.evaluation.kicker or self.phases[-1].kicker


def check_kickers(cfg: Config, env: raw_env) -> None:
    """Build every kicker a config names once in ``env``: a bad spec or argument is a
    ValueError naming its key (``phases.<i>.kicker``, ``evaluation.kicker``)."""
    specs = [p.kicker for p in cfg.phases] + [cfg.eval_kicker()]
    for i, spec in enumerate(specs):
        try:
            build_agent(spec.spec, "kicker", env, 0, **spec.args)
        except (ValueError, TypeError) as err:
            where = f"phases.{i}.kicker" if i < len(cfg.phases) else "evaluation.kicker"
            raise ValueError(f"{where}: {err}") from None


def format_validation_errors(err: ValidationError) -> str:
    """A pydantic error as one line per bad key: ``  phases.0.max_trials: <message>``."""
    errors = err.errors()
    locs = [tuple(e["loc"]) for e in errors]
    lines = []
    for e in errors:
        loc = tuple(e["loc"])
        if e["type"] == "too_short" and any(o[:len(loc)] == loc and o != loc for o in locs):
            continue        # a list emptied by its bad items' errors, already listed
        key = ".".join(str(p) for p in e["loc"]) or "(top level)"
        msg = e["msg"]
        if e["type"] == "extra_forbidden":
            msg = "unknown key"
        lines.append(f"  {key}: {msg}")
    return "\n".join(lines)


def parse_config(data: Mapping[str, Any], source: str = "<config>") -> Config:
    """Validate a config dict (as read from TOML) and check that its env can be built."""
    if "keeper" not in data and ("keepers" in data or "kickers" in data):
        raise ValueError(f"{source} is a league config (keepers and kickers, no keeper and "
                         f"phases): run it with `penaltyzoo league {source}`")
    try:
        cfg = Config.model_validate(dict(data))
    except ValidationError as err:
        raise ValueError(f"invalid config {source}:\n{format_validation_errors(err)}") from None
    checked_env(cfg.env, f"invalid config {source}").close()
    return cfg


def load_config(path: str | Path, overrides: Mapping[str, Any] | None = None) -> Config:
    """Read and validate a TOML config (a path, or a shipped config's name: ``beyond-shaped``);
    ``overrides`` replace top-level keys (e.g. seed)."""
    path = find_config(path, "config")
    data = read_toml(path, "config")
    data.update(overrides or {})
    return parse_config(data, str(path))


def config_to_dict(cfg: Config) -> dict[str, Any]:
    return cfg.model_dump(mode="json", exclude_none=True)
