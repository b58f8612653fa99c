"""From a Goal to an HTN problem: the goal's tasks are the task planner's to-do list (GTPyhop style).

:func:`goal_problem` turns each task of a :class:`~oceanchat.language.Goal` into one top-level task of the
AUV domain (``g_transit``, ``g_go``, ``g_photo``, ``g_inspect``, ``g_circle``, ``g_survey``, ``g_depth``,
``g_surface``, the literal ``g_turn_left`` / ``g_turn_right`` / ``g_forward`` / ``g_look`` / ``g_check``),
with the symbolic places they need:

* a navigation is a chain of places ``p_k`` from where the vehicle will be to the target, one per planning
  horizon (``ceil(1.5 * distance / leg_m)`` legs, the executive's horizon; more are planned if the legs
  run out before the vehicle arrives);
* an orbit (inspect, circle) is a start place and ``4 * turns`` arcs of a quarter turn;
* a survey is its lanes' ends, in the order the lawnmower flies them.

:func:`plan_goal` plans it and splits the plan back into one :class:`MissionStep` per goal task (the
decomposition tree's roots are the goal's tasks, in order), so the executive knows which goal task each
primitive action serves. Geometry (where exactly a standoff point or an orbit lies) is the executive's to
compute from its belief when it gets there; the places here only carry their role (:class:`PlaceRole`).
"""

from __future__ import annotations

import math
from collections.abc import Callable, Sequence
from dataclasses import dataclass, field
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError
from oceanchat.tasks.auv_domain import auv_domain
from oceanchat.tasks.htn import Domain, GroundAction, PlanResult, Problem, TaskCall, atom, plan

#: The landmark object that stands for "straight ahead" (a photo with no subject).
AHEAD = "ahead"
#: Quarter arcs per full orbit.
ARCS_PER_TURN = 4


@dataclass(frozen=True)
class PlaceRole:
    """What a symbolic place means: ``role`` is ``start``, ``route`` (an intermediate horizon),
    ``canyon_exit``, ``standoff`` (near a landmark), ``position``, ``home``, ``orbit`` (``index``-th point
    of an orbit of ``ref``), ``lane`` (``index``-th lane end of the survey of task ``task_index``) or
    ``here`` (wherever a literal manoeuvre leaves the vehicle)."""

    role: str
    task_index: int | None = None
    ref: str | None = None
    index: int = 0


@dataclass(frozen=True)
class MissionStep:
    """The share of the plan that serves goal task ``index`` (``task``, the language model object)."""

    index: int
    task: Any
    actions: tuple[GroundAction, ...]


@dataclass(frozen=True)
class MissionPlan:
    """The HTN plan of a goal: ``result`` (status, plan, tree, trace), ``steps`` one per goal task (empty
    when no plan was found), ``places`` the role of every symbolic place, ``problem``."""

    result: PlanResult
    steps: tuple[MissionStep, ...]
    places: dict[str, PlaceRole]
    problem: Problem

    @property
    def found(self) -> bool:
        return self.result.found


@dataclass
class _Builder:
    scene: Any
    leg_m: float
    lanes_for: Callable[[Any], int]
    objects: dict[str, str] = field(default_factory=dict)
    init: list[str] = field(default_factory=list)
    places: dict[str, PlaceRole] = field(default_factory=dict)
    calls: list[TaskCall] = field(default_factory=list)
    n: int = 0

    def place(self, role: PlaceRole) -> str:
        name = f"p{self.n}"
        self.n += 1
        self.objects[name] = "place"
        self.places[name] = role
        self.init.append(f"landmark_at {AHEAD} {name}")
        return name

    def chain(self, src: str, dist_m: float, target: PlaceRole, i: int) -> str:
        """Route places from ``src`` to a new target place, one per horizon."""
        legs = max(1, math.ceil(1.5 * max(dist_m, 0.0) / self.leg_m))
        prev = src
        for _ in range(legs - 1):
            nxt = self.place(PlaceRole("route", i))
            self.init.append(f"connected {prev} {nxt}")
            prev = nxt
        end = self.place(target)
        self.init.append(f"connected {prev} {end}")
        return end

    def landmark(self, lid: str) -> Any:
        lm = self.scene.landmark(lid)
        if lm is None:
            raise ConfigError("goal.tasks", f"landmark {lid!r} is not in the scene")
        self.objects.setdefault(lid, "landmark")
        return lm


