"""A league player's checkpoint as bytes: saved into memory, loaded from memory with its side
files (the DQN keeper's replay segments), and a learning task's incremental save, whose side
files come back only where they are new.  Checkpoints travel as bytes, not paths, so that a
worker on another machine (Ray) needs no shared file system."""

from __future__ import annotations

import contextlib
import os
import tempfile
from collections.abc import Iterator, Mapping
from pathlib import Path
from typing import Any

from penaltyzoo.play.agent import Agent
from penaltyzoo.train.agent_checkpoint import save_agent


def checkpoint_bytes(agent: Agent) -> bytes:
    """``agent.save`` into memory."""
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / "agent.ckpt"
        agent.save(path)
        return path.read_bytes()


def frozen_bytes(agent: Agent) -> bytes | None:
    """What a frozen snapshot of ``agent`` needs, in memory: an agent that can save its
    weights alone (``save_weights(path)``: no replay, no optimiser) does; None for the others,
    whose snapshot is their whole checkpoint."""
    save = getattr(agent, "save_weights", None)
    if not callable(save):
        return None
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-") as tmp:
        path = Path(tmp) / "agent.ckpt"
        save(path)
        return path.read_bytes()


def load_bytes(agent: Agent, data: bytes, name: str = "",
               files: Mapping[str, bytes] | None = None, folder: Path | None = None) -> None:
    """``agent.load`` from memory, its side ``files`` beside it; an error names the checkpoint
    ``name`` (the league's file), not the temporary copy.  In ``folder`` if given (it stays:
    a learner saves incrementally into it), else in a temporary folder."""
    with contextlib.ExitStack() as stack:
        if folder is None:
            folder = Path(stack.enter_context(
                tempfile.TemporaryDirectory(prefix="penaltyzoo-ckpt-")))
        path = folder / (name or "agent.ckpt")
        for side, content in (files or {}).items():
            (folder / side).write_bytes(content)
        path.write_bytes(data)
        try:
            agent.load(path)
        except Exception as err:
            if not name:
                raise
            text = str(err).replace(str(path), f"checkpoints/{name}").replace(
                f"{folder}{os.sep}", "checkpoints/")
            raise type(err)(text) if _plain(err) else ValueError(text) from None


@contextlib.contextmanager
def learner_folder(learn: bool) -> Iterator[Path | None]:
    """Where a learning task loads and saves its agent: a temporary folder for its life (None
    for a task that does not learn)."""
    if not learn:
        yield None
        return
    with tempfile.TemporaryDirectory(prefix="penaltyzoo-learner-") as tmp:
        yield Path(tmp)


def saved_learner(agent: Agent, save_as: str, old: Mapping[str, bytes], folder: Path
                  ) -> dict[str, Any]:
    """A learning task's agent saved as ``save_as`` in ``folder`` (incrementally where it
    can): the checkpoint's bytes, every side file it needs (name -> SHA-256), and the bytes of
    the side files new since it was loaded (``old``: the ones it came with, which the league
    already has)."""
    name = save_as or "agent.ckpt"
    side = save_agent(agent, folder / name)
    new = {n: (folder / n).read_bytes() for n in sorted(side) if n not in old}
    return {"checkpoint": (folder / name).read_bytes(), "side": side, "files": new}


def _plain(err: Exception) -> bool:
    """Whether ``type(err)(message)`` rebuilds an error of its kind."""
    try:
        type(err)("x")
    except Exception:
        return False
    return True
