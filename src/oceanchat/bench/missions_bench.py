"""``oceanchat bench missions``: every kind of mission the operator can say, flown over seeds and pipelines.

The suite is a declarative file (:data:`SUITE_FILE`, ``bench/data/missions.toml``): per mission an
``id``, a ``scenario``, the operator's ``command`` in natural language and the task kinds the offline
interpreter makes of it. Each run interprets the command afresh (the mission *is* the command) and flies
it through the one mission entry point (:func:`oceanchat.bench.canyon_bench.mission_entry`).

The sweep machinery is ``bench canyon``'s (:func:`oceanchat.bench.canyon_bench.run_sweep`): out directory
``--out`` holds ``results.jsonl`` (one line per finished run, appended at once: the mission's summary,
its ``tasks`` included, plus ``mission``, ``scenario``, ``seed``, ``pipeline``, ``backend``, ``command``,
``status``), a re-run skips every (mission, scenario, seed, pipeline, backend) already done, and a run
that raises is recorded with ``status`` "error" (and retried next time). ``report.json`` is written at
the end, and also after Ctrl-C (with ``"interrupted": true``). Each run flies with a run folder (the
evaluator looks for the photos there), kept only with ``--keep-runs``
(``runs/<mission>/<scenario>-seed<seed>-<pipeline>``), else a temporary one removed after the run;
animation frames never.

Per (mission, pipeline) the report gives the statistics of :func:`oceanchat.bench.report.aggregate`
(runs, success rate with its 95 % Wilson interval, collisions, mission time and path length over the
successful runs, planning time mean / median / p95 over all runs), and:

* ``task_failures``: per goal task that was not done or not verified (``summary["tasks"][i]``), counts
  of (index, action, cause, reason); the cause is the task's ``status`` (``failed``, ``skipped``) or
  ``not verified`` for a task done but refused by the evaluator, the reason its ``reason`` (or the
  evaluator's ``verification``) with numbers as ``#``. Runs whose summary has no ``tasks`` contribute
  none (``runs_with_tasks`` says how many had them);
* ``run_failures``: counts of ``"outcome: reason"`` over the runs that did not succeed (numbers as ``#``);
* ``success_unverified``: runs that claim success although a task is not done and verified, or one of the
  operator's limits (``summary["constraints"]``) is not verified (must be 0).
"""

from __future__ import annotations

import json
import re
import tempfile
import time
import tomllib
from collections import Counter
from collections.abc import Callable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass
from importlib import resources
from pathlib import Path
from typing import Annotated, Any

import typer

from oceanchat.bench.canyon_bench import (
    REPORT_FILE,
    RESULTS_FILE,
    ResultsLog,
    RunKey,
    RunSpec,
    executive_mission,
    parse_pipelines,
    run_sweep,
    with_navigation,
)
from oceanchat.bench.executors import Executor, make_executor
from oceanchat.bench.report import (
    aggregate,
    format_collisions,
    format_stats,
    format_success,
    json_safe,
    write_json,
)
from oceanchat.core.errors import ConfigError, check_range

#: Where the suite lives inside the package.
SUITE_FILE = "data/missions.toml"
#: The task kinds the suite must cover (issue 10's table: ``circle`` is circle/orbit N times).
TASK_KINDS = (
    "transit_canyon",
    "go_to_landmark",
    "go_to_position",
    "take_photo",
    "inspect_object",
    "survey_area",
    "circle",
    "change_depth",
    "return_home",
    "surface",
    "turn_left",
    "turn_right",
    "move_forward",
)
DEFAULT_OUT = Path("bench-missions")
RUNS_DIR = "runs"
MAX_SEED = 2**32 - 1
_ID = re.compile(r"^[a-z0-9][a-z0-9-]*$")
_FIELDS = {"id", "scenario", "command", "tasks", "max_time_s", "default", "note"}


@dataclass(frozen=True)
class SuiteMission:
    """One mission of the suite (see the module docstring); ``default`` False: run only when picked by
    ``--missions`` or ``--scenarios``."""

    id: str
    scenario: str
    command: str
    tasks: tuple[str, ...]
    max_time_s: float = 3600.0
    default: bool = True
    note: str = ""


