$schema: "https://json-schema.org/draft/2020-12/schema"
title: Workflow settings of the wingflutter pipeline (sweeps, analysis, batching, figures)
description: >-
  The keys that the Snakemake workflow adds to the run configuration, which itself is
  declared in solver/config.schema.yaml (config/config.yaml, the base of every run); a value
  that stands for a solver quantity references the solver's declaration with $ref, so its
  unit and valid range are the solver's. Defaults are config/workflow.yaml (a test keeps the
  two equal), and every leaf carries a `units` annotation (CF style, "1" for none).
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
          Runs of a sweep simulated one after the other in one job (one process, one scheduler
          job): 1 writes results/runs/AERO/NAME.nc per job; above 1, runs with the same model
          and end time are grouped about that many per job into
          results/runs/AERO/batch~ID/NAME.nc, cut where a run's name hashes to 0 modulo
          runs_per_job so that a grid point added or removed regroups only its own batch. Above
          1 pays for short runs, whose process start-up or scheduler latency would otherwise
          dominate. Above 1 it replaces min_job_seconds (batches by count, not by price).
      min_job_seconds:
        type: number
        minimum: 0
        maximum: 3600
        default: 30.0
        units: s
        description: >-
          Batches by price (with runs_per_job 1): runs of a sweep with the same model and end
          time share jobs, results/runs/AERO/batch~ID/NAME.nc, so that no job is priced below
          this; a run is priced at its steps x seconds per step (workflow/sweeps.py
          SECONDS_PER_STEP; a run that stops once settled at its full length), and a run priced
          at this or more is a job of its own, results/runs/AERO/NAME.nc. The cuts are
          content-defined: a grid point added or removed regroups its own batch and at most the
          next. 0 = off (one job per run). 30 s puts at least two of the default's 20 s UVLM
          runs (priced 9 to 20 s) in a job; on the default plan the batched runs share about
          2.9 CPU s of process start-up among 6.3 runs a job on average (docs/studies/startup.md).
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
      The grids of runs: every run takes the run configuration (config/config.yaml) and changes
      only the keys named here, on the branch of the sign of its initial pitch (sweeps other
      than the bifurcation sweep: the upper branch, +). A run several sweeps need is simulated
      once (its file name holds everything that varies, floats rounded to 10 significant
      digits).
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
              Tolerance (m/s) to which the refinement locates a regime boundary: each interval
              of neighbouring coarse speeds whose responses differ is bisected on the grid U0 +
              j refine_step, one checkpoint round at a time, until the differing neighbours are
              adjacent grid points (analysis.paper.reproduction.refinement_plan). 0 switches the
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
              Make each lower-branch run as the mirror image (h, alpha) -> (-h, -alpha) of its
              upper-branch twin (python -m solver mirror) instead of simulating it, which halves
              the sweep's cost and is exact to round-off because the equations are odd in the
              state. It applies only where that holds (no odd-index stiffness coefficient, no
              gust, a flat UVLM lattice, initial h, h_dot, alpha_dot zero); false simulates both
              branches.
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
          Speeds of the largest Lyapunov exponent against U (beyond the paper; the twins' own
          speeds are included): at each, the slope of the separation of a twin pair of runs
          (offset and end time from sweeps.twins) and Benettin's renormalised-twin estimate
          (`python -m analysis lyapunov --model wing`, settings below, initial state of the
          upper branch). One Benettin estimate simulates transient + 2 (10 + renormalisations)
          interval seconds plus the escape check's run to the window's end (its cost:
          docs/performance.md).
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
                  Renormalisations averaged (at least `segments`). Default 100 (10 s at the
                  default interval): the standard error it gives keeps the exponent well clear
                  of 0, which is what the table reads (benchmarks/benettin_error.py,
                  docs/performance.md). The lifetimes' survivors read it too, and need it: at
                  22.5 m/s their exponent is 0.411 +- 0.029 1/s with 100 and -0.046 +- 0.10
                  with 40 (benchmarks/survivor_window.py, docs/studies/analysis-cost.md).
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
          Lifetimes of chaotic transients (`python -m analysis lifetimes`, docs/chaos.md): at
          each speed where the coarse sweep's upper-branch run is irregular, and at the speeds
          U, n_runs runs start from the aperiodic set and stop once settled or at horizon, and
          their escape times give the mean lifetime tau +- SE (chaotic attractor, transient
          chaos or regular in the orbit diagram, the LLE(U) figure and R7). Each speed costs at
          most seed_time + n_runs x horizon simulated seconds (docs/performance.md); no speeds
          (from_sweep false, U empty) switch it off.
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
            default: 4
            units: "1"
            description: >-
              Runs per speed, started from the aperiodic set. Where none escapes, the 95 % lower
              bound of the mean lifetime is n_runs (horizon - t0) / 3; 4 runs of 40 s put it at
              42.7 s, past the sweep's longest runs (sweeps.bifurcation.extended_t_end), the
              fewest that do at that horizon. The first 4 of 8 runs are these very runs (the
              offsets are drawn in sequence), and at the default's 6 speeds they give the same
              verdicts as all 8 (docs/studies/analysis-cost.md).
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
              m/s, docs/chaos.md); below horizon.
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
              Benettin's exponent on the survivors: on the first `survivors` runs, in run order,
              whose record stayed aperiodic through the Benettin window
              (sweeps.lyapunov.benettin, no transient), averaged with its standard error into
              the lifetimes table, the LLE(U) figure and R7. At most n_runs, 0 switches it off;
              3 is the fewest that give a standard error from the spread of trajectories.
          aero:
            $ref: "#/$defs/aero"
      gust:
        type: object
        additionalProperties: false
        description: >-
          Gust runs on the upper branch (Figs. 13-16) and the jump map over U x amplitude
          (beyond the paper: whether the gust moves the wing to the other branch), with a
          no-gust reference run at every speed. The gust's wavelength and front time are the run
          configuration's gust section.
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
              t_end (s), stopped once settled, so that R9 and R10 judge settled runs while Figs.
              13-16 draw runs of sweeps.gust.t_end. U = [] switches them off (their cost:
              docs/performance.md).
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
          Speeds (m/s) of the static equilibria and their linear stability (`python -m analysis
          equilibria`, with the bifurcation sweep's aerodynamic model): the unstable branches of
          Fig. 7 and the stability column of the reproduction table. A bifurcation is located
          only where two neighbouring speeds bracket it, so the default puts 20 m/s between the
          pitchfork (19.0) and the Hopf (20.90) and reaches 39 m/s past the restabilisation
          (37.57).
        properties:
          U:
            $ref: "#/$defs/speed_grid"
            default: [15.0, 17.0, 19.0, 20.0, 21.0, 23.0, 25.0, 27.0, 29.0, 31.0, 33.0, 36.0, 39.0]
          locate:
            type: boolean
            default: true
            units: "1"
            description: >-
              Refine each bifurcation speed that the grid brackets (pitchfork, trivial-branch
              flutter, the static branches' Hopf and restabilisation) by bisection on the
              eigenvalues to 0.01 m/s (`python -m analysis equilibria --locate`), for the
              reproduction table and Fig. 7. On by default because the grid's brackets are up to 3
              m/s wide, for about 8 more spectra per speed located.
      period_doubling:
        type: object
        additionalProperties: false
        description: >-
          Period-doubling speeds of the LCO branch: for each entry the periodic orbit at U
          (marched from alpha0 = 0.01 rad for `transient` s, then Newton-Picard shooting over
          `returns` section returns) is continued in U and the speed in [low, high] where a
          Floquet multiplier crosses -1 is located to tol (`python -m analysis floquet --system
          wing --pd LOW HIGH`), for R6 in order of speed. The default holds the UVLM's first
          doubling (period-1 orbit) and its second (the period-2 orbit, marched 30 s at 21.9
          m/s); an empty list skips it.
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
                    Branch switching (optional): the period-1 orbit is continued to this speed
                    (m/s), past its doubling, and the period-2 orbit born there is found from it
                    displaced along the eigenvector of its -1 multiplier (`floquet
                    --switch-at`), so that [low, high] brackets the second doubling. Leave
                    returns at 1: unlike a start from alpha0 (returns 2), it cannot fall onto
                    the period-1 orbit traversed twice.
                continue_to:
                  $ref: "#/$defs/speed"
                  description: >-
                    Continue the period-1 orbit's branch past its doubling to this speed (m/s;
                    optional, returns 1, no switch_at): the orbit there, stable or not, with its
                    Floquet multipliers and extremes, under `continued` in the JSON (`floquet
                    --continue-to`). The default, 24 m/s, gives R5: the paper's period-1 LCO
                    about the branch there.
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
          The readings study, the `sensitivity` target only (`snakemake --cores 2
          sensitivity`), not part of `all`: every reading of the readings file for each of its
          models that is listed here, one job each (`python -m analysis sensitivity-reading`), then
          results/analysis/sensitivity.nc, results/sensitivity.md and results/figures/sensitivity.png
          (`python -m analysis sensitivity`). Its cost: docs/fidelity.md.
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
          Basin maps, the `basins` target only (`snakemake --cores 2 basins`), not
          part of `all`: at each speed, one run from every initial pitch x initial plunge of
          the grid, rates zero, each stopped early once settled (numerics.settle_stop; the
          rule is in solver/settling.py, its tolerances in config/config.yaml). The speeds
          are also a sweep: analysis.wing.basins.follow_attractors follows each attractor's
          share of the starts from speed to speed, so neighbouring speeds must be close enough
          for an attractor's features to change by less than half (docs/basins.md). Cost:
          len(U) x len(alpha0) x len(h0) runs of at most t_end (docs/basins.md, Cost).
        properties:
          U:
            $ref: "#/$defs/speed_list"
            default: [22.0, 24.0, 26.0, 28.0, 30.0, 32.0]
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
            default: {start: -0.3, stop: 0.3, step: 0.15}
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
            default: {start: -0.04, stop: 0.04, step: 0.02}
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
      this run's reading and, beside it, other readings' tables.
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
          Other readings shown side by side: label -> the results/reproduction.csv of that
          reading's own full run (e.g. {calibrated: ../calibrated/results/reproduction.csv}),
          each adding its time-marching and stability columns to results/reproduction.md while
          this run's CSV stays its own. Empty: this run only.
  # -------------------------------------------------------------- continuation
  continuation:
    type: object
    additionalProperties: false
    description: >-
      Two-parameter bifurcation curves in the plane (U, p), the `continuation` target only
      (`snakemake --cores 2 continuation`), not part of `all`: for every parameter, model and
      kind, one job (`python -m analysis curve`) writes
      results/analysis/curves/PARAMETER/KIND-MODEL.nc, and per model the large LCO's branch;
      then one figure per parameter
      (results/figures/curves-PARAMETER.png) and the codim-2 points with the paper's speeds'
      crossings (results/analysis/curves/points.json). Study and costs: docs/studies/curves.md.
    properties:
      models:
        type: array
        minItems: 1
        items: {enum: [strip, uvlm]}
        default: [strip]
        units: "1"
        description: Aerodynamic models the curves are computed for.
      kinds:
        type: array
        minItems: 1
        items: {enum: [pitchfork, hopf, restabilisation, doubling]}
        default: [pitchfork, hopf, restabilisation, doubling]
        units: "1"
        description: >-
          Curves computed: the pitchfork (a real eigenvalue of the trivial branch through 0),
          the Hopf of the static branches, their restabilisation, and the small LCO's first
          period doubling (which needs the Hopf curve and is computed with it).
      hold_divergence_speed:
        oneOf:
          - {$ref: "#/$defs/speed"}
          - {type: "null"}
        default: 19.0
        units: m s-1
        description: >-
          Static divergence speed kept at every point by recalibrating x_ea (the readings
          study's rule: R1 holds and the curve shows what comes after it); null keeps the
          configured x_ea.
      width:
        type: number
        exclusiveMinimum: 0
        maximum: 10
        default: 0.5
        units: m s-1
        description: Half-width of the bracket about each point's predicted speed.
      tol:
        type: number
        exclusiveMinimum: 0
        maximum: 1
        default: 0.01
        units: m s-1
        description: Bracket width to which each point's speed is located.
      start:
        type: object
        additionalProperties: false
        default:
          strip: {pitchfork: 19.0, hopf: 20.12, restabilisation: 40.54}
          uvlm: {pitchfork: 19.0, hopf: 20.9, restabilisation: 37.58}
        units: m s-1
        description: >-
          Speed guess of each curve's first point, per model: the located speed lies within
          9 x width of it (the widest bracket tried).
        properties:
          strip: {$ref: "#/$defs/curve_start"}
          uvlm: {$ref: "#/$defs/curve_start"}
      parameters:
        type: object
        minProperties: 1
        propertyNames:
          enum: [rho, chord, span, x_alpha, m_wing, m_total, I_alpha, c_h, c_alpha, k_h0, k_h1, k_h2, k_h3, k_h4,
                 k_alpha0, k_alpha1, k_alpha2, k_alpha3, k_alpha4]
        additionalProperties:
          type: array
          minItems: 2
          items: {type: number}
        default:
          k_alpha2: [250.0, 500.0, 1000.0, 2000.0, 4000.0]
          rho: [1.225, 1.1, 1.0, 0.9, 0.8, 0.7, 0.6125]
          x_alpha: [0.331, 0.3, 0.25, 0.2, 0.15, 0.1]
          m_total: [12.387, 10.0, 8.0, 6.0, 4.0, 2.049]
        units: "1"
        description: >-
          The curves' second parameter (a numeric top-level key of the run configuration, in
          its own unit) -> its values, in increasing or decreasing order, the first near where
          `start` holds; each value must lie in the key's valid range (checked by the job before
          any work).
      large_lco:
        type: array
        minItems: 2
        maxItems: 2
        items: {$ref: "#/$defs/speed"}
        default: [38.0, 5.0]
        units: m s-1
        description: >-
          The large symmetric LCO's bifurcation diagram of the default wing, per model: marched
          to at the first speed (from a pitch of 0.3 rad) and followed by pseudo-arclength
          continuation (`python -m analysis continue`) towards the second, through its fold and
          back, until U leaves the interval: results/analysis/curves/large-lco-MODEL.nc.
      symmetric_lco:
        type: object
        additionalProperties: false
        default: {start: 9.0, low: 5.0, high: 38.0, switch_points: 30}
        units: m s-1
        description: >-
          The strip wing (odd in its whole state) has its large LCO also continued as a symmetric
          orbit, x(t + T/2) = -x(t), on the reflected half-period map (`python -m analysis
          continue --symmetric`): marched to at `start` (from a pitch of 0.3 rad), followed down
          through its fold and up its unstable partner until U leaves [low, high]
          (results/analysis/curves/symmetric-lco-strip.nc); the asymmetric orbits of its first
          symmetry-breaking pitchfork are followed for `switch_points` points
          (results/analysis/curves/pitchfork-orbits-strip.nc).
        properties:
          start: {$ref: "#/$defs/speed"}
          low: {$ref: "#/$defs/speed"}
          high: {$ref: "#/$defs/speed"}
          switch_points: {type: integer, minimum: 2, units: "1"}
      small_lco:
        type: object
        additionalProperties: false
        default:
          strip: [18.6, 21.0]
          uvlm: [21.0, 22.0]
        units: m s-1
        description: >-
          Per model, the small LCO about the upper static branch: marched to at the first speed
          (from a pitch of 0.01 rad) and followed towards the second through its period
          doublings (`python -m analysis continue`): results/analysis/curves/small-lco-MODEL.nc.
          The first speed must be one where the march settles on a period-1 orbit (below the
          first doubling, above the Hopf).
        properties:
          strip: {$ref: "#/$defs/speed_pair"}
          uvlm: {$ref: "#/$defs/speed_pair"}
      diagram_sweep:
        type: boolean
        default: true
        units: "1"
        description: >-
          The bifurcation diagram of the sweeps' model (results/figures/bifurcation-diagram-MODEL.png)
          also draws the default target's sweep (bifurcation.nc) and doublings and takes its
          equilibria.nc, which the continuation target then needs; false: every model's diagram
          from its own static branches and continued orbits only.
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
      Stop this sweep's runs once settled (numerics.settle_stop, solver/settling.py), so that
      the shortened record classifies as the full one; the runs a figure draws as a time
      history, the twins and the dynamics runs keep their full length
      (workflow.sweeps.Sweeps.full_length_runs). A run two sweeps share stops only when both
      allow it; false runs every run to its t_end.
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
  speed_pair:
    description: Two speeds, the first the start.
    type: array
    minItems: 2
    maxItems: 2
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
  curve_start:
    type: object
    additionalProperties: false
    required: [pitchfork, hopf, restabilisation]
    units: m s-1
    properties:
      pitchfork: {$ref: "#/$defs/speed"}
      hopf: {$ref: "#/$defs/speed"}
      restabilisation: {$ref: "#/$defs/speed"}
  amplitude_list:
    type: array
    minItems: 1
    items: {$ref: "../../solver/config.schema.yaml#/properties/gust/properties/amplitude"}
    units: "1"
