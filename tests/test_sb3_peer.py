"""The SB3 DQN peer: each variant runs the train-to-criterion-then-evaluate protocol."""

from __future__ import annotations

import pytest

pytest.importorskip("stable_baselines3")

from penaltyzoo.studies.sb3_peer import SB3_VARIANTS, run_sb3  # noqa: E402

ENV_KWARGS = dict(preset="hfo_code", keeper_observation="kinematic", keeper_reward="shaped")


@pytest.mark.parametrize("variant", sorted(SB3_VARIANTS))
def test_tiny_run_is_sane(variant: str) -> None:
    r = run_sb3(variant, seed=0, env_kwargs=ENV_KWARGS, budget_trials=30, eval_trials=20)
    assert r["variant"] == variant and r["seed"] == 0
    assert 0 < r["train_trials"] <= 30
    assert r["trials_to_criterion"] is None or r["trials_to_criterion"] <= r["train_trials"]
    assert r["train_steps"] >= r["train_trials"]  # at least one cycle a trial
    assert 0.0 <= r["accuracy"] <= 1.0
    assert sum(r["outcomes"].values()) == 20
    assert 0.0 <= r["train_seconds"] <= r["wall_seconds"]


def test_the_budget_stops_training() -> None:
    # a streak longer than the budget can never be met: only the budget can stop the run
    r = run_sb3("sb3-default", seed=1, env_kwargs=ENV_KWARGS, budget_trials=10, eval_trials=1,
                streak=11)
    assert r["train_trials"] == 10 and r["trials_to_criterion"] is None


def test_unknown_variant_names_the_valid_ones() -> None:
    with pytest.raises(ValueError, match="sb3-default"):
        run_sb3("nope", seed=0, env_kwargs=ENV_KWARGS, budget_trials=1)
