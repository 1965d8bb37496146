"""league-eval in ``watching`` with the kicker's exact reply (league.equilibrium.
watching_league): the backward induction over the keeper's sampled run-ups, measured against
the keeper itself in the single env; chosen over the best timed strategy when the figure it
was chosen on is better, and reported on its fresh trials."""

from __future__ import annotations

import pytest
from test_league_mixture import _measurements

from penaltyzoo.envs.scenarios import scenario_env
from penaltyzoo.league.equilibrium.exploitability import nash_conv_table
from penaltyzoo.league.equilibrium.watching_league import exact_kicker_record, goal_interval
from penaltyzoo.league.workers.tasks import AgentPayload


def _record(chosen_on: float, counts: list[int]) -> dict:
    return {"label": "exact[tree]", "counts": counts, "chosen_on": chosen_on,
            "blind": {"label": "timed[+22.6,70@5]", "counts": [1000, 300], "chosen_on": 0.6}}


def test_the_exact_kicker_is_reported_on_its_fresh_trials():
    m = _measurements(shots=[[100, 40], [100, 30]], plans=[[100, 50]], mixture=[400, 160],
                      chosen_shot=[100, 33], chosen_plan=[100, 45])
    m["exact_kicker"] = _record(0.75, [1000, 280])     # chosen at 25% saves, fresh 28%
    m["chosen_shot"] = {"label": "exact[tree]", "counts": [1000, 280]}
    t = nash_conv_table(m, draws=50)
    assert t["kicker_best_response"]["value"] == pytest.approx(0.28)
    assert t["exact_kicker"]["goals"] == pytest.approx(0.72)
    assert t["exact_kicker_blind"]["goals"] == pytest.approx(0.70)
    assert t["selected"]["kicker_best_response"] == pytest.approx(0.25)
    assert goal_interval(m["exact_kicker"])[1] < 0.72 < goal_interval(m["exact_kicker"])[2]


def test_the_kicker_answers_a_keeper_that_commits_early():
    """A plan keeper dashing to +y from the start: its run-ups are that one sequence, and the
    reply waits to see it and shoots to -y, scoring at least as often as any timed shot."""
    keeper = AgentPayload("plan", "plan", {"action": 2, "hold": 6})
    rec = exact_kicker_record(scenario_env("watching"), keeper, fresh=300, seed=1,
                              cell_trials=100)
    assert rec["run_ups"] == [[2] * 6] and rec["run_up_counts"] == [300]
    goals, lo, hi = goal_interval(rec)
    assert goals > 0.8 and lo < goals < hi
    blind = goal_interval(rec["blind"])[0]
    assert goals >= blind - 0.08
