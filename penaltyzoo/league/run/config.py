"""League configs: TOML files like ``configs/league-small.toml``, validated on load.

A league is two populations, keepers and kickers.  Each member is an agent spec
(:class:`penaltyzoo.train.config.AgentSpec`) with a name; a member with ``learner = true``
trains, and frozen copies of it (snapshots) join its population on a schedule.  The other
members are fixed entries: scripted agents, or trained ones loaded from a ``checkpoint``.

A generation is, for each learner, ``matches_per_generation`` matches of ``trials_per_match``
trials against opponents the matchmaker draws; every pair of frozen entries is evaluated once
over ``eval_trials`` trials for the payoff matrix, and, with ``refine_trials``, the pairs where
its Nash mixture stands again until each holds that many (:mod:`penaltyzoo.league.run.refinement`).
Errors name the key and the valid choices.
"""

from __future__ import annotations

from collections.abc import Mapping
from pathlib import Path
from typing import Any, Literal

from pydantic import (
    BaseModel,
    ConfigDict,
    Field,
    StrictBool,
    StrictInt,
    ValidationError,
    field_validator,
    model_validator,
)

from penaltyzoo.core.shipped_configs import find_config
from penaltyzoo.core.toml import read_toml
from penaltyzoo.envs.scenarios import SCENARIO_REGISTRY, scenario_env
from penaltyzoo.league.run.meta_strategy import META_STRATEGIES
from penaltyzoo.league.workers.backends import BACKENDS, DEFAULT_TASK_TIMEOUT
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.batch_acting import ENGINES
from penaltyzoo.train.config import (
    RUN_NAME_PATTERN,
    AgentSpec,
    EnvTable,
    checked_env,
    format_validation_errors,
)

RATING_MODELS = ("PlackettLuce", "BradleyTerryFull", "BradleyTerryPart",
                 "ThurstoneMostellerFull", "ThurstoneMostellerPart")


class _Strict(BaseModel):
    # counts and switches are StrictInt / StrictBool (as in train/config.py): a TOML true,
    # "40" or 1e11 is refused, not read as 1 or 40
    model_config = ConfigDict(extra="forbid", frozen=True)


class Matchmaking(_Strict):
    """How a learner's opponents are drawn, match by match, in these proportions:

    ``self_play``: the latest weights of a main learner of the other population;
    ``uniform``: an entry of the other population's pool, uniformly;
    ``pfsp``: prioritised fictitious self-play over the pool, weighted by ``pfsp_weighting`` of
    the learner's win rate ``x`` against each entry (over its last ``pfsp_window`` matches with
    it; 0.5 before the first): AlphaStar's ``hard`` = ``(1 - x)^pfsp_p`` or ``variance`` =
    ``x (1 - x)``.  Modes with no candidate are dropped and the rest renormalised.

    ``meta_strategy``: ``pfsp`` draws by these proportions; ``self_play`` (latest against
    latest), ``fictitious`` (uniform over the pool) and ``psro`` (the pool's Nash mixture in the
    payoff matrix) ignore them (:mod:`penaltyzoo.league.run.meta_strategy`).
    """

    meta_strategy: Literal[META_STRATEGIES] = "pfsp"  # type: ignore[valid-type]

    self_play: float = Field(0.5, ge=0.0)
    uniform: float = Field(0.0, ge=0.0)
    pfsp: float = Field(0.5, ge=0.0)
    pfsp_weighting: Literal["hard", "variance"] = "hard"
    pfsp_p: float = Field(2.0, gt=0.0)
    pfsp_window: StrictInt = Field(20, ge=1)

    @model_validator(mode="after")
    def _some_mode(self) -> Matchmaking:
        if self.self_play + self.uniform + self.pfsp <= 0:
            raise ValueError("matchmaking: self_play, uniform and pfsp must not all be 0")
        return self


class Snapshots(_Strict):
    """When a learner is copied into its population as a frozen entry: every ``every``
    generations (0: never on a schedule), whenever it won at least ``win_rate`` of its trials
    in a generation (beat its current opponents by that margin), and always at the start
    (``initial``) and at the end."""

    every: StrictInt = Field(2, ge=0)
    win_rate: float | None = Field(None, gt=0.0, le=1.0)
    initial: StrictBool = True


