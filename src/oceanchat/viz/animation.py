"""Pictures of a mission: the belief map with planned and flown paths (``map.png``) and an animation in
the spirit of the OceanChat paper's Fig. 5 (agent-view RGB, depth map, laser beams as green lines over
the top-down belief map), written as a GIF with imageio.

Frames are composed directly in numpy (no matplotlib per frame), so 200 frames take a few seconds.
The RGB picture is rendered from the *true* pose: it is a picture for the user, never an input to
the planners.
"""

from __future__ import annotations

import math
import re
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


MAP_MIN_ASPECT = 0.5
"""The map's area is widened (never cropped) so that its width / height lies in [MAP_MIN_ASPECT,
1 / MAP_MIN_ASPECT]: a 2 km canyon 300 m wide still reads as a map, not a strip."""
_STATUS_MARK = {"done": "done", "failed": "FAILED", "skipped": "skipped", "pending": "not reached",
                "active": "in progress"}


def _nice_length(span_m: float) -> float:
    """A round scale-bar length of about a fifth of ``span_m`` (1, 2 or 5 x 10^k m)."""
    target = max(span_m / 5.0, 1e-3)
    k = math.floor(math.log10(target))
    for m in (5.0, 2.0, 1.0):
        if m * 10**k <= target:
            return m * 10**k
    return 10.0**k


def _mpl_colour(c: np.ndarray) -> tuple[float, float, float]:
    return (float(c[0]) / 255.0, float(c[1]) / 255.0, float(c[2]) / 255.0)


