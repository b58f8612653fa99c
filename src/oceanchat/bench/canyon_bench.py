"""``oceanchat bench canyon``: the paper's canyon experiment (Fig. 6) at scale.

Every pipeline (``ltm``, ``lm``, ``llm``) flies every seed of a canyon scenario through
``oceanchat.executive.run_mission``; the runs are spread over an executor (local worker processes or
Ray, :mod:`oceanchat.bench.executors`) and reported per pipeline (:mod:`oceanchat.bench.report`):
success rate with a Wilson 95 % interval, planning computation time, mission time, path length against
the oracle path on the fully known map (:mod:`oceanchat.bench.oracle`), replans and collisions.

Out directory (``--out``):

* ``results.jsonl`` - one line per finished run, appended (line buffered, flushed) the moment it
  finishes: the mission summary plus ``scenario``, ``seed``, ``pipeline``, ``backend``, ``command``,
  ``max_time_s`` and ``status`` (``"done"``, or ``"error"`` when the mission function raised: the run
  counts as a failure and is retried by the next sweep over the same directory). A re-run skips every
  (scenario, seed, pipeline, backend) already done, so an interrupted sweep loses nothing but the
  runs in flight. A torn last line (a kill during the write) is ignored.
* ``oracle.jsonl`` - the oracle path per (scenario, seed, margin, resolution), computed once.
* ``report.json`` - settings, the per-pipeline entries and the timings of this invocation.
* ``fig6.png`` - success rate and computation time per pipeline, with error bars.

The runner takes the mission function as a parameter (:data:`MissionFn`: a picklable callable from a
:class:`RunSpec` to a summary mapping); :func:`executive_mission` is the real one.
"""

from __future__ import annotations

import functools
import json
import time
import traceback
from collections.abc import Callable, Hashable, Iterable, Mapping, Sequence
from dataclasses import asdict, dataclass, field
from pathlib import Path
from typing import IO, Annotated, Any, TypeVar

import typer

from oceanchat.bench.executors import EXECUTORS, Executor, make_executor
from oceanchat.bench.oracle import ORACLE_FILE, OracleCache, OracleResult, OracleSpec, compute_oracle
from oceanchat.bench.report import aggregate, json_safe, plot_fig6, render_table, write_json
from oceanchat.core.errors import ConfigError, check_range

DEFAULT_PIPELINES = ("ltm", "lm", "llm")
DEFAULT_COMMAND = "navigate through the canyon"
RESULTS_FILE = "results.jsonl"
REPORT_FILE = "report.json"
FIGURE_FILE = "fig6.png"
SUMMARY_FIELDS = (
    "outcome",
    "success",
    "planning_time_s",
    "sim_time_s",
    "mission_time_s",
    "wall_time_s",
    "path_length_m",
    "replans",
    "collisions",
    "reason",
)
# Fields measured on the wall clock: they differ between two runs of the same mission.
WALL_CLOCK_FIELDS = ("planning_time_s", "wall_time_s", "bench_wall_s")

# (scenario, seed, pipeline, backend) here; a RunSpec subclass may key its runs by more fields.
RunKey = tuple[str | int, ...]


@dataclass(frozen=True)
class RunSpec:
    """One mission run of the sweep: ``pipeline`` flies ``scenario`` world ``seed`` with the language
    ``backend`` given ``command``, for at most ``max_time_s`` simulated seconds."""

    scenario: str
    seed: int
    pipeline: str
    backend: str = "offline"
    command: str = DEFAULT_COMMAND
    max_time_s: float = 3600.0
    navigation: str = "auto"
    """The vehicle's navigation mode (:data:`oceanchat.harness.mission.NAVIGATION_MODES`)."""

    def __post_init__(self) -> None:
        check_range("max_time_s", self.max_time_s, 1e-3, 1e7, "s")

    @property
    def key(self) -> RunKey:
        return with_navigation((self.scenario, int(self.seed), self.pipeline, self.backend), self.navigation)


MissionFn = Callable[[RunSpec], Mapping[str, Any]]
SpecT = TypeVar("SpecT", bound=RunSpec)


def mission_entry() -> tuple[Any, Any]:
    """``(MissionConfig, run_mission)``: the one mission entry point every bench calls
    (:mod:`oceanchat.harness.mission`)."""
    from oceanchat.harness.mission import MissionConfig, run_mission

    return MissionConfig, run_mission


