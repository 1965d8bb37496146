"""A finished training run, told apart from one still to run, and reopened to train longer.

A run folder whose state is ``done`` is never trained again: :class:`~penaltyzoo.train.run.
TrainingRun` returns its saved summary, whatever ``--max-trials`` says.  :func:`finished_note`
says so and what to do instead; :func:`reopen` (``penaltyzoo train --resume``) turns a run that
failed because its phase ran out of budget back into an interrupted one, so that the next
:meth:`TrainingRun.run` continues that phase up to the new budget and evaluates again.

Reopening drops the final evaluation's records and summary (they are played again at the end)
and keeps everything trained: the last checkpoint holds the keeper as training left it, since
the evaluation does not learn.  The extra trials are not those a run given the larger budget
from the start would have played (the phase's kicker starts afresh), which the summary's
``interruptions`` count records as one resumption.
"""

from __future__ import annotations

from typing import Any

from penaltyzoo.play.records import truncate_records
from penaltyzoo.train.config import Config, config_to_dict, load_config
from penaltyzoo.train.run_folder import RunFolder, comparable


def finished_state(folder: RunFolder) -> dict[str, Any] | None:
    """The state of a finished run in ``folder``, or None (no run, or not finished)."""
    if not folder.state_path.is_file() or not folder.has_summary():
        return None
    state = folder.read_state()
    return state if state.get("stage") == "done" else None


def finished_note(folder: RunFolder, state: dict[str, Any], resume: bool = True) -> str:
    """What a user who starts a finished run again is told."""
    status = f"failed in phase {state['failed_phase']}" if state.get("failed_phase") else "passed"
    trials = state["trial"] - state.get("eval_trials", 0)
    text = (f"note: {folder.path} holds a finished run ({status} after {trials} training "
            f"trials); this is its saved summary, and --max-trials does not change it. To train "
            f"again, choose a new --out")
    if resume and state.get("failed_phase"):
        text += "; to train its failed phase longer, add --resume with a larger --max-trials"
    return text + "."


def reopen(folder: RunFolder, cfg: Config, max_trials: int | None) -> str:
    """Reopen the finished run in ``folder`` to continue its failed phase up to ``max_trials``
    (default: the phase's own budget); returns what was done.  ValueError if there is nothing
    to extend: no finished run, a run that passed, or a budget it has already spent."""
    state = finished_state(folder)
    if state is None:
        raise ValueError(f"--resume extends a finished run, and {folder.path} holds none "
                         "(an interrupted run resumes without --resume)")
    if comparable(config_to_dict(load_config(folder.config_path))) != comparable(
            config_to_dict(cfg)):
        raise ValueError(f"{folder.path} holds a run of a different config or seed; choose "
                         "another --out")
    name = state.get("failed_phase")
    if not name:
        raise ValueError(f"{folder.path} passed every phase: there is nothing to extend; "
                         "choose a new --out to train again")
    index = next(i for i, p in enumerate(cfg.phases) if p.name == name)
    progress = state["phases"][index]
    budget = cfg.phases[index].max_trials
    budget = budget if max_trials is None else min(budget, max_trials)
    if progress["trials"] >= budget:
        raise ValueError(
            f"phase {name} of {folder.path} has played {progress['trials']} trials, its budget "
            f"here is {budget}: give --max-trials above {progress['trials']} (the config allows "
            f"up to {cfg.phases[index].max_trials})")
    trained = state["trial"] - state.get("eval_trials", 0)
    truncate_records(folder.path, trained)
    progress["failed"] = False
    state.update(stage="train", phase_index=index, trial=trained, eval_trials=0,
                 kicker_ckpt=None)
    state.pop("failed_phase", None)
    if "settings" in state:            # the resumed run trains under the new cap
        state["settings"]["max_trials"] = max_trials
    state.pop("kicker_stage", None)
    folder.write_state(state)          # the commit point: from here the run is interrupted
    folder.summary_path.unlink(missing_ok=True)
    return (f"reopened {folder.path}: phase {name} continues from trial {progress['trials']} "
            f"up to {budget}, then the evaluation is played again")
