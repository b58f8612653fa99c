"""The bad-input corpus: every mistake of issue 13's outside test, and the ones that already held, run
through the real ``oceanchat`` entry point in a subprocess (``python -m oceanchat``: CliRunner calls the
app directly and hides exit-code bugs) or against a real server.

A bad input gets exit code 2 and one line on stderr, ``error: ...``, naming what was wrong; never a
traceback. The subprocesses of the corpus run two at a time (each pays ~1 s of imports).
"""

from __future__ import annotations

import json
import os
import resource
import signal
import subprocess
import sys
import threading
import time
from collections.abc import Iterator
from concurrent.futures import Future, ThreadPoolExecutor
from dataclasses import dataclass
from pathlib import Path
from typing import Any

import numpy as np
import pytest

from .conftest import sigint_as_from_a_terminal

OC = [sys.executable, "-m", "oceanchat"]


def run_oc(argv: list[str], cwd: Path, timeout_s: float = 120.0, env: dict[str, str] | None = None
           ) -> subprocess.CompletedProcess[str]:
    return subprocess.run([*OC, *argv], cwd=cwd, capture_output=True, text=True, timeout=timeout_s,
                          env={**os.environ, "COLUMNS": "200", **(env or {})})


def assert_one_line_error(p: subprocess.CompletedProcess[str], says: str) -> None:
    assert "Traceback" not in p.stderr + p.stdout, p.stderr
    lines = [ln for ln in p.stderr.splitlines() if ln.strip()]
    assert len(lines) == 1 and lines[0].startswith("error: "), p.stderr
    assert says in lines[0], lines[0]


# ------------------------------------------------------------------------------------ the files
def write_dem_site(folder: Path, entry_ne_m: tuple[float, float] = (20.0, 0.0), name: str = "dem.toml") -> Path:
    """A small DEM (600 m x 400 m, a gentle valley along north) and a scenario TOML next to it."""
    folder.mkdir(parents=True, exist_ok=True)
    n = np.arange(0, 600, 5.0)
    e = np.arange(-200, 200, 5.0)
    depth = 40.0 + 0.02 * np.abs(e)[None, :] + 0.0 * n[:, None]
    np.savez(folder / "site.npz", north_m=n, east_m=e, depth_m=depth)
    toml = folder / name
    toml.write_text(
        'id = "my-site-v0"\n[world]\nkind = "dem_file"\npath = "site.npz"\noperating_depth_m = 20.0\n'
        f"entry_ne_m = [{entry_ne_m[0]}, {entry_ne_m[1]}]\nexit_ne_m = [560.0, 0.0]\n"
    )
    return toml


def make_files(d: Path) -> dict[str, str]:
    d.mkdir(parents=True, exist_ok=True)
    (d / "latin1.toml").write_bytes(b"\xff\xfe")
    (d / "syntax.toml").write_text('id = "x-v0"\n[world\nkind = ')
    (d / "schema.toml").write_text('id = "x-v0"\n[world]\nkind = "open_water"\nsea_depth = 5\n')
    (d / "latin1.jsonl").write_bytes(b"\xff\xfe{}\n")
    (d / "scene.json").write_text("{not json")
    (d / "latin1-scene.json").write_bytes(b"\xff\xfe")
    bad_dem = write_dem_site(d / "bad-dem")
    (bad_dem.parent / "site.npz").write_bytes(b"this is not a DEM")
    outside = write_dem_site(d / "outside", entry_ne_m=(-5000.0, 0.0))
    return {
        "latin1_toml": str(d / "latin1.toml"), "syntax_toml": str(d / "syntax.toml"),
        "schema_toml": str(d / "schema.toml"), "latin1_jsonl": str(d / "latin1.jsonl"),
        "scene_json": str(d / "scene.json"), "latin1_scene": str(d / "latin1-scene.json"),
        "bad_dem_toml": str(bad_dem), "outside_toml": str(outside), "tmp": str(d),
    }