def _ne(p: Any) -> np.ndarray:
    return np.asarray(p, dtype=float)[:2]


def default_lanes(task: Any) -> int:
    """Lanes of a survey from its own track spacing (the executive passes one set by the swath)."""
    return max(2, math.ceil(float(task.width_m) / float(task.track_spacing_m)) + 1)


def goal_problem(goal: Any, scene: Any, *, leg_m: float = 40.0,
                 lanes_for: Callable[[Any], int] = default_lanes,
                 domain: Domain | None = None) -> tuple[Problem, dict[str, PlaceRole]]:
    """The HTN problem whose task network is ``goal.tasks`` (see the module docstring), and the role of
    each place. ``scene`` is the scene summary (landmarks, regions, the start pose): nothing else."""
    if getattr(goal, "kind", None) is None or str(goal.kind) != "goal" or not goal.tasks:
        raise ConfigError("goal", "only a goal with tasks has a task plan (not a clarification or refusal)")
    b = _Builder(scene, float(leg_m), lanes_for)
    b.objects[AHEAD] = "landmark"
    home = b.place(PlaceRole("start"))
    b.init += [f"at {home}", f"visited {home}", f"checked {home}", f"home {home}", "submerged"]
    here, here_ne = home, _ne(scene.position_ned_m)
    in_view: set[str] = set()
    for i, t in enumerate(goal.tasks):
        a = t.action
        if a == "transit_canyon":
            region = scene.region(t.region_id) or (scene.canyons()[0] if scene.canyons() else None)
            if region is None or region.exit_ned_m is None:
                raise ConfigError(f"goal.tasks[{i}]", "the scene has no canyon exit to go to")
            dest = _ne(region.exit_ned_m)
            here = b.chain(here, float(np.hypot(*(dest - here_ne))), PlaceRole("canyon_exit", i, region.id), i)
            b.init.append(f"canyon_exit {here}")
            b.calls.append(TaskCall("g_transit"))
            here_ne, in_view = dest, set()
        elif a in ("go_to_landmark", "go_to_position", "return_home"):
            if a == "go_to_landmark":
                lm = b.landmark(t.landmark_id)
                dest, role = _ne(lm.position_ned_m), PlaceRole("standoff", i, lm.id)
            elif a == "go_to_position":
                dest, role = _ne(t.position_ned_m), PlaceRole("position", i)
            else:
                dest, role = _ne(scene.position_ned_m), PlaceRole("home", i)
            here = b.chain(here, float(np.hypot(*(dest - here_ne))), role, i)
            if a == "go_to_landmark":
                b.init.append(f"landmark_at {t.landmark_id} {here}")
            b.calls.append(TaskCall("g_go", (here,)))
            here_ne, in_view = dest, ({t.landmark_id} if a == "go_to_landmark" else set())
        elif a == "take_photo":
            lid = t.landmark_id or AHEAD
            if lid != AHEAD and lid not in in_view:
                lm = b.landmark(lid)
                dest = _ne(lm.position_ned_m)
                here = b.chain(here, float(np.hypot(*(dest - here_ne))), PlaceRole("standoff", i, lid), i)
                b.init.append(f"landmark_at {lid} {here}")
                here_ne, in_view = dest, {lid}
            elif lid != AHEAD:
                b.init.append(f"landmark_at {lid} {here}")
            b.calls.append(TaskCall("g_photo", (lid, here)))
        elif a in ("inspect_object", "circle"):
            lm = b.landmark(t.landmark_id)
            dest = _ne(lm.position_ned_m)
            start = b.chain(here, float(np.hypot(*(dest - here_ne))), PlaceRole("orbit", i, lm.id, 0), i)
            b.init += [f"orbit_start {lm.id} {start}", f"landmark_at {lm.id} {start}"]
            arcs = ARCS_PER_TURN * (int(t.turns) if a == "circle" else 1)
            prev = start
            for k in range(1, arcs + 1):
                nxt = b.place(PlaceRole("orbit", i, lm.id, k))
                b.init += [f"orbit_next {lm.id} {prev} {nxt}", f"landmark_at {lm.id} {nxt}"]
                prev = nxt
            b.calls.append(TaskCall("g_inspect" if a == "inspect_object" else "g_circle", (lm.id, start)))
            here, in_view = prev, {lm.id}
        elif a == "survey_area":
            area = f"area{i}"
            b.objects[area] = "area"
            centre = here_ne
            if t.target_id is not None:
                lm, reg = scene.landmark(t.target_id), scene.region(t.target_id)
                c = lm.position_ned_m if lm is not None else (reg.center_ned_m if reg is not None else None)
                if c is None:
                    raise ConfigError(f"goal.tasks[{i}].target_id", f"{t.target_id!r} is not in the scene")
                centre = _ne(c)
            elif t.center_ned_m is not None:
                centre = _ne(t.center_ned_m)
            ends = 2 * int(lanes_for(t))
            first = b.chain(here, float(np.hypot(*(centre - here_ne))), PlaceRole("lane", i, area, 0), i)
            b.init.append(f"survey_start {area} {first}")
            prev = first
            for k in range(1, ends):
                nxt = b.place(PlaceRole("lane", i, area, k))
                b.init += [f"survey_next {area} {prev} {nxt}", f"connected {prev} {nxt}"]
                prev = nxt
            b.init.append(f"survey_end {area} {prev}")
            b.calls.append(TaskCall("g_survey", (area,)))
            here, here_ne, in_view = prev, centre, set()
        elif a == "change_depth":
            b.calls.append(TaskCall("g_depth"))
        elif a == "surface":
            b.calls.append(TaskCall("g_surface"))
        elif a in ("turn_left", "turn_right", "perception", "check"):
            name = {"turn_left": "g_turn_left", "turn_right": "g_turn_right", "perception": "g_look",
                    "check": "g_check"}[a]
            b.calls.append(TaskCall(name, (here,)))
        elif a == "move_forward":
            nxt = b.place(PlaceRole("here", i))
            b.init.append(f"connected {here} {nxt}")
            b.calls.append(TaskCall("g_forward", (here, nxt)))
            here, in_view = nxt, set()
        else:
            raise ConfigError(f"goal.tasks[{i}].action", f"{a!r} has no task-level model")
    dom = domain or auv_domain()
    prob = Problem(dom, "goal", dict(b.objects), frozenset(atom(x) for x in b.init), tuple(b.calls))
    return prob, b.places