def executive_mission(spec: RunSpec, run_dir: str | Path | None = None) -> dict[str, Any]:
    """The real mission: ``run_mission`` (:func:`mission_entry`) on ``spec``, with no animation frames
    and a run folder only when ``run_dir`` is given; returns its ``summary``."""
    mission_config, run_mission = mission_entry()
    cfg = mission_config(
        scenario=spec.scenario,
        seed=int(spec.seed),
        pipeline=spec.pipeline,
        backend=spec.backend,
        command=spec.command,
        max_time_s=float(spec.max_time_s),
        run_dir=run_dir,
        record_frames=False,
        navigation=spec.navigation,
    )
    return dict(run_mission(cfg).summary)


def executive_margin_m() -> float:
    """The executive's planning safety margin (m), which the oracle path keeps too; 5 m if the executive
    does not say."""
    try:
        from oceanchat.executive.pipelines import ExecutiveConfig

        return float(ExecutiveConfig().margin_m)
    except (ImportError, AttributeError, TypeError):
        return 5.0


def run_one(mission_fn: Callable[[SpecT], Mapping[str, Any]], spec: SpecT) -> dict[str, Any]:
    """Run one mission and return its record (see the module docstring). An exception of the mission
    function becomes a record with ``status`` "error", ``success`` False and the reason; KeyboardInterrupt
    and SystemExit propagate."""
    t0 = time.perf_counter()
    rec: dict[str, Any] = {f: None for f in SUMMARY_FIELDS}
    try:
        summary = dict(mission_fn(spec))
        rec.update(summary)
        rec["status"] = "done"
    except Exception as exc:  # a crashing run is a failed run, not a lost sweep
        tb = traceback.format_exception_only(type(exc), exc)
        rec.update(outcome="error", success=False, reason="".join(tb).strip())
        rec["status"] = "error"
    rec.update(asdict(spec))
    rec["seed"] = int(spec.seed)
    rec["success"] = bool(rec.get("success"))
    rec["bench_wall_s"] = time.perf_counter() - t0
    return json_safe(rec)


def worker_death_record(spec: RunSpec, exc: BaseException) -> dict[str, Any]:
    """The record of a run whose worker process died under it (killed by the OOM killer, a crash): a
    failed run with ``status`` "error" (retried by the next sweep over the same out directory)."""
    rec: dict[str, Any] = {f: None for f in SUMMARY_FIELDS}
    rec.update(asdict(spec))
    rec.update(
        outcome="error",
        success=False,
        status="error",
        seed=int(spec.seed),
        reason=f"the worker process died during the run (out of memory?): {type(exc).__name__}: {exc}",
    )
    return rec


def with_navigation(key: RunKey, navigation: str) -> RunKey:
    """A run's key, with its navigation mode appended where it is not the default ``auto`` (so the keys
    of results written before there were modes stay as they were)."""
    return key if navigation == "auto" else (*key, navigation)


def record_key(rec: Mapping[str, Any]) -> RunKey:
    return with_navigation((str(rec["scenario"]), int(rec["seed"]), str(rec["pipeline"]), str(rec["backend"])),
                           str(rec.get("navigation") or "auto"))


class ResultsLog:
    """``results.jsonl``: run records, appended one line per finished run (line buffered + flushed).

    :meth:`load` reads the records back, later lines for a key replacing earlier ones; lines that do
    not parse (a torn last line) are counted in ``bad_lines`` and ignored. ``key``: a record's run key
    (default :func:`record_key`).
    """

    def __init__(self, path: str | Path, key: Callable[[Mapping[str, Any]], Hashable] = record_key) -> None:
        self.path = Path(path)
        self.key = key
        self.bad_lines = 0
        self._f: IO[str] | None = None

    def load(self) -> dict[Any, dict[str, Any]]:
        out: dict[Any, dict[str, Any]] = {}
        self.bad_lines = 0
        if not self.path.exists():
            return out
        for line in self.path.read_text(encoding="utf-8").splitlines():
            if not line.strip():
                continue
            try:
                rec = json.loads(line)
                key = self.key(rec)
            except (json.JSONDecodeError, KeyError, TypeError, ValueError):
                self.bad_lines += 1
                continue
            out[key] = rec
        return out

    def append(self, rec: Mapping[str, Any]) -> None:
        if self._f is None:
            self.path.parent.mkdir(parents=True, exist_ok=True)
            needs_nl = self.path.exists() and self.path.stat().st_size > 0 and not self._ends_with_newline()
            self._f = self.path.open("a", encoding="utf-8", buffering=1)
            if needs_nl:  # a torn last line must not swallow the next record
                self._f.write("\n")
        self._f.write(json.dumps(json_safe(rec), allow_nan=False) + "\n")
        self._f.flush()

    def _ends_with_newline(self) -> bool:
        with self.path.open("rb") as f:
            f.seek(-1, 2)
            return f.read(1) == b"\n"

    def close(self) -> None:
        if self._f is not None:
            self._f.close()
            self._f = None


