"""Depth-from-RGB error by water type: calibrate on frames rendered in some canyon worlds, evaluate on
frames from other worlds, against the ground-truth depth camera (same pinhole geometry)."""

from __future__ import annotations

import json
import zlib
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import ConfigError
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


# ------------------------------------------------------------------------- frames from flown missions

FLOWN_BANDS_M: tuple[tuple[float, float], ...] = ((0.0, 5.0), (5.0, 15.0), (15.0, 30.0))


def flown_poses(run_dir: str | Path, n: int) -> tuple[str, int, list[RigidBodyState]]:
    """(scenario id, seed, ``n`` true poses evenly spaced in time) of a run folder written by
    ``oceanchat pilot`` (``summary.json`` and ``trajectory.jsonl``; roll and pitch are not recorded and
    taken as level, which is how the vehicle cruises)."""
    d = Path(run_dir)
    summary_p, traj_p = d / "summary.json", d / "trajectory.jsonl"
    if not summary_p.is_file() or not traj_p.is_file():
        raise ConfigError("--run", f"{d} is not a run folder (it needs summary.json and trajectory.jsonl)")
    summary = json.loads(summary_p.read_text(encoding="utf-8"))
    rows = [json.loads(line) for line in traj_p.read_text(encoding="utf-8").splitlines() if line.strip()]
    if len(rows) < 2:
        raise ConfigError("--run", f"{traj_p} holds {len(rows)} samples; fly a mission first")
    idx = np.unique(np.linspace(0, len(rows) - 1, max(1, int(n))).round().astype(int))
    poses = [RigidBodyState(float(rows[i]["time_s"]), np.asarray(rows[i]["position_ned_m"], dtype=float),
                            np.array([0.0, 0.0, float(rows[i]["yaw_rad"])])) for i in idx]
    return str(summary["scenario"]), int(summary["seed"]), poses


def _metered_frames(world: World, water_type: str, poses: Sequence[RigidBodyState], spec: RGBCameraSpec,
                    rng: np.random.Generator) -> list[tuple[CalibrationFrame, np.ndarray]]:
    from oceanchat.sensors.cameras import render_rgb_metered

    depth_spec = DepthCameraSpec.model_validate({
        "width_px": spec.width_px, "height_px": spec.height_px, "hfov_deg": spec.hfov_deg,
        "max_range_m": spec.max_range_m, "orientation_deg": spec.orientation_deg,
    })
    out = []
    for st in poses:
        m = render_rgb_metered(world.raycaster, st, spec, water_type, rng)
        depth = render_depth(world.raycaster, st, depth_spec)
        out.append((CalibrationFrame(m.image.rgb, m.image.range_m, m.image.valid, m.exposure),
                    np.asarray(depth.depth_m)))
    return out


