"""The README's ``from penaltyzoo.agent import build_agent`` path: the agent protocol now lives
in :mod:`penaltyzoo.play.agent` (also exported as ``penaltyzoo.build_agent`` etc.)."""

from penaltyzoo.play.agent import *  # noqa: F403
from penaltyzoo.play.agent import __all__  # noqa: F401
