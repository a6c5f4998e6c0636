"""The shed wake: vortex-ring rows behind the trailing edge, with a far-wake policy.

Data layout (inertial frame, m): ``nodes[k]`` (n_y, 3) is the rear edge of wake row
``k``; row 0 is the newest. Row ``k``'s front edge is ``nodes[k-1]``, and row 0's front
edge is the wing's trailing-edge vortex line at whatever wing position is being
solved, so the newest row stays attached to the wing within a time step.
``gamma[k]`` (n_y - 1,) is row ``k``'s ring circulation (m^2/s).

Time stepping (explicit Kutta condition, Katz & Plotkin §13.12): after the wing
circulation ``G(t_n)`` is accepted, every wake node, including the trailing-edge line
itself, moves with the local velocity for one step (forward Euler, like K&P); the
wing then moves to ``t_{n+1}`` and a new row opens between its trailing edge and the
convected line, carrying the trailing-edge circulation ``G_TE(t_n)``.

Far-wake policy (:class:`solver.parameters.WakeSettings`, the config's ``wake``
section): the newest ``free_rows`` rows roll up freely (nodes move with free stream +
external field + all induced velocity); older rows are *frozen*: convected with the free stream and external field only, so their
shape is kept but nobody pays for their induced velocity at their own nodes; rows
beyond ``max_rows`` are truncated. Dropping the oldest ring keeps the ring
lattice closed (the new last row's rear edge carries the lumped starting vortex), so
the total circulation, bound plus wake, stays zero strip by strip. ``None`` means
unlimited. The defaults, declared once in the config schema, come from the convergence
study in ``docs/studies/wake-convergence.md``.

Lumped far field (``lump_ratio``, :func:`far_field`): for their *induced velocity*, the
wake rows far from the points where it is wanted are merged into coarser rows; the
rows' own positions and circulations are kept exactly, and they are what is convected.
Counting node lines from the trailing edge (line 0), the points are the free node lines
(in blocks of :data:`TARGET_LINES` lines: one block at the default 11 free lines) and the
control points (which see the lumping of the first block). For a block of lines
``first..last``, the lines behind ``last`` are split into consecutive groups, a group that
starts ``d`` lines behind ``last`` holding ``max(1, floor(lump_ratio * d))`` lines, and so
are the lines ahead of ``first`` (towards the trailing edge); a group's length is then at
most ``lump_ratio`` times its distance from the block, and the rows next to the block stay
single. Each group becomes one node line at the mean position of its lines, carrying the
sum of their spanwise vortex strengths (the ring lattice does this by itself: the ring
behind a group line carries the circulation of the row behind the group's last line).
The sum is exact and, the line sitting at the centroid of equally spaced lines, the
dipole error vanishes: what is left is second order in the group's length over its
distance to the point and over the shed wavelength. The trailing (chordwise) legs
between two group lines carry the circulation of the row halfway between them
(midpoint rule, also second order). Line 0 (the trailing edge, shared with the wing)
and the last line, which carries the whole circulation of the last row (the lumped
starting vortex of a truncated wake), are never grouped: a line that strong, moved to
a group's centroid, would make a first-order error. With both ends in place the
lattice stays closed, so Kelvin's theorem holds strip by strip. ``lump_ratio = 0`` is
the exact far field (every row).
"""

from __future__ import annotations

import functools

import numpy as np

from .parameters import WakeSettings

__all__ = ["Wake", "far_field", "TARGET_LINES"]

#: Free node lines per block of points that share one lumped lattice (module docstring).
#: The default's 11 free lines are one block; a long free wake (the untruncated case)
#: is split, so that each block sees the rows far from it lumped.
TARGET_LINES = 16


class Wake:
    """Rows of wake vortex rings, newest first. See the module docstring."""

    def __init__(self, n_nodes_span: int):
        self.nodes = np.zeros((0, n_nodes_span, 3))
        self.gamma = np.zeros((0, n_nodes_span - 1))

    @property
    def n_rows(self) -> int:
        return self.gamma.shape[0]

    def lattice(self, trailing_edge: np.ndarray, rows: int | None = None) -> tuple[np.ndarray, np.ndarray]:
        """Ring lattice ``(nodes (n_rows+1, n_y, 3), gamma (n_rows, n_y-1))`` with the
        newest row attached to ``trailing_edge`` (n_y, 3); ``rows``: only the newest
        ``rows`` rows (fewer if the wake is shorter), without copying the others."""
        nodes, gamma = (self.nodes, self.gamma) if rows is None else (self.nodes[:rows], self.gamma[:rows])
        return np.concatenate((trailing_edge[None], nodes), axis=0), gamma

    def shed(self, moved_nodes: np.ndarray, trailing_edge_gamma: np.ndarray, settings: WakeSettings) -> None:
        """Accept a step: ``moved_nodes`` (n_rows+1, n_y, 3) are the convected lattice nodes
        (trailing-edge line first); the new row carries ``trailing_edge_gamma``."""
        self.nodes = moved_nodes
        self.gamma = np.concatenate((trailing_edge_gamma[None], self.gamma), axis=0)
        if settings.max_rows is not None and self.n_rows > settings.max_rows:
            self.nodes = self.nodes[: settings.max_rows]
            self.gamma = self.gamma[: settings.max_rows]

    def get_state(self) -> dict:
        return {"nodes": self.nodes.copy(), "gamma": self.gamma.copy()}

    def set_state(self, state: dict) -> None:
        self.nodes = np.array(state["nodes"], dtype=float)
        self.gamma = np.array(state["gamma"], dtype=float)


def far_field(nodes: np.ndarray, gamma: np.ndarray, first: int, last: int,
              lump_ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """The ring lattice ``(nodes (R+1, n_y, 3) m, gamma (R, n_y-1) m^2/s)`` as it induces
    velocity at points on or near its node lines ``first..last``: the lines ahead of
    ``first`` and behind ``last`` lumped into groups (module docstring: lumped far field).

    ``lump_ratio`` in [0, 1): 0 returns the inputs themselves (the exact far field). Lines
    ``first..last``, line 0, the last line and every group of one line are unchanged.
    """
    if lump_ratio == 0.0:
        return nodes, gamma
    starts, sizes = _groups(gamma.shape[0], first, last, lump_ratio)
    coarse_nodes = np.add.reduceat(nodes, starts, axis=0) / sizes[:, None, None]
    return coarse_nodes, gamma[starts[1:] - 1]


@functools.lru_cache(maxsize=64)
def _groups(n_rows: int, first: int, last: int, lump_ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """The first line of every group of :func:`far_field` and the group sizes (lines). They
    depend on the lattice's length and the block only, so they are computed once per
    length (a run's wake grows to max_rows, then keeps it): the same arrays every call."""
    last = min(last, n_rows)
    ahead = []  # group starts ahead of the block, walking from it towards line 1
    line = first - 1
    while line >= 1:
        start = max(1, line - max(1, int(lump_ratio * (first - line))) + 1)
        ahead.append(start)
        line = start - 1
    behind = []  # group starts behind the block, up to line R - 1
    line = last + 1
    while line < n_rows:
        behind.append(line)
        line += max(1, int(lump_ratio * (line - last)))
    starts = np.array([0] * (first > 0) + ahead[::-1] + list(range(first, last + 1)) + behind
                      + [n_rows] * (last < n_rows))
    sizes = np.diff(np.append(starts, n_rows + 1))
    starts.setflags(write=False)  # shared between calls through the cache
    sizes.setflags(write=False)
    return starts, sizes
