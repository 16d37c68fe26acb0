"""Compiled loops for the planner's hottest kernel, when numba is installed (the ``fast`` extra).

The solid rule's penetration kernel (``pruning._deepest``) was about three quarters of a duel's
planning time in numpy (issue 14): it gathers each candidate pair of capsules into long arrays, so
most of its time goes to building and reading them.  The same loops compiled, row by row with the
pairs in registers, do only the arithmetic.  ``deepest`` returns exactly the numpy kernel's values:
every exact quantity (a capsule placed on the floor, Ericson's segment distance, the depth) is
computed by the same operations in the same order, in IEEE double precision without fast-math
(so no fused multiply-adds), and the broad phase culls only pairs that cannot touch, so the same
pairs decide the maximum.  ``tests/test_kernels.py`` checks the two agree to the bit.

Without numba (or with ``STAGEFIGHT_NO_NUMBA=1``) ``deepest`` is None and the numpy kernel runs.
The first call after this file changes compiles (about 2.6 s of CPU on the 2-core machine), and the
machine code is cached beside this file (numba's ``cache=True``): later processes load it (about
0.45 s, after numba's own import, about 0.5 s).
"""

from __future__ import annotations

import os
from collections.abc import Callable
from typing import Any

import numpy as np

EPS = 1e-12
"""``geometry.EPS``: a segment shorter than this (squared) is a point, as in the numpy kernel."""
BOUND_SLACK = 1e-9
"""Metres given back to a pair's depth bound (its spheres' radii minus their centres' distance) before
the bound rules the pair out against the row's deepest so far: the bound holds exactly in real numbers
and rounds by ~1e-16 m, so no pair that could raise the row's value is skipped (measured: 5 % less
CPU in the kernel on a duel in reach, where a quarter of the rows interpenetrate)."""


def _clip01(x: float) -> float:
    if x < 0.0:
        return 0.0
    if x > 1.0:
        return 1.0
    return x

def _segment_distance(p1x: float, p1y: float, p1z: float, q1x: float, q1y: float, q1z: float,
                      p2x: float, p2y: float, p2z: float, q2x: float, q2y: float, q2z: float) -> float:
    # geometry.segment_distance, one pair, the same operations in the same order
    d1x, d1y, d1z = q1x - p1x, q1y - p1y, q1z - p1z
    d2x, d2y, d2z = q2x - p2x, q2y - p2y, q2z - p2z
    rx, ry, rz = p1x - p2x, p1y - p2y, p1z - p2z
    a = d1x * d1x + d1y * d1y + d1z * d1z
    e = d2x * d2x + d2y * d2y + d2z * d2z
    f = d2x * rx + d2y * ry + d2z * rz
    c = d1x * rx + d1y * ry + d1z * rz
    b = d1x * d2x + d1y * d2y + d1z * d2z
    denom = a * e - b * b
    a_ok = a > EPS
    e_ok = e > EPS
    safe_a = a if a_ok else 1.0
    safe_e = e if e_ok else 1.0
    d_ok = denom > EPS
    safe_d = denom if d_ok else 1.0
    s = _clip01((b * f - c * e) / safe_d) if d_ok else 0.0
    t = (b * s + f) / safe_e
    if t < 0.0:
        s = _clip01(-c / safe_a)
    elif t > 1.0:
        s = _clip01((b - c) / safe_a)
    t = _clip01(t)
    if not a_ok:
        s = 0.0
        t = _clip01(f / safe_e)
    if a_ok and not e_ok:
        s = _clip01(-c / safe_a)
    if not e_ok:
        t = 0.0
    wx = rx + d1x * s - d2x * t
    wy = ry + d1y * s - d2y * t
    wz = rz + d1z * s - d2z * t
    return np.sqrt(wx * wx + wy * wy + wz * wz)

