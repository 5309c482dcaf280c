"""The peers of benches/compare.py: the 2-PPa workloads as a competent NumPy or numba user writes
them, from the paper's closed forms, not by calling planar2t.

Closed forms: eqs. 10 and 13 with θ2 obtuse (ERRATA 1), eqs. 17–18, LCI of eq. 23 as
‖J‖_F²/|det J|, the error Jacobian of eq. 38 and LECI/LEC/LEP/LER of eqs. 31–34 (squares restored,
ERRATA 4–6). The peers do not implement rod interference, so they take designs whose limbs lie
in different planes (`params` refuses the others).

The numba kernels are written as a numba user who cares about speed would: `prange` over points
or rows, everything that depends on y only hoisted out of the node loop, the strokes (cheapest and
most often failing) tested first, indices computed only where they are needed, outputs allocated
once by NumPy (the allocator planar2t uses too) and filled in place. The NumPy versions are
vectorised over every point or node, with no Python loop.
"""

from __future__ import annotations

import math
from typing import Any

import numpy as np

import planar2t

#: Reason bits, as planar2t numbers them (planar2t.REASON_BITS; checked in the tests).
REACH_A, REACH_B, STROKE_A, STROKE_B, THETA1, THETA2, BASE, ORDER = (1 << k for k in range(8))
NO_ASSEMBLY = 1 << 9


def params(design: planar2t.Design) -> np.ndarray:
    """The design as the flat float64 array the peers take:
    [L2, L3, L4, L5, L6, x_A5 range, x_B5 range, θ1 range, θ2 range]."""
    if design.limbs_coplanar():
        raise ValueError(
            "design.limb_planes: the peers of compare.py have no rod-interference check, so they "
            "take designs whose limbs lie in different planes"
        )
    return np.array(
        [
            design.L2,
            design.L3,
            design.L4,
            design.L5,
            design.L6,
            *design.x_A5_range,
            *design.x_B5_range,
            *design.theta1_range,
            *design.theta2_range,
        ],
        dtype=np.float64,
    )


def empty_columns(n: int) -> tuple[np.ndarray, ...]:
    """Four float64 columns and a uint32 reason column, uninitialised: a batch's output."""
    return (np.empty(n), np.empty(n), np.empty(n), np.empty(n), np.empty(n, np.uint32))


def empty_block_columns(n: int) -> tuple[np.ndarray, ...]:
    """The same five columns as views of one block of 36·n bytes: the fastest way found to get
    fresh memory for them (one allocation, huge pages end to end), so the fill limit uses it."""
    block = np.empty(36 * n, np.uint8)
    f = block[: 32 * n].view(np.float64).reshape(4, n)
    return (f[0], f[1], f[2], f[3], block[32 * n :].view(np.uint32))


# ---------------------------------------------------------------------------------------------
# NumPy


def numpy_ik(p: np.ndarray, pts: np.ndarray, check: bool) -> tuple[np.ndarray, ...]:
    """Batch IK of an (N, 2) array: x_A5, x_B5, θ1, θ2 and the reason bits; NaN where infeasible."""
    L2, L3, L4, L5, L6, a0, a1, b0, b1, t10, t11, t20, t21 = p
    x, y = pts[:, 0], pts[:, 1]
    with np.errstate(invalid="ignore"):
        c1 = np.sqrt((L2 - y) * (L2 + y))
        c2 = np.sqrt((L4 - y) * (L4 + y))
        xa = x - L3 - L6 - c1
        xb = x + L5 + L6 + c2
        t1 = np.arcsin(y / L2)
        t2 = np.pi - np.arcsin(y / L4)
        reason = np.where(np.abs(y) > L2, REACH_A, 0) | np.where(np.abs(y) > L4, REACH_B, 0)
        reason = reason.astype(np.uint32)
        if check:
            # Sec. IV-B; the base gap and the order are x-invariant (the mechanism translates).
            ka, kb = L3 + L6 + c1, L5 + L6 + c2
            bits = (
                np.where((xa < a0) | (xa > a1), STROKE_A, 0)
                | np.where((xb < b0) | (xb > b1), STROKE_B, 0)
                | np.where((t1 < t10) | (t1 > t11), THETA1, 0)
                | np.where((t2 < t20) | (t2 > t21), THETA2, 0)
                | np.where(np.abs(ka + kb) < L3 + L5, BASE, 0)
                | np.where((ka <= 0) | (kb <= 0), ORDER, 0)
            )
            reason |= np.where(reason == 0, bits, 0).astype(np.uint32)
    bad = reason != 0
    for a in (xa, xb, t1, t2):
        a[bad] = np.nan
    return xa, xb, t1, t2, reason


