"""The lumped far field of the frozen wake rows (solver.wake.far_field, wake.lump_ratio)."""

import math

import numpy as np
import pytest

from solver.kernels import lattice_segments
from solver.parameters import WakeSettings
from solver.uvlm import RectangularWing, UnsteadyVLM, prescribed
from solver.wake import far_field


def pitching(t):
    """5 deg +- 2 deg at 5 Hz (the benchmark case of test_uvlm.py), radians."""
    w = 2 * math.pi * 5
    return 0.0, 0.0, math.radians(5) + math.radians(2) * math.sin(w * t), math.radians(2) * w * math.cos(w * t)


C, U, F = 0.27, 24.0, 2.2
OMEGA = 2 * math.pi * F


def lco_like(t):
    """The wake convergence study's LCO-like pitch-plunge (docs/studies/wake-convergence.md)."""
    return (0.01 + 0.01 * math.sin(OMEGA * t - 1.0), 0.01 * OMEGA * math.cos(OMEGA * t - 1.0),
            0.05 + 0.10 * math.sin(OMEGA * t), 0.10 * OMEGA * math.cos(OMEGA * t))


def random_lattice(rows=40, n_y=5, seed=0):
    rng = np.random.default_rng(seed)
    nodes = np.cumsum(rng.uniform(0.5, 1.5, size=(rows + 1, n_y, 3)), axis=0)
    return nodes, rng.normal(size=(rows, n_y - 1))


def test_exact_value_returns_the_lattice_itself_and_groups_sum_their_lines():
    nodes, gamma = random_lattice()
    same_nodes, same_gamma = far_field(nodes, gamma, 0, 6, 0.0)
    assert same_nodes is nodes and same_gamma is gamma
    coarse_nodes, coarse_gamma = far_field(nodes, gamma, 0, 6, 0.5)
    assert coarse_nodes.shape[0] == coarse_gamma.shape[0] + 1 < nodes.shape[0]
    # Lines up to the last free one, the single-line groups behind it and the last line
    # are unchanged (first group of two starts 4 lines behind line 6: floor(0.5 * 4) = 2).
    assert np.array_equal(coarse_nodes[:10], nodes[:10]) and np.array_equal(coarse_gamma[:10], gamma[:10])
    assert np.array_equal(coarse_nodes[-1], nodes[-1]) and np.array_equal(coarse_gamma[-1], gamma[-1])
    # Each lumped line sits at the mean of its group's lines and carries the sum of their
    # spanwise strengths; the total spanwise circulation per strip is kept.
    exact_span = lattice_segments(nodes, gamma, False)[2][: nodes.shape[0] * 4].reshape(-1, 4)
    coarse_span = lattice_segments(coarse_nodes, coarse_gamma, False)[2][: coarse_nodes.shape[0] * 4].reshape(-1, 4)
    np.testing.assert_allclose(coarse_span.sum(axis=0), exact_span.sum(axis=0), rtol=0, atol=1e-12)
    assert np.array_equal(coarse_nodes[10], nodes[10:12].mean(axis=0))
    np.testing.assert_allclose(coarse_span[10], exact_span[10:12].sum(axis=0), rtol=0, atol=1e-12)


def test_a_block_inside_the_wake_sees_both_sides_lumped():
    nodes, gamma = random_lattice(rows=60)
    coarse_nodes, coarse_gamma = far_field(nodes, gamma, 24, 39, 0.5)
    # Kept: line 0, the block 24..39 with three single lines on each side (floor(0.5 d) = 1
    # for d < 4), and the last line; ahead, the group nearest the block is lines 19-20.
    kept = [i for i in range(61) if any(np.array_equal(row, nodes[i]) for row in coarse_nodes)]
    assert set(range(21, 43)) | {0, 60} <= set(kept) and 19 not in kept and 20 not in kept
    assert any(np.array_equal(row, nodes[19:21].mean(axis=0)) for row in coarse_nodes)
    n_y = nodes.shape[1]
    exact_span = lattice_segments(nodes, gamma, False)[2][: nodes.shape[0] * (n_y - 1)].reshape(-1, n_y - 1)
    coarse_span = lattice_segments(coarse_nodes, coarse_gamma, False)[2][
        : coarse_nodes.shape[0] * (n_y - 1)].reshape(-1, n_y - 1)
    np.testing.assert_allclose(np.cumsum(coarse_span, axis=0)[-1], np.cumsum(exact_span, axis=0)[-1], atol=1e-12)