class Member(AgentSpec):
    """One member of a population: an agent spec with a name.

    ``learner``: it trains; ``role`` ``main`` (matchmaking as configured) or ``exploiter``
    (plays only the latest main learners of the other population, unless ``opponents`` says
    otherwise).  ``opponents``: names of the other population's members to play, and no one
    else (a fixed entry, or a learner meaning its latest weights).  ``in_pool = false``: its
    snapshots are evaluated but never drawn as training opponents (a held-out comparison).
    A fixed entry with ``in_pool = false`` is a probe: evaluated, never trained against.
    ``reset_on_snapshot``: start again from the initial weights after each snapshot (AlphaStar's
    exploiters).  ``checkpoint``: weights to start from (a learner) or to play with (a fixed
    entry), e.g. a ``penaltyzoo train`` run's.  ``trials_per_match``: this learner's, instead
    of the league's (a learner on batched games, ``deep-keeper``, plays many more).
    """

    name: str = Field(min_length=1, pattern=r"^[A-Za-z0-9_.\-\[\],+]+$")
    learner: StrictBool = False
    role: Literal["main", "exploiter"] = "main"
    opponents: tuple[str, ...] = ()
    in_pool: StrictBool = True
    reset_on_snapshot: StrictBool = False
    checkpoint: str | None = None
    matchmaking: Matchmaking | None = None     # this learner's own, instead of the league's
    snapshots: Snapshots | None = None         # this learner's own, instead of the league's
    trials_per_match: StrictInt | None = Field(None, ge=1)   # this learner's own

    @model_validator(mode="after")
    def _learner_only(self) -> Member:
        if not self.learner:
            for key in ("opponents", "matchmaking", "snapshots", "trials_per_match"):
                if getattr(self, key):
                    raise ValueError(f"member {self.name!r}: {key} is for learners only "
                                     "(set learner = true)")
            if self.reset_on_snapshot or self.role != "main":
                raise ValueError(f"member {self.name!r}: role and reset_on_snapshot are for "
                                 "learners only (set learner = true)")
        return self


class LeagueSettings(_Strict):
    generations: StrictInt = Field(10, ge=1)
    matches_per_generation: StrictInt = Field(4, ge=1)   # per learner
    trials_per_match: StrictInt = Field(50, ge=1)
    eval_trials: StrictInt = Field(100, ge=1)            # per pair of frozen entries
    # the Nash support's pairs are evaluated again, eval_trials at a time, until each holds
    # this many trials (0: never; penaltyzoo.league.run.refinement)
    refine_trials: StrictInt = Field(0, ge=0)
    # every discrete shot of the env as a held-out fixed kicker ("shot[+22.6,100]"), so each
    # keeper's save rate against any pure shot, and hence its guaranteed one, can be read off
    probe_shots: StrictBool = False


class Ratings(_Strict):
    """OpenSkill, updated trial by trial as each match is applied.  A learner's skill drifts by
    ``tau`` per rated match; a frozen entry's does not (tau = 0: its uncertainty only shrinks)."""

    model: Literal[RATING_MODELS] = "PlackettLuce"  # type: ignore[valid-type]
    tau: float = Field(0.3, ge=0.0)
    top_k: StrictInt = Field(5, ge=1)


class Run(_Strict):
    """How the league runs; none of it changes the results."""

    backend: Literal[BACKENDS] = "local"  # type: ignore[valid-type]
    workers: StrictInt = Field(2, ge=1)
    ray_address: str | None = None
    max_retries: StrictInt = Field(3, ge=0)             # re-runs of a task whose worker died
    # seconds a task may run before it is stopped as hung (league/workers/backends.py)
    task_timeout: float = Field(DEFAULT_TASK_TIMEOUT, gt=0)
    summary_every: StrictInt = Field(1, ge=1)           # generations between printed summaries
    flush_every: StrictInt = Field(2000, ge=1)          # trial records between Parquet parts
    tensorboard: StrictBool = True                      # curves in RUN_DIR/tensorboard
    # where evaluation matches play: the AEC env (the reference the goldens pin, bit for bit)
    # or the batched engine (the same outcomes for scripted players, floats to 1e-9 m; ~10x)
    engine: Literal[ENGINES] = "scalar"  # type: ignore[valid-type]


class Report(_Strict):
    """``scenario_check_trials`` > 0 adds the scripted measurement of the scenario
    (:func:`penaltyzoo.league.game.scenario_check.check_scenario`) to the report."""

    scenario_check_trials: StrictInt = Field(0, ge=0)


