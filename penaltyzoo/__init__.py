"""penaltyzoo: penalty shoot-outs between learning goalkeepers and kickers.

``penaltyzoo.env()`` / ``raw_env()`` make the two-player PettingZoo AEC environment (also
``pettingzoo.make("aec", "penaltyzoo/Penalty-v0")``); ``penaltyzoo.parallel_env()`` the
Parallel env where both agents act every cycle (``pettingzoo.make("parallel",
"penaltyzoo/Penalty-v0")``; ``aec_env()`` is it as an every-cycle AEC env);
``gymnasium.make("penaltyzoo/Keeper-v0")`` and ``"penaltyzoo/Kicker-v0"`` are the single-agent
views; :func:`build_agent` and :class:`Match` play any keeper against any kicker.  The package
is layered, one folder a layer, imports only going down: ``sim`` < ``envs`` < ``play`` <
``train`` < ``league`` < ``studies`` < ``cli``, with ``core`` and ``analysis`` leaves any layer
may use.  See the README.
"""

from __future__ import annotations

import pettingzoo as _pz

from penaltyzoo.core.outcomes import OUTCOMES
from penaltyzoo.core.version import __version__
from penaltyzoo.envs.aec import KEEPER, KICKER, env, raw_env
from penaltyzoo.envs.parallel import aec_env, parallel_env
from penaltyzoo.play import gym_views as _gym_views  # noqa: F401  (registers the Gymnasium views)
from penaltyzoo.play.agent import (
    Agent,
    AgentContext,
    BaseAgent,
    build_agent,
    make_agent,
    register,
    registered_names,
)
from penaltyzoo.play.match import Match
from penaltyzoo.sim.physics import Simulator
from penaltyzoo.sim.presets import PRESETS, Preset, make_preset

__all__ = [
    "Agent", "AgentContext", "BaseAgent", "KEEPER", "KICKER", "Match", "OUTCOMES", "PRESETS",
    "Preset", "Simulator", "__version__", "build_agent", "env", "make_agent", "make_preset",
    "aec_env", "parallel_env", "raw_env", "register", "registered_names",
]

if "penaltyzoo/Penalty-v0" not in _pz.aec_registry:
    _pz.register("aec", "penaltyzoo/Penalty-v0", entry_point="penaltyzoo:env")
if "penaltyzoo/Penalty-v0" not in _pz.parallel_registry:
    _pz.register("parallel", "penaltyzoo/Penalty-v0", entry_point="penaltyzoo:parallel_env")
