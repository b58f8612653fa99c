from __future__ import annotations

import json

from oceanchat.cli import main
from oceanchat.language.bench import default_commands_path, load_labelled, run_language_eval


def test_interpret_json(capsys) -> None:
    assert main(["interpret", "--json", "turn left and move forward 20 m"]) == 0
    goal = json.loads(capsys.readouterr().out)
    assert goal["tasks"] == [{"action": "turn_left", "angle_deg": 90.0}, {"action": "move_forward", "distance_m": 20.0}]


def test_interpret_canyon_summary_and_scene_file(capsys, tmp_path) -> None:
    scene = {"vehicle": {"position_m": [0, 0, 5], "heading_deg": 0},
             "objects": [], "regions": [{"id": "gorge_a", "kind": "canyon", "entry_m": [0, 0, 5], "exit_m": [90, 0, 9]}]}
    p = tmp_path / "scene.json"
    p.write_text(json.dumps(scene))
    assert main(["interpret", "--scene", str(p), "navigate through the canyon"]) == 0
    out = capsys.readouterr().out
    assert "canyon_exit" in out and "transit_canyon(region_id=gorge_a)" in out


def test_interpret_errors_are_one_line(capsys) -> None:
    assert main(["interpret", "--json", ""]) == 2
    assert "command: is empty" in capsys.readouterr().err
    assert main(["interpret", "--backend", "nope", "turn left"]) == 2
    assert "--backend" in capsys.readouterr().err


def test_record_and_replay_via_cli(capsys, tmp_path) -> None:
    rec = tmp_path / "r.jsonl"
    assert main(["interpret", "--json", "--record", str(rec), "dive to 30 m"]) == 0
    first = json.loads(capsys.readouterr().out)
    assert main(["interpret", "--json", "--backend", "replay", "--replay", str(rec), "dive to 30 m"]) == 0
    assert json.loads(capsys.readouterr().out) == first


def test_eval_language_cli(capsys) -> None:
    assert main(["eval", "language", "--json"]) == 0
    report = json.loads(capsys.readouterr().out)
    assert report["n"] >= 200


def test_labelled_set_is_big_and_varied() -> None:
    rows = load_labelled(default_commands_path())
    assert len(rows) >= 200
    cats = {r["category"] for r in rows}
    assert {"manoeuvre", "mission", "typo", "units", "clarification", "refusal_envelope", "refusal_offtopic",
            "refusal_impossible"} <= cats


def test_offline_meets_the_targets() -> None:
    r = run_language_eval()
    cat = r["per_category"]
    assert cat["manoeuvre"]["exact_match"] >= 0.98
    assert cat["refusal_envelope"]["exact_match"] == 1.0
    mission_rows = [f for f in r["failures"] if f["category"] == "mission"]
    assert 1 - len(mission_rows) / cat["mission"]["n"] >= 0.95
    assert r["latency_ms"]["median"] < 5.0


def test_eval_counts_a_wrong_answer_as_wrong(tmp_path) -> None:
    p = tmp_path / "l.jsonl"
    p.write_text(json.dumps({"command": "turn left", "category": "m", "expected_kind": "goal",
                             "expected_end_state": "after_tasks",
                             "expected_tasks": [{"action": "turn_right", "angle_deg": 90}]}) + "\n")
    r = run_language_eval(p)
    assert r["exact_match"] == 0.0 and r["per_field"]["kind"] == 1.0 and r["per_field"]["tasks"] == 0.0
