"""Simulator speed: dynamics alone, dynamics with the paper's sensors, and RGB frame time.

Figures are simulated seconds per wall second ("x real time"), measured on the machine at hand.
"""

from __future__ import annotations

import time
from typing import Any

import numpy as np

from oceanchat.sim.simulator import Simulator
from oceanchat.vehicle import ActuatorCommand, AutopilotSetpoint, VehicleDynamics, load_preset

# The configuration: eight range finders at 10 Hz and a 64x48 depth camera at 2 Hz.
PAPER_SENSORS: dict[str, Any] = {
    "range": {"hz": 10},
    "depth_camera": {"hz": 2, "width_px": 64, "height_px": 48},
    "rgb": {"enabled": False},
}


def bench_dynamics(
    preset: str = "ecomapper", sim_seconds: float = 600.0, physics_hz: int = 50, control_hz: int = 10
) -> dict[str, float]:
    """Integrate the 6-DOF model alone (autopilot-rate batches of physics steps)."""
    params = load_preset(preset)
    dyn = VehicleDynamics(params)
    state = dyn.initial_state(position_ned_m=np.array([0.0, 0.0, 20.0]), yaw_rad=0.0, surge_m_s=1.0)
    cmd = ActuatorCommand(rudder_rad=0.05, stern_rad=0.0, rpm=0.6 * params.max_rpm)
    current = np.zeros(3)
    dt = 1.0 / physics_hz
    n = physics_hz // control_hz
    state = dyn.step(state, cmd, current, dt, n_steps=n)  # warm the JIT
    periods = int(sim_seconds * control_hz)
    t0 = time.perf_counter()
    for _ in range(periods):
        state = dyn.step(state, cmd, current, dt, n_steps=n)
    wall = time.perf_counter() - t0
    steps = periods * n
    return {
        "sim_s": periods / control_hz,
        "wall_s": wall,
        "real_time_factor": (periods / control_hz) / wall,
        "us_per_physics_step": 1e6 * wall / steps,
    }


def bench_simulator(
    scenario: str = "canyon-v0", sim_seconds: float = 300.0, seed: int = 0
) -> dict[str, float]:
    """Full simulator steps with autopilots, collision checks and the paper's sensors."""
    t_build = time.perf_counter()
    sim = Simulator(scenario, seed=seed, sensors=PAPER_SENSORS)
    build_s = time.perf_counter() - t_build
    sim.step(
        AutopilotSetpoint(
            heading_rad=float(sim.vehicle.eta[5]),
            depth_m=float(sim.vehicle.eta[2]),
            speed_m_s=sim.params.cruise_speed_m_s,
        )
    )
    setpoint = AutopilotSetpoint(
        heading_rad=float(sim.vehicle.eta[5]),
        depth_m=float(sim.world.operating_depth_m),
        speed_m_s=sim.params.cruise_speed_m_s,
    )
    periods = int(sim_seconds * sim.control_hz)
    t0 = time.perf_counter()
    done = 0
    for _ in range(periods):
        r = sim.step(setpoint)
        done += 1
        if r.terminated:
            sim.reset()
    wall = time.perf_counter() - t0
    sim_s = done / sim.control_hz
    return {
        "world_build_s": build_s,
        "sim_s": sim_s,
        "wall_s": wall,
        "real_time_factor": sim_s / wall,
        "triangles": float(sim.world.raycaster.n_triangles),
    }


def bench_rgb(
    scenario: str = "canyon-v0", frames: int = 10, width: int = 160, height: int = 120, seed: int = 0
) -> dict[str, float]:
    """Time per RGB frame rendered from the start pose of ``scenario``."""
    from oceanchat.sensors import RGBCameraSpec, render_rgb

    sim = Simulator(scenario, seed=seed, sensors=PAPER_SENSORS)
    state = sim.vehicle.rigid_body()
    cfg = RGBCameraSpec.model_validate({"width_px": width, "height_px": height})
    rng = np.random.default_rng(seed)
    render_rgb(sim.world.raycaster, state, cfg, sim.world.water_type, rng)  # warm-up
    t0 = time.perf_counter()
    for _ in range(frames):
        render_rgb(sim.world.raycaster, state, cfg, sim.world.water_type, rng)
    wall = time.perf_counter() - t0
    return {"frames": float(frames), "ms_per_frame": 1e3 * wall / frames, "width": width, "height": height}