def plan_goal(goal: Any, scene: Any, *, leg_m: float = 40.0,
              lanes_for: Callable[[Any], int] = default_lanes) -> MissionPlan:
    """Plan ``goal`` with the HTN planner and split the plan into one step per goal task."""
    prob, places = goal_problem(goal, scene, leg_m=leg_m, lanes_for=lanes_for)
    res = plan(prob)
    steps: tuple[MissionStep, ...] = ()
    if res.found:
        steps = tuple(MissionStep(i, t, acts) for i, (t, acts) in
                      enumerate(zip(goal.tasks, split_by_root(res, len(goal.tasks)), strict=True)))
    return MissionPlan(res, steps, places, prob)


def split_by_root(res: PlanResult, n_roots: int) -> list[tuple[GroundAction, ...]]:
    """The plan's actions grouped by the top-level task they descend from (the tree's roots, in order)."""
    parent = {node.id: node.parent for node in res.tree}
    roots = [node.id for node in res.tree if node.parent is None]
    if len(roots) != n_roots:
        raise ConfigError("plan", f"the decomposition has {len(roots)} roots for {n_roots} goal tasks")
    slot = {r: k for k, r in enumerate(roots)}
    prims = [node for node in res.tree if node.method is None]
    if len(prims) != len(res.plan):
        raise ConfigError("plan", "the decomposition tree does not match the plan")
    out: list[list[GroundAction]] = [[] for _ in roots]
    for node, act in zip(prims, res.plan, strict=True):
        r = node.id
        while parent[r] is not None:
            r = parent[r]  # type: ignore[assignment]
        out[slot[r]].append(act)
    return [tuple(x) for x in out]


def leg_targets(actions: Sequence[GroundAction]) -> list[str]:
    """The places the ``move_forward`` actions of a step lead to, in order."""
    return [a.args[1] for a in actions if a.name == "move_forward"]
