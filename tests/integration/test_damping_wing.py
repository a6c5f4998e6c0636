"""The flutter onset from the damping trend (analysis.response.damping) on the strip wing,
against the wing's own eigenvalues (analysis.wing.stability).

Upper-branch runs from alpha0 = 0.01 rad at four speeds below the strip wing's Hopf speed
(18.150 m/s, 2.128 Hz): the oscillatory mode's rate, fitted on each run's final 6 s (the
summary's window), equals the real part of the flutter eigenvalue of the linearised
one-step map at that speed's static equilibrium, and the zero of the rates' trend is the
Hopf speed located on the eigenvalues.

Tolerances. The eigenvalues are those of the same discrete map the run follows (same step,
same integrator), so time step and scheme do not enter; what separates the two is the fit
(standard errors below 1e-6 1/s on records precise to 1e-9) and the amplitude the window
still has: the eigenvalue is the limit of vanishing amplitude, and the slowest run
(18.05 m/s, decaying at 0.086 1/s) is still 5e-3 rad off its equilibrium when its window
starts, where the nonlinear terms shift the rate by 1.4e-5 1/s. Measured: 1.4e-5 1/s at
18.05 m/s, at most 2e-6 at the others, frequencies within 3e-7 Hz; the test allows 1e-4 1/s
and 1e-4 Hz. The onset: a parabola through the four rates, extrapolated 0.1 m/s: measured
18.1462 m/s against the Hopf speed 18.1496 (3.4e-3 m/s, 0.02 %; a straight line gives
18.171), inside its 95 % interval (+/- 0.021 m/s); the test allows 0.01 m/s (0.06 %) and
requires the Hopf speed inside the interval.
"""

from __future__ import annotations

import numpy as np
import xarray as xr

import solver
from analysis.response.damping import flutter_onset, growth_rate
from analysis.response.summary import run_summary
from analysis.wing.stability import wing_crossing, wing_spectrum

PARAMS = solver.Parameters()
SPEEDS = (17.4, 17.7, 17.9, 18.05)  # m/s, below the strip wing's Hopf speed on the upper branch


def test_strip_rates_match_the_eigenvalues_and_their_zero_the_hopf_speed():
    summaries = []
    for U in SPEEDS:
        run = solver.simulate(PARAMS, U=U, t_end=30.0, aero="strip", initial_state=[0.0, 0.0, 0.01, 0.0])
        summary = run_summary(run)
        fit = growth_rate(run)  # its limit: the static equilibrium (alpha, h, h_dot)
        spectrum, _ = wing_spectrum(PARAMS, U, aero="strip", x_guess=(fit.limit[1], fit.limit[0]))
        eigenvalues = np.asarray(spectrum.eigenvalues)
        oscillatory = eigenvalues[np.abs(eigenvalues.imag) > 1.0]
        flutter = oscillatory[np.argmax(oscillatory.real)]
        assert abs(float(summary["oscillation_rate"]) - flutter.real) < 1e-4, (U, float(summary["oscillation_rate"]), flutter)
        assert abs(float(summary["oscillation_frequency"]) - abs(flutter.imag) / (2 * np.pi)) < 1e-4
        assert float(summary["growth_rate"]) == float(summary["oscillation_rate"])  # the slowest mode
        summaries.append(summary)
    onset = flutter_onset(xr.concat(summaries, dim="U"))
    hopf = wing_crossing(PARAMS, aero="strip", branch="upper", kind="complex", low=18.0, high=18.3, tol=1e-4)
    assert abs(hopf.speed - 18.150) < 0.005  # the strip wing's Hopf speed (python -m analysis equilibria --aero strip --locate)
    assert onset.n_points == 4 and "parabola" in onset.method
    assert abs(onset.value - hopf.speed) < 0.01, (onset, hopf.speed)
    assert onset.low <= hopf.speed <= onset.high
