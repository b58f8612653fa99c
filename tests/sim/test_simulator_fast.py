"""The simulator's shortened physics path gives the same floats (bit for bit) as the straightforward
one: hull points from the rigid-body view, the current at the vehicle from the field itself."""

from __future__ import annotations

import numpy as np
import pytest

from oceanchat.sim import Simulator
from oceanchat.vehicle import AutopilotSetpoint


def same_bits(a: np.ndarray, b: np.ndarray) -> bool:
    return a.shape == b.shape and a.dtype == b.dtype and a.tobytes() == b.tobytes()


@pytest.mark.parametrize("scenario", ["canyon-short-v0", "canyon-currents-v0"])
def test_hull_points_and_current_equal_the_straightforward_computation(scenario: str) -> None:
    sim = Simulator(scenario, seed=0)
    setpoint = AutopilotSetpoint(
        heading_rad=float(sim.vehicle.eta[5]) + 0.4, depth_m=float(sim.world.operating_depth_m), speed_m_s=1.3
    )
    for _ in range(30):
        sim.step(setpoint)
        rb = sim.vehicle.rigid_body()
        expected = rb.position_ned_m + sim._hull_body @ rb.rotation().T
        assert same_bits(sim.hull_points_ned_m(), expected)
        v = sim.world.current.velocity_ned_m_s(
            np.atleast_2d(np.asarray(sim.vehicle.eta[:3], dtype=float)), sim.time_s, sim._current_state
        )[0]
        got = sim.current_at_vehicle()
        assert same_bits(got, v)
        got[:] = 99.0  # callers get copies
        assert same_bits(sim.current_at_vehicle(), v)
        d = sim.world.hull_clearance_m(expected)
        assert sim.clearance_m() == float(np.min(d)) - sim.params.hull_radius_m
