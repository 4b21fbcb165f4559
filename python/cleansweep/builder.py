"""Build assemblages from Python: the same checked builder the engine and the language use.

>>> from cleansweep import Builder
>>> b = Builder()
>>> fo = b.schema("find_obstacle", range=2.0)
>>> b1 = b.schema("avoid_static_obstacle", fo, gain=0.4, sphere=0.4, name="b1")
>>> b2 = b.schema("noise", persistence=10, name="b2")
>>> wander = b.sum(b1, 0.8 * b2, name="A_f")
>>> behavior = b.finish(wander)
>>> behavior.states()
['A_f']

Gains attach to members with ``gain * node``; FSA conditions are written with :meth:`Builder.when`
and combined with ``~`` (not), ``&`` (and), ``|`` (or), or compared with a number (``b.when(n) < 3``).
"""

from __future__ import annotations

from collections.abc import Iterable, Mapping
from dataclasses import dataclass

from cleansweep import _core
from cleansweep._core import BehaviorError

Behavior = _core.Behavior


@dataclass(frozen=True)
class Node:
    """A node of an assemblage under construction."""

    id: int
    builder: Builder

    def __rmul__(self, gain: float) -> Member:
        return Member(self, float(gain))

    __mul__ = __rmul__


@dataclass(frozen=True)
class Member:
    node: Node
    gain: float


class Cond:
    """A transition condition (a tuple tree the engine checks and resolves)."""

    def __init__(self, tree: tuple):
        self.tree = tree

    def __invert__(self) -> Cond:
        return Cond(("not", self.tree))

    def __and__(self, other: Cond) -> Cond:
        return Cond(("and", self.tree, other.tree))

    def __or__(self, other: Cond) -> Cond:
        return Cond(("or", self.tree, other.tree))

    def _cmp(self, op: str, value: float) -> Cond:
        if self.tree[0] != "percept":
            raise BehaviorError("only a percept can be compared with a number")
        return Cond(("cmp", self.tree[1], op, float(value)))

    def __lt__(self, v):
        return self._cmp("<", v)

    def __le__(self, v):
        return self._cmp("<=", v)

    def __gt__(self, v):
        return self._cmp(">", v)

    def __ge__(self, v):
        return self._cmp(">=", v)

    def __eq__(self, v):
        return self._cmp("==", v)

    def __ne__(self, v):
        return self._cmp("!=", v)

    __hash__ = None  # type: ignore[assignment]


MemberLike = Node | Member


