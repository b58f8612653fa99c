"""JIT kernels of the 6-DOF AUV model (numba, flat float64 arrays).

State vector ``x`` (15): ``[n, e, d, phi, theta, psi, u, v, w, p, q, r, delta_r, delta_s, rpm]``
(NED position m, ZYX Euler angles rad, body velocities over ground m/s and rad/s, actual rudder and
stern-plane angles rad, actual propeller speed rpm). ``cmd`` (3): commanded rudder, stern, rpm.
``vc_ned`` (3): uniform current in NED (m/s). ``p``: packed parameters (see ``params.P_*``).

Equations (Fossen 2021, eqs. 8.x / §8.4.2, relative-velocity form for an irrotational current)::

    eta_dot = J(eta) nu
    nu_c = [R(Theta)^T v_c, 0, 0, 0],    nu_r = nu - nu_c,    d/dt nu_c = [-omega x nu_c(1:3), 0]
    M nu_r_dot + C_RB(nu_r) nu_r + C_A(nu_r) nu_r + D(nu_r) nu_r + g(eta)
        = tau_prop + tau_fins + tau_liftdrag + tau_crossflow
    nu_dot = d/dt nu_c + M^-1 (...)
    delta_dot = sat((delta_c - delta) / T_delta, rate),  n_dot = sat((n_c - n) / T_n, rate)

Integration: classical 4th-order Runge-Kutta with fixed step ``dt`` on the whole 15-state vector
(actuators included); the actuator positions are saturated inside the right-hand side and clipped
after each step, roll and yaw are wrapped to [-pi, pi). The fastest mode is the fin servo
(T = 0.1 s, i.e. lambda dt = -0.2 at 50 Hz) and roll (|lambda| ~ 6 1/s): both are well inside the
RK4 stability region (|lambda dt| < 2.78) at 50 Hz, which ``tests/vehicle`` checks by comparing 50 Hz
and 500 Hz runs.

Each ``@njit`` function also has a pure-Python twin through numba's ``.py_func`` attribute, which
the tests use to check the compiled path against the interpreted one.
"""

from __future__ import annotations

import math

import numpy as np
from numba import njit

from oceanchat.vehicle.params import (
    P_AR,
    P_AR_FIN,
    P_AS_FIN,
    P_B,
    P_CD0,
    P_CDCF,
    P_CLA,
    P_CLR,
    P_CLS,
    P_D,
    P_DFADE,
    P_DIAM,
    P_DPROP,
    P_FINMAX,
    P_FINRATE,
    P_KQ0,
    P_KQJ,
    P_KQSCALE,
    P_KT0,
    P_KTJ,
    P_LEN,
    P_MA,
    P_MAXPITCH,
    P_MAXSPEED,
    P_MINV,
    P_MRB,
    P_MUNK,
    P_NSTRIP,
    P_OSWALD,
    P_RBB,
    P_RBG,
    P_RHO,
    P_RPMMAX,
    P_RPMRATE,
    P_S,
    P_TDED,
    P_TFIN,
    P_TRPM,
    P_W,
    P_WAKE,
    P_XR,
    P_XS,
)

N_STATE = 15

STATUS_OK = 0
STATUS_NONFINITE = 1
STATUS_SPEED = 2
STATUS_PITCH = 3


@njit(cache=True)
def _clip(x: float, lo: float, hi: float) -> float:
    if x < lo:
        return lo
    if x > hi:
        return hi
    return x


@njit(cache=True)
def _coriolis_times_nu(mrb: np.ndarray, nu: np.ndarray, out: np.ndarray) -> None:
    """out = C(nu) nu for the symmetric 6x6 mass matrix ``mrb`` (Fossen 2021, Thm 3.2 / m2c):
    with a = M11 nu1 + M12 nu2 and b = M21 nu1 + M22 nu2,  C nu = [nu2 x a ; nu1 x a + nu2 x b]."""
    a0 = 0.0
    a1 = 0.0
    a2 = 0.0
    b0 = 0.0
    b1 = 0.0
    b2 = 0.0
    for j in range(6):
        a0 += 0.5 * (mrb[0, j] + mrb[j, 0]) * nu[j]
        a1 += 0.5 * (mrb[1, j] + mrb[j, 1]) * nu[j]
        a2 += 0.5 * (mrb[2, j] + mrb[j, 2]) * nu[j]
        b0 += 0.5 * (mrb[3, j] + mrb[j, 3]) * nu[j]
        b1 += 0.5 * (mrb[4, j] + mrb[j, 4]) * nu[j]
        b2 += 0.5 * (mrb[5, j] + mrb[j, 5]) * nu[j]
    u, v, w, p, q, r = nu[0], nu[1], nu[2], nu[3], nu[4], nu[5]
    out[0] = q * a2 - r * a1
    out[1] = r * a0 - p * a2
    out[2] = p * a1 - q * a0
    out[3] = v * a2 - w * a1 + q * b2 - r * b1
    out[4] = w * a0 - u * a2 + r * b0 - p * b2
    out[5] = u * a1 - v * a0 + p * b1 - q * b0


