"""The compiled (numba) search loop of :class:`oceanchat.motion.astar.AStarPlanner`.

It is the same A* as the planner's pure-Python loop (``AStarConfig(engine="python")``), operation for
operation: the same pose arithmetic (``math.cos``/``math.sin``, Python's float modulo), the same
nearest-cell lookups, the same tie-breaking of the open list (f, then g, then generation order) and the
same summation order as numpy's ``add.reduceat`` (its pairwise summation is reproduced in
:func:`_reduceat_sum`), so both engines return the same plan; ``tests/motion/test_astar_engines.py``
checks that they do. The compiled loop is what makes the long-horizon ``lm`` baseline affordable at
100 seeds: an expansion costs a few microseconds instead of ~100.

Everything here is plain arrays and numbers; the planner (``astar.py``) builds them and reads the
result. Codes: status 0 = no path within the horizon, 1 = found, 2 = node budget, 3 = timeout;
terminal 0 = none, 1 = goal, 2 = horizon, 3 = known edge. Heuristic kind 0 = Euclidean, 1 = Dijkstra.
"""

from __future__ import annotations

import heapq
import math
import time

import numba
import numpy as np
from numba import types
from numba.typed import Dict

STATUS_NO_PATH, STATUS_FOUND, STATUS_NODE_BUDGET, STATUS_TIMEOUT = 0, 1, 2, 3
TERMINAL_NAMES = ("none", "goal", "horizon", "known_edge")
HEURISTIC_EUCLIDEAN, HEURISTIC_DIJKSTRA = 0, 1
OCTILE_OVER_EUCLID_MAX = math.sqrt(4.0 - 2.0 * math.sqrt(2.0))  # as in heuristics.py
TWO_PI = 2.0 * math.pi
CLOCK_EVERY = 64  # expansions between two looks at the wall clock (the time budget is a last resort)

_KEY = types.UniTuple(types.int64, 3)


@numba.njit(cache=True)
def _clock() -> float:
    with numba.objmode(t="float64"):
        t = time.perf_counter()
    return t


@numba.njit(cache=True)
def _pairwise(a: np.ndarray, lo: int, n: int) -> float:
    """numpy's pairwise summation of ``a[lo:lo + n]`` (blocks of 8 partial sums up to 128 values)."""
    if n < 8:
        res = 0.0
        for i in range(n):
            res += a[lo + i]
        return res
    if n <= 128:
        r0, r1, r2, r3 = a[lo], a[lo + 1], a[lo + 2], a[lo + 3]
        r4, r5, r6, r7 = a[lo + 4], a[lo + 5], a[lo + 6], a[lo + 7]
        i = 8
        stop = n - (n % 8)
        while i < stop:
            b = lo + i
            r0 += a[b]
            r1 += a[b + 1]
            r2 += a[b + 2]
            r3 += a[b + 3]
            r4 += a[b + 4]
            r5 += a[b + 5]
            r6 += a[b + 6]
            r7 += a[b + 7]
            i += 8
        res = ((r0 + r1) + (r2 + r3)) + ((r4 + r5) + (r6 + r7))
        while i < n:
            res += a[lo + i]
            i += 1
        return res
    n2 = n // 2
    n2 -= n2 % 8
    return _pairwise(a, lo, n2) + _pairwise(a, lo + n2, n - n2)


@numba.njit(cache=True)
def _reduceat_sum(a: np.ndarray, lo: int, hi: int) -> float:
    """``np.add.reduceat`` of one segment ``a[lo:hi]``: the first value plus the pairwise sum of the rest."""
    return a[lo] + _pairwise(a, lo + 1, hi - lo - 1)


@numba.njit(cache=True, inline="always")
def _cell(grid: np.ndarray, outside: float, n0: float, e0: float, inv: float, n: float, e: float) -> float:
    """Nearest-cell lookup in a clearance array, ``outside`` for points outside it (the Python loop's
    padded-array lookup, with the bounds tested instead of a padded copy)."""
    fi = np.floor((n - n0) * inv)
    fj = np.floor((e - e0) * inv)
    if fi < 0.0 or fj < 0.0 or fi >= grid.shape[0] or fj >= grid.shape[1]:
        return outside
    return grid[int(fi), int(fj)]


