# Quick config: the same DAG as the default (every rule, aggregate, figure and table) on tiny
# grids and short runs, for CI and a first try (about 2-3 minutes on 2 cores):
#
#   snakemake --cores 2 --configfile config/quick.yaml
#
# Most runs use the Wagner strip model (aero: strip), which is ~100x cheaper than the UVLM and
# has the same kinds of bifurcation at lower speeds (pitchfork near 16.5 m/s, Hopf near 18.5,
# period doubling near 20, irregular near 21, a large symmetric LCO from 22 m/s); the numbers
# are therefore not the paper's. The wake runs of Fig. 3 and the UVLM-alone runs of Figs. 4-5
# always use the UVLM, so the real path is exercised too.

aero: strip

batching:
  runs_per_job: 6     # strip runs take ~0.5 s: batch them, and exercise the batching path

sweeps:
  bifurcation:
    U: {start: 15.0, stop: 24.0, step: 1.5}
    t_end: 10.0
    refine_step: 0.75
    extended_t_end: 15.0
  dynamics:
    U: [18.0, 19.5, 21.0, 22.5]
    t_end: 20.0
  twins:
    U: [21.0]
    t_end: 10.0
  lyapunov:
    U: [18.0, 24.0]
    benettin: {transient: 1.0, interval: 0.1, renormalisations: 20, segments: 4}
  lifetimes:          # strip runs of at most 12 s: a few seconds per speed
    U: [22.0]         # the strip model's transient (tau ~ 4 s, docs/chaos.md)
    n_runs: 3
    horizon: 12.0
    t0: 2.0
    seed_time: 5.0
  gust:
    cases:
      - {U: 16.5, amplitudes: [0.05, 0.10]}
      - {U: 18.0, amplitudes: [0.05, 0.10]}
      - {U: 19.5, amplitudes: [0.05, 0.10]}
      - {U: 21.0, amplitudes: [0.05, 0.10]}
    jump_map:
      U: [16.5, 18.0]
      amplitudes: [0.05, 0.10, 0.15]
    t_end: 10.0
    long_runs: {U: [18.0], t_end: 20.0}   # exercises the long outcome runs beside the figures' shorter ones
  stiffness:
    U: [18.0, 19.5]
    k_alpha2: [250.0, 500.0, 1000.0]
    t_end: 10.0
  wake:
    U: [20.0, 24.0]
    t_end: 0.25
  equilibria:
    U: [15.0, 18.0, 21.0, 24.0]
  period_doubling:    # the strip model's first period doubling (19.661 m/s), coarsely
    orbits:
      - {U: 19.6, low: 19.55, high: 19.75}
    tol: 0.05
  basins:             # `snakemake --cores 2 basins --configfile config/quick.yaml`: 16 strip runs
    U: [17.0, 22.5]
    alpha0: [-0.2, -0.05, 0.05, 0.2]
    h0: [0.0, 0.02]
    t_end: 15.0
  polar:
    n_chord: 4
    n_span: 8
    alpha_deg: [0.0, 4.0, 8.0]
  heave:
    reduced_frequencies: [0.3, 0.5]
    periods: 1

figures:
  time_history_U: [16.5, 19.5, 22.5]
  lco_U: [18.0, 22.5]
  decay_U: 24.0
  stiffness_history_U: 18.0
  dpi: 80
