"""The learning environments (Gymnasium, PettingZoo) and the `@activation` operator."""

from __future__ import annotations

import warnings

import gymnasium
import numpy as np
import pytest
from gymnasium.utils.env_checker import check_env
from pettingzoo.test import parallel_api_test, parallel_seed_test

import cleansweep
import cleansweep.gym
from cleansweep import _core
from cleansweep.api import run_args
from cleansweep.gym import VacuumEnv, VacuumVectorEnv
from cleansweep.pettingzoo import parallel_env


def _quiet(f, *a, **k):
    with warnings.catch_warnings():
        warnings.simplefilter("ignore")
        return f(*a, **k)


@pytest.mark.parametrize("action", ["select", "gains", "velocity"])
@pytest.mark.parametrize("flatten", [False, True])
def test_gymnasium_checker_passes_on_the_registered_env(action, flatten):
    env = gymnasium.make("cleansweep/Vacuum-v0", action=action, flatten=flatten, render_mode="rgb_array", max_episode_steps=300)
    _quiet(check_env, env.unwrapped)
    obs, info = env.reset(seed=3)
    assert env.observation_space.contains(obs)
    assert 0.0 <= info["coverage"] <= 1.0
    frame = env.render()
    assert frame.dtype == np.uint8 and frame.shape == (64 * 6, 64 * 6, 3)


def test_make_time_limit_is_the_episode_length():
    env = gymnasium.make("cleansweep/Vacuum-v0", max_episode_steps=2300)
    env.reset(seed=0)
    n = 0
    while True:
        _, _, term, trunc, _ = env.step(0)
        n += 1
        if term or trunc:
            break
    assert (n, trunc) == (2300, True)
    assert gymnasium.make("cleansweep/Vacuum-v0").spec.max_episode_steps == 2000
    direct = VacuumEnv(max_episode_steps=7)
    direct.reset(seed=0)
    assert [direct.step(0)[3] for _ in range(7)] == [False] * 6 + [True]


def test_select_space_is_the_fsa_states_and_observation_names_the_percepts():
    env = VacuumEnv(action="select")
    assert env.action_space == gymnasium.spaces.Discrete(3)
    assert env.action_names == ["forage", "acquire", "vacuum"]
    assert env.percept_names == ["fo", "dd", "detect_current_heading", "od"]
    g = VacuumEnv(action="gains")
    # the members of the three @sum states, once each: b1..b5
    assert g.action_names == ["b1", "b2", "b3", "b4", "b5"]


def _episode(env, seed, steps):
    obs, _ = env.reset(seed=seed)
    env.action_space.seed(seed)
    out = [obs]
    total = 0.0
    for _ in range(steps):
        obs, r, term, trunc, _ = env.step(env.action_space.sample())
        out.append(obs)
        total += r
        if term or trunc:
            break
    return out, total


def test_same_seed_same_episode_and_another_seed_another():
    a, ra = _episode(VacuumEnv(action="velocity", flatten=True), 11, 400)
    b, rb = _episode(VacuumEnv(action="velocity", flatten=True), 11, 400)
    c, _ = _episode(VacuumEnv(action="velocity", flatten=True), 12, 400)
    assert ra == rb and all(np.array_equal(x, y) for x, y in zip(a, b))
    assert not all(np.array_equal(x, y) for x, y in zip(a, c))


def test_neutral_gains_run_the_behavior_exactly():
    """All gains 1 is the behavior as written: the same trajectory as a plain run of the same seed."""
    steps = 600
    core = _core.Env(run_args(behavior="vacuum", record_trace=False, threads=1), "gains", 11, 0.0, steps, False)
    core.reset(5)
    pos = []
    for _ in range(steps):
        core.step(np.ones((1, 5), np.float32))
        pos.append(core.positions()[0])
    r = cleansweep.run(seed=5, max_steps=steps, behavior="vacuum")
    x, y = r.trace.x[1:], r.trace.y[1:]
    assert np.allclose(np.array(pos), np.stack([x, y], axis=1), atol=0, rtol=0)


def test_rewards_are_new_cells_minus_the_time_cost():
    env = VacuumEnv(action="select", time_cost=0.25)
    env.reset(seed=0)
    total, cells = 0.0, 0
    for _ in range(300):
        _, r, term, trunc, info = env.step(2)  # vacuum
        total += r
        cells = round(info["coverage"] * env._core.progress()[2])
    assert total == pytest.approx(cells - 0.25 * 300)


