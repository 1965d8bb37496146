"""A league's state, typed: :class:`LeagueState` holds what state.json holds, checked against
its schema (:mod:`penaltyzoo.league.run.state_schema`) when read and written back key for key.

Here, apart from the config and the coordinator, so that what reads a league's state (metrics,
progress, curves) may name its type without an import circle.
"""

from __future__ import annotations

from collections.abc import Mapping
from dataclasses import asdict, dataclass, field
from typing import Any

from pydantic import ValidationError

from penaltyzoo.league.run.entries import Entry, Learner
from penaltyzoo.league.run.matchmaking import WinRates
from penaltyzoo.league.run.ratings import Ratings
from penaltyzoo.league.run.state_schema import LeagueStateSchema, Stage

STATE_VERSION = 1

Payoff = dict[str, dict[str, list[int]]]     # keeper -> kicker -> [trials, saves]


@dataclass
class LeagueState:
    """The league as it stands, typed: what state.json holds (:class:`LeagueStateSchema` checks
    it), with the entries, learners, ratings and win rates as the objects that change during a
    generation.  :meth:`to_dict` gives state.json back, key for key."""

    stage: Stage = "train"
    generation: int = 0
    trial: int = 0
    entries: list[Entry] = field(default_factory=list)
    learners: list[Learner] = field(default_factory=list)
    ratings: Ratings = field(default_factory=Ratings)
    win_rates: dict[str, WinRates] = field(default_factory=dict)
    payoff: Payoff = field(default_factory=dict)
    pending: list[list[str]] = field(default_factory=list)      # frozen pairs to evaluate
    learner_stats: dict[str, Any] = field(default_factory=dict)
    wall_seconds: float = 0.0
    interruptions: int = 0
    checksums: dict[str, str] = field(default_factory=dict)     # checkpoint -> SHA-256
    # psro learners: [{"generation": g, "mixture": {entry: weight}}, ...]
    training_mixtures: dict[str, list[dict[str, Any]]] = field(default_factory=dict)
    closing_rounds: int = 0
    # checkpoint -> the side files it needs beside it (a DQN learner's replay segments)
    checkpoint_files: dict[str, list[str]] = field(default_factory=dict)
    extra: dict[str, Any] = field(default_factory=dict)   # keys a later version added: kept

    @classmethod
    def from_dict(cls, data: dict[str, Any], windows: Mapping[str, int]) -> LeagueState:
        """The state of state.json ``data``, checked against the schema (ValueError naming the
        bad fields); ``windows``: each learner's PFSP window, from the config."""
        try:
            s = LeagueStateSchema.model_validate(data)
        except ValidationError as err:
            bad = "; ".join(f"{'.'.join(map(str, e['loc']))}: {e['msg']}" for e in err.errors())
            raise ValueError(f"not a valid league state: {bad}") from None
        win_rates = {name: WinRates(windows[name], history)
                     for name, history in data["win_rates"].items()}
        return cls(s.stage, s.generation, s.trial, [Entry(**e) for e in data["entries"]],
                   [Learner(**x) for x in data["learners"]], Ratings.from_state(data["ratings"]),
                   win_rates, data["payoff"], data["pending"], data["learner_stats"],
                   s.wall_seconds, s.interruptions, dict(s.checksums),
                   data.get("training_mixtures", {}), s.closing_rounds,
                   {k: list(v) for k, v in s.checkpoint_files.items()},
                   dict(s.model_extra or {}))

    def to_dict(self) -> dict[str, Any]:
        """The state.json dict, in the order of keys the league has always written."""
        d: dict[str, Any] = {
            "version": STATE_VERSION, "kind": "league", "stage": self.stage,
            "generation": self.generation, "trial": self.trial,
            "entries": [asdict(e) for e in self.entries],
            "learners": [asdict(x) for x in self.learners],
            "ratings": self.ratings.state_dict(),
            "win_rates": {k: w.state_dict() for k, w in self.win_rates.items()},
            "payoff": self.payoff, "learner_stats": self.learner_stats,
            "wall_seconds": self.wall_seconds, "interruptions": self.interruptions,
            "pending": self.pending, "checksums": self.checksums}
        if self.training_mixtures:
            d["training_mixtures"] = self.training_mixtures
        if self.closing_rounds:
            d["closing_rounds"] = self.closing_rounds
        if self.checkpoint_files:
            d["checkpoint_files"] = self.checkpoint_files
        return {**d, **self.extra}

    def checkpoints(self) -> set[str | None]:
        """Every checkpoint the league still needs (their side files: ``checkpoint_files``)."""
        return ({e.checkpoint for e in self.entries} | {x.checkpoint for x in self.learners}
                | {x.initial for x in self.learners})