# ------------------------------------------------------------------------------------ the corpus
@dataclass(frozen=True)
class Case:
    id: str
    argv: tuple[str, ...]  # "{name}" is replaced by the path of that file (see make_files)
    says: str
    rc: int = 2


CASES = [
    # 1. usage errors (typer's own click): one line, exit 2
    Case("seed-not-int", ("pilot", "--seed", "abc"), "Invalid value for '--seed'"),
    Case("seed-float", ("pilot", "--seed", "1.5"), "Invalid value for '--seed'"),
    Case("unknown-option", ("pilot", "--bogus"), "No such option: --bogus"),
    Case("missing-option", ("vehicle", "maneuver", "--json"), "Missing option '--rpm'"),
    Case("unknown-command", ("fly-me-to-the-moon",), "No such command 'fly-me-to-the-moon'"),
    Case("bad-choice", ("tasks", "plan", "fly"), "'fly' is not one of 'canyon', 'survey', 'inspect'"),
    Case("extra-argument", ("scenarios", "extra"), "Got unexpected extra argument"),
    # 5. an --out that cannot be made
    Case("out-in-proc", ("pilot", "--out", "/proc/oceanchat-x"), "--out: cannot create the folder"),
    # 6. files that are not UTF-8
    Case("toml-not-utf8", ("plot", "{latin1_toml}", "--out", "{tmp}/x.png"), "not UTF-8 text"),
    Case("pilot-toml-not-utf8", ("pilot", "--scenario", "{latin1_toml}", "--out", "{tmp}/runs"), "not UTF-8 text"),
    Case("replay-not-utf8", ("interpret", "--backend", "replay", "--replay", "{latin1_jsonl}", "go"),
         "is not UTF-8 text"),
    Case("scene-not-utf8", ("interpret", "--scene", "{latin1_scene}", "go"), "not UTF-8 text"),
    # 7. bench canyon: everything checked before the first run
    Case("seeds-unbounded", ("bench", "canyon", "--seeds", "0-100000", "--out", "{tmp}/b1"), "at most 10000"),
    Case("seed-too-big", ("bench", "canyon", "--seeds", "4294967296", "--out", "{tmp}/b2"),
         "seed 4294967296 is outside [0, 4294967295]"),
    Case("bench-not-a-canyon", ("bench", "canyon", "--scenario", "reef-survey-v0", "--out", "{tmp}/b3"),
         "has no canyon entry and exit"),
    Case("bench-backend", ("bench", "canyon", "--backend", "replay", "--out", "{tmp}/b4"), "--backend"),
    # 9. a scenario path that climbs out of --out
    Case("escaping-scenario", ("pilot", "--scenario", "a/../../../escaped.toml", "--out", "{tmp}/o9"),
         "no such file"),
    # 11. tasks plan --size
    Case("size-huge", ("tasks", "plan", "canyon", "--size", "1000000"), "--size: got 1000000; allowed range is [1, 100]"),
    Case("size-zero", ("tasks", "hddl", "{tmp}/hddl", "--size", "0"), "--size: got 0"),
    # 12. range messages print integers exactly
    Case("seed-range", ("pilot", "--seed", "4294967296"), "--seed: got 4294967296; allowed range is [0, 4294967295]"),
    Case("seed-negative", ("pilot", "--seed", "-1"), "--seed: got -1; allowed range is [0, 4294967295]"),
    # 13. a DEM entry point outside the grid (its speed: test_dem_entry_outside_is_reported_before_compiling)
    Case("dem-entry-outside", ("pilot", "--scenario", "{outside_toml}", "--out", "{tmp}/o13"),
         "world.entry_ne_m: [-5000.0, 0.0] is outside the DEM"),
    # ... and what already held: ranges and choices
    Case("max-time", ("pilot", "--max-time", "0"), "--max-time: got 0 s; allowed range is [1, 86400] s"),
    Case("pipeline", ("pilot", "--pipeline", "rrt"), "--pipeline: got 'rrt'"),
    Case("pilot-backend", ("pilot", "--backend", "replay"), "--backend"),
    Case("empty-command", ("pilot", " "), "command: is empty"),
    Case("unknown-scenario", ("pilot", "--scenario", "atlantis-v0"), "unknown scenario id 'atlantis-v0'"),
    Case("scenario-show", ("scenario", "show", "atlantis-v0"), "unknown scenario id"),
    Case("workers", ("bench", "canyon", "--workers", "0"), "--workers: got 0"),
    Case("executor", ("bench", "canyon", "--executor", "slurm"), "--executor"),
    Case("pipelines", ("bench", "canyon", "--pipelines", "ltm,rrt"), "unknown pipeline 'rrt'"),
    Case("seeds-backwards", ("bench", "canyon", "--seeds", "9-3"), "runs backwards"),
    Case("seeds-text", ("bench", "motion", "--seeds", "some"), "'some' is not a seed list"),
    Case("rpm", ("vehicle", "maneuver", "--rpm", "99999", "--json"), "rpm: got 99999 rpm; allowed range is [0, 1525]"),
    Case("preset", ("vehicle", "maneuver", "--preset", "nautilus", "--rpm", "1000"), "unknown vehicle preset"),
    Case("simulate-time", ("simulate", "canyon-short-v0", "--max-time", "-5"), "max_time_s: got -5 s"),
    Case("replay-without-file", ("interpret", "--backend", "replay", "go"), "--replay"),
    Case("interpret-empty", ("interpret", ""), "command: is empty"),
    Case("allowed-host", ("serve", "--allowed-host", "bad host!"), "--allowed-host: 'bad host!'"),
    # ... malformed scenario, DEM and scene files
    Case("toml-syntax", ("plot", "{syntax_toml}", "--out", "{tmp}/x.png"), "not valid TOML"),
    Case("toml-schema", ("plot", "{schema_toml}", "--out", "{tmp}/x.png"), "world.sea_depth: unknown key"),
    Case("toml-missing", ("plot", "{tmp}/nope.toml", "--out", "{tmp}/x.png"), "no such file"),
    Case("dem-unreadable", ("plot", "{bad_dem_toml}", "--out", "{tmp}/x.png"), "not a readable .npz"),
    Case("scene-not-json", ("interpret", "--scene", "{scene_json}", "go"), "not valid JSON"),
    Case("labelled-set-missing", ("eval", "language", "{tmp}/nope.jsonl"), "cannot read the labelled set"),
]