def test_lump_ratio_is_validated_with_its_key_and_range():
    for bad in (-0.1, 1.0, float("nan")):
        with pytest.raises(ValueError, match=r"wake.lump_ratio.*\[0, 1\)"):
            WakeSettings(lump_ratio=bad)


def test_exact_far_field_equals_the_ungrouped_wake_bit_for_bit(monkeypatch):
    """lump_ratio = 0 is the exact far field: the same arithmetic on the same arrays as the
    wake lattice used as it is (no grouping), compared bit for bit, and against that code
    path's recorded numbers (computed on this project's machine; to 1e-13 only, since LAPACK
    and numba may round differently elsewhere)."""
    wing = RectangularWing(0.27, 1.3, 4, 12)
    kwargs = dict(free_rows=3, max_rows=20, lump_ratio=0.0)  # frozen rows from step 5 on
    new = prescribed(wing, pitching, 20.0, 0.27 / 80, 60 * 0.27 / 80, **kwargs)
    monkeypatch.setattr(UnsteadyVLM, "_inducing_rows", lambda self, nodes, gamma, block: (nodes[1:], gamma))
    old = prescribed(wing, pitching, 20.0, 0.27 / 80, 60 * 0.27 / 80, **kwargs)
    for name in ("CL", "CDi", "CM", "CN"):
        assert np.array_equal(new[name].values, old[name].values), name
    for n, cl, cm in ((20, 0.44070808925814353, 0.010712410954203463), (40, 0.21628613689964, 0.0073706887482238494),
                      (60, 0.3982097871492501, -0.005569007459032666)):
        assert float(new.CL[n]) == pytest.approx(cl, rel=1e-13)
        assert float(new.CM[n]) == pytest.approx(cm, rel=1e-13)


@pytest.mark.parametrize("free_rows, max_rows", [(3, 60), (None, None)])  # frozen rows; a free wake in blocks
def test_lumped_runs_are_bit_identical(free_rows, max_rows):
    wing = RectangularWing(0.27, 1.3, 4, 12)
    a, b = (prescribed(wing, pitching, 20.0, 0.27 / 80, 80 * 0.27 / 80, free_rows=free_rows, max_rows=max_rows,
                       lump_ratio=0.5) for _ in range(2))
    for name in ("CL", "CDi", "CM"):
        assert np.array_equal(a[name].values, b[name].values)


def test_lumping_error_is_second_order_and_below_its_bound():
    """The error bound. A group of width w = r d at distance >= d from the point replaces
    the mean of a smooth field f over the group by its value at the centroid: the error is
    f'' w^2 / 24 (the first-order term vanishes at the centroid). For a far-wake line,
    f ~ 1/x^2 beyond a span (f''/f = 6/x^2) and ~ 1/x within it (2/x^2), so each group's
    contribution changes by at most r^2/4 of itself; the loads change by at most r^2/4 of
    what the frozen rows contribute to them. That contribution is bounded here by how much
    the loads change when the frozen rows are dropped altogether (max_rows = free rows + 1).
    On the LCO-like case at dt = c/(4U), 5 free of 40 rows kept, the frozen rows are 7.8 %
    of CL; the measured errors, 0.0036 % at r = 0.25 and 0.015 % at 0.5, are about 30x
    below the bound, and halving r divides them by 4.2 (second order: 4)."""
    wing = RectangularWing(C, 1.3, 4, 12)
    dt = C / (4 * U)

    def cl(max_rows, ratio):
        return prescribed(wing, lco_like, U, dt, 0.7, pivot=0.35 * C, free_rows=5, max_rows=max_rows,
                          lump_ratio=ratio).CL.values[-100:]

    exact = cl(40, 0.0)
    scale = np.max(np.abs(exact))
    frozen_share = np.max(np.abs(cl(6, 0.0) - exact)) / scale
    errors = {r: np.max(np.abs(cl(40, r) - exact)) / scale for r in (0.25, 0.5)}
    assert frozen_share > 0.01  # the frozen rows matter here, so the bound is not trivial
    for r, err in errors.items():
        assert 0 < err <= r * r / 4 * frozen_share, (r, err)
    assert 2.5 < errors[0.5] / errors[0.25] < 6.5  # 4 for a second-order error; floor() blurs it
