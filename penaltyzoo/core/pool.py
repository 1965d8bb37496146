"""The one process pool of the package: worker processes started with ``spawn``.

``fork`` would copy the parent's torch and pymunk state (and threads) into each child, which
torch warns against and which deadlocks now and then; ``spawn`` starts every worker clean, the
same on every platform.  Each worker uses one torch thread: the networks are tiny, and one
process per core is faster than threads fighting over the cores.
"""

from __future__ import annotations

import multiprocessing
import signal
from collections.abc import Callable
from concurrent.futures import ProcessPoolExecutor


def single_threaded() -> None:
    """Worker set-up: one torch thread (torch is imported here, in the worker, only if it is
    installed, so that a pool for scripted players does not pay for it)."""
    try:
        import torch
    except ImportError:  # pragma: no cover - torch is a dependency
        return
    torch.set_num_threads(1)


def coordinated_worker() -> None:
    """Worker set-up for a pool whose coordinator handles Ctrl-C: the worker ignores SIGINT and
    finishes its task; the coordinator decides when to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    single_threaded()


def process_pool(workers: int, initializer: Callable[[], None] = single_threaded
                 ) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes, each set up by ``initializer``."""
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=initializer)