@pytest.fixture(scope="module")
def corpus(tmp_path_factory: pytest.TempPathFactory) -> Iterator[dict[str, Future[subprocess.CompletedProcess[str]]]]:
    """Every case started at once on two workers; each test waits for its own."""
    files = make_files(tmp_path_factory.mktemp("corpus"))
    cwd = Path(files["tmp"])
    with ThreadPoolExecutor(max_workers=2) as pool:
        yield {c.id: pool.submit(run_oc, [a.format(**files) for a in c.argv], cwd) for c in CASES}


@pytest.mark.parametrize("case", CASES, ids=[c.id for c in CASES])
def test_bad_input_is_one_line_and_exit_2(corpus: dict[str, Future[subprocess.CompletedProcess[str]]],
                                          case: Case) -> None:
    p = corpus[case.id].result()
    assert p.returncode == case.rc, (p.returncode, p.stderr[-2000:])
    assert_one_line_error(p, case.says)


def test_no_arguments_shows_the_help(tmp_path: Path) -> None:
    p = run_oc([], tmp_path)
    assert p.returncode == 2 and "Traceback" not in p.stderr + p.stdout
    assert "pilot" in p.stdout + p.stderr and "Usage" in p.stdout + p.stderr


# ------------------------------------------------------------------------------------ beyond one line
def test_a_failing_pilot_leaves_no_folder_and_never_writes_outside_out(tmp_path: Path) -> None:
    out = tmp_path / "a" / "b" / "out"
    for argv in (["--scenario", "a/../../../escaped.toml"], ["--scenario", "atlantis-v0", "--seed", "3"]):
        p = run_oc(["pilot", *argv, "--out", str(out)], tmp_path)
        assert p.returncode == 2 and "Traceback" not in p.stderr
    assert sorted(str(q.relative_to(tmp_path)) for q in tmp_path.rglob("*")) == [], list(tmp_path.rglob("*"))