def _cull(mid: Any, half: Any, rad: Any, i: int, f: int, x0: float, y0: float, c: float, sn: float,
          cx: float, cy: float, reach: float, touch: float, ex: Any, has_ex: bool, r: int,
          idx: Any, sph: Any) -> int:
    # one body's floor-circle test against the other's root (cx, cy) and reach: the parts that pass
    # go into idx, their placed sphere (centre, radius) into sph; returns how many
    n = 0
    for p in range(rad.shape[0]):
        if has_ex and ex[r, p]:
            continue
        u, v = mid[i, f, p, 0], mid[i, f, p, 1]
        x = x0 + c * u - sn * v
        y = y0 + sn * u + c * v
        rr = half[i, f, p] + rad[p]
        lim = rr + (reach - touch)
        dx, dy = x - cx, y - cy
        if dx * dx + dy * dy < lim * lim:
            idx[n] = p
            sph[n, 0], sph[n, 1], sph[n, 2], sph[n, 3] = x, y, mid[i, f, p, 2], rr
            n += 1
    return n

def _deepest_rows(caps_a: Any, mid_a: Any, half_a: Any, rad_a: Any, root_a: Any, ext_a: Any,
             act_a: Any, fr_a: Any, cs_a: Any, sn_a: Any, px_a: Any, py_a: Any, ex_a: Any, has_ex_a: bool,
             caps_o: Any, mid_o: Any, half_o: Any, rad_o: Any, root_o: Any, ext_o: Any,
             act_o: Any, fr_o: Any, cs_o: Any, sn_o: Any, px_o: Any, py_o: Any, ex_o: Any, has_ex_o: bool,
             touch: float) -> Any:
    m = act_a.shape[0]
    P = rad_a.shape[0]
    Q = rad_o.shape[0]
    out = np.zeros(m)
    # per row: the parts that pass the floor-circle test, their sphere centre and radius
    pa = np.empty(P, np.int64)
    sa = np.empty((P, 4))
    po = np.empty(Q, np.int64)
    so = np.empty((Q, 4))
    for r in range(m):
        ia, fa = act_a[r], fr_a[r]
        io, fo = act_o[r], fr_o[r]
        ca, sna, xa, ya = cs_a[r], sn_a[r], px_a[r], py_a[r]
        co, sno, xo, yo = cs_o[r], sn_o[r], px_o[r], py_o[r]
        u, v = root_a[ia, fa, 0], root_a[ia, fa, 1]
        ax = xa + ca * u - sna * v
        ay = ya + sna * u + ca * v
        u, v = root_o[io, fo, 0], root_o[io, fo, 1]
        ox = xo + co * u - sno * v
        oy = yo + sno * u + co * v
        ea = ext_a[ia, fa]
        eo = ext_o[io, fo]
        na = _cull(mid_a, half_a, rad_a, ia, fa, xa, ya, ca, sna, ox, oy, eo, touch, ex_a, has_ex_a, r, pa, sa)
        if na == 0:
            continue
        no = _cull(mid_o, half_o, rad_o, io, fo, xo, yo, co, sno, ax, ay, ea, touch, ex_o, has_ex_o, r, po, so)
        best = 0.0
        for j in range(na):
            p = pa[j]
            placed = False
            a1x = a1y = a1z = a2x = a2y = a2z = 0.0
            for k in range(no):
                # no point of two capsules is nearer than their spheres allow, so a pair whose spheres
                # cannot hold a depth beyond both ``touch`` and the row's deepest so far cannot change
                # the row's value: only the pair test's limit changes, never a depth or the maximum
                lim = sa[j, 3] + so[k, 3] - (touch if best <= touch else best - BOUND_SLACK)
                if lim <= 0.0:
                    continue
                dx, dy, dz = sa[j, 0] - so[k, 0], sa[j, 1] - so[k, 1], sa[j, 2] - so[k, 2]
                if not dx * dx + dy * dy + dz * dz < lim * lim:
                    continue
                if not placed:
                    u, v = caps_a[ia, fa, p, 0, 0], caps_a[ia, fa, p, 0, 1]
                    a1x, a1y, a1z = xa + ca * u - sna * v, ya + sna * u + ca * v, caps_a[ia, fa, p, 0, 2]
                    u, v = caps_a[ia, fa, p, 1, 0], caps_a[ia, fa, p, 1, 1]
                    a2x, a2y, a2z = xa + ca * u - sna * v, ya + sna * u + ca * v, caps_a[ia, fa, p, 1, 2]
                    placed = True
                q = po[k]
                u, v = caps_o[io, fo, q, 0, 0], caps_o[io, fo, q, 0, 1]
                b1x, b1y, b1z = xo + co * u - sno * v, yo + sno * u + co * v, caps_o[io, fo, q, 0, 2]
                u, v = caps_o[io, fo, q, 1, 0], caps_o[io, fo, q, 1, 1]
                b2x, b2y, b2z = xo + co * u - sno * v, yo + sno * u + co * v, caps_o[io, fo, q, 1, 2]
                d = _segment_distance(a1x, a1y, a1z, a2x, a2y, a2z, b1x, b1y, b1z, b2x, b2y, b2z)
                depth = rad_a[p] + rad_o[q] - d
                if depth > touch and depth > best:
                    best = depth
        out[r] = best
    return out


