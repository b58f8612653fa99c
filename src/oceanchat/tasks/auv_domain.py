"""The AUV domain: the paper's primitive actions with preconditions and effects, and the compound
missions (transit a canyon, go to a landmark, survey an area, inspect an object, return home).

Places are symbolic: a canyon is a chain of places ``p0 … pN`` from entry to exit (the executive cuts
it into planning horizons); open water has one place per landmark, per survey-lane end and for home,
all connected. Continuous arguments are open slots filled by the motion planner:
``turn_left(angle_deg)``, ``turn_right(angle_deg)``, ``move_forward(distance_m)``, ``change_depth(depth_m)``.

One leg of a mission is the paper's sense-act-verify pattern::

    leg(a, b) = perception(a); steer(a); move_forward(a, b); check(b)

``steer`` turns toward the next place when the belief says which side it is on
(``bearing_left`` / ``bearing_right`` / ``bearing_ahead``); when nothing is known yet, it emits both
``turn_left`` and ``turn_right`` and lets the motion planner choose the angles (either may be 0), which
is the task set of the paper's Fig. 4.
"""

from __future__ import annotations

import itertools
from collections.abc import Sequence

from oceanchat.tasks.htn import Atom, CompoundTask, Domain, Method, Operator, Problem, TaskCall, atom, call

TYPES = {"place": "object", "landmark": "object", "area": "object"}

PREDICATES = {
    "at": "?p - place",
    "connected": "?a - place ?b - place",
    "visited": "?p - place",
    "observed": "?p - place",
    "checked": "?p - place",
    "heading_set": "?p - place",
    "bearing_left": "?p - place",
    "bearing_right": "?p - place",
    "bearing_ahead": "?p - place",
    "canyon_exit": "?p - place",
    "home": "?p - place",
    "landmark_at": "?l - landmark ?p - place",
    "photographed": "?l - landmark",
    "survey_start": "?a - area ?p - place",
    "survey_next": "?a - area ?p - place ?q - place",
    "survey_end": "?a - area ?p - place",
    "submerged": "",
    "surfaced": "",
    "orbit_next": "?l - landmark ?a - place ?b - place",
    "orbit_start": "?l - landmark ?p - place",
    "fixed": "",
}

OPERATORS = [
    Operator.make(
        "perception",
        "?p - place",
        pre=["at ?p", "submerged"],
        add=["observed ?p"],
        doc="sense the surroundings (laser ranges, depth map) and update the map",
    ),
    Operator.make(
        "turn_left",
        "?p - place",
        pre=["at ?p", "observed ?p"],
        add=["heading_set ?p"],
        continuous=["angle_deg"],
        doc="turn left by an angle the motion planner chooses",
    ),
    Operator.make(
        "turn_right",
        "?p - place",
        pre=["at ?p", "observed ?p"],
        add=["heading_set ?p"],
        continuous=["angle_deg"],
        doc="turn right by an angle the motion planner chooses",
    ),
    Operator.make(
        "move_forward",
        "?a - place ?b - place",
        pre=["at ?a", "observed ?a", "checked ?a", "connected ?a ?b", "submerged"],
        add=["at ?b", "visited ?b"],
        delete=["at ?a", "heading_set ?a"],
        continuous=["distance_m"],
        doc="move forward over a distance the motion planner chooses, through observed water only",
    ),
    Operator.make(
        "check",
        "?p - place",
        pre=["at ?p"],
        add=["checked ?p"],
        doc="verify with the range finders that the vehicle is collision-free and on track",
    ),
    Operator.make(
        "take_photo",
        "?l - landmark ?p - place",
        pre=["at ?p", "landmark_at ?l ?p", "observed ?p"],
        add=["photographed ?l"],
        doc="photograph the object with the RGB camera",
    ),
    Operator.make(
        "change_depth",
        "",
        add=["submerged"],
        delete=["surfaced"],
        continuous=["depth_m"],
        doc="dive or rise to the operating depth",
    ),
    Operator.make(
        "surface", "", pre=["submerged"], add=["surfaced"], delete=["submerged"], doc="come up to the surface"
    ),
    Operator.make(
        "orbit_arc",
        "?l - landmark ?a - place ?b - place",
        pre=["at ?a", "orbit_next ?l ?a ?b", "submerged"],
        add=["at ?b", "visited ?b", "observed ?b", "checked ?b"],
        delete=["at ?a"],
        continuous=["arc_deg"],
        doc="fly an arc of the orbit around the object, at the standoff radius, the lasers watching the way",
    ),
    Operator.make(
        "get_fix", "", pre=["surfaced"], add=["fixed"], doc="wait at the surface for a GPS fix; reset dead reckoning"
    ),
]

