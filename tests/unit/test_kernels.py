"""Biot-Savart kernel against closed-form results."""

import math

import numba
import numpy as np
import pytest

from solver.kernels import induced_velocity, lattice_segments, lattice_velocity, ring_influence, ring_normal_influence


def test_finite_segment_matches_closed_form():
    # v = G/(4 pi d) (cos t1 - cos t2) perpendicular to the segment and the radius.
    rng = np.random.default_rng(0)
    a, b = np.array([[0.0, -1.0, 0.0]]), np.array([[0.0, 2.0, 0.0]])
    pts = rng.uniform(-3, 3, (50, 3))
    pts[:, 0] += 0.5 * np.sign(pts[:, 0])  # keep a distance from the line
    v = induced_velocity(pts, a, b, np.array([2.0]), 1e-9, False)
    for p, vel in zip(pts, v):
        d = math.hypot(p[0], p[2])
        cos1 = (p[1] + 1.0) / np.linalg.norm(p - a[0])
        cos2 = (p[1] - 2.0) / np.linalg.norm(p - b[0])
        expected = 2.0 / (4 * math.pi * d) * (cos1 - cos2)
        direction = np.cross([0, 1, 0], [p[0], 0, p[2]]) / d
        np.testing.assert_allclose(vel, expected * direction, rtol=1e-12, atol=1e-15)


def test_core_is_fourth_order_and_regular():
    a, b = np.array([[0.0, -50.0, 0.0]]), np.array([[0.0, 50.0, 0.0]])
    rc = 0.01
    for d in (0.1, 0.2):  # Vatistas n=2: factor d^2/sqrt(d^4 + rc^4) = 1 - (rc/d)^4/2 + ...
        v = induced_velocity(np.array([[d, 0, 0]]), a, b, np.ones(1), rc, False)
        exact = induced_velocity(np.array([[d, 0, 0]]), a, b, np.ones(1), 1e-12, False)[0, 2]
        assert v[0, 2] / exact == pytest.approx(1 - 0.5 * (rc / d) ** 4, rel=1e-6)
    # On the line and at the end points: exactly zero, never NaN.
    on = induced_velocity(np.array([[0, 0.3, 0], [0, -50, 0], [0, 60, 0]]), a, b, np.ones(1), rc, False)
    assert np.all(on == 0.0)


def test_square_ring_centre():
    # Unit-circulation square ring of side s: |v| = 2 sqrt(2) / (pi s) at its centre.
    s = 0.7
    nodes = np.array([[[0, 0, 0], [0, s, 0]], [[s, 0, 0], [s, s, 0]]], dtype=float)
    a, b, g = lattice_segments(nodes, np.ones((1, 1)), symmetric=False)
    v = induced_velocity(np.array([[s / 2, s / 2, 0]]), a, b, g, 1e-9, False)
    assert np.linalg.norm(v) == pytest.approx(2 * math.sqrt(2) / (math.pi * s), rel=1e-12)
    assert v[0, 2] < 0  # ring order i->j->i+1: positive G washes down inside (lift-like)


def test_mirror_equals_explicit_image():
    rng = np.random.default_rng(1)
    a = rng.uniform(0.1, 1, (7, 3))
    b = rng.uniform(0.1, 1, (7, 3))
    g = rng.normal(size=7)
    pts = rng.uniform(-1, 1, (9, 3))
    flip = np.array([1.0, -1.0, 1.0])
    explicit = induced_velocity(pts, np.vstack([a, a * flip]), np.vstack([b, b * flip]), np.r_[g, -g], 1e-3, False)
    np.testing.assert_allclose(induced_velocity(pts, a, b, g, 1e-3, True), explicit, rtol=1e-13, atol=1e-15)


def test_serial_and_parallel_paths_are_bit_identical():
    from solver import kernels

    rng = np.random.default_rng(4)
    pts = rng.normal(size=(50, 3))
    a, b, g = rng.normal(size=(30, 3)), rng.normal(size=(30, 3)), rng.normal(size=30)
    serial = induced_velocity(pts, a, b, g, 0.01, True)  # 1500 pairs: below the threshold
    old = kernels.PARALLEL_THRESHOLD
    try:
        kernels.PARALLEL_THRESHOLD = 0
        parallel = induced_velocity(pts, a, b, g, 0.01, True)
    finally:
        kernels.PARALLEL_THRESHOLD = old
    assert np.array_equal(serial, parallel)


def test_bit_identical_for_any_thread_count():
    rng = np.random.default_rng(2)
    pts = rng.normal(size=(301, 3))
    a, b, g = rng.normal(size=(500, 3)), rng.normal(size=(500, 3)), rng.normal(size=500)
    threads = numba.get_num_threads()
    try:
        numba.set_num_threads(1)
        one = induced_velocity(pts, a, b, g, 0.01, True)
        numba.set_num_threads(threads)
        many = induced_velocity(pts, a, b, g, 0.01, True)
    finally:
        numba.set_num_threads(threads)
    assert np.array_equal(one, many)


