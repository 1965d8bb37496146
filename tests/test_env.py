"""The PettingZoo AEC environment: PettingZoo's own API, seed and render tests, reproducibility,
truncation, the run-up, the rewards, the observations and their mirrors, and the errors a bad
argument or action gets."""

from __future__ import annotations

import importlib
import math
import warnings

import gymnasium as gym
import numpy as np
import pettingzoo
import pytest
from pettingzoo.test import api_test, render_test, seed_test

import penaltyzoo
from penaltyzoo.envs.actions import KEEPER_ACTION_SETS, mirror_permutation
from penaltyzoo.envs.observations import KinematicObservation, SignedPermutation, ThesisObservation
from penaltyzoo.sim.presets import make_preset
from penaltyzoo.sim.state import SimState

# the module, not the function of the same name that pettingzoo.test exports
pettingzoo_seed_test = importlib.import_module("pettingzoo.test.seed_test")
_pz_data_equivalence = pettingzoo_seed_test.data_equivalence

KICKER, KEEPER = penaltyzoo.KICKER, penaltyzoo.KEEPER
SPOT = 11.0
STAY = 6                       # the no-dash action of "thesis6_stay"
# power 40 with HFO's kicker 0.1 m behind the ball: rcssserver's kick factor for an edge
# distance of 0.1 - 0.385 m is 1 + 0.25 * 0.285 / 0.7
KICK_40 = 40 * 0.027 * (1 + 0.25 * 0.285 / 0.7)

CONFIGS = [
    {},
    {"kicker_actions": "aim"},
    {"keeper_observation": "kinematic"},
    {"run_up_cycles": 3},
    {"keeper_reward": "shaped"},
    {"preset": "spl"},
]
CONFIG_IDS = ["default", "aim", "kinematic", "run_up", "shaped", "spl"]


def fast(e):
    """Human rendering ticks a clock at render_fps; tests need not wait for it."""
    e.unwrapped.metadata = {**e.unwrapped.metadata, "render_fps": 10_000}
    return e


# --------------------------------------------------------------------------- PettingZoo's tests
def _nan_aware_equivalence(data_1, data_2, exact=False) -> bool:
    """PettingZoo's data_equivalence, except that a float NaN equals a float NaN."""
    if isinstance(data_1, float) and isinstance(data_2, float):
        return data_1 == data_2 or (math.isnan(data_1) and math.isnan(data_2))
    if isinstance(data_1, dict) and isinstance(data_2, dict):
        return data_1.keys() == data_2.keys() and all(
            _nan_aware_equivalence(data_1[k], data_2[k], exact) for k in data_1)
    return _pz_data_equivalence(data_1, data_2, exact)


@pytest.mark.parametrize("config", CONFIGS, ids=CONFIG_IDS)
def test_pettingzoo_api_seed_and_render(config, monkeypatch):
    # a record's crossing point is NaN for a ball that bounced away from the goal, and PettingZoo
    # compares floats with ==, under which NaN never equals itself
    monkeypatch.setattr(pettingzoo_seed_test, "data_equivalence", _nan_aware_equivalence)
    with warnings.catch_warnings():
        # api_test warns that the two agents' observation spaces differ, which they do
        warnings.simplefilter("ignore", UserWarning)
        api_test(penaltyzoo.env(**config), num_cycles=200, verbose_progress=False)
    seed_test(lambda: penaltyzoo.env(**config), num_cycles=200)
    render_test(lambda render_mode=None: fast(penaltyzoo.env(render_mode=render_mode, **config)))


def test_pettingzoo_make():
    e = pettingzoo.make("aec", "penaltyzoo/Penalty-v0")
    assert isinstance(e.unwrapped, penaltyzoo.raw_env)
    e.reset(seed=0)
    assert e.agents == [KICKER, KEEPER]
    assert e.agent_selection == KICKER
    e2 = pettingzoo.make("aec", "penaltyzoo/Penalty-v0", preset="spl", max_cycles=7)
    assert e2.unwrapped.preset.name == "spl"
    assert e2.unwrapped.max_cycles == 7


