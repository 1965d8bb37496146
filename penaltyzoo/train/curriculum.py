"""Curricula: an ordered list of phases, each promoted by a rule.  Pure bookkeeping, no I/O.

The thesis's transfer learning is a sequence of kicker opponents of growing shot-angle spread,
each phase passed after 25 saves in a row, the network carried forward.
"""

from __future__ import annotations

from collections import deque
from dataclasses import dataclass, field
from typing import Any

from penaltyzoo.train.config import Phase


@dataclass
class PhaseProgress:
    """Where a phase stands; serialisable with ``as_dict`` for checkpoints."""

    name: str
    trials: int = 0
    streak: int = 0
    best_streak: int = 0
    counted: int = 0
    recent: deque = field(default_factory=deque)
    passed: bool = False
    failed: bool = False
    trials_to_criterion: int | None = None

    def as_dict(self) -> dict[str, Any]:
        d = dict(self.__dict__)
        d["recent"] = list(self.recent)
        return d

    @classmethod
    def from_dict(cls, d: dict[str, Any]) -> PhaseProgress:
        d = dict(d)
        d["recent"] = deque(d.get("recent", []))
        return cls(**d)


class Promoter:
    """Applies a phase's promotion rule and budget to each finished trial."""

    def __init__(self, phase: Phase, progress: PhaseProgress | None = None) -> None:
        self.phase = phase
        self.rule = phase.promotion
        self.counts = frozenset(self.rule.counts)
        self.progress = progress or PhaseProgress(phase.name)
        if self.rule.rule == "rate":
            self.progress.recent = deque(self.progress.recent, maxlen=self.rule.window)

    @property
    def done(self) -> bool:
        return self.progress.passed or self.progress.failed

    def update(self, outcome: str) -> bool:
        """Count one trial; True when the phase has just ended (passed or out of budget)."""
        pr, rule = self.progress, self.rule
        pr.trials += 1
        good = outcome in self.counts
        pr.counted += good
        pr.streak = pr.streak + 1 if good else 0
        pr.best_streak = max(pr.best_streak, pr.streak)
        if rule.rule == "rate":
            pr.recent.append(1 if good else 0)
        if rule.rule == "streak" and pr.streak >= rule.k:
            pr.passed = True
        elif rule.rule == "rate" and len(pr.recent) == rule.window and (
                sum(pr.recent) / rule.window >= rule.rate):
            pr.passed = True
        if pr.passed:
            pr.trials_to_criterion = pr.trials
        elif pr.trials >= self.phase.max_trials:
            # the budget is spent: the 'never' rule completes here, the others have failed
            pr.passed = rule.rule == "never"
            pr.failed = not pr.passed
        return self.done
