"""Basin entropy and the uncertainty exponent (analysis.response.basin_geometry) on boundaries
whose geometry is known in closed form: a circle and three sectors (smooth, dimension 1),
the middle-thirds Cantor set (dimension ln 2 / ln 3), the Julia set of Newton's method
for z^3 = 1 (fractal, Wada)."""

from __future__ import annotations

import math

import numpy as np
import pytest

from analysis.dynamics.models import TentMap
from analysis.response.basin_geometry import basin_entropy, grid_uncertainty_exponent, uncertainty_exponent
from analysis.response.lifetimes import map_escape_times

CUBE_ROOTS = np.exp(2j * np.pi * np.arange(3) / 3)


def _grid(n: int, half_width: float) -> tuple[np.ndarray, np.ndarray]:
    y, x = np.mgrid[-half_width:half_width:n * 1j, -half_width:half_width:n * 1j]
    return x, y


def _newton_roots(z: np.ndarray, iterations: int = 40) -> np.ndarray:
    """The cube root of unity that Newton's method reaches from each z (-1: none within 1e-6)."""
    with np.errstate(all="ignore"):  # z = 0 and its preimages divide by zero: they reach no root
        for _ in range(iterations):
            z = z - (z**3 - 1.0) / (3.0 * z**2)
        distance = np.abs(z[..., None] - CUBE_ROOTS)
    return np.where(distance.min(axis=-1) < 1e-6, distance.argmin(axis=-1), -1)


def test_a_smooth_boundary_has_alpha_one_and_boundary_entropy_below_ln2():
    """A disc (two basins) and a disc cut into three 120-degree sectors inside a fourth basin:
    smooth boundaries, so f(eps) ~ eps (alpha = 1, d = 1), and a box holds three outcomes
    only at the sectors' centre, so S_bb stays below ln 2 (Daza et al., Sci. Rep. 6, 31416,
    2016: two outcomes give at most ln 2)."""
    x, y = _grid(400, 1.0)
    disc = (x**2 + y**2 < 0.6**2).astype(int)
    sector = np.floor((np.arctan2(y, x) + math.pi) / (2 * math.pi / 3)).astype(int) % 3
    sectors = np.where(x**2 + y**2 < 0.8**2, sector, 3)
    for labels in (disc, sectors):
        entropy = basin_entropy(labels, box=5)
        assert entropy.boundary_basin_entropy < math.log(2.0) and not entropy.fractal_boundary
        assert 0 < entropy.basin_entropy < entropy.boundary_basin_entropy
        fit = grid_uncertainty_exponent(labels, offsets=(1, 2, 4, 8, 16))
        assert fit.standard_error < 0.02
        assert fit.alpha == pytest.approx(1.0, abs=3 * fit.standard_error)
        assert fit.dimension == pytest.approx(1.0, abs=3 * fit.standard_error)


def test_the_uncertainty_exponent_of_a_cantor_boundary():
    """The open tent map x -> 3 min(x, 1 - x) (analysis.dynamics.models.TentMap) keeps the
    middle-thirds Cantor set; the parity of the escape iteration has that set as its basin
    boundary, of dimension ln 2 / ln 3, so alpha = 1 - ln 2 / ln 3 = 0.3691 (McDonald,
    Grebogi, Ott, Yorke, Physica D 17, 125, 1985: alpha = D - d). eps = 3^-k removes the
    log-periodic oscillation of f; 50000 starts per eps give >= 900 uncertain ones at the
    smallest, a counting error of ~3e-3 in alpha."""
    tent = TentMap(3.0)

    def parity(starts: np.ndarray) -> np.ndarray:
        times, _ = map_escape_times(tent.iterate, starts[:, 0], tent.escaped, 60)
        return times % 2

    fit = uncertainty_exponent(parity, [0.0], [1.0], 3.0 ** -np.arange(4, 12), n_starts=50_000, seed=0)
    assert fit.standard_error < 0.01
    assert fit.alpha == pytest.approx(1.0 - math.log(2.0) / math.log(3.0), abs=3 * fit.standard_error)
    assert fit.dimension == pytest.approx(math.log(2.0) / math.log(3.0), abs=3 * fit.standard_error)


def test_newtons_basins_for_the_cube_roots_of_unity_are_fractal():
    """Newton's method for z^3 = 1: every boundary point borders all three basins (the Wada
    property of the Julia set), so fine boxes on the boundary hold three outcomes and
    S_bb > ln 2 (Daza et al. 2016's sufficient sign); the boundary dimension lies strictly
    between 1 and 2."""
    x, y = _grid(800, 2.0)
    labels = _newton_roots(x + 1j * y)
    entropy = basin_entropy(labels, box=5)
    assert entropy.fractal_boundary and entropy.boundary_basin_entropy > math.log(2.0)
    fit = grid_uncertainty_exponent(labels, offsets=(1, 2, 4, 8, 16))
    assert 1.0 + 3 * fit.standard_error < fit.dimension < 2.0 - 3 * fit.standard_error


def test_bad_basin_input_is_refused_naming_the_argument():
    labels = np.zeros((10, 12), dtype=int)
    cases = [
        (lambda: basin_entropy(np.zeros((1, 1), dtype=int)), r"labels must be a 2-D basin map of at least 2 x 2"),
        (lambda: basin_entropy(np.zeros(5, dtype=int)), r"labels must be a 2-D basin map"),
        (lambda: basin_entropy(labels.astype(float)), "labels must be integers"),
        (lambda: basin_entropy(labels, box=11), r"box must be an integer in \[2, 10\]"),
        (lambda: basin_entropy(labels, box=1), r"box must be an integer in \[2, 10\]"),
        (lambda: grid_uncertainty_exponent(labels, offsets=(1, 2, 5)), r"offsets must be whole numbers .* \[1, 4\]"),
        (lambda: grid_uncertainty_exponent(labels, offsets=(0, 1, 2)), "offsets must all be finite and > 0"),
        (lambda: uncertainty_exponent(lambda p: p[:, 0] > 0, [0.0], [1.0], [1e-3, -1e-4, 1e-5]),
         "eps must all be finite and > 0"),
        (lambda: uncertainty_exponent(lambda p: p[:, 0] > 0, [0.0], [1.0], [1e-3, 1e-4]), "eps must hold at least 3"),
        (lambda: uncertainty_exponent(lambda p: p[:, 0] > 0, [1.0], [0.0], [1e-3, 1e-4, 1e-5]), "lower < upper"),
    ]
    for call, message in cases:
        with pytest.raises(ValueError, match=message):
            call()
    # One basin: no start is uncertain, ln f is undefined, and the error says what to change.
    with pytest.raises(ValueError, match="no uncertain start"):
        grid_uncertainty_exponent(labels, offsets=(1, 2, 3))
