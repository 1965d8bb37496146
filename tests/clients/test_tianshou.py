"""Tianshou 2 DQN through its documented entry point (``Collector``, ``VectorReplayBuffer``,
``Algorithm.run_training`` with ``OffPolicyTrainerParams``): on
``gymnasium.make("penaltyzoo/Keeper-v0")`` unchanged (its numeric infos go into the buffer as
they are) and, as in Tianshou's tic-tac-toe tutorial (a DQN against
``MARLRandomDiscreteMaskedOffPolicyAlgorithm``), on its multi-agent ``PettingZooEnv`` over
``penaltyzoo.aec_env(homogeneous=True)``: the keeper a DQN, the kicker a random masked policy.

Each trains for a fixed budget and its greedy keeper must save more than a random keeper
(:func:`tests.clients.clientkit.assert_beats_random`: Wilson 95% intervals over 300 fresh trials
that do not overlap). A random keeper saves 36 of them (0.12 [0.088, 0.162]), so a keeper passes
from 61 saves (0.203) on. Binomial tails at n=300: a keeper no better than random (0.12) passes with
probability 3e-5; one whose true rate is 0.30 fails with probability 6e-5 (0.25: 0.025). On these
budgets the trained keepers of training seeds 0-4 saved 0.37-0.69 on Keeper-v0 and, for seeds 1 and
3, 0.31-0.55 on the PettingZooEnv (0.29-0.41 for seeds 0, 1, 3 at 3000 turns), so the test fails on
a keeper that did not learn and does not flake on one that did."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("tianshou")

import gymnasium as gym  # noqa: E402
import torch  # noqa: E402
from tianshou.algorithm import (  # noqa: E402
    DQN,
    MARLRandomDiscreteMaskedOffPolicyAlgorithm,
    MultiAgentOffPolicyAlgorithm,
)
from tianshou.algorithm.modelfree.dqn import DiscreteQLearningPolicy  # noqa: E402
from tianshou.algorithm.optim import AdamOptimizerFactory  # noqa: E402
from tianshou.data import Batch, Collector, CollectStats, VectorReplayBuffer  # noqa: E402
from tianshou.env import DummyVectorEnv  # noqa: E402
from tianshou.env.pettingzoo_env import PettingZooEnv  # noqa: E402
from tianshou.trainer import OffPolicyTrainerParams  # noqa: E402
from tianshou.utils.net.common import Net  # noqa: E402

import penaltyzoo  # noqa: E402
from penaltyzoo import KEEPER, KICKER  # noqa: E402
from tests.clients.clientkit import assert_beats_random, save_rate  # noqa: E402

KW = {"keeper_observation": "kinematic", "keeper_reward": "shaped"}
MARL_KW = {"homogeneous": True, **KW}


def _train(algo, make, steps: int, **extra) -> None:
    """Tianshou's off-policy recipe: 4 training envs, a warm-up of random-ish steps, then
    ``run_training`` for one epoch of ``steps`` env steps (no test collector: the save rate
    below is the test)."""
    train_envs = DummyVectorEnv([make for _ in range(4)])
    train_envs.seed(0)
    train = Collector[CollectStats](algo, train_envs, VectorReplayBuffer(20_000, 4),
                                    exploration_noise=True)
    train.reset()
    train.collect(n_step=256)
    algo.run_training(OffPolicyTrainerParams(
        training_collector=train, test_collector=None, max_epochs=1, epoch_num_steps=steps,
        collection_step_num_env_steps=12, batch_size=128,
        update_step_num_gradient_steps_per_sample=0.5, show_progress=False, **extra))


def _seed():
    torch.manual_seed(0)
    np.random.seed(0)     # Tianshou's epsilon-greedy draws from numpy's global generator


def _dqn(obs_space, action_space, **kwargs) -> DQN:
    net = Net(state_shape=obs_space.shape, action_shape=action_space.n, hidden_sizes=[64, 64])
    policy = DiscreteQLearningPolicy(model=net, action_space=action_space, eps_training=0.1,
                                     eps_inference=0.0)
    return DQN(policy=policy, optim=AdamOptimizerFactory(lr=1e-3), target_update_freq=200,
               **kwargs)


def test_the_keeper_view_fills_a_buffer_without_nans():
    _seed()
    make = lambda: gym.make("penaltyzoo/Keeper-v0", **KW)  # noqa: E731
    env = make()
    algo = _dqn(env.observation_space, env.action_space)
    buffer = VectorReplayBuffer(2000, 2)
    Collector[CollectStats](algo, DummyVectorEnv([make, make]), buffer,
                            exploration_noise=True).collect(n_step=400, reset_before_collect=True)
    assert not buffer.hasnull()
    outcomes = buffer.info.outcome[: len(buffer)]
    assert (outcomes >= -1).all() and (outcomes >= 0).any()    # trials ended inside the buffer


@pytest.mark.slow
def test_dqn_on_keeper_v0_beats_a_random_keeper():
    _seed()
    make = lambda: gym.make("penaltyzoo/Keeper-v0", **KW)  # noqa: E731
    env = make()
    algo = _dqn(env.observation_space, env.action_space, gamma=0.95, n_step_return_horizon=3)
    _train(algo, make, 4000)

    def act(obs, info):
        with torch.no_grad():
            return int(algo.policy(Batch(obs=obs[None], info={})).act[0])

    assert_beats_random(save_rate(act, **KW), **KW)


def test_pettingzoo_env_takes_the_homogeneous_aec_env():
    env = PettingZooEnv(penaltyzoo.aec_env(**MARL_KW))
    obs, _ = env.reset(seed=0)
    assert obs["agent_id"] == KICKER and not list(obs["mask"])[-1]   # no wait yet
    obs, *_ = env.step(0)
    assert obs["agent_id"] == KEEPER and sum(obs["mask"]) == 6


@pytest.mark.slow
def test_a_dqn_keeper_on_its_pettingzoo_env_beats_a_random_keeper():
    _seed()
    make = lambda: PettingZooEnv(penaltyzoo.aec_env(**MARL_KW))  # noqa: E731
    env = make()
    assert env.agents == [KICKER, KEEPER]
    # PettingZooEnv stores the AEC game as one sequence of turns (kicker, keeper, kicker...):
    # an n-step target bootstraps on the row n turns on, so n is a multiple of the 2 agents
    # (the keeper bootstraps on its own observation) and gamma per turn is gamma per cycle ** 0.5;
    # 6 turns are the 3 cycles of the single-agent test (at 2 turns training seed 1 saved 0.20)
    keeper = _dqn(env.observation_space["observation"], env.action_space, gamma=0.95 ** 0.5,
                  n_step_return_horizon=6)
    ma = MultiAgentOffPolicyAlgorithm(
        algorithms=[MARLRandomDiscreteMaskedOffPolicyAlgorithm(env.action_space), keeper],
        env=env)
    # 4000 turns are the 2000 cycles (about 140 trials) of 4000 Keeper-v0 steps
    _train(ma, make, 4000, multi_agent_return_reduction=lambda r: r[:, env.agent_idx[KEEPER]])
    policy = ma.get_algorithm(KEEPER).policy

    def act(obs, info):
        with torch.no_grad():
            batch = Batch(obs=Batch(obs=obs["observation"][None],
                                    mask=obs["action_mask"][None] == 1,
                                    agent_id=np.array([KEEPER])), info={})
            return int(policy(batch).act[0])

    assert_beats_random(save_rate(act, **MARL_KW), **MARL_KW)
