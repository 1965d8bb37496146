"""The README's ``from penaltyzoo.runner import Match`` path: a match now lives in
:mod:`penaltyzoo.play.match` (also exported as ``penaltyzoo.Match``)."""

from penaltyzoo.play.match import *  # noqa: F403
from penaltyzoo.play.match import __all__  # noqa: F401