def sweep_specs(
    scenario: str,
    seeds: Iterable[int],
    pipelines: Sequence[str],
    backend: str = "offline",
    command: str = DEFAULT_COMMAND,
    max_time_s: float = 3600.0,
    navigation: str = "auto",
) -> list[RunSpec]:
    """Every (seed, pipeline) of the sweep, seed-major."""
    if not pipelines:
        raise ConfigError("--pipelines", "no pipelines given")
    return [RunSpec(scenario, int(s), p, backend, command, max_time_s, navigation) for s in seeds for p in pipelines]


@dataclass
class SweepResult:
    """What :func:`run_sweep` did: ``records`` of every requested run (done now or before), how many
    ran now (``ran``), were skipped as already done (``skipped``), and the sweep's wall time."""

    records: list[dict[str, Any]]
    ran: int
    skipped: int
    wall_s: float
    bad_lines: int = 0
    errors: list[str] = field(default_factory=list)


def _progress(enabled: bool, total: int, description: str) -> Any:
    from rich.console import Console
    from rich.progress import (
        BarColumn,
        MofNCompleteColumn,
        Progress,
        TextColumn,
        TimeElapsedColumn,
        TimeRemainingColumn,
    )

    prog = Progress(
        TextColumn("{task.description}"),
        BarColumn(),
        MofNCompleteColumn(),
        TimeElapsedColumn(),
        TimeRemainingColumn(),
        console=Console(stderr=True),
        disable=not enabled,
        transient=False,
        auto_refresh=False,  # no refresh thread: worker processes may be forked while it is shown
    )
    task = prog.add_task(description, total=total)
    return prog, task


def run_sweep(
    specs: Sequence[SpecT],
    out_dir: str | Path,
    mission_fn: Callable[[SpecT], Mapping[str, Any]] = executive_mission,
    executor: Executor | None = None,
    progress: bool = True,
    key: Callable[[Mapping[str, Any]], Hashable] = record_key,
    description: str = "canyon runs",
) -> SweepResult:
    """Run every spec not already done in ``out_dir/results.jsonl``, appending each record the moment it
    finishes, and return all the requested records (earlier and new).

    ``mission_fn`` must be picklable for a multi-process or Ray executor; ``executor`` defaults to one
    local process (in this process). Interrupting (Ctrl-C) loses only the runs in flight. ``key`` is a
    record's run key, equal to its spec's ``key`` (specs of a :class:`RunSpec` subclass with more key
    fields pass theirs); ``description`` labels the progress bar.
    """
    t0 = time.perf_counter()
    log = ResultsLog(Path(out_dir) / RESULTS_FILE, key)
    have = log.load()
    keys = [s.key for s in specs]
    if len(set(keys)) != len(keys):
        raise ConfigError("--seeds", "the sweep lists the same (scenario, seed, pipeline, backend) twice")
    todo = [s for s in specs if have.get(s.key, {}).get("status") != "done"]
    ex = executor if executor is not None else make_executor("local", 1)
    fn = functools.partial(run_one, mission_fn)
    prog, task = _progress(progress, len(specs), description)
    prog.update(task, completed=len(specs) - len(todo))
    errors: list[str] = []
    try:
        with prog:
            for rec in ex.map_unordered(fn, todo, on_worker_death=worker_death_record):
                log.append(rec)
                have[key(rec)] = rec
                if rec.get("status") == "error":
                    errors.append(f"{key(rec)}: {rec.get('reason')}")
                prog.advance(task)
                prog.refresh()
    finally:
        log.close()
    return SweepResult(
        records=[have[k] for k in keys if k in have],
        ran=len(todo),
        skipped=len(specs) - len(todo),
        wall_s=time.perf_counter() - t0,
        bad_lines=log.bad_lines,
        errors=errors,
    )


