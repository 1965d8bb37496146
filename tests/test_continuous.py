"""The continuous dash action set and its keepers: the action set's bounds and bad-input errors,
each learner's update on a one-step bandit with a known optimum, the oracle and checkpoints."""

from __future__ import annotations

import math

import numpy as np
import pytest
from gymnasium import spaces

import penaltyzoo
from penaltyzoo.envs.actions import keeper_action_set
from penaltyzoo.envs.continuous_actions import CONTINUOUS_DASHES
from penaltyzoo.play.agent import AgentContext, build_agent, make_agent
from penaltyzoo.sim.presets import make_preset


def continuous_env(**kw):
    return penaltyzoo.raw_env(keeper_actions="continuous", keeper_observation="kinematic", **kw)


def test_the_continuous_set_is_a_registered_box_of_power_and_direction():
    env = continuous_env()
    space = env.action_space("keeper_0")
    assert isinstance(space, spaces.Box)
    assert space.low.tolist() == [0.0, -180.0] and space.high.tolist() == [100.0, 180.0]
    assert keeper_action_set("continuous", stay=True) is CONTINUOUS_DASHES
    d = env.describe("keeper")
    assert d.actions == () and d.action_mirror is None
    a = CONTINUOUS_DASHES.action([55.0, -45.0])
    assert (a.kind, a.power, a.angle) == ("dash", 55.0, -45.0)
    assert CONTINUOUS_DASHES.mirrored(np.array([55.0, -45.0])).tolist() == [55.0, 45.0]


@pytest.mark.parametrize("bad", [[101.0, 0.0], [-1.0, 0.0], [50.0, 181.0], [50.0, math.nan],
                                 [1.0], [1.0, 2.0, 3.0], "fast", None, 3])
def test_a_bad_continuous_action_names_the_box(bad):
    env = penaltyzoo.env(keeper_actions="continuous")
    env.reset(seed=0)
    env.step(np.array([0.0, 40.0], np.float32))
    with pytest.raises(ValueError, match="keeper_actions 'continuous'"):
        env.step(bad)


def test_a_continuous_dash_moves_the_keeper_as_the_same_table_dash():
    """[100, 90] in the box is the thesis's full-power left dash, cycle for cycle."""
    runs = []
    for actions, act in (("continuous", np.array([100.0, 90.0], np.float32)), ("thesis6", 2)):
        env = penaltyzoo.raw_env(keeper_actions=actions, noise=False)
        env.reset(seed=3)
        env.step(np.array([20.0, 40.0], np.float32))
        env.step(act)
        runs.append(env.sim.keeper_pos)
    assert runs[0] == runs[1]


def test_the_continuous_oracle_refuses_a_discrete_set():
    env = penaltyzoo.raw_env(keeper_actions="thesis6")
    with pytest.raises(ValueError, match="keeper_actions = 'continuous'"):
        build_agent("oracle-continuous", "keeper", env)
    with pytest.raises(ValueError, match="dashes must be one of"):
        make_agent("oracle-continuous", "keeper", dashes="eight")


def test_the_continuous_oracle_stays_in_the_box_and_holds_before_the_kick():
    env = continuous_env()
    oracle = build_agent("oracle-continuous", "keeper", env, seed=0)
    env.reset(seed=0)
    a = oracle.act(None, {"state": env.sim.state()})
    assert a[0] == 0.0                     # nothing coming, at rest: no dash
    env.step(np.array([25.0, 100.0], np.float32))
    for _ in range(3):
        a = oracle.act(None, {"state": env.sim.state()})
        assert env.action_space("keeper_0").contains(a)
        env.step(a)
    assert env.sim.ky > 0.5                # off toward the shot, to the keeper's left


# --------------------------------------------------------------------------- learners


def bandit_context(seed: int = 0) -> AgentContext:
    return AgentContext(role="keeper", observation_space=spaces.Box(-1.0, 1.0, (1,)),
                        action_space=CONTINUOUS_DASHES.space, preset=make_preset("hfo"),
                        env_config={"keeper_actions": "continuous"}, seed=seed)


def play_bandit(agent, reward, steps: int) -> None:
    obs = np.zeros(1, np.float32)
    for _ in range(steps):
        a = agent.act(obs, {})
        agent.learn(obs, a, reward(a), obs, True, False)
        agent.end_trial({})
    agent.train(False)


def test_td3_finds_a_one_step_bandits_optimum():
    """r = -|a - a*|^2 with a the dash's acceleration point: the optimum is a* = (0.3, 0.4),
    the dash [50, 53.13 deg]; TD3's greedy action goes there."""
    target = np.array([0.3, 0.4])

    def reward(a):
        p, d = a[0] / 100.0, math.radians(a[1])
        return -10.0 * float(np.sum((p * np.array([math.cos(d), math.sin(d)]) - target) ** 2))

    agent = make_agent("td3", "keeper", learning_starts=100, batch_size=64, reward_scale=1.0,
                       hidden=[32, 32], actor_lr=3e-3, critic_lr=3e-3, mirror=False)
    agent.setup(bandit_context())
    play_bandit(agent, reward, 1500)
    power, direction = agent.act(np.zeros(1, np.float32), {})
    assert power == pytest.approx(50.0, abs=8.0)
    assert direction == pytest.approx(math.degrees(math.atan2(0.4, 0.3)), abs=8.0)


