"""Biot--Savart kernels for straight vortex segments (numba).

Core model: **Vatistas n = 2** (Bagai--Leishman) regularisation. A segment of
circulation ``G`` from ``A`` to ``B`` induces at ``P``

    v = G / (4 pi) * (r1 x r2) * [r0 . (r1/|r1| - r2/|r2|)] / sqrt(|r1 x r2|^4 + rc^4 |r0|^4)

with ``r0 = B - A``, ``r1 = P - A``, ``r2 = P - B``. Since ``|r1 x r2| = d |r0|`` for the
perpendicular distance ``d``, this is the singular Biot--Savart law times
``d^2 / sqrt(d^4 + rc^4)``: the factor is 1 - O((rc/d)^4) away from the core, so it
changes the far field far less than a Rankine cut-off or a Scully (n = 1) core of the
same radius, and it removes the 1/d singularity so free-wake roll-up stays bounded.
``rc`` must be > 0: with it, the kernel needs no branches (points on a segment's line
or at its end points give exactly zero), which lets LLVM vectorise the point loop.

Symmetry: with ``mirror=True`` each segment is accompanied by its image about the
plane ``y = 0``, with the end points mirrored and the circulation negated (a mirror
reverses the handedness of a vortex); this is the port half of a symmetric wing.

Determinism: each output point accumulates its segments in index order, one thread
per block of points, no fast-math: outputs are bit-identical run to run and for any
thread count. ``error_model="numpy"`` drops numba's Python-style zero-division checks
(the kernel never divides by zero: every denominator is a square root of a sum that
includes a positive term), and without those branches LLVM vectorises the point loop,
about twice as fast; IEEE results are unchanged (tests/unit/test_kernels.py).
"""

from __future__ import annotations

import math

import numba
import numpy as np

__all__ = [
    "induced_velocity",
    "lattice_velocity",
    "ring_influence",
    "ring_normal_influence",
    "lattice_segments",
]

FOUR_PI = 4.0 * math.pi
# Added under each square root: far below one ulp of any real value there, it only turns
# 0/0 (a point at a segment's end, a zero-length segment) into 0 * large = 0.
_TINY2 = 1e-300
_BLOCK = 16  # points per inner (vectorised) loop


@numba.njit(cache=True, inline="always", error_model="numpy")
def _pair(r0x, r0y, r0z, r1x, r1y, r1z, inv1, r2x, r2y, r2z, inv2, strength, core):
    """One segment's velocity at one point: the law of the module docstring, given
    ``r0 = B - A``, ``r1 = P - A``, ``r2 = P - B``, the inverse lengths of ``r1`` and ``r2``,
    ``strength = G / (4 pi)`` and ``core = rc^4 |r0|^4``. Every kernel calls this."""
    cx = r1y * r2z - r1z * r2y
    cy = r1z * r2x - r1x * r2z
    cz = r1x * r2y - r1y * r2x
    c2 = cx * cx + cy * cy + cz * cz
    dot = r0x * (r1x * inv1 - r2x * inv2) + r0y * (r1y * inv1 - r2y * inv2) + r0z * (r1z * inv1 - r2z * inv2)
    f = strength * dot / math.sqrt(c2 * c2 + core + _TINY2)
    return f * cx, f * cy, f * cz


