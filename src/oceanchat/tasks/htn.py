"""A total-order HTN planner in the spirit of SHOP / GTPyhop, over a symbolic (STRIPS-like) state.

Model (static description):

* :class:`Domain` -- types, predicates, primitive :class:`Operator` s (preconditions, add and delete
  effects) and compound tasks with :class:`Method` s (preconditions, ordered subtasks).
* :class:`Problem` -- objects, the initial state (a set of ground :class:`Atom` s) and the ordered
  task network to accomplish.

Search: depth-first over task networks with backtracking, run on an explicit stack (no recursion, so
no recursion limit) and bounded by a node budget and a time budget. :func:`plan` returns a
:class:`PlanResult` with a :class:`PlanStatus`, the ground plan, the decomposition tree (why each
action is there) and a trace of the dead ends (which precondition blocked which task).

Continuous arguments (a turn angle, a distance) are not symbols: an operator declares them in
``continuous`` and the plan carries them as open slots for the motion planner to fill, as in the paper.
"""

from __future__ import annotations

import bisect
import itertools
import time
from collections.abc import Iterator, Mapping, Sequence
from dataclasses import dataclass
from enum import StrEnum
from typing import Any, NamedTuple

from oceanchat.core.errors import ConfigError, OceanChatError


class DomainError(OceanChatError):
    """The domain or problem is malformed (unknown predicate, wrong arity, task with no method...)."""


# --------------------------------------------------------------------------- atoms and conditions
class Atom(NamedTuple):
    """A predicate applied to arguments: constants, or variables written ``?name``.

    A named tuple (not a dataclass) because states are sets of atoms and the search hashes and
    compares them constantly.
    """

    predicate: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.predicate}({', '.join(self.args)})"

    def substitute(self, binding: Mapping[str, str]) -> Atom:
        return Atom(self.predicate, tuple(binding.get(a, a) for a in self.args))

    def is_ground(self) -> bool:
        return not any(a.startswith("?") for a in self.args)


@dataclass(frozen=True)
class Literal:
    """A condition: ``atom`` must be true (``positive``) or false in the state."""

    atom: Atom
    positive: bool = True

    def __str__(self) -> str:
        return str(self.atom) if self.positive else f"not {self.atom}"


def atom(text: str) -> Atom:
    """Parse ``"at ?r"`` or ``"connected r1 r2"`` into an :class:`Atom`."""
    parts = text.split()
    if not parts:
        raise DomainError("empty atom")
    return Atom(parts[0], tuple(parts[1:]))


def lit(text: str) -> Literal:
    """Parse ``"at ?r"`` or ``"not at ?r"`` into a :class:`Literal`."""
    t = text.strip()
    if t.startswith("not "):
        return Literal(atom(t[4:]), False)
    return Literal(atom(t), True)


State = frozenset[Atom]

Params = tuple[tuple[str, str], ...]  # ((?var, type), ...)


def _params(spec: str) -> Params:
    """``"?r - region ?n - region"`` -> ((?r, region), (?n, region))."""
    toks = spec.split()
    out: list[tuple[str, str]] = []
    pending: list[str] = []
    i = 0
    while i < len(toks):
        if toks[i] == "-":
            typ = toks[i + 1]
            out.extend((v, typ) for v in pending)
            pending = []
            i += 2
        else:
            if not toks[i].startswith("?"):
                raise DomainError(f"parameter {toks[i]!r} must start with '?'")
            pending.append(toks[i])
            i += 1
    out.extend((v, "object") for v in pending)
    return tuple(out)