def oracle_lengths(
    scenario: str,
    seeds: Iterable[int],
    out_dir: str | Path,
    executor: Executor | None = None,
    margin_m: float = 4.0,
    resolution_m: float = 2.0,
    oracle_fn: Callable[[OracleSpec], OracleResult] = compute_oracle,
    progress: bool = True,
) -> dict[int, OracleResult]:
    """Oracle path per seed of ``scenario`` (computing, on ``executor``, only those missing from
    ``out_dir/oracle.jsonl``, and caching them there)."""
    cache = OracleCache(Path(out_dir) / ORACLE_FILE)
    specs = [OracleSpec(scenario, int(s), margin_m, resolution_m) for s in seeds]
    todo = cache.missing(specs)
    if todo:
        ex = executor if executor is not None else make_executor("local", 1)
        prog, task = _progress(progress, len(todo), "oracle paths")
        with prog:
            for res in ex.map_unordered(oracle_fn, todo):
                cache.put(res)
                prog.advance(task)
                prog.refresh()
    out: dict[int, OracleResult] = {}
    for s in specs:
        r = cache.get(s)
        if r is not None:
            out[s.seed] = r
    return out


def run_canyon_bench(
    scenario: str = "canyon-v0",
    seeds: Sequence[int] = tuple(range(100)),
    pipelines: Sequence[str] = DEFAULT_PIPELINES,
    out_dir: str | Path = "bench-canyon",
    executor: Executor | None = None,
    mission_fn: MissionFn = executive_mission,
    backend: str = "offline",
    command: str = DEFAULT_COMMAND,
    max_time_s: float = 3600.0,
    oracle: bool = True,
    margin_m: float | None = None,
    figure: bool = True,
    progress: bool = True,
    oracle_fn: Callable[[OracleSpec], OracleResult] = compute_oracle,
    navigation: str = "auto",
) -> dict[str, Any]:
    """The whole experiment: sweep, oracle, aggregation; writes ``report.json`` and ``fig6.png`` into
    ``out_dir`` and returns the report dict (``report["pipelines"]`` is the per-pipeline list)."""
    pipelines = list(dict.fromkeys(pipelines))
    if margin_m is None:
        margin_m = executive_margin_m()
    specs = sweep_specs(scenario, seeds, pipelines, backend, command, max_time_s, navigation)
    out = Path(out_dir)
    out.mkdir(parents=True, exist_ok=True)
    t0 = time.perf_counter()
    sweep = run_sweep(specs, out, mission_fn, executor, progress)
    t1 = time.perf_counter()
    oracles: dict[int, OracleResult] = {}
    if oracle:
        oracles = oracle_lengths(
            scenario, seeds, out, executor, margin_m, oracle_fn=oracle_fn, progress=progress
        )
    t2 = time.perf_counter()
    oracle_m = {(scenario, s): r.path_length_m for s, r in oracles.items()}
    entries = aggregate(sweep.records, pipelines, oracle_m)
    report: dict[str, Any] = {
        "settings": {
            "scenario": scenario,
            "seeds": [int(s) for s in seeds],
            "pipelines": pipelines,
            "backend": backend,
            "command": command,
            "max_time_s": max_time_s,
            "navigation": navigation,
            "oracle_margin_m": margin_m if oracle else None,
            "executor": getattr(executor, "name", "local") if executor is not None else "local",
            "workers": getattr(executor, "workers", 1) if executor is not None else 1,
        },
        "pipelines": entries,
        "oracle": {
            "worlds": len(oracles),
            "status": _count(r.status for r in oracles.values()),
            "path_length_m": [
                {"seed": s, "path_length_m": r.path_length_m, "status": r.status} for s, r in oracles.items()
            ],
        },
        "timing": {
            "runs_now": sweep.ran,
            "runs_skipped": sweep.skipped,
            "sweep_wall_s": t1 - t0,
            "oracle_wall_s": t2 - t1,
            "wall_s_per_run_now": (t1 - t0) / sweep.ran if sweep.ran else None,
        },
        "errors": sweep.errors,
        "results_bad_lines": sweep.bad_lines,
        "files": {"results": str(out / RESULTS_FILE), "oracle": str(out / ORACLE_FILE)},
    }
    if figure:
        plot_fig6(entries, out / FIGURE_FILE, title=f"{scenario}, {len(list(seeds))} seeds")
        report["files"]["figure"] = str(out / FIGURE_FILE)
    report["files"]["report"] = str(out / REPORT_FILE)
    write_json(out / REPORT_FILE, report)
    return json_safe(report)


