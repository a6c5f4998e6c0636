# Workflow settings: the sweeps, the analysis settings, batching and figure choices.
# Declared (type, unit, valid range, meaning) in workflow/schemas/config.schema.yaml; the
# physics and numerics of every run are config/config.yaml (solver/config.schema.yaml).
# `snakemake --cores 2` reads both; `--configfile FILE` overrides any key of either
# (config/quick.yaml is such a file). A test keeps these values equal to the schema defaults.

batching:
  # Runs per job by count (1 = off; above 1 it replaces min_job_seconds).
  runs_per_job: 1
  # Short runs share jobs priced at 30 s or more (steps x seconds per step); longer runs are
  # jobs of their own, results/runs/AERO/NAME.nc; 0 = one job per run.
  min_job_seconds: 30.0

# Response-analysis settings (analysis/settings.schema.yaml declares each with its unit,
# default and reason), passed to every `python -m analysis` command as --set NAME=VALUE.
# Give only what differs from the defaults, e.g. {transient: 5.0, k_max: 32}.
analysis: {}

sweeps:
  bifurcation:                # both branches; Figs. 6, 7, 8, 11 and the orbit diagram
    U: {start: 15.0, stop: 33.0, step: 0.5}   # m/s
    branches: [1, -1]         # sign of the initial pitch (magnitude: |initial_state.alpha|)
    t_end: 20.0               # s
    refine_step: 0.1          # m/s, boundaries located to this by bisection where responses differ; 0 = off
    extended_t_end: 40.0      # s, for the refined points and the coarse runs not settled by t_end
    settle_stop: true         # stop settled runs early (not those figures draw as time histories)
    mirror_lower_branch: true # the lower branch as the mirror image of the upper (where the model is symmetric)
  dynamics:                   # Fig. 9
    U: [24.0, 25.0, 26.0, 27.0]
    t_end: 100.0
  twins:                      # Fig. 10: reference + a run with h0 larger by plunge_offset
    U: [27.0]
    plunge_offset: 1.0e-6     # m
    t_end: 20.0
  lyapunov:                   # largest Lyapunov exponent against U (beyond the paper)
    U: {start: 22.0, stop: 32.0, step: 1.0}
    benettin:                 # renormalised twin (analysis.wing.chaos.wing_lyapunov)
      transient: 5.0          # s
      interval: 0.1           # s between renormalisations
      renormalisations: 100    # 10 s averaged: SE 0.32 1/s at 24 m/s against 0.27 for 15 s (schema)
      segments: 10
  lifetimes:                  # chaotic-transient lifetimes at the coarse sweep's irregular speeds
    from_sweep: true          # the upper-branch speeds where the coarse sweep is irregular (checkpoint)
    U: [27.0]                 # m/s, measured whatever the sweep found (the paper's chaos speed, R7)
    n_runs: 4                 # the fewest whose 95 % bound on tau without escape (n_runs (horizon - t0) / 3 = 42.7 s) passes the sweep's 40 s runs (schema)
    horizon: 40.0             # s
    t0: 8.0                   # s, escapes before it are not fitted
    seed_time: 10.0           # s
    spread: 1.0e-3            # m
    seed: 0
    survivors: 3              # Benettin on the first 3 runs aperiodic through its window (sweeps.lyapunov.benettin)
  gust:                       # Figs. 13-16 and the jump map; amplitudes as fractions of U
    cases:
      - {U: 19.0, amplitudes: [0.05, 0.08, 0.10]}
      - {U: 21.0, amplitudes: [0.05, 0.10, 0.13]}
      - {U: 22.0, amplitudes: [0.05, 0.08, 0.10]}
      - {U: 24.0, amplitudes: [0.03, 0.05, 0.10]}
    jump_map:
      U: [20.0, 21.0, 22.0, 23.0, 24.0]
      amplitudes: [0.03, 0.06, 0.09, 0.12, 0.15]
    t_end: 20.0
    long_runs:                # next to U_s and U_H the response settles slowly: outcome runs to 600 s, stopped once settled (R9, R10)
      U: [19.0, 21.0]
      t_end: 600.0            # s; measured (no gust): stopped at 86 s on its exponential approach (19 m/s; 489 s without it) and 81 s (21 m/s)
    settle_stop: true         # stop settled runs early (not the gust cases: Figs. 13-16)
  stiffness:                  # Figs. 17-19; k_alpha2 in N m/rad^3
    U: [22.0, 24.0]
    k_alpha2: [100.0, 250.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0]
    t_end: 20.0
    settle_stop: true         # stop settled runs early (not those at figures.stiffness_history_U)
  wake:                       # Fig. 3 (always UVLM): static deflection and oscillating wing
    U: [20.0, 24.0]
    t_end: 10.0
  equilibria:                 # static equilibria and their stability: Fig. 7, R1-R3, R8
    U: [15.0, 17.0, 19.0, 20.0, 21.0, 23.0, 25.0, 27.0, 29.0, 31.0, 33.0, 36.0, 39.0]   # m/s; brackets U_s, U_H and the restabilisation
    locate: true              # bisect the bracketed bifurcation speeds to 0.01 m/s
  period_doubling:            # period-doubling speeds by Floquet multipliers: R6, Fig. 7 marks
    orbits:                   # the orbit at U, continued; a multiplier through -1 in [low, high]
      - {U: 21.5, low: 21.3, high: 21.7, continue_to: 24.0}   # R5: the period-1 orbit about the branch at 24 m/s
      - {U: 21.9, low: 22.0, high: 22.4, returns: 2, transient: 30.0, grid: [22.1, 22.2, 22.3]}   # the period-2 orbit: second doubling
    tol: 0.01                 # m/s
  basins:                     # basin maps: `snakemake --cores 2 basins` only, not part of `all`
    U: [22.0, 24.0, 26.0, 28.0, 30.0, 32.0]      # m/s; also the sweep the attractors are followed over
    alpha0: {start: -0.3, stop: 0.3, step: 0.15}    # rad, 5 values
    h0: {start: -0.04, stop: 0.04, step: 0.02}      # m, 5 values
    t_end: 20.0               # s, longest run; runs stop early once settled
    match_tol: 0.02
  sensitivity:                # the readings study: `snakemake --cores 2 sensitivity` only
    readings: config/readings.yaml
    models: [strip, uvlm]
  polar:                      # Fig. 4 (steady UVLM)
    aspect_ratio: 1.7
    camber: NACA23012
    n_chord: 8
    n_span: 32
    alpha_deg: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
  heave:                      # Fig. 5 (prescribed plunge, UVLM)
    aspect_ratio: 4.0
    n_chord: 4
    n_span: 13
    alpha_deg: 5.0
    plunge_amplitude: 0.1     # fraction of the chord
    reduced_frequencies: [0.1, 0.3, 0.5]
    periods: 2

