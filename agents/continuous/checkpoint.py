"""Checkpoints of the continuous keepers: a dict of tensors and primitives (torch's
``weights_only`` loader reads it without running code), written atomically; every way a file
can be unfit gives the corrupt-checkpoint error naming the file and the reason."""

from __future__ import annotations

import io
from pathlib import Path
from typing import Any

import numpy as np
import torch

from penaltyzoo.core.files import atomic_write_bytes
from penaltyzoo.play.agent import corrupt_checkpoint


def write(path: str | Path, payload: dict[str, Any]) -> None:
    path = Path(path)
    path.parent.mkdir(parents=True, exist_ok=True)
    buffer = io.BytesIO()
    torch.save(payload, buffer)
    atomic_write_bytes(path, buffer.getvalue())


def read(path: str | Path, format_tag: str, keys: tuple[str, ...], what: str) -> dict[str, Any]:
    """The payload in ``path``, its format tag and keys checked."""
    path = Path(path)
    if not path.is_file():
        raise FileNotFoundError(f"checkpoint {path} does not exist")
    try:
        payload = torch.load(path, weights_only=True, map_location="cpu")
    except Exception as err:
        raise corrupt_checkpoint(path, what, f"cannot be read ({type(err).__name__}: "
                                             f"{err})") from err
    if not isinstance(payload, dict) or payload.get("format") != format_tag:
        tag = payload.get("format") if isinstance(payload, dict) else None
        raise corrupt_checkpoint(path, what, f"format tag {tag!r}, expected {format_tag!r}")
    missing = [k for k in keys if k not in payload]
    if missing:
        raise corrupt_checkpoint(path, what, f"missing {', '.join(missing)}")
    return payload


def restore_rng(rng: np.random.Generator, state: Any) -> None:
    probe = np.random.default_rng()
    probe.bit_generator.state = state          # a bad state fails here, not half-way
    rng.bit_generator.state = state