@numba.njit(cache=True, inline="always", error_model="numpy")
def _block(start, stop, px, py, pz, ax, ay, az, bx, by, bz, g, rc4, mirror, ux, uy, uz):
    """Velocity at points ``start:stop``; the innermost loop runs over the block's points
    so that LLVM vectorises across points without reordering any point's sum."""
    m = stop - start
    sx = np.zeros(_BLOCK)
    sy = np.zeros(_BLOCK)
    sz = np.zeros(_BLOCK)
    qx = px[start:stop]
    qy = py[start:stop]
    qz = pz[start:stop]
    n_images = 2 if mirror else 1
    for s in range(g.size):
        for image in range(n_images):
            sign = 1.0 if image == 0 else -1.0
            x0 = ax[s]
            y0 = sign * ay[s]
            z0 = az[s]
            x1 = bx[s]
            y1 = sign * by[s]
            z1 = bz[s]
            strength = sign * g[s] / FOUR_PI
            r0x = x1 - x0
            r0y = y1 - y0
            r0z = z1 - z0
            l2 = r0x * r0x + r0y * r0y + r0z * r0z
            core = rc4 * l2 * l2
            for k in range(m):
                r1x = qx[k] - x0
                r1y = qy[k] - y0
                r1z = qz[k] - z0
                r2x = qx[k] - x1
                r2y = qy[k] - y1
                r2z = qz[k] - z1
                inv1 = 1.0 / math.sqrt(r1x * r1x + r1y * r1y + r1z * r1z + _TINY2)
                inv2 = 1.0 / math.sqrt(r2x * r2x + r2y * r2y + r2z * r2z + _TINY2)
                vx, vy, vz = _pair(r0x, r0y, r0z, r1x, r1y, r1z, inv1, r2x, r2y, r2z, inv2, strength, core)
                sx[k] += vx
                sy[k] += vy
                sz[k] += vz
    for k in range(m):
        ux[start + k] = sx[k]
        uy[start + k] = sy[k]
        uz[start + k] = sz[k]


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _induced_velocity_parallel(px, py, pz, ax, ay, az, bx, by, bz, g, rc, mirror, ux, uy, uz):
    n_blocks = (px.size + _BLOCK - 1) // _BLOCK
    for block in numba.prange(n_blocks):
        start = block * _BLOCK
        _block(start, min(start + _BLOCK, px.size), px, py, pz, ax, ay, az, bx, by, bz, g, rc**4, mirror, ux, uy, uz)


@numba.njit(cache=True, error_model="numpy")
def _induced_velocity_serial(px, py, pz, ax, ay, az, bx, by, bz, g, rc, mirror, ux, uy, uz):
    n_blocks = (px.size + _BLOCK - 1) // _BLOCK
    for block in range(n_blocks):
        start = block * _BLOCK
        _block(start, min(start + _BLOCK, px.size), px, py, pz, ax, ay, az, bx, by, bz, g, rc**4, mirror, ux, uy, uz)


#: Below this many point-segment pairs a call runs on one thread: starting the thread
#: pool costs more than the work (measured: ~30 us per parallel launch on 2 cores).
#: With ``numba.set_num_threads(1)`` (what a sweep job uses, one job per core) every
#: call is serial: oversubscribed parallel regions are many times slower.
#: Both paths do the same arithmetic in the same order, so results are bit-identical.
PARALLEL_THRESHOLD = 20_000


def induced_velocity(points: np.ndarray, a: np.ndarray, b: np.ndarray, strength: np.ndarray,
                     core_radius: float, mirror: bool) -> np.ndarray:
    """Velocity (m/s) induced at ``points`` (n, 3) by segments ``a -> b`` (s, 3) of circulation
    ``strength`` (s,) (m^2/s), Vatistas n = 2 core of radius ``core_radius`` (m, > 0).

    Returns an (n, 3) array. ``mirror`` adds the image of every segment about ``y = 0``.
    """
    if not core_radius > 0.0:
        raise ValueError(f"core_radius must be > 0 m, got {core_radius!r}")
    p = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3).T)
    a = np.ascontiguousarray(np.asarray(a, dtype=np.float64).reshape(-1, 3).T)
    b = np.ascontiguousarray(np.asarray(b, dtype=np.float64).reshape(-1, 3).T)
    g = np.ascontiguousarray(strength, dtype=np.float64).ravel()
    out = np.empty_like(p)
    parallel = numba.get_num_threads() > 1 and p.shape[1] * g.size > PARALLEL_THRESHOLD
    kernel = _induced_velocity_parallel if parallel else _induced_velocity_serial
    kernel(p[0], p[1], p[2], a[0], a[1], a[2], b[0], b[1], b[2], g,
           float(core_radius), bool(mirror), out[0], out[1], out[2])
    return out.T.reshape(np.shape(points))