def test_pilot_needing_the_operator_exits_3_in_a_folder_named_after_the_file_stem(tmp_path: Path) -> None:
    toml = write_dem_site(tmp_path / "sites", name="dem.toml")
    out = tmp_path / "runs"
    p = run_oc(["pilot", "photograph the reef", "--scenario", "sites/dem.toml", "--out", str(out), "--json"],
               tmp_path)
    assert p.returncode == 3, p.stderr[-2000:]  # a clarification: there is no reef
    summary = json.loads(p.stdout)
    assert summary["goal_kind"] in ("clarification", "refusal")
    runs = list(out.iterdir())
    assert len(runs) == 1 and runs[0].name.endswith("-pilot-dem-s0-ltm"), runs
    assert (runs[0] / "summary.json").is_file()
    assert sorted(q.name for q in toml.parent.iterdir()) == ["dem.toml", "site.npz"]  # nothing beside the file


def test_dem_entry_outside_is_reported_before_compiling(tmp_path: Path) -> None:
    toml = write_dem_site(tmp_path / "site", entry_ne_m=(-5000.0, 0.0))

    def children_cpu_s() -> float:
        r = resource.getrusage(resource.RUSAGE_CHILDREN)
        return r.ru_utime + r.ru_stime

    # a cold numba cache: reaching the planners' warm-up would cost some 25 s of CPU compiling them
    # (CPU time, not wall time: the machine may be busy)
    cpu0 = children_cpu_s()
    p = run_oc(["pilot", "--scenario", str(toml), "--out", str(tmp_path / "runs")], tmp_path,
               env={"NUMBA_CACHE_DIR": str(tmp_path / "numba-cache")})
    cpu_s = children_cpu_s() - cpu0
    assert p.returncode == 2
    assert_one_line_error(p, "world.entry_ne_m")
    assert cpu_s < 10.0, f"the error came after {cpu_s:.1f} s of CPU"
    assert not (tmp_path / "runs").exists()


def test_scientific_notation_is_read_whole(tmp_path: Path) -> None:
    p = run_oc(["interpret", "--json", "move forward 1e3 metres then dive to 1e2 m"], tmp_path)
    assert p.returncode == 0, p.stderr
    goal = json.loads(p.stdout)
    assert {"action": "move_forward", "distance_m": 1000.0} in goal["tasks"]
    assert {"action": "change_depth", "depth_m": 100.0} in goal["tasks"]
    p = run_oc(["interpret", "move forward 1e999 metres"], tmp_path)  # too big for a float: refused, not 1
    assert p.returncode == 0 and p.stdout.startswith("REFUSED"), p.stdout


def test_the_tokenizer_reads_exponents() -> None:
    from oceanchat.language.tokens import tokenize

    nums = [t.num for t in tokenize("go 1e3 m, 2.5e-1 m, 1.5E2 m, -1e1, 20m and 3e m") if t.is_num]
    assert nums == [1000.0, 0.25, 150.0, -10.0, 20.0, 3.0]


def _wait_for(pred: Any, timeout_s: float) -> bool:
    deadline = time.monotonic() + timeout_s
    while time.monotonic() < deadline:
        if pred():
            return True
        time.sleep(0.05)
    return False