def numpy_fk(p: np.ndarray, q: np.ndarray) -> tuple[np.ndarray, ...]:
    """Batch FK (assembly mode "up", no joint limits) of an (N, 2) array of (x_A5, x_B5)."""
    L2, L3, L4, L5, L6 = p[:5]
    a = q[:, 0] + L3 + L6
    b = q[:, 1] - L5 - L6
    gap = b - a
    with np.errstate(invalid="ignore", divide="ignore"):
        u = 0.5 * gap + 0.5 * (L2 - L4) * (L2 + L4) / gap
        h2 = (L2 - u) * (L2 + u)
        y = np.sqrt(h2)
        x = a + u
        t1 = np.arctan2(y, u)
        t2 = np.arctan2(y, x - b)
    bad = ~((np.abs(gap) > 1e-12 * (np.abs(a) + np.abs(b) + L2 + L4)) & (h2 >= 0))
    for v in (x, y, t1, t2):
        v[bad] = np.nan
    return x, y, t1, t2, np.where(bad, NO_ASSEMBLY, 0).astype(np.uint32)


def numpy_map(p: np.ndarray, x: np.ndarray, y: np.ndarray) -> dict[str, np.ndarray]:
    """The reason codes and LCI, LECI, LEC(Tx), LEC(Ty) of every node of the grid x × y (ny, nx)."""
    L2, L3, L4, L5, L6, a0, a1, b0, b1, t10, t11, t20, t21 = p
    X, Y = np.meshgrid(x, y)
    r = numpy_ik(p, np.column_stack([X.ravel(), Y.ravel()]), True)[4].reshape(X.shape)
    with np.errstate(invalid="ignore", divide="ignore"):
        c1 = np.sqrt((L2 - Y) * (L2 + Y))
        c2 = np.sqrt((L4 - Y) * (L4 + Y))
        loc = _locals_numpy(L2, L4, Y, c1, -c2)
    ok = r == 0
    return {"reason": r, **{k: np.where(ok, v, np.nan) for k, v in zip(MAP_FIELDS, loc)}}


def _locals_numpy(L2: float, L4: float, y: Any, e1: Any, e2: Any) -> tuple[Any, ...]:
    """LCI, LECI, LEC(Tx), LEC(Ty) from η₁ = c₁, η₂ = −c₂ (eqs. 23, 31–32, 38)."""
    j1, j2 = y / e1, y / e2
    lci = (2.0 + j1 * j1 + j2 * j2) / np.abs(j2 - j1)
    det = y * (e1 - e2)
    i00, i01, i10, i11 = y / det, -y / det, -e2 / det, e1 / det
    g11 = g12 = g22 = 0.0
    for r0, r1 in ((e1, 0.0), (0.0, e2), (L2, 0.0), (e1, 0.0), (0.0, L4), (0.0, -e2), (e1, -e2)):
        u = i00 * r0 + i01 * r1
        v = i10 * r0 + i11 * r1
        g11 = g11 + u * u
        g12 = g12 + u * v
        g22 = g22 + v * v
    big = 0.5 * (g11 + g22) + np.sqrt((0.5 * (g11 - g22)) ** 2 + g12 * g12)
    small = (g11 * g22 - g12 * g12) / big
    return lci, np.sqrt(big / small), np.sqrt(g11), np.sqrt(g22)


#: The map fields compared (planar2t's names).
MAP_FIELDS = ("LCI", "LECI", "LEC_Tx", "LEC_Ty")


def numpy_global(p: np.ndarray, x: np.ndarray, y: np.ndarray) -> dict[str, float]:
    """The global reduction over the workspace nodes of the grid, from the NumPy map."""
    m = numpy_map(p, x, y)
    ok = m["reason"] == 0
    lx, ly, lci, leci = m["LEC_Tx"][ok], m["LEC_Ty"][ok], m["LCI"][ok], m["LECI"][ok]
    f = np.sqrt(lx * lx + ly * ly)
    return _global_dict(
        int(ok.sum()),
        [lx.sum(), ly.sum(), (lx / f).sum(), (ly / f).sum(), (lx / ly).sum(), (ly / lx).sum(),
         lci.sum(), leci.sum()],
        float(lci.min()),
        float(lci.max()),
    )