def lattice_segments(nodes: np.ndarray, gamma: np.ndarray, symmetric: bool,
                     legs: str = "all") -> tuple[np.ndarray, np.ndarray, np.ndarray]:
    """Net vortex segments of a ring lattice.

    ``nodes`` (R+1, N+1, 3) are ring corners, ``gamma`` (R, N) ring circulations; ring
    ``(i, j)`` runs ``nodes[i,j] -> nodes[i,j+1] -> nodes[i+1,j+1] -> nodes[i+1,j]``.
    Shared edges are merged: a spanwise edge at row ``i`` carries
    ``gamma[i,j] - gamma[i-1,j]``, a chordwise edge at column ``j`` carries
    ``gamma[i,j-1] - gamma[i,j]`` (zero outside the lattice). This halves the segment
    count against four legs per ring. For a symmetric lattice the root column
    (``y = 0``) is dropped: its edge cancels exactly against its image.

    ``legs="trailing"`` keeps only the chordwise (trailing) legs and the rear edge of
    the last row (the trailing-edge line, where the wing meets its wake): what Katz &
    Plotkin's induced-drag downwash needs from the wing. Returns ``(a, b, strength)``.
    """
    n_rows, n_cols = gamma.shape
    padded = np.zeros((n_rows + 2, n_cols + 2))
    padded[1:-1, 1:-1] = gamma
    if legs not in ("all", "trailing"):
        raise ValueError(f"legs must be 'all' or 'trailing', got {legs!r}")
    rows = slice(None) if legs == "all" else slice(-1, None)
    span_g = (padded[1:, 1:-1] - padded[:-1, 1:-1])[rows]       # (R+1, N) or (1, N)
    parts_a = [nodes[rows, :-1].reshape(-1, 3)]
    parts_b = [nodes[rows, 1:].reshape(-1, 3)]
    parts_g = [span_g.ravel()]
    chord_g = padded[1:-1, :-1] - padded[1:-1, 1:]             # (R, N+1)
    first = 1 if symmetric else 0
    parts_a.append(nodes[:-1, first:].reshape(-1, 3))
    parts_b.append(nodes[1:, first:].reshape(-1, 3))
    parts_g.append(chord_g[:, first:].ravel())
    return np.concatenate(parts_a), np.concatenate(parts_b), np.concatenate(parts_g)


def ring_influence(points: np.ndarray, normals: np.ndarray, nodes: np.ndarray, core_radius: float,
                   symmetric: bool, legs: str = "all") -> np.ndarray:
    """Normal velocity at ``points`` per unit circulation of each ring of a lattice.

    Returns ``A`` of shape (n_points, R*N) with ``A[p, r] = v_r(points[p]) . normals[p]``,
    ring ``r = i*N + j`` in row-major order. Built once per rigid lattice. ``legs`` as in
    :func:`lattice_segments`.
    """
    n_rows, n_cols = nodes.shape[0] - 1, nodes.shape[1] - 1
    pts = np.asarray(points).reshape(-1, 3)
    nrm = np.asarray(normals).reshape(-1, 3)
    matrix = np.empty((pts.shape[0], n_rows * n_cols))
    unit = np.zeros((n_rows, n_cols))
    for r in range(n_rows * n_cols):
        unit.flat[r] = 1.0
        a, b, g = lattice_segments(nodes, unit, symmetric, legs)
        keep = g != 0.0
        v = induced_velocity(pts, a[keep], b[keep], g[keep], core_radius, symmetric)
        matrix[:, r] = np.einsum("ij,ij->i", v, nrm)
        unit.flat[r] = 0.0
    return matrix


