"""The process pools of the package: worker processes started with ``spawn``.

``fork`` would copy the parent's torch and pymunk state (and threads) into each child, which
torch warns against and which deadlocks now and then; ``spawn`` starts every worker clean, the
same on every platform.  Each worker uses one torch thread: the networks are tiny, and one
process per core is faster than threads fighting over the cores.

No worker outlives its parent: each watches it (``prctl(PR_SET_PDEATHSIG)`` on Linux, and a
thread that checks ``os.getppid()`` everywhere) and exits when it is gone, however it went
(``kill -9`` included).

* :func:`process_pool`: a ``concurrent.futures`` pool (experiments, studies);
* :class:`SupervisedPool`: workers that each run one item at a time, so that a worker's death,
  an item's time-out and an item's error are each that item's (a league's tasks).  Its workers
  are in process groups of their own: a terminal's Ctrl-C reaches the coordinator only, which
  decides when they stop.
"""

from __future__ import annotations

import ctypes
import multiprocessing
import os
import pickle
import signal
import sys
import threading
import time
import traceback
from collections import deque
from collections.abc import Callable, Sequence
from concurrent.futures import ProcessPoolExecutor
from dataclasses import dataclass
from multiprocessing.connection import Connection, wait
from typing import Any

PARENT_POLL_SECONDS = 0.5
_PR_SET_PDEATHSIG = 1


def single_threaded() -> None:
    """Worker set-up: one torch thread, without importing torch (two seconds of CPU a worker,
    which a pool of scripted or numpy players never needs): set now if torch is loaded, else
    through ``OMP_NUM_THREADS``, which torch reads when a player imports it in this worker."""
    torch = sys.modules.get("torch")
    if torch is not None:
        torch.set_num_threads(1)
    else:
        os.environ.setdefault("OMP_NUM_THREADS", "1")


def coordinated_worker() -> None:
    """Worker set-up for a pool whose coordinator handles Ctrl-C: the worker ignores SIGINT and
    finishes its task; the coordinator decides when to stop."""
    signal.signal(signal.SIGINT, signal.SIG_IGN)
    single_threaded()


def watch_parent(parent: int) -> None:
    """Exit this process when ``parent`` is no longer its parent: at once by the kernel on
    Linux (the death signal), within :data:`PARENT_POLL_SECONDS` elsewhere."""
    if sys.platform.startswith("linux"):
        try:
            ctypes.CDLL(None, use_errno=True).prctl(_PR_SET_PDEATHSIG, signal.SIGKILL)
        except (OSError, AttributeError):  # pragma: no cover - no prctl
            pass
    if os.getppid() != parent:          # the parent died before the line above
        os._exit(1)

    def check() -> None:
        while True:
            time.sleep(PARENT_POLL_SECONDS)
            if os.getppid() != parent:
                os._exit(1)

    threading.Thread(target=check, name="penaltyzoo-watch-parent", daemon=True).start()


def _start_worker(parent: int, initializer: Callable[[], None]) -> None:
    watch_parent(parent)
    initializer()


def process_pool(workers: int, initializer: Callable[[], None] = single_threaded
                 ) -> ProcessPoolExecutor:
    """A pool of ``workers`` spawned processes, each set up by ``initializer``, none of which
    outlives this process."""
    return ProcessPoolExecutor(workers, mp_context=multiprocessing.get_context("spawn"),
                               initializer=_start_worker, initargs=(os.getpid(), initializer))


# --------------------------------------------------------------------------- supervised


@dataclass(frozen=True)
class Lost:
    """An item whose worker died while it ran: ``exitcode`` is the process's (``-N``: killed
    by signal N)."""

    exitcode: int | None


class ItemTimedOut(RuntimeError):
    """An item ran past the pool's time limit (its worker has been killed)."""

    def __init__(self, index: int, seconds: float) -> None:
        super().__init__(f"item {index} ran past its time limit of {seconds:g} s")
        self.index, self.seconds = index, seconds


def exit_status(exitcode: int | None) -> str:
    """A worker's exit code in words."""
    if exitcode is None:
        return "an unknown exit"
    if exitcode < 0:
        try:
            return f"signal {signal.Signals(-exitcode).name}"
        except ValueError:
            return f"signal {-exitcode}"
    return f"exit code {exitcode}"


def _portable(err: BaseException) -> BaseException:
    """``err`` if it survives pickling, else a RuntimeError with its text."""
    try:
        pickle.loads(pickle.dumps(err))
        return err
    except Exception:
        return RuntimeError(f"{type(err).__name__}: {err}")


