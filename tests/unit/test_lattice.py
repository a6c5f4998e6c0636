"""Lattice geometry: Katz & Plotkin ring arrangement, camber lines, input checks."""

import numpy as np
import pytest
from hypothesis import given, settings
from hypothesis import strategies as st

from solver.lattice import RectangularWing, camber_line, spacing


@given(nc=st.integers(1, 12), half=st.integers(1, 10), chord=st.floats(0.05, 5), span=st.floats(0.1, 20),
       kind=st.sampled_from(["uniform", "cosine"]))
@settings(max_examples=40, deadline=None)
def test_areas_sum_to_planform_and_rings_are_quarter_shifted(nc, half, chord, span, kind):
    wing = RectangularWing(chord, span, nc, 2 * half, spacing=kind)
    # A flat plate's panels tile the stored half exactly.
    assert wing.areas.sum() == pytest.approx(chord * span / 2, rel=1e-12)
    dx = np.diff(wing.panel_nodes[:, 0, 0])
    ring_front = wing.ring_nodes[:-1, 0, 0]
    np.testing.assert_allclose(ring_front, wing.panel_nodes[:-1, 0, 0] + 0.25 * dx, rtol=0, atol=1e-12 * chord)
    # The control point is the ring centroid: 3/4 of the panel for uniform spacing.
    if kind == "uniform":
        np.testing.assert_allclose(wing.control_points[:, 0, 0], wing.panel_nodes[:-1, 0, 0] + 0.75 * dx,
                                   atol=1e-12 * chord)
    assert np.all(wing.normals[..., 2] > 0)


def test_full_span_counts_and_symmetric_half():
    full = RectangularWing(1.0, 4.0, 4, 13, symmetric=False)
    assert full.n_panels == 52 and full.control_points.shape == (4, 13, 3)
    half = RectangularWing(1.0, 4.0, 4, 12)
    assert half.n_half == 6 and half.ring_nodes[0, 0, 1] == 0.0


def test_cosine_spacing_clusters_at_both_ends():
    edges = spacing(8, "cosine")
    assert edges[0] == 0 and edges[-1] == 1
    widths = np.diff(edges)
    assert widths[0] < widths[3] and widths[-1] < widths[4]


def test_naca_mean_lines():
    x = np.linspace(0, 1, 20001)
    # NACA 2412: 2 % camber at 40 % chord (definition of the digits).
    z = camber_line("NACA2412", x)
    assert z.max() == pytest.approx(0.02, abs=1e-9) and x[z.argmax()] == pytest.approx(0.4, abs=1e-3)
    # NACA 23012: design CL 0.3, maximum camber at 15 % chord. Abbott & von Doenhoff give
    # a maximum ordinate of 1.83-1.84 % of the chord for the 230 mean line.
    z = camber_line("NACA23012", x)
    assert x[z.argmax()] == pytest.approx(0.15, abs=0.01)
    assert 0.0180 < z.max() < 0.0186
    assert z[0] == 0 and abs(z[-1]) < 1e-12
    # Continuity of the 5-digit line's two pieces at their junction m = 0.2025.
    left, right = camber_line("NACA23012", np.array([0.2025 - 1e-12, 0.2025 + 1e-12]))
    assert abs(left - right) < 1e-9
    np.testing.assert_array_equal(camber_line("NACA0012", x), 0.0)
    assert RectangularWing(0.27, 0.46, 4, 8, camber="NACA23012").control_points[..., 2].max() > 0


@pytest.mark.parametrize("kwargs, word", [
    (dict(chord=0.0), "chord"), (dict(chord=-1.0), "chord"), (dict(span=float("nan")), "span"),
    (dict(n_chord=0), "n_chord"), (dict(n_span=3), "n_span"), (dict(n_span=2.5), "n_span"),
    (dict(camber="NACA99"), "camber"), (dict(camber="NACA23112"), "camber"), (dict(spacing="log"), "spacing"),
])
def test_bad_input_names_the_argument(kwargs, word):
    args = dict(chord=1.0, span=4.0, n_chord=4, n_span=8)
    args.update(kwargs)
    with pytest.raises(ValueError, match=word):
        RectangularWing(**args)
