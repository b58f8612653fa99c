"""Frames and angles.

World frame: NED (x north, y east, z down, metres). Body frame: x forward, y starboard, z down.
Euler angles are ZYX (roll ``phi``, pitch ``theta``, yaw ``psi``), yaw clockwise from north, radians.
"""

from __future__ import annotations

import numpy as np
from numpy.typing import ArrayLike, NDArray

FloatArray = NDArray[np.float64]


def wrap_to_pi(angle_rad: ArrayLike) -> FloatArray | float:
    """Wrap angles to [-pi, pi)."""
    a = (np.asarray(angle_rad, dtype=float) + np.pi) % (2.0 * np.pi) - np.pi
    return float(a) if a.ndim == 0 else a


# The last few attitudes rotation_body_to_ned was asked for, and private copies of their matrices (each
# caller gets a copy of its own): in one control step the simulator, the sensors and the autopilot ask
# for the same attitude several times.
_ROTATIONS: dict[tuple[float, float, float], FloatArray] = {}


def rotation_body_to_ned(phi_rad: float, theta_rad: float, psi_rad: float) -> FloatArray:
    """Rotation matrix R such that v_ned = R @ v_body (ZYX Euler angles). A new array each call."""
    if not (type(phi_rad) is float and type(theta_rad) is float and type(psi_rad) is float):
        return _rotation_body_to_ned(phi_rad, theta_rad, psi_rad)
    # a zero is not a key: 0.0 == -0.0, but their sines differ in sign
    key = (phi_rad, theta_rad, psi_rad) if phi_rad and theta_rad and psi_rad else None
    if key is not None:
        hit = _ROTATIONS.get(key)
        if hit is not None:
            return hit.copy()
    r = _rotation_body_to_ned(phi_rad, theta_rad, psi_rad)
    if key is not None:
        if len(_ROTATIONS) >= 8:
            _ROTATIONS.clear()
        _ROTATIONS[key] = r.copy()
    return r


def _rotation_body_to_ned(phi_rad: float, theta_rad: float, psi_rad: float) -> FloatArray:
    cphi, sphi = np.cos(phi_rad), np.sin(phi_rad)
    cth, sth = np.cos(theta_rad), np.sin(theta_rad)
    cpsi, spsi = np.cos(psi_rad), np.sin(psi_rad)
    return np.array(
        [
            [cpsi * cth, -spsi * cphi + cpsi * sth * sphi, spsi * sphi + cpsi * cphi * sth],
            [spsi * cth, cpsi * cphi + sphi * sth * spsi, -cpsi * sphi + sth * spsi * cphi],
            [-sth, cth * sphi, cth * cphi],
        ]
    )


def euler_rate_matrix(phi_rad: float, theta_rad: float) -> FloatArray:
    """T(Theta) such that d/dt [phi, theta, psi] = T @ [p, q, r]. Singular at theta = ±90°."""
    cphi, sphi = np.cos(phi_rad), np.sin(phi_rad)
    cth, tth = np.cos(theta_rad), np.tan(theta_rad)
    return np.array(
        [
            [1.0, sphi * tth, cphi * tth],
            [0.0, cphi, -sphi],
            [0.0, sphi / cth, cphi / cth],
        ]
    )


def heading_vector_ned(psi_rad: float) -> FloatArray:
    """Unit horizontal vector (north, east, 0) for a yaw angle measured clockwise from north."""
    return np.array([np.cos(psi_rad), np.sin(psi_rad), 0.0])


def body_direction_to_ned(
    azimuth_rad: float, elevation_rad: float, phi_rad: float, theta_rad: float, psi_rad: float
) -> FloatArray:
    """A body-frame direction given by azimuth (to starboard, positive) and elevation (down, positive)
    expressed in NED."""
    d_body = np.array(
        [
            np.cos(elevation_rad) * np.cos(azimuth_rad),
            np.cos(elevation_rad) * np.sin(azimuth_rad),
            np.sin(elevation_rad),
        ]
    )
    return rotation_body_to_ned(phi_rad, theta_rad, psi_rad) @ d_body