def _worker_main(conn: Connection, parent: int, initializer: Callable[[], None]) -> None:
    try:
        os.setpgid(0, 0)            # a group of its own: a terminal's Ctrl-C is not for it
    except OSError:  # pragma: no cover - not permitted here
        pass
    watch_parent(parent)
    initializer()
    while True:
        try:
            message = conn.recv()
        except (EOFError, OSError):
            return
        if message is None:
            return
        fn, item = message
        try:
            reply: tuple[Any, ...] = ("ok", fn(item))
        except BaseException as err:  # the item's failure, reported to the coordinator
            reply = ("error", _portable(err), traceback.format_exc())
        try:
            conn.send(reply)
        except Exception as err:  # a result that cannot be pickled
            conn.send(("error", RuntimeError(f"its result cannot be sent back: {err}"), ""))


class _Worker:
    def __init__(self, ctx: Any, initializer: Callable[[], None]) -> None:
        self.conn, child = ctx.Pipe()
        self.process = ctx.Process(target=_worker_main, args=(child, os.getpid(), initializer),
                                   name="penaltyzoo-worker")
        self.process.start()
        child.close()

    def kill(self) -> None:
        if self.process.is_alive():
            self.process.kill()
        self.process.join(5)
        self.conn.close()


class SupervisedPool:
    """``workers`` spawned processes that each run one item at a time (see the module)."""

    def __init__(self, workers: int, initializer: Callable[[], None] = coordinated_worker
                 ) -> None:
        self.workers = int(workers)
        self.initializer = initializer
        self._ctx = multiprocessing.get_context("spawn")
        self._idle: list[_Worker] = []

    def run(self, fn: Callable[[Any], Any], items: Sequence[Any],
            timeout: float | None = None) -> list[Any]:
        """``fn(item)`` for every item, in the order of ``items``: its result, or
        :class:`Lost` if its worker died.  An item's exception is raised here as the worker
        raised it (its traceback added as a note); :class:`ItemTimedOut` for an item that runs
        longer than ``timeout`` seconds.  Whatever leaves this method early (those, or a
        ``KeyboardInterrupt``) kills every worker first."""
        results: list[Any] = [None] * len(items)
        todo = deque(range(len(items)))
        busy: dict[_Worker, tuple[int, float]] = {}
        try:
            while todo or busy:
                while todo and len(busy) < self.workers:
                    worker = self._idle.pop() if self._idle else _Worker(self._ctx,
                                                                         self.initializer)
                    i = todo.popleft()
                    busy[worker] = (i, time.monotonic())
                    try:
                        worker.conn.send((fn, items[i]))
                    except (BrokenPipeError, OSError):
                        pass                    # it died: its sentinel says so below
                self._collect(busy, results, timeout)
        except BaseException:
            self.kill(list(busy))
            raise
        return results

    def _collect(self, busy: dict[_Worker, tuple[int, float]], results: list[Any],
                 timeout: float | None) -> None:
        now = time.monotonic()
        wait_for = 1.0 if timeout is None else max(0.0, min(
            [1.0] + [start + timeout - now for _, start in busy.values()]))
        ready = set(wait([w.conn for w in busy] + [w.process.sentinel for w in busy], wait_for))
        for worker in list(busy):
            i, start = busy[worker]
            if worker.conn in ready:
                try:
                    reply = worker.conn.recv()
                except (EOFError, OSError):
                    reply = None
                if reply is not None:
                    busy.pop(worker)
                    self._idle.append(worker)
                    if reply[0] == "error":
                        err = reply[1]
                        if reply[2]:
                            err.add_note(f"in the worker process:\n{reply[2]}")
                        raise err
                    results[i] = reply[1]
                    continue
            if worker.process.sentinel in ready or not worker.process.is_alive():
                worker.process.join(5)
                results[i] = Lost(worker.process.exitcode)
                busy.pop(worker)
                worker.kill()
            elif timeout is not None and time.monotonic() - start > timeout:
                raise ItemTimedOut(i, timeout)

    def kill(self, workers: Sequence[_Worker] = ()) -> None:
        """Kill every worker now (``workers``: busy ones besides the idle)."""
        for worker in [*workers, *self._idle]:
            worker.kill()
        self._idle = []

    def close(self) -> None:
        """Ask the idle workers to exit, then make sure they have."""
        for worker in self._idle:
            try:
                worker.conn.send(None)
            except OSError:
                pass
        for worker in self._idle:
            worker.process.join(5)
        self.kill()
