"""`bench missions`: the suite file covers every task kind and says what the offline interpreter makes of
each command; picking missions, seeds and pipelines is validated before anything runs (exit 2, one line,
nothing written); the sweep reports per (mission, pipeline) with per-task failure causes, with and without
``tasks`` in the summaries; it resumes and survives Ctrl-C with its report; and a tiny real run through
the ``oceanchat`` entry point writes results.jsonl and report.json and does not repeat itself."""

from __future__ import annotations

import json
import os
import signal
import subprocess
import sys
import time
from pathlib import Path
from typing import Any

import pytest

from oceanchat.bench.canyon_bench import REPORT_FILE, RESULTS_FILE
from oceanchat.bench.missions_bench import (
    TASK_KINDS,
    MissionRunSpec,
    SuiteMission,
    load_suite,
    mission_record_key,
    run_missions_bench,
    select_missions,
    suite_specs,
    task_failures,
)
from oceanchat.core.errors import ConfigError, OceanChatError

from ..conftest import sigint_as_from_a_terminal

ISSUE_10_KINDS = {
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
}
TINY = "reef-turn-right"  # "turn right 90 degrees and move forward 20 metres" on reef-survey-v0
ENTRY_KEYS = {"mission", "pipeline", "runs", "success_rate", "success_ci95"}


# --- the suite --------------------------------------------------------------------------------------


def test_suite_loads_and_covers_every_task_kind() -> None:
    suite = load_suite()
    assert len(suite) >= 12
    assert len({m.id for m in suite}) == len(suite)
    assert {k for m in suite for k in m.tasks} == ISSUE_10_KINDS == set(TASK_KINDS)
    default = [m for m in suite if m.default]
    assert {k for m in default for k in m.tasks} == ISSUE_10_KINDS  # the default run covers them too
    assert {"reef-survey-v0", "canyon-short-v0", "juan-de-fuca-v0"} <= {m.scenario for m in default}
    assert {"canyon-v0"} <= {m.scenario for m in suite}
    commands = {m.command for m in suite}
    assert "go to the wreck, photograph it, survey the east reef, then surface" in commands
    assert {"photograph the shipwreck then come home", "inspect the warship and then surface",
            "circle the glider twice", "survey the northern coral reef"} <= commands  # issue 10's examples
    tiny = next(m for m in suite if m.id == TINY)
    assert (tiny.scenario, tiny.tasks) == ("reef-survey-v0", ("turn_right", "move_forward"))


def test_every_command_means_its_task_kinds_to_the_offline_interpreter() -> None:
    from oceanchat.language.backends import interpret, make_backend
    from oceanchat.language.scene import scene_from_scenario

    scenes: dict[str, Any] = {}
    backend = make_backend("offline")
    wrong = []
    for m in load_suite():
        if m.scenario not in scenes:
            scenes[m.scenario] = scene_from_scenario(m.scenario)
        goal = interpret(m.command, scenes[m.scenario], backend).goal
        kinds = tuple(t.action for t in (goal.tasks or [])) if goal is not None else ()
        if goal is None or goal.kind != "goal" or kinds != m.tasks:
            wrong.append((m.id, m.command, getattr(goal, "kind", None), kinds, m.tasks))
    assert not wrong


