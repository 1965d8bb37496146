"""Shared test setup.  pygame must never open a real window or audio device in a test: the SDL
drivers are set to ``dummy`` here, before any test module can import pygame.

PettingZoo's ``__init__`` sets ``SDL_AUDIODRIVER=dsp`` on Linux whenever it is imported, so it is
imported first and overridden after.
"""

from __future__ import annotations

import os

import pettingzoo  # noqa: F401  (sets SDL_AUDIODRIVER on import: overridden below)

os.environ["SDL_VIDEODRIVER"] = "dummy"
os.environ["SDL_AUDIODRIVER"] = "dummy"
os.environ.setdefault("PYGAME_HIDE_SUPPORT_PROMPT", "1")