class Builder:
    """A checked builder of assemblage graphs (wraps the engine's ``Builder``)."""

    def __init__(self) -> None:
        self._raw = _core.RawBuilder()

    def _own(self, n: Node) -> int:
        if not isinstance(n, Node) or n.builder is not self:
            raise BehaviorError(f"{n!r} is not a node of this builder")
        return n.id

    def _named(self, nid: int, name: str | None) -> Node:
        if name is not None:
            self._raw.name(nid, name)
        return Node(nid, self)

    def schema(self, schema_name: str, *inputs: Node, name: str | None = None, **params: float) -> Node:
        """A schema instance; positional arguments are embedded perceptual schemas."""
        ids = [self._own(i) for i in inputs]
        ps = [(k, _number(schema_name, k, v)) for k, v in params.items()]
        return self._named(self._raw.schema(schema_name, ids, ps), name)

    def _members(self, members: Iterable[MemberLike]) -> list[tuple[int, float]]:
        out = []
        for m in members:
            if isinstance(m, Member):
                out.append((self._own(m.node), m.gain))
            else:
                out.append((self._own(m), 1.0))
        return out

    def _capped(self, nid: int, max_speed: float | None) -> int:
        if max_speed is not None:
            self._raw.cap_speed(nid, _number("the assemblage", "max_speed", max_speed))
        return nid

    def sum(self, *members: MemberLike, name: str | None = None, max_speed: float | None = None) -> Node:
        """``[@sum m1, m2, ...]``: cooperative weighted vector sum (``max_speed``: ``[@sum(max_speed: v) ...]``)."""
        return self._named(self._capped(self._raw.coordinate("sum", self._members(members)), max_speed), name)

    def priority(self, *members: MemberLike, name: str | None = None, max_speed: float | None = None) -> Node:
        """``[@priority m1, m2, ...]``: the first member with output wins."""
        return self._named(self._capped(self._raw.coordinate("priority", self._members(members)), max_speed), name)

    def max(self, *members: MemberLike, name: str | None = None, max_speed: float | None = None) -> Node:
        """``[@max m1, m2, ...]``: the longest weighted vector wins."""
        return self._named(self._capped(self._raw.coordinate("max", self._members(members)), max_speed), name)

    def trivial(self, member: Node, name: str | None = None) -> Node:
        """``[b]``: the trivial assemblage."""
        return self._named(self._raw.trivial(self._own(member)), name)

    def when(self, node: Node) -> Cond:
        """A condition that holds when ``node``'s percept does (dirt found, over dirt, ...)."""
        return Cond(("percept", self._own(node)))

    def fsa(
        self,
        members: Iterable[Node],
        states: Mapping[str, Node],
        start: str,
        transitions: Iterable[tuple[str, str, Cond]],
        name: str | None = None,
    ) -> Node:
        """``[@fsa members...]`` with states (name -> member run in it), a start state and transitions."""
        ms = [self._own(m) for m in members]
        st = [(k, self._own(v)) for k, v in states.items()]
        ts = []
        for t in transitions:
            if len(t) != 3 or not isinstance(t[2], Cond):
                raise BehaviorError("a transition is (from_state, to_state, condition)")
            ts.append((t[0], t[1], t[2].tree))
        return self._named(self._raw.fsa(ms, st, start, ts), name)

    def activation(
        self,
        members: Iterable[Node],
        modules: Mapping[str, tuple],
        goals: Iterable[Cond | str],
        name: str | None = None,
        state: float = 20.0,
        goal: float = 70.0,
        mean: float = 20.0,
    ) -> Node:
        """``[@activation members...]``: spreading activation (Maes 1989) among modules.

        ``modules`` maps each module's name to ``(member, preconditions, effects)``: the member it runs, the
        conditions that must all hold for it to run, and what it makes true (conditions, or goal names).
        ``goals`` are conditions or names of goals no percept reports (``"clean"``); ``state``, ``goal`` and
        ``mean`` are the energies phi, gamma and pi.
        """

        def prop(p: Cond | str):
            if isinstance(p, str):
                return p
            if isinstance(p, Cond):
                return p.tree
            raise BehaviorError(f"a proposition is a condition (b.when(node)) or a goal's name, got {p!r}")

        ms = [self._own(m) for m in members]
        mods = []
        for mname, spec in modules.items():
            if not isinstance(spec, tuple) or len(spec) != 3:
                raise BehaviorError(f"module {mname!r}: give (member, preconditions, effects)")
            member, pre, adds = spec
            mods.append((mname, self._own(member), [prop(p) for p in pre], [prop(p) for p in adds]))
        energies = (_number("@activation", "state", state), _number("@activation", "goal", goal), _number("@activation", "mean", mean))
        return self._named(self._raw.activation(ms, mods, [prop(g) for g in goals], energies), name)

    def finish(self, root: Node) -> Behavior:
        """The finished, checked behavior with ``root`` as the robot's top-level assemblage."""
        return self._raw.finish(self._own(root))


def _number(schema: str, key: str, v) -> float:
    if isinstance(v, bool):
        return 1.0 if v else 0.0
    if isinstance(v, str):
        # choices by name, for example combine="largest"
        for s in _core_schemas():
            if s["name"] == schema:
                for p in s["params"]:
                    kind = p["kind"]
                    if p["name"] == key and isinstance(kind, dict) and "choice" in kind:
                        if v in kind["choice"]:
                            return float(kind["choice"].index(v))
                        raise BehaviorError(f"`{schema}` parameter `{key}` must be one of {', '.join(kind['choice'])}, got `{v}`")
        raise BehaviorError(f"`{schema}` parameter `{key}` must be a number, got `{v}`")
    try:
        return float(v)
    except (TypeError, ValueError):
        raise BehaviorError(f"`{schema}` parameter `{key}` must be a number, got {v!r}") from None


def _core_schemas():
    from cleansweep.registry import schemas

    return schemas()


def vacuum_task(preset: str = "paper", **params: float) -> Behavior:
    """The paper's vacuuming task A_vt with a preset and named overrides (``cleansweep params`` lists them).

    Overrides use the dotted names with ``_`` for ``.``: ``vacuum_task(avoid_gain=0.5)`` or pass a dict
    with ``**{"avoid.gain": 0.5}``.
    """
    return _core.vacuum_task(preset, _dotted(params))


def _dotted(params: Mapping[str, float] | None) -> dict[str, float]:
    if not params:
        return {}
    from cleansweep.registry import task_parameters

    names = {p["name"] for p in task_parameters()}
    out = {}
    for k, v in params.items():
        key = k
        if key not in names:
            cand = k.replace("__", ".")
            if cand not in names and "_" in k:
                head, _, tail = k.partition("_")
                cand = f"{head}.{tail}"
            key = cand if cand in names else k
        try:
            out[key] = float(v)
        except (TypeError, ValueError):
            raise _core.ConfigError(f"task parameter `{key}` must be a number, got {v!r}") from None
    return out