@pytest.mark.parametrize(
    ("text", "message"),
    [
        ('[[missions]]\nid = "a"\nscenario = "reef-survey-v0"\ncommand = "surface"\ntasks = ["surface"]\n'
         'colour = "red"\n', "unknown fields colour"),
        ('[[missions]]\nid = "a"\nscenario = "reef-survey-v0"\ncommand = "surface"\ntasks = ["surface"]\n'
         '[[missions]]\nid = "a"\nscenario = "reef-survey-v0"\ncommand = "dive"\ntasks = ["change_depth"]\n',
         "appears twice"),
        ('[[missions]]\nid = "a"\nscenario = "reef-survey-v0"\ncommand = "fly"\ntasks = ["fly"]\n',
         "unknown task kinds fly"),
        ('[[missions]]\nid = "A b"\nscenario = "reef-survey-v0"\ncommand = "x"\ntasks = ["surface"]\n', "id"),
        ('[[missions]]\nid = "a"\nscenario = "reef-survey-v0"\ntasks = ["surface"]\n', "command"),
        ('[[missions]]\nid = "a"\nscenario = "reef-survey-v0"\ncommand = "x"\ntasks = ["surface"]\n'
         "max_time_s = 0\n", "max_time_s"),
        ("missions = 3\n", "[[missions]]"),
        ("[[missions]\n", "not valid TOML"),
    ],
)
def test_a_bad_suite_file_is_a_config_error(tmp_path: Path, text: str, message: str) -> None:
    p = tmp_path / "missions.toml"
    p.write_text(text, encoding="utf-8")
    with pytest.raises(ConfigError, match=message.replace("[", r"\[").replace("]", r"\]")):
        load_suite(p)


def test_picking_missions() -> None:
    suite = load_suite()
    default = select_missions(suite)
    assert [m.id for m in default] == [m.id for m in suite if m.default]
    assert "canyon-transit" not in {m.id for m in default}  # the 2 km canyon runs only when picked
    assert [m.id for m in select_missions(suite, scenarios="canyon-v0")] == ["canyon-transit"]
    assert [m.id for m in select_missions(suite, missions=f"reef-dive,{TINY}")] == [TINY, "reef-dive"]
    both = select_missions(suite, missions=f"{TINY},canyon-short-transit", scenarios="canyon-short-v0")
    assert [m.id for m in both] == ["canyon-short-transit"]
    for kw, msg in [
        ({"missions": "no-such-mission"}, "unknown mission 'no-such-mission'"),
        ({"missions": " , "}, "no mission ids"),
        ({"scenarios": "canyon-hard-v0"}, "no mission of the suite is set in 'canyon-hard-v0'"),
        ({"missions": TINY, "scenarios": "canyon-short-v0"}, "none of them"),
    ]:
        with pytest.raises(ConfigError, match=msg):
            select_missions(suite, **kw)
    with pytest.raises(OceanChatError, match="no-such-scenario"):
        select_missions(suite, scenarios="no-such-scenario")


def test_specs_are_seed_major_and_keyed_by_mission(tmp_path: Path) -> None:
    suite = select_missions(load_suite(), missions=f"{TINY},reef-dive")
    specs = suite_specs(suite, [3, 4], ["ltm", "llm"], tmp_path, keep_runs=True)
    assert [(s.seed, s.mission, s.pipeline) for s in specs[:4]] == [
        (3, TINY, "ltm"), (3, TINY, "llm"), (3, "reef-dive", "ltm"), (3, "reef-dive", "llm")]
    assert len({s.key for s in specs}) == len(specs) == 8
    assert specs[0].key == (TINY, "reef-survey-v0", 3, "ltm", "offline")
    assert specs[0].run_dir == str(tmp_path / "runs" / TINY / "reef-survey-v0-seed3-ltm")
    assert specs[0].max_time_s == suite[0].max_time_s
    assert all(s.run_dir is None for s in suite_specs(suite, [0], ["ltm"], tmp_path))
    assert {s.max_time_s for s in suite_specs(suite, [0], ["ltm"], tmp_path, max_time_s=77.0)} == {77.0}


