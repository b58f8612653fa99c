"""Short canyons for the closed-loop tests (the registered scenarios are 2 km)."""

from __future__ import annotations

from typing import Any

import pytest

from oceanchat.world import get_scenario


def short_canyon(base: str = "canyon-v0", length_m: float = 600.0, new_id: str = "canyon-short-v0",
                 **update: Any) -> Any:
    spec = get_scenario(base)
    world = spec.world.model_copy(update={"length_m": length_m})
    return spec.model_copy(update={"world": world, "id": new_id, **update})


@pytest.fixture
def short_spec() -> Any:
    return short_canyon()
