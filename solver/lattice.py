"""Vortex-ring lattice on a thin rectangular wing.

Geometry follows Katz & Plotkin (*Low-Speed Aerodynamics*, 2nd ed., §12.3 and §13.12):
the wing surface (mean camber surface) is cut into ``n_chord x n_span`` panels; each
panel carries a vortex ring whose leading segment lies on the panel's quarter-chord
line, so each ring is set a quarter panel downstream of its panel, and the last
ring's rear segment lies a quarter panel behind the trailing edge. The control point
(collocation point) is the ring's centroid, i.e. the panel's three-quarter-chord
point at mid-span of the panel.

Body frame: origin at the root leading edge, ``x`` downstream along the chord,
``y`` along the span (starboard), ``z`` up. All lengths in metres.

With ``symmetric=True`` (the default) only the starboard half ``y >= 0`` is stored;
the port half is its mirror image about the root plane ``y = 0``, accounted for in
the Biot--Savart kernels. ``n_span`` always counts the panels across the whole span.
"""

from __future__ import annotations

import math
import re
from dataclasses import dataclass, field

import numpy as np

__all__ = ["RectangularWing", "camber_line", "spacing"]

SPACINGS = ("uniform", "cosine")


def _check_positive(name: str, value: float) -> float:
    if not (isinstance(value, (int, float, np.integer, np.floating)) and math.isfinite(value) and value > 0):
        raise ValueError(f"{name} must be a finite number > 0, got {value!r}")
    return float(value)


def _check_count(name: str, value: int, minimum: int = 1) -> int:
    if isinstance(value, bool) or not isinstance(value, (int, np.integer)) or value < minimum:
        raise ValueError(f"{name} must be an integer >= {minimum}, got {value!r}")
    return int(value)


def spacing(n: int, kind: str) -> np.ndarray:
    """``n + 1`` panel edges on ``[0, 1]``.

    ``"uniform"``: equal panels. ``"cosine"``: ``(1 - cos(pi i / n)) / 2``, clustering
    panels at both ends (leading and trailing edge chordwise; root and tip spanwise
    for a full span, which is what a half span sees at its tip).
    """
    i = np.arange(n + 1, dtype=float)
    if kind == "uniform":
        return i / n
    if kind == "cosine":
        edges = 0.5 * (1.0 - np.cos(np.pi * i / n))
        edges[0], edges[-1] = 0.0, 1.0
        return edges
    raise ValueError(f"spacing must be one of {SPACINGS}, got {kind!r}")


# ---------------------------------------------------------------------------
# Camber lines (thin-aerofoil mean lines; z/c against x/c)
# ---------------------------------------------------------------------------

_NACA5_STANDARD = {
    # Mean-line designation (first three digits) -> (p, m, k1) for the standard
    # (non-reflexed) NACA 5-digit lines: Abbott & von Doenhoff, Theory of Wing
    # Sections (1959), §6.6 (design CL = 0.3).
    "210": (0.05, 0.0580, 361.400),
    "220": (0.10, 0.1260, 51.640),
    "230": (0.15, 0.2025, 15.957),
    "240": (0.20, 0.2900, 6.643),
    "250": (0.25, 0.3910, 3.230),
}


