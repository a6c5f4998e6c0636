# Run configuration of the elastically mounted wing (Ghommem et al. 2012).
# Generated from solver/config.schema.yaml (python -m solver.parameters --write-defaults).
# Every key: unit, valid range and meaning in the comment above it. SI units.
# Free-stream speed. Upper limit keeps the incompressible UVLM valid (Mach < 0.3). Valid: (0, 100] m s-1.
U: 24.0
# End time of a run (the run starts at t = 0). The CLI option --t-end overrides it. Valid: (0, 100000] s.
t_end: 20.0
# Aerodynamic model. uvlm = 3-D unsteady vortex lattice (the paper's model); strip = 2-D strip theory with Jones' Wagner approximation (cheap stand-in); none = aerodynamics off (free vibration in vacuum). Valid: one of uvlm, strip, none.
aero: uvlm
# Air density (Table 1). Valid: (0, 10] kg m-3.
rho: 1.225
# Wing chord c = 2b (Table 1). Valid: (0, 100] m.
chord: 0.27
# Full wing span (Table 1's 1.3 m read as the full span; the UVLM models one half with its mirror image about the root plane). Loads are totals over this span. Valid: (0, 1000] m.
span: 1.3
# Elastic-axis position from the leading edge along the chord (m), at most the chord. Not given in the paper: the default, 0.3175 c, makes the steady-aeroelastic divergence speed on the default lattice the paper's U_s = 19.0 m/s (python -m solver calibrate --divergence-speed 19.0). Valid: [0, 100] m.
x_ea: 0.08572188
# Nondimensional distance (CG - EA)/b, positive when the centre of gravity is aft of the elastic axis. Valid: [-2, 2].
x_alpha: 0.331
# Mass of the wing alone, mW. Valid: (0, 10000] kg.
m_wing: 2.049
# Mass of the wing and its supports, mT (plunging mass); must be at least m_wing. Valid: (0, 10000] kg.
m_total: 12.387
# Mass moment of inertia about the elastic axis. Valid: (0, 10000] kg m2.
I_alpha: 0.0558
# Plunge viscous damping coefficient. Valid: [0, 1e+06] kg s-1.
c_h: 27.43
# Pitch viscous damping coefficient. Valid: [0, 1e+06] kg m2 s-1.
c_alpha: 0.036
# Plunge stiffness polynomial kh(h) = k_h0 + k_h1 h + ... + k_h4 h^4, constant term (Table 1). Valid: (0, 1e+09] N m-1.
k_h0: 2844.4
# Plunge stiffness polynomial, coefficient of h. Negative (softening) coefficients are refused. Valid: [0, 1e+12] N m-2.
k_h1: 0.0
# Plunge stiffness polynomial, coefficient of h^2 (restoring force k_h2 h^3). Valid: [0, 1e+12] N m-3.
k_h2: 0.0
# Plunge stiffness polynomial, coefficient of h^3. Valid: [0, 1e+12] N m-4.
k_h3: 0.0
# Plunge stiffness polynomial, coefficient of h^4. Valid: [0, 1e+12] N m-5.
k_h4: 0.0
# Pitch stiffness polynomial k_alpha(alpha) = k_alpha0 + k_alpha1 alpha + ... + k_alpha4 alpha^4, constant term (Table 1). Valid: (0, 1e+09] N m rad-1.
k_alpha0: 6.833
# Pitch stiffness polynomial, coefficient of alpha. Negative (softening) coefficients are refused. Valid: [0, 1e+12] N m rad-2.
k_alpha1: 0.0
# Pitch stiffness polynomial, coefficient of alpha^2 (cubic spring, restoring moment k_alpha2 alpha^3); Table 1 baseline, swept in the paper's §4.2. Valid: [0, 1e+12] N m rad-3.
k_alpha2: 500.0
# Pitch stiffness polynomial, coefficient of alpha^3. Valid: [0, 1e+12] N m rad-4.
k_alpha3: 0.0
# Pitch stiffness polynomial, coefficient of alpha^4. Valid: [0, 1e+12] N m rad-5.
k_alpha4: 0.0

