"""Fractal measures of basin boundaries: basin entropy and the uncertainty exponent.

Generic: a basin map is a 2-D integer array of outcome labels (any integers, one per
attractor; e.g. the ``attractor`` index of :func:`analysis.wing.basins.basin_map` at one
speed) on a regular grid, or a vectorised function from starts to labels.

- :func:`basin_entropy`: the basin entropy ``S_b`` and the boundary basin entropy
  ``S_bb`` of Daza, Wagemakers, Georgeot, Guery-Odelin and Sanjuan, "Basin entropy: a
  new tool to analyze uncertainty in dynamical systems", Sci. Rep. 6, 31416 (2016). The
  grid is cut into non-overlapping boxes of ``box x box`` cells (rows and columns that do
  not fill a whole box are left out); in box ``i`` the fractions ``p_ij`` of its cells
  with outcome ``j`` give the Gibbs entropy ``S_i = -sum_j p_ij ln p_ij`` (nats).
  ``S_b`` is the mean of ``S_i`` over all boxes, ``S_bb`` the mean over the boxes that
  hold more than one outcome (the boundary boxes). A box cut by a smooth boundary holds
  two outcomes, and two outcomes give at most ``ln 2``; ``S_bb > ln 2`` needs boxes with
  three or more at every scale, so it is a sufficient (not a necessary) sign of a fractal
  boundary (Daza et al.'s log 2 criterion).
- :func:`uncertainty_exponent` and :func:`grid_uncertainty_exponent`: the final-state
  sensitivity of McDonald, Grebogi, Ott and Yorke, "Fractal basin boundaries", Physica D
  17, 125 (1985). A start is ``eps``-uncertain when a start ``eps`` away has another
  outcome; the uncertain fraction scales as ``f(eps) ~ eps^alpha``, and the box-counting
  dimension of the boundary is ``d = D - alpha`` in a ``D``-dimensional region of starts:
  ``alpha = 1`` for a smooth boundary, ``alpha < 1`` for a fractal one. ``alpha`` is the
  least-squares slope of ``ln f`` against ``ln eps``; its standard error is the larger of
  that of the regression residuals (which include a fractal's log-periodic oscillations
  of ``f``) and that of the counts' binomial noise alone.
"""

from __future__ import annotations

import math
from dataclasses import dataclass, field
from typing import Callable, Sequence

import numpy as np

__all__ = ["BasinEntropy", "basin_entropy", "UncertaintyExponent", "uncertainty_exponent",
           "grid_uncertainty_exponent"]


def _check_labels(labels: np.ndarray | Sequence[Sequence[int]]) -> np.ndarray:
    grid = np.asarray(labels)
    if grid.ndim != 2 or min(grid.shape) < 2:
        raise ValueError(f"labels must be a 2-D basin map of at least 2 x 2 cells, got shape {grid.shape}")
    if not np.issubdtype(grid.dtype, np.integer):
        raise ValueError(f"labels must be integers (one per outcome), got dtype {grid.dtype}")
    return grid


# --------------------------------------------------------------------------- basin entropy

@dataclass(frozen=True)
class BasinEntropy:
    """Basin entropy ``S_b`` and boundary basin entropy ``S_bb`` (nats) on boxes of ``box x box``
    cells (module docstring); ``fractal_boundary`` is Daza et al.'s sufficient sign
    ``S_bb > ln 2``."""

    basin_entropy: float
    boundary_basin_entropy: float
    box: int
    n_boxes: int
    n_boundary_boxes: int
    n_outcomes: int

    @property
    def fractal_boundary(self) -> bool:
        """``S_bb > ln 2``: a sufficient sign that the boundary is fractal."""
        return self.boundary_basin_entropy > math.log(2.0)

    def as_dict(self) -> dict:
        """Plain-number summary (JSON-serialisable)."""
        return {"basin_entropy": self.basin_entropy, "boundary_basin_entropy": self.boundary_basin_entropy,
                "box": self.box, "n_boxes": self.n_boxes, "n_boundary_boxes": self.n_boundary_boxes,
                "n_outcomes": self.n_outcomes, "fractal_boundary": self.fractal_boundary,
                "units": "nat"}


