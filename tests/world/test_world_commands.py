"""The world layer's CLI commands, through the real `oceanchat` entry point."""

from __future__ import annotations

import json

import pytest

from oceanchat.cli import main


def test_scenarios_table_and_json(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenarios"]) == 0
    out = capsys.readouterr().out
    assert "canyon-v0" in out and "reef-survey-v0" in out and "procedural_canyon" in out
    assert main(["scenarios", "--json"]) == 0
    rows = json.loads(capsys.readouterr().out)
    assert {r["id"] for r in rows} >= {"canyon-v0", "juan-de-fuca-v0"}
    assert all(set(r) == {"id", "kind", "description"} for r in rows)


def test_scenario_show(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "show", "canyon-currents-v0"]) == 0
    out = capsys.readouterr().out
    assert "vortex" in out and "Jerlov II" in out and "transit the canyon" in out
    assert main(["scenario", "show", "reef-survey-v0", "--json"]) == 0
    data = json.loads(capsys.readouterr().out)
    assert data["id"] == "reef-survey-v0" and len(data["landmarks"]) == 5


def test_unknown_scenario_is_a_one_line_error(capsys: pytest.CaptureFixture[str]) -> None:
    assert main(["scenario", "show", "atlantis-v0"]) == 2
    err = capsys.readouterr().err
    assert "unknown scenario id 'atlantis-v0'" in err and "Traceback" not in err
