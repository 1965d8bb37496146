"""The schema of a league's state.json: checked before a resumed league trusts it.

Strict types for what the coordinator reads back (members, learners, counters, checkpoint names
and their SHA-256); the tables it only carries forward (ratings, payoffs, statistics, what a
meta-strategy notes) are checked as objects, and keys a later version adds are allowed at the
top level, so a state written by this version always fits.
"""

from __future__ import annotations

from typing import Any, Literal, get_args

from pydantic import ConfigDict, Field

from penaltyzoo.core.state_schema import CheckpointName, Sha256, StateModel

__all__ = ["STAGES", "LeagueStateSchema", "Stage"]

Population = Literal["keeper", "kicker"]
# where a league stands: training generations, the closing evaluations (and refinement rounds)
# after the last one, or finished
Stage = Literal["train", "final", "done"]
STAGES: tuple[str, ...] = get_args(Stage)


class EntryState(StateModel):
    name: str
    population: Population
    spec: str
    args: dict[str, Any]
    checkpoint: CheckpointName | None
    source: str
    version: int | None = Field(ge=0)
    generation: int = Field(ge=0)
    in_pool: bool = True


class LearnerState(StateModel):
    name: str
    population: Population
    version: int = Field(ge=0)
    checkpoint: CheckpointName
    initial: CheckpointName
    setup_seed: int


class LeagueStateSchema(StateModel):
    model_config = ConfigDict(strict=True, extra="allow")

    version: int
    kind: Literal["league"]
    stage: Stage
    generation: int = Field(ge=0)
    trial: int = Field(ge=0)
    entries: list[EntryState]
    learners: list[LearnerState]
    ratings: dict[str, Any]
    win_rates: dict[str, dict[str, Any]]
    payoff: dict[str, Any]
    learner_stats: dict[str, Any]
    wall_seconds: float | int
    interruptions: int = Field(ge=0)
    pending: list[Any]
    checksums: dict[CheckpointName, Sha256] = {}
    # psro learners: the mixture each trained against, by generation (written once there is one)
    training_mixtures: dict[str, list[dict[str, Any]]] = {}
    closing_rounds: int = Field(0, ge=0)     # written from the first closing round on
    # checkpoint -> its side files (replay segments), written once a checkpoint has any
    checkpoint_files: dict[CheckpointName, list[CheckpointName]] = {}
