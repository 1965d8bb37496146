"""A league's folder read as untrusted input: the checks every reader runs before it uses one.

``league:RUN_DIR``, ``league-eval``, the league report and a resumed league all read a folder
that anyone could have edited.  Before anything in it is used:

* ``state.json`` fits the schema a resume checks (:mod:`penaltyzoo.league.run.state_schema`);
* every entry's ``spec`` (and every member's in ``config.toml``) is a name in the agent
  registries (or ``name:argument`` of a registered name): a module the folder names is never
  imported (``this:Zen`` is refused);
* counts are within range and ``wall_seconds`` is finite;
* every payoff cell is ``[trials, saves]`` of non-negative ints with saves at most trials,
  between entries the state names;
* every checkpoint the state names has a SHA-256 in ``checksums`` (a missing one is an error),
  lies in the folder's own ``checkpoints/`` (a real folder, not a symlink; the file a regular
  file, not a symlink) and matches that SHA-256 when it is read;
* so does every side file a checkpoint needs (``checkpoint_files``: a DQN learner's replay
  segments), for a checkpoint the state names: one that is missing or damaged is named.

Every failure is one ``ValueError`` line naming the file and the field.
"""

from __future__ import annotations

import json
import math
import os
import stat
from collections.abc import Mapping
from pathlib import Path
from typing import Any

from penaltyzoo.core.files import sha256_bytes
from penaltyzoo.core.state_schema import one_line, validate_state
from penaltyzoo.core.toml import read_toml
from penaltyzoo.league.run.config import LeagueConfig, load_league_config
from penaltyzoo.league.run.league_state import STATE_VERSION, LeagueState
from penaltyzoo.league.run.state import read_state
from penaltyzoo.league.run.state_schema import LeagueStateSchema
from penaltyzoo.play.agent import agent_registry, registered_names

__all__ = ["check_league_state", "read_league_config", "read_league_state",
           "read_trusted_checkpoint", "read_trusted_files", "read_trusted_state",
           "trusted_checkpoint"]

MAX_COUNT = 2**53           # a count beyond it is not one


def read_league_state(run_dir: str | Path) -> dict[str, Any]:
    """The checked ``state.json`` of the league in ``run_dir`` (see the module's docstring)."""
    path = Path(run_dir) / "state.json"
    try:
        text = _read_regular(path).decode("utf-8")
        state = json.loads(text)
    except (OSError, UnicodeDecodeError, json.JSONDecodeError) as err:
        raise ValueError(f"{path} cannot be read: {err}") from None
    validate_state(LeagueStateSchema, text, state, str(path))
    if state["version"] != STATE_VERSION:
        raise ValueError(f"{path}: version: {state['version']!r}, this code reads "
                         f"{STATE_VERSION}")
    check_league_state(state, path)
    return state


def read_trusted_state(run_dir: str | Path) -> LeagueState:
    """The league state of ``run_dir``, typed, from its checked ``state.json`` and
    ``config.toml`` (:func:`read_league_state`, :func:`read_league_config`)."""
    return read_state(read_league_state(run_dir), read_league_config(run_dir))


def read_league_config(run_dir: str | Path) -> LeagueConfig:
    """The league's ``config.toml``, its members' specs only from the registries (league-eval
    builds a fresh learner from them: the folder never names a module to import)."""
    path = Path(run_dir) / "config.toml"
    data = read_toml(path, "league config")     # checked raw: validation builds the members
    for population, key in (("keeper", "keepers"), ("kicker", "kickers")):
        members = data.get(key)
        for i, member in enumerate(members if isinstance(members, list) else []):
            spec = member.get("spec") if isinstance(member, dict) else None
            if isinstance(spec, str):
                _check_spec(spec, population, f"{path}: {key}.{i}.spec")
    return load_league_config(path)


def check_league_state(state: Mapping[str, Any], path: str | Path) -> None:
    """What the schema cannot say of a league's state (it must already fit the schema)."""
    try:
        _check_state(state, path)
    except ValueError as err:          # names from the folder may hold newlines: escaped
        raise ValueError(one_line(str(err))) from None


def _check_state(state: Mapping[str, Any], path: str | Path) -> None:
    for field in ("generation", "trial", "interruptions"):
        if state[field] > MAX_COUNT:
            raise ValueError(f"{path}: {field}: {state[field]} is out of range")
    seconds = state["wall_seconds"]
    if not (math.isfinite(seconds) and seconds >= 0):
        raise ValueError(f"{path}: wall_seconds: {seconds!r} is not a finite, non-negative "
                         "number")
    names = {e["name"]: e["population"] for e in state["entries"]}
    if len(names) != len(state["entries"]):
        raise ValueError(f"{path}: entries: two entries share a name")
    for i, e in enumerate(state["entries"]):
        _check_spec(e["spec"], e["population"], f"{path}: entries.{i}.spec")
    _check_payoff(state["payoff"], names, path)
    sums = state.get("checksums", {})
    named = [(f"entries.{i}.checkpoint", e["checkpoint"]) for i, e in enumerate(state["entries"])]
    for i, x in enumerate(state["learners"]):
        named += [(f"learners.{i}.checkpoint", x["checkpoint"]),
                  (f"learners.{i}.initial", x["initial"])]
    for field, name in named:
        if name is not None and name not in sums:
            raise ValueError(f"{path}: {field}: checkpoint {name!r} has no SHA-256 in "
                             "checksums, so it cannot be verified")
    _check_side_files(state.get("checkpoint_files", {}), {n for _, n in named}, sums, path)


