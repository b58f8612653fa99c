"""Gymnasium environment: transit a canyon from its entry to its exit.

``gymnasium.make("oceanchat.sim:CanyonTransit-v0")`` (the ``module:`` prefix makes Gymnasium import
this package, which registers the id), or ``import oceanchat.sim`` and then
``gymnasium.make("oceanchat/CanyonTransit-v0")``.

Action (Box, 3, in [-1, 1]): heading change (±45° from the current heading), depth change (±5 m from
the current depth) and speed (0 … max speed). Observation (Box, float32): the eight laser ranges
normalised by their maximum (−1 = no hit), DVL altitude, depth, sin/cos of heading, body-frame surge and
sway over ground, and the vector to the canyon exit in the body frame (the exit is known to the
operator, as in the paper). Reward: metres of progress toward the exit per step, −100 on collision,
+100 on reaching the exit (within ``goal_radius_m``).
"""

from __future__ import annotations

from typing import Any

import gymnasium as gym
import numpy as np
from gymnasium import spaces

from oceanchat.core.frames import FloatArray, wrap_to_pi
from oceanchat.sensors import DVLReading, RangeReading, ScalarReading
from oceanchat.sim.events import SimEventKind
from oceanchat.sim.simulator import Simulator
from oceanchat.vehicle import AutopilotSetpoint

OBS_SIZE = 16


class CanyonTransitEnv(gym.Env[np.ndarray, np.ndarray]):
    metadata = {"render_modes": [], "render_fps": 10}  # noqa: RUF012 (Gymnasium declares it this way)

    def __init__(self, scenario: str = "canyon-v0", max_time_s: float = 3600.0, goal_radius_m: float = 25.0):
        self.scenario = scenario
        self.max_time_s = float(max_time_s)
        self.goal_radius_m = float(goal_radius_m)
        self.sim: Simulator | None = None
        self.action_space = spaces.Box(-1.0, 1.0, shape=(3,), dtype=np.float32)
        self.observation_space = spaces.Box(-10.0, 10.0, shape=(OBS_SIZE,), dtype=np.float32)
        self._last_dist = 0.0

    # -- helpers
    def _goal(self) -> FloatArray:
        assert self.sim is not None
        exit_ned = self.sim.world.exit_ned_m
        if exit_ned is None:
            raise ValueError(f"scenario {self.scenario!r} has no canyon exit; CanyonTransit needs a canyon")
        return np.asarray(exit_ned, dtype=float)

    def _vector(self) -> np.ndarray:
        assert self.sim is not None
        obs = self.sim.observation
        rng = obs.get("range", RangeReading)
        ranges = np.asarray(rng.values, dtype=float)
        max_r = np.asarray(rng.max_range_m, dtype=float)
        ranges_n = np.where(ranges >= 0, ranges / max_r, -1.0)
        dvl = obs.get("dvl", DVLReading)
        altitude = float(dvl.altitude_m[0]) if dvl.altitude_valid else -1.0
        vel = np.asarray(dvl.velocity_body_m_s, dtype=float) if dvl.velocity_valid else np.zeros(3)
        depth = obs.get("depth", ScalarReading).value
        heading = obs.get("compass", ScalarReading).value
        # Position for the goal vector: the navigation estimate the vehicle would have (here the
        # true position: this env is for learning control, not navigation).
        pos = self.sim.vehicle.eta[:3]
        d = self._goal()[:2] - pos[:2]
        c, s = np.cos(heading), np.sin(heading)
        goal_body = np.array([c * d[0] + s * d[1], -s * d[0] + c * d[1]])
        v = np.concatenate(
            [
                ranges_n,
                [altitude / 50.0, depth / 100.0, np.sin(heading), np.cos(heading)],
                vel[:2],
                goal_body / 1000.0,
            ]
        )
        return np.clip(v, -10.0, 10.0).astype(np.float32)

    def _distance(self) -> float:
        assert self.sim is not None
        return float(np.linalg.norm(self._goal()[:2] - self.sim.vehicle.eta[:2]))

    # -- gym API
    def reset(self, *, seed: int | None = None, options: dict[str, Any] | None = None):
        super().reset(seed=seed)
        if seed is None:
            seed = int(self.np_random.integers(0, 2**31 - 1))
        if self.sim is None:
            self.sim = Simulator(self.scenario, seed=seed, max_time_s=self.max_time_s)
        else:
            self.sim.reset(seed=seed)
        self._last_dist = self._distance()
        return self._vector(), {"distance_to_exit_m": self._last_dist}

    def step(self, action: np.ndarray):
        assert self.sim is not None, "call reset() first"
        a = np.clip(np.asarray(action, dtype=float), -1.0, 1.0)
        psi = float(self.sim.vehicle.eta[5])
        depth = float(self.sim.vehicle.eta[2])
        params = self.sim.params
        setpoint = AutopilotSetpoint(
            heading_rad=float(wrap_to_pi(psi + a[0] * np.pi / 4)),
            depth_m=float(np.clip(depth + 5.0 * a[1], 1.0, params.depth_rating_m - 1.0)),
            speed_m_s=float((a[2] + 1.0) / 2.0 * params.max_speed_m_s),
        )
        result = self.sim.step(setpoint)
        dist = self._distance()
        reward = self._last_dist - dist
        self._last_dist = dist
        terminated = result.terminated
        if any(e.kind is SimEventKind.COLLISION for e in result.events):
            reward -= 100.0
            terminated = True
        if dist < self.goal_radius_m:
            reward += 100.0
            terminated = True
        info = {"distance_to_exit_m": dist, "events": [e.to_json() for e in result.events]}
        return self._vector(), float(reward), bool(terminated), bool(result.truncated), info