def _known_actions() -> set[str]:
    try:
        from oceanchat.language.goal import COMPOUND_TASKS, PRIMITIVE_ACTIONS
    except ImportError:
        return set(TASK_KINDS)
    return set(PRIMITIVE_ACTIONS) | set(COMPOUND_TASKS)


def _mission(i: int, raw: Any, known: set[str]) -> SuiteMission:
    where = f"missions.toml mission {i + 1}"
    if not isinstance(raw, Mapping):
        raise ConfigError(where, "is not a table")
    extra = sorted(set(raw) - _FIELDS)
    if extra:
        raise ConfigError(where, f"unknown fields {', '.join(extra)}; allowed: {', '.join(sorted(_FIELDS))}")
    for f in ("id", "scenario", "command"):
        if not isinstance(raw.get(f), str) or not raw[f].strip():
            raise ConfigError(where, f"needs a non-empty string {f!r}")
    mid = raw["id"]
    if not _ID.match(mid):
        raise ConfigError(where, f"id {mid!r} must be lower-case letters, digits and dashes")
    where = f"missions.toml mission {mid!r}"
    tasks = raw.get("tasks")
    if not isinstance(tasks, list) or not tasks or not all(isinstance(t, str) for t in tasks):
        raise ConfigError(where, "needs 'tasks', a non-empty list of task kinds")
    unknown = [t for t in tasks if t not in known]
    if unknown:
        raise ConfigError(where, f"unknown task kinds {', '.join(unknown)}; known: {', '.join(sorted(known))}")
    max_time_s = raw.get("max_time_s", 3600.0)
    if isinstance(max_time_s, bool) or not isinstance(max_time_s, int | float):
        raise ConfigError(where, "max_time_s must be a number of seconds")
    check_range(f"{where} max_time_s", float(max_time_s), 1.0, 86_400.0, "s")
    default = raw.get("default", True)
    if not isinstance(default, bool):
        raise ConfigError(where, "default must be true or false")
    note = raw.get("note", "")
    if not isinstance(note, str):
        raise ConfigError(where, "note must be a string")
    return SuiteMission(mid, raw["scenario"], raw["command"], tuple(tasks), float(max_time_s), default, note)


def load_suite(path: str | Path | None = None) -> list[SuiteMission]:
    """The missions of the suite file at ``path`` (default: the packaged :data:`SUITE_FILE`), checked:
    known fields, unique ids, known task kinds (scenario ids are checked when missions are picked)."""
    if path is None:
        data = resources.files("oceanchat.bench").joinpath(SUITE_FILE).read_bytes()
    else:
        data = Path(path).read_bytes()
    try:
        doc = tomllib.loads(data.decode("utf-8"))
    except (tomllib.TOMLDecodeError, UnicodeDecodeError) as exc:
        raise ConfigError("missions.toml", f"not valid TOML: {exc}") from None
    raw = doc.get("missions")
    if not isinstance(raw, list) or not raw:
        raise ConfigError("missions.toml", "needs at least one [[missions]] table")
    known = _known_actions()
    suite = [_mission(i, m, known) for i, m in enumerate(raw)]
    seen: set[str] = set()
    for m in suite:
        if m.id in seen:
            raise ConfigError("missions.toml", f"mission id {m.id!r} appears twice")
        seen.add(m.id)
    return suite


def _names(text: str | None) -> list[str] | None:
    if text is None:
        return None
    return list(dict.fromkeys(x.strip() for x in text.split(",") if x.strip()))


