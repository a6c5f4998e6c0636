"""solver.symmetry: the mirror image of a run is the run from the mirrored start."""

from __future__ import annotations

import json
import re

import numpy as np
import pytest

from solver import Parameters, simulate
from solver.symmetry import ODD_VARIABLES, asymmetry, mirrored_run

START = [0.0, 0.0, 0.01, 0.0]


@pytest.mark.parametrize("aero, t_end", [("strip", 4.0), ("uvlm", 0.15)])
def test_the_mirror_image_is_the_run_from_the_mirrored_start_bit_for_bit(aero, t_end):
    """Every operation of both models is odd in the state (products, sums, the cubic spring,
    sin and the lattice's z coordinates change sign, cos does not), and IEEE arithmetic is
    exact under a sign change: so the simulated lower run equals the image bit for bit, no
    tolerance. 22 m/s is past the strip model's Hopf (a growing, nonlinear motion); the UVLM
    run covers the start-up and the first wake rows."""
    params = Parameters()
    upper = simulate(params, U=22.0, t_end=t_end, initial_state=START, aero=aero)
    lower = simulate(params, U=22.0, t_end=t_end, initial_state=[-x for x in START], aero=aero)
    image = mirrored_run(upper, source="upper.nc")
    assert float(np.max(np.abs(upper.alpha.values))) > 0.009  # not a trivial zero motion
    for name in ODD_VARIABLES:
        np.testing.assert_array_equal(image[name].values, lower[name].values, err_msg=name)
        assert image[name].attrs == upper[name].attrs
    np.testing.assert_array_equal(image.corrector_iterations.values, upper.corrector_iterations.values)
    assert json.loads(image.attrs["parameters"])["initial_state"] == json.loads(lower.attrs["parameters"])["initial_state"]
    assert image.attrs["initial_state.alpha"] == -0.01 and image.attrs["mirrored_from"] == "upper.nc"
    assert upper.attrs["initial_state.alpha"] == 0.01  # the source is not changed


@pytest.mark.parametrize("changes, aero, gust, reason", [
    (["k_alpha1=3.0"], "strip", 0.0, r"odd-index coefficients \(k_alpha1 != 0\)"),
    (["k_h3=1e5"], "uvlm", 0.0, r"\(k_h3 != 0\)"),
    (["lattice.camber=NACA23012"], "uvlm", 0.0, "cambered lattice"),
    ([], "strip", 0.05, "a gust"),
])
def test_an_asymmetric_model_is_named(changes, aero, gust, reason):
    assert asymmetry(Parameters(), aero) is None  # the paper's model is symmetric
    found = asymmetry(Parameters().updated(changes), aero, gust)
    assert found is not None and re.search(reason, found), found


def test_a_run_of_an_asymmetric_model_is_refused():
    run = simulate(Parameters().updated(["k_alpha1=3.0"]), U=15.0, t_end=0.05, initial_state=START, aero="strip")
    with pytest.raises(ValueError, match=r"cannot be mirrored: the stiffness has odd-index coefficients \(k_alpha1"):
        mirrored_run(run)


def test_a_variable_of_unknown_parity_is_refused():
    run = simulate(Parameters(), U=15.0, t_end=0.05, initial_state=START, aero="strip")
    run["new_thing"] = run.h * 2
    with pytest.raises(ValueError, match=r"unknown mirror parity: \['new_thing'\]"):
        mirrored_run(run)


@pytest.mark.parametrize("aero", ["uvlm", "strip"])
def test_the_mirror_signs_commute_with_a_step_bit_for_bit(aero):
    """mirror_signs is the mirror on the whole solver state (the Hamming history, the
    circulations, the wake nodes' z; not their x, y or the clock): stepping the mirrored state
    gives the mirrored step bit for bit, by the same exactness of IEEE arithmetic under a sign
    change as the runs above. This is what continuing a symmetric orbit on R Phi_{T/2} needs."""
    from analysis.wing.orbits import strip_wing_system, wing_system
    from solver.symmetry import mirror_signs

    dynamics, state = (wing_system if aero == "uvlm" else strip_wing_system)({"U": 22.0, "initial_state.alpha": 0.05})
    state = dynamics.advance(state, 30 * dynamics.dt)
    signs = mirror_signs(state)
    if aero == "uvlm":  # the wake is there, and its x, y keep their sign
        assert np.sum(signs > 0) > state.vector().size // 3
    image = state.with_vector(signs * state.vector())
    # the corrector's past truncation errors are not in vector() (they only start its iteration)
    image.history.te_past = -state.history.te_past
    mirrored = dynamics.advance(image, 10 * dynamics.dt)
    direct = dynamics.advance(state, 10 * dynamics.dt)
    assert float(np.max(np.abs(direct.structural))) > 1e-3  # a moving wing, not rest
    np.testing.assert_array_equal(mirrored.vector(), mirror_signs(direct) * direct.vector())


def test_a_state_block_of_unknown_sign_is_refused():
    from types import SimpleNamespace

    from solver.symmetry import mirror_signs

    state = SimpleNamespace(vector=lambda: np.zeros(3),
                            vector_layout=lambda: [("history.y", slice(0, 2), (2,)), ("aero/flap", slice(2, 3), ())])
    with pytest.raises(ValueError, match="'aero/flap'"):
        mirror_signs(state)