# --------------------------------------------------------------------------- domain elements
@dataclass(frozen=True)
class Operator:
    """A primitive action."""

    name: str
    parameters: Params
    precondition: tuple[Literal, ...] = ()
    add: tuple[Atom, ...] = ()
    delete: tuple[Atom, ...] = ()
    continuous: tuple[str, ...] = ()  # e.g. ("angle_deg",): filled by the motion planner
    doc: str = ""

    @staticmethod
    def make(
        name: str,
        params: str = "",
        pre: Sequence[str] = (),
        add: Sequence[str] = (),
        delete: Sequence[str] = (),
        continuous: Sequence[str] = (),
        doc: str = "",
    ) -> Operator:
        return Operator(
            name,
            _params(params),
            tuple(lit(p) for p in pre),
            tuple(atom(a) for a in add),
            tuple(atom(d) for d in delete),
            tuple(continuous),
            doc,
        )


@dataclass(frozen=True)
class TaskCall:
    """A task (primitive or compound) with its arguments."""

    name: str
    args: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.args)})"

    def substitute(self, binding: Mapping[str, str]) -> TaskCall:
        return TaskCall(self.name, tuple(binding.get(a, a) for a in self.args))


def call(text: str) -> TaskCall:
    parts = text.split()
    return TaskCall(parts[0], tuple(parts[1:]))


@dataclass(frozen=True)
class CompoundTask:
    name: str
    parameters: Params
    doc: str = ""


@dataclass(frozen=True)
class Method:
    """One way of accomplishing ``task``: if ``precondition`` holds, do ``subtasks`` in order.

    ``task_args`` are the method's variables bound to the task's arguments; other variables in the
    method are bound by matching the precondition against the state.
    """

    name: str
    task: str
    task_args: tuple[str, ...]
    parameters: Params
    precondition: tuple[Literal, ...]
    subtasks: tuple[TaskCall, ...]
    doc: str = ""

    @staticmethod
    def make(
        name: str,
        task: str,
        params: str = "",
        pre: Sequence[str] = (),
        subtasks: Sequence[str] = (),
        doc: str = "",
    ) -> Method:
        t = call(task)
        return Method(
            name,
            t.name,
            t.args,
            _params(params),
            tuple(lit(p) for p in pre),
            tuple(call(s) for s in subtasks),
            doc,
        )


@dataclass(frozen=True)
class Domain:
    name: str
    types: Mapping[str, str]  # type -> parent type ("object" is the root)
    predicates: Mapping[str, tuple[str, ...]]  # predicate -> argument types
    operators: Mapping[str, Operator]
    tasks: Mapping[str, CompoundTask]
    methods: tuple[Method, ...]

    def __post_init__(self) -> None:
        self.validate()

    @staticmethod
    def build(
        name: str,
        types: Mapping[str, str],
        predicates: Mapping[str, str],
        operators: Sequence[Operator],
        tasks: Sequence[CompoundTask],
        methods: Sequence[Method],
    ) -> Domain:
        preds = {p: tuple(t for _, t in _params(spec)) for p, spec in predicates.items()}
        return Domain(
            name,
            dict(types),
            preds,
            {o.name: o for o in operators},
            {t.name: t for t in tasks},
            tuple(methods),
        )

    def methods_for(self, task: str) -> tuple[Method, ...]:
        return tuple(m for m in self.methods if m.task == task)

    def is_subtype(self, t: str, parent: str) -> bool:
        seen = set()
        while t not in seen:
            if t == parent:
                return True
            seen.add(t)
            t = self.types.get(t, "object")
        return parent == "object"

    def _check_atom(self, a: Atom, where: str, variables: Mapping[str, str] | None = None) -> None:
        if a.predicate not in self.predicates:
            raise DomainError(f"{where}: unknown predicate {a.predicate!r}")
        want = len(self.predicates[a.predicate])
        if len(a.args) != want:
            raise DomainError(f"{where}: {a.predicate} takes {want} arguments, got {len(a.args)} in {a}")
        if variables is not None:
            for x in a.args:
                if x.startswith("?") and x not in variables:
                    raise DomainError(f"{where}: variable {x} in {a} is not a parameter")

    def _check_call(self, c: TaskCall, where: str) -> None:
        if c.name in self.operators:
            want = len(self.operators[c.name].parameters)
        elif c.name in self.tasks:
            want = len(self.tasks[c.name].parameters)
        else:
            raise DomainError(f"{where}: unknown task or action {c.name!r}")
        if len(c.args) != want:
            raise DomainError(f"{where}: {c.name} takes {want} arguments, got {len(c.args)}")

    def validate(self) -> None:
        for op in self.operators.values():
            v = dict(op.parameters)
            for x in op.precondition:
                self._check_atom(x.atom, f"operator {op.name}", v)
            for a in (*op.add, *op.delete):
                self._check_atom(a, f"operator {op.name}", v)
        for m in self.methods:
            if m.task not in self.tasks:
                raise DomainError(f"method {m.name}: unknown compound task {m.task!r}")
            v = dict(m.parameters)
            for arg in m.task_args:
                if arg not in v:
                    raise DomainError(f"method {m.name}: task argument {arg} is not a method parameter")
            if len(m.task_args) != len(self.tasks[m.task].parameters):
                raise DomainError(
                    f"method {m.name}: {m.task} takes {len(self.tasks[m.task].parameters)} arguments"
                )
            for x in m.precondition:
                self._check_atom(x.atom, f"method {m.name}", v)
            for s in m.subtasks:
                self._check_call(s, f"method {m.name}")
        for t in self.tasks:
            if not self.methods_for(t):
                raise DomainError(f"compound task {t!r} has no method; add one or remove the task")


