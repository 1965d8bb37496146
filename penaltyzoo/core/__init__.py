"""The vocabulary and small tools every layer shares: the sides of the goal, the outcomes, seeds,
the version and where a result came from; files written atomically (files), the process pool
(pool) and TOML in and out (toml).  It imports nothing else of the package."""

from penaltyzoo.core.version import __version__

__all__ = ["__version__"]
