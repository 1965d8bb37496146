"""The folder a training run or a league lives in, and how it is created, resumed or refused.

::

    RUN_DIR/config.toml       the resolved config (the seed included)
    RUN_DIR/state.json        progress: the commit point of every checkpoint
    RUN_DIR/checkpoints/      *.ckpt, only those the state refers to
    RUN_DIR/records/          the trial records (penaltyzoo.play.records)
    RUN_DIR/summary.json      written when the run ends

A folder that already holds ``state.json`` is resumed if its config is this run's (compared
through today's config schema, so that fields added since the run began take their defaults on
both sides) and refused with :class:`RunExists` otherwise; so is a folder that holds anything
else.  Every file is written atomically and durably (:mod:`penaltyzoo.core.files`): the
checkpoints first, under names of their own, then ``state.json``, which commits them; then the
checkpoints it no longer names are deleted.  :class:`StopFlag` turns Ctrl-C and SIGTERM into a
request to stop at the next boundary (a second Ctrl-C stops at once).
"""

from __future__ import annotations

import json
import signal
from collections.abc import Callable, Iterable, Mapping
from pathlib import Path
from typing import Any

from penaltyzoo.core.files import atomic_write_json, atomic_write_text
from penaltyzoo.core.toml import dump_toml


class RunExists(RuntimeError):
    """The folder cannot take this run: it holds another run, something else, or is corrupt."""


def comparable(config: Any) -> Any:
    """A config as plain data that compares equal whether it came from TOML (lists) or the
    model (tuples)."""
    if isinstance(config, dict):
        return {k: comparable(v) for k, v in config.items()}
    if isinstance(config, (list, tuple)):
        return [comparable(v) for v in config]
    return config


def checkpoint_name(role: str, trial: int) -> str:
    """A training run's checkpoint of ``role`` after ``trial`` trials: ``keeper-00000250.ckpt``."""
    return f"{role}-{trial:08d}.ckpt"


class RunFolder:
    """One run's folder.  ``what`` names it in messages (``run``, ``league``); ``command`` is
    the ``penaltyzoo`` command that resumes it; ``kind`` is the state's ``kind`` key (None: the
    state has none)."""

    def __init__(self, path: str | Path, what: str = "run", command: str = "train",
                 state_version: int = 1, kind: str | None = None) -> None:
        self.path = Path(path)
        self.what = what
        self.command = command
        self.state_version = state_version
        self.kind = kind
        self.config_path = self.path / "config.toml"
        self.state_path = self.path / "state.json"
        self.summary_path = self.path / "summary.json"
        self.checkpoints = self.path / "checkpoints"

    @property
    def resume_command(self) -> str:
        return f"penaltyzoo {self.command} {self.config_path} --out {self.path}"

    # ------------------------------------------------------------------ create, resume, refuse
    def open(self, resolved: Mapping[str, Any], read_config: Callable[[Path], Mapping[str, Any]],
             identity: Callable[[Mapping[str, Any]], Any] = comparable
             ) -> dict[str, Any] | None:
        """The saved state if the folder holds this run (``resolved`` is its config as a dict;
        ``read_config`` reads a config.toml through today's schema into one; ``identity`` is
        what must agree), or None after creating a fresh folder; :class:`RunExists` if the
        folder holds anything else."""
        if self.state_path.exists():
            try:
                saved = read_config(self.config_path)
            except (OSError, ValueError) as err:
                raise RunExists(f"{self.path} holds a {self.what} whose config.toml cannot be "
                                f"read ({err}); choose another --out") from None
            if identity(saved) != identity(resolved):
                raise RunExists(
                    f"{self.path} holds a {self.what} of a different config or seed; resume it "
                    f"with `{self.resume_command}` or choose another --out")
            return self.read_state()
        if self.path.exists() and any(self.path.iterdir()):
            raise RunExists(f"{self.path} exists and is not a penaltyzoo {self.what} folder; "
                            "choose another --out")
        self.checkpoints.mkdir(parents=True, exist_ok=True)
        atomic_write_text(self.config_path, dump_toml(resolved))
        return None

    # ------------------------------------------------------------------ state and summary
    def read_state(self) -> dict[str, Any]:
        """The state.json of an interrupted run, or :class:`RunExists` saying what is wrong."""
        return read_state(self.state_path, self.state_version, self.kind)

    def write_state(self, state: Mapping[str, Any]) -> None:
        atomic_write_json(self.state_path, state)

    def has_summary(self) -> bool:
        return self.summary_path.is_file()

    def read_summary(self) -> dict[str, Any]:
        return json.loads(self.summary_path.read_text(encoding="utf-8"))

    def write_summary(self, summary: Mapping[str, Any]) -> None:
        atomic_write_json(self.summary_path, summary)

    # ------------------------------------------------------------------ checkpoints
    def checkpoint(self, name: str) -> Path:
        return self.checkpoints / name

    def prune_checkpoints(self, keep: Iterable[str | None]) -> list[str]:
        """Delete the checkpoints not in ``keep`` (the ones the committed state names);
        returns the names deleted."""
        keep = set(keep)
        gone = []
        for path in self.checkpoints.glob("*.ckpt"):
            if path.name not in keep:
                path.unlink(missing_ok=True)
                gone.append(path.name)
        return gone


def read_state(path: Path, version: int, kind: str | None = None) -> dict[str, Any]:
    """The state.json at ``path``, or :class:`RunExists` if it is corrupt or of another kind or
    version."""
    try:
        state = json.loads(path.read_text(encoding="utf-8"))
    except (OSError, json.JSONDecodeError) as err:
        raise RunExists(f"{path} is corrupt ({err})") from None
    if state.get("version") != version or (kind is not None and state.get("kind") != kind):
        raise RunExists(f"{path} is not a{' ' + kind if kind else ''} state of version {version}")
    return state


class StopFlag:
    """SIGINT/SIGTERM ask the loop to stop at the next boundary; a second SIGINT stops now.

    ``after``: also stop (as if interrupted) once ``due(done)`` is asked with ``done >= after``
    (tests and smoke runs).  Outside the main thread no handler can be set: Ctrl-C behaves as
    usual there."""

    def __init__(self, after: int | None = None) -> None:
        self.requested = False
        self.after = after
        self._old: dict[int, Any] = {}

    def due(self, done: int) -> bool:
        """Whether to stop now, ``done`` units (trials, generations) into this session."""
        return self.requested or (self.after is not None and done >= self.after)

    def __enter__(self) -> StopFlag:
        for sig in (signal.SIGINT, signal.SIGTERM):
            try:
                self._old[sig] = signal.signal(sig, self._handle)
            except ValueError:      # not the main thread
                pass
        return self

    def _handle(self, signum: int, frame: Any) -> None:
        if self.requested and signum == signal.SIGINT:
            raise KeyboardInterrupt
        self.requested = True

    def __exit__(self, *exc: Any) -> None:
        for sig, old in self._old.items():
            signal.signal(sig, old)