def _build() -> Callable[..., np.ndarray] | None:
    """The compiled ``_deepest_rows`` (its helpers compiled first, so that it calls theirs), or None."""
    global _clip01, _segment_distance, _cull
    if os.environ.get("STAGEFIGHT_NO_NUMBA"):
        return None
    try:
        import numba
    except ImportError:
        return None
    jit = numba.njit(cache=True, nogil=True)
    _clip01 = jit(_clip01)
    _segment_distance = jit(_segment_distance)
    _cull = jit(_cull)
    return jit(_deepest_rows)  # type: ignore[no-any-return]


_KERNEL: Callable[..., np.ndarray] | None = None
_BUILT = False
_NO_EXEMPT = np.zeros((0, 0), bool)


def available() -> bool:
    """Whether the compiled kernel runs (numba installed and not switched off).  numba is imported
    here, on the first search, not when the planner is imported (it takes half a second)."""
    global _KERNEL, _BUILT
    if not _BUILT:
        _KERNEL, _BUILT = _build(), True
    return _KERNEL is not None


def deepest(a: Any, o: Any, touch: float) -> np.ndarray:
    """``pruning._deepest(a, o)`` by the compiled loops (``available()`` must be True); ``a`` and ``o``
    are ``pruning.Body``s."""
    assert _KERNEL is not None
    va, vo = a.view, o.view
    ea = a.exempt if a.exempt is not None else _NO_EXEMPT
    eo = o.exempt if o.exempt is not None else _NO_EXEMPT
    return _KERNEL(va.caps, va.cap_mid, va.cap_half, va.radii, va.root, va.body_extent,
                   a.act, a.frame, a.cs, a.sn, a.px, a.py, ea, a.exempt is not None,
                   vo.caps, vo.cap_mid, vo.cap_half, vo.radii, vo.root, vo.body_extent,
                   o.act, o.frame, o.cs, o.sn, o.px, o.py, eo, o.exempt is not None, touch)


def warm() -> None:
    """Load (or compile) the kernel in this process now: called before worker processes fork
    (``fanout.Workers``), so that they inherit the machine code instead of each loading it again
    (about 0.4 s a worker from numba's cache, seconds to compile when the cache is cold)."""
    if not available():
        return
    assert _KERNEL is not None
    f8, i8 = np.zeros(1), np.zeros(1, np.int64)
    caps, mid, half, root, ext = np.zeros((1, 1, 1, 2, 3)), np.zeros((1, 1, 1, 3)), np.zeros((1, 1, 1)), np.zeros((1, 1, 3)), np.zeros((1, 1))
    _KERNEL(caps, mid, half, f8, root, ext, i8, i8, f8, f8, f8, f8, _NO_EXEMPT, False,
            caps, mid, half, f8, root, ext, i8, i8, f8, f8, f8, f8, _NO_EXEMPT, False, 0.0)