def _global_dict(n: int, sums: Any, lo: float, hi: float) -> dict[str, float]:
    keys = ("GEC_Tx", "GEC_Ty", "GEP_Tx", "GEP_Ty", "GER_TxTy", "GER_TyTx", "mean_LCI", "mean_LECI")
    out: dict[str, float] = {"poses": n}
    out.update({k: float(s / n) for k, s in zip(keys, sums)})
    out.update({"LCI_min": lo, "LCI_max": hi})
    return out


# ---------------------------------------------------------------------------------------------
# Plain Python (the scalar peer)


def python_ik(design: planar2t.Design) -> Any:
    """The checked scalar IK in plain Python `math`, the design's constants bound once."""
    L2, L3, L4, L5, L6, a0, a1, b0, b1, t10, t11, t20, t21 = params(design).tolist()
    asin, sqrt, pi = math.asin, math.sqrt, math.pi

    def ik(x: float, y: float) -> tuple[float, float, float, float]:
        if not (abs(y) <= L2 and abs(y) <= L4):
            raise ValueError(f"(x_P, y_P) = ({x}, {y}) is unreachable")
        c1, c2 = sqrt((L2 - y) * (L2 + y)), sqrt((L4 - y) * (L4 + y))
        xa, xb = x - L3 - L6 - c1, x + L5 + L6 + c2
        t1, t2 = asin(y / L2), pi - asin(y / L4)
        ka, kb = L3 + L6 + c1, L5 + L6 + c2
        if not (a0 <= xa <= a1 and b0 <= xb <= b1 and t10 <= t1 <= t11 and t20 <= t2 <= t21
                and abs(ka + kb) >= L3 + L5 and ka > 0 and kb > 0):
            raise ValueError(f"(x_P, y_P) = ({x}, {y}) is unreachable")
        return xa, xb, t1, t2

    return ik


# ---------------------------------------------------------------------------------------------
# numba