def test_every_run_flies_with_a_run_folder_kept_only_when_asked(
    tmp_path: Path, monkeypatch: pytest.MonkeyPatch
) -> None:
    import oceanchat.bench.missions_bench as mb

    seen: list[tuple[Path, bool]] = []

    def fake(spec: Any, run_dir: Any = None) -> dict[str, Any]:
        Path(run_dir).mkdir(parents=True, exist_ok=True)
        (Path(run_dir) / "summary.json").write_text("{}")
        seen.append((Path(run_dir), Path(run_dir).is_dir()))
        return {"outcome": "success", "success": True}

    monkeypatch.setattr(mb, "executive_mission", fake)
    suite = select_missions(load_suite(), missions=TINY)
    temp, kept = suite_specs(suite, [0], ["ltm"], tmp_path)[0], suite_specs(suite, [0], ["ltm"], tmp_path, True)[0]
    mb.suite_mission(temp)
    mb.suite_mission(kept)
    assert seen[0][1] and not seen[0][0].exists()  # a temporary folder during the run, gone after it
    assert seen[1] == (Path(str(kept.run_dir)), True) and (Path(str(kept.run_dir)) / "summary.json").is_file()


# --- the sweep and its report, with a stand-in mission function --------------------------------------

MISSIONS = [
    SuiteMission("photo-home", "reef-survey-v0", "photograph the shipwreck then come home",
                 ("go_to_landmark", "take_photo", "return_home")),
    SuiteMission("old-style", "reef-survey-v0", "dive to 25 metres", ("change_depth",)),
]


def standin(spec: MissionRunSpec) -> dict[str, Any]:
    """photo-home: seed 0 succeeds with every task verified; the photos of seeds 1 and 2 are not verified
    (but the runs claim success: dishonest summaries), seed 3 fails the photo and skips return_home; seed
    4 raises. old-style: summaries without ``tasks`` (the executive before issue 10), odd seeds infeasible."""
    if spec.mission == "photo-home":
        if spec.seed == 4:
            raise RuntimeError("the harness exploded")
        ok = {"status": "done", "verified": True, "reason": None}
        photo = dict(ok)
        if spec.seed in (1, 2):  # the evaluator's reason, with a number that differs between the seeds
            photo = {"status": "done", "verified": False, "reason": None,
                     "verification": f"wreck {10 * spec.seed + 0.5} deg outside the field of view"}
        if spec.seed == 3:
            photo = {"status": "failed", "verified": False, "reason": "camera fault"}
        home = {"status": "skipped", "verified": False, "reason": None} if spec.seed == 3 else dict(ok)
        tasks = [{"action": "go_to_landmark", "target": "wreck", **ok},
                 {"action": "take_photo", "target": "wreck", **photo},
                 {"action": "return_home", "target": None, **home}]
        success = spec.seed != 3
        return {"outcome": "success" if success else "failed:take_photo", "success": success, "collisions": 0,
                "mission_time_s": 100.0 + spec.seed, "path_length_m": 300.0 + spec.seed,
                "planning_time_s": 0.1 * (spec.seed + 1), "reason": None if success else "camera fault",
                "tasks": tasks, "photos": ["photo-1.png"]}
    success = spec.seed % 2 == 0
    return {"outcome": "success" if success else "infeasible", "success": success, "collisions": 0,
            "mission_time_s": 20.0, "path_length_m": 10.0, "planning_time_s": 0.01,
            "reason": None if success else "the executive cannot fly the tasks ['change_depth'] yet"}


class InterruptAfter:
    def __init__(self, k: int) -> None:
        self.k, self.calls = k, 0

    def __call__(self, spec: MissionRunSpec) -> dict[str, Any]:
        self.calls += 1
        if self.calls > self.k:
            raise KeyboardInterrupt
        return standin(spec)


def _lines(path: Path) -> list[dict[str, Any]]:
    return [json.loads(x) for x in path.read_text(encoding="utf-8").splitlines() if x.strip()]


