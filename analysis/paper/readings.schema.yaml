$schema: "https://json-schema.org/draft/2020-12/schema"
title: Readings of the paper's unstated choices (the sensitivity study)
description: >
  A readings file (config/readings.yaml): the speeds and the target of the elastic-axis
  calibration, and a list of named readings, each a set of changes to the run configuration.
type: object
additionalProperties: false
required: [target_divergence_speed, speeds, readings]
properties:
  target_divergence_speed:
    description: "Static divergence speed U_s (m/s) that every reading's x_ea is recalibrated to (R1: 19 m/s)."
    type: number
    exclusiveMinimum: 0
  speeds:
    description: >
      Speeds of the equilibria grid (m/s), increasing. They must bracket the Hopf and restabilisation
      speeds of every reading (a crossing outside the grid is reported as missing, NaN) and hold 22 and
      32 m/s, whose static points the paper gives (R3, R8).
    type: array
    minItems: 2
    items: {type: number, exclusiveMinimum: 0}
  reference_axis:
    description: >
      Elastic axis (m from the leading edge) about which Table 1's x_alpha and I_alpha were measured:
      the NATA rig's (a = -0.6847, 0.042566 m). Used by readings whose inertia is cg_held or
      cg_held_parallel_axis.
    type: number
    minimum: 0
  readings:
    description: The readings, each computed for each of its models.
    type: array
    minItems: 1
    items:
      type: object
      additionalProperties: false
      required: [name, question, changes]
      properties:
        name:
          description: "Short name, unique, used in file names and as the dataset's reading coordinate."
          type: string
          pattern: "^[A-Za-z0-9_.-]+$"
        question:
          description: The choice this reading answers, in words.
          type: string
        changes:
          description: >
            Dotted config keys of solver/config.schema.yaml and their values (e.g. {rho: 0.8,
            lattice.n_span: 28}), applied to the default configuration before x_ea is recalibrated.
            Only here may load_method keys (the loads' deliberate slips) leave their defaults.
          type: object
        elastic_axis:
          description: >
            calibrated (default): x_ea is recalibrated so that the reading diverges at
            target_divergence_speed. held: x_ea stays as the changes (or the default) give it,
            and the divergence speed is measured.
          enum: [calibrated, held]
        inertia:
          description: >
            How x_alpha and I_alpha follow the recalibrated axis: as_given (default) keeps Table 1's
            values about whatever axis is calibrated; cg_held keeps the CG where Table 1 puts it
            relative to reference_axis, so x_alpha = (x_cg - x_ea)/b; cg_held_parallel_axis also moves
            I_alpha to the new axis by the parallel-axis theorem with the wing mass m_wing.
          enum: [as_given, cg_held, cg_held_parallel_axis]
        models:
          description: "Aerodynamic models to compute the reading for (default both; numerics of the lattice and wake matter to the UVLM only)."
          type: array
          minItems: 1
          items: {enum: [uvlm, strip]}