@njit(cache=True)
def rhs(x: np.ndarray, cmd: np.ndarray, vc_ned: np.ndarray, p: np.ndarray, xdot: np.ndarray) -> None:
    """Time derivative ``xdot`` of the 15-state ``x`` (see module docstring)."""
    phi, theta, psi = x[3], x[4], x[5]
    cphi, sphi = math.cos(phi), math.sin(phi)
    cth, sth = math.cos(theta), math.sin(theta)
    cpsi, spsi = math.cos(psi), math.sin(psi)
    # body -> NED rotation R (ZYX)
    r00 = cpsi * cth
    r01 = -spsi * cphi + cpsi * sth * sphi
    r02 = spsi * sphi + cpsi * cphi * sth
    r10 = spsi * cth
    r11 = cpsi * cphi + sphi * sth * spsi
    r12 = -cpsi * sphi + sth * spsi * cphi
    r20 = -sth
    r21 = cth * sphi
    r22 = cth * cphi

    u, v, w, pr, qr, rr = x[6], x[7], x[8], x[9], x[10], x[11]

    # current in body axes (R^T v_c) and its derivative for a current constant in NED
    uc = r00 * vc_ned[0] + r10 * vc_ned[1] + r20 * vc_ned[2]
    vc = r01 * vc_ned[0] + r11 * vc_ned[1] + r21 * vc_ned[2]
    wc = r02 * vc_ned[0] + r12 * vc_ned[1] + r22 * vc_ned[2]
    duc = -(qr * wc - rr * vc)
    dvc = -(rr * uc - pr * wc)
    dwc = -(pr * vc - qr * uc)

    nur = np.empty(6)
    nur[0] = u - uc
    nur[1] = v - vc
    nur[2] = w - wc
    nur[3] = pr
    nur[4] = qr
    nur[5] = rr
    ur, vr, wr = nur[0], nur[1], nur[2]
    u_r = math.sqrt(ur * ur + vr * vr + wr * wr)
    alpha = math.atan2(wr, ur)

    rho = p[P_RHO]
    finmax = p[P_FINMAX]
    delta_r = _clip(x[12], -finmax, finmax)
    delta_s = _clip(x[13], -finmax, finmax)
    rpm = _clip(x[14], -p[P_RPMMAX], p[P_RPMMAX])

    # ---- propeller: KT, KQ linear in J = Va / (n D), Va = (1 - w) u_r -------------------------
    n_rps = rpm / 60.0
    dprop = p[P_DPROP]
    va = (1.0 - p[P_WAKE]) * ur
    if n_rps > 0.0:
        x_prop = rho * dprop**4 * (p[P_KT0] * n_rps * n_rps + p[P_KTJ] * (va / dprop) * n_rps)
        k_prop = rho * dprop**5 * (p[P_KQ0] * n_rps * n_rps + p[P_KQJ] * (va / dprop) * n_rps)
    else:
        x_prop = rho * dprop**4 * p[P_KT0] * abs(n_rps) * n_rps
        k_prop = rho * dprop**5 * p[P_KQ0] * abs(n_rps) * n_rps

    # ---- fins: lift ~ 1/2 rho U^2 A CL delta, induced drag ~ delta^2 --------------------------
    u_rh2 = ur * ur + vr * vr
    u_rv2 = ur * ur + wr * wr
    k_r = 0.5 * rho * u_rh2 * p[P_AR_FIN] * p[P_CLR]
    k_s = 0.5 * rho * u_rv2 * p[P_AS_FIN] * p[P_CLS]
    x_fin = -k_r * delta_r * delta_r - k_s * delta_s * delta_s
    y_r = -k_r * delta_r
    z_s = -k_s * delta_s

    tau = np.empty(6)
    tau[0] = (1.0 - p[P_TDED]) * x_prop + x_fin
    tau[1] = y_r
    tau[2] = z_s
    tau[3] = p[P_KQSCALE] * k_prop
    tau[4] = -p[P_XS] * z_s
    tau[5] = p[P_XR] * y_r

    # ---- hull lift and drag in the vertical plane (flow axes -> body) ------------------------
    s_ref = p[P_S]
    cl = p[P_CLA] * alpha
    cd = p[P_CD0] + cl * cl / (math.pi * p[P_OSWALD] * p[P_AR])
    qdyn = 0.5 * rho * u_r * u_r * s_ref
    f_drag = qdyn * cd
    f_lift = qdyn * cl
    tau[0] += -math.cos(alpha) * f_drag + math.sin(alpha) * f_lift
    tau[2] += -math.sin(alpha) * f_drag - math.cos(alpha) * f_lift

    # ---- cross-flow drag (strip theory, horizontal plane, midpoint rule) ---------------------
    length = p[P_LEN]
    nstrip = int(p[P_NSTRIP])
    dx = length / nstrip
    kcf = 0.5 * rho * p[P_DIAM] * p[P_CDCF] * dx
    y_cf = 0.0
    n_cf = 0.0
    for i in range(nstrip):
        xl = -0.5 * length + (i + 0.5) * dx
        vl = vr + xl * rr
        f = -kcf * abs(vl) * vl
        y_cf += f
        n_cf += xl * f
    tau[1] += y_cf
    tau[5] += n_cf

    # ---- Coriolis and centripetal: rigid body and added mass ----------------------------------
    mrb = p[P_MRB : P_MRB + 36].reshape((6, 6))
    crb_nu = np.empty(6)
    _coriolis_times_nu(mrb, nur, crb_nu)
    xa = p[P_MA] * ur
    ya = p[P_MA + 1] * vr
    za = p[P_MA + 2] * wr
    ka = p[P_MA + 3] * pr
    ma = p[P_MA + 4] * qr
    na = p[P_MA + 5] * rr
    munk = p[P_MUNK]
    # C_A for diagonal MA; the terms Fossen zeroes for REMUS 100 are scaled by ``munk``
    ca_nu0 = -ya * rr * munk + za * qr * munk
    ca_nu1 = -za * pr + xa * rr * munk
    ca_nu2 = ya * pr - xa * qr * munk
    ca_nu3 = za * vr - ya * wr + na * qr - ma * rr
    ca_nu4 = munk * (-za * ur + xa * wr) - na * pr + ka * rr
    ca_nu5 = munk * (ya * ur - xa * vr) + ma * pr - ka * qr

    # ---- linear damping (surge/sway fade with speed) ------------------------------------------
    fade = math.exp(-p[P_DFADE] * u_r)
    d0 = p[P_D] * fade * ur
    d1 = p[P_D + 1] * fade * vr
    d2 = p[P_D + 2] * wr
    d3 = p[P_D + 3] * pr
    d4 = p[P_D + 4] * qr
    d5 = p[P_D + 5] * rr

    # ---- restoring forces g(eta) ---------------------------------------------------------------
    wgt = p[P_W]
    buo = p[P_B]
    xg, yg, zg = p[P_RBG], p[P_RBG + 1], p[P_RBG + 2]
    xb, yb, zb = p[P_RBB], p[P_RBB + 1], p[P_RBB + 2]
    g0 = (wgt - buo) * sth
    g1 = -(wgt - buo) * cth * sphi
    g2 = -(wgt - buo) * cth * cphi
    g3 = -(yg * wgt - yb * buo) * cth * cphi + (zg * wgt - zb * buo) * cth * sphi
    g4 = (zg * wgt - zb * buo) * sth + (xg * wgt - xb * buo) * cth * cphi
    g5 = -(xg * wgt - xb * buo) * cth * sphi - (yg * wgt - yb * buo) * sth

    rhs6 = np.empty(6)
    rhs6[0] = tau[0] - crb_nu[0] - ca_nu0 - d0 - g0
    rhs6[1] = tau[1] - crb_nu[1] - ca_nu1 - d1 - g1
    rhs6[2] = tau[2] - crb_nu[2] - ca_nu2 - d2 - g2
    rhs6[3] = tau[3] - crb_nu[3] - ca_nu3 - d3 - g3
    rhs6[4] = tau[4] - crb_nu[4] - ca_nu4 - d4 - g4
    rhs6[5] = tau[5] - crb_nu[5] - ca_nu5 - d5 - g5

    for i in range(6):
        acc = 0.0
        for j in range(6):
            acc += p[P_MINV + 6 * i + j] * rhs6[j]
        xdot[6 + i] = acc
    xdot[6] += duc
    xdot[7] += dvc
    xdot[8] += dwc

    # ---- kinematics eta_dot = J(eta) nu --------------------------------------------------------
    xdot[0] = r00 * u + r01 * v + r02 * w
    xdot[1] = r10 * u + r11 * v + r12 * w
    xdot[2] = r20 * u + r21 * v + r22 * w
    tth = sth / cth
    xdot[3] = pr + sphi * tth * qr + cphi * tth * rr
    xdot[4] = cphi * qr - sphi * rr
    xdot[5] = (sphi * qr + cphi * rr) / cth

    # ---- actuators: first order with rate limit ------------------------------------------------
    finrate = p[P_FINRATE]
    xdot[12] = _clip((_clip(cmd[0], -finmax, finmax) - x[12]) / p[P_TFIN], -finrate, finrate)
    xdot[13] = _clip((_clip(cmd[1], -finmax, finmax) - x[13]) / p[P_TFIN], -finrate, finrate)
    rpmrate = p[P_RPMRATE]
    xdot[14] = _clip((_clip(cmd[2], -p[P_RPMMAX], p[P_RPMMAX]) - x[14]) / p[P_TRPM], -rpmrate, rpmrate)


