"""`bench canyon` with the real executive (``oceanchat.harness.run_mission``) on a small sweep of
canyon-easy-v0: the command's JSON, the files it writes, and the same records from local worker
processes and from Ray.

The sweeps are kept small (seeds 0-1, the ``ltm`` and ``llm`` pipelines, 60 s of simulated time) so
that the folder stays within its time budget; the ``lm`` pipeline's long-horizon search takes minutes
per run and is exercised by the command itself, not here.
"""

from __future__ import annotations

import json
from pathlib import Path
from typing import Any

import pytest
import typer
from typer.testing import CliRunner

from oceanchat.bench.canyon_bench import (
    WALL_CLOCK_FIELDS,
    canyon_command,
    executive_mission,
    run_sweep,
    sweep_specs,
)
from oceanchat.bench.executors import LocalExecutor, RayExecutor
from oceanchat.core.errors import ConfigError

SCENARIO = "canyon-easy-v0"
PIPES = ["ltm", "llm"]
MAX_T = "60"


def _app() -> typer.Typer:
    app = typer.Typer()
    app.command()(canyon_command)
    return app


def _det(records: list[dict[str, Any]]) -> dict[tuple[Any, ...], dict[str, Any]]:
    return {
        (r["scenario"], r["seed"], r["pipeline"], r["backend"]): {
            k: v for k, v in r.items() if k not in WALL_CLOCK_FIELDS
        }
        for r in records
    }


@pytest.mark.slow
def test_cli_json_files_and_resume_with_the_real_executive(tmp_path: Path) -> None:
    args = ["--scenario", SCENARIO, "--seeds", "0-1", "--pipelines", ",".join(PIPES), "--workers", "2",
            "--max-time-s", MAX_T, "--out", str(tmp_path), "--json"]  # fmt: skip
    res = CliRunner().invoke(_app(), args)
    assert res.exit_code == 0, (res.output, res.exception)
    entries = json.loads(res.stdout)
    assert [e["pipeline"] for e in entries] == PIPES
    for e in entries:
        assert e["runs"] == 2
        assert 0.0 <= e["success_ci95"][0] <= e["success_ci95"][1] <= 1.0
        assert set(e["planning_time_s"]) >= {"mean", "median", "p95"}
        assert e["planning_time_s"]["n"] == 2 and e["planning_time_s"]["mean"] > 0
        for k in ("success_rate", "mission_time_s", "path_length_ratio", "replans", "collisions"):
            assert k in e
    recs = [json.loads(x) for x in (tmp_path / "results.jsonl").read_text().splitlines()]
    assert len(recs) == 4 and all(r["status"] == "done" for r in recs)
    assert all(r["sim_time_s"] <= float(MAX_T) + 1.0 for r in recs)
    oracle = [json.loads(x) for x in (tmp_path / "oracle.jsonl").read_text().splitlines()]
    assert sorted(o["seed"] for o in oracle) == [0, 1] and all(o["status"] == "found" for o in oracle)
    assert (tmp_path / "fig6.png").read_bytes()[:4] == b"\x89PNG"
    rep = json.loads((tmp_path / "report.json").read_text())
    assert rep["pipelines"] == entries and rep["settings"]["workers"] == 2
    # resume: the same command runs nothing and reports the same figures
    again = CliRunner().invoke(_app(), args)
    assert again.exit_code == 0
    assert json.loads(again.stdout) == entries
    assert len((tmp_path / "results.jsonl").read_text().splitlines()) == 4
    # the table form
    table = CliRunner().invoke(_app(), args[:-1])
    assert table.exit_code == 0, table.output
    assert "ltm" in table.stdout and "llm" in table.stdout and "0 runs now" in table.stdout


def test_cli_bad_input_is_a_typed_error(tmp_path: Path) -> None:
    for extra, field in (
        (["--executor", "slurm"], "--executor"),
        (["--seeds", "5-1"], "--seeds"),
        (["--pipelines", "ltm,xyz"], "--pipelines"),
        (["--workers", "0"], "--workers"),
    ):
        res = CliRunner().invoke(_app(), ["--out", str(tmp_path), *extra])
        assert isinstance(res.exception, ConfigError), (extra, res.exception)
        assert field in str(res.exception)
    assert not (tmp_path / "results.jsonl").exists()


@pytest.mark.slow
def test_local_processes_and_ray_give_the_same_records(tmp_path: Path) -> None:
    pytest.importorskip("ray")
    # one seed, two pipelines: two runs, one on each worker (the two-seed sweep is the CLI test's)
    specs = sweep_specs(SCENARIO, [0], PIPES, max_time_s=float(MAX_T))
    local = run_sweep(specs, tmp_path / "local", executive_mission, LocalExecutor(2), progress=False)
    ray_ex = RayExecutor(num_cpus=2)
    try:
        on_ray = run_sweep(specs, tmp_path / "ray", executive_mission, ray_ex, progress=False)
    finally:
        ray_ex.close()
    assert local.ran == on_ray.ran == 2
    assert all(r["status"] == "done" for r in on_ray.records), on_ray.errors
    assert _det(on_ray.records) == _det(local.records)