def test_wrapper_enforces_order():
    e = penaltyzoo.env()
    with pytest.raises(AttributeError, match="before reset"):
        _ = e.agent_selection
    with pytest.raises(AttributeError, match="before reset"):
        e.last()
    e.reset(seed=0)
    assert e.last()[1] == 0.0
    assert str(e) == "penaltyzoo/Penalty-v0"


# --------------------------------------------------------------------------- playing helpers
def turns(e, kick, keeper_actions, seed=None, observe=True):
    """One trial: kick, then keeper actions from the list (cycled); yields
    (agent, observation, reward, terminated, truncated, info) at every turn, before its step."""
    e.reset(seed=seed)
    k = 0
    for agent in e.agent_iter():
        obs, reward, terminated, truncated, info = e.last(observe)
        yield agent, obs, reward, terminated, truncated, info
        if terminated or truncated:
            e.step(None)
        elif agent == KICKER:
            e.step(kick)
        else:
            e.step(keeper_actions[k % len(keeper_actions)])
            k += 1


def play(e, kick, keeper_actions, seed=None, observe=True):
    """What the keeper saw (observation, reward, info, terminated, truncated) at each of its
    turns, and the record."""
    seen, record = [], None
    for agent, obs, reward, terminated, truncated, info in turns(e, kick, keeper_actions, seed,
                                                                 observe):
        if agent == KEEPER:
            seen.append((None if obs is None else obs.copy(), reward, dict(info),
                         terminated, truncated))
        if terminated or truncated:
            record = e.unwrapped.last_record
    return seen, record


def kicker_reward(e, kick, keeper_actions, seed=None):
    """The kicker's reward at its end-of-trial turn, and the record."""
    for agent, _, reward, terminated, truncated, _info in turns(e, kick, keeper_actions, seed):
        if agent == KICKER and (terminated or truncated):
            return reward, e.unwrapped.last_record
    raise AssertionError("the kicker never saw the end")


def shot(angle, power=40.0):
    return np.array([angle, power], np.float32)


# --------------------------------------------------------------------------- reproducibility
@pytest.mark.parametrize("config", [{}, {"preset": "spl", "keeper_observation": "kinematic"}])
def test_seeded_reset_replays_a_trial_bit_for_bit(config):
    e = penaltyzoo.env(**config)
    actions = np.random.default_rng(0).integers(6, size=300).tolist()
    for seed in (0, 1, 123):
        first = play(e, shot(12.0), actions, seed=seed)
        play(e, shot(-20.0), actions[::-1], seed=seed + 1000)      # something else between
        second = play(e, shot(12.0), actions, seed=seed)
        assert first[1] == second[1] or _nan_equal(first[1], second[1])
        assert len(first[0]) == len(second[0])
        for (o1, r1, i1, *_), (o2, r2, i2, *_) in zip(first[0], second[0], strict=True):
            assert o1.tobytes() == o2.tobytes()
            assert r1 == r2
            assert i1["state"] == i2["state"]
    # another env made the same way replays it too
    other = play(penaltyzoo.env(**config), shot(12.0), actions, seed=1)
    again = play(e, shot(12.0), actions, seed=1)
    assert _nan_equal(other[1], again[1])


def _nan_equal(a: dict, b: dict) -> bool:
    if a.keys() != b.keys():
        return False
    for key in a:
        x, y = a[key], b[key]
        if isinstance(x, float) and isinstance(y, float) and math.isnan(x) and math.isnan(y):
            continue
        if x != y:
            return False
    return True


def test_different_seeds_differ_with_noise_on():
    e = penaltyzoo.env()
    actions = [0, 3]
    records = [play(e, shot(10.0), actions, seed=s)[1] for s in range(5)]
    speeds = {r["shot_speed"] for r in records}
    assert len(speeds) == 5, "kick noise must differ between seeds"
    assert all(abs(s - KICK_40) < 0.1 for s in speeds)