@numba.njit(cache=True, error_model="numpy")
def _ring_normal_influence(px, py, pz, nx, ny, nz, nodes, rc4, mirror, out):
    n_rows, n_cols = nodes.shape[0] - 1, nodes.shape[1] - 1
    corners = ((0, 0), (0, 1), (1, 1), (1, 0), (0, 0))  # ring order, as lattice_segments
    ax, ay, az = np.empty(4), np.empty(4), np.empty(4)
    bx, by, bz = np.empty(4), np.empty(4), np.empty(4)
    unit = np.ones(4)
    ux, uy, uz = np.empty(px.size), np.empty(px.size), np.empty(px.size)
    for i in range(n_rows):
        for j in range(n_cols):
            for leg in range(4):  # the ring's four legs at unit circulation
                ia, ja = corners[leg]
                ib, jb = corners[leg + 1]
                ax[leg], ay[leg], az[leg] = nodes[i + ia, j + ja, 0], nodes[i + ia, j + ja, 1], nodes[i + ia, j + ja, 2]
                bx[leg], by[leg], bz[leg] = nodes[i + ib, j + jb, 0], nodes[i + ib, j + jb, 1], nodes[i + ib, j + jb, 2]
            for start in range(0, px.size, _BLOCK):  # the generic kernel's blocks, images included
                _block(start, min(start + _BLOCK, px.size), px, py, pz, ax, ay, az, bx, by, bz, unit, rc4, mirror,
                       ux, uy, uz)
            out[:, i * n_cols + j] = ux * nx + uy * ny + uz * nz


def ring_normal_influence(points: np.ndarray, normals: np.ndarray, nodes: np.ndarray, core_radius: float,
                          symmetric: bool) -> np.ndarray:
    """:func:`ring_influence` (``legs="all"``) in one compiled call: every ring's four legs
    (and their mirror images), for the small lattices whose matrix changes at every solve
    (the newest wake row, :meth:`solver.uvlm.UnsteadyVLM.solve` with ``wake.shed_weight``).
    Each ring's legs go through the generic kernel's block (``_block``), ring by ring rather
    than over merged edges, so it agrees with :func:`ring_influence` to round-off
    (tests/unit/test_kernels.py), not bit for bit; the root legs of a symmetric lattice
    cancel against their images."""
    pts = np.ascontiguousarray(np.asarray(points, dtype=np.float64).reshape(-1, 3))
    nrm = np.ascontiguousarray(np.asarray(normals, dtype=np.float64).reshape(-1, 3))
    lattice = np.ascontiguousarray(nodes, dtype=np.float64)
    out = np.zeros((pts.shape[0], (lattice.shape[0] - 1) * (lattice.shape[1] - 1)))
    _ring_normal_influence(pts[:, 0].copy(), pts[:, 1].copy(), pts[:, 2].copy(), nrm[:, 0].copy(), nrm[:, 1].copy(),
                           nrm[:, 2].copy(), lattice, float(core_radius) ** 4, bool(symmetric), out)
    return out


# ---------------------------------------------------------------------------
# Lattice kernel: the same law, with the per-node work shared between segments
# ---------------------------------------------------------------------------
#
# In a ring lattice every node ends up to four segments. The generic kernel computes
# P - A, P - B and their inverse lengths for every segment; here they are computed once
# per node and point, row by row, and reused by the spanwise segments of the row and the
# chordwise segments between it and the previous row. That halves the square roots and
# divisions, which bound the kernel's speed. The arithmetic of each segment term is the
# generic kernel's; only the order of the sum differs (rows, then spanwise before
# chordwise), so results agree with it to round-off (tests/unit/test_kernels.py).


