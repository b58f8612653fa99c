"""Depth-from-RGB error by water type: calibrate on frames rendered in some canyon worlds, evaluate on
frames from other worlds, against the ground-truth depth camera (same pinhole geometry)."""

from __future__ import annotations

import zlib
from collections.abc import Sequence
from typing import Any

import numpy as np

from oceanchat.core.state import RigidBodyState
from oceanchat.perception.depth_from_rgb import (
    AttenuationDepthEstimator,
    CalibrationFrame,
    depth_metrics,
    to_z_depth,
)
from oceanchat.sensors import DepthCameraSpec, RGBCameraSpec, render_depth, render_rgb
from oceanchat.sensors.cameras import CameraGeometry
from oceanchat.world import World, build_world, get_scenario


def camera_poses(world: World, n: int, rng: np.random.Generator) -> list[RigidBodyState]:
    """Poses inside the canyon around the operating depth, each looking at a wall or the floor from a
    distance drawn log-uniformly in 1.5-40 m (so near and far surfaces are equally represented)."""
    route = np.asarray(world.route_ned_m)
    out: list[RigidBodyState] = []
    tries = 0
    while len(out) < n and tries < 100 * n:
        tries += 1
        i = int(rng.integers(1, len(route) - 2))
        base = np.array([route[i, 0], route[i, 1], world.operating_depth_m + rng.uniform(-8.0, 4.0)])
        yaw = float(rng.uniform(-np.pi, np.pi))
        pitch = float(rng.uniform(-0.9, 0.1))  # radians, positive = nose up
        d = np.array([np.cos(pitch) * np.cos(yaw), np.cos(pitch) * np.sin(yaw), -np.sin(pitch)])
        hit = world.raycaster.cast(base, d[None, :], 200.0)
        if not hit.hit[0]:
            continue
        target = float(np.exp(rng.uniform(np.log(1.5), np.log(40.0))))
        back = float(hit.distance_m[0]) - target
        if back < 0:
            continue
        pos = base + d * back
        if float(world.hull_clearance_m(pos[None, :])[0]) < 1.0:
            continue
        out.append(RigidBodyState(0.0, pos, np.array([0.0, pitch, yaw])))
    return out


def render_frames(
    world: World,
    water_type: str,
    poses: Sequence[RigidBodyState],
    rgb_spec: RGBCameraSpec,
    rng: np.random.Generator,
) -> list[tuple[CalibrationFrame, np.ndarray]]:
    """(calibration frame, ground-truth z-depth from the depth camera) for each pose."""
    depth_spec = DepthCameraSpec.model_validate(
        {
            "width_px": rgb_spec.width_px,
            "height_px": rgb_spec.height_px,
            "hfov_deg": rgb_spec.hfov_deg,
            "max_range_m": rgb_spec.max_range_m,
        }
    )
    frames = []
    for st in poses:
        img = render_rgb(world.raycaster, st, rgb_spec, water_type, rng)
        depth = render_depth(world.raycaster, st, depth_spec)
        frames.append((CalibrationFrame(img.rgb, img.range_m, img.valid), np.asarray(depth.depth_m)))
    return frames


def run_depth_bench(
    water_types: Sequence[str] = ("I", "II", "III", "1C", "3C", "5C"),
    scenario: str = "canyon-v0",
    calib_seeds: Sequence[int] = (0, 1),
    test_seeds: Sequence[int] = (2, 3),
    frames_per_world: int = 12,
    max_range_m: float = 30.0,
    seed: int = 0,
) -> dict[str, Any]:
    spec = get_scenario(scenario)
    rgb_spec = RGBCameraSpec.model_validate({"width_px": 160, "height_px": 120, "max_range_m": 100.0})
    geom = CameraGeometry.from_spec(rgb_spec)
    worlds = {s: build_world(spec, s) for s in (*calib_seeds, *test_seeds)}
    out: dict[str, Any] = {
        "scenario": scenario,
        "max_range_m": max_range_m,
        "calibration_worlds": list(calib_seeds),
        "test_worlds": list(test_seeds),
        "frames_per_world": frames_per_world,
        "water_types": {},
    }
    for wt in water_types:
        rng = np.random.default_rng([seed, zlib.crc32(wt.encode())])  # stable across processes
        calib = [
            f
            for s in calib_seeds
            for f, _ in render_frames(
                worlds[s], wt, camera_poses(worlds[s], frames_per_world, rng), rgb_spec, rng
            )
        ]
        test = [
            ft
            for s in test_seeds
            for ft in render_frames(
                worlds[s], wt, camera_poses(worlds[s], frames_per_world, rng), rgb_spec, rng
            )
        ]
        row: dict[str, Any] = {}
        # baseline: one constant range for every pixel (the calibration median) -- what "no cue" scores
        med = float(
            np.median(np.concatenate([f.range_m[f.valid & (f.range_m <= max_range_m)] for f in calib]))
        )
        estimators: dict[str, Any] = {"constant": None}
        for kind in ("ulap", "backscatter"):
            estimators[kind] = AttenuationDepthEstimator.fit(calib, kind=kind, max_range_m=max_range_m)
        for name, est in estimators.items():
            preds = [
                to_z_depth(
                    np.full(f.range_m.shape, med) if est is None else est.predict(f.rgb), geom.axis_cos
                )
                for f, _ in test
            ]
            row[name] = {}
            for lo, hi in ((0.0, 5.0), (5.0, 15.0), (15.0, max_range_m)):
                masks = [f.valid & (f.range_m > lo) & (f.range_m <= hi) & (z > 0) for f, z in test]
                row[name][f"{lo:g}-{hi:g}_m"] = depth_metrics(
                    np.concatenate(preds), np.concatenate([z for _, z in test]), np.concatenate(masks)
                )
        out["water_types"][wt] = row
    return out
