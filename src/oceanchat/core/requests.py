"""Requests the executive makes of the vehicle's payload, serviced by the harness (which owns the
simulator and its sensors). Plain values: the executive builds them from its own belief (navigation
estimate, scene summary), never from ground truth."""

from __future__ import annotations

from dataclasses import dataclass


@dataclass(frozen=True)
class PhotoRequest:
    """Take one RGB photo now, with the camera's pan-tilt unit pointed ``pan_rad`` (about body z, + to
    starboard) and ``tilt_rad`` (about the camera's y axis, + up, - down) from its mount.

    ``task_index``: the goal task the photo is for (0-based index into ``Goal.tasks``);
    ``target_id``: the landmark the executive believes it is pointing at (None: straight ahead);
    ``label``: a short name for the file and the log (e.g. ``"wreck-1"``)."""

    task_index: int
    target_id: str | None
    pan_rad: float
    tilt_rad: float
    time_s: float
    label: str = "photo"
