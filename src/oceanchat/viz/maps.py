"""Top-down plots of a scenario (bathymetry, walls at the operating depth, landmarks, entry / exit)
and of trajectories flown in it."""

from __future__ import annotations

from collections.abc import Sequence
from pathlib import Path
from typing import TYPE_CHECKING, Any

import numpy as np

from oceanchat.core.frames import FloatArray

if TYPE_CHECKING:
    from matplotlib.axes import Axes
    from matplotlib.figure import Figure

    from oceanchat.world import World


def plot_world(
    world: World,
    ax: Axes | None = None,
    *,
    trajectories: Sequence[tuple[str, FloatArray]] = (),
    show_route: bool = False,
    title: str | None = None,
) -> Figure:
    """Draw ``world`` from above: east to the right, north up (NED x up the page).

    ``trajectories`` are (label, (N, 3) NED positions) pairs drawn over the map.
    """
    import matplotlib

    matplotlib.use("Agg", force=False)
    import matplotlib.pyplot as plt

    if ax is None:
        fig, ax = plt.subplots(figsize=(8, 8), dpi=110)
    else:
        fig = ax.figure  # type: ignore[assignment]
    bathy = world.bathymetry
    n, e, z = bathy.north_m, bathy.east_m, bathy.seabed_depth_m
    step = max(1, int(max(z.shape) // 600))  # keep plots light on big grids
    n_s, e_s, z_s = n[::step], e[::step], z[::step, ::step]
    cf = ax.contourf(e_s, n_s, z_s, levels=24, cmap="viridis_r")
    fig.colorbar(cf, ax=ax, label="seabed depth (m)", shrink=0.8)
    op = float(world.operating_depth_m)
    ax.contour(e_s, n_s, z_s, levels=[op], colors="k", linewidths=1.2)
    ax.plot([], [], "k-", lw=1.2, label=f"walls at {op:.0f} m (operating depth)")
    if show_route and world.route_ned_m is not None and len(world.route_ned_m):
        r = np.asarray(world.route_ned_m)
        ax.plot(r[:, 1], r[:, 0], "w--", lw=1, label="canyon axis (ground truth)")
    if world.entry_ned_m is not None:
        ax.plot(world.entry_ned_m[1], world.entry_ned_m[0], "g^", ms=10, label="entry")
    if world.exit_ned_m is not None:
        ax.plot(world.exit_ned_m[1], world.exit_ned_m[0], "r*", ms=14, label="exit")
    ax.plot(world.start_position_ned_m[1], world.start_position_ned_m[0], "wo", ms=6, mec="k", label="start")
    for lm in world.landmarks:
        p = lm.position_ned_m
        ax.plot(p[1], p[0], "s", color="orange", mec="k", ms=7)
        ax.annotate(lm.id, (p[1], p[0]), textcoords="offset points", xytext=(5, 5), fontsize=8, color="w")
    colors = ["tab:red", "tab:orange", "tab:pink", "tab:cyan", "w"]
    for i, (label, traj) in enumerate(trajectories):
        t = np.asarray(traj)
        if len(t):
            ax.plot(t[:, 1], t[:, 0], "-", color=colors[i % len(colors)], lw=1.8, label=label)
    ax.set_aspect("equal")
    ax.set_xlabel("east (m)")
    ax.set_ylabel("north (m)")
    ax.set_title(title or f"{world.scenario_id} (seed {world.seed})")
    ax.legend(loc="best", fontsize=8, framealpha=0.7)
    return fig


def save_world_plot(world: World, path: str | Path, **kwargs: Any) -> Path:
    import matplotlib.pyplot as plt

    fig = plot_world(world, **kwargs)
    out = Path(path)
    out.parent.mkdir(parents=True, exist_ok=True)
    fig.savefig(out, bbox_inches="tight")
    plt.close(fig)
    return out