@njit(cache=True)
def _wrap(a: float) -> float:
    return (a + math.pi) % (2.0 * math.pi) - math.pi


@njit(cache=True)
def integrate(
    x0: np.ndarray,
    cmd: np.ndarray,
    vc_ned: np.ndarray,
    p: np.ndarray,
    dt: float,
    n_steps: int,
    x_out: np.ndarray,
    acc_out: np.ndarray,
) -> int:
    """Integrate ``n_steps`` RK4 steps of ``dt`` seconds from ``x0`` with a constant command.

    Writes the final state to ``x_out`` and the body-frame linear acceleration over ground of the
    last step, ``(nu_k+1 - nu_k)/dt + omega x v``, to ``acc_out``. Returns a status code
    (``STATUS_OK`` or the reason the integration diverged); on divergence ``x_out`` holds the last
    state reached.
    """
    n = x0.shape[0]
    x = x0.copy()
    k1 = np.empty(n)
    k2 = np.empty(n)
    k3 = np.empty(n)
    k4 = np.empty(n)
    tmp = np.empty(n)
    finmax = p[P_FINMAX]
    rpmmax = p[P_RPMMAX]
    status = STATUS_OK
    u_prev = x[6]
    v_prev = x[7]
    w_prev = x[8]
    for _ in range(n_steps):
        u_prev = x[6]
        v_prev = x[7]
        w_prev = x[8]
        rhs(x, cmd, vc_ned, p, k1)
        for i in range(n):
            tmp[i] = x[i] + 0.5 * dt * k1[i]
        rhs(tmp, cmd, vc_ned, p, k2)
        for i in range(n):
            tmp[i] = x[i] + 0.5 * dt * k2[i]
        rhs(tmp, cmd, vc_ned, p, k3)
        for i in range(n):
            tmp[i] = x[i] + dt * k3[i]
        rhs(tmp, cmd, vc_ned, p, k4)
        for i in range(n):
            x[i] += dt / 6.0 * (k1[i] + 2.0 * k2[i] + 2.0 * k3[i] + k4[i])
        x[3] = _wrap(x[3])
        x[5] = _wrap(x[5])
        x[12] = _clip(x[12], -finmax, finmax)
        x[13] = _clip(x[13], -finmax, finmax)
        x[14] = _clip(x[14], -rpmmax, rpmmax)
        for i in range(n):
            if not math.isfinite(x[i]):
                status = STATUS_NONFINITE
        if status == STATUS_OK:
            vmax = p[P_MAXSPEED]
            if abs(x[6]) > vmax or abs(x[7]) > vmax or abs(x[8]) > vmax:
                status = STATUS_SPEED
            elif abs(x[4]) > p[P_MAXPITCH]:
                status = STATUS_PITCH
        if status != STATUS_OK:
            break
    for i in range(n):
        x_out[i] = x[i]
    if dt > 0.0 and n_steps > 0:
        acc_out[0] = (x[6] - u_prev) / dt + (x[10] * x[8] - x[11] * x[7])
        acc_out[1] = (x[7] - v_prev) / dt + (x[11] * x[6] - x[9] * x[8])
        acc_out[2] = (x[8] - w_prev) / dt + (x[9] * x[7] - x[10] * x[6])
    else:
        acc_out[0] = 0.0
        acc_out[1] = 0.0
        acc_out[2] = 0.0
    return status