@dataclass(frozen=True)
class Problem:
    domain: Domain
    name: str
    objects: Mapping[str, str]  # object -> type
    init: State
    tasks: tuple[TaskCall, ...]

    def __post_init__(self) -> None:
        for o, t in self.objects.items():
            if t != "object" and t not in self.domain.types:
                raise DomainError(f"problem {self.name}: object {o} has unknown type {t!r}")
        for a in self.init:
            self.domain._check_atom(a, f"problem {self.name} init")
            for x in a.args:
                if x not in self.objects:
                    raise DomainError(f"problem {self.name} init: {a} uses undeclared object {x!r}")
        if not self.tasks:
            raise DomainError(f"problem {self.name}: the task network is empty")
        for c in self.tasks:
            self.domain._check_call(c, f"problem {self.name}")
            for x in c.args:
                if x not in self.objects:
                    raise DomainError(f"problem {self.name}: task {c} uses undeclared object {x!r}")

    def objects_of(self, typ: str) -> list[str]:
        return sorted(o for o, t in self.objects.items() if self.domain.is_subtype(t, typ))


# --------------------------------------------------------------------------- results
class PlanStatus(StrEnum):
    FOUND = "found"
    NO_PLAN = "no_plan"
    NODE_BUDGET_EXCEEDED = "node_budget_exceeded"
    TIMEOUT = "timeout"


@dataclass(frozen=True)
class GroundAction:
    """A primitive action of the plan. ``continuous`` names the open slots (angle_deg, ...)."""

    name: str
    args: tuple[str, ...]
    continuous: tuple[str, ...] = ()

    def __str__(self) -> str:
        return f"{self.name}({', '.join(self.args)})"

    def to_json(self) -> dict[str, Any]:
        return {"action": self.name, "args": list(self.args), "continuous": list(self.continuous)}


@dataclass(frozen=True)
class TreeNode:
    """One node of the decomposition tree: a compound task and its method, or an action."""

    id: int
    parent: int | None
    task: str  # e.g. "transit_canyon()" or "move_forward(r0, r1)"
    method: str | None  # None for primitive actions
    doc: str = ""


