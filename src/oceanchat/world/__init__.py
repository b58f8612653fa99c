"""Ground truth: bathymetry, the canyon generator, real DEMs, landmarks, currents, scenarios.

Only ``world`` and ``sim`` may import this package; planners see observations only.
"""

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