def _check_side_files(side: Mapping[str, list[str]], named: set[str | None],
                      sums: Mapping[str, str], path: str | Path) -> None:
    """Side files only of checkpoints the state names, each with a SHA-256."""
    for name, files in side.items():
        if name not in named:
            raise ValueError(f"{path}: checkpoint_files.{name}: not a checkpoint the state "
                             "names")
        for file in files:
            if file not in sums:
                raise ValueError(f"{path}: checkpoint_files.{name}: side file {file!r} has "
                                 "no SHA-256 in checksums, so it cannot be verified")


def _check_spec(spec: str, population: str, where: str) -> None:
    """Only the registries' names: the folder never names a module to import."""
    valid = registered_names(population)
    name, colon, _ = spec.partition(":")
    # ``name:argument`` only where the name takes one (``league:RUN_DIR``); any other colon
    # would make the registry import the part before it as a module
    takes_argument = name in valid and isinstance(
        getattr(agent_registry(population).get(name), "spec_argument", None), str)
    if name not in valid or (colon and not takes_argument):
        raise ValueError(f"{where}: {spec!r} is not a registered {population} (a league "
                         f"folder may name only these: {', '.join(valid)})")


def _check_payoff(payoff: Mapping[str, Any], names: Mapping[str, str], path: str | Path
                  ) -> None:
    for keeper, row in payoff.items():
        if names.get(keeper) != "keeper":
            raise ValueError(f"{path}: payoff.{keeper}: not a keeper entry of the league")
        if not isinstance(row, dict):
            raise ValueError(f"{path}: payoff.{keeper}: must be an object of kickers, got "
                             f"{type(row).__name__}")
        for kicker, cell in row.items():
            where = f"{path}: payoff.{keeper}.{kicker}"
            if names.get(kicker) != "kicker":
                raise ValueError(f"{where}: not a kicker entry of the league")
            if not (isinstance(cell, list) and len(cell) == 2
                    and all(type(v) is int and v >= 0 for v in cell)):
                raise ValueError(f"{where}: must be [trials, saves], two non-negative ints, "
                                 f"got {cell!r}")
            if cell[1] > cell[0]:
                raise ValueError(f"{where}: {cell[1]} saves in {cell[0]} trials")


def trusted_checkpoint(run_dir: str | Path, name: str) -> Path:
    """``run_dir/checkpoints/name``, refused unless ``checkpoints/`` is a real folder of the
    run and ``name`` a plain file name in it (the file, if it exists, not a symlink)."""
    folder = Path(run_dir) / "checkpoints"
    if not isinstance(name, str) or name in ("", ".", "..") or "/" in name or "\\" in name:
        raise ValueError(f"{folder}: checkpoint name {name!r} is not a file name inside it")
    if folder.is_symlink() or not folder.is_dir():
        raise ValueError(f"{folder} must be a real folder inside {run_dir}, not a symlink "
                         "or a file")
    path = folder / name
    if path.is_symlink():
        raise ValueError(f"{path} is a symlink; a league's checkpoints are its own files")
    return path


def read_trusted_checkpoint(run_dir: str | Path, checksums: Mapping[str, str], name: str
                            ) -> bytes:
    """The bytes of checkpoint ``name``, confined to ``run_dir/checkpoints/`` and checked
    against the SHA-256 the state recorded for it in ``checksums`` (a missing record is an
    error)."""
    path = trusted_checkpoint(run_dir, name)
    want = checksums.get(name)
    source = Path(run_dir) / "state.json"
    if want is None:
        raise ValueError(f"{source}: checksums: checkpoint {name!r} has no SHA-256, so it "
                         "cannot be verified")
    try:
        data = _read_regular(path)
    except OSError as err:
        raise ValueError(f"checkpoint {path} cannot be read: {err}") from None
    if sha256_bytes(data) != want:
        raise ValueError(f"checkpoint {path} is damaged: its SHA-256 is not the one {source} "
                         "recorded for it")
    return data


def read_trusted_files(run_dir: str | Path, checksums: Mapping[str, str],
                       side: Mapping[str, list[str]], name: str) -> dict[str, bytes]:
    """The side files checkpoint ``name`` needs (``side``: state.json's ``checkpoint_files``),
    by name, each read as :func:`read_trusted_checkpoint` reads a checkpoint: confined to
    ``checkpoints/`` and checked against its SHA-256; one that is missing or damaged is named,
    with the checkpoint that needs it."""
    files = {}
    for file in side.get(name, []):
        try:
            files[file] = read_trusted_checkpoint(run_dir, checksums, file)
        except ValueError as err:
            raise ValueError(f"{err} (a side file checkpoint {name!r} needs)") from None
    return files


def _read_regular(path: Path) -> bytes:
    """A regular file's bytes, opened without following a symlink."""
    fd = os.open(path, os.O_RDONLY | getattr(os, "O_NOFOLLOW", 0))
    try:
        if not stat.S_ISREG(os.fstat(fd).st_mode):
            raise OSError(f"{path} is not a regular file")
        with os.fdopen(fd, "rb", closefd=False) as fh:
            return fh.read()
    finally:
        os.close(fd)