def select_missions(
    suite: Sequence[SuiteMission], missions: str | None = None, scenarios: str | None = None
) -> list[SuiteMission]:
    """The missions to run, in suite order: those named in ``missions`` (comma-separated ids), else every
    mission set in ``scenarios`` (comma-separated scenario ids), else every ``default`` mission; with both,
    the named missions in those scenarios. Unknown ids, unregistered scenarios and empty picks are
    ConfigErrors."""
    from oceanchat.world.scenario import get_scenario

    ids, scs = _names(missions), _names(scenarios)
    if ids is not None and not ids:
        raise ConfigError("--missions", "no mission ids given")
    if scs is not None and not scs:
        raise ConfigError("--scenarios", "no scenario ids given")
    by_id = {m.id: m for m in suite}
    for i in ids or []:
        if i not in by_id:
            raise ConfigError("--missions", f"unknown mission {i!r}; known: {', '.join(by_id)}")
    suite_scenarios = list(dict.fromkeys(m.scenario for m in suite))
    for s in scs or []:
        get_scenario(s)  # an unregistered id is a ScenarioNotFoundError listing the known ones
        if s not in suite_scenarios:
            raise ConfigError(
                "--scenarios", f"no mission of the suite is set in {s!r}; the suite's: {', '.join(suite_scenarios)}"
            )
    if ids is not None:
        picked = [m for m in suite if m.id in ids]
    elif scs is not None:
        picked = list(suite)
    else:
        picked = [m for m in suite if m.default]
    if scs is not None:
        picked = [m for m in picked if m.scenario in scs]
    if not picked:
        raise ConfigError("--missions", f"none of them is set in the scenarios {', '.join(scs or [])}")
    for m in picked:
        get_scenario(m.scenario)  # a suite entry with an unregistered scenario fails before any run
    return picked


def parse_seed_list(text: str) -> list[int]:
    """``--seeds`` text (``0-19``, ``1,4,7``) as seeds (:func:`oceanchat.bench.commands.parse_seeds`),
    each in [0, 2**32 - 1]."""
    from oceanchat.bench.commands import parse_seeds

    seeds = parse_seeds(text)
    for s in seeds:
        check_range("--seeds", s, 0, MAX_SEED)
    return seeds


@dataclass(frozen=True)
class MissionRunSpec(RunSpec):
    """A run of the suite: :class:`RunSpec` plus the ``mission`` id (part of the key) and the run folder
    (``run_dir``, None: none written)."""

    mission: str = ""
    run_dir: str | None = None

    @property
    def key(self) -> RunKey:
        return (self.mission, *super().key)


def mission_record_key(rec: Mapping[str, Any]) -> RunKey:
    """A ``results.jsonl`` record's key: (mission, scenario, seed, pipeline, backend)."""
    return with_navigation(
        (str(rec["mission"]), str(rec["scenario"]), int(rec["seed"]), str(rec["pipeline"]), str(rec["backend"])),
        str(rec.get("navigation") or "auto"))


def suite_mission(spec: MissionRunSpec) -> dict[str, Any]:
    """The real mission function of the sweep: the command flown by ``run_mission``, always with a run
    folder (the evaluator finds the photos there: a photo with no target verifies only by its file):
    ``spec.run_dir``, or a temporary one removed after the run."""
    if spec.run_dir is not None:
        return executive_mission(spec, run_dir=spec.run_dir)
    with tempfile.TemporaryDirectory(prefix="oceanchat-bench-") as tmp:
        return executive_mission(spec, run_dir=Path(tmp) / "run")


def suite_specs(
    missions: Sequence[SuiteMission],
    seeds: Iterable[int],
    pipelines: Sequence[str],
    out_dir: str | Path,
    keep_runs: bool = False,
    max_time_s: float | None = None,
    backend: str = "offline",
) -> list[MissionRunSpec]:
    """Every (seed, mission, pipeline), seed-major (an interrupted sweep has covered every mission);
    ``max_time_s`` overrides each mission's own limit."""
    if not pipelines:
        raise ConfigError("--pipelines", "no pipelines given")
    runs = Path(out_dir) / RUNS_DIR
    return [
        MissionRunSpec(
            scenario=m.scenario,
            seed=int(s),
            pipeline=p,
            backend=backend,
            command=m.command,
            max_time_s=m.max_time_s if max_time_s is None else float(max_time_s),
            mission=m.id,
            run_dir=str(runs / m.id / f"{m.scenario}-seed{int(s)}-{p}") if keep_runs else None,
        )
        for s in seeds
        for m in missions
        for p in pipelines
    ]