def _count(xs: Iterable[str]) -> dict[str, int]:
    c: dict[str, int] = {}
    for x in xs:
        c[x] = c.get(x, 0) + 1
    return c


def parse_pipelines(text: str) -> list[str]:
    """'ltm,lm,llm' -> ['ltm', 'lm', 'llm'], checked against ``oceanchat.executive.PIPELINES`` when the
    executive is importable (else against the paper's three)."""
    try:
        from oceanchat.executive import PIPELINES as known_pipelines
    except ImportError:
        known_pipelines = DEFAULT_PIPELINES
    names = [p.strip() for p in text.split(",") if p.strip()]
    if not names:
        raise ConfigError("--pipelines", "no pipelines given; known: " + ", ".join(known_pipelines))
    for p in names:
        if p not in known_pipelines:
            raise ConfigError("--pipelines", f"unknown pipeline {p!r}; known: {', '.join(known_pipelines)}")
    return names


BENCH_BACKENDS = ("offline", "openai")  # `replay` needs a recorded file, which the bench does not take


def check_bench_scenario(scenario: str) -> None:
    """A registered scenario the bench can fly: a world with a canyon entry and exit to transit (the
    schema's rule for `vehicle.start = "entry"`). Raises ConfigError before any run."""
    from oceanchat.world.scenario import DemFileWorld, get_scenario, list_scenarios

    def has_route(spec: Any) -> bool:
        w = spec.world
        return w.kind in ("procedural_canyon", "real_bathymetry") or (
            isinstance(w, DemFileWorld) and w.entry_ne_m is not None
        )

    spec = get_scenario(scenario)  # an unknown id: ScenarioNotFoundError, listing the known ones
    if not has_route(spec):
        flyable = ", ".join(s.id for s in list_scenarios() if has_route(s))
        raise ConfigError("--scenario", f"{scenario} ({spec.world.kind} world) has no canyon entry and exit to "
                                        f"fly between; the bench flies canyon transits: pick one of {flyable}")


def write_interrupted_report(out: Path, scenario: str, seeds: Sequence[int], pipelines: Sequence[str],
                             backend: str, command: str, max_time_s: float) -> tuple[int, Path]:
    """After Ctrl-C: ``report.json`` over the runs of this sweep finished so far (``interrupted``: true,
    no oracle path lengths). Returns (finished runs, report path)."""
    specs = sweep_specs(scenario, seeds, list(dict.fromkeys(pipelines)), backend, command, max_time_s)
    log = ResultsLog(out / RESULTS_FILE)
    have = log.load()
    records = [have[s.key] for s in specs if s.key in have and have[s.key].get("status") == "done"]
    report = {
        "interrupted": True,
        "settings": {"scenario": scenario, "seeds": [int(x) for x in seeds], "pipelines": list(pipelines),
                     "backend": backend, "command": command, "max_time_s": max_time_s},
        "runs_done": len(records),
        "runs_requested": len(specs),
        "pipelines": aggregate(records, list(dict.fromkeys(pipelines)), {}),
        "results_bad_lines": log.bad_lines,
        "files": {"results": str(out / RESULTS_FILE), "report": str(out / REPORT_FILE)},
    }
    out.mkdir(parents=True, exist_ok=True)
    write_json(out / REPORT_FILE, json_safe(report))
    return len(records), out / REPORT_FILE