def test_noise_off_is_the_same_whatever_the_seed():
    e = penaltyzoo.env(noise=False)
    a = play(e, shot(10.0), [0, 3], seed=1)[1]
    b = play(e, shot(10.0), [0, 3], seed=2)[1]
    assert _nan_equal(a, b)
    assert a["shot_speed"] == pytest.approx(KICK_40, abs=1e-6)


# --------------------------------------------------------------------------- episode ends
def test_max_cycles_truncates():
    e = penaltyzoo.env(max_cycles=5)
    seen, record = play(e, shot(20.0), [0], seed=0)
    *_, (obs, reward, info, terminated, truncated) = seen
    assert truncated and not terminated
    assert record["truncated"] is True
    assert record["outcome"] == "timeout"
    assert record["cycles"] == 5
    assert record["keeper_steps"] == 5
    assert len(seen) == 6           # the start and five cycles, the last of them dead


def test_trial_end_terminates_both_and_they_see_it():
    e = penaltyzoo.env(noise=False, keeper_actions="thesis6_stay")
    e.reset(seed=0)
    e.step(shot(0.0))
    while not e.terminations[KEEPER]:
        e.step(STAY)
    assert e.terminations == {KICKER: True, KEEPER: True}
    assert e.truncations == {KICKER: False, KEEPER: False}
    assert e.agent_selection == KICKER        # the kicker takes its dead step first
    assert e.unwrapped.last_record["outcome"] == "save"
    assert e.infos[KICKER]["outcome"] == penaltyzoo.OUTCOMES.index("save")
    e.step(None)
    assert e.agent_selection == KEEPER
    assert e.last()[1] == 500.0
    e.step(None)
    assert e.agents == []


# --------------------------------------------------------------------------- the run-up
@pytest.mark.parametrize("observation", ["thesis", "kinematic"])
def test_run_up_hides_the_shot(observation):
    k = 5
    e = penaltyzoo.env(run_up_cycles=k, keeper_observation=observation)
    actions = np.random.default_rng(1).integers(6, size=50).tolist()
    a, rec_a = play(e, shot(-25.0, 40.0), actions, seed=7)
    b, rec_b = play(e, shot(25.0, 90.0), actions, seed=7)
    # the keeper's first k + 1 observations (cycles 0..k) do not depend on the shot
    for cycle in range(k + 1):
        assert a[cycle][2]["cycle"] == cycle
        assert a[cycle][0].tobytes() == b[cycle][0].tobytes()
        assert a[cycle][2]["state"] == b[cycle][2]["state"]
        # the ball waits on the spot
        assert a[cycle][2]["state"][:4] == (SPOT, 0.0, 0.0, 0.0)
        assert not a[cycle][2]["kicked"]
    # struck at cycle k: the ball has moved once cycle k is over, differently for each shot
    assert a[k + 1][2]["kicked"]
    assert a[k + 1][2]["state"][0] < SPOT
    assert a[k + 1][2]["state"][:2] != b[k + 1][2]["state"][:2]
    assert rec_a["cycles"] > k and rec_a["shot_angle_deg"] == -25.0
    # the kicker's own observation says how long the run-up is
    e.reset(seed=0)
    assert e.observe(KICKER)[2] == pytest.approx(k / 10)


# --------------------------------------------------------------------------- rewards
def distance_to_line(state):
    """The keeper's distance to the ball's line of travel (NaN before the kick)."""
    bx, by, vx, vy, kx, ky = state[:6]
    speed = math.hypot(vx, vy)
    if speed == 0.0:
        return math.nan
    # |cross(K - B, v)| / |v|
    return abs((kx - bx) * vy - (ky - by) * vx) / speed


