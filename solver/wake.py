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

Far-wake policy (:class:`WakeSettings`): the newest ``free_rows`` rows roll up freely
(nodes move with free stream + external field + all induced velocity); older rows
are *frozen*: convected with the free stream and external field only, so their
shape is kept but nobody pays for their induced velocity at their own nodes; rows
beyond ``max_rows`` are truncated. Dropping the oldest ring keeps the ring
lattice closed (the new last row's rear edge carries the lumped starting vortex), so
the total circulation, bound plus wake, stays zero strip by strip. ``None`` means
unlimited. The defaults come from the convergence study in
``docs/wake-convergence.md``.
"""

from __future__ import annotations

import math
from dataclasses import asdict, dataclass

import numpy as np

__all__ = ["WakeSettings", "Wake"]


@dataclass(frozen=True)
class WakeSettings:
    """Wake model settings.

    Attributes
    ----------
    free_rows : int or None
        Newest rows that roll up freely (>= 0; ``None`` = all rows free).
    max_rows : int or None
        Rows kept in total (>= 1; ``None`` = never truncate). Rows older than
        ``free_rows`` and younger than ``max_rows`` are frozen (convected with the
        free stream and the external field only).
    core_radius : float or None
        Vatistas n = 2 core radius of every vortex segment (m, > 0). ``None``: 5 % of
        the wing's smallest panel side, small enough that the bound lattice's
        influence changes by < 1e-4 relative (the kernel's error is
        ``(rc/d)^4 / 2`` at distance ``d`` >= half a panel), large enough to keep
        wake nodes that pass close to a segment bounded.
    """

    free_rows: int | None = 10
    max_rows: int | None = 160
    core_radius: float | None = None

    def __post_init__(self) -> None:
        if self.free_rows is not None and (isinstance(self.free_rows, bool) or int(self.free_rows) != self.free_rows
                                           or self.free_rows < 0):
            raise ValueError(f"free_rows must be an integer >= 0 or None, got {self.free_rows!r}")
        if self.max_rows is not None and (isinstance(self.max_rows, bool) or int(self.max_rows) != self.max_rows
                                          or self.max_rows < 1):
            raise ValueError(f"max_rows must be an integer >= 1 or None, got {self.max_rows!r}")
        if self.core_radius is not None and not (math.isfinite(self.core_radius) and self.core_radius > 0):
            raise ValueError(f"core_radius must be a finite length > 0 m or None, got {self.core_radius!r}")

    def core_for(self, smallest_panel_side: float) -> float:
        """Core radius (m) for a lattice whose smallest panel side is given (m)."""
        return 0.05 * smallest_panel_side if self.core_radius is None else float(self.core_radius)

    def as_dict(self) -> dict:
        return {k: ("none" if v is None else v) for k, v in asdict(self).items()}


UNTRUNCATED_FREE = WakeSettings(free_rows=None, max_rows=None)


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
