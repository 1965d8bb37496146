"""The Parallel API (envs/parallel.py): PettingZoo's own tests on every mode and scenario, the
round trips through the AEC conversions, the info contract, masks and no-ops, and equivalence
with the turn-based AEC env."""

from __future__ import annotations

import warnings

import numpy as np
import pettingzoo
import pytest
from pettingzoo.test import api_test, parallel_api_test, parallel_seed_test, seed_test
from pettingzoo.test.parallel_test import sample_action
from pettingzoo.utils.conversions import (
    aec_to_parallel,
    aec_to_parallel_wrapper,
    parallel_to_aec,
    parallel_to_aec_wrapper,
)
from pettingzoo.utils.wrappers import OrderEnforcingWrapper

import penaltyzoo
from penaltyzoo import KEEPER, KICKER
from penaltyzoo.envs.infos import INFO_KEYS
from penaltyzoo.envs.scenarios import SCENARIO_REGISTRY, scenario_env

MODES = {
    "box": {},
    "aim": {"kicker_actions": "aim"},
    "homogeneous": {"homogeneous": True},
    "homogeneous-info": {"homogeneous": True, "action_mask": "info"},
    "homogeneous-kinematic": {"homogeneous": True, "keeper_observation": "kinematic"},
    "aim-no-mask": {"kicker_actions": "aim", "action_mask": "none"},
    "aim-mask-in-obs": {"kicker_actions": "aim", "action_mask": "observation"},
    "truncated": {"kicker_actions": "aim", "max_cycles": 3},
    "run-up-waiting": {"kicker_actions": "aim", "run_up_cycles": 3, "kicker_may_wait": True},
}
for _name in SCENARIO_REGISTRY.names():
    MODES[f"scenario-{_name}"] = scenario_env(_name)
    MODES[f"scenario-{_name}-homogeneous"] = {**scenario_env(_name), "homogeneous": True}
    if scenario_env(_name).get("kicker_actions") == "aim":
        MODES[f"scenario-{_name}-waiting"] = {**scenario_env(_name), "kicker_may_wait": True,
                                              "homogeneous": True}


def _quiet(kw):
    """PettingZoo's warnings become errors, except the ones a mode means to cause."""
    warnings.simplefilter("error")
    # the kicker's observation at reset with no run-up is the penalty spot: zeros
    warnings.filterwarnings("ignore", "Observation numpy array is all zeros")
    if not kw.get("homogeneous"):
        for m in ("The class of", "Agents have different", "Observations are different shapes"):
            warnings.filterwarnings("ignore", m)


@pytest.mark.parametrize("mode", list(MODES))
def test_pettingzoo_parallel_and_aec_tests_pass(mode):
    kw = MODES[mode]
    with warnings.catch_warnings():
        _quiet(kw)
        parallel_api_test(penaltyzoo.parallel_env(**kw), num_cycles=400)
        parallel_seed_test(lambda: penaltyzoo.parallel_env(**kw), num_cycles=200)
        aec = penaltyzoo.aec_env(**kw)
        assert aec.metadata["is_parallelizable"]
        api_test(aec, num_cycles=200)
        seed_test(lambda: penaltyzoo.aec_env(**kw), num_cycles=200)
        par = aec_to_parallel_wrapper(OrderEnforcingWrapper(
            parallel_to_aec_wrapper(penaltyzoo.parallel_env(**kw))))
        parallel_api_test(par, num_cycles=400)
    p = penaltyzoo.parallel_env(**kw)
    assert aec_to_parallel(parallel_to_aec(p)) is p


def test_pettingzoo_make_builds_the_parallel_env():
    env = pettingzoo.make("parallel", "penaltyzoo/Penalty-v0", homogeneous=True)
    assert isinstance(env.unwrapped, penaltyzoo.envs.parallel.PenaltyParallelEnv)
    assert env.metadata["is_parallelizable"] is True
    assert env.unwrapped.game.max_cycles == 200


def test_the_turn_based_aec_env_says_it_is_not_parallelizable():
    assert penaltyzoo.env().metadata["is_parallelizable"] is False
    with pytest.raises(AssertionError):
        aec_to_parallel(penaltyzoo.env())


@pytest.mark.parametrize("mode", ["box", "homogeneous", "homogeneous-info", "run-up-waiting",
                                  "truncated"])
def test_infos_have_the_same_numeric_keys_every_step(mode):
    env = penaltyzoo.parallel_env(**MODES[mode])
    for seed in range(12):
        obs, infos = env.reset(seed=seed)
        keys = {a: set(i) for a, i in infos.items()}
        assert keys[KEEPER] >= set(INFO_KEYS)
        while env.agents:
            acts = {a: sample_action(env, obs, a, infos) for a in env.agents}
            obs, rewards, terms, truncs, infos = env.step(acts)
            for a, info in infos.items():
                assert set(info) == keys[a]
                for k, v in info.items():
                    arr = np.asarray(v)
                    assert arr.dtype.kind in "biuf" and np.all(np.isfinite(arr)), (k, v)
            assert all(np.isfinite(r) for r in rewards.values())
        assert terms[KICKER] == terms[KEEPER] and truncs[KICKER] == truncs[KEEPER]
        record = env.last_record
        assert infos[KEEPER]["outcome"] == penaltyzoo.OUTCOMES.index(record["outcome"])
        assert infos[KEEPER]["keeper_steps"] == record["keeper_steps"]