TASKS = [
    CompoundTask("transit_canyon", (), "fly from the canyon's entry to its exit"),
    CompoundTask("leg", (("?a", "place"), ("?b", "place")), "sense, steer, move and verify from a to b"),
    CompoundTask("steer", (("?p", "place"),), "turn toward the next place"),
    CompoundTask("travel", (("?g", "place"),), "reach place g"),
    CompoundTask("go_to_landmark", (("?l", "landmark"),), "reach the place of a landmark"),
    CompoundTask("inspect_object", (("?l", "landmark"),), "approach an object and photograph it"),
    CompoundTask("survey_area", (("?r", "area"),), "lawn-mower survey of an area"),
    CompoundTask("sweep", (("?r", "area"),), "fly the survey lanes in order"),
    CompoundTask("return_home", (), "go back to the start"),
    CompoundTask("orbit", (("?l", "landmark"),), "fly the orbit's arcs around an object"),
    CompoundTask("orbit_photos", (("?l", "landmark"),), "fly the orbit's arcs, photographing the object after each"),
    # one task per kind of goal task (oceanchat.tasks.missions maps a Goal onto these)
    CompoundTask("g_transit", (), "the goal's transit_canyon"),
    CompoundTask("g_go", (("?g", "place"),), "the goal's go_to_landmark / go_to_position / return_home"),
    CompoundTask("g_photo", (("?l", "landmark"), ("?p", "place")), "the goal's take_photo"),
    CompoundTask("g_inspect", (("?l", "landmark"), ("?o", "place")), "the goal's inspect_object: orbit with photos"),
    CompoundTask("g_circle", (("?l", "landmark"), ("?o", "place")), "the goal's circle: orbit N times"),
    CompoundTask("g_survey", (("?r", "area"),), "the goal's survey_area"),
    CompoundTask("g_depth", (), "the goal's change_depth"),
    CompoundTask("g_surface", (), "the goal's surface: come up and get a GPS fix"),
    CompoundTask("g_turn_left", (("?p", "place"),), "the operator's literal turn to port"),
    CompoundTask("g_turn_right", (("?p", "place"),), "the operator's literal turn to starboard"),
    CompoundTask("g_forward", (("?a", "place"), ("?b", "place")), "the operator's literal move forward"),
    CompoundTask("g_look", (("?p", "place"),), "the operator's literal perception"),
    CompoundTask("g_check", (("?p", "place"),), "the operator's literal check"),
]