@dataclass(frozen=True)
class PlanResult:
    status: PlanStatus
    plan: tuple[GroundAction, ...]
    tree: tuple[TreeNode, ...]
    trace: tuple[str, ...]
    expansions: int
    time_s: float

    @property
    def found(self) -> bool:
        return self.status is PlanStatus.FOUND

    def explain(self) -> str:
        """The decomposition tree as indented text: why each action is in the plan."""
        children: dict[int | None, list[TreeNode]] = {}
        for n in self.tree:
            children.setdefault(n.parent, []).append(n)
        lines: list[str] = []
        stack: list[tuple[TreeNode, int]] = [(n, 0) for n in reversed(children.get(None, []))]
        while stack:
            n, depth = stack.pop()
            label = f"{n.task}  [method {n.method}]" if n.method else f"{n.task}"
            if n.doc:
                label += f"  -- {n.doc}"
            lines.append("  " * depth + label)
            stack.extend((c, depth + 1) for c in reversed(children.get(n.id, [])))
        if not self.found:
            lines.append(f"status: {self.status}")
            lines.extend(f"  {t}" for t in self.trace[-10:])
        return "\n".join(lines)

    def to_json(self) -> dict[str, Any]:
        return {
            "status": str(self.status),
            "plan": [a.to_json() for a in self.plan],
            "tree": [
                {"id": n.id, "parent": n.parent, "task": n.task, "method": n.method, "doc": n.doc}
                for n in self.tree
            ],
            "trace": list(self.trace),
            "expansions": self.expansions,
            "time_s": self.time_s,
        }


# --------------------------------------------------------------------------- matching
def _holds(lits: Sequence[Literal], state: State, binding: Mapping[str, str]) -> Literal | None:
    """Return the first literal that does not hold under ``binding`` (None if all hold)."""
    for x in lits:
        if (x.atom.substitute(binding) in state) != x.positive:
            return x
    return None


Index = dict[str, list[Atom]]


def _build_index(state: State) -> Index:
    """Atoms of ``state`` grouped by predicate, each group sorted (deterministic search order)."""
    by_pred: Index = {}
    for a in state:
        by_pred.setdefault(a.predicate, []).append(a)
    for v in by_pred.values():
        v.sort()
    return by_pred


def _update_index(index: Index, removed: set[Atom], added: set[Atom]) -> Index:
    """The index of the successor state: only the groups an action touched are copied."""
    out = dict(index)
    for pred in {a.predicate for a in removed} | {a.predicate for a in added}:
        group = [a for a in out.get(pred, ()) if a not in removed]
        for a in added:
            if a.predicate == pred and a not in group:
                bisect.insort(group, a)
        out[pred] = group
    return out


def _bindings(
    problem: Problem,
    params: Params,
    lits: Sequence[Literal],
    state: State,
    binding: dict[str, str],
    index: Index | None = None,
) -> Iterator[dict[str, str]]:
    """All extensions of ``binding`` to ``params`` under which every literal holds, in a fixed order.

    Positive literals are matched against the state first (cheap unification); any parameter still
    unbound is enumerated over the objects of its type; negative literals are checked last.
    """
    types = dict(params)
    positives = [x.atom for x in lits if x.positive]
    by_pred = index if index is not None else _build_index(state)

    def match(i: int, b: dict[str, str]) -> Iterator[dict[str, str]]:
        if i == len(positives):
            yield b
            return
        pat = positives[i]
        for cand in by_pred.get(pat.predicate, ()):
            nb = b
            ok = True
            for p, c in zip(pat.args, cand.args, strict=True):
                if p.startswith("?"):
                    if p in nb:
                        if nb[p] != c:
                            ok = False
                            break
                    else:
                        if problem.objects.get(c) is None or not problem.domain.is_subtype(
                            problem.objects[c], types.get(p, "object")
                        ):
                            ok = False
                            break
                        nb = {**nb, p: c}
                elif p != c:
                    ok = False
                    break
            if ok:
                yield from match(i + 1, nb)

    for b in match(0, dict(binding)):
        free = [(v, t) for v, t in params if v not in b]
        domains = [problem.objects_of(t) for _, t in free]
        for combo in itertools.product(*domains):
            full = {**b, **{v: o for (v, _), o in zip(free, combo, strict=True)}}
            if _holds(lits, state, full) is None:
                yield full


