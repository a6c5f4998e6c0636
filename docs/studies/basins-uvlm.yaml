# A reduced UVLM basin map (issue 8, docs/basins.md): 5 x 5 initial states at 27 and 32 m/s.
#   snakemake --cores 2 basins --configfile docs/studies/basins-uvlm.yaml   (about 16 min on 2 cores)
sweeps:
  basins:
    U: [27.0, 32.0]
    alpha0: [-0.3, -0.15, 0.0, 0.15, 0.3]
    h0: [-0.04, -0.02, 0.0, 0.02, 0.04]
    t_end: 20.0
