"""`oceanchat tasks ...`: run the HTN planner on the AUV domain, explain plans, export HDDL."""

from __future__ import annotations

import json
from enum import StrEnum
from pathlib import Path
from typing import Annotated

import typer


class Mission(StrEnum):
    canyon = "canyon"
    survey = "survey"
    inspect = "inspect"


def register(app: typer.Typer) -> None:
    tasks = typer.Typer(help="The HTN task planner: plan, explain, export HDDL.", no_args_is_help=True)
    tasks.command("plan")(plan_cmd)
    tasks.command("hddl")(hddl_cmd)
    app.add_typer(tasks, name="tasks")


MAX_SIZE = 100  # canyon legs or survey lanes: a 100-lane survey plans in ~3 s, 200 lanes time out


def _problem(mission: Mission, size: int, landmarks: list[str], surfaced: bool):
    from oceanchat.core.errors import check_range
    from oceanchat.tasks import canyon_transit_problem, inspect_problem, survey_problem

    check_range("--size", size, 1, MAX_SIZE)
    if mission is Mission.canyon:
        return canyon_transit_problem(size, surfaced=surfaced)
    if mission is Mission.survey:
        return survey_problem(size)
    return inspect_problem(landmarks or ["wreck1"])


def plan_cmd(
    mission: Annotated[Mission, typer.Argument(help="Which mission to plan.")] = Mission.canyon,
    size: Annotated[int, typer.Option(help="Canyon legs or survey lanes.")] = 5,
    landmark: Annotated[list[str], typer.Option(help="Landmark(s) to inspect (repeatable).")] = [],  # noqa: B006
    surfaced: Annotated[bool, typer.Option(help="Start at the surface (canyon).")] = False,
    as_json: Annotated[bool, typer.Option("--json", help="Print the plan, tree and trace as JSON.")] = False,
) -> None:
    """Plan a mission with the HTN planner and show why each action is there."""
    from oceanchat.tasks import plan

    result = plan(_problem(mission, size, landmark, surfaced))
    if as_json:
        typer.echo(json.dumps(result.to_json()))
    else:
        typer.echo(result.explain())
        typer.echo(
            f"\n{result.status}: {len(result.plan)} actions, {result.expansions} expansions, "
            f"{result.time_s * 1e3:.2f} ms"
        )
    if not result.found:
        raise typer.Exit(1)


def hddl_cmd(
    out: Annotated[Path, typer.Argument(help="Folder to write domain.hddl and problem.hddl into.")],
    mission: Annotated[Mission, typer.Option(help="Which mission's problem to export.")] = Mission.canyon,
    size: Annotated[int, typer.Option(help="Canyon legs or survey lanes.")] = 5,
) -> None:
    """Export the AUV domain and a problem as HDDL (for external HTN planners)."""
    from oceanchat.tasks.hddl import domain_to_hddl, problem_to_hddl

    p = _problem(mission, size, [], False)
    out.mkdir(parents=True, exist_ok=True)
    (out / "domain.hddl").write_text(domain_to_hddl(p.domain))
    (out / "problem.hddl").write_text(problem_to_hddl(p))
    typer.echo(f"wrote {out / 'domain.hddl'} and {out / 'problem.hddl'}")
