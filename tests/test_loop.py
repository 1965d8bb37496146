"""The trial loop (play/loop.py): a Trial stepped call by call, its order, its hooks, and what
play_trial hands the learners (the transitions a PettingZoo agent_iter loop gives them)."""

from __future__ import annotations

import numpy as np
import pytest

import penaltyzoo
from penaltyzoo import KEEPER, KICKER, OUTCOMES
from penaltyzoo.play.agent import BaseAgent, build_agent
from penaltyzoo.play.loop import Step, Trial, TrialHook, play_keeper, play_trial
from penaltyzoo.play.match import Match


class Log(TrialHook):
    def __init__(self, events):
        self.events = events

    def on_kick(self, trial):
        self.events.append(("kick", trial.env.agent_selection))

    def on_step(self, trial, step):
        self.events.append(("step", step))

    def on_end(self, trial, record):
        self.events.append(("end", record))


class Learner(BaseAgent):
    """Acts from a fixed list of actions and logs what it is told."""

    def __init__(self, events, tag, actions=(0,)):
        super().__init__()
        self.events, self.tag, self.actions, self.turn = events, tag, list(actions), 0

    def act(self, observation, info):
        self.turn += 1
        return self.actions[(self.turn - 1) % len(self.actions)]

    def learn(self, *transition):
        self.events.append((self.tag + ".learn", transition))

    def end_trial(self, record):
        self.events.append((self.tag + ".end", record))


def test_a_trial_is_played_call_by_call():
    trial = Trial(penaltyzoo.env(kicker_actions="aim"))    # a wrapped env is fine
    env = trial.env
    shot_obs, info = trial.reset(seed=4)
    assert env.observation_space(KICKER).contains(shot_obs) and info["kicked"] is False
    obs, info = trial.kick(3)
    assert env.observation_space(KEEPER).contains(obs) and not trial.done
    steps = []
    while not trial.done:
        step = trial.keeper_step(0)
        assert isinstance(step, Step) and step.action == 0
        assert step.observation is obs                  # the observation the action was taken on
        obs = step.next_observation
        steps.append(step)
    last = steps[-1]
    assert last.done and all(not s.done for s in steps[:-1])
    assert trial.record is env.last_record
    assert trial.record["keeper_steps"] == len(steps)
    assert sum(s.reward for s in steps) == pytest.approx(trial.record["keeper_reward"])
    kicker = trial.kicker_result()
    assert kicker.observation is shot_obs and kicker.action == 3
    assert kicker.reward == trial.record["kicker_reward"] == (
        1.0 if trial.record["outcome"] == "goal" else -1.0)
    assert kicker.done and kicker.info["outcome"] == OUTCOMES.index(trial.record["outcome"])
    trial.reset(seed=5)                                 # the next trial
    assert trial.record is None and not trial.done


def test_calls_out_of_order_say_what_comes_next():
    trial = Trial(penaltyzoo.raw_env(max_cycles=3))
    with pytest.raises(RuntimeError, match=r"kick\(\) out of order.*reset\(seed\)"):
        trial.kick([0.0, 40.0])
    trial.reset(seed=0)
    with pytest.raises(RuntimeError, match=r"keeper_step\(\) out of order.*kick\(action\)"):
        trial.keeper_step(0)
    with pytest.raises(RuntimeError, match=r"kicker_result\(\) out of order"):
        trial.kicker_result()
    with pytest.raises(ValueError, match="kicker action"):
        trial.kick([0.0, 1e6])                          # the env refuses the shot...
    trial.kick([0.0, 40.0])                             # ...and the trial still waits for one
    with pytest.raises(RuntimeError, match=r"kick\(\) out of order.*keeper_step\(action\)"):
        trial.kick([0.0, 40.0])
    while not trial.done:
        trial.keeper_step(0)
    with pytest.raises(RuntimeError, match=r"keeper_step\(\) out of order.*over"):
        trial.keeper_step(0)


def test_hooks_hear_kick_steps_and_end_before_anyone_learns():
    events = []
    env = penaltyzoo.raw_env(max_cycles=6, keeper_reward="shaped")
    keeper, kicker = Learner(events, "keeper", [0, 3]), Learner(events, "kicker", [[5.0, 40.0]])
    record = Match(env, keeper, kicker, hooks=[Log(events)]).play(seed=2)
    kinds = [e[0] for e in events]
    n = record["keeper_steps"]
    assert kinds == (["kick"] + ["step", "keeper.learn"] * (n - 1)
                     + ["step", "end", "keeper.learn", "kicker.learn", "keeper.end", "kicker.end"])
    assert events[0] == ("kick", KEEPER)
    steps = [e[1] for e in events if e[0] == "step"]
    learned = [e[1] for e in events if e[0] == "keeper.learn"]
    assert [tuple(s[:6]) for s in steps] == learned     # the learner gets what the hooks saw
    assert [e[1] for e in events if e[0] == "end"] == [record]


