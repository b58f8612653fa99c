"""Pictures of a mission: the belief map with planned and flown paths (``map.png``) and an animation in
the spirit of the OceanChat paper's Fig. 5 (agent-view RGB, depth map, laser beams as green lines over
the top-down belief map), written as a GIF with imageio.

Frames are composed directly in numpy (no matplotlib per frame), so 200 frames take a few seconds.
The RGB picture is rendered from the *true* pose: it is a picture for the user, never an input to
the planners.
"""

from __future__ import annotations

import math
from collections.abc import Sequence
from pathlib import Path
from typing import Any

import numpy as np

from oceanchat.core.errors import check_range
from oceanchat.core.frames import FloatArray

# belief colours: unknown, free, occupied (RGB uint8)
_UNKNOWN = np.array([60, 60, 70], dtype=np.uint8)
_FREE = np.array([20, 60, 120], dtype=np.uint8)
_OCC = np.array([235, 200, 120], dtype=np.uint8)


def plot_belief_map(
    grid: Any,
    path: str | Path,
    *,
    flown_ned_m: FloatArray | None = None,
    nav_ned_m: FloatArray | None = None,
    planned_paths: Sequence[FloatArray] = (),
    entry_ne_m: FloatArray | None = None,
    exit_ne_m: FloatArray | None = None,
    title: str = "",
) -> Path:
    """Save the belief ``grid`` (an OccupancyGrid) from above, east to the right and north up, with the
    planned paths (thin), the vehicle's own estimate of its path and the true flown path."""
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    states = grid.states()
    known = states != -1
    if known.any():
        ii = np.flatnonzero(known.any(axis=1))
        jj = np.flatnonzero(known.any(axis=0))
        pad = 20
        i0, i1 = max(ii[0] - pad, 0), min(ii[-1] + pad + 1, states.shape[0])
        j0, j1 = max(jj[0] - pad, 0), min(jj[-1] + pad + 1, states.shape[1])
    else:
        i0, i1, j0, j1 = 0, states.shape[0], 0, states.shape[1]
    img = _colour(states[i0:i1, j0:j1])
    res = grid.spec.resolution_m
    n0, e0 = grid.spec.origin_ne_m
    extent = (e0 + j0 * res, e0 + j1 * res, n0 + i0 * res, n0 + i1 * res)
    h_m, w_m = (i1 - i0) * res, (j1 - j0) * res
    fig_h = 9.0
    fig_w = max(4.0, min(14.0, fig_h * w_m / max(h_m, 1.0) + 2.0))
    fig, ax = plt.subplots(figsize=(fig_w, fig_h), dpi=100)
    ax.imshow(img, origin="lower", extent=extent, interpolation="nearest")
    for k, p in enumerate(planned_paths):
        p = np.asarray(p)
        if len(p):
            ax.plot(p[:, 1], p[:, 0], "-", color="tab:green", lw=0.7, alpha=0.8, label="planned" if k == 0 else None)
    if nav_ned_m is not None and len(nav_ned_m):
        ax.plot(nav_ned_m[:, 1], nav_ned_m[:, 0], "--", color="w", lw=1.0, label="navigation estimate")
    if flown_ned_m is not None and len(flown_ned_m):
        ax.plot(flown_ned_m[:, 1], flown_ned_m[:, 0], "-", color="tab:red", lw=1.4, label="flown (true)")
    if entry_ne_m is not None:
        ax.plot(entry_ne_m[1], entry_ne_m[0], "g^", ms=9, label="entry")
    if exit_ne_m is not None:
        ax.plot(exit_ne_m[1], exit_ne_m[0], "r*", ms=13, label="exit")
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(title or "belief map at the end (dark: unknown, blue: free, sand: occupied)", fontsize=9)
    ax.legend(loc="upper left", fontsize=7, framealpha=0.7)
    out = Path(path)
    fig.tight_layout()
    fig.savefig(out)
    plt.close(fig)
    return out


def _colour(states: np.ndarray) -> np.ndarray:
    img = np.empty((*states.shape, 3), dtype=np.uint8)
    img[:] = _UNKNOWN
    img[states == 0] = _FREE
    img[states == 1] = _OCC
    return img


def _resize_nearest(img: np.ndarray, h: int, w: int) -> np.ndarray:
    ii = (np.arange(h) * img.shape[0] / h).astype(int)
    jj = (np.arange(w) * img.shape[1] / w).astype(int)
    return img[ii][:, jj]