def task_lines(tasks: Sequence[dict[str, Any]]) -> list[str]:
    """The run summary's ``tasks`` as one line each: ``"1. photo wreck: done, verified"``."""
    out = []
    for k, t in enumerate(tasks, 1):
        action = str(t.get("action", "?")).replace("_", " ")
        target = t.get("target")
        status = str(t.get("status", "?"))
        word = _STATUS_MARK.get(status, status)
        if status == "done":
            word += ", verified" if t.get("verified") else ", NOT verified"
        what = action if not target or str(target) in action else f"{action} {target}"
        out.append(f"{k}. {what.replace('_', ' ')}: {word}")
    return out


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
    landmarks: Sequence[Any] = (),
    tasks: Sequence[dict[str, Any]] = (),
    start_ne_m: FloatArray | None = None,
) -> Path:
    """Save the belief ``grid`` (an OccupancyGrid) from above, east to the right and north up.

    Drawn: the belief (colours explained in the legend), the true flown path (wide, underneath), the
    planned paths and the vehicle's own estimate over it (so that neither hides under the flown line),
    entry / exit / start, the named ``landmarks`` (objects with ``id`` and ``position_ned_m``), a scale
    bar and a north arrow. Beside the map, outside the data: the legend and the ``tasks`` of the run
    summary with their statuses. The area is padded to a readable aspect (:data:`MAP_MIN_ASPECT`).
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.patheffects as pe
    import matplotlib.pyplot as plt
    from matplotlib.lines import Line2D
    from matplotlib.patches import Patch
    from mpl_toolkits.axes_grid1.anchored_artists import AnchoredSizeBar

    states = grid.states()
    known = states != -1
    res = grid.spec.resolution_m
    n0, e0 = grid.spec.origin_ne_m
    pts: list[np.ndarray] = []
    for arr in (flown_ned_m, nav_ned_m, *planned_paths):
        if arr is not None and len(arr):
            pts.append(np.asarray(arr, dtype=float)[:, :2])
    for p in (entry_ne_m, exit_ne_m, start_ne_m, *(lm.position_ned_m for lm in landmarks)):
        if p is not None:
            pts.append(np.asarray(p, dtype=float)[None, :2])
    free = states == 0  # the water the vehicle saw (the belief may hold a prior frame of walls far out)
    if free.any() or (not pts and known.any()):
        seen = free if free.any() else known
        ii = np.flatnonzero(seen.any(axis=1))
        jj = np.flatnonzero(seen.any(axis=0))
        pts.append(np.array([[n0 + ii[0] * res, e0 + jj[0] * res], [n0 + (ii[-1] + 1) * res, e0 + (jj[-1] + 1) * res]]))
    if pts:
        allp = np.concatenate(pts)
        lo_n, lo_e = allp.min(axis=0) - 30.0
        hi_n, hi_e = allp.max(axis=0) + 30.0
    else:
        lo_n, lo_e = n0, e0
        hi_n, hi_e = n0 + states.shape[0] * res, e0 + states.shape[1] * res
    h_m, w_m = max(hi_n - lo_n, 1.0), max(hi_e - lo_e, 1.0)
    if w_m / h_m < MAP_MIN_ASPECT:  # too tall: widen east-west about the centre
        pad = (MAP_MIN_ASPECT * h_m - w_m) / 2
        lo_e, hi_e, w_m = lo_e - pad, hi_e + pad, MAP_MIN_ASPECT * h_m
    elif h_m / w_m < MAP_MIN_ASPECT:
        pad = (MAP_MIN_ASPECT * w_m - h_m) / 2
        lo_n, hi_n, h_m = lo_n - pad, hi_n + pad, MAP_MIN_ASPECT * w_m
    img = _colour(states)
    extent = (e0, e0 + states.shape[1] * res, n0, n0 + states.shape[0] * res)

    map_h_in = 7.5 if h_m >= w_m else 7.5 * h_m / w_m + 0.8
    map_w_in = map_h_in * w_m / h_m
    side_in = 3.4
    fig = plt.figure(figsize=(map_w_in + side_in + 0.9, map_h_in + 0.9), dpi=100)
    ax = fig.add_axes((0.7 / fig.get_figwidth(), 0.55 / fig.get_figheight(),
                       map_w_in / fig.get_figwidth(), map_h_in / fig.get_figheight()))
    side = fig.add_axes(((map_w_in + 0.85) / fig.get_figwidth(), 0.55 / fig.get_figheight(),
                         (side_in - 0.1) / fig.get_figwidth(), map_h_in / fig.get_figheight()))
    side.axis("off")
    ax.imshow(img, origin="lower", extent=extent, interpolation="nearest")
    handles: list[Any] = [
        Patch(facecolor=_mpl_colour(_UNKNOWN), edgecolor="w", label="not yet seen (unknown)"),
        Patch(color=_mpl_colour(_FREE), label="seen free water"),
        Patch(color=_mpl_colour(_OCC), label="seen obstacle (wall, seabed, object)"),
    ]
    halo = [pe.Stroke(linewidth=2.6, foreground="k"), pe.Normal()]
    if flown_ned_m is not None and len(flown_ned_m):
        ax.plot(flown_ned_m[:, 1], flown_ned_m[:, 0], "-", color="#e8403a", lw=3.2, alpha=0.85, zorder=3,
                solid_capstyle="round")
        handles.append(Line2D([], [], color="#e8403a", lw=3.2, label="flown (true, wide)"))
    if planned_paths:
        for p in planned_paths:
            p = np.asarray(p)
            if len(p):
                ax.plot(p[:, 1], p[:, 0], "-", color="#6cf06c", lw=0.9, alpha=0.9, zorder=4)
        handles.append(Line2D([], [], color="#6cf06c", lw=0.9, label=f"planned ({len(planned_paths)} plans)"))
    if nav_ned_m is not None and len(nav_ned_m):
        ax.plot(nav_ned_m[:, 1], nav_ned_m[:, 0], ls=(0, (4, 3)), color="w", lw=1.1, zorder=5)
        handles.append(Line2D([], [], color="w", lw=1.1, ls=(0, (4, 3)), label="vehicle's own estimate"))
    if start_ne_m is not None:
        ax.plot(start_ne_m[1], start_ne_m[0], "o", color="w", mec="k", ms=8, zorder=6)
        handles.append(Line2D([], [], marker="o", color="w", mec="k", ls="", ms=8, label="start"))
    if entry_ne_m is not None:
        ax.plot(entry_ne_m[1], entry_ne_m[0], "^", color="#3bd16f", mec="k", ms=11, zorder=6)
        handles.append(Line2D([], [], marker="^", color="#3bd16f", mec="k", ls="", ms=11, label="canyon entry"))
    if exit_ne_m is not None:
        ax.plot(exit_ne_m[1], exit_ne_m[0], "*", color="#ff5050", mec="k", ms=16, zorder=6)
        handles.append(Line2D([], [], marker="*", color="#ff5050", mec="k", ls="", ms=16, label="canyon exit"))
    if landmarks:
        for lm in landmarks:
            p = np.asarray(lm.position_ned_m, dtype=float)
            ax.plot(p[1], p[0], "s", color="orange", mec="k", ms=8, zorder=6)
            ax.annotate(str(lm.id).replace("_", " "), (p[1], p[0]), textcoords="offset points", xytext=(7, 5),
                        fontsize=9, color="w", zorder=7, path_effects=halo)
        handles.append(Line2D([], [], marker="s", color="orange", mec="k", ls="", ms=8, label="landmark"))
    ax.set_xlim(lo_e, hi_e)
    ax.set_ylim(lo_n, hi_n)
    ax.set_aspect("equal")
    ax.set_facecolor(_mpl_colour(_UNKNOWN))
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    length = _nice_length(w_m)
    bar = AnchoredSizeBar(ax.transData, length, f"{length:g} m", "lower left", pad=0.6, color="w",
                          frameon=False, size_vertical=max(h_m / 150.0, res), fontproperties={"size": 9})
    ax.add_artist(bar)
    ax.annotate("N", xy=(0.95, 0.97), xytext=(0.95, 0.86), xycoords="axes fraction", ha="center", va="center",
                fontsize=12, fontweight="bold", color="w", path_effects=halo,
                arrowprops={"arrowstyle": "-|>", "color": "w", "lw": 2.0})
    fig.suptitle(title or "belief map at the end", fontsize=10, x=0.02, ha="left")
    side.legend(handles=handles, loc="upper left", fontsize=8.5, frameon=True, title="map key",
                facecolor=_mpl_colour(_UNKNOWN), edgecolor="none", framealpha=1.0, labelcolor="w",
                title_fontproperties={"weight": "bold", "size": 9}).get_title().set_color("w")
    if tasks:
        lines = task_lines(tasks)
        side.text(0.0, 0.36, "tasks\n" + "\n".join(lines[:18]) + ("\n..." if len(lines) > 18 else ""),
                  transform=side.transAxes, va="top", ha="left", fontsize=8.5, family="monospace",
                  linespacing=1.35)
    out = Path(path)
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


DEPTH_BAR_MAX_M = 50.0
"""Far end of the depth panel's colour scale (m)."""
TITLE_PX = 18
"""Height of a panel's title row."""
HEADER_PX = 22
"""Height of the frame's header (mission time, task, distance to go)."""
_BG = np.array([12, 16, 24], dtype=np.uint8)
_TEXT = (230, 232, 240)
_MUTED = (160, 168, 184)


