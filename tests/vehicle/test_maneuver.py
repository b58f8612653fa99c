"""Manoeuvre and identification tools, and the ``oceanchat vehicle`` CLI."""

from __future__ import annotations

import json
import math

import numpy as np
import pytest
import typer

import oceanchat.cli as cli
from oceanchat.core.errors import ConfigError, ParameterRangeError
from oceanchat.vehicle import load_preset
from oceanchat.vehicle.commands import register
from oceanchat.vehicle.maneuver import ManeuverResult, PlanningModel, identify_planning_model, run_maneuver


def test_turning_maneuver_matches_fossen_and_track_geometry() -> None:
    res = run_maneuver("remus100", rpm=1000, rudder_deg=15, duration_s=240, record_trajectory=True)
    assert isinstance(res, ManeuverResult) and res.status == "steady"
    assert res.turning_diameter_m == pytest.approx(41.0, rel=0.03)
    assert res.steady_yaw_rate_rad_s > 0
    # the through-water diameter equals the geometric one of the last 60 s of track (still water)
    xy = np.array(res.trajectory)[-60:, 1:3]
    a = np.c_[2 * xy, np.ones(len(xy))]
    c = np.linalg.lstsq(a, (xy**2).sum(axis=1), rcond=None)[0]
    assert 2 * math.sqrt(c[2] + c[0] ** 2 + c[1] ** 2) == pytest.approx(res.turning_diameter_m, rel=0.005)
    json.dumps(res.to_dict())  # JSON-able


def test_straight_run_has_no_turning_diameter() -> None:
    res = run_maneuver("remus100", rpm=1525, rudder_deg=0, duration_s=120)
    assert res.turning_diameter_m is None
    assert res.steady_surge_m_s == pytest.approx(2.55, rel=0.03)
    assert res.trajectory is None
    assert res.final_position_ned_m[0] > 200.0


def test_current_drifts_the_track_but_not_the_through_water_speed() -> None:
    calm = run_maneuver("ecomapper", rpm=1005, rudder_deg=0, duration_s=100)
    crossed = run_maneuver("ecomapper", rpm=1005, rudder_deg=0, duration_s=100,
                           current_speed_m_s=0.3, current_dir_deg=90.0)
    assert crossed.steady_speed_through_water_m_s == pytest.approx(calm.steady_speed_through_water_m_s, rel=0.01)
    assert crossed.final_position_ned_m[1] - calm.final_position_ned_m[1] == pytest.approx(30.0, rel=0.05)


def test_maneuver_rejects_out_of_range() -> None:
    with pytest.raises(ParameterRangeError, match="rpm"):
        run_maneuver("remus100", rpm=1600, rudder_deg=0)
    with pytest.raises(ParameterRangeError, match="rudder_deg"):
        run_maneuver("remus100", rpm=1000, rudder_deg=-16)
    with pytest.raises(ParameterRangeError, match="stern_deg"):
        run_maneuver("remus100", rpm=1000, rudder_deg=0, stern_deg=20)
    with pytest.raises(ParameterRangeError, match="duration_s"):
        run_maneuver("remus100", rpm=1000, rudder_deg=0, duration_s=1)
    with pytest.raises(ConfigError, match="physics_hz"):
        run_maneuver("remus100", rpm=1000, rudder_deg=0, physics_hz=33.3)
    with pytest.raises(ConfigError, match="preset"):
        run_maneuver("submarine", rpm=1000, rudder_deg=0)


def test_identify_planning_model() -> None:
    pm = identify_planning_model("remus100", 1000)
    assert isinstance(pm, PlanningModel)
    assert pm.cruise_speed_m_s == pytest.approx(load_preset("remus100").steady_surge_m_s(1000), rel=0.01)
    assert pm.min_turn_radius_m == pytest.approx(20.5, rel=0.03)
    # unicycle consistency: the turn is slower than the straight run, V_turn = R r
    assert pm.min_turn_radius_m * pm.max_yaw_rate_rad_s < pm.cruise_speed_m_s
    eco = identify_planning_model("ecomapper")
    assert eco.rpm == load_preset("ecomapper").cruise_rpm
    assert eco.cruise_speed_m_s == pytest.approx(1.3, rel=0.03)
    with pytest.raises(ConfigError, match="rpm"):
        identify_planning_model("ecomapper", 0)


@pytest.fixture
def vehicle_only_cli(monkeypatch: pytest.MonkeyPatch) -> None:
    """The real ``oceanchat.cli.main`` with only the vehicle commands registered, so that these
    tests do not depend on the other layers' commands."""
    app = typer.Typer(pretty_exceptions_enable=False, no_args_is_help=True)
    register(app)
    monkeypatch.setattr(cli, "app", app)
    monkeypatch.setattr(cli, "_register", lambda argv=None: None)


def test_cli_maneuver_json(vehicle_only_cli: None, capsys: pytest.CaptureFixture[str]) -> None:
    rc = cli.main(["vehicle", "maneuver", "--preset", "remus100", "--rpm", "1000", "--rudder", "15",
                   "--duration", "200", "--json"])
    assert rc == 0
    data = json.loads(capsys.readouterr().out)
    assert data["preset"] == "remus100" and data["status"] == "steady"
    assert data["turning_diameter_m"] == pytest.approx(41.0, rel=0.03)
    assert len(data["final_position_ned_m"]) == 3


def test_cli_maneuver_with_current_text(vehicle_only_cli: None, capsys: pytest.CaptureFixture[str]) -> None:
    rc = cli.main(["vehicle", "maneuver", "--preset", "ecomapper", "--rpm", "1005", "--rudder", "0",
                   "--duration", "60", "--current-speed", "0.2", "--current-dir", "90"])
    assert rc == 0
    out = capsys.readouterr().out
    assert "ecomapper" in out and "no turn" in out


def test_cli_identify_and_presets_json(vehicle_only_cli: None, capsys: pytest.CaptureFixture[str]) -> None:
    assert cli.main(["vehicle", "identify", "--preset", "ecomapper", "--json"]) == 0
    pm = json.loads(capsys.readouterr().out)
    assert pm["cruise_speed_m_s"] == pytest.approx(1.3, rel=0.03) and pm["min_turn_radius_m"] > 5
    assert cli.main(["vehicle", "presets", "--json"]) == 0
    names = [row["name"] for row in json.loads(capsys.readouterr().out)]
    assert names == ["ecomapper", "remus100"]


@pytest.mark.parametrize(
    ("argv", "field"),
    [
        (["vehicle", "maneuver", "--rpm", "2000"], "rpm"),
        (["vehicle", "maneuver", "--rpm", "1000", "--rudder", "20"], "rudder_deg"),
        (["vehicle", "maneuver", "--preset", "nope", "--rpm", "1000"], "preset"),
        (["vehicle", "identify", "--preset", "remus100", "--rpm", "-5"], "rpm"),
    ],
)
def test_cli_bad_input_is_one_line_exit_2(
    vehicle_only_cli: None, capsys: pytest.CaptureFixture[str], argv: list[str], field: str
) -> None:
    assert cli.main(argv) == 2
    err = capsys.readouterr().err.strip()
    assert err.startswith("error:") and field in err and "\n" not in err


def test_full_cli_registers_vehicle(capsys: pytest.CaptureFixture[str]) -> None:
    """The unpatched CLI (all layers registered) exposes ``oceanchat vehicle presets``."""
    assert cli.main(["vehicle", "presets"]) == 0
    assert "remus100" in capsys.readouterr().out
