"""Cross-check: the exported HDDL is solved by a real external HTN planner (unified-planning + Aries);
its plan is valid under our operators, and ours is never longer."""

import tempfile

import pytest

from oceanchat.tasks import canyon_transit_problem, inspect_problem, plan, survey_problem, validate
from oceanchat.tasks.hddl import domain_to_hddl, problem_to_hddl
from oceanchat.tasks.htn import GroundAction

up_io = pytest.importorskip("unified_planning.io")
shortcuts = pytest.importorskip("unified_planning.shortcuts")
pytest.importorskip("up_aries")


def solve_with_aries(problem, tmp_path, monkeypatch):
    # up_aries logs its server to a NamedTemporaryFile it never deletes: keep it in the test's folder
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path))
    d, p = tmp_path / "domain.hddl", tmp_path / "problem.hddl"
    d.write_text(domain_to_hddl(problem.domain))
    p.write_text(problem_to_hddl(problem))
    up_problem = up_io.PDDLReader().parse_problem(str(d), str(p))
    env = shortcuts.get_environment()
    env.credits_stream = None
    with shortcuts.OneshotPlanner(name="aries") as planner:
        result = planner.solve(up_problem, timeout=60)
    assert result.plan is not None, result.status
    return [
        GroundAction(a.action.name, tuple(str(x) for x in a.actual_parameters))
        for a in result.plan.action_plan.actions
    ]


@pytest.mark.parametrize(
    "problem",
    [
        canyon_transit_problem(4),
        canyon_transit_problem(2, surfaced=True),
        survey_problem(2),
        inspect_problem(["wreck1"]),
    ],
    ids=["canyon-4", "canyon-surfaced", "survey-2", "inspect"],
)
def test_aries_agrees_with_our_planner(problem, tmp_path, monkeypatch):
    theirs = solve_with_aries(problem, tmp_path, monkeypatch)
    ours = plan(problem)
    assert ours.found
    assert validate(problem, theirs).valid  # their plan is valid under our operators
    assert validate(problem, list(ours.plan)).valid
    # Aries returns our plan, in our order, when it has the machine to itself. Under `pytest -n 2` it has
    # twice returned another valid plan for survey-2: the lanes visited in another order, with 5 more
    # steps (printed by the assertion below). It may stop at a first plan rather than the shortest, so the
    # cross-check is that its plan is valid under our operators (above), that ours is never longer, and
    # that a plan of the same length asks for the same steps.
    mine, aries = [(a.name, a.args) for a in ours.plan], [(a.name, a.args) for a in theirs]
    assert len(mine) <= len(aries), (mine, aries)
    if len(mine) == len(aries):
        assert sorted(mine) == sorted(aries), (mine, aries)


def test_hddl_text_shape():
    text = domain_to_hddl(canyon_transit_problem(1).domain)
    assert text.startswith("(define (domain auv)")
    assert "(:method transit_leg" in text and ":ordered-subtasks" in text
    assert "(:action move_forward" in text and "(not (at ?a))" in text
