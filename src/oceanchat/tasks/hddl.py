"""HDDL export of a :class:`~oceanchat.tasks.htn.Domain` and a :class:`~oceanchat.tasks.htn.Problem`,
so that external HTN planners (e.g. unified-planning with the Aries engine) can solve the same problem.

Names are written as they are (lower-case identifiers with underscores are valid HDDL). Continuous
arguments are not part of HDDL: they stay open slots for the motion planner.
"""

from __future__ import annotations

from collections.abc import Sequence

from oceanchat.tasks.htn import Atom, Domain, Literal, Params, Problem, TaskCall


def _params(params: Params) -> str:
    return " ".join(f"{v} - {t}" for v, t in params)


def _atom(a: Atom) -> str:
    return f"({' '.join((a.predicate, *a.args))})"


def _lit(x: Literal) -> str:
    return _atom(x.atom) if x.positive else f"(not {_atom(x.atom)})"


def _and(items: Sequence[str]) -> str:
    if not items:
        return "()"
    if len(items) == 1:
        return items[0]
    return "(and " + " ".join(items) + ")"


def _call(c: TaskCall) -> str:
    return f"({' '.join((c.name, *c.args))})"


def _subtasks(calls: Sequence[TaskCall]) -> str:
    return _and([f"(t{i} {_call(c)})" for i, c in enumerate(calls)])


def domain_to_hddl(domain: Domain) -> str:
    types_by_parent: dict[str, list[str]] = {}
    for t, parent in domain.types.items():
        types_by_parent.setdefault(parent, []).append(t)
    type_lines = " ".join(
        f"{' '.join(sorted(ts))} - {parent}" for parent, ts in sorted(types_by_parent.items())
    )
    preds = []
    for name, arg_types in domain.predicates.items():
        args = " ".join(f"?x{i} - {t}" for i, t in enumerate(arg_types))
        preds.append(f"    ({name}{' ' + args if args else ''})")
    out = [
        f"(define (domain {domain.name})",
        "  (:requirements :negative-preconditions :hierarchy :typing)",
        f"  (:types {type_lines})",
        "  (:predicates",
        *preds,
        "  )",
    ]
    for task in domain.tasks.values():
        out.append(f"  (:task {task.name} :parameters ({_params(task.parameters)}))")
    for m in domain.methods:
        out += [
            f"  (:method {m.name}",
            f"    :parameters ({_params(m.parameters)})",
            f"    :task ({' '.join((m.task, *m.task_args))})",
            f"    :precondition {_and([_lit(x) for x in m.precondition])}",
            f"    :ordered-subtasks {_subtasks(m.subtasks)}",
            "  )",
        ]
    for op in domain.operators.values():
        effects = [_atom(a) for a in op.add] + [f"(not {_atom(d)})" for d in op.delete]
        out += [
            f"  (:action {op.name}",
            f"    :parameters ({_params(op.parameters)})",
            f"    :precondition {_and([_lit(x) for x in op.precondition])}",
            f"    :effect {_and(effects)}",
            "  )",
        ]
    out.append(")")
    return "\n".join(out) + "\n"


def problem_to_hddl(problem: Problem) -> str:
    by_type: dict[str, list[str]] = {}
    for o, t in problem.objects.items():
        by_type.setdefault(t, []).append(o)
    objects = " ".join(f"{' '.join(sorted(os))} - {t}" for t, os in sorted(by_type.items()))
    init = " ".join(_atom(a) for a in sorted(problem.init))
    return (
        f"(define (problem {problem.name})\n"
        f"  (:domain {problem.domain.name})\n"
        f"  (:objects {objects})\n"
        f"  (:htn :parameters () :ordered-subtasks {_subtasks(problem.tasks)})\n"
        f"  (:init {init})\n"
        ")\n"
    )