def camber_line(name: str, x: np.ndarray) -> np.ndarray:
    """Mean-line ordinate ``z/c`` at chord fractions ``x`` for a named section.

    ``name``: ``"flat"``, ``"NACAmpxx"`` (4-digit, e.g. ``NACA2412``) or
    ``"NACAlpqxx"`` with ``q = 0`` (standard 5-digit, e.g. ``NACA23012``). The
    thickness digits are ignored: the UVLM is a thin-surface model.
    """
    x = np.asarray(x, dtype=float)
    key = name.strip().upper().replace(" ", "").replace("-", "")
    if key in ("FLAT", "FLATPLATE"):
        return np.zeros_like(x)
    match = re.fullmatch(r"NACA(\d{4,5})", key)
    if not match:
        raise ValueError(
            f"camber must be 'flat', 'NACAmpxx' (4-digit) or 'NACAlpqxx' (5-digit), got {name!r}"
        )
    digits = match.group(1)
    z = np.zeros_like(x)
    if len(digits) == 4:
        m = int(digits[0]) / 100.0
        p = int(digits[1]) / 10.0
        if m == 0.0:
            return z
        if not 0.0 < p < 1.0:
            raise ValueError(f"camber {name!r}: the position digit must be 1..9 when the camber digit is non-zero")
        front = x < p
        z[front] = m / p**2 * (2 * p * x[front] - x[front] ** 2)
        z[~front] = m / (1 - p) ** 2 * ((1 - 2 * p) + 2 * p * x[~front] - x[~front] ** 2)
        return z
    line = digits[:3]
    if line not in _NACA5_STANDARD:
        raise ValueError(
            f"camber {name!r}: only the standard 5-digit mean lines {sorted('NACA' + k + 'xx' for k in _NACA5_STANDARD)} "
            "are supported (reflexed lines, third digit 1, are not)"
        )
    _, m, k1 = _NACA5_STANDARD[line]
    front = x < m
    xf = x[front]
    z[front] = k1 / 6.0 * (xf**3 - 3 * m * xf**2 + m**2 * (3 - m) * xf)
    z[~front] = k1 * m**3 / 6.0 * (1 - x[~front])
    return z