reproduction:
  label: as-read               # this run's reading, in the table's column titles
  compare: {}                  # other readings side by side: {label: path/to/their/results/reproduction.csv}

figures:
  time_history_U: [18.0, 20.0, 22.0, 24.0]   # Fig. 6 (bifurcation points)
  lco_U: [18.0, 25.0]                         # Fig. 8 range
  decay_U: 32.0                               # Fig. 11 (a bifurcation point)
  stiffness_history_U: 22.0                   # Fig. 17 (a stiffness speed)
  dpi: 150

# Two-parameter bifurcation curves in (U, p), the `continuation` target only (`snakemake --cores 2
# continuation`), not part of `all`. Each curve follows a located speed through the parameter's
# values in order (python -m analysis curve); the strip model's curves cost about a second a point
# (the doubling about 10 s), the UVLM's minutes. Study and costs: docs/studies/curves.md.
continuation:
  models: [strip]
  kinds: [pitchfork, hopf, restabilisation, doubling]
  hold_divergence_speed: 19.0     # R1 kept at every point (x_ea recalibrated); null keeps the configured x_ea
  width: 0.5                      # m/s, half-width of the bracket about the predicted speed
  tol: 0.01                       # m/s, bracket width of each located speed
  start:                          # m/s, the first value's speed guess per model and curve (U_s held at 19)
    strip: {pitchfork: 19.0, hopf: 20.12, restabilisation: 40.54}
    uvlm: {pitchfork: 19.0, hopf: 20.9, restabilisation: 37.58}
  parameters:                     # the curves' second parameter -> its values, in order, the first near the default
    k_alpha2: [250.0, 500.0, 1000.0, 2000.0, 4000.0]
    rho: [1.225, 1.1, 1.0, 0.9, 0.8, 0.7, 0.6125]
    x_alpha: [0.331, 0.3, 0.25, 0.2, 0.15, 0.1]
    m_total: [12.387, 10.0, 8.0, 6.0, 4.0, 2.049]
  large_lco: [38.0, 5.0]          # m/s: the large LCO's branch from the first speed towards the second, through its fold and back (at 40 m/s the strip wing marched from 0.3 rad settles on a static branch)
  symmetric_lco:                  # m/s: the strip wing's large LCO as a symmetric orbit (continue --symmetric): marched to at `start` from 0.3 rad, down through its fold and up its unstable partner until U leaves [low, high]; its pitchfork's asymmetric orbits for switch_points points
    start: 9.0
    low: 5.0
    high: 38.0
    switch_points: 30
  small_lco:                      # m/s: per model, the small LCO's branch (marched from 0.01 rad) from the first speed towards the second
    strip: [18.6, 21.0]
    uvlm: [21.0, 22.0]
  diagram_sweep: true             # the sweeps' model's diagram also draws the default target's sweep, equilibria and doublings
