"""Tables over trial records, in one import: save rates by side, band and angle; side-bias
tests and their verdicts; kickers.

Every table is pure: it takes the flat trial-record DataFrame (:mod:`penaltyzoo.play.records`)
and returns a new DataFrame, with no I/O.  Sides are named from the keeper's point of view
(:mod:`penaltyzoo.core.sides`).

Two save rates are reported, because a kicker's misses must not flatter a keeper:

* the **save rate on target** (``save_rate``): among shots on target (``ON_TARGET``: everything
  but ``wide`` and ``post``), the share that were not goals.  This is the keeper's own merit and
  the rate every test here uses;
* the **save rate** over all trials (``overall_save_rate``, shown in the reports as
  ``save_rate_all_trials``): every trial that was not a goal, the RoboCup count in which a miss
  counts for the keeper (the glossary: :data:`penaltyzoo.analysis.numbers.VOCABULARY`).

Grouping (``by``) accepts any record column or list of columns; groups come out in order of
first appearance, so phases stay in training order.  An empty frame gives an empty table with
the same columns.

Where each lives: :mod:`~penaltyzoo.analysis.grouping` (grouping and counting, the columns),
:mod:`~penaltyzoo.analysis.rates` (the rate and outcome tables),
:mod:`~penaltyzoo.analysis.side_test` (the left-vs-right test),
:mod:`~penaltyzoo.analysis.verdicts` (its verdict in words),
:mod:`~penaltyzoo.analysis.kickers` (the kicker table).
"""

from __future__ import annotations

from penaltyzoo.analysis.grouping import (
    COUNT_COLUMNS,
    NO_SIDE,
    RATE_COLUMNS,
    SIDE_ORDER,
    Keys,
    sides_from_y,
)
from penaltyzoo.analysis.kickers import kicker_table
from penaltyzoo.analysis.rates import (
    angle_table,
    band_table,
    outcome_table,
    save_table,
    side_table,
)
from penaltyzoo.analysis.side_test import ADJUSTMENTS, TEST_NAMES, TESTS, side_bias
from penaltyzoo.analysis.verdicts import SideVerdict, verdict_text

__all__ = [
    "ADJUSTMENTS", "COUNT_COLUMNS", "NO_SIDE", "RATE_COLUMNS", "SIDE_ORDER", "TESTS",
    "TEST_NAMES", "Keys", "SideVerdict", "angle_table", "band_table", "kicker_table",
    "outcome_table", "save_table", "side_bias", "side_table", "sides_from_y", "verdict_text",
]
