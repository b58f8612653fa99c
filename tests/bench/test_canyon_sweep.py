"""The canyon sweep runner with a small, deterministic stand-in mission function: every run is appended
at once, a re-run skips what is done, an interrupted or killed sweep resumes to exactly the clean result,
a crashing run is recorded and retried, worker processes give the same records as one process, and the
whole bench writes its report, JSON and figure."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import textwrap
import time
import zlib
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from oceanchat.bench.canyon_bench import (
    RESULTS_FILE,
    WALL_CLOCK_FIELDS,
    ResultsLog,
    RunSpec,
    parse_pipelines,
    run_canyon_bench,
    run_one,
    run_sweep,
    sweep_specs,
)
from oceanchat.bench.executors import ExecutorUnavailableError, LocalExecutor, make_executor
from oceanchat.bench.oracle import OracleResult, OracleSpec
from oceanchat.core.errors import ConfigError, ParameterRangeError


def standin_mission(spec: RunSpec) -> dict[str, Any]:
    """A deterministic stand-in for run_mission: a random walk seeded by (seed, pipeline) decides the
    outcome; the lengths and times follow from it."""
    rng = np.random.default_rng([spec.seed, zlib.crc32(spec.pipeline.encode())])
    steps = rng.normal(1.0, 0.8, size=200)
    progress = np.cumsum(steps)
    success = bool(progress[-1] > 190.0)
    length = float(np.abs(steps).sum() * 10.0)
    return {
        "outcome": "reached_exit" if success else "timeout",
        "success": success,
        "pipeline": spec.pipeline,
        "scenario": spec.scenario,
        "seed": spec.seed,
        "planning_time_s": float(rng.uniform(0.1, 2.0)),
        "sim_time_s": length / 1.3,
        "mission_time_s": length / 1.3,
        "wall_time_s": 0.0,
        "path_length_m": length,
        "replans": int(rng.integers(0, 5)),
        "collisions": int(progress.min() < -3.0),
        "reason": "" if success else "ran out of time",
    }


class InterruptAfter:
    """Runs the stand-in, but raises KeyboardInterrupt (as Ctrl-C would) on call number k + 1."""

    def __init__(self, k: int) -> None:
        self.k = k
        self.calls = 0

    def __call__(self, spec: RunSpec) -> dict[str, Any]:
        self.calls += 1
        if self.calls > self.k:
            raise KeyboardInterrupt
        return standin_mission(spec)


def failing_for_seed(bad_seed: int) -> Any:
    def fn(spec: RunSpec) -> dict[str, Any]:
        if spec.seed == bad_seed:
            raise RuntimeError(f"mission exploded on seed {spec.seed}")
        return standin_mission(spec)

    return fn


def _det(records: list[dict[str, Any]]) -> dict[tuple[Any, ...], dict[str, Any]]:
    """Records keyed by run, without the wall-clock fields."""
    out = {}
    for r in records:
        out[(r["scenario"], r["seed"], r["pipeline"], r["backend"])] = {
            k: v for k, v in r.items() if k not in WALL_CLOCK_FIELDS
        }
    return out


SPECS = sweep_specs("canyon-v0", range(4), ["ltm", "lm", "llm"])


def _lines(out: Path) -> list[str]:
    return (out / RESULTS_FILE).read_text().splitlines()


def test_sweep_appends_every_run_and_rerun_skips(tmp_path: Path) -> None:
    res = run_sweep(SPECS, tmp_path, standin_mission, progress=False)
    assert (res.ran, res.skipped) == (12, 0)
    lines = _lines(tmp_path)
    assert len(lines) == 12
    recs = [json.loads(x) for x in lines]
    assert {(r["seed"], r["pipeline"]) for r in recs} == {(s.seed, s.pipeline) for s in SPECS}
    assert all(r["status"] == "done" and r["backend"] == "offline" for r in recs)
    assert {r["success"] for r in recs} == {True, False}  # the stand-in gives both outcomes
    again = run_sweep(SPECS, tmp_path, standin_mission, progress=False)
    assert (again.ran, again.skipped) == (0, 12)
    assert _lines(tmp_path) == lines
    assert _det(again.records) == _det(res.records)
    # a longer sweep runs only the new seeds; another backend is another run
    more = sweep_specs("canyon-v0", range(6), ["ltm", "lm", "llm"])
    r3 = run_sweep(more, tmp_path, standin_mission, progress=False)
    assert (r3.ran, r3.skipped) == (6, 12)
    other = sweep_specs("canyon-v0", [0], ["ltm"], backend="replay")
    assert run_sweep(other, tmp_path, standin_mission, progress=False).ran == 1


def test_each_run_is_on_disk_before_the_next_starts(tmp_path: Path) -> None:
    seen: list[int] = []

    def spy(spec: RunSpec) -> dict[str, Any]:
        p = tmp_path / RESULTS_FILE
        seen.append(len(p.read_text().splitlines()) if p.exists() else 0)
        return standin_mission(spec)

    run_sweep(SPECS[:5], tmp_path, spy, progress=False)
    assert seen == [0, 1, 2, 3, 4]


def test_interrupt_part_way_then_resume_equals_a_clean_run(tmp_path: Path) -> None:
    clean = run_sweep(SPECS, tmp_path / "clean", standin_mission, progress=False)
    fn = InterruptAfter(5)
    with pytest.raises(KeyboardInterrupt):
        run_sweep(SPECS, tmp_path / "cut", fn, progress=False)
    assert len(_lines(tmp_path / "cut")) == 5
    resumed = run_sweep(SPECS, tmp_path / "cut", standin_mission, progress=False)
    assert (resumed.ran, resumed.skipped) == (7, 5)
    assert _det(resumed.records) == _det(clean.records)
    assert len(_lines(tmp_path / "cut")) == 12


SCRIPT = textwrap.dedent(
    """
    import sys, time, zlib
    import numpy as np
    from oceanchat.bench.canyon_bench import run_sweep, sweep_specs

    def slow(spec):
        time.sleep(0.05)
        rng = np.random.default_rng([spec.seed, zlib.crc32(spec.pipeline.encode())])
        ok = bool(rng.random() < 0.6)
        return {"outcome": "reached_exit" if ok else "timeout", "success": ok,
                "planning_time_s": 0.5, "path_length_m": float(rng.uniform(2000, 2600)),
                "mission_time_s": 1800.0, "replans": int(rng.integers(0, 4)), "collisions": 0}

    run_sweep(sweep_specs("canyon-v0", range(int(sys.argv[2])), ["ltm", "lm", "llm"]), sys.argv[1], slow,
              progress=False)
    """
)


def test_killed_process_loses_nothing_and_resume_completes(tmp_path: Path) -> None:
    script = tmp_path / "sweep.py"
    script.write_text(SCRIPT)
    env = {**os.environ, "PYTHONPATH": str(Path(__file__).resolve().parents[2] / "src")}
    n_seeds = 8
    clean = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "clean"), str(n_seeds)], env=env, timeout=120
    )
    assert clean.returncode == 0
    proc = subprocess.Popen(
        [sys.executable, str(script), str(tmp_path / "cut"), str(n_seeds)], env=env, start_new_session=True
    )
    results = tmp_path / "cut" / RESULTS_FILE
    t0 = time.monotonic()
    try:
        while time.monotonic() - t0 < 60:
            if results.exists() and len(results.read_text().splitlines()) >= 4:
                break
            time.sleep(0.02)
    finally:
        os.killpg(proc.pid, signal.SIGKILL)
        proc.wait(timeout=30)
    n_cut = len(results.read_text().splitlines())
    assert 4 <= n_cut < 3 * n_seeds
    # simulate a write torn by the kill: half a record at the end of the file
    with results.open("a") as f:
        f.write('{"scenario": "canyon-v0", "seed": 9, "pipel')
    resumed = subprocess.run(
        [sys.executable, str(script), str(tmp_path / "cut"), str(n_seeds)], env=env, timeout=120
    )
    assert resumed.returncode == 0
    log = ResultsLog(results)
    got = log.load()
    assert log.bad_lines == 1
    want = ResultsLog(tmp_path / "clean" / RESULTS_FILE).load()
    assert _det(list(got.values())) == _det(list(want.values()))
    assert len(got) == 3 * n_seeds


def test_a_crashing_run_is_recorded_then_retried(tmp_path: Path) -> None:
    res = run_sweep(SPECS, tmp_path, failing_for_seed(2), progress=False)
    bad = [r for r in res.records if r["status"] == "error"]
    assert len(bad) == 3 and all(r["seed"] == 2 and r["success"] is False for r in bad)
    assert "mission exploded on seed 2" in bad[0]["reason"]
    assert len(res.errors) == 3
    res2 = run_sweep(SPECS, tmp_path, standin_mission, progress=False)
    assert (res2.ran, res2.skipped) == (3, 9)
    assert all(r["status"] == "done" for r in res2.records)


def test_worker_processes_give_the_same_records_as_one_process(tmp_path: Path) -> None:
    one = run_sweep(SPECS, tmp_path / "one", standin_mission, LocalExecutor(1), progress=False)
    two = run_sweep(SPECS, tmp_path / "two", standin_mission, LocalExecutor(2), progress=False)
    assert _det(two.records) == _det(one.records)
    assert [r["seed"] for r in two.records] == [s.seed for s in SPECS]  # returned in sweep order


def dies_on_seed_1(spec: RunSpec) -> dict[str, Any]:
    """Kills its own worker process on seed 1 (as the OOM killer would); the stand-in otherwise."""
    if spec.seed == 1:
        os.kill(os.getpid(), signal.SIGKILL)
    return standin_mission(spec)


def test_a_worker_killed_under_a_run_costs_only_that_run(tmp_path: Path) -> None:
    res = run_sweep(SPECS, tmp_path, dies_on_seed_1, LocalExecutor(2), progress=False)
    assert res.ran == 12 and len(_lines(tmp_path)) == 12
    bad = {(r["seed"], r["pipeline"]) for r in res.records if r["status"] == "error"}
    assert bad == {(1, "ltm"), (1, "lm"), (1, "llm")}
    assert all("worker process died" in r["reason"] for r in res.records if r["status"] == "error")
    ok = [r for r in res.records if r["status"] == "done"]
    want = _det([run_one(standin_mission, RunSpec("canyon-v0", r["seed"], r["pipeline"])) for r in ok])
    assert _det(ok) == want
    # without a handler the broken pool is an error, not a silent loss
    from concurrent.futures.process import BrokenProcessPool

    with pytest.raises(BrokenProcessPool):
        list(LocalExecutor(2).map_unordered(dies_on_seed_1, SPECS[:6]))


def _fake_oracle(spec: OracleSpec) -> OracleResult:
    """A stand-in oracle length (the real one is tested in test_oracle.py)."""
    return OracleResult(
        spec.scenario, spec.seed, spec.margin_m, spec.resolution_m, spec.preset,
        "found", 2000.0 + spec.seed, 2000.0 + spec.seed, 2100.0, "found", 1, 0.0,
    )  # fmt: skip


def test_run_canyon_bench_writes_report_json_and_figure(tmp_path: Path) -> None:
    rep = run_canyon_bench(
        "canyon-v0",
        seeds=range(5),
        out_dir=tmp_path,
        mission_fn=standin_mission,
        oracle_fn=_fake_oracle,
        progress=False,
    )
    assert [e["pipeline"] for e in rep["pipelines"]] == ["ltm", "lm", "llm"]
    for e in rep["pipelines"]:
        for k in ("pipeline", "runs", "success_rate", "success_ci95", "planning_time_s", "mission_time_s"):
            assert k in e
        assert e["runs"] == 5
        assert set(e["planning_time_s"]) >= {"mean", "median", "p95"}
        assert e["path_length_ratio"]["n"] == e["successes"]
    on_disk = json.loads((tmp_path / "report.json").read_text())
    assert on_disk["pipelines"] == rep["pipelines"]
    assert on_disk["oracle"]["worlds"] == 5
    assert (tmp_path / "fig6.png").read_bytes()[:4] == b"\x89PNG"
    assert len((tmp_path / "oracle.jsonl").read_text().splitlines()) == 5
    # rerun: nothing new to run, the oracle is read from its cache
    calls: list[int] = []

    def counting_oracle(spec: OracleSpec) -> OracleResult:
        calls.append(spec.seed)
        return _fake_oracle(spec)

    rep2 = run_canyon_bench(
        "canyon-v0", seeds=range(5), out_dir=tmp_path, mission_fn=standin_mission,
        oracle_fn=counting_oracle, progress=False,
    )  # fmt: skip
    assert calls == [] and rep2["timing"]["runs_now"] == 0
    assert rep2["pipelines"] == rep["pipelines"]


def test_bad_input_is_a_typed_error(tmp_path: Path) -> None:
    with pytest.raises(ConfigError, match="--pipelines"):
        parse_pipelines("ltm,foo")
    with pytest.raises(ConfigError, match="--pipelines"):
        parse_pipelines(" , ")
    assert parse_pipelines("llm, ltm") == ["llm", "ltm"]
    with pytest.raises(ConfigError, match="--executor"):
        make_executor("slurm")
    with pytest.raises(ConfigError, match="--address"):
        make_executor("local", address="auto")
    with pytest.raises(ParameterRangeError, match="workers"):
        LocalExecutor(0)
    with pytest.raises(ParameterRangeError, match="max_time_s"):
        RunSpec("canyon-v0", 0, "ltm", max_time_s=-1.0)
    with pytest.raises(ConfigError, match="twice"):
        run_sweep(SPECS + SPECS[:1], tmp_path, standin_mission, progress=False)


def test_missing_ray_says_how_to_install(monkeypatch: pytest.MonkeyPatch) -> None:
    monkeypatch.setitem(sys.modules, "ray", None)  # makes `import ray` raise ImportError
    with pytest.raises(ExecutorUnavailableError, match=r"pip install 'oceanchat\[ray\]'"):
        make_executor("ray")


def test_run_one_keeps_the_spec_fields() -> None:
    rec = run_one(standin_mission, RunSpec("canyon-v0", 3, "lm", command="go through the canyon"))
    assert rec["seed"] == 3 and rec["pipeline"] == "lm" and rec["command"] == "go through the canyon"
    assert rec["status"] == "done" and isinstance(rec["success"], bool) and rec["bench_wall_s"] >= 0
