"""The wing's mirror symmetry ``(h, alpha) -> (-h, -alpha)`` and the mirror image of a run.

The equations of motion (docs/model.md, equations of motion, :mod:`solver.structure`) are odd in the state when

- the stiffness polynomials have no odd-index coefficients (``k_h1 = k_h3 = 0``,
  ``k_alpha1 = k_alpha3 = 0``): the spring forces ``k(x) x`` are then odd in ``x`` (the
  paper's springs, ``k_h0`` and ``k_alpha0 + k_alpha2 alpha^2``, are);
- the aerodynamic loads are odd in the wing's motion: the strip model is linear, and the
  UVLM of a flat plate (``lattice.camber: flat``) in a uniform stream is the mirror image of
  itself about the plane ``z = 0``, wake included;
- there is no gust (a vertical gust has a sign).

Then the run from ``-x0`` is the run from ``x0`` with ``h, h_dot, alpha, alpha_dot`` and the
loads negated. :func:`mirrored_run` makes that image of a run file, which costs nothing
against the run itself; the workflow uses it for the lower branch of the bifurcation sweep
(``sweeps.bifurcation.mirror_lower_branch``). The image is exact arithmetic on the stored
values (a sign change), so it equals a simulated lower-branch run to the round-off of the
simulation itself (tests/integration/test_simulate_cli.py compares the two).
"""

from __future__ import annotations

import json

import numpy as np
import xarray as xr

from .parameters import RUN_KEYS, Parameters

__all__ = ["asymmetry", "mirrored_run", "mirror_signs", "ODD_VARIABLES", "EVEN_VARIABLES"]

#: Run-file variables that change sign under the mirror.
ODD_VARIABLES = ("h", "h_dot", "alpha", "alpha_dot", "lift", "moment", "CL", "CM")
#: Run-file variables the mirror leaves as they are.
EVEN_VARIABLES = ("corrector_iterations",)
#: Initial-state components (all odd).
_STATE = ("h", "h_dot", "alpha", "alpha_dot")


def asymmetry(params: Parameters, aero: str, gust_amplitude: float = 0.0) -> str | None:
    """Why runs of ``params`` with model ``aero`` are *not* mirror-symmetric (module
    docstring), or ``None`` when they are."""
    odd = [f"{name}{j}" for name, coefficients in (("k_h", params.k_h), ("k_alpha", params.k_alpha))
           for j, c in enumerate(coefficients) if j % 2 == 1 and c != 0.0]
    if odd:
        return f"the stiffness has odd-index coefficients ({', '.join(odd)} != 0): spring forces not odd"
    if gust_amplitude != 0.0:
        return f"a gust (amplitude {gust_amplitude:g}) has a sign"
    if aero == "uvlm" and params.lattice.camber != "flat":
        return f"a cambered lattice (lattice.camber = {params.lattice.camber}) is not its own mirror image"
    if aero not in ("uvlm", "strip", "none"):
        return f"aero model {aero!r} is not known to be symmetric"
    return None


def mirrored_run(ds: xr.Dataset, *, source: str = "", command: str | None = None) -> xr.Dataset:
    """The mirror image of the run dataset ``ds`` (a :func:`solver.simulate` file): the
    run from the negated initial state. Refuses (``ValueError``) a run whose parameters
    are not symmetric (:func:`asymmetry`) and a variable this module does not know the
    parity of, so that a new variable is never passed through with the wrong sign.
    ``source`` (the file it was made from) and ``command`` go into the attributes."""
    unknown = sorted(set(ds.data_vars) - set(ODD_VARIABLES) - set(EVEN_VARIABLES))
    if unknown:
        raise ValueError(f"the run has variables of unknown mirror parity: {unknown}; known: "
                         f"{list(ODD_VARIABLES) + list(EVEN_VARIABLES)}")
    try:
        mapping = json.loads(ds.attrs["parameters"])
    except (KeyError, TypeError, ValueError):
        raise ValueError("the run has no readable 'parameters' attribute: not a solver run file") from None
    params = Parameters.from_mapping({k: v for k, v in mapping.items() if k not in RUN_KEYS})
    reason = asymmetry(params, str(mapping.get("aero", "")), float(mapping.get("gust", {}).get("amplitude", 0.0)))
    if reason is not None:
        raise ValueError(f"the run cannot be mirrored: {reason}")
    image = ds.copy(deep=True)
    for name in ODD_VARIABLES:
        if name in image:
            image[name] = -image[name]
            image[name].attrs = dict(ds[name].attrs)
    initial = mapping.get("initial_state", {})
    mapping["initial_state"] = {k: (-float(v) if isinstance(v, (int, float)) else v) for k, v in initial.items()}
    image.attrs["parameters"] = json.dumps(mapping, sort_keys=True)
    for name in _STATE:
        key = f"initial_state.{name}"
        if key in image.attrs and isinstance(image.attrs[key], (int, float)):
            image.attrs[key] = -image.attrs[key]
    image.attrs["mirrored_from"] = source or "a run"
    image.attrs["mirror"] = ("the mirror image (h, alpha) -> (-h, -alpha) of the run mirrored_from "
                             "(solver.symmetry): that run's variables with h, h_dot, alpha, alpha_dot, lift, "
                             "moment, CL, CM negated; not simulated")
    if command is not None:
        image.attrs["command"] = command
    return image


#: Entries of a solver state's ``aero`` dict the mirror keeps (the clock), and the ones it
#: negates (circulations change sign with the motion).
_AERO_EVEN = ("time",)
_AERO_ODD = ("gamma_previous", "wake_gamma")


def mirror_signs(state) -> np.ndarray:
    """The mirror as signs over ``state.vector()`` of a :class:`solver.coupled.State`
    (its ``vector_layout()``): -1 on the Hamming history (structural and lag states, their
    rates and truncation estimates) and on every circulation, -1 on the wake nodes' ``z``
    and +1 on their ``x`` and ``y`` (the plane ``z = 0`` is the mirror), +1 on the clock.
    Then ``advance(mirror(x)) = mirror(advance(x))`` for a symmetric wing (:func:`asymmetry`).
    A block this function does not know is a ``ValueError`` naming it, so that a new state
    entry is never given a sign by default. The corrector's past truncation errors
    (``history.te_past``) are not in ``vector()``: they only start its iteration, so an
    exact image negates them too, and a state made by ``with_vector`` alone steps to the
    image within the corrector's tolerance."""
    signs = np.empty(state.vector().size)
    for name, sl, shape in state.vector_layout():
        key = name.split("/", 1)[1] if name.startswith("aero/") else None
        if key is None or key in _AERO_ODD:
            signs[sl] = -1.0
        elif key in _AERO_EVEN:
            signs[sl] = 1.0
        elif key == "wake_nodes":
            signs[sl] = np.broadcast_to([1.0, 1.0, -1.0], shape).ravel()
        else:
            raise ValueError(f"the mirror's sign of the state block {name!r} is not known")
    return signs