def test_report_per_mission_and_pipeline_with_task_failure_causes(tmp_path: Path) -> None:
    rep = run_missions_bench(MISSIONS, range(5), ["ltm", "llm"], tmp_path, mission_fn=standin, progress=False)
    assert json.loads((tmp_path / REPORT_FILE).read_text()) == rep
    assert [(e["mission"], e["pipeline"]) for e in rep["missions"]] == [
        ("photo-home", "ltm"), ("photo-home", "llm"), ("old-style", "ltm"), ("old-style", "llm")]
    e = rep["missions"][0]
    assert ENTRY_KEYS <= set(e)
    assert (e["runs"], e["successes"], e["errors"], e["runs_with_tasks"]) == (5, 3, 1, 4)
    assert e["success_rate"] == pytest.approx(0.6)
    assert 0.0 < e["success_ci95"][0] < 0.6 < e["success_ci95"][1] < 1.0
    assert e["success_unverified"] == 2  # seeds 1 and 2 claim success with an unverified photo
    causes = {(f["index"], f["action"], f["cause"], f["reason"]): f["count"] for f in e["task_failures"]}
    assert causes == {(1, "take_photo", "not verified", "wreck # deg outside the field of view"): 2,
                      (1, "take_photo", "failed", "camera fault"): 1,
                      (2, "return_home", "skipped", ""): 1}
    assert e["task_failures"][0]["example"] == "wreck 10.5 deg outside the field of view"
    assert e["run_failures"] == {"error: RuntimeError: the harness exploded": 1, "failed:take_photo: camera fault": 1}
    assert e["mission_time_s"]["n"] == 3 and e["mission_time_s"]["mean"] == pytest.approx(101.0)
    assert e["planning_time_s"]["n"] == 4 and e["planning_time_s"]["p95"] is not None
    assert e["collisions"]["total"] == 0
    old = rep["missions"][2]
    assert (old["runs"], old["successes"], old["runs_with_tasks"], old["task_failures"]) == (5, 3, 0, [])
    assert old["run_failures"] == {"infeasible: the executive cannot fly the tasks ['change_depth'] yet": 2}
    assert rep["task_kinds"] == ["change_depth", "go_to_landmark", "return_home", "take_photo"]
    assert (rep["timing"]["runs_now"], rep["timing"]["runs_skipped"]) == (20, 0)
    assert len(rep["errors"]) == 2 and not rep["interrupted"]
    recs = _lines(tmp_path / RESULTS_FILE)
    assert len(recs) == 20
    assert {r["mission"] for r in recs} == {"photo-home", "old-style"}
    assert next(r for r in recs if r["mission"] == "photo-home" and r["seed"] == 0)["photos"] == ["photo-1.png"]
    # a re-run does only the two runs that raised
    again = run_missions_bench(MISSIONS, range(5), ["ltm", "llm"], tmp_path, mission_fn=standin, progress=False)
    assert (again["timing"]["runs_now"], again["timing"]["runs_skipped"]) == (2, 18)
    assert len(_lines(tmp_path / RESULTS_FILE)) == 22


def test_ctrl_c_keeps_finished_runs_writes_the_report_and_resumes(tmp_path: Path) -> None:
    rep = run_missions_bench(MISSIONS, range(3), ["ltm"], tmp_path, mission_fn=InterruptAfter(4), progress=False)
    assert rep["interrupted"] is True
    assert json.loads((tmp_path / REPORT_FILE).read_text())["interrupted"] is True
    assert rep["timing"]["runs_done"] == 4 and len(_lines(tmp_path / RESULTS_FILE)) == 4
    assert sum(e["runs"] for e in rep["missions"]) == 4
    fn = InterruptAfter(100)
    done = run_missions_bench(MISSIONS, range(3), ["ltm"], tmp_path, mission_fn=fn, progress=False)
    assert fn.calls == 2 and not done["interrupted"]
    keys = [mission_record_key(r) for r in _lines(tmp_path / RESULTS_FILE)]
    assert len(keys) == len(set(keys)) == 6


def test_task_failures_of_summaries_without_tasks_or_with_odd_ones() -> None:
    assert task_failures([{"success": False}, {"tasks": None}, {"tasks": "?"}]) == []
    assert task_failures([{"tasks": [{"action": "surface", "status": "done"}, 3]}]) == [
        {"index": 0, "action": "surface", "cause": "not verified", "reason": "", "example": "", "count": 1}]


