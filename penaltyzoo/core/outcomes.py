"""The outcomes of a trial, named once.

HFO's referee and the RoboCup rule: a goal is the kicker's; everything else (a save, a ball the
keeper parried, a shot off the post or wide, a ball that stopped or never arrived) counts for
the keeper.
"""

from __future__ import annotations

OUTCOMES: tuple[str, ...] = ("goal", "save", "parried", "post", "wide", "stopped", "timeout")
# Misses: the keeper did not have to deal with the shot.
MISSES: frozenset[str] = frozenset({"wide", "post"})
ON_TARGET: frozenset[str] = frozenset(OUTCOMES) - MISSES


def keeper_won(outcome: str) -> bool:
    """Whether a trial with this outcome counts for the keeper."""
    return outcome != "goal"
