import pytest

import cleansweep
from cleansweep import BehaviorError, Builder


def paper_task_by_hand(p):
    """Equations (2)-(7), written with the Python builder (mirrors TaskParams::build in Rust)."""
    b = Builder()
    fo = b.schema("find_obstacle", range=p["obstacle.range"])
    b1 = b.schema("avoid_static_obstacle", fo, gain=p["avoid.gain"], sphere=p["avoid.sphere"], safety=p["avoid.safety"], name="b1")
    b2 = b.schema("noise", persistence=p["noise.persistence"], name="b2")
    dd = b.schema("detect_dirt", range=p["dirt.range"], visible_only=p["dirt.visible_only"], give_up=p["dirt.give_up"], ignore_for=p["dirt.ignore_for"])
    b3 = b.schema("move_to_goal", dd, name="b3")
    heading = b.schema("detect_current_heading")
    b4 = b.schema("probe", heading, fo, sphere=p["probe.sphere"], name="b4")
    b5 = b.schema("vacuum_dirt", name="b5")
    b6 = b.schema("null_motor", dd, name="b6")
    od = b.schema("over_dirt", ahead=p["over_dirt.ahead"])
    b7 = b.schema("null_motor", od, name="b7")
    A_f = b.sum(b1, p["noise.forage"] * b2, name="A_f")
    A_a = b.sum(b1, p["noise.acquire"] * b2, p["goal.gain"] * b3, name="A_a")
    A_v = b.sum(b1, p["noise.vacuum"] * b2, p["probe.gain"] * b4, b5, name="A_v")
    A_dd = b.trivial(b6, name="A_dd")
    A_od = b.trivial(b7, name="A_od")
    A_vt = b.fsa(
        [A_f, A_a, A_v, A_dd, A_od],
        {"forage": A_f, "acquire": A_a, "vacuum": A_v},
        "forage",
        [
            ("forage", "acquire", b.when(A_dd)),
            ("acquire", "vacuum", b.when(A_od)),
            ("vacuum", "forage", ~b.when(A_od)),
            ("acquire", "forage", ~b.when(A_dd)),
        ],
        name="A_vt",
    )
    return b.finish(A_vt)


def test_python_builder_reproduces_the_builtin_task():
    p = {q["name"]: q["paper"] for q in cleansweep.task_parameters()}
    mine = paper_task_by_hand(p)
    assert mine.states() == ["forage", "acquire", "vacuum"]
    for seed in (0, 7):
        built_in = cleansweep.run(seed=seed, max_steps=4000).summary
        by_hand = cleansweep.run(seed=seed, max_steps=4000, behavior=mine).summary
        assert by_hand == built_in
    assert "forage -> acquire when A_dd" in mine.tree()


def test_vacuum_task_overrides():
    t = cleansweep.vacuum_task(**{"avoid.gain": 0.5})
    assert "gain: 0.5" in t.tree()
    with pytest.raises(cleansweep.ConfigError, match="avoid.gain"):
        cleansweep.vacuum_task(**{"avoid.gian": 0.5})


def test_builder_errors_are_clear():
    b = Builder()
    with pytest.raises(BehaviorError, match=r"unknown schema `detect_drt` \(did you mean `detect_dirt`\?\)"):
        b.schema("detect_drt")
    with pytest.raises(BehaviorError, match="has no parameter `rnge`"):
        b.schema("find_obstacle", rnge=3)
    with pytest.raises(BehaviorError, match=r"must be in \[0, 10000\] units, got -1"):
        b.schema("find_obstacle", range=-1)
    with pytest.raises(BehaviorError, match="must be one of sum, largest"):
        fo = b.schema("find_obstacle")
        b.schema("avoid_static_obstacle", fo, combine="median")
    dd = b.schema("detect_dirt")
    with pytest.raises(BehaviorError, match="is a perceptual schema"):
        b.sum(dd)
    fo = b.schema("find_obstacle")
    with pytest.raises(BehaviorError, match="takes a goal percept"):
        b.schema("move_to_goal", fo)
    n = b.schema("noise")
    wander = b.sum(n)
    with pytest.raises(BehaviorError, match="yields no percept"):
        b.fsa([wander], {"a": wander, "b": wander}, "a", [("a", "b", b.when(wander))])
    with pytest.raises(BehaviorError, match="unreachable"):
        b.fsa([wander], {"a": wander, "b": wander}, "a", [])
    with pytest.raises(BehaviorError, match="no state `c`"):
        b.fsa([wander], {"a": wander}, "c", [])
    other = Builder()
    with pytest.raises(BehaviorError, match="not a node of this builder"):
        other.sum(n)


def test_nesting_past_the_bound_is_refused_not_a_crash():
    """A graph or condition built in a loop, far deeper than any hand-written behavior, is refused with
    a clear error (its conversion and evaluation recurse along it: 100,000 levels overflowed the stack)."""
    b = Builder()
    top = b.schema("noise")
    for _ in range(255):
        top = b.trivial(top)
    with pytest.raises(BehaviorError, match="nests 257 deep; at most 256 levels are allowed"):
        b.trivial(top)
    dd = b.schema("detect_dirt")
    seen = b.schema("null_motor", dd)
    wander = b.sum(b.schema("noise"))
    when = b.when(seen)
    for _ in range(100_000):
        when = ~when
    with pytest.raises(BehaviorError, match="the condition nests more than 256 deep"):
        b.fsa([wander, seen], {"a": wander, "b": wander}, "a", [("a", "b", when)])


def test_priority_and_max_behaviors_run():
    b = Builder()
    fo = b.schema("find_obstacle", range=1.0)
    avoid = b.schema("avoid_static_obstacle", fo, gain=2.0, sphere=0.5)
    noise = b.schema("noise", persistence=40)
    suck = b.schema("vacuum_dirt")
    # avoid wins when near an obstacle, else the noise: a random-bounce cleaner with the vacuum always on
    wander = b.sum(b.priority(avoid, noise), suck, name="bounce")
    r = cleansweep.run(seed=3, max_steps=3000, behavior=b.finish(wander))
    assert r.state_names == ["bounce"]
    assert 0.1 < r.summary["coverage"] < 1.0
    assert r.summary["vacuum_fraction"] == 1.0  # no vacuum state: the share of time with the vacuum on

    b = Builder()
    fo = b.schema("find_obstacle", range=1.0)
    avoid = b.schema("avoid_static_obstacle", fo)
    noise = b.schema("noise")
    biggest = b.max(avoid, 0.5 * noise)
    r2 = cleansweep.run(seed=3, max_steps=500, behavior=b.finish(b.sum(biggest, b.schema("vacuum_dirt"))))
    assert r2.summary["coverage"] > 0.0


def test_conditions_compare_numbers():
    b = Builder()
    n = b.schema("noise")
    fo = b.schema("find_obstacle", range=2.0)
    near = b.trivial(b.schema("null_motor", fo), name="near")
    go = b.sum(n, name="go")
    stay = b.sum(b.schema("vacuum_dirt"), 0.1 * n, name="stay")
    fsa = b.fsa([go, stay, near], {"go": go, "stay": stay}, "go", [("go", "stay", b.when(near) >= 2), ("stay", "go", b.when(near) < 2)])
    r = cleansweep.run(seed=1, max_steps=1000, behavior=b.finish(fsa))
    assert set(r.summary["time_by_state"]) == {"go", "stay"}
    assert r.summary["time_by_state"]["stay"] > 0