def depth_colour_image(depth_m: np.ndarray, max_m: float = 50.0) -> np.ndarray:
    """A depth image (m; negative = no return) as RGB uint8: near is bright, far dark (viridis)."""
    from matplotlib import colormaps

    d = np.asarray(depth_m, dtype=float)
    x = np.clip(np.where(d < 0, max_m, d) / max_m, 0.0, 1.0)
    rgb = (colormaps["viridis"](1.0 - x)[..., :3] * 255).astype(np.uint8)
    rgb[d < 0] = (15, 15, 25)
    return rgb


def _draw_line(img: np.ndarray, p0: tuple[float, float], p1: tuple[float, float], colour: np.ndarray) -> None:
    """Draw a line (pixel coordinates row, col) by dense sampling."""
    n = int(max(abs(p1[0] - p0[0]), abs(p1[1] - p0[1]))) + 1
    r = np.linspace(p0[0], p1[0], n).round().astype(int)
    c = np.linspace(p0[1], p1[1], n).round().astype(int)
    ok = (r >= 0) & (r < img.shape[0]) & (c >= 0) & (c < img.shape[1])
    img[r[ok], c[ok]] = colour


def _map_panel(frame: Any, size_px: int) -> np.ndarray:
    st = frame.belief_states
    img = _colour(st)[::-1]  # north up: row 0 is the largest north
    img = _resize_nearest(img, size_px, int(size_px * st.shape[1] / max(st.shape[0], 1)) or 1)
    out = np.zeros((size_px, size_px, 3), dtype=np.uint8)
    out[:] = _UNKNOWN
    w = min(img.shape[1], size_px)
    out[:, :w] = img[:, :w]
    res = frame.resolution_m
    n0, e0 = frame.belief_origin_ne_m
    sy = size_px / max(st.shape[0] * res, 1e-9)
    sx = size_px / max(st.shape[1] * res, 1e-9) * (img.shape[1] / size_px if img.shape[1] else 1.0)

    def px(ne: FloatArray) -> tuple[float, float]:
        return (size_px - 1 - (ne[0] - n0) * sy, (ne[1] - e0) * sx)

    green = np.array([40, 230, 60], dtype=np.uint8)
    for seg, hit in zip(frame.beams_ne_m, frame.beam_hit, strict=False):
        _draw_line(out, px(seg[0]), px(seg[1]), green if hit else np.array([20, 120, 30], np.uint8))
    r, c = px(frame.nav_ne_m)
    h = (math.cos(frame.yaw_rad), math.sin(frame.yaw_rad))
    _draw_line(out, (r, c), (r - 8 * h[0], c + 8 * h[1]), np.array([255, 60, 60], np.uint8))
    rr, cc = round(r), round(c)
    out[max(rr - 2, 0) : rr + 3, max(cc - 2, 0) : cc + 3] = (255, 60, 60)
    return out


def compose_frame(frame: Any, rgb: np.ndarray | None, panel_px: int = 200) -> np.ndarray:
    """One animation image: [agent-view RGB | depth map | belief map with beams], (H, 3W, 3) uint8."""
    h = int(panel_px * 3 / 4)
    rgb_p = _resize_nearest(rgb, h, panel_px) if rgb is not None else np.zeros((h, panel_px, 3), np.uint8)
    dep_p = _resize_nearest(depth_colour_image(frame.depth_m), h, panel_px)
    top = np.zeros((panel_px, 2 * panel_px, 3), dtype=np.uint8)
    top[:h, :panel_px] = rgb_p
    top[:h, panel_px:] = dep_p
    # a progress bar under the two camera panels: distance to go is unknown scale, show time instead
    return np.concatenate([top, _map_panel(frame, panel_px)], axis=1)


def write_animation(
    frames: Sequence[Any],
    path: str | Path,
    *,
    raycaster: Any = None,
    water_type: str = "II",
    fps: float = 8.0,
    rgb_width_px: int = 128,
    panel_px: int = 200,
) -> Path:
    """Write ``frames`` (executive :class:`~oceanchat.harness.Frame`) as a GIF. With a ``raycaster``
    (the world's, for the picture only) each frame gets an agent-view RGB image rendered from the true
    pose at ``rgb_width_px`` x 3/4 of it."""
    import imageio.v2 as imageio

    check_range("fps", fps, 0.5, 60.0, "1/s")
    images = []
    cam = {"width_px": int(rgb_width_px), "height_px": int(rgb_width_px * 3 // 4), "hfov_deg": 90.0}
    for fr in frames:
        rgb = None
        if raycaster is not None:
            from oceanchat.sensors import render_rgb

            rgb = np.asarray(render_rgb(raycaster, fr.true_state, cam, water_type).rgb)
        images.append(compose_frame(fr, rgb, panel_px))
    out = Path(path)
    if images:
        imageio.mimsave(out, images, duration=1.0 / fps, loop=0)  # type: ignore[arg-type]
    return out
