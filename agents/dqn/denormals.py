"""Flushing subnormal floats to zero, the CPU's flag that numpy's arithmetic obeys too.

When ReLU units die (the thesis's lr 0.1 kills most of a 10-unit layer), their gradients are
exactly zero and Adam's moment estimates decay geometrically into the subnormal range, where x86
arithmetic is ~100x slower (an update took 30 ms instead of 0.3).  Flushing them to zero changes
no result that matters and keeps the cost flat.  It was ``torch.set_flush_denormal(True)``; on
Linux x86-64 the same two bits of the SSE control register (flush-to-zero and
denormals-are-zero, as torch sets them) are set here through the C library's ``fesetenv``,
without importing torch; elsewhere torch does it.  The flag belongs to the calling thread.
"""

from __future__ import annotations

import ctypes
import platform
import sys

_FENV_BYTES = 64           # glibc's fenv_t on x86-64 is 32 bytes: room to spare
_MXCSR_OFFSET = 28         # its last field, after the x87 environment
_FTZ_DAZ = 0x8000 | 0x0040


def _glibc_x86_64() -> bool:
    return sys.platform.startswith("linux") and platform.machine() in ("x86_64", "AMD64")


def flush_denormals() -> bool:
    """Set flush-to-zero and denormals-are-zero on this thread; whether it could be set."""
    if _glibc_x86_64():
        try:
            libm = ctypes.CDLL("libm.so.6")
            env = (ctypes.c_uint8 * _FENV_BYTES)()
            if libm.fegetenv(env) == 0:
                field = slice(_MXCSR_OFFSET, _MXCSR_OFFSET + 4)
                mxcsr = int.from_bytes(bytes(env[field]), "little") | _FTZ_DAZ
                env[field] = list(mxcsr.to_bytes(4, "little"))
                if libm.fesetenv(env) == 0:
                    return True
        except OSError:      # another C library (musl): torch's way below
            pass
    import torch

    return bool(torch.set_flush_denormal(True))
