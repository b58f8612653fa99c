"""Cost of the sensors on a canyon-sized mesh (the project budget: ranges + depth camera well under
5 ms per simulated second). Timings are best-of-several to be robust on a shared 2-core machine."""

from __future__ import annotations

import time

import numpy as np
import pytest
import trimesh

from oceanchat.core.state import RigidBodyState
from oceanchat.sensors import SensorContext, SensorSuite, default_sensor_config, render_rgb
from oceanchat.world.raycast import MeshPart, RayCaster


def _canyon(n: int = 200) -> RayCaster:
    """A V-shaped canyon heightfield, n x n vertices (2 (n-1)^2 triangles; 79k for n = 200), 400 m square."""
    x = np.linspace(-200.0, 200.0, n)
    xx, yy = np.meshgrid(x, x, indexing="ij")
    depth = 60.0 - 0.5 * np.abs(yy) + 2.0 * np.sin(xx / 17.0) * np.cos(yy / 23.0)
    verts = np.column_stack([xx.ravel(), yy.ravel(), depth.ravel()])
    idx = np.arange(n * n).reshape(n, n)
    a, b, c, d = idx[:-1, :-1].ravel(), idx[1:, :-1].ravel(), idx[1:, 1:].ravel(), idx[:-1, 1:].ravel()
    faces = np.concatenate([np.column_stack([a, b, c]), np.column_stack([a, c, d])])
    rc = RayCaster([MeshPart(trimesh.Trimesh(verts, faces, process=False), -1, (0.5, 0.45, 0.35))])
    rc.cast(np.zeros(3), np.array([[1.0, 0.0, 0.0]]), 1.0)
    return rc


@pytest.fixture(scope="module")
def canyon() -> RayCaster:
    return _canyon()


def _ms_per_sim_second(suite: SensorSuite, rc: RayCaster, physics_hz: int, seconds: int = 2) -> float:
    best = np.inf
    for _ in range(3):
        suite.reset(np.random.default_rng(0))
        t0 = time.perf_counter()
        for k in range(physics_hz * seconds):
            st = RigidBodyState(k / physics_hz, np.array([-100.0 + 0.03 * k, 0.0, 40.0]), np.array([0.0, 0.0, 0.1]))
            suite.observe(k, SensorContext(k / physics_hz, st, np.zeros(3), rc))
        best = min(best, (time.perf_counter() - t0) / seconds * 1e3)
    return best


def test_ranges_and_depth_camera_budget(canyon):
    cfg = {k: v for k, v in default_sensor_config().items() if k in ("range", "depth_camera")}
    suite = SensorSuite.from_config(cfg, 50)
    ms = _ms_per_sim_second(suite, canyon, 50)
    print(f"\nrange 10 Hz + depth camera 64x48 2 Hz: {ms:.2f} ms per simulated second ({canyon.n_triangles} tris)")
    assert ms < 5.0


def test_default_suite_and_rgb_frame_cost(canyon):
    suite = SensorSuite.from_config(None, 50)
    ms = _ms_per_sim_second(suite, canyon, 50)
    st = RigidBodyState(0.0, np.array([-100.0, 0.0, 40.0]), np.array([0.0, np.radians(-15.0), 0.1]))
    times = []
    for _ in range(3):
        t0 = time.perf_counter()
        img = render_rgb(canyon, st, {}, "II")
        times.append((time.perf_counter() - t0) * 1e3)
    print(f"\ndefault suite: {ms:.2f} ms per simulated second; RGB 160x120: {min(times):.1f} ms per frame")
    assert img.valid.any()
    assert ms < 10.0