@pytest.mark.parametrize("run_up", [0, 3])
def test_shaped_reward_is_100_times_the_decrease_of_the_distance(run_up):
    e = penaltyzoo.env(keeper_reward="shaped", run_up_cycles=run_up)
    rng = np.random.default_rng(2)
    nonzero = 0
    for seed in range(10):
        actions = rng.integers(6, size=100).tolist()
        seen, record = play(e, shot(float(rng.integers(-30, 31))), actions, seed=seed)
        previous = math.nan
        for _obs, reward, info, *_ in seen[:-1]:    # the live turns
            current = distance_to_line(info["state"])
            if info["cycle"] == 0:
                assert reward == 0.0
            else:
                expected = 0.0 if math.isnan(previous) or math.isnan(current) else (
                    100.0 * (previous - current))
                assert reward == pytest.approx(expected, abs=1e-9)
                nonzero += expected != 0.0
            previous = current
    assert nonzero > 50


def test_sparse_rewards_by_outcome():
    e = penaltyzoo.env(noise=False, keeper_actions="thesis6_stay")
    cases = {
        "goal": (shot(25.0), -500.0, 1.0),
        "save": (shot(0.0), 500.0, -1.0),
        "wide": (shot(40.0), 0.0, -1.0),
        "post": (shot(math.degrees(math.atan2(7.01, SPOT))), 0.0, -1.0),
        "stopped": (shot(0.0, 3.0), 0.0, -1.0),
    }
    for outcome, (kick, keeper_final, kicker_final) in cases.items():
        seen, record = play(e, kick, [STAY], seed=0)
        assert record["outcome"] == outcome
        rewards = [r for _, r, *_ in seen]
        assert rewards[-1] == keeper_final, outcome
        assert all(r == 0.0 for r in rewards[:-1]), outcome
        assert record["keeper_reward"] == keeper_final
        assert record["kicker_reward"] == kicker_final
        assert kicker_reward(e, kick, [STAY], seed=0)[0] == kicker_final


def test_kicker_reward_plus_one_for_a_goal_minus_one_otherwise():
    e = penaltyzoo.env()
    seen = set()
    rng = np.random.default_rng(4)
    for seed in range(40):
        reward, record = kicker_reward(e, shot(float(rng.uniform(-40, 40))),
                                       rng.integers(6, size=50).tolist(), seed=seed)
        assert reward == (1.0 if record["outcome"] == "goal" else -1.0)
        seen.add(reward)
    assert seen == {1.0, -1.0}


# --------------------------------------------------------------------------- observations
def state_at(angle_deg, distance, keeper=(0.0, 0.0), ball_vel=(0.0, 0.0), keeper_vel=(0, 0)):
    """A state whose ball is at ``angle_deg`` (from +x, toward +y) and ``distance`` from the
    keeper."""
    kx, ky = keeper
    th = math.radians(angle_deg)
    return SimState(kx + distance * math.cos(th), ky + distance * math.sin(th), *ball_vel, kx,
                    ky, *keeper_vel)


def test_thesis_observation_is_one_hot_with_25_entries():
    e = penaltyzoo.env()
    e.reset(seed=0)
    space = e.observation_space(KEEPER)
    assert space.shape == (25,)
    for _ in range(20):
        obs = e.observe(KEEPER)
        assert obs.shape == (25,) and obs.dtype == np.float32
        assert sorted(set(obs.tolist())) == [0.0, 1.0] and obs.sum() == 1.0
        assert space.contains(obs)
        agent = e.agent_selection
        if e.terminations[agent] or e.truncations[agent]:
            break
        e.step(shot(5.0) if agent == KICKER else 0)
    # at the start the ball is straight ahead (angle bin 2 of 5 over [-90, 90]) and 11 m away,
    # in the last of 5 distance bins over [0, 11]: index 2 * 5 + 4
    e.reset(seed=0)
    assert int(np.argmax(e.observe(KEEPER))) == 2 * 5 + 4


