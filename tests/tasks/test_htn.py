"""The HTN planner and the AUV domain."""

import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.tasks import (
    DomainError,
    GroundAction,
    PlanStatus,
    auv_domain,
    canyon_transit_problem,
    inspect_problem,
    plan,
    survey_problem,
    validate,
)
from oceanchat.tasks.htn import Atom, CompoundTask, Domain, Method, Operator, Problem, TaskCall, atom


def names(result):
    return [a.name for a in result.plan]


def test_canyon_transit_is_the_papers_sense_act_verify_sequence():
    r = plan(canyon_transit_problem(3))
    assert r.status is PlanStatus.FOUND
    leg = ["perception", "turn_left", "turn_right", "move_forward", "check"]
    assert names(r) == leg * 3
    assert r.plan[3] == GroundAction("move_forward", ("p0", "p1"), ("distance_m",))
    assert r.plan[1].continuous == ("angle_deg",)


def test_known_bearing_gives_a_single_turn():
    p = canyon_transit_problem(2)
    p = Problem(
        p.domain, p.name, p.objects, p.init | {atom("bearing_right p0"), atom("bearing_ahead p1")}, p.tasks
    )
    r = plan(p)
    assert names(r) == [
        "perception",
        "turn_right",
        "move_forward",
        "check",
        "perception",
        "move_forward",
        "check",
    ]


def test_surfaced_vehicle_dives_first():
    r = plan(canyon_transit_problem(1, surfaced=True))
    assert names(r)[0] == "change_depth"


def test_inspect_photographs_then_returns_home():
    r = plan(inspect_problem(["wreck1", "reef_a"]))
    assert r.found
    photos = [a for a in r.plan if a.name == "take_photo"]
    assert [a.args[0] for a in photos] == ["wreck1", "reef_a"]
    final = validate(inspect_problem(["wreck1", "reef_a"]), r.plan).final_state
    assert Atom("at", ("start",)) in final and Atom("photographed", ("reef_a",)) in final


def test_survey_flies_every_lane_in_order():
    r = plan(survey_problem(4))
    moves = [a.args for a in r.plan if a.name == "move_forward"]
    assert moves[:5] == [
        ("start", "lane0"),
        ("lane0", "lane1"),
        ("lane1", "lane2"),
        ("lane2", "lane3"),
        ("lane3", "lane4"),
    ]
    assert moves[-1] == ("lane4", "start")


def test_failure_trace_names_the_blocking_precondition():
    p = canyon_transit_problem(2)
    broken = Problem(p.domain, p.name, p.objects, p.init - {atom("connected p1 p2")}, p.tasks)
    r = plan(broken)
    assert r.status is PlanStatus.NO_PLAN
    assert r.plan == ()
    assert any("transit_leg blocked by connected p1" in t or "connected(p1" in t for t in r.trace), r.trace
    assert "status: no_plan" in r.explain()


def test_budgets_stop_the_search():
    r = plan(canyon_transit_problem(30), max_expansions=10)
    assert r.status is PlanStatus.NODE_BUDGET_EXCEEDED
    with pytest.raises(ConfigError):
        plan(canyon_transit_problem(2), max_expansions=0)


def test_infinite_recursion_is_bounded():
    # A task whose only method calls itself: the planner must give up, not recurse forever.
    d = Domain.build(
        "loop",
        {},
        {"p": ""},
        [Operator.make("noop", add=["p"])],
        [CompoundTask("forever", ())],
        [Method.make("again", "forever", "", [], ["noop", "forever"])],
    )
    pr = Problem(d, "loop", {}, frozenset(), (TaskCall("forever"),))
    r = plan(pr, max_expansions=5000, time_limit_s=2.0)
    assert r.status in (PlanStatus.NODE_BUDGET_EXCEEDED, PlanStatus.TIMEOUT)


def test_domain_errors_are_typed_and_named():
    with pytest.raises(DomainError, match="has no method"):
        Domain.build("d", {}, {"p": ""}, [], [CompoundTask("orphan", ())], [])
    with pytest.raises(DomainError, match="unknown predicate"):
        Domain.build("d", {}, {}, [Operator.make("a", pre=["q"])], [], [])
    with pytest.raises(DomainError, match="undeclared object"):
        p = canyon_transit_problem(1)
        Problem(p.domain, "x", p.objects, p.init | {atom("at nowhere")}, p.tasks)
    with pytest.raises(ParameterRangeError):
        canyon_transit_problem(0)


def test_validator_reports_first_violated_precondition():
    p = canyon_transit_problem(2)
    bad = [GroundAction("move_forward", ("p0", "p1"))]  # no perception first
    v = validate(p, bad)
    assert not v.valid and v.failed_index == 0
    assert "observed(p0) is false" in v.reason
    assert not validate(p, [GroundAction("fly", ())]).valid
    assert not validate(p, [GroundAction("check", ("wreck",))]).valid


def test_explanation_tree_covers_every_action():
    r = plan(canyon_transit_problem(2))
    text = r.explain()
    assert "transit_canyon()  [method transit_leg]" in text
    action_nodes = [n for n in r.tree if n.method is None]
    assert len(action_nodes) == len(r.plan)
    js = r.to_json()
    assert js["status"] == "found" and len(js["plan"]) == len(r.plan)


problems = st.one_of(
    st.builds(lambda n, s: canyon_transit_problem(n, surfaced=s), st.integers(1, 12), st.booleans()),
    st.builds(survey_problem, st.integers(1, 6)),
    st.builds(
        inspect_problem,
        st.lists(
            st.sampled_from(["wreck1", "reef_a", "reef_b", "glider", "warship"]),
            min_size=1,
            max_size=4,
            unique=True,
        ),
    ),
)


@settings(max_examples=60, deadline=None)
@given(problems, st.data())
def test_every_returned_plan_passes_the_validator(problem, data):
    # Random bearing knowledge changes which steer method applies, never soundness.
    places = problem.objects_of("place")
    extra = data.draw(
        st.sets(
            st.builds(
                lambda k, p: atom(f"{k} {p}"),
                st.sampled_from(["bearing_left", "bearing_right", "bearing_ahead"]),
                st.sampled_from(places),
            ),
            max_size=4,
        )
    )
    problem = Problem(problem.domain, problem.name, problem.objects, problem.init | extra, problem.tasks)
    r = plan(problem)
    assert r.found
    assert validate(problem, r.plan).valid


@settings(max_examples=40, deadline=None)
@given(st.integers(1, 8), st.data())
def test_removing_a_link_never_yields_an_invalid_plan(n, data):
    p = canyon_transit_problem(n)
    links = sorted(a for a in p.init if a.predicate == "connected")
    drop = data.draw(st.sampled_from(links))
    broken = Problem(p.domain, p.name, p.objects, p.init - {drop}, p.tasks)
    r = plan(broken)
    assert r.status is PlanStatus.NO_PLAN  # the chain is the only way to the exit


def test_domain_is_a_fresh_value():
    assert auv_domain() == auv_domain()