def basin_entropy(labels: np.ndarray | Sequence[Sequence[int]], box: int = 5) -> BasinEntropy:
    """``S_b`` and ``S_bb`` of a basin map (2-D integer labels) on boxes of ``box x box`` cells.

    ``box`` is an integer in [2, the grid's smaller side]; Daza et al. use 5. ``S_bb`` is
    NaN when no box holds two outcomes (a map of one basin).
    """
    grid = _check_labels(labels)
    if int(box) != box or not (2 <= box <= min(grid.shape)):
        raise ValueError(f"box must be an integer in [2, {min(grid.shape)}] cells (the grid is {grid.shape[0]} x "
                         f"{grid.shape[1]}), got {box!r}")
    n = int(box)
    rows, cols = grid.shape[0] // n, grid.shape[1] // n
    outcomes, index = np.unique(grid[: rows * n, : cols * n], return_inverse=True)
    cells = index.reshape(rows, n, cols, n).transpose(0, 2, 1, 3).reshape(rows * cols, n * n)
    counts = np.stack([(cells == j).sum(axis=1) for j in range(outcomes.size)], axis=1)
    p = counts / float(n * n)
    with np.errstate(divide="ignore", invalid="ignore"):
        entropy = -np.sum(np.where(p > 0, p * np.log(p), 0.0), axis=1)
    boundary = np.count_nonzero(counts, axis=1) > 1
    return BasinEntropy(
        basin_entropy=float(entropy.mean()),
        boundary_basin_entropy=float(entropy[boundary].mean()) if boundary.any() else math.nan,
        box=n, n_boxes=int(entropy.size), n_boundary_boxes=int(boundary.sum()), n_outcomes=int(outcomes.size),
    )


# --------------------------------------------------------------------------- uncertainty exponent

@dataclass(frozen=True)
class UncertaintyExponent:
    """Uncertainty exponent ``alpha`` of ``f(eps) ~ eps^alpha`` and the boundary dimension
    ``d = D - alpha`` (``D``: the dimension of the region of starts), with the regression's
    standard error (the same for both). ``eps`` in the starts' units (cells for a grid),
    ``fraction`` the uncertain fraction at each, out of ``n_starts``."""

    alpha: float
    standard_error: float
    dimension: float
    phase_space_dimension: int
    eps: np.ndarray = field(repr=False)
    fraction: np.ndarray = field(repr=False)
    n_starts: np.ndarray = field(repr=False)

    def as_dict(self) -> dict:
        """Plain-number summary (JSON-serialisable)."""
        return {"alpha": self.alpha, "standard_error": self.standard_error, "dimension": self.dimension,
                "phase_space_dimension": self.phase_space_dimension, "eps": self.eps.tolist(),
                "fraction": self.fraction.tolist(), "n_starts": self.n_starts.tolist()}


def _fit_uncertainty(eps: np.ndarray, uncertain: np.ndarray, starts: np.ndarray, dimension: int) -> UncertaintyExponent:
    """Least-squares slope of ``ln f`` against ``ln eps``, with the residuals' standard error."""
    if np.any(uncertain == 0):
        empty = eps[uncertain == 0].tolist()
        raise ValueError(f"no uncertain start at eps = {empty}: ln f is undefined there; use more starts or "
                         "larger eps")
    fraction = uncertain / starts
    x, y = np.log(eps), np.log(fraction)
    slope, intercept = np.polyfit(x, y, 1)
    residual = y - (intercept + slope * x)
    sxx = float(np.sum((x - x.mean()) ** 2))
    scatter = math.sqrt(float(np.sum(residual**2)) / (x.size - 2) / sxx)
    # Counting noise: var(ln f) = (1 - f) / (n f) for a binomial count of n starts; the
    # slope's error from it alone, by propagation through the least-squares weights.
    leverage = (x - x.mean()) / sxx
    counting = math.sqrt(float(np.sum(leverage**2 * (1.0 - fraction) / uncertain)))
    standard_error = max(scatter, counting)
    return UncertaintyExponent(alpha=float(slope), standard_error=standard_error,
                               dimension=float(dimension - slope), phase_space_dimension=int(dimension),
                               eps=eps, fraction=uncertain / starts, n_starts=starts)


def _check_eps(eps: Sequence[float], name: str) -> np.ndarray:
    values = np.asarray(eps, dtype=np.float64).ravel()
    if values.size < 3 or np.unique(values).size != values.size:
        raise ValueError(f"{name} must hold at least 3 distinct values (a slope and its error), got {values.tolist()}")
    if not (np.all(np.isfinite(values)) and np.all(values > 0)):
        raise ValueError(f"{name} must all be finite and > 0, got {values.tolist()}")
    return np.sort(values)


