"""Training on the batched engine (``[train] envs = N``): the same records, checkpoints and
summary as a scalar run, the trials in order, and resume."""

from __future__ import annotations

import copy

import numpy as np
import pandas as pd
import pytest

from penaltyzoo.core.seeds import trial_seed
from penaltyzoo.envs.aec import KEEPER, raw_env
from penaltyzoo.play.agent import build_agent
from penaltyzoo.play.records import read_records
from penaltyzoo.train.config import config_to_dict, parse_config
from penaltyzoo.train.run import TrainingRun

SMALL = {
    "name": "small",
    "env": {"preset": "hfo_code", "keeper_reward": "shaped", "keeper_observation": "kinematic"},
    "keeper": {"spec": "dqn", "args": {"hidden": [16, 16], "lr": 1e-3, "train_every": 2,
                                       "warmup_steps": 100, "reward_scale": 0.01, "n_step": 3,
                                       "mirror": True}},
    "phases": [{"name": "a", "max_trials": 50, "promotion": {"rule": "never"},
                "kicker": {"spec": "spread", "args": {"angle_range": [-30, 30]}}}],
    "evaluation": {"trials": 30},
    "run": {"checkpoint_every": 20, "flush_every": 15, "tensorboard": False},
    "train": {"envs": 8},
}


def _config(**changes):
    data = copy.deepcopy(SMALL)
    data.update(changes)
    return parse_config(data)


def _records(run_dir):
    return read_records(run_dir).drop(columns=["run"])


@pytest.mark.parametrize("envs", [0, -1, True, "8", 2.0, 5000])
def test_a_bad_envs_is_refused_by_name(envs):
    with pytest.raises(ValueError, match="train.envs"):
        _config(train={"envs": envs})


def test_a_config_without_train_resolves_as_before():
    data = copy.deepcopy(SMALL)
    del data["train"]
    cfg = parse_config(data)
    assert cfg.envs == 1 and "train" not in config_to_dict(cfg)
    assert config_to_dict(_config())["train"] == {"envs": 8}


def test_a_keeper_that_cannot_act_in_batches_is_refused(tmp_path):
    cfg = _config(keeper={"spec": "guess", "args": {"guess_y": 1.0}})
    with pytest.raises(ValueError, match="act_batch"):
        TrainingRun(cfg, tmp_path / "run", progress=False).run()
    assert not (tmp_path / "run").exists()


def test_batched_trials_are_the_scalar_runs_trials_in_order(tmp_path):
    """Every trial once, in order, with the scalar run's seed and shot (the kicker's stream);
    the evaluation as long as asked."""
    batched = TrainingRun(_config(), tmp_path / "b", seed=3, progress=False).run()
    scalar_data = copy.deepcopy(SMALL)
    del scalar_data["train"]
    scalar = TrainingRun(parse_config(scalar_data), tmp_path / "s", seed=3,
                         progress=False).run()
    b, s = _records(tmp_path / "b"), _records(tmp_path / "s")
    assert list(b.trial) == list(range(80))
    assert list(b.seed) == [trial_seed(3, t) for t in range(80)] == list(s.seed)
    assert list(b.phase) == ["a"] * 50 + ["eval"] * 30
    np.testing.assert_array_equal(b.shot_angle_deg, s.shot_angle_deg)
    assert batched["status"] == scalar["status"] == "passed"
    assert batched["evaluation"]["trials"] == 30
    # the keeper learnt from every training trial, and from nothing else
    assert batched["keeper"]["stats"]["trials"] == 50
    assert batched["keeper"]["stats"]["steps"] == int(b.keeper_steps[:50].sum())


def test_a_promoted_phase_stops_at_its_criterion(tmp_path):
    phases = [{"name": "a", "max_trials": 40, "promotion": {"rule": "streak", "k": 1,
                                                            "counts": ["save", "goal"]},
               "kicker": {"spec": "spread"}}]
    summary = TrainingRun(_config(phases=phases), tmp_path / "r", progress=False).run()
    records = _records(tmp_path / "r")
    assert summary["phases"][0]["trials_to_criterion"] == 1
    assert list(records.phase[:2]) == ["a", "eval"]
    assert summary["keeper"]["stats"]["trials"] == 1     # the trials in flight were dropped


def test_a_run_stopped_at_a_checkpoint_resumes_to_the_same_run(tmp_path):
    cfg = _config()
    TrainingRun(cfg, tmp_path / "straight", progress=False).run()
    cut = TrainingRun(cfg, tmp_path / "cut", progress=False, stop_after=40).run()
    assert cut["status"] == "interrupted" and cut["trial"] == 40
    TrainingRun(cfg, tmp_path / "cut", progress=False).run()
    straight, resumed = _records(tmp_path / "straight"), _records(tmp_path / "cut")
    assert list(resumed.trial) == list(range(80))
    np.testing.assert_array_equal(straight.to_numpy(), resumed.to_numpy())


def test_a_run_stopped_inside_a_chunk_records_every_trial_once(tmp_path):
    cfg = _config()
    TrainingRun(cfg, tmp_path / "cut", progress=False, stop_after=33).run()
    summary = TrainingRun(cfg, tmp_path / "cut", progress=False).run()
    assert list(_records(tmp_path / "cut").trial) == list(range(80))
    assert summary["status"] == "passed"


def test_act_batch_is_act_row_by_row_when_greedy():
    env = raw_env(keeper_observation="kinematic")
    keeper = build_agent("dqn", "keeper", env, 5, hidden=[8])
    keeper.train(False)
    obs = np.random.default_rng(0).normal(size=(12, env.observation_space(KEEPER).shape[0]))
    obs = obs.astype(np.float32)
    assert list(keeper.act_batch(obs)) == [keeper.act(o) for o in obs]


def test_act_batch_explores_in_warm_up():
    env = raw_env(keeper_observation="kinematic")
    keeper = build_agent("dqn", "keeper", env, 5, hidden=[8], warmup_steps=10)
    keeper.train(True)
    obs = np.zeros((4000, env.observation_space(KEEPER).shape[0]), np.float32)
    counts = np.bincount(keeper.act_batch(obs), minlength=keeper.n_actions)
    assert counts.min() > 4000 / keeper.n_actions * 0.8       # uniform, not one greedy action


def test_the_evaluation_does_not_depend_on_how_many_games_play_it(tmp_path):
    runs = {}
    for n in (1, 4, 32):
        cfg = _config(train={"envs": 8, "eval_envs": n})
        runs[n] = TrainingRun(cfg, tmp_path / f"e{n}", progress=False).run()
        records = _records(tmp_path / f"e{n}")
        runs[n] = records[records.phase == "eval"]
    np.testing.assert_array_equal(runs[4].to_numpy(), runs[32].to_numpy())
    # and a scalar evaluation (eval_envs = 1) plays the same trials, to rounding
    floats = runs[1].select_dtypes("float").columns
    pd.testing.assert_frame_equal(runs[1].drop(columns=floats), runs[32].drop(columns=floats))
    np.testing.assert_allclose(runs[1][floats], runs[32][floats], rtol=1e-9, atol=1e-9)
