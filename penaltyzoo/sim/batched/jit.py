"""The kernel's compiler: numba's ``njit(cache=True)`` where numba is installed, else the
functions run as the plain Python they are written in (one definition, two speeds).

``PENALTYZOO_NUMBA=0`` in the environment turns numba off (the tests run the Python path
this way, to check that the two agree).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

try:
    import numba
except ImportError:          # the pure-Python path: correct, and about as slow as pymunk's
    numba = None

ENABLED = numba is not None and os.environ.get("PENALTYZOO_NUMBA", "1") != "0"


def kernel(func: Callable[..., Any]) -> Callable[..., Any]:
    """``func`` compiled by numba (cached on disk, so only the first run pays the compile),
    or ``func`` itself without numba."""
    if ENABLED:
        return numba.njit(cache=True)(func)
    return func


def inlined(func: Callable[..., Any]) -> Callable[..., Any]:
    """:func:`kernel`, inlined into its numba callers: for the random stream's draws, called a
    few times a cycle, whose calls otherwise cost about a fifth of the kernel's time with
    noise on (inlining everything saves no more and multiplies the compile time by five)."""
    if ENABLED:
        return numba.njit(cache=True, inline="always")(func)
    return func


def generator_list(generators: list) -> Any:
    """numpy Generators as a list the compiled functions can draw from (numba's typed list,
    whose entries share their streams with the Python objects), or the list itself."""
    if ENABLED:
        return numba.typed.List(generators)
    return list(generators)
