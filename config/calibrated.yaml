# The paper's wing calibrated on two of its static results (docs/fidelity.md):
#   R1: the static divergence (pitchfork) speed U_s = 19 m/s       -> x_ea, as the default;
#   R8: the static point at 32 m/s, alpha_s = 0.157 rad, |h_s| = 0.032 m. At a static
#       equilibrium the plunge spring carries the steady lift (k_h0 |h_s| = L = 91.0 N),
#       with no elastic axis, inertia or damping in that row: the paper's own lift per
#       radian, L / (q alpha_s) = 0.924 m2/rad, where this lattice gives 1.398. An effective
#       air density (every aerodynamic load scales with it, nothing else does) imports it.
# Everything after R1 and R8's plunge is then a prediction (R8's alpha_s follows from R1
# and the cubic spring whatever the lift). Made by (and checked in tests/unit/test_calibration.py):
#   python -m solver calibrate --divergence-speed 19 --static-point 32 0.157 0.032
# Use it over the default: snakemake --cores 2 --configfile config/calibrated.yaml (in a second
# clone: it writes results/ as the default does, rerunning every run whose configuration changed).
# Air density, effective: 0.6613 x Table 1's 1.225. Valid: (0, 10] kg m-3.
rho: 0.810086489
# Elastic-axis position from the leading edge (0.3584 c), for U_s = 19 m/s at that density. Valid: [0, chord] m.
x_ea: 0.096781333
