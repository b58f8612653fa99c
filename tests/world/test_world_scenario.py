"""Scenario registry and file errors."""

from __future__ import annotations

from pathlib import Path

import pytest

from oceanchat.core.errors import ScenarioFileError, ScenarioNotFoundError
from oceanchat.world.scenario import (
    ProceduralCanyonWorld,
    get_scenario,
    jerlov_water_types,
    list_scenarios,
    load_scenario_file,
)

REQUIRED = {
    "canyon-v0",
    "canyon-easy-v0",
    "canyon-hard-v0",
    "canyon-currents-v0",
    "juan-de-fuca-v0",
    "reef-survey-v0",
}

GOOD = """
id = "my-canyon-v1"
description = "a test canyon"
mission = "transit the canyon from entry to exit"

[world]
kind = "procedural_canyon"
preset = "hard"
length_m = 800.0

[[current]]
kind = "vortex"
centre_route_fraction = 0.3
core_radius_m = 30.0
peak_speed_m_s = 0.3

[water]
jerlov_type = "3C"

[sensors]
range = { hz = 10 }
"""


def write(tmp_path: Path, text: str, name: str = "canyon-v0.toml") -> Path:
    path = tmp_path / name
    path.write_text(text)
    return path


def test_registry_has_the_required_scenarios() -> None:
    specs = list_scenarios()
    ids = [s.id for s in specs]
    assert REQUIRED <= set(ids) and ids == sorted(ids)
    canyon = get_scenario("canyon-v0")
    assert isinstance(canyon.world, ProceduralCanyonWorld) and canyon.world.preset == "medium"
    assert canyon.world.canyon_params().length_m == 2000.0
    assert canyon.current == [] and canyon.vehicle.preset == "ecomapper"
    assert canyon.sim.physics_hz == 50 and canyon.sim.control_hz == 10
    assert "transit the canyon" in canyon.mission
    kinds = {c.kind for c in get_scenario("canyon-currents-v0").current}
    assert {"uniform", "vortex", "turbulence"} <= kinds
    reef = get_scenario("reef-survey-v0")
    assert sorted(lm.kind for lm in reef.landmarks) == [
        "coral_reef",
        "coral_reef",
        "glider",
        "shipwreck",
        "warship",
    ]
    assert get_scenario("juan-de-fuca-v0").world.kind == "real_bathymetry"


def test_unknown_id_lists_known_ones() -> None:
    with pytest.raises(ScenarioNotFoundError, match=r"unknown scenario id 'canyon-v9'.*canyon-v0"):
        get_scenario("canyon-v9")


def test_user_file_loads(tmp_path: Path) -> None:
    spec = load_scenario_file(write(tmp_path, GOOD, "mine.toml"))
    assert spec.id == "my-canyon-v1" and spec.water.jerlov_type == "3C"
    assert spec.sensors == {"range": {"hz": 10}}
    assert spec.world.kind == "procedural_canyon"
    assert spec.world.canyon_params().min_width_m == 60.0  # from the hard preset


@pytest.mark.parametrize(
    ("edit", "message"),
    [
        (
            ("length_m = 800.0", "length_m = 800.0\nmin_width_m = 20"),
            "canyon-v0.toml: world.min_width_m: must be in [60, 400] (got 20)",
        ),
        (
            ("length_m = 800.0", "length_m = 800.0\nwidht_m = 20"),
            "canyon-v0.toml: world.widht_m: unknown key",
        ),
        (("[water]", "[water]\nturbidity = 3"), "canyon-v0.toml: water.turbidity: unknown key"),
        (
            ('jerlov_type = "3C"', 'jerlov_type = "XX"'),
            "canyon-v0.toml: water.jerlov_type: unknown Jerlov water type 'XX'",
        ),
        (
            ("core_radius_m = 30.0", "core_radius_m = -3.0"),
            "canyon-v0.toml: current[0].core_radius_m: must be >= 1.0 (got -3.0)",
        ),
        (
            ("core_radius_m = 30.0", 'core_radius_m = "big"'),
            "canyon-v0.toml: current[0].core_radius_m: input should be a valid number",
        ),
        (('preset = "hard"', 'preset = "insane"'), "canyon-v0.toml: world.preset:"),
        (('kind = "procedural_canyon"', 'kind = "moon"'), "canyon-v0.toml: world:"),
        (('id = "my-canyon-v1"', 'id = "My Canyon"'), "canyon-v0.toml: id: string should match pattern"),
        (
            ("[water]", "[sim]\nphysics_hz = 50\ncontrol_hz = 7\n[water]"),
            "canyon-v0.toml: sim: control_hz (7) must divide physics_hz (50)",
        ),
    ],
)
def test_file_errors_are_one_line_and_name_the_field(
    tmp_path: Path, edit: tuple[str, str], message: str
) -> None:
    old, new = edit
    assert old in GOOD
    with pytest.raises(ScenarioFileError) as info:
        load_scenario_file(write(tmp_path, GOOD.replace(old, new, 1)))
    text = str(info.value)
    assert "\n" not in text
    assert text.startswith(message), text


def test_malformed_toml_and_missing_file(tmp_path: Path) -> None:
    with pytest.raises(ScenarioFileError, match=r"canyon-v0.toml: not valid TOML"):
        load_scenario_file(write(tmp_path, 'id = "x-v0"\n[world\nkind = 3'))
    with pytest.raises(ScenarioFileError, match="no such file"):
        load_scenario_file(tmp_path / "nope.toml")
    with pytest.raises(ScenarioFileError, match=r"world: required field is missing|world.*missing"):
        load_scenario_file(write(tmp_path, 'id = "x-v0"\n'))


def test_open_water_needs_an_explicit_start_and_heading(tmp_path: Path) -> None:
    text = 'id = "ow-v0"\n[world]\nkind = "open_water"\n'
    with pytest.raises(ScenarioFileError, match=r"vehicle.start: this world has no entry"):
        load_scenario_file(write(tmp_path, text))
    ok = text + "[vehicle]\nstart = [0.0, 0.0, 5.0]\nheading = 90.0\n"
    assert load_scenario_file(write(tmp_path, ok)).vehicle.heading == 90.0


def test_dem_file_path_is_resolved_against_the_scenario_folder(tmp_path: Path) -> None:
    text = (
        'id = "dem-v0"\n[world]\nkind = "dem_file"\npath = "sub/dem.npz"\noperating_depth_m = 10.0\n'
        "entry_ne_m = [0.0, 0.0]\nexit_ne_m = [10.0, 0.0]\n"
    )
    spec = load_scenario_file(write(tmp_path, text, "dem.toml"))
    assert spec.world.kind == "dem_file"
    assert Path(spec.world.path) == (tmp_path / "sub" / "dem.npz").resolve()


def test_jerlov_types_come_from_the_package() -> None:
    types = jerlov_water_types()
    assert {"I", "II", "III", "1C", "3C"} <= set(types)
