"""Ground truth: bathymetry, the canyon generator, real DEMs, landmarks, currents, scenarios.

Only ``world`` and ``sim`` may import this package; planners see observations only.
The names below load their modules on first use (trimesh and scipy are heavy).
"""

from __future__ import annotations

from typing import TYPE_CHECKING

from oceanchat.core.lazy import lazy_exports

if TYPE_CHECKING:
    from oceanchat.world.bathymetry import Bathymetry
    from oceanchat.world.canyon import (
        CANYON_PRESETS,
        CanyonParams,
        CanyonWorldParts,
        canyon_preset,
        free_width_m,
        generate_canyon,
    )
    from oceanchat.world.currents import (
        CurrentField,
        CurrentState,
        DoubleGyre,
        GaussMarkovTurbulence,
        LambOseenVortex,
        MeanderingJet,
        StratifiedCurrent,
        UniformCurrent,
    )
    from oceanchat.world.dem import juan_de_fuca, load_dem
    from oceanchat.world.landmarks import Landmark, make_landmark
    from oceanchat.world.scenario import (
        ScenarioSpec,
        get_scenario,
        list_scenarios,
        load_scenario_file,
        resolve_scenario,
        scenario_ids,
    )
    from oceanchat.world.world import World, build_world, clear_world_cache

_HOMES = {
    "Bathymetry": "oceanchat.world.bathymetry",
    "CANYON_PRESETS": "oceanchat.world.canyon",
    "CanyonParams": "oceanchat.world.canyon",
    "CanyonWorldParts": "oceanchat.world.canyon",
    "CurrentField": "oceanchat.world.currents",
    "CurrentState": "oceanchat.world.currents",
    "DoubleGyre": "oceanchat.world.currents",
    "GaussMarkovTurbulence": "oceanchat.world.currents",
    "LambOseenVortex": "oceanchat.world.currents",
    "Landmark": "oceanchat.world.landmarks",
    "MeanderingJet": "oceanchat.world.currents",
    "ScenarioSpec": "oceanchat.world.scenario",
    "StratifiedCurrent": "oceanchat.world.currents",
    "UniformCurrent": "oceanchat.world.currents",
    "World": "oceanchat.world.world",
    "build_world": "oceanchat.world.world",
    "canyon_preset": "oceanchat.world.canyon",
    "clear_world_cache": "oceanchat.world.world",
    "free_width_m": "oceanchat.world.canyon",
    "generate_canyon": "oceanchat.world.canyon",
    "get_scenario": "oceanchat.world.scenario",
    "juan_de_fuca": "oceanchat.world.dem",
    "list_scenarios": "oceanchat.world.scenario",
    "load_dem": "oceanchat.world.dem",
    "load_scenario_file": "oceanchat.world.scenario",
    "make_landmark": "oceanchat.world.landmarks",
    "resolve_scenario": "oceanchat.world.scenario",
    "scenario_ids": "oceanchat.world.scenario",
}
__all__ = [
    "CANYON_PRESETS",
    "Bathymetry",
    "CanyonParams",
    "CanyonWorldParts",
    "CurrentField",
    "CurrentState",
    "DoubleGyre",
    "GaussMarkovTurbulence",
    "LambOseenVortex",
    "Landmark",
    "MeanderingJet",
    "ScenarioSpec",
    "StratifiedCurrent",
    "UniformCurrent",
    "World",
    "build_world",
    "canyon_preset",
    "clear_world_cache",
    "free_width_m",
    "generate_canyon",
    "get_scenario",
    "juan_de_fuca",
    "list_scenarios",
    "load_dem",
    "load_scenario_file",
    "make_landmark",
    "resolve_scenario",
    "scenario_ids",
]
__getattr__, __dir__ = lazy_exports(__name__, _HOMES)