# initial_state: Initial structural state at t = 0 (the flow starts impulsively, no wake).
initial_state:
  # Initial plunge, positive down. Valid: [-10, 10] m.
  h: 0.0
  # Initial plunge rate. Valid: [-100, 100] m s-1.
  h_dot: 0.0
  # Initial pitch, positive nose up. Its sign selects the upper or lower branch. Valid: [-1.5708, 1.5708] rad.
  alpha: 0.01
  # Initial pitch rate. Valid: [-100, 100] rad s-1.
  alpha_dot: 0.0

# gust: One-minus-cosine streamwise gust convected with the flow (docs/model.md, the gust). Its front is at x_f(t) = U (t - front_time); a point at x sees U_G = amplitude U / 2 (1 - cos(2 pi (x_f - x) / wavelength)) while 0 <= x_f - x <= wavelength, else 0.
gust:
  # Peak gust speed as a fraction of U (U_gust / U); 0 switches the gust off. Valid: [0, 1).
  amplitude: 0.0
  # Spatial wavelength xG in chords (the paper's 0.4 c). Valid: (0, 1000].
  wavelength_chords: 0.4
  # Time at which the gust front reaches the leading edge (x = 0). Valid: [0, 100000] s.
  front_time: 5.0

# numerics: Time stepping and the strong-coupling corrector (docs/model.md, the coupling).
numerics:
  # Time step dt = dt_factor c / (lattice.n_chord U), i.e. dt_factor chordwise panels of wake per step. Default 0.5 from the coupled convergence study (docs/studies/first-look.md), where 0.5 and 0.25 reach the same attractor and 1 does not. Valid: (0, 100].
  dt_factor: 0.5
  # Absolute corrector tolerance |y^k - y^(k-1)| on every state component (in its own SI unit), Eq. 11. Valid: (0, 0.01].
  corrector_tol: 1.0e-09
  # Corrector iterations after which the step counts as diverged and the run stops, marked failed. Valid: an integer in [1, 10000].
  corrector_max_iter: 50
  # How the first three steps, before Hamming's formulas have their four past values, are taken: rk4 (classical Runge-Kutta 4, local error O(dt^5)) or paper (the paper's Euler / modified-Euler step, then the Adams-Bashforth / Adams-Moulton pairs of orders 3 and 4). Default rk4: it keeps the Hamming phase's order 5, where the paper's first step's one-time O(dt^3) error limits the whole scheme to order 3 (docs/coupling.md). Valid: one of rk4, paper.
  startup: rk4
  # Stop the run before t_end once it has settled onto a fixed point or a periodic orbit, or once its exponential approach to a fixed point is measured (settle_approach; the rules: solver/settling.py), with status ok and a settle_stop attribute saying when and why. Off by default because a time history needs its whole record; the workflow sets it per run (sweeps.SWEEP.settle_stop, workflow/schemas/config.schema.yaml). Valid: true or false.
  settle_stop: false
  # Early stop (with settle_stop): also stop a run whose slow exponential approach to a fixed point is measured well enough to predict that point within settle_tolerance, recording the rate and the predicted limit (solver/settling.py). Off: only the fixed-point and periodic-orbit tests stop a run. Valid: true or false.
  settle_approach: true
  # Early stop's relative tolerance: a fixed point moves by less than this fraction of its excursion over the last quarter of the run, and a periodic orbit's section points repeat within this fraction of the ranges of alpha and h. Ten times tighter than the response analysis' 1e-3, so that the shortened record classifies as the full one would. Valid: (0, 0.1].
  settle_tolerance: 0.0001
  # Early stop: orbits (repetitions of a period-k cycle) whose section points must repeat. At least the response analysis' min_cycles (4), so its period test can confirm the orbit on the shortened record. Valid: an integer in [2, 1000].
  settle_cycles: 10
  # Early stop: shortest fixed-point window (the window is the last quarter of the run when that is longer); about two periods of the slower structural mode (pitch in vacuo, sqrt(k_alpha0 / I_alpha) / 2 pi = 1.76 Hz). Valid: (0, 10000] s.
  settle_window: 1.0
  # Early stop: no stop before this time, so that the impulsive start and the starting vortex have passed. Valid: [0, 100000] s.
  settle_min_time: 3.0