def _tasks(rec: Mapping[str, Any]) -> list[Mapping[str, Any]] | None:
    tasks = rec.get("tasks")
    if not isinstance(tasks, list):
        return None
    return [t for t in tasks if isinstance(t, Mapping)]


def _task_ok(task: Mapping[str, Any]) -> bool:
    return task.get("status") == "done" and task.get("verified") is True


_NUMBER = re.compile(r"-?\d+(?:\.\d+)?(?:e-?\d+)?")


def _reason_pattern(text: str) -> str:
    """A reason with its numbers as ``#``, so that one cause over many seeds counts as one."""
    return _NUMBER.sub("#", text)


def task_failures(records: Iterable[Mapping[str, Any]]) -> list[dict[str, Any]]:
    """Counts of the goal tasks not done or not verified over ``records`` (see the module docstring),
    most frequent first: entries with ``index``, ``action``, ``cause``, ``reason`` (the task's
    ``reason``, or for a done task the evaluator's ``verification``, numbers as ``#``), ``example`` (one
    such reason as written) and ``count``."""
    c: Counter[tuple[int, str, str, str]] = Counter()
    example: dict[tuple[int, str, str, str], str] = {}
    for rec in records:
        for i, t in enumerate(_tasks(rec) or []):
            if _task_ok(t):
                continue
            status = t.get("status")
            cause = "not verified" if status == "done" else str(status)
            why = str(t.get("reason") or (t.get("verification") if status == "done" else "") or "")
            k = (i, str(t.get("action")), cause, _reason_pattern(why))
            c[k] += 1
            example.setdefault(k, why)
    return [
        {"index": i, "action": a, "cause": cause, "reason": reason, "example": example[(i, a, cause, reason)],
         "count": n}
        for (i, a, cause, reason), n in sorted(c.items(), key=lambda kv: (-kv[1], kv[0]))
    ]


def run_failures(records: Iterable[Mapping[str, Any]]) -> dict[str, int]:
    """Counts of ``"outcome: reason"`` over the runs that did not succeed (numbers as ``#``, so that one cause
    over many seeds counts once), most frequent first."""
    c = Counter(
        f"{r.get('outcome')}: {_reason_pattern(str(r.get('reason')))}" if r.get("reason") else str(r.get("outcome"))
        for r in records
        if r.get("success") is not True
    )
    return dict(sorted(c.items(), key=lambda kv: (-kv[1], kv[0])))


def aggregate_missions(
    records: Iterable[Mapping[str, Any]], missions: Sequence[SuiteMission], pipelines: Sequence[str]
) -> list[dict[str, Any]]:
    """One entry per (mission, pipeline), missions in the given order, then pipelines: ``mission``,
    ``scenario``, ``command``, ``tasks`` (the kinds), the per-pipeline statistics of
    :func:`oceanchat.bench.report.aggregate` and the failure counts of the module docstring."""
    by: dict[str, list[Mapping[str, Any]]] = {m.id: [] for m in missions}
    for r in records:
        if str(r.get("mission")) in by:
            by[str(r.get("mission"))].append(r)
    out: list[dict[str, Any]] = []
    for m in missions:
        for stats in aggregate(by[m.id], pipelines):
            stats.pop("path_length_ratio", None)  # no oracle for these missions
            recs = [r for r in by[m.id] if r.get("pipeline") == stats["pipeline"]]
            out.append(
                {
                    "mission": m.id,
                    "scenario": m.scenario,
                    "command": m.command,
                    "tasks": list(m.tasks),
                    **stats,
                    "runs_with_tasks": sum(1 for r in recs if _tasks(r) is not None),
                    "task_failures": task_failures(recs),
                    "run_failures": run_failures(recs),
                    "success_unverified": sum(
                        1
                        for r in recs
                        if r.get("success") is True and not (
                            all(_task_ok(t) for t in _tasks(r) or [])
                            and all(c.get("verified") is True for c in r.get("constraints") or []))
                    ),
                }
            )
    return json_safe(out)


