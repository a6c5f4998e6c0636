$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "urn:wingflutter:config.schema.yaml"
title: Run configuration of the elastically mounted wing (Ghommem et al. 2012)
description: >-
  Every key of config/config.yaml with its type, unit (the `units` annotation, CF style),
  default, valid range and meaning, declared only here: solver.parameters reads them, and
  config/config.yaml is generated from this file (python -m solver.parameters --write-defaults).
  The wing's defaults are the paper's Table 1; keys marked "UVLM setting" are read by the
  vortex-lattice model only.
type: object
additionalProperties: false
properties:
  # ---------------------------------------------------------------- run settings
  U:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    default: 24.0
    units: m s-1
    description: Free-stream speed. Upper limit keeps the incompressible UVLM valid (Mach < 0.3).
  t_end:
    type: number
    exclusiveMinimum: 0
    maximum: 100000
    default: 20.0
    units: s
    description: End time of a run (the run starts at t = 0). The CLI option --t-end overrides it.
  aero:
    type: string
    enum: [uvlm, strip, none]
    default: uvlm
    units: "1"
    description: >-
      Aerodynamic model. uvlm = 3-D unsteady vortex lattice (the paper's model);
      strip = 2-D strip theory with Jones' Wagner approximation (cheap stand-in);
      none = aerodynamics off (free vibration in vacuum).
  # ---------------------------------------------------------------- flow and geometry
  rho:
    type: number
    exclusiveMinimum: 0
    maximum: 10
    default: 1.225
    units: kg m-3
    description: Air density (Table 1).
  chord:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    default: 0.27
    units: m
    description: Wing chord c = 2b (Table 1).
  span:
    type: number
    exclusiveMinimum: 0
    maximum: 1000
    default: 1.3
    units: m
    description: >-
      Full wing span (Table 1's 1.3 m read as the full span; the UVLM models one half
      with its mirror image about the root plane). Loads are totals over this span.
  x_ea:
    type: number
    minimum: 0
    maximum: 100
    default: 0.08572188
    units: m
    description: >-
      Elastic-axis position from the leading edge along the chord (m), at most the chord. Not
      given in the paper: the default, 0.3175 c, makes the steady-aeroelastic divergence speed
      on the default lattice the paper's U_s = 19.0 m/s (python -m solver calibrate
      --divergence-speed 19.0).
  # ---------------------------------------------------------------- structure (Table 1)
  x_alpha:
    type: number
    minimum: -2
    maximum: 2
    default: 0.331
    units: "1"
    description: Nondimensional distance (CG - EA)/b, positive when the centre of gravity is aft of the elastic axis.
  m_wing:
    type: number
    exclusiveMinimum: 0
    maximum: 10000
    default: 2.049
    units: kg
    description: Mass of the wing alone, mW.
  m_total:
    type: number
    exclusiveMinimum: 0
    maximum: 10000
    default: 12.387
    units: kg
    description: Mass of the wing and its supports, mT (plunging mass); must be at least m_wing.
  I_alpha:
    type: number
    exclusiveMinimum: 0
    maximum: 10000
    default: 0.0558
    units: kg m2
    description: Mass moment of inertia about the elastic axis.
  c_h:
    type: number
    minimum: 0
    maximum: 1000000
    default: 27.43
    units: kg s-1
    description: Plunge viscous damping coefficient.
  c_alpha:
    type: number
    minimum: 0
    maximum: 1000000
    default: 0.036
    units: kg m2 s-1
    description: Pitch viscous damping coefficient.
  k_h0:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e+9
    default: 2844.4
    units: N m-1
    description: Plunge stiffness polynomial kh(h) = k_h0 + k_h1 h + ... + k_h4 h^4, constant term (Table 1).
  k_h1:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m-2
    description: Plunge stiffness polynomial, coefficient of h. Negative (softening) coefficients are refused.
  k_h2:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m-3
    description: Plunge stiffness polynomial, coefficient of h^2 (restoring force k_h2 h^3).
  k_h3:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m-4
    description: Plunge stiffness polynomial, coefficient of h^3.
  k_h4:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m-5
    description: Plunge stiffness polynomial, coefficient of h^4.
  k_alpha0:
    type: number
    exclusiveMinimum: 0
    maximum: 1.0e+9
    default: 6.833
    units: N m rad-1
    description: Pitch stiffness polynomial k_alpha(alpha) = k_alpha0 + k_alpha1 alpha + ... + k_alpha4 alpha^4, constant term (Table 1).
  k_alpha1:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m rad-2
    description: Pitch stiffness polynomial, coefficient of alpha. Negative (softening) coefficients are refused.
  k_alpha2:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 500.0
    units: N m rad-3
    description: Pitch stiffness polynomial, coefficient of alpha^2 (cubic spring, restoring moment k_alpha2 alpha^3); Table 1 baseline, swept in the paper's §4.2.
  k_alpha3:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m rad-4
    description: Pitch stiffness polynomial, coefficient of alpha^3.
  k_alpha4:
    type: number
    minimum: 0
    maximum: 1.0e+12
    default: 0.0
    units: N m rad-5
    description: Pitch stiffness polynomial, coefficient of alpha^4.
  # ---------------------------------------------------------------- initial condition
  initial_state:
    type: object
    additionalProperties: false
    description: Initial structural state at t = 0 (the flow starts impulsively, no wake).
    properties:
      h:
        type: number
        minimum: -10
        maximum: 10
        default: 0.0
        units: m
        description: Initial plunge, positive down.
      h_dot:
        type: number
        minimum: -100
        maximum: 100
        default: 0.0
        units: m s-1
        description: Initial plunge rate.
      alpha:
        type: number
        minimum: -1.5707963267948966
        maximum: 1.5707963267948966
        default: 0.01
        units: rad
        description: Initial pitch, positive nose up. Its sign selects the upper or lower branch.
      alpha_dot:
        type: number
        minimum: -100
        maximum: 100
        default: 0.0
        units: rad s-1
        description: Initial pitch rate.
  # ---------------------------------------------------------------- gust (Eq. 14)
  gust:
    type: object
    additionalProperties: false
    description: >-
      One-minus-cosine streamwise gust convected with the flow (docs/model.md, the gust). Its front
      is at x_f(t) = U (t - front_time); a point at x sees
      U_G = amplitude U / 2 (1 - cos(2 pi (x_f - x) / wavelength)) while
      0 <= x_f - x <= wavelength, else 0.
    properties:
      amplitude:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.0
        units: "1"
        description: Peak gust speed as a fraction of U (U_gust / U); 0 switches the gust off.
      wavelength_chords:
        type: number
        exclusiveMinimum: 0
        maximum: 1000
        default: 0.4
        units: "1"
        description: Spatial wavelength xG in chords (the paper's 0.4 c).
      front_time:
        type: number
        minimum: 0
        maximum: 100000
        default: 5.0
        units: s
        description: Time at which the gust front reaches the leading edge (x = 0).
  # ---------------------------------------------------------------- numerics
  numerics:
    type: object
    additionalProperties: false
    description: Time stepping and the strong-coupling corrector (docs/model.md, the coupling).
    properties:
      dt_factor:
        type: number
        exclusiveMinimum: 0
        maximum: 100
        default: 0.5
        units: "1"
        description: >-
          Time step dt = dt_factor c / (lattice.n_chord U), i.e. dt_factor chordwise panels of
          wake per step. Default 0.5 from the coupled convergence study (docs/studies/first-look.md),
          where 0.5 and 0.25 reach the same attractor and 1 does not.
      corrector_tol:
        type: number
        exclusiveMinimum: 0
        maximum: 0.01
        default: 1.0e-9
        units: "1"
        description: Absolute corrector tolerance |y^k - y^(k-1)| on every state component (in its own SI unit), Eq. 11.
      corrector_max_iter:
        type: integer
        minimum: 1
        maximum: 10000
        default: 50
        units: "1"
        description: Corrector iterations after which the step counts as diverged and the run stops, marked failed.
      startup:
        type: string
        enum: [rk4, paper]
        default: rk4
        units: "1"
        description: >-
          How the first three steps, before Hamming's formulas have their four past values, are
          taken: rk4 (classical Runge-Kutta 4, local error O(dt^5)) or paper (the paper's Euler
          / modified-Euler step, then the Adams-Bashforth / Adams-Moulton pairs of orders 3 and
          4). Default rk4: it keeps the Hamming phase's order 5, where the paper's first step's
          one-time O(dt^3) error limits the whole scheme to order 3 (docs/coupling.md).
      settle_stop:
        type: boolean
        default: false
        units: "1"
        description: >-
          Stop the run before t_end once it has settled onto a fixed point or a periodic orbit,
          or once its exponential approach to a fixed point is measured (settle_approach; the rules:
          solver/settling.py), with status ok and a settle_stop attribute saying when
          and why. Off by default because a time history needs its whole record; the workflow
          sets it per run (sweeps.SWEEP.settle_stop, workflow/schemas/config.schema.yaml).
      settle_approach:
        type: boolean
        default: true
        units: "1"
        description: >-
          Early stop (with settle_stop): also stop a run whose slow exponential approach to a
          fixed point is measured well enough to predict that point within settle_tolerance,
          recording the rate and the predicted limit (solver/settling.py). Off: only the
          fixed-point and periodic-orbit tests stop a run.
      settle_tolerance:
        type: number
        exclusiveMinimum: 0
        maximum: 0.1
        default: 1.0e-4
        units: "1"
        description: >-
          Early stop's relative tolerance: a fixed point moves by less than this fraction of its
          excursion over the last quarter of the run, and a periodic orbit's section points
          repeat within this fraction of the ranges of alpha and h. Ten times tighter than the
          response analysis' 1e-3, so that the shortened record classifies as the full one
          would.
      settle_cycles:
        type: integer
        minimum: 2
        maximum: 1000
        default: 10
        units: "1"
        description: >-
          Early stop: orbits (repetitions of a period-k cycle) whose section points must
          repeat. At least the response analysis' min_cycles (4), so its period test can
          confirm the orbit on the shortened record.
      settle_window:
        type: number
        exclusiveMinimum: 0
        maximum: 10000
        default: 1.0
        units: s
        description: >-
          Early stop: shortest fixed-point window (the window is the last quarter of
          the run when that is longer); about two periods of the slower
          structural mode (pitch in vacuo, sqrt(k_alpha0 / I_alpha) / 2 pi = 1.76 Hz).
      settle_min_time:
        type: number
        minimum: 0
        maximum: 100000
        default: 3.0
        units: s
        description: >-
          Early stop: no stop before this time, so that the impulsive start and the
          starting vortex have passed.
  # ---------------------------------------------------------------- strip model
  strip:
    type: object
    additionalProperties: false
    description: Settings of the Wagner strip-theory model (aero = strip).
    properties:
      lift_slope:
        type: number
        exclusiveMinimum: 0
        maximum: 20
        default: 6.283185307179586
        units: rad-1
        description: Sectional lift-curve slope of the circulatory lift (2 pi for thin-airfoil theory).
      finite_span_factor:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 1.0
        units: "1"
        description: Optional 3-D correction multiplying the circulatory lift (1 = pure 2-D strip theory).
  # ---------------------------------------------------------------- UVLM lattice
  lattice:
    type: object
    additionalProperties: false
    description: Vortex-ring lattice on the wing (UVLM settings).
    properties:
      n_chord:
        type: integer
        minimum: 1
        maximum: 200
        default: 4
        units: "1"
        description: UVLM setting. Chordwise panels; also sets the time step through numerics.dt_factor.
      n_span:
        type: integer
        minimum: 1
        maximum: 2000
        default: 14
        units: "1"
        description: UVLM setting (placeholder default). Spanwise panels across the whole span; even when symmetric.
      camber:
        type: string
        pattern: "^(flat|NACA[0-9]{4,5})$"
        default: flat
        units: "1"
        description: UVLM setting. Mean line, flat or NACA 4-/5-digit (e.g. NACA23012).
      spacing:
        type: string
        enum: [uniform, cosine]
        default: uniform
        units: "1"
        description: UVLM setting (placeholder default). Panel spacing.
      symmetric:
        type: boolean
        default: true
        units: "1"
        description: UVLM setting. Half-span lattice with its mirror image (true) or a full-span lattice.
  # ---------------------------------------------------------------- UVLM wake
  wake:
    type: object
    additionalProperties: false
    description: Wake model and far-wake policy (UVLM settings).
    properties:
      free_rows:
        type: integer
        minimum: 0
        maximum: 1000000
        default: 10
        units: "1"
        description: UVLM setting. Newest wake rows that move with the local velocity (free wake); default from the wake convergence study (docs/studies/wake-convergence.md).
      max_rows:
        type: integer
        minimum: 1
        maximum: 1000000
        default: 160
        units: "1"
        description: UVLM setting. Wake rows kept in total; rows older than free_rows are convected with the free stream (and the gust), rows beyond max_rows are dropped. Default from the wake convergence study.
      core_radius_fraction:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.05
        units: "1"
        description: UVLM setting. Vatistas (n = 2) core radius of every vortex segment, as a fraction of the lattice's smallest panel side.
      lump_ratio:
        type: number
        minimum: 0
        exclusiveMaximum: 1
        default: 0.3
        units: "1"
        description: >-
          UVLM setting. For their induced velocity at the free rows' nodes and the control
          points, the frozen rows are merged into groups of at most lump_ratio times the group's
          distance (in rows) behind the last free row, each one vortex line at the mean position
          of its lines with their summed circulation (0: every row exactly). Default 0.3
          (docs/performance.md): it cuts a coupled step's cost with LCO amplitudes and
          frequencies within 0.02 % of the exact far field.
      shed_weight:
        type: number
        minimum: 0
        maximum: 1
        default: 0.0
        units: "1"
        description: >-
          UVLM setting. Weight w of the current step's trailing-edge circulation in the newest
          wake row's, (1 - w) G_TE(t_n) + w G_TE(t_n+1): 0 is Katz & Plotkin's explicit
          shedding, 0.5 trapezoidal, 1 fully implicit (w > 0 solves the newest row with the
          wing, a rank n_span update of the factored matrix). Default 0 because in the 2-D
          verification against Theodorsen the explicit shedding with wake rows as long as the
          panels lies closer than the dt -> 0 limit that w > 0 converges to
          (docs/studies/first-look.md).
  # ---------------------------------------------------------------- deliberate load slips
  load_method:
    type: object
    additionalProperties: false
    description: >-
      Deliberate departures of the loads from their derivation, which the readings study
      (config/readings.yaml) sets to measure what a slip in the paper's code would change.
      A run configuration (config file, run manifest, --set) refuses any value but the
      default, naming the key; only the readings study's wings carry another.
    properties:
      pitching_moment:
        type: string
        enum: [as_derived, reversed]
        default: as_derived
        units: "1"
        description: >-
          Sign of the aerodynamic pitching moment about the elastic axis that the
          structure sees, for both models: as derived, or reversed (the lift unchanged).
      circulation_rate_term:
        type: string
        enum: [as_derived, omitted, reversed]
        default: as_derived
        units: "1"
        description: >-
          UVLM setting. The unsteady term rho dGamma/dt of Katz & Plotkin's pressure
          difference (and of their induced drag): as derived, left out, or with its sign
          reversed. The strip model has no such term (its
          apparent-mass loads come from Theodorsen's potential) and refuses another value.