def _effects(op: Operator, args: tuple[str, ...]) -> tuple[set[Atom], set[Atom]]:
    b = {v: a for (v, _), a in zip(op.parameters, args, strict=True)}
    return {d.substitute(b) for d in op.delete}, {a.substitute(b) for a in op.add}


def apply(op: Operator, args: tuple[str, ...], state: State) -> State:
    """The state after ``op(args)`` (STRIPS semantics: delete, then add)."""
    removed, added = _effects(op, args)
    return frozenset((state - removed) | added)


# --------------------------------------------------------------------------- search
Cons = tuple[Any, Any]  # (item, rest) cells of a persistent list


def _unwind(cells: Cons | None) -> tuple[Any, ...]:
    out = []
    while cells is not None:
        out.append(cells[0])
        cells = cells[1]
    return tuple(reversed(out))


@dataclass
class _Node:
    state: State
    agenda: tuple[tuple[TaskCall, int | None], ...]  # (task, id of the tree node that asked for it)
    plan: Cons | None  # persistent linked lists (newest first): O(1) to extend, shared by siblings
    tree: Cons | None
    depth: int = 0
    next_id: int = 0
    index: Index | None = None  # the state's atoms by predicate, updated incrementally


def plan(
    problem: Problem,
    *,
    max_expansions: int = 100_000,
    time_limit_s: float = 600.0,
    max_trace: int = 200,
) -> PlanResult:
    """Find a plan for ``problem`` by depth-first decomposition with backtracking.

    ``max_expansions`` bounds the search, the same on every machine; ``time_limit_s`` is only a last
    resort for a stalled one (a 5 s default once made a loaded machine's plan a TIMEOUT that a quiet
    machine found: an outcome must not depend on how busy the machine is)."""
    if max_expansions <= 0:
        raise ConfigError("max_expansions", f"must be positive, got {max_expansions}")
    if time_limit_s <= 0:
        raise ConfigError("time_limit_s", f"must be positive, got {time_limit_s}")
    dom = problem.domain
    t0 = time.perf_counter()
    trace: list[str] = []

    def note(msg: str) -> None:
        if len(trace) < max_trace:
            trace.append(msg)

    root = _Node(
        problem.init, tuple((c, None) for c in problem.tasks), None, None, index=_build_index(problem.init)
    )
    stack = [root]
    expansions = 0
    while stack:
        if expansions >= max_expansions:
            return PlanResult(
                PlanStatus.NODE_BUDGET_EXCEEDED, (), (), tuple(trace), expansions, time.perf_counter() - t0
            )
        if (expansions & 255) == 0 and time.perf_counter() - t0 > time_limit_s:
            return PlanResult(PlanStatus.TIMEOUT, (), (), tuple(trace), expansions, time.perf_counter() - t0)
        node = stack.pop()
        if not node.agenda:
            return PlanResult(
                PlanStatus.FOUND,
                _unwind(node.plan),
                _unwind(node.tree),
                tuple(trace),
                expansions,
                time.perf_counter() - t0,
            )
        expansions += 1
        (task, parent), rest = node.agenda[0], node.agenda[1:]
        if task.name in dom.operators:
            op = dom.operators[task.name]
            b = {v: a for (v, _), a in zip(op.parameters, task.args, strict=True)}
            blocked = _holds(op.precondition, node.state, b)
            if blocked is not None:
                note(
                    f"{task}: precondition {blocked.atom.substitute(b) if blocked.positive else 'not ' + str(blocked.atom.substitute(b))} does not hold"
                )
                continue
            nid = node.next_id
            removed, added = _effects(op, task.args)
            assert node.index is not None
            stack.append(
                _Node(
                    frozenset((node.state - removed) | added),
                    rest,
                    (GroundAction(op.name, task.args, op.continuous), node.plan),
                    (TreeNode(nid, parent, str(task), None, op.doc), node.tree),
                    node.depth + 1,
                    nid + 1,
                    _update_index(node.index, removed, added),
                )
            )
            continue
        children: list[_Node] = []
        reasons: list[str] = []
        for m in dom.methods_for(task.name):
            start = {v: a for v, a in zip(m.task_args, task.args, strict=True)}
            found_any = False
            for b in _bindings(problem, m.parameters, m.precondition, node.state, start, node.index):
                found_any = True
                nid = node.next_id
                sub = tuple((s.substitute(b), nid) for s in m.subtasks)
                children.append(
                    _Node(
                        node.state,
                        sub + rest,
                        node.plan,
                        (TreeNode(nid, parent, str(task), m.name, m.doc), node.tree),
                        node.depth + 1,
                        nid + 1,
                        node.index,
                    )
                )
            if not found_any:
                reasons.append(
                    f"{m.name} blocked by {_first_blocking(problem, m, node.state, start, node.index)}"
                )
        if not children:
            note(f"{task}: no applicable method ({'; '.join(reasons) or 'no methods'})")
            continue
        stack.extend(reversed(children))  # try methods in the order the domain lists them
    return PlanResult(PlanStatus.NO_PLAN, (), (), tuple(trace), expansions, time.perf_counter() - t0)


