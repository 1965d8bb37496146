"""RLlib PPO (new API stack) with two policies, kicker and keeper, on RLlib's own PettingZoo
wrappers: ``ParallelPettingZooEnv(penaltyzoo.parallel_env())`` and
``PettingZooEnv(penaltyzoo.aec_env())``; the keeper policy, played greedily, saves more than a
random keeper."""

from __future__ import annotations

import numpy as np
import pytest

pytest.importorskip("ray.rllib")
torch = pytest.importorskip("torch")

import penaltyzoo  # noqa: E402
from tests.clients.clientkit import assert_beats_random, save_rate  # noqa: E402

KW = {"keeper_observation": "kinematic", "keeper_reward": "shaped", "kicker_actions": "aim"}


@pytest.fixture(scope="module")
def ray_local():
    import ray

    ray.init(num_cpus=2, include_dashboard=False, log_to_driver=False)
    yield ray
    ray.shutdown()


def _train(name: str, make_env, iterations: int):
    from ray.rllib.algorithms.ppo import PPOConfig
    from ray.tune.registry import register_env

    register_env(name, make_env)
    config = (
        PPOConfig()
        .environment(name, env_config=KW)
        .env_runners(num_env_runners=0, num_envs_per_env_runner=1)
        .multi_agent(policies={"kicker", "keeper"},
                     policy_mapping_fn=lambda agent_id, episode, **kw: agent_id.split("_")[0])
        .training(train_batch_size_per_learner=2000, minibatch_size=250, num_epochs=6, lr=1e-3,
                  entropy_coeff=0.01)
        .debugging(seed=0)
    )
    algo = config.build_algo()
    for _ in range(iterations):
        result = algo.train()
    returns = result["env_runners"]["module_episode_returns_mean"]
    assert set(returns) == {"kicker", "keeper"}            # both policies played and trained
    keeper = algo.get_module("keeper")

    def act(obs, info):
        with torch.no_grad():
            out = keeper.forward_inference({"obs": torch.as_tensor(np.asarray(obs)[None])})
        return int(out["action_dist_inputs"][0].argmax())

    trained = save_rate(act, **KW)
    algo.stop()
    return trained


@pytest.mark.slow
def test_ppo_two_policies_on_parallel_pettingzoo_env(ray_local):
    from ray.rllib.env.wrappers.pettingzoo_env import ParallelPettingZooEnv

    trained = _train("penaltyzoo-parallel",
                     lambda cfg: ParallelPettingZooEnv(penaltyzoo.parallel_env(**cfg)), 6)
    assert_beats_random(trained, **KW)


@pytest.mark.slow
def test_ppo_two_policies_on_the_aec_pettingzoo_env(ray_local):
    from ray.rllib.env.wrappers.pettingzoo_env import PettingZooEnv

    # an AEC step is one agent's turn: half the cycles per batch of the parallel env
    trained = _train("penaltyzoo-aec", lambda cfg: PettingZooEnv(penaltyzoo.aec_env(**cfg)), 6)
    assert_beats_random(trained, **KW)