def test_ctrl_c_on_pilot_writes_an_aborted_summary_and_exits_130(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    proc = subprocess.Popen([*OC, "pilot", "--scenario", "canyon-short-v0", "--out", str(out), "--json",
                             "--no-animation"], cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=sigint_as_from_a_terminal)
    try:
        flying = _wait_for(lambda: any(out.glob("*/trajectory.jsonl")), 120.0)
        assert flying, "the mission never started"
        time.sleep(0.5)
        proc.send_signal(signal.SIGINT)
        stdout, stderr = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130, stderr[-2000:]
    assert "Traceback" not in stderr
    printed = json.loads(stdout)
    (run,) = list(out.iterdir())
    summary = json.loads((run / "summary.json").read_text())
    assert summary["outcome"] == printed["outcome"] == "aborted"
    assert summary["reason"] == "stopped by the operator" and not summary["success"]
    assert summary["sim_time_s"] > 0 and summary["run_dir"] == str(run)


def test_ctrl_c_before_the_flight_exits_130_and_leaves_nothing_half_done(tmp_path: Path) -> None:
    out = tmp_path / "runs"
    proc = subprocess.Popen([*OC, "pilot", "--scenario", "canyon-v0", "--out", str(out), "--json", "--no-animation"],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=sigint_as_from_a_terminal)
    try:
        # --out is made once the options and the scenario are checked, before the world is built
        assert _wait_for(out.exists, 120.0), "pilot never got past its checks"
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130 and "Traceback" not in stderr, stderr[-2000:]
    for run in out.iterdir():  # a run folder, if the interrupt came that late, is complete
        assert json.loads((run / "summary.json").read_text())["reason"] == "stopped by the operator"


@pytest.mark.slow
def test_ctrl_c_on_bench_canyon_writes_a_partial_report(tmp_path: Path) -> None:
    out = tmp_path / "bench"
    proc = subprocess.Popen([*OC, "bench", "canyon", "--scenario", "canyon-short-v0", "--seeds", "0-9",
                             "--pipelines", "llm", "--workers", "1", "--no-oracle", "--out", str(out)],
                            cwd=tmp_path, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=sigint_as_from_a_terminal)
    results = out / "results.jsonl"
    try:
        assert _wait_for(lambda: results.exists() and results.read_text().count("\n") >= 1, 180.0)
        proc.send_signal(signal.SIGINT)
        _, stderr = proc.communicate(timeout=60)
    finally:
        proc.kill()
    assert proc.returncode == 130 and "Traceback" not in stderr, stderr[-2000:]
    report = json.loads((out / "report.json").read_text())
    assert report["interrupted"] and report["runs_requested"] == 10
    done = sum(1 for ln in results.read_text().splitlines() if ln.strip())
    assert report["runs_done"] == done >= 1
    assert report["pipelines"][0]["runs"] == done


def test_a_bench_that_cannot_run_records_nothing(tmp_path: Path) -> None:
    out = tmp_path / "bench"
    p = run_oc(["bench", "canyon", "--scenario", "reef-survey-v0", "--seeds", "0", "--out", str(out)], tmp_path)
    assert p.returncode == 2 and not out.exists()


# ------------------------------------------------------------------------------------ WebSocket frames
class _Server:
    """A real OceanChat server (uvicorn in a thread) on a free loopback port."""

    def __init__(self, runs: Path) -> None:
        import socket

        import uvicorn

        from oceanchat.web.app import ServerConfig, create_app

        with socket.socket() as s:
            s.bind(("127.0.0.1", 0))
            self.port = int(s.getsockname()[1])
        self.server = uvicorn.Server(uvicorn.Config(create_app(ServerConfig(runs_dir=runs)), host="127.0.0.1",
                                                    port=self.port, log_level="warning", ws_max_size=64 * 1024,
                                                    lifespan="off"))
        self.thread = threading.Thread(target=self.server.run, daemon=True)
        self.thread.start()
        assert _wait_for(lambda: self.server.started, 30.0), "the server did not start"

    def close(self) -> None:
        self.server.should_exit = True
        self.thread.join(timeout=20.0)


@pytest.fixture(scope="module")
def ws_server(tmp_path_factory: pytest.TempPathFactory) -> Iterator[_Server]:
    srv = _Server(tmp_path_factory.mktemp("ws") / "runs")
    yield srv
    srv.close()


FRAMES = [
    ("not-json", "not json at all", "not JSON"),
    ("deep-nesting", "[" * 1000, "not JSON"),                      # 4. used to raise RecursionError
    ("huge-number", "9" * 5000, "not JSON"),                       # 4. used to raise ValueError
    ("huge-seed", '{"type": "start", "command": "go", "seed": ' + "9" * 5000 + "}", "not JSON"),
    ("deep-field", '{"type": "start", "command": ' + "[" * 600 + "]" * 600 + "}", "not JSON"),
    ("array", "[1, 2]", "JSON object"),
    ("no-type", '{"command": "go"}', "JSON object"),
    ("unknown-type", '{"type": "launch_missiles"}', "bad 'launch_missiles'"),
    ("type-not-text", '{"type": ["start"]}', "bad"),
    ("missing-command", '{"type": "start"}', "command"),
    ("negative-seed", '{"type": "start", "command": "go", "seed": -3}', "seed"),
    ("seed-too-big", '{"type": "start", "command": "go", "seed": 4294967296}', "seed"),
    ("path-scenario", '{"type": "start", "command": "go", "scenario": "../../etc/passwd"}', "scenario"),
    ("unknown-scenario", '{"type": "start", "command": "go", "scenario": "atlantis-v9"}', "unknown scenario"),
    ("code-pipeline", '{"type": "start", "command": "go", "pipeline": "__import__(\'os\')"}', "pipeline"),
    ("extra-field", '{"type": "confirm", "extra": 1}', "extra"),
    ("speed-nan", '{"type": "speed", "speed": NaN}', "speed"),
    ("speed-huge", '{"type": "speed", "speed": 1e300}', "speed"),
    ("replay-path", '{"type": "replay", "run": "../../etc"}', "run"),
    ("replay-unknown", '{"type": "replay", "run": "no-such-run"}', "no finished run"),
    ("nothing-to-confirm", '{"type": "confirm"}', "nothing to confirm"),
    ("too-long", "x" * 20_000, "too long"),
]


@pytest.mark.parametrize(("frame", "says"), [(f, s) for _, f, s in FRAMES], ids=[i for i, _, _ in FRAMES])
def test_a_bad_frame_gets_one_error_and_the_session_lives_on(ws_server: _Server, frame: str, says: str) -> None:
    from websockets.sync.client import connect

    with connect(f"ws://127.0.0.1:{ws_server.port}/ws", max_size=16 * 2**20) as ws:

        def next_of(kind: str) -> dict[str, Any]:
            while True:
                msg = json.loads(ws.recv(timeout=20))
                if msg["type"] == kind:
                    return msg

        next_of("hello")
        ws.send(frame)
        err = next_of("error")
        assert says.lower() in err["message"].lower() and "\n" not in err["message"], err
        ws.send('{"type": "ping"}')
        next_of("pong")


def test_a_ctrl_c_during_the_flight_is_a_request_to_stop_not_an_exception() -> None:
    """Ctrl-C while the mission flies is taken between two control steps: raising KeyboardInterrupt
    inside a compiled kernel turned it into a SystemError traceback (seen under load). A second
    Ctrl-C raises at once; the previous handler is back afterwards."""
    from oceanchat.cli import _OperatorStop

    before = signal.getsignal(signal.SIGINT)
    with _OperatorStop() as stop:
        signal.raise_signal(signal.SIGINT)
        assert stop.requested
        with pytest.raises(KeyboardInterrupt):
            signal.raise_signal(signal.SIGINT)
    assert signal.getsignal(signal.SIGINT) is before