@dataclass(frozen=True)
class RectangularWing:
    """A thin rectangular wing discretised into vortex rings.

    Parameters
    ----------
    chord : float
        Chord ``c`` (m), > 0.
    span : float
        Full span ``b`` tip to tip (m), > 0.
    n_chord : int
        Panels along the chord, >= 1.
    n_span : int
        Panels across the whole span, >= 1 (even when ``symmetric``).
    camber : str
        ``"flat"``, a NACA 4-digit or a standard NACA 5-digit designation.
    spacing : str or (str, str)
        ``"uniform"`` or ``"cosine"``; a pair sets chordwise and spanwise separately.
    symmetric : bool
        Store the starboard half and mirror it about the root plane (default).

    Attributes (derived; body frame, m)
    -----------------------------------
    panel_nodes : (n_chord+1, n_half+1, 3) panel corner points on the camber surface.
    ring_nodes : (n_chord+1, n_half+1, 3) vortex-ring corners (quarter-panel shifted).
    control_points : (n_chord, n_half, 3) ring centroids.
    normals : (n_chord, n_half, 3) unit normals at the control points (upward).
    areas : (n_chord, n_half) panel areas (m^2).
    """

    chord: float
    span: float
    n_chord: int
    n_span: int
    camber: str = "flat"
    spacing: str | tuple[str, str] = "uniform"
    symmetric: bool = True

    panel_nodes: np.ndarray = field(init=False, repr=False, compare=False)
    ring_nodes: np.ndarray = field(init=False, repr=False, compare=False)
    control_points: np.ndarray = field(init=False, repr=False, compare=False)
    normals: np.ndarray = field(init=False, repr=False, compare=False)
    areas: np.ndarray = field(init=False, repr=False, compare=False)

    def __post_init__(self) -> None:
        set_ = object.__setattr__
        set_(self, "chord", _check_positive("chord", self.chord))
        set_(self, "span", _check_positive("span", self.span))
        set_(self, "n_chord", _check_count("n_chord", self.n_chord))
        set_(self, "n_span", _check_count("n_span", self.n_span))
        if not isinstance(self.symmetric, (bool, np.bool_)):
            raise ValueError(f"symmetric must be True or False, got {self.symmetric!r}")
        if self.symmetric and self.n_span % 2:
            raise ValueError(
                f"n_span must be even for a symmetric (half-span + image) lattice, got {self.n_span}; "
                "use symmetric=False for an odd panel count"
            )
        chord_kind, span_kind = (self.spacing, self.spacing) if isinstance(self.spacing, str) else tuple(self.spacing)
        for kind in (chord_kind, span_kind):
            if kind not in SPACINGS:
                raise ValueError(f"spacing must be one of {SPACINGS} (or a pair of them), got {self.spacing!r}")
        camber_line(self.camber, np.zeros(1))  # validate the name before building anything

        xs = spacing(self.n_chord, chord_kind)                 # chord fractions of panel edges
        full = spacing(self.n_span, span_kind) - 0.5           # span fractions, -1/2 .. 1/2
        ys = full[self.n_span // 2:] if self.symmetric else full
        if self.symmetric:
            ys = ys.copy()
            ys[0] = 0.0  # exactly on the mirror plane
        n_y = ys.size

        panel = self._surface(xs, ys)
        # Ring corners: quarter of the local panel length downstream, along the surface
        # chord direction. The last row goes a quarter of the last panel past the TE,
        # continuing the TE slope (Katz & Plotkin Fig. 12.17).
        ring = np.empty_like(panel)
        ring[:-1] = panel[:-1] + 0.25 * (panel[1:] - panel[:-1])
        ring[-1] = panel[-1] + 0.25 * (panel[-1] - panel[-2])
        centroid = 0.25 * (ring[:-1, :-1] + ring[1:, :-1] + ring[1:, 1:] + ring[:-1, 1:])
        # Normal from the ring diagonals (Katz & Plotkin Eq. 12.22), pointing up (+z).
        diag1 = ring[1:, 1:] - ring[:-1, :-1]
        diag2 = ring[:-1, 1:] - ring[1:, :-1]
        normal = np.cross(diag1, diag2)
        normal /= np.linalg.norm(normal, axis=-1, keepdims=True)
        if np.any(normal[..., 2] <= 0.0):
            raise AssertionError("ring normals must point up; lattice ordering is broken")
        pd1 = panel[1:, 1:] - panel[:-1, :-1]
        pd2 = panel[:-1, 1:] - panel[1:, :-1]
        area = 0.5 * np.linalg.norm(np.cross(pd1, pd2), axis=-1)

        for name, value in (("panel_nodes", panel), ("ring_nodes", ring), ("control_points", centroid),
                            ("normals", normal), ("areas", area)):
            value.setflags(write=False)
            set_(self, name, value)
        assert ring.shape == (self.n_chord + 1, n_y, 3)

    def _surface(self, xs: np.ndarray, ys: np.ndarray) -> np.ndarray:
        """Camber-surface points at chord fractions ``xs`` and span fractions ``ys`` (m)."""
        pts = np.zeros((xs.size, ys.size, 3))
        pts[:, :, 0] = (xs * self.chord)[:, None]
        pts[:, :, 1] = (ys * self.span)[None, :]
        pts[:, :, 2] = (camber_line(self.camber, xs) * self.chord)[:, None]
        return pts

    # ------------------------------------------------------------------ sizes
    @property
    def n_half(self) -> int:
        """Spanwise panels stored (half the span when symmetric)."""
        return self.ring_nodes.shape[1] - 1

    @property
    def n_panels(self) -> int:
        """Stored panels, i.e. unknown ring circulations."""
        return self.n_chord * self.n_half

    @property
    def smallest_panel_side(self) -> float:
        """Shortest chordwise or spanwise panel edge (m)."""
        dx = np.diff(self.panel_nodes[:, 0, 0]).min()
        dy = np.diff(self.panel_nodes[0, :, 1]).min()
        return float(min(dx, dy))

    @property
    def area(self) -> float:
        """Planform reference area ``c b`` of the whole wing (m^2)."""
        return self.chord * self.span

    @property
    def aspect_ratio(self) -> float:
        return self.span / self.chord

    @property
    def trailing_edge(self) -> np.ndarray:
        """Rear segment of the last ring row, where the wake attaches: (n_half+1, 3), body frame."""
        return self.ring_nodes[-1]