def test_thesis_bins_published_code_ranges():
    e = penaltyzoo.env(observation_options={"angle_range": [-120, 120],
                                            "distance_range": [0, 30]})
    e.reset(seed=0)
    # angle 0 in the middle bin of [-120, -72, -24, 24, 72, 120]; 11 m in [6, 12) of 0..30 by 6
    assert int(np.argmax(e.observe(KEEPER))) == 2 * 5 + 1
    obs = ThesisObservation(make_preset("hfo"), angle_range=(-120, 120),
                            distance_range=(0, 30))
    cases = [((100.0, 25.0), (4, 4)), ((-100.0, 3.0), (0, 0)), ((30.0, 13.0), (3, 2)),
             ((-23.0, 29.9), (2, 4)), ((170.0, 40.0), (4, 4)), ((-179.0, 0.5), (0, 0))]
    for (angle, dist), (ia, idist) in cases:
        o = obs.encode(state_at(angle, dist, keeper=(0.3, -1.2)))
        assert int(np.argmax(o)) == ia * 5 + idist, (angle, dist)


def test_thesis_bins_non_uniform_edges():
    angle_edges = [-120.0, -40.0, -10.0, 0.0, 10.0, 40.0, 120.0]     # 6 bins, finer ahead
    distance_edges = [0.0, 1.0, 2.0, 4.0, 8.0, 30.0]                 # 5 bins, finer close
    obs = ThesisObservation(make_preset("hfo"), angle_bins=angle_edges,
                            distance_bins=distance_edges)
    assert obs.space.shape == (30,)
    rng = np.random.default_rng(0)
    for _ in range(200):
        angle, dist = rng.uniform(-150, 150), rng.uniform(0.05, 40)
        o = obs.encode(state_at(angle, dist, keeper=(0.0, rng.uniform(-6, 6))))
        ia = min(max(int(np.searchsorted(angle_edges, angle, side="right")) - 1, 0), 5)
        idist = min(max(int(np.searchsorted(distance_edges, dist, side="right")) - 1, 0), 4)
        assert o.sum() == 1.0
        assert int(np.argmax(o)) == ia * 5 + idist, (angle, dist)
    e = penaltyzoo.env(observation_options={"angle_bins": angle_edges,
                                            "distance_bins": distance_edges})
    assert e.observation_space(KEEPER).shape == (30,)


def reflect(state):
    return SimState(*state).mirrored()


HAND_STATES = [
    (11.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0),            # the start: symmetric itself
    (8.5, 1.2, -1.0, 0.15, 0.0, -0.7, 0.0, 0.1),
    (3.0, -4.0, -0.8, -0.3, 0.0, 2.5, 0.0, -0.4),
    (0.6, 6.4, -0.2, 0.05, 0.0, 6.0, 0.0, 0.26),
    (12.0, -0.4, 0.3, 0.9, 0.2, 1.1, 0.05, -0.13),
    (30.0, 20.0, 2.9, -2.9, 0.0, -6.6, 0.0, 0.0),         # beyond the scales: clipped
]


@pytest.mark.parametrize("encoder", ["kinematic", "thesis", "thesis_uneven"])
def test_observation_of_reflected_state_is_the_mirrored_observation(encoder):
    p = make_preset("hfo")
    obs = {
        "kinematic": lambda: KinematicObservation(p),
        "thesis": lambda: ThesisObservation(p),
        "thesis_uneven": lambda: ThesisObservation(
            p, angle_bins=[-120, -40, -10, 10, 40, 120], distance_bins=[0, 1, 3, 6, 30]),
    }[encoder]()
    assert isinstance(obs.mirror, SignedPermutation)
    rng = np.random.default_rng(5)
    states = HAND_STATES + [tuple(rng.uniform(-3, 3, 8) + [8, 0, 0, 0, 0, 0, 0, 0])
                            for _ in range(50)]
    for s in map(SimState._make, states):
        direct = obs.encode(reflect(s))
        assert np.array_equal(direct, obs.mirror(obs.encode(s))), s
        # and the mirror is its own inverse
        assert np.array_equal(obs.mirror(obs.mirror(obs.encode(s))), obs.encode(s))
    # the mirror is not the identity: a ball 65 degrees to the keeper's right
    s = SimState(*HAND_STATES[2])
    assert not np.array_equal(obs.encode(s), obs.encode(reflect(s)))


