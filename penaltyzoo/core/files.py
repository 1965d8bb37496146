"""Files that are never half written: every file the package writes goes through these.

Write to a temporary file beside the target, flush it to disk (``fsync``), rename it over the
target (atomic on POSIX and Windows) and flush the folder, so that a crash or a ``kill -9`` at
any moment leaves either the old file or the new one, never a torn one, and a rename that
returned has reached the disk.
"""

from __future__ import annotations

import json
import os
from collections import deque
from pathlib import Path
from typing import Any


def _fsync_dir(folder: Path) -> None:
    try:
        fd = os.open(folder, os.O_RDONLY)
    except OSError:          # folders cannot be opened on some systems (Windows): skip
        return
    try:
        os.fsync(fd)
    except OSError:
        pass
    finally:
        os.close(fd)


def atomic_write_bytes(path: str | Path, data: bytes) -> Path:
    """Write ``data`` to ``path`` atomically and durably."""
    path = Path(path)
    tmp = path.with_name(path.name + ".tmp")
    with open(tmp, "wb") as fh:
        fh.write(data)
        fh.flush()
        os.fsync(fh.fileno())
    return durable_replace(tmp, path)


def durable_replace(source: str | Path, target: str | Path) -> Path:
    """Rename the complete file ``source`` over ``target`` (atomic) and flush the folder, so
    that the rename has reached the disk when this returns."""
    target = Path(target)
    os.replace(source, target)
    _fsync_dir(target.parent)
    return target


def atomic_write_text(path: str | Path, text: str) -> Path:
    """Write ``text`` (UTF-8) to ``path`` atomically and durably."""
    return atomic_write_bytes(path, text.encode("utf-8"))


def json_default(value: Any) -> Any:
    """JSON for the values runs hold besides plain ones: numpy scalars, sets, tuples, deques."""
    if hasattr(value, "item"):
        return value.item()
    if isinstance(value, (set, frozenset, tuple, deque)):
        return list(value)
    raise TypeError(f"{type(value).__name__} is not JSON serialisable")


def atomic_write_json(path: str | Path, data: Any, indent: int | None = 2) -> Path:
    """``data`` as JSON in ``path``, atomically and durably."""
    return atomic_write_text(path, json.dumps(data, indent=indent, default=json_default))