@numba.njit(cache=True, inline="always", error_model="numpy")
def _lattice_block(start, stop, px, py, pz, nx, ny, nz, span_g, chord_g, first_col, rc4, mirror, ux, uy, uz):
    m = stop - start
    n_rows = nx.shape[0]
    n_cols = nx.shape[1]
    sx = np.zeros(_BLOCK)
    sy = np.zeros(_BLOCK)
    sz = np.zeros(_BLOCK)
    # Per-node vectors P - N and 1/|P - N| for the current and the previous row.
    cur = np.empty((4, n_cols, _BLOCK))
    prev = np.empty((4, n_cols, _BLOCK))
    qx = px[start:stop]
    qy = py[start:stop]
    qz = pz[start:stop]
    n_images = 2 if mirror else 1
    for image in range(n_images):
        sign = 1.0 if image == 0 else -1.0
        for i in range(n_rows):
            for j in range(n_cols):
                x0 = nx[i, j]
                y0 = sign * ny[i, j]
                z0 = nz[i, j]
                for k in range(m):
                    rx = qx[k] - x0
                    ry = qy[k] - y0
                    rz = qz[k] - z0
                    cur[0, j, k] = rx
                    cur[1, j, k] = ry
                    cur[2, j, k] = rz
                    cur[3, j, k] = 1.0 / math.sqrt(rx * rx + ry * ry + rz * rz + _TINY2)
            # Spanwise segments of row i: node (i, j) -> (i, j + 1).
            for j in range(n_cols - 1):
                strength = sign * span_g[i, j] / FOUR_PI
                if strength == 0.0:
                    continue
                r0x = nx[i, j + 1] - nx[i, j]
                r0y = sign * (ny[i, j + 1] - ny[i, j])
                r0z = nz[i, j + 1] - nz[i, j]
                l2 = r0x * r0x + r0y * r0y + r0z * r0z
                core = rc4 * l2 * l2
                for k in range(m):
                    vx, vy, vz = _pair(r0x, r0y, r0z, cur[0, j, k], cur[1, j, k], cur[2, j, k], cur[3, j, k],
                                       cur[0, j + 1, k], cur[1, j + 1, k], cur[2, j + 1, k], cur[3, j + 1, k],
                                       strength, core)
                    sx[k] += vx
                    sy[k] += vy
                    sz[k] += vz
            # Chordwise segments between rows i - 1 and i: node (i - 1, j) -> (i, j).
            if i > 0:
                for j in range(first_col, n_cols):
                    strength = sign * chord_g[i - 1, j] / FOUR_PI
                    if strength == 0.0:
                        continue
                    r0x = nx[i, j] - nx[i - 1, j]
                    r0y = sign * (ny[i, j] - ny[i - 1, j])
                    r0z = nz[i, j] - nz[i - 1, j]
                    l2 = r0x * r0x + r0y * r0y + r0z * r0z
                    core = rc4 * l2 * l2
                    for k in range(m):
                        vx, vy, vz = _pair(r0x, r0y, r0z, prev[0, j, k], prev[1, j, k], prev[2, j, k],
                                           prev[3, j, k], cur[0, j, k], cur[1, j, k], cur[2, j, k], cur[3, j, k],
                                           strength, core)
                        sx[k] += vx
                        sy[k] += vy
                        sz[k] += vz
            prev, cur = cur, prev
    for k in range(m):
        ux[start + k] = sx[k]
        uy[start + k] = sy[k]
        uz[start + k] = sz[k]


@numba.njit(cache=True, parallel=True, error_model="numpy")
def _lattice_velocity_parallel(px, py, pz, nx, ny, nz, span_g, chord_g, first_col, rc, mirror, ux, uy, uz):
    n_blocks = (px.size + _BLOCK - 1) // _BLOCK
    for block in numba.prange(n_blocks):
        start = block * _BLOCK
        _lattice_block(start, min(start + _BLOCK, px.size), px, py, pz, nx, ny, nz, span_g, chord_g, first_col,
                       rc**4, mirror, ux, uy, uz)


@numba.njit(cache=True, error_model="numpy")
def _edge_circulations(gamma):
    """The circulation of every lattice edge from the ring circulations ``gamma`` (R, N):
    spanwise edges (R+1, N), ``G[i] - G[i-1]``, and chordwise edges (R, N+1),
    ``G[:, j-1] - G[:, j]``, with zero circulation outside the lattice. The same
    subtractions, in the same order, as differencing the zero-padded array."""
    n_rows, n_cols = gamma.shape
    span_g = np.empty((n_rows + 1, n_cols))
    chord_g = np.empty((n_rows, n_cols + 1))
    for j in range(n_cols):
        span_g[0, j] = gamma[0, j] - 0.0
        for i in range(1, n_rows):
            span_g[i, j] = gamma[i, j] - gamma[i - 1, j]
        span_g[n_rows, j] = 0.0 - gamma[n_rows - 1, j]
    for i in range(n_rows):
        chord_g[i, 0] = 0.0 - gamma[i, 0]
        for j in range(1, n_cols):
            chord_g[i, j] = gamma[i, j - 1] - gamma[i, j]
        chord_g[i, n_cols] = gamma[i, n_cols - 1] - 0.0
    return span_g, chord_g