def test_vector_env_autoresets_on_the_next_step_with_fresh_arrays():
    env = gymnasium.make_vec("cleansweep/Vacuum-v0", num_envs=4, max_episode_steps=5, flatten=True)
    assert env.metadata["autoreset_mode"] == gymnasium.vector.AutoresetMode.NEXT_STEP
    first, _ = env.reset(seed=0)
    seen = [first]
    for _k in range(5):
        obs, rew, term, trunc, _ = env.step(env.action_space.sample())
        seen.append(obs)
        assert not np.shares_memory(obs, seen[-2])
    assert trunc.all() and not term.any()
    obs, rew, term, trunc, _ = env.step(env.action_space.sample())
    assert (rew == 0).all() and not trunc.any() and not term.any()
    assert env.observation_space.contains(obs)
    # each environment's first episode is the single environment's episode of the same seed
    single = _core.Env(run_args(behavior="vacuum", record_trace=False, threads=1), "select", 11, 0.1, 5, False)
    for i in range(4):
        assert np.array_equal(single.reset(i)[0], first[i])


def test_vector_env_is_the_same_on_one_and_two_threads():
    def roll(threads):
        env = VacuumVectorEnv(num_envs=6, threads=threads, max_episode_steps=40, flatten=True, action="velocity")
        env.reset(seed=9)
        env.action_space.seed(9)
        out = []
        for _ in range(100):
            o, r, te, tr, _ = env.step(env.action_space.sample())
            out.append((o.copy(), r.copy(), te.copy(), tr.copy()))
        return out

    a, b = roll(1), roll(2)
    assert all(all(np.array_equal(x, y) for x, y in zip(s, t)) for s, t in zip(a, b))


def test_pettingzoo_checkers_pass():
    _quiet(parallel_api_test, parallel_env(agents=3), num_cycles=300)
    _quiet(parallel_seed_test, lambda: parallel_env(agents=3, action="gains"), num_cycles=200)
    _quiet(parallel_api_test, parallel_env(agents=2, behavior="team_state", messages=True, action="velocity"), num_cycles=200)


def test_pettingzoo_messages_are_what_the_medium_delivered():
    env = parallel_env(agents=3, behavior="team_state", messages=True)
    obs, _ = env.reset(seed=1)
    assert obs["robot_0"]["heard"].shape == (2, 4) and not obs["robot_0"]["heard"].any()
    for _ in range(5):
        obs, rew, *_ = env.step({a: 0 for a in env.agents})
    heard = obs["robot_0"]["heard"]
    assert (heard[:, 0] == 1).all()
    assert set(rew) == set(env.possible_agents)


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"action": "selct"}, "did you mean `select`"),
        ({"patch": 4}, "odd number"),
        ({"time_cost": -1}, "time_cost"),
        ({"max_episode_steps": 0}, "max_episode_steps"),
        ({"behavior": "random_wander", "action": "select"}, "competitive operator"),
        ({"world": "no_such_world"}, "no_such_world"),
        ({"render_mode": "human"}, "render_mode must be"),
    ],
)
def test_bad_arguments_say_what_is_wrong(kwargs, message):
    with pytest.raises(cleansweep.CleansweepError, match=message):
        VacuumEnv(**kwargs)


def test_messages_need_a_behavior_that_talks():
    with pytest.raises(cleansweep.ConfigError, match="does not broadcast"):
        parallel_env(agents=2, messages=True)
    with pytest.raises(cleansweep.ConfigError, match="teammates"):
        parallel_env(agents=1, messages=True)


def test_activation_is_in_the_registry_and_runs_the_papers_task():
    ops = {o["name"]: o for o in cleansweep.operators()}
    assert ops["activation"]["class"] == "competitive"
    b = cleansweep.load_behavior("activation_vacuum")
    assert b.states() == ["forage", "acquire", "vacuum"]
    r = cleansweep.run(seed=0, behavior=b, max_steps=20000, record_trace=False)
    assert r.summary["completed"]
    # acquire and vacuum both ran (dirt is always in detect-dirt's range here, so forage rarely does)
    t = r.summary["time_by_state"]
    assert t["acquire"] > 0 and t["vacuum"] > 0, t


