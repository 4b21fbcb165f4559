import json

import numpy as np
import pytest

import cleansweep
from cleansweep import ConfigError

CONTRACT_SUMMARY_KEYS = {
    "seed",
    "agents",
    "steps",
    "completed",
    "time_to_clean",
    "coverage",
    "milestones",
    "time_by_state",
    "vacuum_fraction",
    "cleanable_cells",
    "lower_bound",
    "ratio_to_lower_bound",
    "path_length",
    "collisions",
}


def test_run_returns_summary_and_trace():
    r = cleansweep.run(world="paper", agents=1, seed=0)
    s = r.summary
    assert CONTRACT_SUMMARY_KEYS <= set(s)
    assert s["completed"] and s["time_to_clean"] == s["steps"]
    assert set(s["milestones"]) == {"0.9", "0.95", "0.99", "1.0"}
    assert list(s["time_by_state"]) == ["forage", "acquire", "vacuum"]
    assert sum(s["time_by_state"].values()) == s["steps"]
    tr = r.trace
    assert len(tr) == s["steps"] + 1
    assert tr.t[0] == 0 and tr.t[-1] == s["steps"]
    assert tr.x.dtype == np.float64 and tr.vacuum.dtype == np.bool_
    assert r.state_names == ["forage", "acquire", "vacuum"]
    cov = r.coverage
    assert cov[0] == 0.0 and cov[-1] == 1.0 and np.all(np.diff(cov) >= 0)
    # the share of time with the vacuum on, from the trace; for the paper's task, the vacuum state's share
    vac_state = r.state_names.index("vacuum")
    assert s["vacuum_fraction"] == pytest.approx(np.mean(tr.vacuum[1:]))
    assert s["vacuum_fraction"] == pytest.approx(np.mean(tr.state[1:] == vac_state))


def test_same_seed_same_run_and_different_seed_differs():
    a = cleansweep.run(seed=5, max_steps=3000)
    b = cleansweep.run(seed=5, max_steps=3000)
    c = cleansweep.run(seed=6, max_steps=3000)
    assert a.summary == b.summary
    assert np.array_equal(a.trace.x, b.trace.x) and np.array_equal(a.trace.heading, b.trace.heading)
    assert a.summary != c.summary


def test_params_override_the_preset():
    base = cleansweep.run(seed=2, max_steps=2000).summary
    slow = cleansweep.run(seed=2, max_steps=2000, params={"goal.gain": 0.3}).summary
    assert base["coverage"] != slow["coverage"]
    with pytest.raises(ConfigError, match="did you mean `goal.gain`"):
        cleansweep.run(params={"goal.gian": 1.0})
    with pytest.raises(ConfigError, match="must be a whole number"):
        cleansweep.run(params={"noise.persistence": 2.5})
    with pytest.raises(ConfigError, match="unknown preset"):
        cleansweep.run(preset="fastest")


@pytest.mark.parametrize(
    "kwargs, message",
    [
        ({"seed": -1}, "seed must be in"),
        ({"seed": 2**64}, "seed must be in"),
        ({"seed": 1.5}, "seed must be a whole number"),
        ({"agents": 0}, "agents must be in"),
        ({"agents": True}, "agents must be a whole number"),
        ({"max_steps": 0}, "max_steps must be in"),
        ({"world": "house"}, "unknown world `house`"),
    ],
)
def test_bad_arguments_raise_config_error(kwargs, message):
    with pytest.raises(ConfigError, match=message):
        cleansweep.run(**kwargs)


def test_the_engine_errors_pickle_so_they_cross_a_process_pool():
    import pickle
    from concurrent.futures import ProcessPoolExecutor

    with pytest.raises(ConfigError) as caught:
        cleansweep.run(params={"goal.gian": 1.0})
    again = pickle.loads(pickle.dumps(caught.value))
    assert type(again) is ConfigError and str(again) == str(caught.value)
    assert ConfigError.__module__ == "cleansweep" and issubclass(ConfigError, cleansweep.CleansweepError)
    with ProcessPoolExecutor(1) as pool:
        with pytest.raises(ConfigError, match="did you mean `goal.gain`"):
            pool.submit(cleansweep.run, params={"goal.gian": 1.0}).result()


def test_run_batch_matches_single_runs_and_any_thread_count():
    seeds = [11, 12, 13, 14]
    one = cleansweep.run_batch(seeds, max_steps=2500, threads=1)
    two = cleansweep.run_batch(seeds, max_steps=2500, threads=2)
    assert one == two
    single = [cleansweep.run(seed=s, max_steps=2500).summary for s in seeds]
    assert one == single


def test_registry_lists_every_schema_and_operator():
    names = {s["name"] for s in cleansweep.schemas()}
    assert names == {
        "find_obstacle",
        "detect_dirt",
        "over_dirt",
        "detect_current_heading",
        "avoid_static_obstacle",
        "noise",
        "move_to_goal",
        "probe",
        "vacuum_dirt",
        "null_motor",
        "over_unmopped",
        "mop_floor",
        "hear_team",
        "broadcast_state",
        "broadcast_goal",
        "plan_path",
        "in_region",
        "region_ahead",
        "fragile_near",
        "battery_low",
        "at_dock",
        "find_people",
        "avoid_people",
        "wait",
        "clock",
        "bounce",
        "spiral",
        "wall_follow",
        "coverage_path",
        "dock_goal",
        "dock_taken",
        "dock_awaited",
        "charge",
    }
    assert {o["name"] for o in cleansweep.operators()} == {"sum", "priority", "max", "fsa", "activation"}
    for s in cleansweep.schemas():
        assert s["doc"] and s["source"]
        for p in s["params"]:
            assert p["min"] <= p["default"] <= p["max"]
    assert {p["name"] for p in cleansweep.task_parameters()} >= {"avoid.gain", "noise.persistence", "over_dirt.ahead"}


def test_summary_is_json_serialisable_as_is():
    s = cleansweep.run(seed=1, max_steps=100).summary
    assert json.loads(json.dumps(s)) == s
    assert s["completed"] is False and s["time_to_clean"] is None and s["ratio_to_lower_bound"] is None


def test_arguments_of_the_wrong_kind_are_refused_clearly():
    # a behavior or a medium of the wrong type is a ConfigError that says what it must be, not a TypeError from inside
    with pytest.raises(cleansweep.ConfigError, match="a behavior is a Behavior, a bundled behavior's name or a behavior file's path"):
        cleansweep.run(behavior=3, max_steps=5)
    with pytest.raises(cleansweep.ConfigError, match=r"comm is a mapping of the medium's parameters \(range, delay, loss\)"):
        cleansweep.run(comm="range=3", max_steps=5)
    with pytest.raises(cleansweep.ConfigError, match=r"battery must be a number of time units in 1..=1e9, got NaN"):
        cleansweep.run(battery=float("nan"), max_steps=5)