def _causes(e: Mapping[str, Any], top: int = 2, width: int = 70) -> str:
    """The most frequent failure causes of an entry as one short text (task failures when the runs
    reported tasks, else the runs' outcomes and reasons)."""
    if e["task_failures"]:
        parts = [
            f"{f['count']}x {f['action']}[{f['index']}] {f['cause']}" + (f": {f['example']}" if f["example"] else "")
            for f in e["task_failures"][:top]
        ]
        more = len(e["task_failures"]) - top
    else:
        parts = [f"{n}x {why}" for why, n in list(e["run_failures"].items())[:top]]
        more = len(e["run_failures"]) - top
    parts = [p if len(p) <= width else p[: width - 3] + "..." for p in parts]
    return "; ".join(parts) + (f" (+{more} more)" if more > 0 else "") if parts else "-"


def render_missions_table(entries: Sequence[Mapping[str, Any]], title: str) -> Any:
    """A rich Table of the per-(mission, pipeline) entries."""
    from rich.table import Table

    t = Table(
        title=title,
        caption="mission s, path m: means over the successful runs; planning s: mean / median / p95 of all runs",
    )
    cols = (
        "mission",
        "pipeline",
        "runs",
        "success [95% CI]",
        "collisions (runs)",
        "mission s",
        "path m",
        "planning s",
        "failure causes",
    )
    for c in cols:
        t.add_column(c, justify="left" if c in ("mission", "pipeline", cols[-1]) else "right", no_wrap=c == "mission")
    for e in entries:
        t.add_row(
            e["mission"],
            e["pipeline"],
            str(e["runs"]),
            format_success(e),
            format_collisions(e),
            format_stats(e["mission_time_s"], ("mean",), ".0f"),
            format_stats(e["path_length_m"], ("mean",), ".0f"),
            format_stats(e["planning_time_s"]),
            _causes(e),
        )
    return t


def run_missions_bench(
    missions: Sequence[SuiteMission],
    seeds: Sequence[int],
    pipelines: Sequence[str],
    out_dir: str | Path = DEFAULT_OUT,
    executor: Executor | None = None,
    mission_fn: Callable[[MissionRunSpec], Mapping[str, Any]] = suite_mission,
    keep_runs: bool = False,
    max_time_s: float | None = None,
    progress: bool = True,
) -> dict[str, Any]:
    """Sweep ``missions`` x ``seeds`` x ``pipelines`` into ``out_dir`` (resumable), aggregate, write
    ``report.json`` and return the report (``report["missions"]``: the entries). A KeyboardInterrupt
    stops the sweep; the report of the runs finished so far is still written and returned with
    ``"interrupted": true``. ``mission_fn``: a picklable function of a :class:`MissionRunSpec`."""
    pipelines = list(dict.fromkeys(pipelines))
    specs = suite_specs(missions, seeds, pipelines, out_dir, keep_runs, max_time_s)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    log = ResultsLog(out / RESULTS_FILE, mission_record_key)
    before = log.load()
    done_before = sum(1 for s in specs if before.get(s.key, {}).get("status") == "done")
    t0 = time.perf_counter()
    interrupted = False
    try:
        run_sweep(specs, out, mission_fn, executor, progress, key=mission_record_key, description="mission runs")
    except KeyboardInterrupt:
        interrupted = True
    wall_s = time.perf_counter() - t0
    have = log.load()
    records = [have[s.key] for s in specs if s.key in have]
    done_now = sum(1 for r in records if r.get("status") == "done")
    ran_now = sum(1 for s in specs if s.key in have and have[s.key] != before.get(s.key))
    report: dict[str, Any] = {
        "settings": {
            "missions": [m.id for m in missions],
            "scenarios": list(dict.fromkeys(m.scenario for m in missions)),
            "seeds": [int(s) for s in seeds],
            "pipelines": pipelines,
            "backend": "offline",
            "max_time_s": max_time_s,
            "keep_runs": keep_runs,
            "executor": getattr(executor, "name", "local") if executor is not None else "local",
            "workers": getattr(executor, "workers", 1) if executor is not None else 1,
        },
        "suite": [{**asdict(m), "tasks": list(m.tasks)} for m in missions],
        "task_kinds": sorted({k for m in missions for k in m.tasks}),
        "missions": aggregate_missions(records, missions, pipelines),
        "interrupted": interrupted,
        "timing": {
            "runs_requested": len(specs),
            "runs_done": done_now,
            "runs_skipped": done_before,
            "runs_now": ran_now,
            "sweep_wall_s": wall_s,
        },
        "errors": [f"{mission_record_key(r)}: {r.get('reason')}" for r in records if r.get("status") == "error"],
        "results_bad_lines": log.bad_lines,
        "files": {"results": str(out / RESULTS_FILE), "report": str(out / REPORT_FILE)},
    }
    if keep_runs:
        report["files"]["runs"] = str(out / RUNS_DIR)
    write_json(out / REPORT_FILE, report)
    return json_safe(report)


