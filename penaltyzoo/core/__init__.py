"""The vocabulary and small tools every layer shares: the sides of the goal, the outcomes, the
version and where a result came from.  It imports nothing else of the package."""

from penaltyzoo.core.version import __version__

__all__ = ["__version__"]