@numba.njit(cache=True, inline="always")
def _heuristic(
    kind: int, gx: float, gy: float, tol: float, dist: np.ndarray, hn0: float, he0: float, cell: float,
    n: float, e: float,
) -> float:
    eu = max(np.hypot(n - gx, e - gy) - tol, 0.0)
    if kind == HEURISTIC_EUCLIDEAN:
        return eu
    fi = np.floor((n - hn0) / cell)
    fj = np.floor((e - he0) / cell)
    bound = 0.0
    if 0.0 <= fi < dist.shape[0] and 0.0 <= fj < dist.shape[1]:
        bound = max(dist[int(fi), int(fj)] - 2.0 * cell, 0.0) / OCTILE_OVER_EUCLID_MAX
    return max(eu, bound)


@numba.njit(cache=True)
def _grow(a: np.ndarray, size: int) -> np.ndarray:
    """A copy of ``a`` with room for ``size`` entries along its first axis."""
    out = np.empty((size,) + a.shape[1:], dtype=a.dtype)  # noqa: RUF005 - numba types this, not a starred tuple
    out[: a.shape[0]] = a
    return out


@numba.njit(cache=True, inline="always")
def _key(n: float, e: float, psi: float, pos_inv: float, head_inv: float, n_head: int) -> tuple[int, int, int]:
    """The closed-set lattice key of a pose (the Python loop's ``key_of``)."""
    return (int(np.rint(n * pos_inv)), int(np.rint(e * pos_inv)), int(np.rint(psi * head_inv)) % n_head)