def uncertainty_exponent(
    outcome: Callable[[np.ndarray], np.ndarray],
    lower: Sequence[float],
    upper: Sequence[float],
    eps: Sequence[float],
    *,
    n_starts: int = 10_000,
    seed: int = 0,
) -> UncertaintyExponent:
    """Uncertainty exponent of the outcomes of starts drawn uniformly in a box.

    ``outcome`` maps an ``(N, D)`` array of starts to ``N`` integer labels (vectorised:
    it is called three times per ``eps``). ``lower``/``upper`` are the box's corners (D
    values each, lower < upper). The same ``n_starts`` starts (reproducible from ``seed``)
    serve every ``eps`` (> 0, at least 3 values, in the starts' units): a start ``x`` is
    uncertain when ``x + eps u`` or ``x - eps u`` has another outcome than ``x``, ``u`` a
    random unit vector per start (the direction does not bias a box-counting estimate).
    """
    lo, hi = np.asarray(lower, dtype=np.float64).ravel(), np.asarray(upper, dtype=np.float64).ravel()
    if lo.shape != hi.shape or lo.size < 1 or not np.all(np.isfinite(lo) & np.isfinite(hi) & (lo < hi)):
        raise ValueError(f"lower and upper must be finite corners of one box, lower < upper in each of the D "
                         f"coordinates; got {lo.tolist()} and {hi.tolist()}")
    values = _check_eps(eps, "eps")
    if int(n_starts) != n_starts or n_starts < 10:
        raise ValueError(f"n_starts must be an integer >= 10, got {n_starts!r}")
    rng = np.random.default_rng(seed)
    uncertain = np.array([_uncertain_count(outcome, lo, hi, e, int(n_starts), rng) for e in values])
    return _fit_uncertainty(values, uncertain, np.full(values.size, int(n_starts)), lo.size)


def _uncertain_count(outcome: Callable[[np.ndarray], np.ndarray], lo: np.ndarray, hi: np.ndarray, eps: float,
                     n_starts: int, rng: np.random.Generator) -> int:
    """How many of ``n_starts`` fresh uniform starts are ``eps``-uncertain. Fresh starts at each
    ``eps`` keep the fractions independent, so the regression residuals measure their noise."""
    starts = lo + (hi - lo) * rng.random((n_starts, lo.size))
    direction = rng.standard_normal(starts.shape)
    direction /= np.linalg.norm(direction, axis=1, keepdims=True)
    centre = np.asarray(outcome(starts))
    return int(np.count_nonzero((np.asarray(outcome(starts + eps * direction)) != centre)
                                | (np.asarray(outcome(starts - eps * direction)) != centre)))


def grid_uncertainty_exponent(labels: np.ndarray | Sequence[Sequence[int]],
                              offsets: Sequence[int] = (1, 2, 4, 8, 16)) -> UncertaintyExponent:
    """Uncertainty exponent of a basin map (2-D integer labels on a regular grid).

    For each offset ``k`` (whole cells, >= 1, smaller than half the grid's smaller side)
    a cell is uncertain when any of the four cells ``k`` away along the rows and columns
    has another label. The starts are the same cells at every offset: those at least the
    largest offset from the grid's edges (so the region of starts does not change with
    ``eps``, which would tilt the slope). ``eps`` is in
    cells (the exponent is the same in any units scaled alike on both axes), ``D = 2``.
    The grid's resolution bounds what it can show: below a few cells a fractal's finer
    structure is unresolved.
    """
    grid = _check_labels(labels)
    largest = (min(grid.shape) - 1) // 2
    values = _check_eps(offsets, "offsets")
    if not (np.all(values == np.round(values)) and values.max() <= largest):
        raise ValueError(f"offsets must be whole numbers of cells in [1, {largest}] for a {grid.shape[0]} x "
                         f"{grid.shape[1]} grid, got {values.tolist()}")
    m = int(values.max())  # the starts: the cells at least the largest offset from the edges
    rows, cols = grid.shape[0] - 2 * m, grid.shape[1] - 2 * m
    centre = grid[m:m + rows, m:m + cols]
    uncertain = []
    for k in values.astype(int):
        differs = np.zeros(centre.shape, dtype=bool)
        for di, dj in ((k, 0), (-k, 0), (0, k), (0, -k)):
            differs |= grid[m + di:m + di + rows, m + dj:m + dj + cols] != centre
        uncertain.append(np.count_nonzero(differs))
    return _fit_uncertainty(values, np.array(uncertain), np.full(values.size, centre.size), 2)