# --- the command, through the real entry point -------------------------------------------------------


def _oceanchat(
    *args: str, timeout: float = 300.0, env: dict[str, str] | None = None
) -> subprocess.CompletedProcess[str]:
    return subprocess.run([sys.executable, "-m", "oceanchat", "bench", "missions", *args], capture_output=True,
                          text=True, timeout=timeout, check=False, env={**os.environ, **(env or {})})


BAD_INPUT = [
    (["--scenarios", "no-such-scenario"], "no-such-scenario"),
    (["--pipelines", "ltm,warp"], "unknown pipeline 'warp'"),
    (["--seeds", "5-2"], "--seeds"),
    (["--missions", "no-such-mission"], "unknown mission 'no-such-mission'"),
]
MORE_BAD_INPUT = [
    (["--scenarios", "canyon-hard-v0"], "no mission of the suite"),
    (["--seeds", "0,99999999999"], "--seeds"),
    (["--workers", "0"], "--workers"),
    (["--max-time-s", "0"], "--max-time-s"),
    (["--pipelines", ""], "no pipelines"),
]


def _one_line_error(code: int, stdout: str, stderr: str, message: str) -> None:
    assert code == 2, stderr
    assert "Traceback" not in stderr and stdout == ""
    lines = stderr.strip().splitlines()
    assert len(lines) == 1 and lines[0].startswith("error:") and message in lines[0], lines


def test_bad_input_is_one_line_exit_2_and_writes_nothing(tmp_path: Path) -> None:
    """Through the real ``python -m oceanchat`` entry point (the processes run side by side)."""
    procs = []
    for i, (args, message) in enumerate(BAD_INPUT):
        out = tmp_path / f"out{i}"
        cmd = [sys.executable, "-m", "oceanchat", "bench", "missions", *args, "--out", str(out), "--json"]
        procs.append((subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True), out, message))
    for proc, out, message in procs:
        stdout, stderr = proc.communicate(timeout=120)
        _one_line_error(proc.returncode, stdout, stderr, message)
        assert not out.exists()


@pytest.mark.parametrize(("args", "message"), MORE_BAD_INPUT)
def test_more_bad_input_through_the_cli_main(
    tmp_path: Path, capsys: pytest.CaptureFixture[str], args: list[str], message: str
) -> None:
    from oceanchat.cli import main

    out = tmp_path / "out"
    code = main(["bench", "missions", *args, "--out", str(out), "--json"])
    cap = capsys.readouterr()
    _one_line_error(code, cap.out, cap.err, message)
    assert not out.exists()


def test_a_tiny_real_run_writes_its_files_and_a_rerun_skips_it(tmp_path: Path) -> None:
    out = tmp_path / "out"
    args = ["--missions", TINY, "--seeds", "0", "--pipelines", "ltm", "--workers", "1", "--out", str(out), "--json"]
    res = _oceanchat(*args)
    assert res.returncode == 0, res.stderr
    entries = json.loads(res.stdout)
    assert len(entries) == 1 and ENTRY_KEYS <= set(entries[0])
    assert (entries[0]["mission"], entries[0]["pipeline"], entries[0]["runs"]) == (TINY, "ltm", 1)
    assert 0.0 <= entries[0]["success_ci95"][0] <= entries[0]["success_ci95"][1] <= 1.0
    recs = _lines(out / RESULTS_FILE)
    assert len(recs) == 1
    rec = recs[0]
    assert (rec["mission"], rec["scenario"], rec["seed"], rec["pipeline"], rec["status"]) == (
        TINY, "reef-survey-v0", 0, "ltm", "done")
    assert rec["command"] == "turn right 90 degrees and move forward 20 metres"
    assert {"outcome", "success", "collisions", "mission_time_s", "path_length_m", "planning_time_s"} <= set(rec)
    report = json.loads((out / REPORT_FILE).read_text())
    assert report["missions"] == entries and report["settings"]["missions"] == [TINY]
    assert not (out / "runs").exists()  # no run folder without --keep-runs
    again = _oceanchat(*args)
    assert again.returncode == 0, again.stderr
    assert len(_lines(out / RESULTS_FILE)) == 1
    report = json.loads((out / REPORT_FILE).read_text())
    assert (report["timing"]["runs_now"], report["timing"]["runs_skipped"]) == (0, 1)
    assert json.loads(again.stdout) == entries


