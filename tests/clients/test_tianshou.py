"""Tianshou 2 DQN through its documented entry point (Collector, VectorReplayBuffer,
``run_training`` with ``OffPolicyTrainerParams``): on ``gymnasium.make("penaltyzoo/Keeper-v0")``
unchanged (its numeric infos go into the buffer as they are) and, one DQN per agent, on its
multi-agent ``PettingZooEnv`` over ``penaltyzoo.aec_env(homogeneous=True)``."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("tianshou")

import gymnasium as gym  # noqa: E402
import torch  # noqa: E402
from tianshou.algorithm import DQN, MultiAgentOffPolicyAlgorithm  # noqa: E402
from tianshou.algorithm.modelfree.dqn import DiscreteQLearningPolicy  # noqa: E402
from tianshou.algorithm.optim import AdamOptimizerFactory  # noqa: E402
from tianshou.data import Batch, Collector, CollectStats, VectorReplayBuffer  # noqa: E402
from tianshou.env import DummyVectorEnv  # noqa: E402
from tianshou.env.pettingzoo_env import PettingZooEnv  # noqa: E402
from tianshou.trainer import OffPolicyTrainerParams  # noqa: E402
from tianshou.utils.net.common import Net  # noqa: E402

import penaltyzoo  # noqa: E402
from penaltyzoo import KEEPER  # noqa: E402
from tests.clients.clientkit import assert_beats_random, save_rate  # noqa: E402

KW = {"keeper_observation": "kinematic", "keeper_reward": "shaped"}


def _collectors(algo, make):
    train_envs = DummyVectorEnv([make for _ in range(4)])
    test_envs = DummyVectorEnv([make for _ in range(2)])
    train_envs.seed(0)
    test_envs.seed(1000)
    train = Collector[CollectStats](algo, train_envs, VectorReplayBuffer(20_000, 4),
                                    exploration_noise=True)
    test = Collector[CollectStats](algo, test_envs, exploration_noise=True)
    train.reset()
    train.collect(n_step=256)
    return train, test


def _params(train, test, epochs, **extra):
    return OffPolicyTrainerParams(
        training_collector=train, test_collector=test, max_epochs=epochs, epoch_num_steps=5000,
        collection_step_num_env_steps=10, test_step_num_episodes=10, batch_size=128,
        update_step_num_gradient_steps_per_sample=0.5, test_in_training=False, **extra)


def _seed():
    torch.manual_seed(0)
    np.random.seed(0)     # Tianshou's epsilon-greedy draws from numpy's global generator


def test_the_keeper_view_fills_a_buffer_without_nans():
    _seed()
    make = lambda: gym.make("penaltyzoo/Keeper-v0", **KW)  # noqa: E731
    env = make()
    net = Net(state_shape=env.observation_space.shape, action_shape=env.action_space.n,
              hidden_sizes=[16])
    policy = DiscreteQLearningPolicy(model=net, action_space=env.action_space, eps_training=1.0)
    algo = DQN(policy=policy, optim=AdamOptimizerFactory(lr=1e-3))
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
    net = Net(state_shape=env.observation_space.shape, action_shape=env.action_space.n,
              hidden_sizes=[64, 64])
    policy = DiscreteQLearningPolicy(model=net, action_space=env.action_space,
                                     observation_space=env.observation_space,
                                     eps_training=0.1, eps_inference=0.0)
    algo = DQN(policy=policy, optim=AdamOptimizerFactory(lr=1e-3), gamma=0.95,
               n_step_return_horizon=3, target_update_freq=200)
    train, test = _collectors(algo, make)
    algo.run_training(_params(train, test, 2))

    def act(obs, info):
        with torch.no_grad():
            return int(algo.policy(Batch(obs=obs[None], info={})).act[0])

    assert_beats_random(save_rate(act, **KW), **KW)


def _marl_dqn(env):
    obs_space = env.observation_space["observation"]
    net = Net(state_shape=obs_space.shape, action_shape=env.action_space.n, hidden_sizes=[64, 64])
    policy = DiscreteQLearningPolicy(model=net, action_space=env.action_space,
                                     eps_training=0.1, eps_inference=0.0)
    # PettingZooEnv is one sequence of turns (kicker, keeper, kicker...): an n-step target
    # bootstraps on the row n turns on, so n is a multiple of the 2 agents (each bootstraps on its
    # own observation) and gamma per turn is the square root of gamma per cycle
    return DQN(policy=policy, optim=AdamOptimizerFactory(lr=1e-3), gamma=0.95 ** 0.5,
               n_step_return_horizon=2, target_update_freq=200)


MARL_KW = {"homogeneous": True, **KW}


def test_pettingzoo_env_takes_the_homogeneous_aec_env():
    env = PettingZooEnv(penaltyzoo.aec_env(**MARL_KW))
    obs, _ = env.reset(seed=0)
    assert obs["agent_id"] == "kicker_0" and not list(obs["mask"])[-1]   # no wait yet
    obs, *_ = env.step(0)
    assert obs["agent_id"] == KEEPER and sum(obs["mask"]) == 6


@pytest.mark.slow
def test_two_dqns_on_its_pettingzoo_env_beat_a_random_keeper():
    _seed()
    make = lambda: PettingZooEnv(penaltyzoo.aec_env(**MARL_KW))  # noqa: E731
    env = make()
    ma = MultiAgentOffPolicyAlgorithm(algorithms=[_marl_dqn(env), _marl_dqn(env)], env=env)
    train, test = _collectors(ma, make)
    keeper_index = env.agents.index(KEEPER)
    ma.run_training(_params(train, test, 2,
                            multi_agent_return_reduction=lambda r: r[:, keeper_index]))
    keeper = ma.get_algorithm(KEEPER).policy

    def act(obs, info):
        with torch.no_grad():
            batch = Batch(obs=Batch(obs=obs["observation"][None],
                                    mask=obs["action_mask"][None] == 1,
                                    agent_id=np.array([KEEPER])), info={})
            return int(keeper(batch).act[0])

    assert_beats_random(save_rate(act, **MARL_KW), **MARL_KW)
