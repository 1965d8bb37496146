"""Phase hooks: work a curriculum does before a phase begins, chosen by name in the config.

A phase's ``remedy`` names a hook (``"none"``: no hook).  Before the phase's first trial the run
calls ``hook.before_phase(index, phase, play)``; the hook may play greedy probe trials through
``play(trials, against)`` (against the kicker of phase ``against``; the run records them as phase
``<name>:probe`` and returns them, or None if the run was asked to stop, in which case the hook
returns None too and runs again on resume).  What the hook returns is its record: the run keeps it
in state.json (``probes[<index>]``) and in the summary, and builds the phase's kicker with
``hook.kicker_args(record)`` on top of its configured arguments, also when it resumes.  The run
knows nothing of what a hook measures; the hook knows nothing of folders, checkpoints or
records.

``weak_side`` is the thesis's remedy (section 4.2.1).  :func:`register_phase_hook` adds others.
"""

from __future__ import annotations

from collections.abc import Callable, Mapping
from typing import Any, Protocol

from penaltyzoo.analysis.tables import side_bias
from penaltyzoo.play.records import to_frame

NO_HOOK = "none"

# (trials, phase index of the kicker to play) -> the trials' records, or None: stopped
PlayProbe = Callable[[int, int], "list[dict[str, Any]] | None"]


class PhaseHook(Protocol):
    """Runs before a phase; see the module's docstring."""

    # the hook plays an earlier phase's kicker: it cannot be the first phase's
    needs_previous_phase: bool

    def before_phase(self, index: int, phase: Any, play: PlayProbe
                     ) -> dict[str, Any] | None: ...

    def kicker_args(self, record: Mapping[str, Any]) -> dict[str, Any]: ...


class WeakSide:
    """The weak-side remedy: ``phase.probe_trials`` greedy trials against the previous phase's
    kicker, the keeper's weak side measured (side_bias; where the test is not significant, the
    side with the lower save rate), and the phase's kicker aimed at it (``side``)."""

    needs_previous_phase = True

    def before_phase(self, index: int, phase: Any, play: PlayProbe) -> dict[str, Any] | None:
        rows = play(phase.probe_trials, index - 1)
        if rows is None:
            return None
        bias = side_bias(to_frame(rows)).iloc[0]
        weak = bias["weak_side"]
        if weak not in ("left", "right"):     # not significant: the lower save rate still
            weak = "left" if bias["save_rate_left"] < bias["save_rate_right"] else "right"
        return {"weak_side": weak, "significant": bias["weak_side"] in ("left", "right"),
                "verdict": bias["verdict"], "save_rate_left": float(bias["save_rate_left"]),
                "save_rate_right": float(bias["save_rate_right"]),
                "p_value": float(bias["p_value"]), "trials": phase.probe_trials}

    def kicker_args(self, record: Mapping[str, Any]) -> dict[str, Any]:
        return {"side": record["weak_side"]}


PHASE_HOOKS: dict[str, PhaseHook] = {"weak_side": WeakSide()}


def register_phase_hook(name: str, hook: PhaseHook) -> None:
    """Make ``hook`` available to configs as ``remedy = "<name>"``."""
    if name == NO_HOOK:
        raise ValueError(f"{NO_HOOK!r} means no hook; choose another name")
    PHASE_HOOKS[name] = hook


def hook_names() -> list[str]:
    return [NO_HOOK, *PHASE_HOOKS]


def phase_hook(name: str) -> PhaseHook | None:
    """The hook called ``name``; None for ``"none"``."""
    if name == NO_HOOK:
        return None
    if name not in PHASE_HOOKS:
        raise ValueError(f"unknown remedy {name!r}; valid: {', '.join(hook_names())}")
    return PHASE_HOOKS[name]
