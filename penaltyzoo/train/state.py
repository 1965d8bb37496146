"""A training run's state.json: what it holds, a new run's, and its schema.

``stage`` goes ``created`` (the folder exists, no trial played yet) -> ``train`` -> ``eval`` ->
``done``.  ``keeper_ckpt`` and ``kicker_ckpt`` name the checkpoints (files in checkpoints/)
that the state commits, ``keeper_files`` the side files of the keeper's checkpoint (its replay
segments: :mod:`penaltyzoo.train.agent_checkpoint`), ``checksums`` the SHA-256 of all of them;
``settings`` the command-line settings the run was started with (``max_trials``), which a
resume keeps.
"""

from __future__ import annotations

from typing import Any, Literal

from pydantic import Field

from penaltyzoo.core.state_schema import CheckpointName, Sha256, StateModel

STATE_VERSION = 1
STAGES = ("created", "train", "eval", "done")


class PhaseState(StateModel):
    name: str
    trials: int = Field(ge=0)
    streak: int = Field(ge=0)
    best_streak: int = Field(ge=0)
    counted: int = Field(ge=0)
    recent: list[int]
    passed: bool
    failed: bool
    trials_to_criterion: int | None


class Settings(StateModel):
    max_trials: int | None = Field(None, ge=1)


class TrainingState(StateModel):
    version: Literal[1]
    stage: Literal[STAGES]  # type: ignore[valid-type]
    trial: int = Field(ge=0)
    phase_index: int = Field(ge=0)
    phases: list[PhaseState]
    eval_trials: int = Field(ge=0)
    wall_seconds: float | int
    keeper_ckpt: CheckpointName | None
    kicker_ckpt: CheckpointName | None
    kicker_stage: tuple[Literal["train", "eval"], int] | None = None
    interruptions: int = Field(ge=0)
    probes: dict[str, dict[str, Any]] = Field(default_factory=dict)
    failed_phase: str | None = None
    checksums: dict[CheckpointName, Sha256] = Field(default_factory=dict)
    keeper_files: list[CheckpointName] = Field(default_factory=list)
    settings: Settings = Settings()


def new_state(max_trials: int | None = None) -> dict[str, Any]:
    """The state of a run that has not played a trial yet."""
    return {"version": STATE_VERSION, "stage": "created", "trial": 0, "phase_index": 0,
            "phases": [], "eval_trials": 0, "wall_seconds": 0.0, "keeper_ckpt": None,
            "kicker_ckpt": None, "interruptions": 0, "checksums": {}, "keeper_files": [],
            "settings": {"max_trials": max_trials}}
