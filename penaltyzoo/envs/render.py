"""Top-down drawing of a penalty: pitch, goal, posts, keeper and its capture radius, ball, trail.

pygame (the ``render`` extra, pygame-ce) is an optional dependency: it is imported when a
:class:`Renderer` is made, so this module (and the env, which imports it) loads without it, and
only drawing asks for it.
"""

from __future__ import annotations

import os

import numpy as np

from penaltyzoo.sim.presets import Preset

GRASS = (46, 122, 60)
LINE = (235, 235, 235)
KEEPER = (240, 200, 40)
KICKER = (200, 60, 60)
BALL = (250, 250, 250)
TRAIL = (180, 220, 180)
REACH = (250, 230, 120)


class Renderer:
    """Draws the simulator to an RGB array, or to a window in ``human`` mode."""

    def __init__(self, preset: Preset, mode: str, fps: int = 10, width: int = 640) -> None:
        try:
            import pygame
        except ImportError as err:  # pragma: no cover - depends on the install
            raise ImportError(
                "rendering needs pygame: pip install 'penaltyzoo[render]' (pygame-ce)") from err
        self.pg = pygame
        self.mode = mode
        self.fps = fps
        p = preset
        self.preset = p
        # view: from behind the goal to past the kicker, the goal mouth and a margin either side
        self.x_min = -p.goal_depth - 0.1 * p.penalty_distance
        self.x_max = p.penalty_distance * 1.15 + p.player_radius * 2
        half = max(p.half_goal * 1.35, p.penalty_distance * 0.45)
        self.y_min, self.y_max = -half, half
        self.scale = width / (self.x_max - self.x_min)
        self.size = (width, int(round((self.y_max - self.y_min) * self.scale)))
        if mode == "human":
            if not os.environ.get("DISPLAY") and os.environ.get("SDL_VIDEODRIVER") is None:
                os.environ["SDL_VIDEODRIVER"] = "dummy"
            pygame.display.init()
            self.window = pygame.display.set_mode(self.size)
            pygame.display.set_caption("penaltyzoo")
            self.clock = pygame.time.Clock()
        self.surface = pygame.Surface(self.size)

    def _px(self, x: float, y: float) -> tuple[int, int]:
        # x to the right, +y (the keeper's left) up the screen
        return (int(round((x - self.x_min) * self.scale)),
                int(round((self.y_max - y) * self.scale)))

    def _r(self, metres: float) -> int:
        return max(1, int(round(metres * self.scale)))

    def draw(self, sim) -> np.ndarray | None:
        pg, p, s = self.pg, self.preset, self.surface
        s.fill(GRASS)
        hg = p.half_goal
        pg.draw.line(s, LINE, self._px(0, self.y_min), self._px(0, self.y_max), 2)
        pg.draw.lines(s, LINE, False, [self._px(0, hg), self._px(-p.goal_depth, hg),
                                       self._px(-p.goal_depth, -hg), self._px(0, -hg)], 2)
        pg.draw.circle(s, LINE, self._px(p.penalty_distance, 0), 3)
        for sign in (1, -1):
            pg.draw.circle(s, LINE, self._px(0, sign * hg), self._r(p.post_radius) + 1)
        if len(sim.trail) > 1:
            pg.draw.lines(s, TRAIL, False, [self._px(*q) for q in sim.trail], 1)
        kx, ky = sim.keeper_pos
        pg.draw.circle(s, REACH, self._px(kx, ky), self._r(p.capture_distance), 1)
        pg.draw.circle(s, KEEPER, self._px(kx, ky), self._r(p.player_radius))
        pg.draw.circle(s, KICKER, self._px(*sim.kicker_body.position), self._r(p.player_radius))
        pg.draw.circle(s, BALL, self._px(*sim.ball_pos), max(3, self._r(p.ball_radius)))
        if self.mode == "human":
            self.window.blit(s, (0, 0))
            pg.event.pump()
            pg.display.flip()
            self.clock.tick(self.fps)
            return None
        return np.ascontiguousarray(np.transpose(pg.surfarray.pixels3d(s), (1, 0, 2)))

    def close(self) -> None:
        if self.mode == "human":
            self.pg.display.quit()