def build_numba() -> dict[str, Any] | None:
    """The numba kernels by name, or None without numba."""
    try:
        import numba
    except ImportError:
        return None
    njit = numba.njit(cache=False, fastmath=False, nogil=True)
    pnjit = numba.njit(parallel=True, cache=False, fastmath=False, nogil=True)
    nan = math.nan

    @njit
    def row(p, y):
        # Everything of a row that does not depend on x: bits, c₁, c₂ and the local indices.
        L2, L3, L4, L5, L6 = p[0], p[1], p[2], p[3], p[4]
        bits = (REACH_A if abs(y) > L2 else 0) | (REACH_B if abs(y) > L4 else 0)
        if bits:
            return bits, nan, nan, nan, nan, nan, nan
        c1 = math.sqrt((L2 - y) * (L2 + y))
        c2 = math.sqrt((L4 - y) * (L4 + y))
        t1, t2 = math.asin(y / L2), math.pi - math.asin(y / L4)
        ka, kb = L3 + L6 + c1, L5 + L6 + c2
        if not (p[9] <= t1 <= p[10]):
            bits |= THETA1
        if not (p[11] <= t2 <= p[12]):
            bits |= THETA2
        if not abs(ka + kb) >= L3 + L5:
            bits |= BASE
        if not (ka > 0 and kb > 0):
            bits |= ORDER
        if bits:
            return bits, c1, c2, nan, nan, nan, nan
        e1, e2 = c1, -c2
        j1, j2 = y / e1, y / e2
        lci = (2.0 + j1 * j1 + j2 * j2) / abs(j2 - j1)
        det = y * (e1 - e2)
        i00, i01, i10, i11 = y / det, -y / det, -e2 / det, e1 / det
        # The seven columns of J_LES (eq. 38), unrolled.
        u0, v0 = i00 * e1, i10 * e1
        u1, v1 = i01 * e2, i11 * e2
        u2, v2 = i00 * L2, i10 * L2
        u4, v4 = i01 * L4, i11 * L4
        u5, v5 = -i01 * e2, -i11 * e2
        u6, v6 = i00 * e1 - i01 * e2, i10 * e1 - i11 * e2
        g11 = 2 * u0 * u0 + u1 * u1 + u2 * u2 + u4 * u4 + u5 * u5 + u6 * u6
        g22 = 2 * v0 * v0 + v1 * v1 + v2 * v2 + v4 * v4 + v5 * v5 + v6 * v6
        g12 = 2 * u0 * v0 + u1 * v1 + u2 * v2 + u4 * v4 + u5 * v5 + u6 * v6
        big = 0.5 * (g11 + g22) + math.sqrt((0.5 * (g11 - g22)) ** 2 + g12 * g12)
        small = (g11 * g22 - g12 * g12) / big
        return 0, c1, c2, lci, math.sqrt(big / small), math.sqrt(g11), math.sqrt(g22)

    @pnjit
    def ik(p, pts, check, xa, xb, t1, t2, r):
        L2, L3, L4, L5, L6 = p[0], p[1], p[2], p[3], p[4]
        for i in numba.prange(pts.shape[0]):
            x, y = pts[i, 0], pts[i, 1]
            a = b = s1 = s2 = nan
            bits = (REACH_A if abs(y) > L2 else 0) | (REACH_B if abs(y) > L4 else 0)
            if bits == 0:
                c1 = math.sqrt((L2 - y) * (L2 + y))
                c2 = math.sqrt((L4 - y) * (L4 + y))
                a, b = x - L3 - L6 - c1, x + L5 + L6 + c2
                s1, s2 = math.asin(y / L2), math.pi - math.asin(y / L4)
                if check:
                    if not (p[5] <= a <= p[6]):
                        bits |= STROKE_A
                    if not (p[7] <= b <= p[8]):
                        bits |= STROKE_B
                    if not (p[9] <= s1 <= p[10]):
                        bits |= THETA1
                    if not (p[11] <= s2 <= p[12]):
                        bits |= THETA2
                    ka, kb = L3 + L6 + c1, L5 + L6 + c2
                    if not abs(ka + kb) >= L3 + L5:
                        bits |= BASE
                    if not (ka > 0 and kb > 0):
                        bits |= ORDER
            if bits:
                xa[i] = xb[i] = t1[i] = t2[i] = nan
            else:
                xa[i], xb[i], t1[i], t2[i] = a, b, s1, s2
            r[i] = bits

    @pnjit
    def fk(p, q, x, y, t1, t2, r):
        L2, L3, L4, L5, L6 = p[0], p[1], p[2], p[3], p[4]
        for i in numba.prange(q.shape[0]):
            a = q[i, 0] + L3 + L6
            b = q[i, 1] - L5 - L6
            gap = b - a
            ok = abs(gap) > 1e-12 * (abs(a) + abs(b) + L2 + L4)
            if ok:
                u = 0.5 * gap + 0.5 * (L2 - L4) * (L2 + L4) / gap
                h2 = (L2 - u) * (L2 + u)
                ok = h2 >= 0
            if ok:
                h = math.sqrt(h2)
                x[i], y[i] = a + u, h
                t1[i], t2[i] = math.atan2(h, u), math.atan2(h, a + u - b)
                r[i] = 0
            else:
                x[i] = y[i] = t1[i] = t2[i] = nan
                r[i] = NO_ASSEMBLY

    @pnjit
    def fill(xa, xb, t1, t2, r):
        # The machine's limit for a batch's outputs: the same bytes written, nothing computed.
        for i in numba.prange(r.shape[0]):
            xa[i] = xb[i] = t1[i] = t2[i] = 1.0
            r[i] = 0

    @pnjit
    def fill_map(out, r):
        for j in numba.prange(r.shape[0]):
            for i in range(r.shape[1]):
                out[0][j, i] = out[1][j, i] = out[2][j, i] = out[3][j, i] = 1.0
                r[j, i] = 0

    @pnjit
    def map4(p, xs, ys, out, r):
        # Per node: the strokes; everything else once per row.
        L3, L5, L6 = p[1], p[3], p[4]
        for j in numba.prange(ys.size):
            bits, c1, c2, lci, leci, lx, ly = row(p, ys[j])
            o0, o1, o2, o3, rr = out[0][j], out[1][j], out[2][j], out[3][j], r[j]
            reach = bits & (REACH_A | REACH_B)
            for i in range(xs.size):
                b = bits
                if reach == 0:
                    a, bb = xs[i] - L3 - L6 - c1, xs[i] + L5 + L6 + c2
                    if not (p[5] <= a <= p[6]):
                        b |= STROKE_A
                    if not (p[7] <= bb <= p[8]):
                        b |= STROKE_B
                rr[i] = b
                if b:
                    o0[i] = o1[i] = o2[i] = o3[i] = nan
                else:
                    o0[i], o1[i], o2[i], o3[i] = lci, leci, lx, ly

    @njit
    def strokes_ok(p, x, c1, c2):
        a, b = x - p[1] - p[4] - c1, x + p[3] + p[4] + c2
        return p[5] <= a <= p[6] and p[7] <= b <= p[8]

    @njit
    def node_count(p, xs, c1, c2):
        # Per node: the stroke test and a count.
        L3, L5, L6 = p[1], p[3], p[4]
        m = 0
        for i in range(xs.size):
            a, b = xs[i] - L3 - L6 - c1, xs[i] + L5 + L6 + c2
            m += (p[5] <= a) & (a <= p[6]) & (p[7] <= b) & (b <= p[8])
        return m

    @njit
    def interval_count(p, x_anchor, kx0, nx, step, c1, c2):
        # The row trick: the stroke interval in closed form, its ends settled by the node test.
        ka, kb = p[1] + p[4] + c1, p[3] + p[4] + c2
        xlo, xhi = max(p[5] + ka, p[7] - kb), min(p[6] + ka, p[8] - kb)
        if not xlo <= xhi:
            return 0
        x0 = x_anchor + kx0 * step
        a = min(max(math.ceil((xlo - x0) / step), 0), nx)
        b = min(max(math.floor((xhi - x0) / step) + 1, a), nx)
        while a > 0 and strokes_ok(p, x_anchor + (kx0 + a - 1) * step, c1, c2):
            a -= 1
        while a < b and not strokes_ok(p, x_anchor + (kx0 + a) * step, c1, c2):
            a += 1
        while b < nx and strokes_ok(p, x_anchor + (kx0 + b) * step, c1, c2):
            b += 1
        while b > a and not strokes_ok(p, x_anchor + (kx0 + b - 1) * step, c1, c2):
            b -= 1
        return b - a

    @pnjit
    def reduce(p, rows_trick, xs, x_anchor, kx0, nx, step, ys):
        # The row's indices once per row, its node count per node or by the row trick. Scalar
        # prange reductions: numba keeps one partial per thread, nothing per row.
        n = 0
        s1 = s2 = s3 = s4 = s5 = s6 = s7 = s8 = 0.0
        lo, hi = math.inf, -math.inf
        for j in numba.prange(ys.size):
            bits, c1, c2, lci, leci, lx, ly = row(p, ys[j])
            m = 0
            if bits == 0:
                if rows_trick:
                    m = interval_count(p, x_anchor, kx0, nx, step, c1, c2)
                else:
                    m = node_count(p, xs, c1, c2)
            if m > 0:
                f = math.sqrt(lx * lx + ly * ly)
                n += m
                s1 += m * lx
                s2 += m * ly
                s3 += m * (lx / f)
                s4 += m * (ly / f)
                s5 += m * (lx / ly)
                s6 += m * (ly / lx)
                s7 += m * lci
                s8 += m * leci
                lo = min(lo, lci)
                hi = max(hi, lci)
        return np.array([n, s1, s2, s3, s4, s5, s6, s7, s8]), lo, hi

    no_columns = np.empty(0)

    def reduce_nodes(p, xs, ys):
        return reduce(p, False, xs, 0.0, 0, xs.size, 1.0, ys)

    def reduce_rows(p, x_anchor, kx0, nx, step, ys):
        return reduce(p, True, no_columns, x_anchor, kx0, nx, step, ys)

    return {
        "ik": ik, "fk": fk, "fill": fill, "fill_map": fill_map, "map4": map4,
        "reduce_nodes": reduce_nodes, "reduce_rows": reduce_rows,
    }


def numba_reduction(kernels: dict[str, Any], name: str, *args: Any) -> dict[str, float]:
    """A numba reduction's result as a dict of the compared global figures."""
    s, lo, hi = kernels[name](*args)
    return _global_dict(int(s[0]), s[1:], float(lo), float(hi))