def test_hooks_must_keep_the_protocol_and_the_env_must_be_penaltyzoos():
    with pytest.raises(TypeError, match="on_kick, on_end; subclass"):
        Trial(penaltyzoo.raw_env(), hooks=[type("OnlyStep", (), {"on_step": print})()])
    with pytest.raises(TypeError, match="penaltyzoo env"):
        Trial(object())


def _agent_iter_transitions(env_kwargs, seed, keeper_actions, shot):
    """The keeper's transitions as a PettingZoo agent_iter loop over the wrapped env sees them."""
    env = penaltyzoo.env(**env_kwargs)
    env.reset(seed=seed)
    out, prev, turn = [], None, 0
    for agent in env.agent_iter():
        obs, reward, terminated, truncated, _ = env.last()
        if agent == KEEPER:
            if prev is not None:
                out.append((*prev, reward, obs, terminated, truncated))
            action = None if terminated or truncated else keeper_actions[turn % len(
                keeper_actions)]
            turn += 1
            prev = (obs, action)
        else:
            action = None if terminated or truncated else shot
        env.step(action)
    return out


@pytest.mark.parametrize("env_kwargs", [{"keeper_reward": "shaped"},
                                        {"run_up_cycles": 3, "max_cycles": 8},
                                        {"kicker_actions": "aim", "keeper_stay": True}])
def test_play_trial_gives_the_learner_the_agent_iter_transitions(env_kwargs):
    shot = 2 if env_kwargs.get("kicker_actions") == "aim" else [12.0, 40.0]
    actions = [0, 4, 2, 5]
    events = []
    env = penaltyzoo.raw_env(**env_kwargs)
    keeper, kicker = Learner(events, "keeper", actions), Learner(events, "kicker", [shot])
    play_trial(Trial(env), keeper, kicker, seed=7)
    learned = [e[1] for e in events if e[0] == "keeper.learn"]
    expected = _agent_iter_transitions(env_kwargs, 7, actions, shot)
    assert len(learned) == len(expected) > 0
    for (o, a, r, n, te, tr), (eo, ea, er, en, ete, etr) in zip(learned, expected, strict=True):
        # agent_iter's transition is (obs, action, reward, next_obs, ...) in last()'s order
        assert np.array_equal(o, eo) and a == ea and r == er and np.array_equal(n, en)
        assert (te, tr) == (ete, etr)


@pytest.mark.parametrize("learn, learn_kicker, keeper_learns, kicker_learns", [
    (True, None, True, True), (False, None, False, False),
    (True, False, True, False), (False, True, False, True)])
def test_who_learns(learn, learn_kicker, keeper_learns, kicker_learns):
    events = []
    env = penaltyzoo.raw_env(max_cycles=4)
    keeper, kicker = Learner(events, "keeper"), Learner(events, "kicker", [[0.0, 40.0]])
    record = Match(env, keeper, kicker).play(1, learn=learn, learn_kicker=learn_kicker)
    kinds = {e[0] for e in events}
    assert ("keeper.learn" in kinds) is keeper_learns
    assert ("kicker.learn" in kinds) is kicker_learns
    assert [e[0] for e in events[-2:]] == ["keeper.end", "kicker.end"]
    if kicker_learns:
        obs, shot, reward, *_ = next(e[1] for e in events if e[0] == "kicker.learn")
        assert shot == [0.0, 40.0] and reward == record["kicker_reward"]


def test_play_keeper_plays_the_rest_of_a_kicked_trial():
    env = penaltyzoo.raw_env()
    trial = Trial(env)
    keeper = build_agent("oracle", "keeper", env, 0)
    shot_obs, _ = trial.reset(seed=3)
    obs, info = trial.kick([20.0, 40.0])
    last = play_keeper(trial, keeper, obs, info)
    assert last.done and trial.done and trial.record is env.last_record
    assert last.info["keeper_return"] == trial.record["keeper_reward"]