# strip: Settings of the Wagner strip-theory model (aero = strip).
strip:
  # Sectional lift-curve slope of the circulatory lift (2 pi for thin-airfoil theory). Valid: (0, 20] rad-1.
  lift_slope: 6.283185307179586
  # Optional 3-D correction multiplying the circulatory lift (1 = pure 2-D strip theory). Valid: (0, 1].
  finite_span_factor: 1.0

# lattice: Vortex-ring lattice on the wing (UVLM settings).
lattice:
  # UVLM setting. Chordwise panels; also sets the time step through numerics.dt_factor. Valid: an integer in [1, 200].
  n_chord: 4
  # UVLM setting (placeholder default). Spanwise panels across the whole span; even when symmetric. Valid: an integer in [1, 2000].
  n_span: 14
  # UVLM setting. Mean line, flat or NACA 4-/5-digit (e.g. NACA23012). Valid: a string matching ^(flat|NACA[0-9]{4,5})$.
  camber: flat
  # UVLM setting (placeholder default). Panel spacing. Valid: one of uniform, cosine.
  spacing: uniform
  # UVLM setting. Half-span lattice with its mirror image (true) or a full-span lattice. Valid: true or false.
  symmetric: true

# wake: Wake model and far-wake policy (UVLM settings).
wake:
  # UVLM setting. Newest wake rows that move with the local velocity (free wake); default from the wake convergence study (docs/studies/wake-convergence.md). Valid: an integer in [0, 1e+06].
  free_rows: 10
  # UVLM setting. Wake rows kept in total; rows older than free_rows are convected with the free stream (and the gust), rows beyond max_rows are dropped. Default from the wake convergence study. Valid: an integer in [1, 1e+06].
  max_rows: 160
  # UVLM setting. Vatistas (n = 2) core radius of every vortex segment, as a fraction of the lattice's smallest panel side. Valid: (0, 1].
  core_radius_fraction: 0.05
  # UVLM setting. For their induced velocity at the free rows' nodes and the control points, the frozen rows are merged into groups of at most lump_ratio times the group's distance (in rows) behind the last free row, each one vortex line at the mean position of its lines with their summed circulation (0: every row exactly). Default 0.3 (docs/performance.md): it cuts a coupled step's cost with LCO amplitudes and frequencies within 0.02 % of the exact far field. Valid: [0, 1).
  lump_ratio: 0.3
  # UVLM setting. Weight w of the current step's trailing-edge circulation in the newest wake row's, (1 - w) G_TE(t_n) + w G_TE(t_n+1): 0 is Katz & Plotkin's explicit shedding, 0.5 trapezoidal, 1 fully implicit (w > 0 solves the newest row with the wing, a rank n_span update of the factored matrix). Default 0 because in the 2-D verification against Theodorsen the explicit shedding with wake rows as long as the panels lies closer than the dt -> 0 limit that w > 0 converges to (docs/studies/first-look.md). Valid: [0, 1].
  shed_weight: 0.0

# load_method: Deliberate departures of the loads from their derivation, which the readings study (config/readings.yaml) sets to measure what a slip in the paper's code would change. A run configuration (config file, run manifest, --set) refuses any value but the default, naming the key; only the readings study's wings carry another.
load_method:
  # Sign of the aerodynamic pitching moment about the elastic axis that the structure sees, for both models: as derived, or reversed (the lift unchanged). Valid: one of as_derived, reversed.
  pitching_moment: as_derived
  # UVLM setting. The unsteady term rho dGamma/dt of Katz & Plotkin's pressure difference (and of their induced drag): as derived, left out, or with its sign reversed. The strip model has no such term (its apparent-mass loads come from Theodorsen's potential) and refuses another value. Valid: one of as_derived, omitted, reversed.
  circulation_rate_term: as_derived