METHODS = [
    Method.make(
        "transit_done",
        "transit_canyon",
        "?p - place",
        ["at ?p", "canyon_exit ?p"],
        [],
        "the vehicle is at the exit: nothing left to do",
    ),
    Method.make(
        "transit_submerge",
        "transit_canyon",
        "",
        ["surfaced"],
        ["change_depth", "transit_canyon"],
        "dive to the operating depth first",
    ),
    Method.make(
        "transit_leg",
        "transit_canyon",
        "?a - place ?b - place",
        ["at ?a", "submerged", "not canyon_exit ?a", "connected ?a ?b", "not visited ?b"],
        ["leg ?a ?b", "transit_canyon"],
        "one more leg into the unexplored canyon, then the rest",
    ),
    Method.make(
        "leg_sense_act_verify",
        "leg ?a ?b",
        "?a - place ?b - place",
        ["connected ?a ?b"],
        ["perception ?a", "steer ?a", "move_forward ?a ?b", "check ?b"],
        "look before moving; verify after",
    ),
    Method.make(
        "steer_left",
        "steer ?p",
        "?p - place",
        ["bearing_left ?p"],
        ["turn_left ?p"],
        "the next place is to the left",
    ),
    Method.make(
        "steer_right",
        "steer ?p",
        "?p - place",
        ["bearing_right ?p"],
        ["turn_right ?p"],
        "the next place is to the right",
    ),
    Method.make("steer_ahead", "steer ?p", "?p - place", ["bearing_ahead ?p"], [], "the next place is ahead"),
    Method.make(
        "steer_open",
        "steer ?p",
        "?p - place",
        ["not bearing_left ?p", "not bearing_right ?p", "not bearing_ahead ?p"],
        ["turn_left ?p", "turn_right ?p"],
        "side unknown until perceived: the motion planner picks both angles",
    ),
    Method.make("travel_done", "travel ?g", "?g - place", ["at ?g"], [], "already there"),
    Method.make(
        "travel_submerge",
        "travel ?g",
        "?g - place",
        ["surfaced"],
        ["change_depth", "travel ?g"],
        "dive first",
    ),
    Method.make(
        "travel_direct",
        "travel ?g",
        "?g - place ?a - place",
        ["at ?a", "submerged", "connected ?a ?g"],
        ["leg ?a ?g"],
        "one leg to the goal",
    ),
    Method.make(
        "travel_via",
        "travel ?g",
        "?g - place ?a - place ?m - place",
        ["at ?a", "submerged", "connected ?a ?m", "not visited ?m"],
        ["leg ?a ?m", "travel ?g"],
        "through an unvisited place",
    ),
    Method.make(
        "go_to_landmark_place",
        "go_to_landmark ?l",
        "?l - landmark ?p - place",
        ["landmark_at ?l ?p"],
        ["travel ?p"],
        "the landmark's place",
    ),
    Method.make(
        "inspect_approach_photograph",
        "inspect_object ?l",
        "?l - landmark ?p - place",
        ["landmark_at ?l ?p"],
        ["travel ?p", "perception ?p", "take_photo ?l ?p"],
        "approach, look, photograph",
    ),
    Method.make(
        "survey_lawnmower",
        "survey_area ?r",
        "?r - area ?p - place",
        ["survey_start ?r ?p"],
        ["travel ?p", "sweep ?r"],
        "go to the first lane, then sweep",
    ),
    Method.make(
        "sweep_done", "sweep ?r", "?r - area ?p - place", ["at ?p", "survey_end ?r ?p"], [], "last lane flown"
    ),
    Method.make(
        "sweep_lane",
        "sweep ?r",
        "?r - area ?p - place ?q - place",
        ["at ?p", "survey_next ?r ?p ?q"],
        ["leg ?p ?q", "sweep ?r"],
        "fly the next lane",
    ),
    Method.make(
        "return_home_travel", "return_home", "?h - place", ["home ?h"], ["travel ?h"], "home is the start"
    ),
    Method.make("orbit_arc_next", "orbit ?l", "?l - landmark ?a - place ?b - place",
                ["at ?a", "orbit_next ?l ?a ?b"], ["orbit_arc ?l ?a ?b", "orbit ?l"], "one more arc"),
    Method.make("orbit_done", "orbit ?l", "?l - landmark", [], [], "no arc left from here"),
    Method.make("orbit_photos_next", "orbit_photos ?l", "?l - landmark ?a - place ?b - place",
                ["at ?a", "orbit_next ?l ?a ?b"], ["orbit_arc ?l ?a ?b", "take_photo ?l ?b", "orbit_photos ?l"],
                "one more arc, then a photo from the new bearing"),
    Method.make("orbit_photos_done", "orbit_photos ?l", "?l - landmark", [], [], "the orbit is closed"),
    Method.make("g_transit_canyon", "g_transit", "", [], ["transit_canyon"], "the canyon transit"),
    Method.make("g_go_travel", "g_go ?g", "?g - place", [], ["travel ?g"], "reach the place"),
    Method.make("g_photo_here", "g_photo ?l ?p", "?l - landmark ?p - place", ["at ?p", "landmark_at ?l ?p"],
                ["perception ?p", "take_photo ?l ?p"], "in view from here: look, photograph"),
    Method.make("g_photo_approach", "g_photo ?l ?p", "?l - landmark ?p - place", ["landmark_at ?l ?p"],
                ["travel ?p", "perception ?p", "take_photo ?l ?p"], "approach, look, photograph"),
    Method.make("g_inspect_orbit", "g_inspect ?l ?o", "?l - landmark ?o - place", ["orbit_start ?l ?o"],
                ["travel ?o", "perception ?o", "orbit_photos ?l"], "approach the orbit, fly it photographing"),
    Method.make("g_circle_orbit", "g_circle ?l ?o", "?l - landmark ?o - place", ["orbit_start ?l ?o"],
                ["travel ?o", "perception ?o", "orbit ?l"], "approach the orbit, fly it"),
    Method.make("g_survey_area", "g_survey ?r", "?r - area", [], ["survey_area ?r"], "the lawnmower survey"),
    Method.make("g_depth_change", "g_depth", "", [], ["change_depth"], "one depth change"),
    Method.make("g_surface_fix", "g_surface", "", ["submerged"], ["surface", "get_fix"], "come up, get a fix"),
    Method.make("g_surface_already", "g_surface", "", ["surfaced"], ["get_fix"], "already up: get a fix"),
    Method.make("g_turn_left_checked", "g_turn_left ?p", "?p - place", ["at ?p", "submerged"],
                ["perception ?p", "check ?p", "turn_left ?p"], "look, check, turn"),
    Method.make("g_turn_right_checked", "g_turn_right ?p", "?p - place", ["at ?p", "submerged"],
                ["perception ?p", "check ?p", "turn_right ?p"], "look, check, turn"),
    Method.make("g_forward_checked", "g_forward ?a ?b", "?a - place ?b - place",
                ["at ?a", "connected ?a ?b", "submerged"],
                ["perception ?a", "check ?a", "move_forward ?a ?b", "check ?b"], "look, check, move, verify"),
    Method.make("g_forward_dive", "g_forward ?a ?b", "?a - place ?b - place", ["surfaced"],
                ["change_depth", "g_forward ?a ?b"], "at the surface: dive first"),
    Method.make("g_turn_left_dive", "g_turn_left ?p", "?p - place", ["surfaced"],
                ["change_depth", "g_turn_left ?p"], "at the surface: dive first"),
    Method.make("g_turn_right_dive", "g_turn_right ?p", "?p - place", ["surfaced"],
                ["change_depth", "g_turn_right ?p"], "at the surface: dive first"),
    Method.make("g_look_here", "g_look ?p", "?p - place", ["at ?p"], ["perception ?p"], "sense"),
    Method.make("g_check_here", "g_check ?p", "?p - place", ["at ?p"], ["check ?p"], "verify the way ahead"),
]


