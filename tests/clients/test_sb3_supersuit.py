"""Stable-Baselines3 PPO on a SuperSuit vector env of the parallel env: one shared policy plays
both roles (homogeneous spaces; the role flags tell them apart) and, as keeper, saves more than
a random keeper."""

from __future__ import annotations

import pytest

ss = pytest.importorskip("supersuit")
sb3 = pytest.importorskip("stable_baselines3")

import penaltyzoo  # noqa: E402
from tests.clients.clientkit import assert_beats_random, event_files, save_rate  # noqa: E402

# SB3 ignores masks: the flat Box observation, masks in the infos, masked actions as no-ops
KW = {"homogeneous": True, "action_mask": "info", "keeper_observation": "kinematic",
      "keeper_reward": "shaped"}


def test_the_vector_env_takes_the_parallel_env_unchanged():
    venv = ss.pettingzoo_env_to_vec_env_v1(penaltyzoo.parallel_env(**KW))
    assert venv.num_envs == 2                           # one sub-env per agent
    venv = ss.concat_vec_envs_v1(venv, 2, num_cpus=0, base_class="stable_baselines3")
    obs = venv.reset()
    assert obs.shape == (4, penaltyzoo.parallel_env(**KW).observation_space("keeper_0").shape[0])
    for _ in range(30):
        obs, rewards, dones, infos = venv.step([venv.action_space.sample() for _ in range(4)])
    assert set(infos[0]) >= {"outcome", "keeper_return", "action_mask"}
    venv.close()


@pytest.mark.slow
def test_ppo_on_a_supersuit_vector_env_beats_a_random_keeper(tmp_path):
    from stable_baselines3 import PPO
    from stable_baselines3.common.utils import set_random_seed

    venv = ss.pettingzoo_env_to_vec_env_v1(penaltyzoo.parallel_env(**KW))
    venv = ss.concat_vec_envs_v1(venv, 4, num_cpus=0, base_class="stable_baselines3")
    # PPO(seed=...) calls venv.seed(), which SuperSuit's ConcatVecEnv lacks: seed torch here and
    # the env copies through their reset (copy i gets seed i)
    set_random_seed(0)
    venv.venv.reset(seed=0)
    model = PPO("MlpPolicy", venv, n_steps=256, batch_size=256, learning_rate=1e-3,
                ent_coef=0.01, verbose=0, tensorboard_log=str(tmp_path), device="cpu")
    model.learn(total_timesteps=40_000)
    trained = save_rate(lambda obs, info: model.predict(obs, deterministic=True)[0], **KW)
    assert_beats_random(trained, **KW)
    assert event_files(tmp_path)