def test_the_builder_makes_the_same_network_as_the_language():
    b = cleansweep.Builder()
    fo = b.schema("find_obstacle", range=1)
    dd = b.schema("detect_dirt", range=91, visible_only=False, give_up=200, ignore_for=275)
    b1 = b.schema("avoid_static_obstacle", fo, gain=0.65, sphere=0.4, safety=0, name="b1")
    b2 = b.schema("noise", persistence=75, name="b2")
    b3 = b.schema("move_to_goal", dd, name="b3")
    b4 = b.schema("probe", b.schema("detect_current_heading"), fo, sphere=1, name="b4")
    b5 = b.schema("vacuum_dirt", name="b5")
    A_f = b.sum(b1, b2, name="A_f")
    A_a = b.sum(b1, 0.2 * b2, 4.5 * b3, name="A_a")
    A_v = b.sum(b1, 0.1 * b2, 1.5 * b4, b5, name="A_v")
    A_dd = b.trivial(b.schema("null_motor", dd), name="A_dd")
    A_od = b.trivial(b.schema("null_motor", b.schema("over_dirt", ahead=6)), name="A_od")
    net = b.activation(
        [A_f, A_a, A_v],
        {
            "forage": (A_f, [~b.when(A_dd)], [b.when(A_dd)]),
            "acquire": (A_a, [b.when(A_dd), ~b.when(A_od)], [b.when(A_od)]),
            "vacuum": (A_v, [b.when(A_od)], ["clean"]),
        },
        ["clean"],
        name="main",
    )
    built = b.finish(net)
    lang = cleansweep.load_behavior("activation_vacuum")
    a = cleansweep.run(seed=2, behavior=built, max_steps=3000)
    c = cleansweep.run(seed=2, behavior=lang, max_steps=3000)
    assert np.array_equal(a.trace.x, c.trace.x) and np.array_equal(a.trace.y, c.trace.y)
    with pytest.raises(cleansweep.BehaviorError, match="no module achieves the goal"):
        b2_ = cleansweep.Builder()
        n = b2_.sum(b2_.schema("noise"))
        b2_.activation([n], {"m": (n, [], [])}, ["clean"])


def test_a_select_action_outside_its_choices_is_refused():
    # a Discrete(3) action of 99, 1.5 or -1 is a policy's mistake: refused with the choices named, not clipped
    env = VacuumEnv(action="select")
    env.reset(seed=0)
    for bad in (99, 1.5, -1, float("nan")):
        with pytest.raises(cleansweep.ConfigError, match=r"not one of the 3 choices: a whole number in 0..=2 \(forage, acquire, vacuum\)"):
            env.step(bad)
    env.step(np.int64(2))  # every choice in the space is taken
    vec = VacuumVectorEnv(num_envs=3, action="select")
    vec.reset(seed=0)
    with pytest.raises(cleansweep.ConfigError, match=r"action 7 \(of environment 1\)"):
        vec.step(np.array([0, 7, 1]))
    team = parallel_env(agents=2, action="select")
    team.reset(seed=0)
    with pytest.raises(cleansweep.ConfigError, match=r"action 3 \(of agent 1\)"):
        team.step({"robot_0": 1, "robot_1": 3})


def test_actions_and_seeds_that_are_not_what_the_space_holds_are_refused():
    # not numbers, too many or too few numbers, seeds outside 0..=2**64 - 1: a ConfigError saying so, never a
    # numpy or overflow error, and never an action broadcast or cut to fit
    env = VacuumEnv(action="velocity")
    env.reset(seed=0)
    for bad, message in (
        (None, "must be numbers, got None"),
        ("x", "must be numbers, got 'x'"),
        ([0.5], "has 1 number; 2 were expected"),
        (np.zeros(3), "has 3 numbers; 2 were expected"),
    ):
        with pytest.raises(cleansweep.ConfigError, match=message):
            env.step(bad)
    env.step(np.array([0.5, 0.0], dtype=np.float32))
    vec = VacuumVectorEnv(num_envs=2, action="select")
    for bad, message in (
        (2**64 - 1, r"seeds 18446744073709551615 to 18446744073709551616, past the largest"),
        ([1, -1], r"the seed of environment 1 must be a whole number in 0..=18446744073709551615, got -1"),
        ([1.5, 2], r"the seed of environment 0 must be a whole number"),
        ([1, 2, 3], "3 seeds for 2 environments"),
    ):
        with pytest.raises(cleansweep.ConfigError, match=message):
            vec.reset(seed=bad)
    vec.reset(seed=2**64 - 2)  # the last two seeds there are
    with pytest.raises(cleansweep.ConfigError, match="the actions of 2 environments has 4 numbers; 2 were expected"):
        vec.step([[1, 2], [0, 1]])
    with pytest.raises(cleansweep.ConfigError, match="must be numbers"):
        vec.step([None, 1])
    team = parallel_env(agents=2, action="velocity")
    team.reset(seed=0)
    with pytest.raises(cleansweep.ConfigError, match="the action of robot_1 has 1 number; 2 were expected"):
        team.step({"robot_0": [0.1, 0.0], "robot_1": [0.5]})
