import json

import pytest

from oceanchat.cli import main
from oceanchat.sim import Simulator
from oceanchat.sim.demo import fly_route
from oceanchat.sim.recording import JsonlWriter, read_jsonl, write_json


def test_simulate_cli_writes_a_run_folder(tmp_path, capsys):
    assert main(["simulate", "canyon-easy-v0", "--max-time", "20", "--json", "--out", str(tmp_path)]) == 0
    summary = json.loads(capsys.readouterr().out)
    assert summary["outcome"] == "time_limit" and not summary["success"]
    run = tmp_path / summary["run_dir"].split("/")[-1]
    traj = read_jsonl(run / "trajectory.jsonl")
    assert len(traj) == 200  # 20 s at 10 Hz control
    assert traj[-1]["time_s"] == pytest.approx(20.0)
    assert json.loads((run / "summary.json").read_text())["seed"] == 0
    assert (run / "map.png").stat().st_size > 10_000


def test_unknown_scenario_is_a_one_line_error(capsys):
    assert main(["simulate", "atlantis-v0"]) == 2
    err = capsys.readouterr().err.strip().splitlines()
    assert len(err) == 1 and "atlantis-v0" in err[0] and "canyon-v0" in err[0]


def test_plot_command(tmp_path, capsys):
    out = tmp_path / "reef.png"
    assert main(["plot", "reef-survey-v0", "--out", str(out)]) == 0
    assert out.stat().st_size > 10_000


@pytest.mark.slow
@pytest.mark.parametrize("scenario", ["canyon-easy-v0", "canyon-hard-v0", "canyon-currents-v0"])
def test_autopilots_fly_the_true_route_without_touching_the_walls(scenario):
    res = fly_route(Simulator(scenario, seed=11), max_time_s=4000)
    assert res.outcome == "reached_end", res.events
    assert res.collisions == 0 and res.min_clearance_m > 2.0


def test_jsonl_survives_a_torn_last_line(tmp_path):
    p = tmp_path / "log.jsonl"
    with JsonlWriter(p) as w:
        w.write({"a": 1})
        w.write({"a": 2})
    with p.open("a") as f:
        f.write('{"a": 3')  # a crash in the middle of a line
    assert [r["a"] for r in read_jsonl(p)] == [1, 2]
    write_json(tmp_path / "s.json", {"x": 1})
    assert json.loads((tmp_path / "s.json").read_text()) == {"x": 1}
