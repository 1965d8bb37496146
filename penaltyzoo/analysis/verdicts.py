"""A keeper's side-bias verdict in words: one row of the side-bias test as one sentence.

The numbers are written with the report kit's formatters
(:mod:`penaltyzoo.analysis.report_kit`), so a verdict reads the same in the terminal and in
every report, and a missing value prints as :data:`~penaltyzoo.analysis.report_kit.MISSING`.
"""

from __future__ import annotations

import math
from dataclasses import dataclass

import pandas as pd

from penaltyzoo.analysis import numbers
from penaltyzoo.analysis.report_kit import missing, p_text
from penaltyzoo.analysis.side_test import TEST_NAMES
from penaltyzoo.core.sides import LEFT, RIGHT


@dataclass(frozen=True)
class SideVerdict:
    """A keeper's left-vs-right verdict: one row of
    :func:`penaltyzoo.analysis.side_test.side_bias`, typed."""

    weak_side: str
    save_rate_left: float
    save_rate_left_low: float
    save_rate_left_high: float
    save_rate_right: float
    save_rate_right_low: float
    save_rate_right_high: float
    bias: float
    bias_low: float
    bias_high: float
    test: str
    p_value: float
    p_adjusted: float
    n: int

    @classmethod
    def from_row(cls, row: pd.Series | dict) -> SideVerdict:
        get = row.get if isinstance(row, dict) else row.__getitem__
        return cls(**{f: get(f) for f in cls.__dataclass_fields__})

    def text(self) -> str:
        """One line, e.g. ``weak side: left (save rate 61% [55, 67] vs 88% [84, 91] on the
        right; Fisher p=0.0003, n=412)``."""
        left = _rate_text(self.save_rate_left, self.save_rate_left_low, self.save_rate_left_high)
        right = _rate_text(
            self.save_rate_right, self.save_rate_right_low, self.save_rate_right_high
        )
        if self.weak_side == RIGHT:
            rates = f"save rate {right} vs {left} on the left"
        elif self.weak_side == LEFT:
            rates = f"save rate {left} vs {right} on the right"
        else:
            rates = f"save rate {left} on the left vs {right} on the right"
        p = f"{TEST_NAMES.get(self.test, self.test)} p{_p_relation(self.p_value)}"
        if _differs(self.p_value, self.p_adjusted):
            p += f", Holm-adjusted p{_p_relation(self.p_adjusted)}"
        return f"weak side: {self.weak_side} ({rates}; {p}, n={int(self.n)})"


def verdict_text(row: pd.Series | dict) -> str:
    """One-line human sentence for a row of :func:`penaltyzoo.analysis.side_test.side_bias`."""
    return SideVerdict.from_row(row).text()


def _rate_text(rate: float, low: float, high: float) -> str:
    """``"61% [55, 67]"``: whole percents, the unit once."""
    return numbers.rate_interval(rate, low, high, 0)


def _p_relation(p: float) -> str:
    """``"=0.0003"``, ``"<0.0001"`` or ``"=-"``: the relation and the value."""
    text = p_text(p)
    return text if text.startswith("<") else f"={text}"


def _differs(a: float, b: float) -> bool:
    if missing(a) or missing(b):
        return False
    return not math.isclose(a, b, rel_tol=1e-9)
