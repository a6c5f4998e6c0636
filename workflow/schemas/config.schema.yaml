$schema: "https://json-schema.org/draft/2020-12/schema"
title: Workflow settings of the wingflutter pipeline (sweeps, analysis, batching, figures)
description: >-
  The keys that the Snakemake workflow adds to the run configuration. The run
  configuration itself (U, t_end, aero, Table 1, x_ea, numerics, strip, lattice, wake,
  initial_state, gust) is declared once, in solver/config.schema.yaml, read from
  config/config.yaml and validated by solver.parameters; it is the base of every run.
  This schema declares only what the workflow adds. Where a workflow value stands for a
  solver quantity (a speed, an end time, a gust amplitude, a cubic stiffness, an aerodynamic
  model, a camber line) it references the solver's declaration with $ref, so its unit and
  valid range are the solver's. Defaults are config/workflow.yaml (a test keeps the two
  equal). Every leaf carries a `units` annotation (CF style, "1" for none).
type: object
additionalProperties: false
properties:
  # -------------------------------------------------------------- batching
  batching:
    type: object
    additionalProperties: false
    description: How grid points are grouped into jobs.
    properties:
      runs_per_job:
        type: integer
        minimum: 1
        maximum: 10000
        default: 1
        units: "1"
        description: >-
          Runs of the sweeps simulated one after the other in one job (one Python process,
          one scheduler job). 1 = one job per run, files results/runs/AERO/NAME.nc. Above 1,
          the runs of each sweep with the same model and end time are grouped about that many
          per job (at most twice that), written to results/runs/AERO/batch~ID/NAME.nc; the
          groups are cut where a run's name hashes to 0 modulo runs_per_job, so adding or
          removing a grid point regroups only its own batch, and a batch is rerun as a
          whole. Use it for short runs, whose process start-up (about 1.5 s) or scheduler
          latency would otherwise dominate.
  # -------------------------------------------------------------- analysis
  analysis:
    $ref: "../../analysis/settings.schema.yaml"
    description: >-
      Response-analysis settings, declared once (type, unit, default, range, reason) in
      analysis/settings.schema.yaml, which this section refers to. Only the settings given
      here are passed to every `python -m analysis` command, as --set NAME=VALUE; the
      others keep that schema's defaults (config/workflow.yaml gives none).
  # -------------------------------------------------------------- sweeps
  sweeps:
    type: object
    additionalProperties: false
    description: >-
      The grids of runs. Every run takes the run configuration (config/config.yaml) and
      changes only the keys named here. The branch of a run is the sign of its initial
      pitch, whose magnitude is the configuration's |initial_state.alpha|; sweeps other than
      the bifurcation sweep run on the upper branch (+). A run needed by several sweeps is
      simulated once (its file name holds everything that varies, floats rounded to 10
      significant digits).
    properties:
      bifurcation:
        type: object
        additionalProperties: false
        description: Speed sweep on both branches (Figs. 6, 7, 8, 11, the orbit diagram).
        properties:
          U:
            $ref: "#/$defs/speed_grid"
            default: {start: 15.0, stop: 33.0, step: 0.5}
          branches:
            type: array
            minItems: 1
            uniqueItems: true
            items: {type: integer, enum: [1, -1]}
            default: [1, -1]
            units: "1"
            description: Signs of the initial pitch (+1 upper branch, -1 lower branch).
          t_end:
            $ref: "#/$defs/end_time"
            default: 20.0
          refine_step:
            type: number
            minimum: 0
            maximum: 100
            default: 0.1
            units: m s-1
            description: >-
              Tolerance to which the refinement locates a regime boundary: the spacing of the
              grid U0 + j refine_step inside each interval of neighbouring coarse speeds whose
              responses differ (regime, period or branch sign). The grid is bisected, on the
              branch where the responses differ only, one checkpoint round at a time, until
              the neighbours that differ are adjacent grid points: the bracket that running
              every grid point gives, at ceil(log2 m) runs for m grid gaps instead of m - 1 on
              each branch (analysis.paper.reproduction.refinement_plan). The rounds are
              1 + max ceil(log2 m) (workflow.sweeps.refinement_rounds). 0 switches the
              refinement off.
          extended_t_end:
            $ref: "#/$defs/end_time"
            default: 40.0
            description: >-
              End time (s) of the refined points and of the coarse runs that have not
              settled (or were too short to classify) by t_end; at least t_end.
          settle_stop:
            $ref: "#/$defs/settle_stop"
            default: true
          mirror_lower_branch:
            type: boolean
            default: true
            units: "1"
            description: >-
              Make each lower-branch run (-|initial_state.alpha|) as the mirror image
              (h, alpha) -> (-h, -alpha) of its upper-branch twin (python -m solver mirror,
              solver.symmetry) instead of simulating it, which halves the sweep's cost. The
              equations are odd in the state, so the image is the run from the mirrored start
              to the round-off of the simulation itself. Applies only where that holds: no
              odd-index stiffness coefficient (k_h1, k_h3, k_alpha1, k_alpha3), no gust, a flat
              UVLM lattice, and initial h, h_dot, alpha_dot zero; otherwise both branches are
              simulated whatever this says. false simulates both.
          aero:
            $ref: "#/$defs/aero"
      dynamics:
        type: object
        additionalProperties: false
        description: Long runs for the 4 x 4 panel of Fig. 9 (time history, phase portrait, spectrum, Poincare section).
        properties:
          U:
            $ref: "#/$defs/speed_list"
            default: [24.0, 25.0, 26.0, 27.0]
          t_end:
            $ref: "#/$defs/end_time"
            default: 100.0
          aero:
            $ref: "#/$defs/aero"
      twins:
        type: object
        additionalProperties: false
        description: >-
          Twin runs for the separation growth of Fig. 10 and the Lyapunov sweep: a reference
          run and one whose initial plunge is larger by plunge_offset.
        properties:
          U:
            $ref: "#/$defs/speed_list"
            default: [27.0]
          plunge_offset:
            type: number
            exclusiveMinimum: 0
            maximum: 0.01
            default: 1.0e-6
            units: m
            description: Initial plunge offset d0 of the twin run (the paper's 1e-6).
          t_end:
            $ref: "#/$defs/end_time"
            default: 20.0
          aero:
            $ref: "#/$defs/aero"
      lyapunov:
        type: object
        additionalProperties: false
        description: >-
          Speeds of the largest Lyapunov exponent against U (beyond the paper; the twins'
          own speeds are included): at each, the slope of the separation of a twin pair of
          runs (offset and end time from sweeps.twins) and Benettin's renormalised-twin
          estimate (`python -m analysis lyapunov --model wing`, settings below, initial state
          of the upper branch). UVLM cost of one Benettin estimate: transient + 2 (10 +
          renormalisations) interval seconds of simulated time, plus the escape check's run
          to the window's end (transient + (10 + renormalisations) interval, shorter where
          it settles): at most 43 simulated s with the defaults, about 2.4 CPU s per
          simulated s at 24 m/s (measured, loaded machine).
        properties:
          U:
            $ref: "#/$defs/speed_grid"
            default: {start: 22.0, stop: 32.0, step: 1.0}
          benettin:
            type: object
            additionalProperties: false
            default: {transient: 5.0, interval: 0.1, renormalisations: 100, segments: 10}
            description: >-
              Benettin's method (analysis.wing.chaos.wing_lyapunov): the reference is marched
              `transient` s from the upper branch's initial state, the twin starts with its
              plunge larger by sweeps.twins.plunge_offset, and the whole twin state (wing,
              Hamming history, wake) is pulled back along the separation every `interval` s;
              10 renormalisations align the offset first, `renormalisations` are averaged, split
              into `segments` for the standard error.
            properties:
              transient:
                type: number
                minimum: 0
                maximum: 1000
                default: 5.0
                units: s
                description: Time marched before the twin is made (onto the attractor).
              interval:
                type: number
                exclusiveMinimum: 0
                maximum: 10
                default: 0.1
                units: s
                description: >-
                  Time between renormalisations (rounded to whole time steps); short enough
                  that the separation stays linear (exp(lambda interval) of order 1).
              renormalisations:
                type: integer
                minimum: 2
                maximum: 100000
                default: 100
                units: "1"
                description: >-
                  Renormalisations averaged (at least `segments`). 100 (10 s at the default
                  interval; 150 until issue 16), chosen by the measured standard error
                  (benchmarks/benettin_error.py, docs/performance.md "Issue 16: Floquet and
                  Benettin"): at 24 m/s (UVLM) 10 s give 2.24 +- 0.32 1/s, 15 s 2.06 +- 0.27,
                  20 s 2.00 +- 0.20 (SE ~ 1/sqrt(window)); the exponent moves by less than one
                  SE, it stays 7 SE above 0 (what the table reads: chaos or not), and the
                  estimate costs 26 % less (the two trajectories and the window's escape
                  check each 5 s shorter). The interval does not change the cost or, in the
                  linear regime, the exponent; the transient stays 5 s (at 24 m/s 1 s gave the
                  same within one SE; at other speeds a shorter one could average the growth
                  off the unstable equilibrium, not measured).
              segments:
                type: integer
                minimum: 2
                maximum: 1000
                default: 10
                units: "1"
                description: Consecutive segments whose spread gives the standard error.
      lifetimes:
        type: object
        additionalProperties: false
        description: >-
          Lifetimes of chaotic transients (issue 17; `python -m analysis lifetimes`,
          docs/analysis.md): at every speed where the coarse bifurcation sweep's upper-branch
          run is irregular (aperiodic, an aperiodic phase before a regular verdict, or no
          period found up to k_max; checkpoint plan_lifetimes) and at the speeds U, n_runs
          runs start from the aperiodic set (a seed run of seed_time s, plunge offsets up to
          spread), each stops once settled on another attractor or at horizon, and the
          escape times give the mean lifetime tau +- SE. Each speed is then a chaotic
          attractor (no escape within the horizon), transient chaos (tau) or regular, in the
          orbit diagram, the LLE(U) figure and R7. Cost per speed: at most seed_time +
          n_runs x horizon simulated seconds (runs that escape stop early). Measured in the
          full default of 2026-12-24 (docs/performance.md): 32-165 s of one core per speed
          (the most where no run escapes), 667 s for its 6 speeds (22-24 and 27 m/s) with
          Benettin on 3 survivors each, 27 % of the job time of that run's 21.5 minutes on 2
          cores (the 30 minutes of issue 16 hold with them); 8 runs of 40 s are a modest measurement (the
          SE of tau is at least tau/sqrt(escapes); a transient longer than 40 s reads as
          "no escape within 40 s"). For a measurement, n_runs 32 and horizon 100 cost up
          to about 2 core-hours per speed. No speeds (from_sweep false, U empty) switch it off.
        properties:
          from_sweep:
            type: boolean
            default: true
            units: "1"
            description: Measure at the coarse sweep's irregular upper-branch speeds (the checkpoint's plan).
          U:
            type: array
            items: {$ref: "#/$defs/speed"}
            default: [27.0]
            units: m s-1
            description: >-
              Speeds measured whatever the sweep found (the paper's chaos speed 27 m/s by
              default, for R7); may be empty.
          n_runs:
            type: integer
            minimum: 2
            maximum: 10000
            default: 8
            units: "1"
            description: Runs per speed, started from the aperiodic set.
          horizon:
            type: number
            exclusiveMinimum: 0
            maximum: 100000
            default: 40.0
            units: s
            description: Longest run after the start; a run still aperiodic then is censored (kept, not dropped).
          t0:
            type: number
            minimum: 0
            maximum: 100000
            default: 8.0
            units: s
            description: >-
              Start-up time: escapes before it are not fitted (the starts are still close
              together; 8 s is past the shortest transit measured on the strip model at 22
              m/s, docs/analysis.md); below horizon.
          seed_time:
            type: number
            exclusiveMinimum: 0
            maximum: 100000
            default: 10.0
            units: s
            description: Time the seed run marches from the upper branch's initial state onto the aperiodic motion.
          spread:
            type: number
            exclusiveMinimum: 0
            maximum: 0.1
            default: 1.0e-3
            units: m
            description: Largest plunge offset of a start from the seed state (uniform, seeded).
          seed:
            type: integer
            minimum: 0
            maximum: 4294967295
            default: 0
            units: "1"
            description: Seed of the start offsets (deterministic).
          survivors:
            type: integer
            minimum: 0
            maximum: 10000
            default: 3
            units: "1"
            description: >-
              Benettin's exponent on the survivors (issue 17 §3): measured on the first
              `survivors` runs, in run order, whose own record stayed aperiodic through the
              Benettin window (sweeps.lyapunov.benettin: (10 + renormalisations) x interval
              after the start, 11 s by default), with that section's interval,
              renormalisations and segments and no transient (the starts are on the aperiodic
              set). Each costs 2 x the window in simulated seconds (reference and twin); the
              mean over the survivors with its standard error goes into the lifetimes table,
              the LLE(U) figure and R7. At most n_runs; 0 switches it off. 3 gives a standard
              error from the spread of three trajectories for 66 simulated s per speed.
          aero:
            $ref: "#/$defs/aero"
      gust:
        type: object
        additionalProperties: false
        description: >-
          Gust runs on the upper branch (Figs. 13-16) and the jump map over U x amplitude
          (beyond the paper: did the gust move the wing to the other branch?). The gust's
          wavelength and front time are the run configuration's gust section. A run
          without gust is added at every speed, as the reference.
        properties:
          cases:
            type: array
            minItems: 1
            description: The paper's gust cases, one entry per speed.
            items:
              type: object
              additionalProperties: false
              required: [U, amplitudes]
              properties:
                U:
                  $ref: "#/$defs/speed"
                amplitudes:
                  $ref: "#/$defs/amplitude_list"
            default:
              - {U: 19.0, amplitudes: [0.05, 0.08, 0.10]}
              - {U: 21.0, amplitudes: [0.05, 0.10, 0.13]}
              - {U: 22.0, amplitudes: [0.05, 0.08, 0.10]}
              - {U: 24.0, amplitudes: [0.03, 0.05, 0.10]}
          jump_map:
            type: object
            additionalProperties: false
            required: [U, amplitudes]
            description: Grid of the gust jump map.
            properties:
              U:
                $ref: "#/$defs/speed_grid"
              amplitudes:
                $ref: "#/$defs/amplitude_list"
            default:
              U: [20.0, 21.0, 22.0, 23.0, 24.0]
              amplitudes: [0.03, 0.06, 0.09, 0.12, 0.15]
          t_end:
            $ref: "#/$defs/end_time"
            default: 20.0
          long_runs:
            type: object
            additionalProperties: false
            required: [U, t_end]
            description: >-
              Speeds next to a bifurcation, where the response settles slowly: there every gust
              outcome run (the cases', the jump map's and the no-gust reference) runs to this
              t_end, stopped once settled (sweeps.gust.settle_stop), so that R9 and R10 judge
              settled runs. Figs. 13-16 still draw runs of sweeps.gust.t_end of their own.
              Measured on the default (2026-12-24): at 19 m/s (U_s) the pitch decays at
              0.021 1/s and the no-gust run settles at 489 s; at 21 m/s (0.1 m/s past U_H) the
              LCO grows for about a minute and settles at 81 s. Each UVLM run at 19 m/s costs
              about 160 s of one core, at 21 m/s about 35 s: together about 1,000 s of job time
              in the full default (0.5 of its wall time on 2 cores); U = [] switches them off.
            properties:
              U:
                type: array
                items: {$ref: "#/$defs/speed"}
                units: m s-1
                description: Speeds (each one of the gust cases' or the jump map's); [] for none.
              t_end:
                $ref: "#/$defs/end_time"
            default:
              U: [19.0, 21.0]
              t_end: 600.0
          settle_stop:
            $ref: "#/$defs/settle_stop"
            default: true
          aero:
            $ref: "#/$defs/aero"
      stiffness:
        type: object
        additionalProperties: false
        description: Cubic pitch stiffness sweep (Figs. 17-19).
        properties:
          U:
            $ref: "#/$defs/speed_list"
            default: [22.0, 24.0]
          k_alpha2:
            description: Cubic pitch stiffness values, a list or an inclusive range {start, stop, step}.
            oneOf:
              - type: array
                minItems: 1
                items: {$ref: "../../solver/config.schema.yaml#/properties/k_alpha2"}
              - type: object
                additionalProperties: false
                required: [start, stop, step]
                properties:
                  start: {$ref: "../../solver/config.schema.yaml#/properties/k_alpha2"}
                  stop: {$ref: "../../solver/config.schema.yaml#/properties/k_alpha2"}
                  step: {type: number, exclusiveMinimum: 0, maximum: 1.0e+12, units: N m rad-3}
            default: [100.0, 250.0, 500.0, 750.0, 1000.0, 1500.0, 2000.0]
          t_end:
            $ref: "#/$defs/end_time"
            default: 20.0
          settle_stop:
            $ref: "#/$defs/settle_stop"
            default: true
          aero:
            $ref: "#/$defs/aero"
      wake:
        type: object
        additionalProperties: false
        description: >-
          UVLM runs (always aero = uvlm) whose final wake is drawn in Fig. 3: one below the
          Hopf speed (static deflection), one above (oscillating).
        properties:
          U:
            $ref: "#/$defs/speed_list"
            default: [20.0, 24.0]
          t_end:
            $ref: "#/$defs/end_time"
            default: 10.0
      equilibria:
        type: object
        additionalProperties: false
        description: >-
          Speeds of the static equilibria and their linear stability (issue 5's
          `python -m analysis equilibria`, with the bifurcation sweep's aerodynamic model):
          the unstable branches of Fig. 7 and the stability column of the reproduction table.
          Each speed costs one or two eigenvalue problems of the coupled one-step map.
          A bifurcation is located only where two neighbouring speeds bracket it: the
          default puts 20 m/s between the pitchfork (19.0) and the Hopf (20.90) and goes past
          the bifurcation sweep to 39 m/s for the restabilisation (37.57); with a spacing of
          2 m/s from 15 to 33 neither the Hopf nor the restabilisation is bracketed.
        properties:
          U:
            $ref: "#/$defs/speed_grid"
            default: [15.0, 17.0, 19.0, 20.0, 21.0, 23.0, 25.0, 27.0, 29.0, 31.0, 33.0, 36.0, 39.0]
          locate:
            type: boolean
            default: true
            units: "1"
            description: >-
              Refine each bifurcation speed that the grid brackets (pitchfork of the
              coupled map, trivial-branch flutter, the Hopf of the static branches and their
              restabilisation) by bisection on the eigenvalues to 0.01 m/s
              (`python -m analysis equilibria --locate`); the reproduction table and Fig. 7
              then use these speeds instead of the grid's brackets. Costs about 8 more
              spectra per speed located.
      period_doubling:
        type: object
        additionalProperties: false
        description: >-
          Period-doubling speeds of the LCO branch by the stability machinery (issue 5):
          for each entry, the periodic orbit at U (found by time marching from
          alpha0 = 0.01 rad for `transient` s, then Newton-Picard shooting over `returns`
          section returns) is continued in U and the
          speed in [low, high] where a Floquet multiplier crosses -1 is located to tol
          (`python -m analysis floquet --system wing --pd LOW HIGH`). The reproduction
          table's R6 stability column lists them in order of speed (first: period 2, second:
          period 4). An empty list skips it. Default: the UVLM's first doubling (period-1
          orbit) and its second (the period-2 orbit, marched 30 s at 21.9 m/s and followed
          in 0.1 m/s steps). UVLM cost: about 6-7 min of CPU for the first entry (measured
          with issue 16's secant starts, Rayleigh-Ritz multipliers and orbit tolerance 1e-5,
          docs/performance.md; 43 min before), the second not re-measured (60 min before).
        properties:
          orbits:
            type: array
            default:
              - {U: 21.5, low: 21.3, high: 21.7, continue_to: 24.0}
              - {U: 21.9, low: 22.0, high: 22.4, returns: 2, transient: 30.0, grid: [22.1, 22.2, 22.3]}
            units: m s-1
            items:
              type: object
              additionalProperties: false
              required: [U, low, high]
              properties:
                U: {$ref: "#/$defs/speed"}
                low: {$ref: "#/$defs/speed"}
                high: {$ref: "#/$defs/speed"}
                returns:
                  type: integer
                  minimum: 1
                  maximum: 8
                  default: 1
                  units: "1"
                  description: >-
                    Section returns per period of the orbit (1: the LCO; 2: the period-2 orbit
                    born at the first doubling, whose own doubling is the second).
                transient:
                  type: number
                  minimum: 0
                  maximum: 1000
                  default: 8.0
                  units: s
                  description: >-
                    Time marched from alpha0 = 0.01 rad before shooting; long enough to leave
                    an unstable shorter orbit (a period-2 orbit just past the first doubling
                    needs about 30 s at the UVLM's rates).
                grid:
                  type: array
                  items: {$ref: "#/$defs/speed"}
                  units: m s-1
                  description: >-
                    Speeds inside [low, high] that the continuation passes through first, in
                    order, until the multiplier has passed -1 (optional; default none: Brent
                    from the two ends). Shorter continuation steps for an orbit that changes
                    fast with U.
                switch_at:
                  $ref: "#/$defs/speed"
                  description: >-
                    Branch switching (optional): the period-1 orbit found at U is continued to
                    this speed, which must lie past its period doubling, and the period-2 orbit
                    born there is found from it displaced along the eigenvector of its -1
                    multiplier (`floquet --switch-at`); [low, high] then brackets the period-2
                    orbit's own doubling, the second. Leave returns at 1. Unlike a start from
                    alpha0 (returns 2), it cannot fall onto the period-1 orbit traversed twice.
                continue_to:
                  $ref: "#/$defs/speed"
                  description: >-
                    Continue the period-1 orbit's branch past its doubling to this speed (optional;
                    returns 1, no switch_at): the orbit there, stable or not, with its Floquet
                    multipliers and extremes, under `continued` in the JSON (`floquet
                    --continue-to`). The default continues to 24 m/s for R5: the paper's
                    period-1 LCO about the branch there. About 160 s of one core with the UVLM
                    (21.5 to 24 m/s in five steps, one of them halved; the full default of
                    2026-12-24).
          tol:
            type: number
            exclusiveMinimum: 0
            maximum: 1
            default: 0.01
            units: m s-1
            description: Width of the final speed bracket of each period doubling.
          aero:
            $ref: "#/$defs/aero"
      sensitivity:
        type: object
        additionalProperties: false
        description: >-
          The readings study (issue 14), the `sensitivity` target only (`snakemake --cores 2
          sensitivity`), not part of `all`: every reading of the readings file for each of its
          models that is listed here, one job each (`python -m analysis sensitivity-reading`), then
          results/analysis/sensitivity.nc, results/sensitivity.md and results/figures/sensitivity.png
          (`python -m analysis sensitivity`). Cost: about 6 s of CPU per strip reading; the UVLM's
          is in docs/fidelity.md.
        properties:
          readings:
            type: string
            default: config/readings.yaml
            description: "The readings file (schema analysis/readings.schema.yaml)."
          models:
            type: array
            minItems: 1
            default: [strip, uvlm]
            description: "Aerodynamic models to run the readings for (a reading runs for those of its own models that are listed)."
            items: {enum: [uvlm, strip]}
      basins:
        type: object
        additionalProperties: false
        description: >-
          Basin maps (issue 8), the `basins` target only (`snakemake --cores 2 basins`), not
          part of `all`: at each speed, one run from every initial pitch x initial plunge of
          the grid, rates zero, each stopped early once settled (numerics.settle_stop; the
          rule is in solver/settling.py, its tolerances in config/config.yaml). Cost: about
          len(U) x len(alpha0) x len(h0) runs of at most t_end; with the UVLM about 2-3 s of
          wall time per simulated second at 24-32 m/s on one core (docs/performance.md).
        properties:
          U:
            $ref: "#/$defs/speed_list"
            default: [24.0, 27.0, 30.0, 32.0]
          alpha0:
            description: Initial pitch values (rad), a list or an inclusive range {start, stop, step}.
            units: rad
            oneOf:
              - type: array
                minItems: 1
                items: {$ref: "../../solver/config.schema.yaml#/properties/initial_state/properties/alpha"}
              - type: object
                additionalProperties: false
                required: [start, stop, step]
                properties:
                  start: {$ref: "../../solver/config.schema.yaml#/properties/initial_state/properties/alpha"}
                  stop: {$ref: "../../solver/config.schema.yaml#/properties/initial_state/properties/alpha"}
                  step: {type: number, exclusiveMinimum: 0, maximum: 3.2, units: rad}
            default: {start: -0.3, stop: 0.3, step: 0.06}
          h0:
            description: Initial plunge values (m, positive down), a list or an inclusive range {start, stop, step}.
            units: m
            oneOf:
              - type: array
                minItems: 1
                items: {$ref: "../../solver/config.schema.yaml#/properties/initial_state/properties/h"}
              - type: object
                additionalProperties: false
                required: [start, stop, step]
                properties:
                  start: {$ref: "../../solver/config.schema.yaml#/properties/initial_state/properties/h"}
                  stop: {$ref: "../../solver/config.schema.yaml#/properties/initial_state/properties/h"}
                  step: {type: number, exclusiveMinimum: 0, maximum: 20, units: m}
            default: {start: -0.04, stop: 0.04, step: 0.008}
          t_end:
            $ref: "#/$defs/end_time"
            default: 20.0
            description: Longest run (s); runs that settle earlier stop there.
          match_tol:
            type: number
            exclusiveMinimum: 0
            maximum: 0.5
            default: 0.02
            units: "1"
            description: >-
              Two runs with the same label are one attractor when their settled Poincare
              points agree within this fraction of the speed's range (analysis.wing.basins).
          aero:
            $ref: "#/$defs/aero"
      polar:
        type: object
        additionalProperties: false
        description: Steady UVLM polar of Fig. 4 (python -m solver polar).
        properties:
          aspect_ratio:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 1.7
            units: "1"
            description: Span / chord of the wing.
          camber:
            $ref: "../../solver/config.schema.yaml#/properties/lattice/properties/camber"
            default: NACA23012
          n_chord:
            $ref: "../../solver/config.schema.yaml#/properties/lattice/properties/n_chord"
            default: 8
          n_span:
            $ref: "../../solver/config.schema.yaml#/properties/lattice/properties/n_span"
            default: 32
          alpha_deg:
            type: array
            minItems: 1
            items: {type: number, minimum: -30, maximum: 30}
            default: [0.0, 1.0, 2.0, 3.0, 4.0, 5.0, 6.0, 7.0, 8.0]
            units: deg
            description: Angles of attack.
      heave:
        type: object
        additionalProperties: false
        description: Plunging-wing UVLM runs of Fig. 5 (python -m solver prescribed).
        properties:
          aspect_ratio:
            type: number
            exclusiveMinimum: 0
            maximum: 1000
            default: 4.0
            units: "1"
            description: Span / chord of the wing.
          n_chord:
            $ref: "../../solver/config.schema.yaml#/properties/lattice/properties/n_chord"
            default: 4
          n_span:
            $ref: "../../solver/config.schema.yaml#/properties/lattice/properties/n_span"
            default: 13
          alpha_deg:
            type: number
            minimum: -30
            maximum: 30
            default: 5.0
            units: deg
            description: Mean angle of attack.
          plunge_amplitude:
            type: number
            exclusiveMinimum: 0
            maximum: 10
            default: 0.1
            units: "1"
            description: Plunge amplitude as a fraction of the chord.
          reduced_frequencies:
            type: array
            minItems: 1
            items: {type: number, exclusiveMinimum: 0, maximum: 10}
            default: [0.1, 0.3, 0.5]
            units: "1"
            description: Reduced frequencies k = omega c / (2 U).
          periods:
            type: integer
            minimum: 1
            maximum: 100
            default: 2
            units: "1"
            description: Periods run; the last one is drawn.
  # -------------------------------------------------------------- reproduction
  reproduction:
    type: object
    additionalProperties: false
    description: >-
      The reproduction table (results/reproduction.md, `python -m analysis reproduce`):
      this run's reading and, beside it, other readings' tables (issue 14 §3).
    properties:
      label:
        type: string
        minLength: 1
        maxLength: 40
        default: as-read
        units: "1"
        description: >-
          Name of this run's reading in the table's column titles (for the calibrated
          reading: --config 'reproduction={"label": "calibrated", "compare": {}}'; the
          calibrated file itself holds run-configuration keys only, so that python -m solver
          takes it too).
      compare:
        type: object
        additionalProperties: {type: string, minLength: 1}
        default: {}
        units: "1"
        description: >-
          Other readings to show side by side: label -> the results/reproduction.csv of that
          reading's own full run (for example {calibrated: ../calibrated/results/reproduction.csv},
          a second clone run with --configfile config/calibrated.yaml). Each adds that
          reading's time-marching and stability columns to results/reproduction.md, row by row;
          this run's CSV stays its own. Empty: this run only.
  # -------------------------------------------------------------- figures
  figures:
    type: object
    additionalProperties: false
    description: Which runs the figures draw (speeds must be points of the named sweep).
    properties:
      time_history_U:
        $ref: "#/$defs/speed_list"
        default: [18.0, 20.0, 22.0, 24.0]
        description: Speeds of Fig. 6 (bifurcation sweep points, upper branch).
      lco_U:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/$defs/speed"}
        default: [18.0, 25.0]
        description: Speed range [low, high] of Fig. 8 (LCO peak amplitudes).
      decay_U:
        $ref: "#/$defs/speed"
        default: 32.0
        description: Speed of Fig. 11 (a bifurcation sweep point).
      stiffness_history_U:
        $ref: "#/$defs/speed"
        default: 22.0
        description: Speed of Fig. 17 (a stiffness sweep speed).
      dpi:
        type: integer
        minimum: 50
        maximum: 600
        default: 150
        units: "1"
        description: Resolution of the PNG figures (the PDFs are vector graphics).