def _font(size: int) -> Any:
    from PIL import ImageFont

    return ImageFont.load_default(size=size)


def _draw_texts(img: np.ndarray, texts: Sequence[tuple[tuple[int, int], str, int, tuple[int, int, int]]]) -> np.ndarray:
    """Draw ``(x, y), text, size, colour`` items onto a copy of ``img`` (uint8 RGB)."""
    from PIL import Image, ImageDraw

    im = Image.fromarray(img)
    d = ImageDraw.Draw(im)
    for (x, y), text, size, colour in texts:
        d.text((x, y), text, fill=colour, font=_font(size))
    return np.asarray(im)


def format_mission_time(t_s: float) -> str:
    """``"45 s"``, ``"3 min 05 s"``, ``"1 h 02 min"``."""
    t = max(0.0, float(t_s))
    if t < 60.0:
        return f"{t:.0f} s"
    m = int(t // 60)
    if m < 60:
        return f"{m} min {int(t - 60 * m):02d} s"
    return f"{m // 60} h {m % 60:02d} min"


def depth_colour_bar(width_px: int, height_px: int = 8, max_m: float = DEPTH_BAR_MAX_M) -> np.ndarray:
    """The depth panel's colour scale from 0 (left) to ``max_m`` (right), (height, width, 3) uint8."""
    ramp = np.tile(np.linspace(0.0, max_m, max(width_px, 1))[None, :], (max(height_px, 1), 1))
    return depth_colour_image(ramp, max_m)


def compose_frame(frame: Any, view: Any | None, panel_px: int = 200) -> np.ndarray:
    """One animation image, (HEADER + TITLE + panel_px, 3 * panel_px, 3) uint8:

    a header with the mission time, the task and the distance to go; then three titled panels: the
    agent-view camera (``view``, an :class:`~oceanchat.viz.agent_view.AgentView` or None) with its
    exposure caption, the depth camera with a colour bar (m), and the belief map with the laser beams.
    """
    h = int(panel_px * 3 / 4)
    body = np.zeros((panel_px, 3 * panel_px, 3), dtype=np.uint8)
    body[:] = _BG
    if view is not None:
        body[:h, :panel_px] = _resize_nearest(np.asarray(view.rgb), h, panel_px)
    body[:h, panel_px : 2 * panel_px] = _resize_nearest(depth_colour_image(frame.depth_m, DEPTH_BAR_MAX_M), h, panel_px)
    bar_y = h + 8
    bar = depth_colour_bar(panel_px - 16, 8)
    body[bar_y : bar_y + 8, panel_px + 8 : 2 * panel_px - 8] = bar
    body[:, 2 * panel_px :] = _map_panel(frame, panel_px)
    top = np.zeros((HEADER_PX + TITLE_PX, 3 * panel_px, 3), dtype=np.uint8)
    top[:] = _BG
    img = np.concatenate([top, body], axis=0)
    texts: list[tuple[tuple[int, int], str, int, tuple[int, int, int]]] = []
    task = re.sub(r"\(.*\)\s*$", "", str(getattr(frame, "task", "") or "")).replace("_", " ")  # "move forward"
    to_go = getattr(frame, "distance_to_go_m", float("nan"))
    head = f"mission time {format_mission_time(frame.time_s)}"
    if task:
        head += f"  |  doing: {task[:40]}"
    if np.isfinite(to_go):
        head += f"  |  {to_go:.0f} m to go"
    texts.append(((6, 4), head, 13, _TEXT))
    y_t = HEADER_PX + 2
    cam_title = "camera, forward-down" if view is None else f"camera, forward-down {-view.spec.orientation_deg[1]:.0f}\N{DEGREE SIGN}"
    texts.append(((6, y_t), cam_title, 11, _TEXT))
    texts.append(((panel_px + 6, y_t), "depth camera (ahead)", 11, _TEXT))
    texts.append(((2 * panel_px + 6, y_t), "belief map, north up; lasers green", 11, _TEXT))
    y_b = HEADER_PX + TITLE_PX + h
    if view is not None:
        near = view.nearest_surface_m
        texts.append(((6, y_b + 4), f"auto exposure x{view.exposure_factor:.0f}"
                      + (f", gain x{view.analogue_gain:.0f}" if view.analogue_gain > 1.0 else ""), 10, _MUTED))
        texts.append(((6, y_b + 18), "nearest surface " + (f"{near:.0f} m" if near is not None else "> 100 m"),
                      10, _MUTED))
    else:
        texts.append(((6, y_b + 4), "(no camera picture)", 10, _MUTED))
    ticks = (0.0, DEPTH_BAR_MAX_M / 2, DEPTH_BAR_MAX_M)
    for k, t in enumerate(ticks):
        x = panel_px + 8 + int(k * (panel_px - 16) / (len(ticks) - 1)) - (0 if k == 0 else 12 if k == 1 else 24)
        texts.append(((x, y_b + 18), f"{t:.0f} m" + ("+" if k == len(ticks) - 1 else ""), 10, _MUTED))
    texts.append(((panel_px + 6, y_b + 32), "near bright, far dark", 10, _MUTED))
    return _draw_texts(img, texts)


def frame_durations_ms(times_s: Sequence[float], fps: float) -> list[int]:
    """Per-frame GIF durations in milliseconds (imageio 2.38 reads ``duration`` in ms): ``1000 / fps``
    each, rounded to the GIF's 10 ms unit and at least 20 ms (browsers clamp shorter delays)."""
    d = max(20, round(100.0 / fps) * 10)
    return [d] * len(times_s)


def write_animation(
    frames: Sequence[Any],
    path: str | Path,
    *,
    raycaster: Any = None,
    water_type: str = "II",
    fps: float = 8.0,
    rgb_width_px: int = 128,
    panel_px: int = 200,
    seed: int = 0,
) -> Path:
    """Write ``frames`` (executive :class:`~oceanchat.harness.Frame`) as a GIF at ``fps`` frames per
    second (real per-frame durations). With a ``raycaster`` (the world's, for the picture only) each
    frame gets the agent-view camera picture (:mod:`oceanchat.viz.agent_view`: forward-down,
    auto-exposed) rendered from the true pose at ``rgb_width_px`` x 3/4 of it."""
    import imageio.v2 as imageio

    check_range("fps", fps, 0.5, 50.0, "1/s")
    from oceanchat.viz.agent_view import agent_view_spec, render_agent_view

    spec = agent_view_spec(int(rgb_width_px))
    images = []
    for k, fr in enumerate(frames):
        view = None
        if raycaster is not None:
            rng = np.random.default_rng(np.random.SeedSequence([int(seed), 0x616E696D, k]))
            view = render_agent_view(raycaster, fr.true_state, water_type, spec, rng)
        images.append(compose_frame(fr, view, panel_px))
    out = Path(path)
    if images:
        durations = frame_durations_ms([fr.time_s for fr in frames], fps)
        imageio.mimsave(out, images, duration=durations, loop=0)
    return out
