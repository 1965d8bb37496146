"""penaltyzoo: penalty shoot-outs between learning goalkeepers and kickers.

``penaltyzoo.env()`` / ``raw_env()`` make the two-player PettingZoo AEC environment (also
``pettingzoo.make("aec", "penaltyzoo/Penalty-v0")``); ``gymnasium.make("penaltyzoo/Keeper-v0")``
and ``"penaltyzoo/Kicker-v0"`` are the single-agent views.  See the README for the rest.
"""

from __future__ import annotations

import pettingzoo as _pz

from .agent import Agent, AgentContext, BaseAgent, make_agent, register, registered_names
from .env import KEEPER, KICKER, env, raw_env
from .physics import OUTCOMES, Simulator
from .presets import PRESETS, Preset, make_preset

__version__ = "0.1.0"

__all__ = [
    "Agent", "AgentContext", "BaseAgent", "KEEPER", "KICKER", "OUTCOMES", "PRESETS", "Preset",
    "Simulator", "env", "make_agent", "make_preset", "raw_env", "register", "registered_names",
]

if "penaltyzoo/Penalty-v0" not in _pz.aec_registry:
    _pz.register("aec", "penaltyzoo/Penalty-v0", entry_point="penaltyzoo.env:env")

from . import gym_views as _gym_views  # noqa: E402,F401  (registers the Gymnasium views)