$defs:
  settle_stop:
    type: boolean
    default: true
    units: "1"
    description: >-
      Stop this sweep's runs once settled (numerics.settle_stop, solver/settling.py: a tolerance ten
      times tighter than the analysis' tolerance, ten orbits repeating, so the shortened record
      classifies as the full one; a gust run not before settle_min_time after the gust has
      passed). The runs a figure draws as a time history (figures.time_history_U,
      decay_U, the gust cases, stiffness_history_U), the twins and the dynamics runs keep
      their full length (workflow.sweeps.Sweeps.full_length_runs); a run two sweeps share
      stops only when both allow it. false: every run to its t_end.
  speed:
    $ref: "../../solver/config.schema.yaml#/properties/U"
  end_time:
    $ref: "../../solver/config.schema.yaml#/properties/t_end"
  aero:
    $ref: "../../solver/config.schema.yaml#/properties/aero"
    description: Aerodynamic model of this sweep's runs (default the run configuration's aero).
  speed_list:
    type: array
    minItems: 1
    items: {$ref: "#/$defs/speed"}
    units: m s-1
  speed_grid:
    description: Speeds, a list or an inclusive range {start, stop, step}.
    units: m s-1
    oneOf:
      - $ref: "#/$defs/speed_list"
      - type: object
        additionalProperties: false
        required: [start, stop, step]
        properties:
          start: {$ref: "#/$defs/speed"}
          stop: {$ref: "#/$defs/speed"}
          step: {type: number, exclusiveMinimum: 0, maximum: 100, units: m s-1}
  amplitude_list:
    type: array
    minItems: 1
    items: {$ref: "../../solver/config.schema.yaml#/properties/gust/properties/amplitude"}
    units: "1"