@pytest.mark.slow
def test_keep_runs_and_the_terminal_table(tmp_path: Path) -> None:
    out = tmp_path / "out"
    res = _oceanchat("--missions", f"{TINY},reef-turn-left", "--seeds", "1", "--pipelines", "ltm,llm",
                     "--workers", "2", "--out", str(out), "--keep-runs", env={"COLUMNS": "200"})
    assert res.returncode == 0, res.stderr
    assert TINY in res.stdout and "success [95% CI]" in res.stdout and "4 runs now" in res.stdout
    for rec in _lines(out / RESULTS_FILE):
        assert rec["run_dir"] and (Path(rec["run_dir"]) / "summary.json").is_file()
        assert not list(Path(rec["run_dir"]).glob("*.gif"))  # no animation frames
    assert len(list((out / "runs").iterdir())) == 2


@pytest.mark.slow
def test_sigint_keeps_finished_runs_and_writes_the_report(tmp_path: Path) -> None:
    out = tmp_path / "out"
    cmd = [sys.executable, "-m", "oceanchat", "bench", "missions", "--missions", TINY, "--seeds", "0-40",
           "--pipelines", "ltm", "--workers", "1", "--out", str(out)]
    proc = subprocess.Popen(cmd, stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=sigint_as_from_a_terminal)
    try:
        deadline = time.monotonic() + 240
        while time.monotonic() < deadline and len(_lines(out / RESULTS_FILE) if (out / RESULTS_FILE).exists()
                                                  else []) < 2:
            time.sleep(0.2)
        os.kill(proc.pid, signal.SIGINT)
        _, err = proc.communicate(timeout=120)
    finally:
        if proc.poll() is None:
            proc.kill()
    assert proc.returncode == 130, err
    assert "Traceback" not in err and "interrupted" in err
    report = json.loads((out / REPORT_FILE).read_text())
    kept = _lines(out / RESULTS_FILE)
    assert report["interrupted"] is True and 2 <= len(kept) < 41
    assert report["missions"][0]["runs"] == len(kept) == report["timing"]["runs_done"]


def test_a_success_with_an_operators_limit_unverified_is_counted(tmp_path: Path) -> None:
    """success_unverified also counts a run whose summary claims success while one of the operator's limits
    (summary["constraints"]) is not verified."""

    def broken_limit(spec: MissionRunSpec) -> dict[str, Any]:
        rec = standin(spec)
        rec["constraints"] = [{"constraint": "no_go", "limit": "warship", "verified": spec.seed != 0}]
        return rec

    rep = run_missions_bench(MISSIONS[:1], range(3), ["ltm"], tmp_path, mission_fn=broken_limit, progress=False)
    e = rep["missions"][0]
    # seed 0's tasks are all verified but its no-go is not; seeds 1 and 2 are counted for their photo anyway
    assert e["success_unverified"] == 3


def test_run_failures_count_one_cause_over_seeds_once() -> None:
    from oceanchat.bench.missions_bench import run_failures

    why = "every task verified, but the operator's limit min_altitude_m (25.0) was not kept: lowest true altitude {} m"
    recs = [{"success": False, "outcome": "constraint_violated", "reason": why.format(a)} for a in (17.9, 18.5, 19.8)]
    recs.append({"success": True, "outcome": "success", "reason": None})
    assert run_failures(recs) == {"constraint_violated: " + why.replace("25.0", "#").format("#"): 3}