class LeagueConfig(_Strict):
    name: str = Field(min_length=1, pattern=RUN_NAME_PATTERN)
    description: str = ""
    seed: StrictInt = Field(0, ge=0)
    scenario: str | None = None        # a penaltyzoo.envs.scenarios name; env keys override it
    env: EnvTable = Field(default_factory=dict)
    keepers: tuple[Member, ...] = Field(min_length=1)
    kickers: tuple[Member, ...] = Field(min_length=1)
    league: LeagueSettings = LeagueSettings()
    matchmaking: Matchmaking = Matchmaking()
    snapshots: Snapshots = Snapshots()
    ratings: Ratings = Ratings()
    run: Run = Run()
    report: Report = Report()

    @field_validator("scenario")
    @classmethod
    def _scenario(cls, value: str | None) -> str | None:
        if value is not None:
            SCENARIO_REGISTRY.get(value)        # a ValueError naming the valid scenarios
        return value

    @model_validator(mode="after")
    def _members(self) -> LeagueConfig:
        names = [m.name for m in (*self.keepers, *self.kickers)]
        repeated = sorted({n for n in names if names.count(n) > 1})
        if repeated:
            raise ValueError(f"member names must be unique across keepers and kickers; "
                             f"repeated: {repeated}")
        if not any(m.learner for m in (*self.keepers, *self.kickers)):
            raise ValueError("a league needs at least one member with learner = true")
        for own, other in (("keepers", "kickers"), ("kickers", "keepers")):
            others = {m.name: m for m in getattr(self, other)}
            for m in getattr(self, own):
                bad = [o for o in m.opponents if o not in others]
                if bad:
                    raise ValueError(f"{own} member {m.name!r}: opponents {bad} are not "
                                     f"{other}; valid: {', '.join(others)}")
                if m.learner and m.role == "exploiter" and not m.opponents and not any(
                        o.learner and o.role == "main" for o in others.values()):
                    raise ValueError(f"{own} member {m.name!r} is an exploiter, but the "
                                     f"{other} have no main learner to exploit; give it "
                                     "opponents")
        return self

    def resolved_env(self) -> dict[str, Any]:
        """The env keyword arguments: the scenario's, then ``env`` on top."""
        return scenario_env(self.scenario, self.env) if self.scenario else dict(self.env)

    def members(self, population: str) -> tuple[Member, ...]:
        return self.keepers if population == "keeper" else self.kickers

    def member(self, name: str) -> Member:
        for m in (*self.keepers, *self.kickers):
            if m.name == name:
                return m
        raise KeyError(f"no member {name!r}; members: "
                       f"{', '.join(m.name for m in (*self.keepers, *self.kickers))}")

    def matchmaking_of(self, name: str) -> Matchmaking:
        """Member ``name``'s own matchmaking, else the league's."""
        return self.member(name).matchmaking or self.matchmaking

    def snapshots_of(self, name: str) -> Snapshots:
        """Member ``name``'s own snapshot schedule, else the league's."""
        return self.member(name).snapshots or self.snapshots


def parse_league_config(data: Mapping[str, Any], source: str = "<league config>"
                        ) -> LeagueConfig:
    """Validate a league config dict and check that its env and every member can be built."""
    if "keepers" not in data and ("keeper" in data or "phases" in data):
        raise ValueError(f"{source} is a training config (a keeper and phases, no keepers and "
                         f"kickers): run it with `penaltyzoo train {source}`")
    try:
        cfg = LeagueConfig.model_validate(dict(data))
    except ValidationError as err:
        raise ValueError(f"invalid league config {source}:\n"
                         f"{format_validation_errors(err)}") from None
    env = checked_env(cfg.resolved_env(), f"invalid league config {source}")
    if cfg.league.probe_shots and not env.kicker_action_table:
        raise ValueError(f"invalid league config {source}: league.probe_shots needs a discrete "
                         "set of shots: env.kicker_actions = 'aim'")
    for population, members in (("keeper", cfg.keepers), ("kicker", cfg.kickers)):
        for m in members:
            try:
                agent = build_agent(m.spec, population, env, 0, **m.args)
                if m.checkpoint is not None:
                    agent.load(m.checkpoint)
            except (ValueError, TypeError, FileNotFoundError) as err:
                raise ValueError(f"invalid league config {source}: {population}s member "
                                 f"{m.name!r}: {err}") from None
    env.close()
    return cfg


def load_league_config(path: str | Path, overrides: Mapping[str, Any] | None = None
                       ) -> LeagueConfig:
    """Read and validate a league TOML (a path, or a shipped config's name: ``league-small``);
    ``overrides`` replace top-level keys (e.g. seed)."""
    path = find_config(path, "league config")
    data = read_toml(path, "league config")
    for key, value in (overrides or {}).items():
        if isinstance(value, Mapping) and isinstance(data.get(key), Mapping):
            data[key] = {**data[key], **value}
        else:
            data[key] = value
    return parse_league_config(data, str(path))
