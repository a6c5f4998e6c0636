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
study in ``docs/wake-convergence.md``.

Lumped far field (``lump_ratio``, :func:`far_field`): for their *induced velocity* (at
the free rows' nodes and at the wing's control points) the frozen rows are merged into
coarser rows; their own positions and circulations are kept exactly and are what is
convected. Counting node lines from the trailing edge (line 0), the lines behind the
last free line ``F`` are split into consecutive groups; a group that starts ``d`` lines
behind ``F`` holds ``max(1, floor(lump_ratio * d))`` lines, so a group's length is at most
``lump_ratio`` times its distance from the nearest free node line, and the first rows
behind the free ones stay single. Each group becomes one node line at the mean position
of its lines, carrying the sum of their spanwise vortex strengths (the ring lattice
does this by itself: the ring behind a group line carries the circulation of the ring
behind the group's last line). The sum is exact and, the line sitting at the centroid
of equally spaced lines, the dipole error vanishes: what is left is second order in
the group's length over the distance to the point and over the shed wavelength; the
trailing (chordwise) legs between two group lines carry the circulation of the row
halfway between them (midpoint rule, also second order). The start and the end of the
lattice are unchanged, so Kelvin's theorem still holds strip by strip.
``lump_ratio = 0`` is the exact far field (every row).
"""

from __future__ import annotations

import numpy as np

from .parameters import WakeSettings

__all__ = ["Wake", "far_field"]


class Wake:
    """Rows of wake vortex rings, newest first. See the module docstring."""

    def __init__(self, n_nodes_span: int):
        self.nodes = np.zeros((0, n_nodes_span, 3))
        self.gamma = np.zeros((0, n_nodes_span - 1))

    @property
    def n_rows(self) -> int:
        return self.gamma.shape[0]

    def lattice(self, trailing_edge: np.ndarray) -> tuple[np.ndarray, np.ndarray]:
        """Ring lattice ``(nodes (n_rows+1, n_y, 3), gamma (n_rows, n_y-1))`` with the
        newest row attached to ``trailing_edge`` (n_y, 3)."""
        return np.concatenate((trailing_edge[None], self.nodes), axis=0), self.gamma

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


def far_field(nodes: np.ndarray, gamma: np.ndarray, last_free_line: int,
              lump_ratio: float) -> tuple[np.ndarray, np.ndarray]:
    """The ring lattice ``(nodes (R+1, n_y, 3) m, gamma (R, n_y-1) m^2/s)`` with its node
    lines behind ``last_free_line`` lumped into groups (module docstring: lumped far field).

    ``lump_ratio`` in [0, 1): 0 returns the inputs themselves (the exact far field). Lines
    up to ``last_free_line`` and the last line are returned unchanged, and so is every
    group of one line.
    """
    n_rows = gamma.shape[0]
    first = last_free_line + 1
    if lump_ratio == 0.0 or first >= n_rows:
        return nodes, gamma
    starts = []
    line = first
    while line < n_rows:
        starts.append(line)
        line += max(1, int(lump_ratio * (line - last_free_line)))
    starts.append(n_rows)  # the last line (the lumped starting vortex) stays where it is
    starts_arr = np.array(starts)
    sizes = np.diff(np.append(starts_arr, n_rows + 1))
    lumped = np.add.reduceat(nodes[first:], starts_arr - first, axis=0) / sizes[:, None, None]
    coarse_nodes = np.concatenate((nodes[:first], lumped), axis=0)
    coarse_gamma = np.concatenate((gamma[:first], gamma[starts_arr[1:] - 1]), axis=0)
    return coarse_nodes, coarse_gamma
