"""What a rendered frame says in words: the shot's number and, once the referee has spoken, its
outcome (top left), and a legend of what each mark is (along the bottom).

Drawn with pygame's bundled default font (no system font needed, so frames are the same on
every machine).  Each block's rectangle is kept in :attr:`Labels.rects`, so a test can look
where a label sits without a screenshot.
"""

from __future__ import annotations

from typing import Any

TEXT = (230, 230, 230)          # below the ball's white, so a frame's white is the ball
PANEL = (20, 60, 30)
# the outcome's colour: the keeper's outcomes green-ish, the kicker's red
OUTCOME_COLOURS = {"goal": (235, 70, 60), "save": (120, 230, 120), "parried": (120, 230, 120),
                   "post": (200, 200, 120), "wide": (200, 200, 120),
                   "stopped": (200, 200, 200), "timeout": (200, 200, 200)}


class Labels:
    """Draws the header and the legend on a frame; ``legend`` is [(name, colour, style)] with
    style ``"disc"``, ``"ring"`` or ``"line"``."""

    def __init__(self, pygame: Any, size: tuple[int, int],
                 legend: list[tuple[str, tuple[int, int, int], str]]) -> None:
        pygame.font.init()
        self.pg = pygame
        self.size = size
        scale = max(size[0], 320) / 640
        self.font = pygame.font.Font(None, max(14, int(22 * scale)))
        self.big = pygame.font.Font(None, max(18, int(34 * scale)))
        self.legend = legend
        self.rects: dict[str, Any] = {}

    def draw(self, surface: Any, shot: int, cycle: int, outcome: str | None) -> None:
        self._header(surface, shot, cycle, outcome)
        self._legend(surface)

    def _panel(self, surface: Any, rect: Any) -> None:
        shade = self.pg.Surface(rect.size)
        shade.fill(PANEL)
        shade.set_alpha(190)
        surface.blit(shade, rect.topleft)

    def _header(self, surface: Any, shot: int, cycle: int, outcome: str | None) -> None:
        pg = self.pg
        line = self.font.render(f"shot {shot}   cycle {cycle}", True, TEXT)
        parts = [line]
        if outcome is not None:
            parts.append(self.big.render(outcome.upper(), True,
                                         OUTCOME_COLOURS.get(outcome, TEXT)))
        pad = 6
        width = max(p.get_width() for p in parts) + 2 * pad
        height = sum(p.get_height() for p in parts) + pad * (len(parts) + 1)
        rect = pg.Rect(pad, pad, width, height)
        self._panel(surface, rect)
        y = rect.top + pad
        for p in parts:
            surface.blit(p, (rect.left + pad, y))
            y += p.get_height() + pad
        self.rects["header"] = rect
        if outcome is not None:
            self.rects["outcome"] = pg.Rect(rect.left + pad, y - parts[-1].get_height() - pad,
                                            parts[-1].get_width(), parts[-1].get_height())
        else:
            self.rects.pop("outcome", None)

    def _legend(self, surface: Any) -> None:
        pg = self.pg
        pad, mark = 6, 7
        items = [(self.font.render(name, True, TEXT), colour, style)
                 for name, colour, style in self.legend]
        height = max(t.get_height() for t, _, _ in items) + 2 * pad
        width = sum(t.get_width() + 3 * mark + 2 * pad for t, _, _ in items) + pad
        rect = pg.Rect(pad, self.size[1] - height - pad, min(width, self.size[0] - 2 * pad),
                       height)
        self._panel(surface, rect)
        x, cy = rect.left + pad, rect.centery
        for text, colour, style in items:
            centre = (x + mark, cy)
            if style == "disc":
                pg.draw.circle(surface, colour, centre, mark - 1)
            elif style == "ring":
                pg.draw.circle(surface, colour, centre, mark - 1, 1)
            else:
                pg.draw.line(surface, colour, (x, cy), (x + 2 * mark, cy), 2)
            x += 3 * mark
            surface.blit(text, (x, cy - text.get_height() // 2))
            x += text.get_width() + 2 * pad
        self.rects["legend"] = rect
