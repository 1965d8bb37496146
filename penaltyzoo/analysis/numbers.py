"""How every report, table and figure of the package writes a number: one formatter a kind.

* a rate (a fraction of trials) in percent with one decimal: ``rate(0.8123) == "81.2%"``;
* a difference of two rates in percentage points, signed: ``points(0.012) == "+1.2 pts"``
  (NashConv, a side bias, a gain over a guarantee are differences of rates);
* an interval of rates as ``[a, b]``, in the unit of the number before it:
  ``rate_interval(0.81, 0.77, 0.85) == "81.0% [77.0, 85.0]"``;
* a rating (Elo, Bradley-Terry on the Elo scale) as an integer: ``rating(1203.4) == "1203"``;
* a count with thousands separators: ``count(12000) == "12,000"``;
* any other number in fixed notation with at most :data:`MAX_DECIMALS` decimals, never in
  exponent notation: ``decimal(0.000123) == "0.0001"``, ``decimal(1234.5) == "1,234"``;
* a p-value to two significant digits (one below 0.001), ``"<0.0001"`` below that.

Each returns :data:`MISSING` (a dash) for a missing value (None, NA, NaN).  The words go with
them: a keeper's *save rate* is what it kept out, the *goal rate* what the kicker scored
(:data:`VOCABULARY`).
"""

from __future__ import annotations

import math
import numbers
from typing import Any

import pandas as pd

MISSING = "-"        # the one marker of a missing value, in every report
MAX_DECIMALS = 4     # no report prints a float with more (tests/test_numbers.py checks)
POINTS = " pts"      # the unit of a difference of two rates

# The names of the quantities, once: reports and figures use these words for them.
VOCABULARY = {
    "save rate": "the keeper's share of trials that were not goals, misses included (the "
                 "RoboCup count, the league's payoff)",
    "goal rate": "the kicker's share of trials that were goals: 100% minus the save rate",
    "save rate on target": "the share of shots on target (not wide, not off the post) that "
                           "were not goals: the keeper's own merit, what the side tests use",
    "catch rate": "the share of trials in which the keeper caught the ball",
    "NashConv": "the sum of both sides' best-response gains against the Nash mixtures, in "
                "points of save rate",
    "exploitability": "what a best response takes off (or adds to) the Nash value, in points "
                      "of save rate",
}
# Names the reports used before this glossary, for one quantity or its unit: no report may
# print them (tests/test_numbers.py reads every report writer's output for them).
RETIRED_TERMS = ("non-goal rate", "non_goal_rate", "overall save rate", " pp", "(pp)")


def missing(value: Any) -> bool:
    """None, pandas' NA, or a NaN of any float type."""
    if value is None or value is pd.NA:
        return True
    return isinstance(value, numbers.Real) and math.isnan(value)


def rate(x: Any, digits: int = 1) -> str:
    """A fraction in percent: ``"81.2%"``."""
    return MISSING if missing(x) else f"{100 * x:.{digits}f}%"


def points(d: Any, digits: int = 1, signed: bool = True) -> str:
    """A difference of two fractions in percentage points, signed: ``"+1.2 pts"``; unsigned
    (``"1.2 pts"``) where the words say which way (a gap, an exploitability)."""
    if missing(d):
        return MISSING
    return f"{100 * d:{'+' if signed else ''}.{digits}f}{POINTS}"


def interval(low: Any, high: Any, digits: int = 1, signed: bool = False) -> str:
    """An interval of fractions in percent (or points, ``signed``) without the unit, which the
    number before it carries: ``"[77.0, 85.0]"``; ``"[-, -]"`` when unknown (one seed)."""
    if missing(low) or missing(high):
        return f"[{MISSING}, {MISSING}]"
    sign = "+" if signed else ""
    return f"[{100 * low:{sign}.{digits}f}, {100 * high:{sign}.{digits}f}]"


def rate_interval(x: Any, low: Any, high: Any, digits: int = 1) -> str:
    """``"81.2% [77.0, 85.0]"``: a rate and its interval."""
    return MISSING if missing(x) else f"{rate(x, digits)} {interval(low, high, digits)}"


def points_interval(d: Any, low: Any, high: Any, digits: int = 1, signed: bool = True) -> str:
    """``"+1.2 pts [-0.5, +3.0]"``: a difference of rates and its interval (unsigned, as
    :func:`points`, where the words say which way)."""
    if missing(d):
        return MISSING
    return f"{points(d, digits, signed)} {interval(low, high, digits, signed=signed)}"


def rating(x: Any) -> str:
    """A rating as an integer: ``"1203"``."""
    return MISSING if missing(x) else f"{x:.0f}"


def count(n: Any) -> str:
    """A count (or a mean or median of counts, rounded) with thousands separators:
    ``"12,000"``."""
    return MISSING if missing(n) else f"{float(n):,.0f}"


def decimal(x: Any, significant: int = 3) -> str:
    """Any other number, to ``significant`` digits in fixed notation (at most
    :data:`MAX_DECIMALS` decimals; thousands separated): never ``1.2e+03``."""
    if missing(x):
        return MISSING
    if isinstance(x, numbers.Integral) or float(x).is_integer() and abs(x) >= 1:
        return f"{x:,.0f}"
    magnitude = math.floor(math.log10(abs(x))) if x else 0
    digits = min(MAX_DECIMALS, max(0, significant - 1 - magnitude))
    return f"{x:,.{digits}f}"


def p_value(p: Any) -> str:
    """A p-value to two significant digits, one below 0.001 and ``"<0.0001"`` below that (so
    within :data:`MAX_DECIMALS`)."""
    if missing(p):
        return MISSING
    if p < 1e-4:
        return "<0.0001"
    return f"{p:.1g}" if p < 1e-3 else f"{p:.2g}"