# ------------------------------------------------------------------ a kicker that may wait
WAITING = {"kicker_actions": "aim", "kicker_aims": 3, "run_up_cycles": 3, "keeper_stay": True,
           "kicker_may_wait": True, "kicker_observation": "watching"}
WAIT = 3                                   # 3 aims x 1 power, then the wait


def _agent_iter_both(env_kwargs, seed, keeper_actions, kicker_actions):
    """Each role's transitions as a PettingZoo agent_iter loop over the wrapped env sees them."""
    env = penaltyzoo.env(**env_kwargs)
    env.reset(seed=seed)
    out = {KEEPER: [], KICKER: []}
    prev, turns = {KEEPER: None, KICKER: None}, {KEEPER: 0, KICKER: 0}
    plans = {KEEPER: keeper_actions, KICKER: kicker_actions}
    for agent in env.agent_iter():
        obs, reward, terminated, truncated, _ = env.last()
        if prev[agent] is not None:
            out[agent].append((*prev[agent], reward, obs, terminated, truncated))
        action = None
        if not (terminated or truncated):
            action = plans[agent][turns[agent] % len(plans[agent])]   # as Learner cycles
            turns[agent] += 1
        prev[agent] = (obs, action)
        env.step(action)
    return out, env.unwrapped.last_record


def _same(learned, expected):
    assert len(learned) == len(expected) > 0
    for (o, a, r, n, te, tr), (eo, ea, er, en, ete, etr) in zip(learned, expected, strict=True):
        assert np.array_equal(o, eo) and a == ea and r == er and np.array_equal(n, en)
        assert (te, tr) == (ete, etr)


@pytest.mark.parametrize("kicker_actions", [[WAIT, WAIT, 0], [1], [WAIT, WAIT, WAIT, 2]])
def test_a_kicker_that_may_wait_is_asked_every_cycle_until_it_shoots(kicker_actions):
    events = []
    env = penaltyzoo.raw_env(**WAITING)
    keeper = Learner(events, "keeper", [2, 2, 6, 0])
    kicker = Learner(events, "kicker", kicker_actions)
    log = Log(events)
    record = play_trial(Trial(env, hooks=[log]), keeper, kicker, seed=5)
    # the kicker is asked once per cycle until it shoots, and learns from each of its actions
    learned = [e[1] for e in events if e[0] == "kicker.learn"]
    assert kicker.turn == len(kicker_actions) == len(learned)
    assert [t[1] for t in learned] == kicker_actions
    assert all(t[2] == 0.0 and not t[4] for t in learned[:-1])
    assert learned[-1][2] == record["kicker_reward"] and learned[-1][4]
    # the kick is heard once, after the keeper's steps of the cycles the kicker waited
    kinds = [e[0] for e in events if e[0] in ("kick", "step")]
    assert kinds.count("kick") == 1 and kinds.index("kick") == len(kicker_actions) - 1
    # both learners get the transitions a PettingZoo agent_iter loop gives them
    expected, expected_record = _agent_iter_both(WAITING, 5, [2, 2, 6, 0], kicker_actions)
    _same(learned, expected[KICKER])
    _same([e[1] for e in events if e[0] == "keeper.learn"], expected[KEEPER])
    assert record["outcome"] == expected_record["outcome"]
    assert record["cycles"] == expected_record["cycles"]


def test_the_trial_hands_a_waiting_kicker_its_observation_and_mask_call_by_call():
    trial = Trial(penaltyzoo.raw_env(**WAITING))
    obs, info = trial.reset(seed=2)
    assert trial.kicker_to_act and obs.shape == (5,) and info["action_mask"][WAIT] == 1
    for cycle in range(1, 4):
        trial.kick(WAIT)
        assert not trial.kicker_to_act
        trial.keeper_step(0)
        assert trial.kicker_to_act
        obs, info = trial.kicker_observation()
        assert info["cycle"] == cycle and obs[4] == pytest.approx(1 - cycle / 3)
    assert info["action_mask"][WAIT] == 0           # cycle run_up_cycles: it must shoot
    with pytest.raises(ValueError, match="masked"):
        trial.kick(WAIT)
    trial.kick(1)
    while not trial.done:
        assert not trial.kicker_to_act
        trial.keeper_step(6)
    with pytest.raises(RuntimeError, match="out of order"):
        trial.kicker_observation()


def test_the_gymnasium_views_refuse_a_kicker_that_may_wait():
    from penaltyzoo.play.gym_views import KickerEnv

    with pytest.raises(ValueError, match="may wait"):
        KickerEnv(**WAITING)
