"""The bytes of a checkpoint or replay segment: an array archive, or torch's format of old.

What is written is a :mod:`penaltyzoo.core.array_archive` (numpy only: a command that trains
or plays a DQN keeper never imports torch).  Files written before it are ``torch.save`` zips;
they are still read, with torch's ``weights_only`` loader (torch is imported then, and only
then), and their tensors become numpy arrays, so every reader sees one kind of tree.
"""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np

from penaltyzoo.core.array_archive import dump_archive, is_archive, load_archive


def to_bytes(tree: Any) -> bytes:
    """``tree`` (dicts, lists, tuples, numpy arrays and plain values) as an archive's bytes."""
    return dump_archive(tree)


def from_bytes(data: bytes) -> Any:
    """The tree ``data`` holds, an archive's or an older ``torch.save`` file's (tensors as
    numpy arrays); any error if it is neither."""
    if is_archive(data):
        return load_archive(data)
    import torch  # a file from before the archive format: torch's own reader

    return _numpy(torch.load(io.BytesIO(data), weights_only=True, map_location="cpu"), torch)


def _numpy(value: Any, torch: Any) -> Any:
    if isinstance(value, torch.Tensor):
        return value.detach().cpu().numpy()
    if isinstance(value, dict):
        return {k: _numpy(v, torch) for k, v in value.items()}
    if isinstance(value, (list, tuple)):
        return type(value)(_numpy(v, torch) for v in value)
    return value


def as_array(value: Any) -> np.ndarray:
    """A tree's array (already numpy: :func:`from_bytes` converts old files' tensors)."""
    if not isinstance(value, np.ndarray):
        raise ValueError(f"expected an array, got a {type(value).__name__}")
    return value


def read_tree(path: str | Path) -> Any:
    """The tree a checkpoint or segment file holds (:func:`from_bytes` of its bytes)."""
    return from_bytes(Path(path).read_bytes())


def write_tree(path: str | Path, tree: Any) -> None:
    """``tree`` into ``path`` as an archive (not atomically: for tests and tools; the package's
    own writers go through :func:`penaltyzoo.core.files.atomic_write_bytes`)."""
    Path(path).write_bytes(to_bytes(tree))