def test_merged_segments_equal_four_legs_per_ring():
    rng = np.random.default_rng(3)
    nodes = rng.normal(scale=0.05, size=(4, 5, 3)) + np.stack([*np.meshgrid(np.arange(4.0), np.arange(5.0),
                                                                           indexing="ij"), np.zeros((4, 5))], -1)
    gamma = rng.normal(size=(3, 4))
    pts = rng.uniform(-1, 5, (20, 3))
    a, b, g = lattice_segments(nodes, gamma, symmetric=False)
    merged = induced_velocity(pts, a, b, g, 1e-6, False)
    legs = []
    for i in range(3):
        for j in range(4):
            c = [nodes[i, j], nodes[i, j + 1], nodes[i + 1, j + 1], nodes[i + 1, j]]
            legs += [(c[k], c[(k + 1) % 4], gamma[i, j]) for k in range(4)]
    la, lb, lg = (np.array([x[n] for x in legs]) for n in range(3))
    np.testing.assert_allclose(merged, induced_velocity(pts, la, lb, lg, 1e-6, False), rtol=1e-10, atol=1e-13)


def test_influence_matrix_columns_are_ring_velocities():
    nodes = np.stack([*np.meshgrid(np.arange(3.0), np.arange(3.0), indexing="ij"), np.zeros((3, 3))], -1)
    cps = np.array([[0.6, 0.5, 0.1], [1.5, 1.4, -0.2]])
    normals = np.array([[0, 0, 1.0], [0, 0.6, 0.8]])
    matrix = ring_influence(cps, normals, nodes, 1e-6, symmetric=False)
    unit = np.zeros((2, 2))
    unit[1, 0] = 1
    v = induced_velocity(cps, *lattice_segments(nodes, unit, False), 1e-6, False)
    np.testing.assert_allclose(matrix[:, 2], np.sum(v * normals, axis=1), rtol=1e-12)


def test_core_radius_must_be_positive():
    with pytest.raises(ValueError, match="core_radius"):
        induced_velocity(np.zeros((1, 3)), np.zeros((1, 3)), np.ones((1, 3)), np.ones(1), 0.0, False)


@pytest.mark.parametrize("symmetric", [True, False])
def test_lattice_kernel_equals_the_generic_kernel_on_merged_segments(symmetric):
    # Same law, per-node work shared: equal to round-off (the sum's order differs).
    rng = np.random.default_rng(5)
    rows, cols = 30, 7
    grid = np.stack([*np.meshgrid(np.arange(rows + 1) * 0.07, np.arange(cols + 1) * 0.1, indexing="ij"),
                     np.zeros((rows + 1, cols + 1))], -1)
    nodes = grid + rng.normal(scale=0.01, size=grid.shape)
    nodes[:, 0, 1] = 0.0  # on the mirror plane
    gamma = rng.normal(size=(rows, cols))
    points = np.concatenate([rng.uniform(0, 2, size=(40, 3)), nodes[:3].reshape(-1, 3)])  # incl. nodes themselves
    generic = induced_velocity(points, *lattice_segments(nodes, gamma, symmetric), 0.003, symmetric)
    lattice = lattice_velocity(points, nodes, gamma, 0.003, symmetric)
    np.testing.assert_allclose(lattice, generic, rtol=0, atol=1e-13 * np.max(np.abs(generic)))


@pytest.mark.parametrize("symmetric", [True, False])
def test_ring_by_ring_influence_equals_the_merged_edge_matrix(symmetric):
    """ring_normal_influence (each ring's four legs, one compiled call) against
    ring_influence (merged edges): the same law summed in another order, so equal to
    round-off, 1e-14 of the largest entry (a few ulps per leg, four legs and an image)."""
    rng = np.random.default_rng(3)
    nodes = np.zeros((2, 8, 3))
    nodes[:, :, 1] = np.linspace(0.0, 0.65, 8)
    nodes[1, :, 0] = 0.04 + 0.01 * rng.random(8)  # a newest-row-like strip behind x = 0
    nodes[1, :, 2] = 0.005 * rng.standard_normal(8)
    points = np.column_stack([-0.27 * rng.random(20), 0.65 * rng.random(20), 0.01 * rng.standard_normal(20)])
    normals = np.tile([0.0, 0.0, 1.0], (20, 1))
    merged = ring_influence(points, normals, nodes, 0.003, symmetric)
    by_ring = ring_normal_influence(points, normals, nodes, 0.003, symmetric)
    assert by_ring.shape == merged.shape == (20, 7)
    np.testing.assert_allclose(by_ring, merged, rtol=0, atol=1e-14 * np.abs(merged).max())