@pytest.mark.parametrize("mode", ["aim", "box", "scenario-contested"])
def test_same_seed_same_actions_same_trial_as_the_aec_env(mode):
    kw = MODES[mode]
    for seed in range(15):
        rng = np.random.default_rng(seed)
        aec = penaltyzoo.raw_env(**kw)
        aec.reset(seed=seed)
        par = penaltyzoo.parallel_env(**kw)
        par.reset(seed=seed)
        kick = (int(rng.integers(par.n_shots)) if par.kicker_discrete
                else aec.action_space(KICKER).sample())
        aec.step(kick)
        returns_aec = dict.fromkeys((KICKER, KEEPER), 0.0)
        returns_par = dict(returns_aec)
        first = True
        while par.agents:
            k = int(rng.integers(par.n_keeper))
            aec.step(k)
            _, rewards, *_ = par.step({KICKER: kick if first or not par.kicker_discrete
                                       else par.wait_index, KEEPER: k})
            for a in returns_aec:
                returns_aec[a] += aec.rewards[a]
                returns_par[a] += rewards[a]
            first = False
        for field, value in aec.last_record.items():
            other = par.last_record[field]
            assert value == other or (value != value and other != other), field
        assert returns_aec == returns_par


def test_the_kicker_waits_then_must_shoot_and_its_noop_is_the_wait():
    env = penaltyzoo.parallel_env(kicker_actions="aim", run_up_cycles=2, kicker_may_wait=True,
                                  masked_actions="raise")
    obs, infos = env.reset(seed=0)
    wait = env.wait_index
    assert infos[KICKER]["action_mask"].tolist() == [1] * env.n_shots + [1]
    env.step({KICKER: wait, KEEPER: 0})
    _, _, _, _, infos = env.step({KICKER: wait, KEEPER: 0})
    # cycle 2 = run_up_cycles: the wait is masked, the kicker must shoot
    assert infos[KICKER]["action_mask"].tolist() == [1] * env.n_shots + [0]
    with pytest.raises(ValueError, match="masked"):
        env.step({KICKER: wait, KEEPER: 0})
    _, _, _, _, infos = env.step({KICKER: 0, KEEPER: 0})
    assert infos[KICKER]["shot_taken"] and not env.game.kicker_may_wait_now()
    assert infos[KICKER]["action_mask"].tolist() == [0] * env.n_shots + [1]
    with pytest.raises(ValueError, match=rf"valid actions: \[{wait}\]"):
        env.step({KICKER: 0, KEEPER: 0})


def test_masked_actions_become_the_documented_noops():
    env = penaltyzoo.parallel_env(homogeneous=True, action_mask="info")
    assert env.n_keeper < env.action_space(KEEPER).n         # the keeper has padding
    obs, infos = env.reset(seed=3)
    pad = env.action_space(KEEPER).n - 1
    x0 = env.game.sim_state.keeper_x
    # the kicker's wait at the first step is masked: it shoots a drawn shot instead
    _, _, _, _, infos = env.step({KICKER: env.wait_index, KEEPER: pad})
    assert infos[KICKER]["shot_taken"]
    assert env.game.sim_state.keeper_vx == 0.0 and env.game.sim_state.keeper_x == x0


def test_bad_options_and_actions_name_the_choices():
    with pytest.raises(ValueError, match="action_mask must be one of"):
        penaltyzoo.parallel_env(action_mask="both")
    with pytest.raises(ValueError, match="needs a Discrete kicker"):
        penaltyzoo.parallel_env(action_mask="observation")
    with pytest.raises(ValueError, match="homogeneous=True needs kicker_actions='aim'"):
        penaltyzoo.parallel_env(homogeneous=True, kicker_actions="box")
    env = penaltyzoo.parallel_env(kicker_actions="aim")
    env.reset(seed=0)
    with pytest.raises(ValueError, match="missing"):
        env.step({KEEPER: 0})
    with pytest.raises(ValueError, match=r"keeper_0 action must be an integer in \[0, 6\)"):
        env.step({KICKER: 0, KEEPER: 9})


@pytest.mark.parametrize("mode", ["box", "aim", "run-up-waiting"]
                         + [m for m in MODES if m.startswith("scenario-") and "homog" not in m])
def test_pettingzoo_aec_tests_pass_on_the_turn_based_env(mode):
    kw = {k: v for k, v in MODES[mode].items() if k not in ("homogeneous", "action_mask")}
    with warnings.catch_warnings():
        _quiet({})
        api_test(penaltyzoo.env(**kw), num_cycles=200)
        seed_test(lambda: penaltyzoo.env(**kw), num_cycles=200)
