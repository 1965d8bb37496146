"""The deep learners' best-response gap table (penaltyzoo.league.reports.deep_gaps) on payoffs
whose answer is known by construction: a kicker snapshot's goal rate against a keeper mixture,
less the best probe shot's; the table names a game whose exact responses are not computed."""

from __future__ import annotations

import pytest

from penaltyzoo.analysis.report_kit import render_markdown
from penaltyzoo.league.reports.deep_gaps import deep_gap_blocks, kicker_row, worst_gap

# keepers k1, k2; kickers: the snapshot, two probe shots.  saves / n per cell.
PAYOFF = {"keepers": ["k1", "k2"], "kickers": ["snap", "shot[a]", "shot[b]"],
          "saves": [[50, 20, 90], [50, 80, 10]], "n": [[100, 100, 100], [100, 100, 100]]}


def test_kicker_gap_is_its_goals_less_the_best_probe():
    # against k1 0.75, k2 0.25: snap scores 0.5; shot[a] 0.75*0.8+0.25*0.2 = 0.65,
    # shot[b] 0.75*0.1+0.25*0.9 = 0.3
    row = kicker_row(PAYOFF, ["shot[a]", "shot[b]"], "snap", {"k1": 0.75, "k2": 0.25})
    assert row["response"] == "shot[a]"
    assert row["rate"] == pytest.approx(0.5) and row["exact"] == pytest.approx(0.65)


def test_table_shows_each_gap_and_the_missing_exact():
    rows = [{"learner": "d", "population": "kicker", "snapshot": "d@v1", "generation": 1,
             "mixture": {"k1": 1.0}, "rate": 0.5, "exact": 0.65, "gap": -0.15,
             "interval": None, "response": "shot[a]"},
            {"learner": "e", "population": "keeper", "snapshot": "e@v1", "generation": 1,
             "mixture": {"snap": 1.0}, "rate": 0.3, "exact": None, "gap": None,
             "interval": None, "response": None}]
    md = render_markdown(deep_gap_blocks(rows))
    assert "-15.0" in md and "not computed (watching)" in md
    assert worst_gap(rows, "kicker") == pytest.approx(-0.15) and worst_gap(rows, "keeper") is None
    assert deep_gap_blocks([]) == []