def test_kinematic_observation_values_by_hand():
    p = make_preset("hfo")
    obs = KinematicObservation(p)
    s = (8.5, 1.2, -1.0, 0.15, 0.0, -0.7, 0.0, 0.1)
    expected = [8.5 / 11, 1.9 / 11, -1.0 / 3.0, 0.15 / 3.0, 0.0, -0.7 / 7.01, 0.0, 0.1 / 1.05,
                1.0]
    assert obs.encode(s) == pytest.approx(np.array(expected, np.float32), abs=1e-6)
    assert obs.encode((11.0, 0, 0, 0, 0, 0, 0, 0))[8] == -1.0       # not struck yet


def test_asymmetric_bins_have_no_mirror():
    obs = ThesisObservation(make_preset("hfo"), angle_bins=[-90, -10, 30, 90])
    assert obs.mirror is None


@pytest.mark.parametrize("index, sign, message", [
    ([0, 0, 2], [1, 1, 1], "permutation"),
    ([1, 2, 0], [1, 1, 1], "its own inverse"),
    ([1, 0, 2], [1, -1, 1], "its own inverse"),
    ([0, 1, 2], [1, 0.5, 1], "signs"),
    ([0, 1], [1, 1, 1], "permutation"),
])
def test_a_signed_permutation_must_be_a_reflection(index, sign, message):
    with pytest.raises(ValueError, match=message):
        SignedPermutation(index, sign)


def test_a_signed_permutation_and_its_matrix_agree():
    m = SignedPermutation([2, 1, 0, 3], [1, -1, 1, -1])
    x = np.random.default_rng(0).normal(size=(5, 4)).astype(np.float32)
    assert np.array_equal(m(x), x @ m.matrix())
    assert np.array_equal(m(m(x)), x)


def test_thesis6_mirror_maps_left_dashes_to_right():
    actions = KEEPER_ACTION_SETS["thesis6"]
    perm = mirror_permutation(actions)
    assert perm is not None and sorted(perm) == list(range(6))
    for i, j in enumerate(perm):
        assert actions[j] == actions[i]._replace(angle=-actions[i].angle)
        assert perm[j] == i
    lefts = [i for i, a in enumerate(actions) if a.angle > 0]
    rights = [i for i, a in enumerate(actions) if a.angle < 0]
    assert len(lefts) == 3 and {perm[i] for i in lefts} == set(rights)
    assert penaltyzoo.raw_env().keeper_mirror_action == perm
    stay = mirror_permutation(KEEPER_ACTION_SETS["thesis6_stay"])
    assert stay[STAY] == STAY
    # and in the game: an action and its mirror move the keeper to mirrored places
    e = penaltyzoo.raw_env(noise=False)
    for i in range(6):
        ys = []
        for a in (i, perm[i]):
            e.reset(seed=0)
            e.step(shot(0.0))
            for _ in range(4):
                e.step(a)
            ys.append(e.sim.keeper_pos[1])
        assert ys[0] == pytest.approx(-ys[1], abs=1e-12) and ys[0] != 0.0


# --------------------------------------------------------------------------- bad input
def keeper_turn(**kwargs):
    e = penaltyzoo.env(**kwargs)
    e.reset(seed=0)
    e.step(shot(0.0) if e.unwrapped.kicker_mode == "box" else 0)
    assert e.agent_selection == KEEPER
    return e


@pytest.mark.parametrize("action", [6, -1, 2.5, float("nan"), "1", "left", [1], None, True,
                                    np.float64(np.inf), 10**30])
def test_bad_keeper_action(action):
    e = keeper_turn()
    with pytest.raises(ValueError, match=r"keeper action must be an integer in \[0, 6\)"):
        e.step(action)


def test_good_keeper_actions_of_several_types():
    for action in (0, 5, np.int64(3), np.int32(2), 4.0, np.array(1)):
        e = keeper_turn()
        e.step(action)


@pytest.mark.parametrize("action", [[1.0, 2.0, 3.0], [1.0], np.zeros((2, 1)), "ab",
                                    [float("nan"), 40.0], [0.0, float("inf")], None])