def canyon_command(
    scenario: Annotated[str, typer.Option(help="Canyon scenario id.")] = "canyon-v0",
    seeds: Annotated[str, typer.Option(help="World seeds, e.g. 0-99 or 1,4,7.")] = "0-99",
    pipelines: Annotated[str, typer.Option(help="Pipelines, comma-separated.")] = "ltm,lm,llm",
    workers: Annotated[
        int | None, typer.Option(help="Worker processes (local) or CPUs of a local Ray; default: all cores.")
    ] = None,
    executor: Annotated[str, typer.Option(help="Where runs execute: local or ray.")] = "local",
    address: Annotated[
        str | None, typer.Option(help="Ray cluster address (e.g. auto or ray://host:10001).")
    ] = None,
    out: Annotated[
        Path, typer.Option(help="Out directory (results.jsonl, oracle, report, figure); resumable.")
    ] = Path("bench-canyon"),
    backend: Annotated[str, typer.Option(help="Language backend of the missions.")] = "offline",
    command: Annotated[str, typer.Option(help="The operator's command.")] = DEFAULT_COMMAND,
    max_time_s: Annotated[float, typer.Option(help="Simulated time limit per mission (s).")] = 3600.0,
    margin_m: Annotated[
        float | None, typer.Option(help="Safety margin of the oracle path (m); default: the executive's.")
    ] = None,
    oracle: Annotated[bool, typer.Option(help="Compute path length against the oracle path.")] = True,
    as_json: Annotated[
        bool, typer.Option("--json", help="Print the per-pipeline entries as JSON only.")
    ] = False,
    navigation: Annotated[
        str, typer.Option(help="Navigation: auto (aided when the sensors declare errors), dead-reckoning or aided.")
    ] = "auto",
) -> None:
    """The paper's canyon experiment: every pipeline on every seed; per pipeline the success rate (95 %
    Wilson CI), planning computation time, mission time, path length against the oracle path, replans
    and collisions; writes results.jsonl (resumable), report.json and fig6.png into --out."""
    from rich.console import Console

    if executor not in EXECUTORS:
        raise ConfigError("--executor", f"unknown executor {executor!r}; known: {', '.join(EXECUTORS)}")
    if workers is not None:
        check_range("--workers", workers, 1, 1024)
    check_range("--max-time-s", max_time_s, 1e-3, 1e7, "s")
    if margin_m is not None:
        check_range("--margin-m", margin_m, 0.0, 100.0, "m")
    from oceanchat.bench.commands import parse_seeds

    seed_list = parse_seeds(seeds)
    pipes = parse_pipelines(pipelines)
    if backend not in BENCH_BACKENDS:
        raise ConfigError("--backend", f"got {backend!r}; the bench takes {' or '.join(BENCH_BACKENDS)}")
    if not command.strip():
        raise ConfigError("--command", "is empty: give the operator's command, e.g. " + repr(DEFAULT_COMMAND))
    from oceanchat.harness.mission import check_navigation_mode

    check_navigation_mode(navigation, "--navigation")
    check_bench_scenario(scenario)  # everything is checked here, before any worker starts or run is recorded
    ex = make_executor(executor, workers, address)
    err = Console(stderr=True)
    try:
        report = run_canyon_bench(
            scenario=scenario,
            seeds=seed_list,
            pipelines=pipes,
            out_dir=out,
            executor=ex,
            backend=backend,
            command=command,
            max_time_s=max_time_s,
            oracle=oracle,
            margin_m=margin_m,
            progress=True,
            navigation=navigation,
        )
    except KeyboardInterrupt:
        done, report_path = write_interrupted_report(out, scenario, seed_list, pipes, backend, command, max_time_s)
        err.print(
            f"interrupted: {done} finished runs are kept in {out / RESULTS_FILE} (partial report: "
            f"{report_path}); run the same command again to resume."
        )
        raise typer.Exit(130) from None
    finally:
        ex.close()
    if as_json:
        typer.echo(json.dumps(report["pipelines"], allow_nan=False))
        return
    c = Console()
    c.print(render_table(report["pipelines"], f"oceanchat bench canyon ({scenario}, seeds {seeds})"))
    tm = report["timing"]
    c.print(
        f"{tm['runs_now']} runs now, {tm['runs_skipped']} already done; sweep {tm['sweep_wall_s']:.1f} s, "
        f"oracle {tm['oracle_wall_s']:.1f} s. Files: {report['files']['report']}, "
        f"{report['files'].get('figure', '(no figure)')}, {report['files']['results']}"
    )
    for e in report["pipelines"]:
        vs = e.get("planning_time_vs_lm")
        if vs and vs.get("ratio_of_means") is not None:
            c.print(
                f"{e['pipeline']} planning time / lm's: {100 * vs['ratio_of_means']:.1f} % (ratio of the means); "
                f"per seed median {100 * vs['paired_median']:.1f} %, worst {100 * vs['paired_max']:.1f} % "
                f"({vs['paired_seeds']} seeds)"
            )
    if report["errors"]:
        c.print(f"[red]{len(report['errors'])} runs raised[/red]; first: {report['errors'][0]}")