@pytest.mark.parametrize("multipass", [False, True])
def test_pdqn_finds_the_best_direction_and_its_power(multipass):
    """Direction +90 pays 1 - ((power - 70)/30)^2, direction -90 pays 0.5 whatever the power:
    the optimum is +90 at power 70 (worth 1), and the Q-network learns that value."""
    def reward(a):
        return 1.0 - ((a[0] - 70.0) / 30.0) ** 2 if a[1] > 0 else 0.5

    agent = make_agent("pdqn", "keeper", directions=[-90.0, 90.0], learning_starts=100,
                       batch_size=64, reward_scale=1.0, hidden=[32, 32], param_lr=3e-3,
                       epsilon_decay_trials=300, mirror=False, multipass=multipass)
    agent.setup(bandit_context())
    play_bandit(agent, reward, 1200)
    power, direction = agent.act(np.zeros(1, np.float32), {})
    assert direction == 90.0
    assert power == pytest.approx(70.0, abs=5.0)
    import torch

    with torch.no_grad():
        obs = torch.zeros(1, 1)
        q = agent.q_values(obs, agent.param_net(obs))[0]
    assert q[1].item() == pytest.approx(1.0, abs=0.1) and q[0].item() == pytest.approx(0.5,
                                                                                        abs=0.1)


def test_multipass_pdqn_scores_a_direction_by_its_own_power_alone():
    """MP-DQN: Q_k's gradient reaches direction k's power and no other (the single pass's
    Q-network sees every power, so its Q_k moves with all of them)."""
    import torch

    grads = {}
    for multipass in (False, True):
        agent = make_agent("pdqn", "keeper", directions=[-90.0, 0.0, 90.0], mirror=False,
                           multipass=multipass)
        agent.setup(bandit_context())
        x = torch.full((5, 3), 0.3, requires_grad=True)
        q = agent.q_values(torch.zeros(5, 1), x)
        assert q.shape == (5, 3)
        grads[multipass] = torch.stack([
            torch.autograd.grad(q[:, k].sum(), x, retain_graph=True)[0][0] for k in range(3)])
    off = ~torch.eye(3, dtype=torch.bool)
    assert grads[True][off].abs().max() == 0.0 and grads[True].diagonal().abs().min() > 0
    assert grads[False][off].abs().min() > 0


@pytest.mark.parametrize("double", [False, True])
def test_pdqn_double_values_the_online_nets_direction_with_the_target(double):
    """One stored transition (r = 0, gamma = 1): the Q-loss is (Q - y)^2 with y the target Q at
    the online nets' best direction (double) or the target's max over directions."""
    import torch

    agent = make_agent("pdqn", "keeper", directions=[-90.0, 0.0, 90.0], mirror=False, gamma=1.0,
                       batch_size=4, learning_starts=10**6, double=double)
    agent.setup(bandit_context())
    with torch.no_grad():
        for w in agent.q_target.parameters():
            w.add_(torch.randn(w.shape, generator=torch.Generator().manual_seed(3)))
    obs, nxt = np.zeros(1, np.float32), np.ones(1, np.float32)
    agent.replay.add(obs=obs, k=1, x=np.zeros(3, np.float32), r=0.0, next_obs=nxt, done=0.0)
    o, n = torch.zeros(1, 1), torch.ones(1, 1)
    with torch.no_grad():
        q = agent.q_values(o, torch.zeros(1, 3))[0, 1].item()
        target_q = agent.q_values(n, agent.param_target(n), True)[0]
        online_best = int(agent.q_values(n, agent.param_net(n))[0].argmax())
    assert online_best != int(target_q.argmax())       # the two rules differ here
    y = target_q[online_best].item() if double else target_q.max().item()
    assert agent.update()["q_loss"] == pytest.approx((q - y) ** 2, rel=1e-5)


@pytest.mark.parametrize("spec", ["td3", "pdqn"])
def test_learners_refuse_bad_options_and_a_discrete_set(spec):
    with pytest.raises(ValueError, match="unknown option"):
        make_agent(spec, "keeper", learning_rate=1.0)
    with pytest.raises(ValueError, match="gamma"):
        make_agent(spec, "keeper", gamma=2.0)
    with pytest.raises(ValueError, match="keeper_actions = 'continuous'"):
        build_agent(spec, "keeper", penaltyzoo.raw_env())


@pytest.mark.parametrize("spec", ["td3", "pdqn"])
def test_a_checkpoint_restores_the_learner_and_a_corrupt_one_is_named(spec, tmp_path):
    env = continuous_env()
    a = build_agent(spec, "keeper", env, seed=1, learning_starts=20, batch_size=8)
    kicker = build_agent("spread", "kicker", env, seed=2)
    match = penaltyzoo.Match(env, a, kicker)
    for t in range(5):
        match.play(seed=t)
    a.save(tmp_path / "k.pt")
    b = build_agent(spec, "keeper", env, seed=9, learning_starts=20, batch_size=8)
    b.load(tmp_path / "k.pt")
    obs = np.linspace(-0.5, 0.5, 9).astype(np.float32)
    a.train(False), b.train(False)
    assert np.array_equal(a.act(obs, {}), b.act(obs, {}))
    assert (b.steps, b.trials, b.replay.size) == (a.steps, a.trials, a.replay.size)
    (tmp_path / "bad.pt").write_bytes(b"not a checkpoint")
    with pytest.raises(ValueError, match="corrupt"):
        b.load(tmp_path / "bad.pt")
    with pytest.raises(FileNotFoundError):
        b.load(tmp_path / "missing.pt")