def test_bad_kicker_box_action(action):
    e = penaltyzoo.env()
    e.reset(seed=0)
    with pytest.raises(ValueError, match=r"kicker action must be a finite array .*shape \(2,\)"):
        e.step(action)


@pytest.mark.parametrize("action", [[61.0, 40.0], [-70.0, 40.0], [0.0, 101.0], [0.0, -1.0]])
def test_kicker_box_action_outside_bounds(action):
    e = penaltyzoo.env(max_shot_angle=60.0)
    e.reset(seed=0)
    with pytest.raises(ValueError, match=r"outside the action space: angle in \[-60.0, 60.0\]"):
        e.step(np.array(action))


@pytest.mark.parametrize("action", [9, -1, 1.5, "2"])
def test_bad_kicker_aim_action(action):
    e = penaltyzoo.env(kicker_actions="aim")
    e.reset(seed=0)
    with pytest.raises(ValueError, match=r"kicker action must be an integer in \[0, 9\)"):
        e.step(action)


@pytest.mark.parametrize("kwargs, pattern", [
    ({"preset": "nope"}, r"unknown preset 'nope'; valid presets: hfo, hfo_code, spl"),
    ({"keeper_observation": "pixels"}, r"unknown keeper_observation 'pixels'; valid: thesis, "
                                       r"kinematic"),
    ({"keeper_actions": "nine"}, r"unknown keeper_actions 'nine'; valid: thesis6, thesis6_stay, "
                                 r"thesis6_catch"),
    ({"kicker_actions": "grid"}, r"unknown kicker_actions 'grid'; valid: box, aim"),
    ({"keeper_reward": "dense"}, r"unknown keeper_reward 'dense'; valid: sparse, shaped"),
    ({"run_up_cycles": -1}, r"run_up_cycles must be at least 0"),
    ({"run_up_cycles": 1.5}, r"run_up_cycles must be an integer"),
    ({"max_cycles": 0}, r"max_cycles must be at least 1"),
    ({"observation_options": {"angle_range": [90, -90]}}, r"angle_range must be increasing"),
    ({"observation_options": {"angle_bins": 0}}, r"angle_bins must be at least 1"),
    ({"observation_options": {"distance_bins": 0}}, r"distance_bins must be at least 1"),
    ({"observation_options": {"distance_bins": [0, 5, 3]}}, r"distance_bins edges must be"),
    ({"observation_options": {"bins": 5}}, r"keeper_observation 'thesis': bad "
                                           r"observation_options"),
    ({"preset_overrides": {"ball_speed": 3.0}}, r"unknown preset field\(s\) \['ball_speed'\]; "
                                                r"valid fields: .*ball_decay"),
    ({"preset_overrides": {"ball_decay": 1.5}}, r"ball_decay must be at most 1"),
    ({"outcome_rewards": {"scored": 1}}, r"outcome_rewards: unknown outcome 'scored'; valid: "
                                         r"goal, save"),
    ({"render_mode": "ansi"}, r"render_mode must be None or one of \['human', 'rgb_array'\]"),
])
def test_bad_arguments_name_themselves_and_the_choices(kwargs, pattern):
    with pytest.raises(ValueError, match=pattern):
        penaltyzoo.env(**kwargs)


def test_unknown_kicker_spec_for_keeper_view_lists_the_names():
    with pytest.raises(ValueError, match=r"unknown kicker 'nobody'; registered kickers: .*"
                                         r"fixed.*spread"):
        gym.make("penaltyzoo/Keeper-v0", kicker="nobody")
    with pytest.raises(ValueError, match=r"unknown keeper 'nobody'; registered keepers: .*"
                                         r"oracle"):
        gym.make("penaltyzoo/Kicker-v0", keeper="nobody")


def test_dead_agent_takes_only_none():
    e = penaltyzoo.env(max_cycles=1)
    e.reset(seed=0)
    e.step(shot(0.0))
    e.step(0)
    assert e.truncations[KICKER]
    with pytest.raises(ValueError, match="only valid action is None"):
        e.step(shot(0.0))
