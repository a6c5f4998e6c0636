# Workflow keys for the calibrated reading (config/calibrated.yaml holds its run-configuration
# keys only, so that `python -m solver --config` takes that file too). Use both:
#   snakemake --cores 2 --configfile config/calibrated.yaml config/calibrated-workflow.yaml
# Keys and units: workflow/schemas/config.schema.yaml.
reproduction:
  label: calibrated
  compare: {}
sweeps:
  # The calibrated wing's Hopf speed is 21.92 m/s (docs/fidelity.md), so its small LCO and its
  # doublings sit about 1 m/s above the default's. Its first doubling is at 22.688 m/s
  # (python -m analysis floquet --system wing --aero uvlm --U 22.5 --pd 22.2 23.4
  # --param rho=0.810086489 --param x_ea=0.096781333); the period-2 orbit is taken 0.26 m/s
  # past it and its doubling sought in the next 0.1-0.5 m/s, as the default's are.
  period_doubling:
    orbits:
      - {U: 22.5, low: 22.3, high: 22.9, continue_to: 24.0}
      - {U: 22.95, low: 23.05, high: 23.45, returns: 2, transient: 30.0, grid: [23.15, 23.25, 23.35]}
    tol: 0.01
