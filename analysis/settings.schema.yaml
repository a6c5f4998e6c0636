$schema: "https://json-schema.org/draft/2020-12/schema"
$id: "urn:wingflutter:analysis-settings.schema.yaml"
title: Settings of the response analysis (analysis.settings.AnalysisSettings)
description: >-
  Every threshold the classification of a run uses, with its type, unit (the `units`
  annotation, CF style, "1" for none), default, valid range and the reason for its default,
  declared only here: analysis.settings validates AnalysisSettings from it, `python -m
  analysis ... --set NAME=VALUE` changes them and the workflow schema's `analysis` section
  refers to it ($ref). A summary dataset records every value in its attributes
  (AnalysisSettings.as_dict).
type: object
additionalProperties: false
properties:
  transient:
    type: number
    minimum: 0
    maximum: 100000
    default: 0.0
    units: s
    description: >-
      Time (s) cut from the start of every run before anything is measured, at most the solver
      schema's t_end maximum. Default 0 because the automatic settling detection finds where the
      response is settled inside what is left; a positive cut saves work and removes start-up
      transients that happen to look regular.
  section_variable:
    type: string
    minLength: 1
    default: alpha_dot
    units: "1"
    description: The variable whose level crossings make the Poincare section (alpha_dot = 0 gives pitch extrema, as in the paper).
  section_direction:
    type: integer
    enum: [-1, 0, 1]
    default: -1
    units: "1"
    description: Crossing direction of the section variable (-1 downwards, i.e. pitch maxima; +1 upwards; 0 both).
  section_level:
    type: number
    default: 0.0
    units: "1"
    description: Level of the section variable at the section (its own unit; alpha_dot = 0 rad/s).
  section_state:
    type: array
    items: {type: string, minLength: 1}
    minItems: 1
    default: [alpha, h, h_dot]
    units: "1"
    description: Variables recorded at each crossing and compared by the periodicity test.
  recurrence_rel_tol:
    type: number
    exclusiveMinimum: 0
    maximum: 0.5
    default: 0.001
    units: "1"
    description: >-
      Tolerance of |P(i+k) - P(i)| per section variable, as a fraction of that variable's
      peak-to-peak range over the analysed record. Hermite location errors (O(dt^4), ~1e-8
      relative at 100 samples per cycle) are far below it; the splitting of a newly
      period-doubled branch grows like sqrt(U - U_pd), so 1e-3 of the amplitude is resolved
      within ~1e-6 relative of the bifurcation, and each further doubling shrinks the
      splitting by Feigenbaum's 2.5, so periods up to ~64 stay above it.
  k_max:
    type: integer
    minimum: 1
    maximum: 1024
    default: 64
    units: "1"
    description: Largest period k tested in the Poincare map; 64 because the section tolerance resolves periods up to about 64 (recurrence_rel_tol).
  min_cycles:
    type: integer
    minimum: 2
    maximum: 100
    default: 4
    units: "1"
    description: >-
      A period-k claim needs the settled section points to cover at least this many
      repetitions of the k-cycle (so k = 1 needs 4 points, k = 64 needs 256).
  min_points:
    type: integer
    minimum: 3
    maximum: 10000
    default: 8
    units: "1"
    description: Fewest settled section points for any oscillatory classification.
  fixed_point_rel_tol:
    type: number
    exclusiveMinimum: 0
    maximum: 0.5
    default: 0.001
    units: "1"
    description: >-
      The response is a fixed point when, over the final window, every section state
      variable moves by less than this fraction of its largest excursion from its final
      value over the analysed record (a decaying transient has fallen 1000-fold).
  fixed_point_window:
    type: number
    exclusiveMinimum: 0
    maximum: 1
    default: 0.2
    units: "1"
    description: >-
      Final fraction of the analysed record used by the fixed-point test. Inside the band
      the residual motion must also be dying out (its late half moving less than 0.95 of
      its early half), so a small limit cycle is not called a fixed point.
  fixed_point_floor:
    type: number
    minimum: 0
    maximum: 0.5
    default: 1.0e-6
    units: "1"
    description: >-
      Residual motion below this fraction of the excursion is numerical noise (corrector
      tolerance, wake truncation) and counts as a fixed point, decaying or not. Must be
      below fixed_point_rel_tol.
  stationarity_windows:
    type: integer
    minimum: 3
    maximum: 1000
    default: 8
    units: "1"
    description: >-
      Non-periodic section points are split into this many consecutive windows; the
      response is settled from the first window whose mean and every later window's agree
      with the last window's within stationarity_z standard errors plus the recurrence
      tolerance (the running mean stops drifting).
  stationarity_z:
    type: number
    exclusiveMinimum: 0
    maximum: 100
    default: 4.0
    units: "1"
    description: Standard errors allowed between window means (chaotic points are correlated, so a generous 4 rather than 2).
  zero_one_min_points:
    type: integer
    minimum: 50
    maximum: 1000000000
    default: 200
    units: "1"
    description: >-
      Fewest settled section points for the 0-1 test of chaos. On the Rossler attractor K
      is already > 0.98 with 256 points; below ~100 the correlation is too noisy.
  zero_one_threshold:
    type: number
    exclusiveMinimum: 0
    exclusiveMaximum: 1
    default: 0.5
    units: "1"
    description: K above it reads chaotic ("aperiodic"); K is ~0 or ~1 in practice.
  zero_one_frequencies:
    type: integer
    minimum: 1
    maximum: 10000
    default: 100
    units: "1"
    description: Number of random frequencies c whose K_c are medianed (Gottwald & Melbourne).
  spectrum_variable:
    type: string
    minLength: 1
    default: alpha
    units: "1"
    description: The variable whose spectrum gives the dominant frequency.
  resolution_cycles:
    type: number
    minimum: 1
    maximum: 10000
    default: 40.0
    units: "1"
    description: >-
      The record (periodogram) or segment (Welch) must give a frequency resolution
      df <= f0 / resolution_cycles, i.e. span that many cycles of the fundamental.
  amplitude_variables:
    type: array
    items: {type: string, minLength: 1}
    minItems: 1
    default: [alpha, h]
    units: "1"
    description: Variables whose peaks are reported (v_max, v_min).
  max_points:
    type: integer
    minimum: 1
    maximum: 10000000
    default: 512
    units: "1"
    description: Poincare points kept per run in a summary (the last, settled ones; the orbit diagram draws them).
  seed:
    type: integer
    minimum: 0
    maximum: 9223372036854775807
    default: 0
    units: "1"
    description: Seed of the 0-1 test's random frequencies (deterministic output).