def missions_command(
    missions: Annotated[
        str | None, typer.Option(help="Mission ids of the suite, comma-separated; default: every default one.")
    ] = None,
    scenarios: Annotated[
        str | None, typer.Option(help="Only the suite's missions in these scenarios, comma-separated.")
    ] = None,
    seeds: Annotated[str, typer.Option(help="World seeds, e.g. 0-19 or 1,4,7.")] = "0-19",
    pipelines: Annotated[str, typer.Option(help="Pipelines, comma-separated.")] = "ltm,lm,llm",
    workers: Annotated[int | None, typer.Option(help="Worker processes; default: all cores.")] = None,
    out: Annotated[
        Path, typer.Option(help="Out directory (results.jsonl, report.json, runs/); resumable.")
    ] = DEFAULT_OUT,
    keep_runs: Annotated[
        bool, typer.Option("--keep-runs", help="Keep each run's folder (summary, events, trajectory, photos) under runs/.")
    ] = False,
    max_time_s: Annotated[
        float | None, typer.Option(help="Simulated time limit per run (s); default: each mission's own.")
    ] = None,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print the per-(mission, pipeline) entries as JSON only.")
    ] = False,
) -> None:
    """The mission suite (bench/data/missions.toml: every task kind, on the reef, canyons and Juan de
    Fuca) over seeds and pipelines; per (mission, pipeline) the success rate (95 % Wilson CI), collisions,
    per-task failure causes, mission time, path length and planning time; writes results.jsonl
    (resumable) and report.json into --out."""
    from rich.console import Console

    if workers is not None:
        check_range("--workers", workers, 1, 1024)
    if max_time_s is not None:
        check_range("--max-time-s", max_time_s, 1.0, 86_400.0, "s")
    seed_list = parse_seed_list(seeds)
    pipes = parse_pipelines(pipelines)
    picked = select_missions(load_suite(), missions, scenarios)
    if out.exists() and not out.is_dir():
        raise ConfigError("--out", f"{out} exists and is not a directory")
    ex = make_executor("local", workers)
    try:
        report = run_missions_bench(
            picked, seed_list, pipes, out, ex, keep_runs=keep_runs, max_time_s=max_time_s, progress=True
        )
    finally:
        ex.close()
    err = Console(stderr=True)
    if as_json:
        typer.echo(json.dumps(report["missions"], allow_nan=False))
    else:
        c = Console()
        c.print(render_missions_table(report["missions"], f"oceanchat bench missions (seeds {seeds})"))
        tm = report["timing"]
        c.print(
            f"{tm['runs_now']} runs now, {tm['runs_skipped']} already done, in {tm['sweep_wall_s']:.1f} s. "
            f"Files: {report['files']['report']}, {report['files']['results']}"
        )
        if report["errors"]:
            c.print(f"[red]{len(report['errors'])} runs raised[/red]; first: {report['errors'][0]}")
    if report["interrupted"]:
        err.print(
            f"interrupted: {report['timing']['runs_done']} finished runs are kept in {report['files']['results']} "
            f"and reported in {report['files']['report']}; run the same command again to resume."
        )
        raise typer.Exit(130)