@numba.njit(cache=True, error_model="numpy")
def _lattice_velocity_points(points, nodes, gamma, first_col, rc, mirror):
    """The serial kernel with its set-up compiled too: ``points`` (M, 3), ``nodes``
    (R+1, N+1, 3), ``gamma`` (R, N) in, velocity (M, 3) out. The per-call set-up (edge
    circulations, coordinate arrays) costs more than the kernel itself on the small
    lattices of a coupled step's solves (37 us a call in NumPy, docs/performance.md)."""
    span_g, chord_g = _edge_circulations(gamma)
    px = np.ascontiguousarray(points[:, 0])
    py = np.ascontiguousarray(points[:, 1])
    pz = np.ascontiguousarray(points[:, 2])
    nx = np.ascontiguousarray(nodes[:, :, 0])
    ny = np.ascontiguousarray(nodes[:, :, 1])
    nz = np.ascontiguousarray(nodes[:, :, 2])
    m = px.size
    ux = np.empty(m)
    uy = np.empty(m)
    uz = np.empty(m)
    n_blocks = (m + _BLOCK - 1) // _BLOCK
    for block in range(n_blocks):
        start = block * _BLOCK
        _lattice_block(start, min(start + _BLOCK, m), px, py, pz, nx, ny, nz, span_g, chord_g, first_col,
                       rc**4, mirror, ux, uy, uz)
    out = np.empty((m, 3))
    out[:, 0] = ux
    out[:, 1] = uy
    out[:, 2] = uz
    return out


def lattice_velocity(points: np.ndarray, nodes: np.ndarray, gamma: np.ndarray, core_radius: float,
                     symmetric: bool) -> np.ndarray:
    """Velocity (m/s) induced at ``points`` (..., 3) by a ring lattice: ``nodes``
    (R+1, N+1, 3), ring circulations ``gamma`` (R, N), Vatistas n = 2 core ``core_radius``
    (m, > 0); ``symmetric`` adds the mirror image about ``y = 0`` (and drops the root
    column's chordwise edges, which cancel against it). The same velocity as
    :func:`induced_velocity` on :func:`lattice_segments`, about twice as fast. Serial
    and parallel paths give the same bits (one thread per block of points, each summed
    in the same order)."""
    if not core_radius > 0.0:
        raise ValueError(f"core_radius must be > 0 m, got {core_radius!r}")
    n_rows, n_cols = gamma.shape
    flat = np.asarray(points, dtype=np.float64).reshape(-1, 3)
    n = np.asarray(nodes, dtype=np.float64)
    g = np.asarray(gamma, dtype=np.float64)
    pairs = flat.shape[0] * ((n_rows + 1) * n_cols + n_rows * (n_cols + 1))
    if not (pairs > PARALLEL_THRESHOLD and numba.get_num_threads() > 1):
        return _lattice_velocity_points(flat, n, g, 1 if symmetric else 0, float(core_radius),
                                        bool(symmetric)).reshape(np.shape(points))
    span_g, chord_g = _edge_circulations(g)
    p = np.ascontiguousarray(flat.T)
    nx, ny, nz = (np.ascontiguousarray(n[..., c]) for c in range(3))
    out = np.empty_like(p)
    _lattice_velocity_parallel(p[0], p[1], p[2], nx, ny, nz, span_g, chord_g, 1 if symmetric else 0,
                               float(core_radius), bool(symmetric), out[0], out[1], out[2])
    return out.T.reshape(np.shape(points))