def _first_blocking(
    problem: Problem, m: Method, state: State, start: dict[str, str], index: Index | None = None
) -> str:
    """Name the first precondition literal of ``m`` that no binding can satisfy, with the variables
    bound by the literals before it (for the trace): e.g. ``connected(p1, ?b)``."""
    partial = start
    for i in range(1, len(m.precondition) + 1):
        b = next(_bindings(problem, m.parameters, m.precondition[:i], state, start, index), None)
        if b is None:
            x = m.precondition[i - 1]
            a = x.atom.substitute(partial)
            return str(a) if x.positive else f"not {a}"
        # keep only variables fixed by literals so far (enumerated free ones are not informative)
        fixed = {v for lit_ in m.precondition[:i] for v in lit_.atom.args}
        partial = {k: v for k, v in b.items() if k in fixed or k in start}
    return "(no binding of its parameters)"


# --------------------------------------------------------------------------- validation
@dataclass(frozen=True)
class ValidationResult:
    valid: bool
    failed_index: int | None  # index of the first action whose precondition fails
    reason: str
    final_state: State


def validate(problem: Problem, actions: Sequence[GroundAction | TaskCall]) -> ValidationResult:
    """Replay ``actions`` from the initial state; report the first violated precondition."""
    state = problem.init
    for i, a in enumerate(actions):
        op = problem.domain.operators.get(a.name)
        if op is None:
            return ValidationResult(False, i, f"step {i}: {a.name!r} is not a primitive action", state)
        if len(a.args) != len(op.parameters):
            return ValidationResult(
                False, i, f"step {i}: {a.name} takes {len(op.parameters)} arguments", state
            )
        for x, (_, typ) in zip(a.args, op.parameters, strict=True):
            if x not in problem.objects or not problem.domain.is_subtype(problem.objects[x], typ):
                return ValidationResult(
                    False, i, f"step {i}: {a}: {x!r} is not an object of type {typ}", state
                )
        b = {v: x for (v, _), x in zip(op.parameters, a.args, strict=True)}
        blocked = _holds(op.precondition, state, b)
        if blocked is not None:
            atom_s = blocked.atom.substitute(b)
            what = f"{atom_s} is false" if blocked.positive else f"{atom_s} is true"
            return ValidationResult(
                False, i, f"step {i}: {a.name}({', '.join(a.args)}): precondition violated: {what}", state
            )
        state = apply(op, tuple(a.args), state)
    return ValidationResult(True, None, "ok", state)