def run_flown_depth_bench(run_dirs: Sequence[str | Path], frames_per_run: int = 24, calib_frames: int = 12,
                          max_range_m: float = 30.0, seed: int = 0) -> dict[str, Any]:
    """Depth-from-RGB on the agent-view frames of flown missions (the forward-down, auto-exposed camera
    of :mod:`oceanchat.viz.agent_view` at ``frames_per_run`` true poses of each run).

    The estimators are calibrated per run's water type on ``calib_frames`` frames of the same camera
    looking at canyon walls and floor in canyon-v0 worlds 0 and 1 (:func:`camera_poses`, pitched by
    the camera's mount), never on the flown world. Reported per run: how much of the flown frames is a
    surface at all and within the water's visibility range, and the errors by true range band for the
    backscatter estimator (given each frame's metered exposure), ULAP and a constant baseline.
    """
    from oceanchat.sensors.optics import visibility_range_m
    from oceanchat.viz.agent_view import agent_view_spec

    spec = agent_view_spec(160)
    geom = CameraGeometry.from_spec(spec)
    calib_worlds = [build_world(get_scenario("canyon-v0"), s) for s in (0, 1)]
    out: dict[str, Any] = {"camera": {"tilt_down_deg": -spec.orientation_deg[1], "hfov_deg": spec.hfov_deg,
                                      "width_px": spec.width_px, "height_px": spec.height_px},
                           "max_range_m": max_range_m, "runs": []}
    calibrated: dict[str, dict[str, Any]] = {}
    for rd in run_dirs:
        scenario, wseed, poses = flown_poses(rd, frames_per_run)
        world = build_world(get_scenario(scenario), wseed)
        wt = world.water_type
        rng = np.random.default_rng([seed, zlib.crc32(f"{scenario}/{wseed}".encode())])
        if wt not in calibrated:
            crng = np.random.default_rng([seed, zlib.crc32(wt.encode())])
            calib = [f for w in calib_worlds
                     for f, _ in _metered_frames(w, wt, camera_poses(w, calib_frames, crng), spec, crng)]
            med = float(np.median(np.concatenate([f.range_m[f.valid & (f.range_m <= max_range_m)] for f in calib])))
            calibrated[wt] = {"constant": med, **{k: AttenuationDepthEstimator.fit(calib, kind=k, max_range_m=max_range_m)
                                                  for k in ("backscatter", "ulap")}}
        test = _metered_frames(world, wt, poses, spec, rng)
        vis = visibility_range_m(wt)
        valid = np.concatenate([f.valid.ravel() for f, _ in test])
        rng_m = np.concatenate([f.range_m.ravel() for f, _ in test])
        row: dict[str, Any] = {
            "run": str(rd), "scenario": scenario, "seed": wseed, "water_type": wt, "frames": len(test),
            "visibility_range_m": round(vis, 2),
            "surface_fraction": round(float(valid.mean()), 4),
            "within_visibility_fraction": round(float((valid & (rng_m <= vis)).mean()), 4),
            "nearest_surface_m": round(float(rng_m[valid].min()), 2) if valid.any() else None,
            "median_surface_m": round(float(np.median(rng_m[valid])), 2) if valid.any() else None,
            "estimators": {},
        }
        for name, est in calibrated[wt].items():
            preds = [to_z_depth(np.full(f.range_m.shape, est) if name == "constant"
                                else est.predict(f.rgb, f.exposure if name == "backscatter" else None),
                                geom.axis_cos) for f, _ in test]
            row["estimators"][name] = {
                f"{lo:g}-{hi:g}_m": depth_metrics(
                    np.concatenate(preds), np.concatenate([z for _, z in test]),
                    np.concatenate([f.valid & (f.range_m > lo) & (f.range_m <= hi) & (z > 0) for f, z in test]))
                for lo, hi in FLOWN_BANDS_M}
        out["runs"].append(row)
    return out


def print_flown_depth_bench(out: dict[str, Any]) -> None:
    """The table of :func:`run_flown_depth_bench`'s result."""
    from rich.console import Console
    from rich.table import Table

    cam = out["camera"]
    t = Table(title=f"oceanchat bench depth --run: agent-view frames of flown missions (forward-down "
                    f"{cam['tilt_down_deg']:g} deg, auto exposure); abs rel / delta<1.25 / pixels by true range")
    for col in ("run", "water", "surface", "within vis", "estimator", *[f"{lo:g}-{hi:g} m" for lo, hi in FLOWN_BANDS_M]):
        t.add_column(col)
    for row in out["runs"]:
        first = True
        for name, res in row["estimators"].items():
            cells = []
            for lo, hi in FLOWN_BANDS_M:
                r = res[f"{lo:g}-{hi:g}_m"]
                cells.append("no pixels" if not r["pixels"] else f"{r['abs_rel']:.2f} / {r['delta_1_25']:.2f} / {r['pixels']}")
            head = ([f"{row['scenario']} s{row['seed']} ({row['frames']} frames)", f"{row['water_type']} "
                     f"({row['visibility_range_m']:g} m)", f"{row['surface_fraction']:.0%}",
                     f"{row['within_visibility_fraction']:.1%}"] if first else ["", "", "", ""])
            t.add_row(*head, name, *cells)
            first = False
    Console(width=160).print(t)
