"""Seeds: every random stream of a run derives from the run's seed and names, nothing else.

``derive_seed(seed, "keeper")``, ``derive_seed(seed, "phase", 2)``: independent streams for the
parts of a run, reproducible one by one, so that a resumed run, a re-run task or another number
of workers draws exactly what the first run drew.  Offsets such as ``seed + 1`` are not used:
two runs whose seeds differ by one would share streams.
"""

from __future__ import annotations

import zlib

import numpy as np


def derive_seed(seed: int, *names: str | int) -> int:
    """A 32-bit seed for the part of a run that ``names`` name (strings by their CRC-32,
    integers as they are)."""
    words = [int(seed)] + [k if isinstance(k, int) else zlib.crc32(str(k).encode())
                           for k in names]
    return int(np.random.SeedSequence(words).generate_state(1)[0])


def trial_seed(run_seed: int, trial: int) -> int:
    """The env seed of trial ``trial`` of a run: ``derive_seed(run_seed, trial)``."""
    return derive_seed(int(run_seed), int(trial))
