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


def _raw_cast_ms_per_sim_second(suite: SensorSuite, rc: RayCaster) -> float:
    """The bare ray casts one simulated second of the range finders (10 x 8 rays) and the depth camera
    (2 x 64x48 rays) need, straight through RayCaster.cast: the floor our sensors cannot go below."""
    st = RigidBodyState(0.0, np.array([-100.0, 0.0, 40.0]), np.array([0.0, 0.0, 0.1]))
    ctx = SensorContext(0.0, st, np.zeros(3), rc)
    reqs = [suite.sensors["range"].ray_request(ctx)] * 10 + [suite.sensors["depth_camera"].ray_request(ctx)] * 2
    best = np.inf
    for _ in range(3):
        t0 = time.perf_counter()
        for q in reqs:
            rc.cast(q.origins_ned_m, q.directions_ned, q.max_range_m)
        best = min(best, (time.perf_counter() - t0) * 1e3)
    return best


def test_ranges_and_depth_camera_budget(canyon):
    """Absolute figures depend on the load of the shared machine, so the hard check is relative: the
    suite costs little beyond the ray casts themselves (it batches coinciding sensors into one cast)."""
    cfg = {k: v for k, v in default_sensor_config().items() if k in ("range", "depth_camera")}
    suite = SensorSuite.from_config(cfg, 50)
    ms, raw = np.inf, np.inf
    for _ in range(6):  # interleaved, best of several: other processes share these cores
        ms = min(ms, _ms_per_sim_second(suite, canyon, 50))
        raw = min(raw, _raw_cast_ms_per_sim_second(suite, canyon))
        if ms < 1.5 * raw + 0.5:
            break
    print(f"\nrange 10 Hz + depth camera 64x48 2 Hz: {ms:.2f} ms per simulated second "
          f"(bare casts {raw:.2f} ms; {canyon.n_triangles} triangles)")
    assert ms < 1.5 * raw + 0.5
    assert ms < 20.0  # gross regressions (5 ms is the target on an idle core)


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
    assert ms < 40.0  # gross regressions only; see the relative check above
