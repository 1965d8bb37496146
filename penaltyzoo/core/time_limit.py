"""A time limit on a call made in the main thread: a timer signal interrupts it.

Used where a plug-in's code runs in this process (the serial league backend, a config's check
of a kicker's first shot), so that a plug-in that hangs is stopped rather than waited for.
"""

from __future__ import annotations

import signal
import threading
from collections.abc import Callable, Iterator
from contextlib import contextmanager
from typing import Any

__all__ = ["TimeLimitExceeded", "time_limit"]


class TimeLimitExceeded(RuntimeError):
    """A call ran past its time limit."""


@contextmanager
def time_limit(seconds: float | None,
               error: Callable[[], BaseException] | None = None) -> Iterator[None]:
    """Raise ``error()`` (default :class:`TimeLimitExceeded`) in the body once ``seconds``
    have passed.  No limit with ``seconds`` None or 0, or outside the main thread (signals
    reach only the main thread)."""
    if not seconds or threading.current_thread() is not threading.main_thread():
        yield
        return

    def alarm(signum: int, frame: Any) -> None:
        raise error() if error is not None else TimeLimitExceeded(
            f"ran past its time limit of {seconds:g} s")

    old = signal.signal(signal.SIGALRM, alarm)
    signal.setitimer(signal.ITIMER_REAL, seconds)
    try:
        yield
    finally:
        signal.setitimer(signal.ITIMER_REAL, 0)
        signal.signal(signal.SIGALRM, old)