@numba.njit(cache=True)
def search(  # one flat signature keeps the compiled call cheap
    # start and goal
    sx0: float, sy0: float, spsi0: float, h_start: float, gx: float, gy: float,
    # primitive set (body frame)
    smp_x: np.ndarray, smp_y: np.ndarray, smp_dpsi: np.ndarray, starts: np.ndarray,
    end_x: np.ndarray, end_y: np.ndarray, end_dpsi: np.ndarray,
    base_cost: np.ndarray, ds: np.ndarray, lengths: np.ndarray,
    # clearance lookups (value outside the array) and their frames
    clear: np.ndarray, c_out: float, c_n0: float, c_e0: float, c_inv: float,
    known: np.ndarray, k_out: float, k_n0: float, k_e0: float, k_inv: float,
    # heuristic (its own goal point and tolerance)
    h_kind: int, h_gx: float, h_gy: float, tol_h: float, h_dist: np.ndarray, h_n0: float, h_e0: float, h_cell: float,
    # current lattice
    cur_v: np.ndarray, cur_n0: float, cur_e0: float, cur_inv: float, has_cur: bool, cur_weight: float,
    speed: float,
    # configuration
    pos_inv: float, head_inv: float, n_head: int, tol2: float, hor2: float, margin: float,
    pref_m: float, pref_w: float, edge_test: bool, progress_h: float, max_expansions: int, deadline: float,
) -> tuple[int, int, int, int, int, int, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray, np.ndarray]:
    """Run the search; returns (status, chosen, terminal, best_fallback, expansions, n_nodes, north,
    east, psi, g, parent, primitive) with the node arrays trimmed to ``n_nodes``."""
    n_prim = base_cost.shape[0]
    n_smp = smp_x.shape[0]
    stops = np.empty(n_prim, dtype=np.int64)  # end of each primitive's samples (the next one's start)
    stops[:-1] = starts[1:]
    stops[-1] = n_smp
    cap = 1024
    node_n = np.empty(cap)
    node_e = np.empty(cap)
    node_psi = np.empty(cap)
    node_g = np.empty(cap)
    node_h = np.empty(cap)
    node_parent = np.empty(cap, dtype=np.int64)
    node_prim = np.empty(cap, dtype=np.int64)
    node_term = np.zeros(cap, dtype=np.int8)
    node_n[0], node_e[0], node_psi[0], node_g[0], node_h[0] = sx0, sy0, spsi0, 0.0, h_start
    node_parent[0], node_prim[0] = -1, -1
    count = 1

    best_g = Dict.empty(key_type=_KEY, value_type=types.float64)
    closed = Dict.empty(key_type=_KEY, value_type=types.boolean)
    # per-heading tables (the Python loop's heading cache): sample offsets, tangents, end offsets, end yaw
    heading_slot = Dict.empty(key_type=types.int64, value_type=types.int64)
    slots = 0
    slot_cap = 32
    rot_n = np.empty((slot_cap, n_smp))
    rot_e = np.empty((slot_cap, n_smp))
    tan_n = np.empty((slot_cap, n_smp))
    tan_e = np.empty((slot_cap, n_smp))
    off_n = np.empty((slot_cap, n_prim))
    off_e = np.empty((slot_cap, n_prim))
    yaw_end = np.empty((slot_cap, n_prim))
    k0 = _key(sx0, sy0, spsi0, pos_inv, head_inv, n_head)
    best_g[k0] = 0.0
    heap = [(h_start, 0.0, 0, 0)]

    pn = np.empty(n_smp)
    pe = np.empty(n_smp)
    buf = np.empty(n_smp)
    ok = np.empty(n_prim, dtype=np.bool_)
    step = np.empty(n_prim)
    end_n = np.empty(n_prim)
    end_e = np.empty(n_prim)
    end_psi = np.empty(n_prim)
    h_end = np.empty(n_prim)

    best_fallback = -1
    best_fallback_f = np.inf
    expansions = 0
    tie = 0
    status = STATUS_NO_PATH
    chosen = -1
    terminal = 0

    while len(heap) > 0:
        _f, g, _t, idx = heapq.heappop(heap)
        if node_term[idx] != 0:
            chosen, terminal, status = idx, int(node_term[idx]), STATUS_FOUND
            break
        n, e, psi = node_n[idx], node_e[idx], node_psi[idx]
        k = _key(n, e, psi, pos_inv, head_inv, n_head)
        if k in closed:
            continue
        closed[k] = True
        if expansions >= max_expansions:
            status = STATUS_NODE_BUDGET
            break
        if expansions % CLOCK_EVERY == 0 and _clock() > deadline:
            status = STATUS_TIMEOUT
            break
        expansions += 1

        # headings within 1e-9 rad share the tables of the first one seen (as the Python loop's per-heading
        # cache does), so both loops compute the very same floats
        hk = int(np.rint(psi * 1e9))
        if hk in heading_slot:
            h = heading_slot[hk]
        else:
            if slots == slot_cap:
                slot_cap *= 2
                rot_n = _grow(rot_n, slot_cap)
                rot_e = _grow(rot_e, slot_cap)
                tan_n = _grow(tan_n, slot_cap)
                tan_e = _grow(tan_e, slot_cap)
                off_n = _grow(off_n, slot_cap)
                off_e = _grow(off_e, slot_cap)
                yaw_end = _grow(yaw_end, slot_cap)
            h = slots
            slots += 1
            heading_slot[hk] = h
            c = math.cos(psi)
            s = math.sin(psi)
            for q in range(n_smp):
                rot_n[h, q] = c * smp_x[q] - s * smp_y[q]
                rot_e[h, q] = s * smp_x[q] + c * smp_y[q]
                th = psi + smp_dpsi[q]
                tan_n[h, q] = math.cos(th)
                tan_e[h, q] = math.sin(th)
            for p in range(n_prim):
                off_n[h, p] = c * end_x[p] - s * end_y[p]
                off_e[h, p] = s * end_x[p] + c * end_y[p]
                yaw_end[h, p] = (psi + end_dpsi[p] + math.pi) % TWO_PI - math.pi
        for q in range(n_smp):
            pn[q] = rot_n[h, q] + n
            pe[q] = rot_e[h, q] + e
        any_ok = False
        all_ok = True
        for p in range(n_prim):
            lo = starts[p]
            hi = stops[p]
            m = np.inf
            for q in range(lo, hi):
                v = _cell(clear, c_out, c_n0, c_e0, c_inv, pn[q], pe[q])
                if v < m:
                    m = v
            ok[p] = m >= margin
            any_ok = any_ok or ok[p]
            all_ok = all_ok and ok[p]

        if edge_test and idx > 0 and not all_ok and node_h[idx] <= progress_h:
            # blocked only by unknown space: this node is at the edge of what is known
            edge = False
            for p in range(n_prim):
                if ok[p]:
                    continue
                lo = starts[p]
                hi = stops[p]
                m = np.inf
                for q in range(lo, hi):
                    v = _cell(known, k_out, k_n0, k_e0, k_inv, pn[q], pe[q])
                    if v < m:
                        m = v
                if m >= margin:
                    edge = True
                    break
            if edge:
                chosen, terminal, status = idx, 3, STATUS_FOUND
                break
        if not any_ok:
            continue

        for p in range(n_prim):
            step[p] = base_cost[p]
        if pref_w > 0.0:
            for q in range(n_smp):
                ck = _cell(known, k_out, k_n0, k_e0, k_inv, pn[q], pe[q])
                buf[q] = max(pref_m - min(ck, pref_m), 0.0) * ds[q]
            for p in range(n_prim):
                hi = stops[p]
                step[p] = step[p] + pref_w * _reduceat_sum(buf, starts[p], hi)
        if has_cur:
            size = cur_v.shape[0]
            for p in range(n_prim):
                lo = starts[p]
                hi = stops[p]
                bad_any = False
                for q in range(lo, hi):
                    ci = int(min(max(np.rint((pn[q] - cur_n0) * cur_inv), 0.0), size - 1.0))
                    cj = int(min(max(np.rint((pe[q] - cur_e0) * cur_inv), 0.0), size - 1.0))
                    w0 = cur_v[ci, cj, 0]
                    w1 = cur_v[ci, cj, 1]
                    tx = tan_n[h, q]
                    ty = tan_e[h, q]
                    along = w0 * tx + w1 * ty
                    cross2 = (w0 * w0 + w1 * w1) - along * along
                    rad = speed * speed - cross2
                    ground = along + math.sqrt(max(rad, 0.0))
                    bad = (rad <= 0.0) or (ground < 0.05 * speed)
                    bad_any = bad_any or bad
                    buf[q] = ds[q] / (1.0 if bad else ground)
                if bad_any:
                    step[p] = np.inf
                else:
                    t = _reduceat_sum(buf, lo, hi)
                    step[p] = step[p] + cur_weight * max(speed * t - lengths[p], 0.0)

        for p in range(n_prim):
            end_n[p] = off_n[h, p] + n
            end_e[p] = off_e[h, p] + e
            end_psi[p] = yaw_end[h, p]
            h_end[p] = _heuristic(h_kind, h_gx, h_gy, tol_h, h_dist, h_n0, h_e0, h_cell, end_n[p], end_e[p])

        for p in range(n_prim):
            if not ok[p]:
                continue
            sc = step[p]
            if not math.isfinite(sc):
                continue
            hp = h_end[p]
            if not math.isfinite(hp):
                continue
            en, ee, ep = end_n[p], end_e[p], end_psi[p]
            gn = g + sc
            kk = _key(en, ee, ep, pos_inv, head_inv, n_head)
            if kk in closed:
                continue
            if kk in best_g and best_g[kk] <= gn:
                continue
            best_g[kk] = gn
            if count == cap:
                cap *= 2
                node_n = _grow(node_n, cap)
                node_e = _grow(node_e, cap)
                node_psi = _grow(node_psi, cap)
                node_g = _grow(node_g, cap)
                node_h = _grow(node_h, cap)
                node_parent = _grow(node_parent, cap)
                node_prim = _grow(node_prim, cap)
                node_term = _grow(node_term, cap)
            j = count
            count += 1
            node_n[j], node_e[j], node_psi[j], node_g[j], node_h[j] = en, ee, ep, gn, hp
            node_parent[j], node_prim[j] = idx, p
            node_term[j] = 0
            fn = gn + hp
            if (en - gx) ** 2 + (ee - gy) ** 2 <= tol2:
                node_term[j] = 1
            elif (en - sx0) ** 2 + (ee - sy0) ** 2 > hor2:
                node_term[j] = 2
            if hp <= progress_h and fn < best_fallback_f:
                best_fallback, best_fallback_f = j, fn
            tie += 1
            heapq.heappush(heap, (fn, gn, tie, j))

    return (
        status, chosen, terminal, best_fallback, expansions, count,
        node_n[:count], node_e[:count], node_psi[:count], node_g[:count], node_parent[:count], node_prim[:count],
    )