def auv_domain() -> Domain:
    """The AUV domain (a fresh, immutable object: no global state)."""
    return Domain.build("auv", TYPES, PREDICATES, OPERATORS, TASKS, METHODS)


def _atoms(texts: Sequence[str]) -> frozenset[Atom]:
    return frozenset(atom(t) for t in texts)


def canyon_transit_problem(
    n_legs: int = 5, *, surfaced: bool = False, domain: Domain | None = None
) -> Problem:
    """Transit a canyon cut into ``n_legs`` planning horizons: places p0 (entry) … pN (exit)."""
    if n_legs < 1:
        from oceanchat.core.errors import ParameterRangeError

        raise ParameterRangeError("n_legs", n_legs, 1, None)
    places = [f"p{i}" for i in range(n_legs + 1)]
    init = ["at p0", "visited p0", "checked p0", "home p0", f"canyon_exit {places[-1]}"]
    init += [f"connected {a} {b}" for a, b in itertools.pairwise(places)]
    init.append("surfaced" if surfaced else "submerged")
    return Problem(
        domain or auv_domain(),
        f"canyon-transit-{n_legs}",
        {p: "place" for p in places},
        _atoms(init),
        (TaskCall("transit_canyon"),),
    )


def _open_water(places: Sequence[str]) -> list[str]:
    return [f"connected {a} {b}" for a in places for b in places if a != b]


def survey_problem(n_lanes: int = 4, *, domain: Domain | None = None) -> Problem:
    """Survey area ``area1`` with ``n_lanes`` lawn-mower lanes, then return home."""
    if n_lanes < 1:
        from oceanchat.core.errors import ParameterRangeError

        raise ParameterRangeError("n_lanes", n_lanes, 1, None)
    ends = [f"lane{i}" for i in range(n_lanes + 1)]
    places = ["start", *ends]
    init = [
        "at start",
        "visited start",
        "checked start",
        "home start",
        "submerged",
        f"survey_start area1 {ends[0]}",
        f"survey_end area1 {ends[-1]}",
    ]
    init += [f"survey_next area1 {a} {b}" for a, b in itertools.pairwise(ends)]
    init += _open_water(places)
    objects = {p: "place" for p in places} | {"area1": "area"}
    return Problem(
        domain or auv_domain(),
        f"survey-{n_lanes}",
        objects,
        _atoms(init),
        (call("survey_area area1"), call("return_home")),
    )


def inspect_problem(landmarks: Sequence[str] = ("wreck1",), *, domain: Domain | None = None) -> Problem:
    """Inspect (approach and photograph) each landmark in order, then return home."""
    if not landmarks:
        from oceanchat.core.errors import ConfigError

        raise ConfigError("landmarks", "name at least one landmark to inspect")
    places = ["start", *[f"near_{lm}" for lm in landmarks]]
    init = ["at start", "visited start", "checked start", "home start", "submerged"]
    init += [f"landmark_at {lm} near_{lm}" for lm in landmarks]
    init += _open_water(places)
    objects = {p: "place" for p in places} | {lm: "landmark" for lm in landmarks}
    tasks = (*tuple(call(f"inspect_object {lm}") for lm in landmarks), call("return_home"))
    return Problem(domain or auv_domain(), "inspect", objects, _atoms(init), tasks)
