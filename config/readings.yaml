# Readings of the paper's unstated or ambiguous choices, for the sensitivity study:
#   python -m analysis sensitivity-reading --readings config/readings.yaml --reading NAME --aero uvlm --out F.nc
#   snakemake --cores 2 sensitivity            (every reading x model, then results/analysis/sensitivity.nc)
# Schema: analysis/paper/readings.schema.yaml (every key, its unit and meaning). Each reading is a named set
# of changes to the run configuration (dotted keys of solver/config.schema.yaml). Before anything is
# computed, x_ea is recalibrated so that the reading's static divergence speed is
# target_divergence_speed (R1), so every reading honours R1 and differs in what comes after it;
# a reading with elastic_axis: held keeps the axis its changes give, and its U_s is measured.
target_divergence_speed: 19.0      # m/s, R1
# Speeds of the equilibria grid (m/s): they must bracket every reading's Hopf and restabilisation
# speeds (and a flutter of the trivial branch below U_s, which no damping brings at ~13 m/s and
# the rig's axis with the moment reversed at a few m/s), and hold the two speeds whose static
# points the paper gives (22 m/s, R3; 32 m/s, R8).
speeds: [2.0, 4.0, 8.0, 12.0, 16.0, 18.0, 20.0, 21.0, 22.0, 23.0, 24.0, 26.0, 28.0, 30.0, 32.0, 34.0, 36.0, 38.0, 40.0, 44.0, 50.0]
# Where Table 1's x_alpha and I_alpha were measured: the NATA rig's elastic axis (Ko, Kurdila &
# Strganac's a = -0.6847, i.e. 0.15765 c from the leading edge). With it, x_alpha = 0.331 puts the
# CG at 0.08727 m from the leading edge, the rig's 0.0873 m: Table 1 is that rig's data.
reference_axis: 0.042566            # m from the leading edge
readings:
  - name: as-read
    question: "Table 1 as this project reads it: 1.3 m the full span (half + image), x_alpha and I_alpha about the calibrated axis"
    changes: {}
  # -- the load magnitude
  - name: half-loads
    question: "the loads of the modelled half applied to the whole structure (every load x 0.5)"
    changes: {rho: 0.6125}
  - name: half-span-1.3
    question: "1.3 m as the half span (full span 2.6 m)"
    changes: {span: 2.6}
  - name: load-factor-0.675
    question: "an effective density (load factor 0.675: the paper's static points give S C_L,alpha = 0.93 m2/rad)"
    changes: {rho: 0.826875}
  - name: calibrated-r8
    question: "the effective density that makes the steady lift balance the plunge spring at R8's static point (32 m/s, 0.157 rad, 0.032 m): config/calibrated.yaml"
    changes: {rho: 0.810086489}
  - name: effective-span-0.9
    question: "an effective span of 0.9 m (the lift per radian of the paper's static points)"
    changes: {span: 0.9}
  # -- the inertial coupling
  - name: cg-held
    question: "the CG held where the NATA rig has it while the axis moves (x_alpha follows the calibrated axis)"
    changes: {}
    inertia: cg_held
  - name: cg-held-parallel-axis
    question: "the CG held and I_alpha moved to the calibrated axis by the parallel-axis theorem"
    changes: {}
    inertia: cg_held_parallel_axis
  - name: x_alpha-0.2
    question: "a smaller inertial coupling, x_alpha = 0.2"
    changes: {x_alpha: 0.2}
  - name: calibrated-r8-x_alpha-0.2
    question: "both levers together: R8's effective density (the lift magnitude) and x_alpha = 0.2 (the inertial coupling), the next reading docs/fidelity.md named"
    changes: {rho: 0.810086489, x_alpha: 0.2}
  - name: x_alpha-negative
    question: "the sign of x_alpha the other way: (CG - EA)/b = -0.331, the CG ahead of the axis"
    changes: {x_alpha: -0.331}
  - name: plunge-mass-wing
    question: "m_W as the plunging mass (m_T = m_W: the supports do not plunge)"
    changes: {m_total: 2.049}
  # -- the plunge spring: Table 1 gives k_h0 alone; a cubic term k_h2 h^3 (N) stiffens the
  # spring by k_h2 h^2 against k_h0 = 2844.4 N/m. At the LCO's plunge amplitudes
  # (0.005-0.02 m) that is 0.01-0.14 % of k_h0 at 1e4 N/m3, 0.9-14 % at 1e6, 9-140 % at 1e7
  # and 0.9-14 times k_h0 at 1e8. The trivial branch, and so the calibrated x_ea, is the same.
  - name: k_h2-1e4
    question: "a cubic plunge spring k_h2 = 1e4 N/m3 (negligible: k_h2 h^2 <= 0.14 % of k_h0 up to |h| = 0.02 m)"
    changes: {k_h2: 1.0e+4}
  - name: k_h2-1e6
    question: "a cubic plunge spring k_h2 = 1e6 N/m3 (k_h2 h^2 = 0.9-14 % of k_h0 for |h| = 0.005-0.02 m)"
    changes: {k_h2: 1.0e+6}
  - name: k_h2-1e7
    question: "a cubic plunge spring k_h2 = 1e7 N/m3 (k_h2 h^2 = 9-141 % of k_h0 for |h| = 0.005-0.02 m)"
    changes: {k_h2: 1.0e+7}
  - name: k_h2-1e8
    question: "a cubic plunge spring k_h2 = 1e8 N/m3 (strong: k_h2 h^2 = 0.9-14 times k_h0 for |h| = 0.005-0.02 m)"
    changes: {k_h2: 1.0e+8}
  # -- a slip in the loads (solver key load_method, which only this study may set)
  - name: rig-axis-moment-reversed
    question: "the NATA rig's own axis (0.1577 c, reference_axis) with the aerodynamic moment's sign reversed, as a sign slip in the paper's code would give: the axis not recalibrated, since 0.1577 c mirrors the calibrated 0.3175 c about this lattice's aerodynamic centre 0.2375 c"
    changes: {x_ea: 0.042566, load_method.pitching_moment: reversed}
    elastic_axis: held
  - name: dgamma-dt-omitted
    question: "the unsteady term rho dGamma/dt of the UVLM's pressure difference left out"
    changes: {load_method.circulation_rate_term: omitted}
    models: [uvlm]
  - name: dgamma-dt-reversed
    question: "the unsteady term rho dGamma/dt of the UVLM's pressure difference with its sign reversed (a slip PteraSoftware once carried)"
    changes: {load_method.circulation_rate_term: reversed}
    models: [uvlm]
  # -- damping
  - name: no-damping
    question: "no structural damping (c_h = c_alpha = 0)"
    changes: {c_h: 0.0, c_alpha: 0.0}
  - name: no-plunge-damping
    question: "Table 1's c_alpha only (c_h = 0: c_h read as a typo for a much smaller value)"
    changes: {c_h: 0.0}
  # -- numerics
  - name: lattice-4x28
    question: "a finer spanwise lattice, 4 x 28"
    changes: {lattice.n_span: 28}
    models: [uvlm]
  - name: lattice-8x28
    question: "a finer lattice, 8 x 28"
    changes: {lattice.n_chord: 8, lattice.n_span: 28}
    models: [uvlm]
  - name: wake-frozen
    question: "no free rows (the whole wake convected with the free stream)"
    changes: {wake.free_rows: 0}
    models: [uvlm]
  - name: wake-short
    question: "a shorter wake, 80 rows"
    changes: {wake.max_rows: 80}
    models: [uvlm]
  - name: core-0.1
    question: "a vortex core of 10 % of the smallest panel side"
    changes: {wake.core_radius_fraction: 0.1}
    models: [uvlm]
  - name: dt-1
    question: "time step c/(4U) (dt_factor 1)"
    changes: {numerics.dt_factor: 1.0}
    models: [uvlm]
  - name: dt-0.25
    question: "time step c/(16U) (dt_factor 0.25)"
    changes: {numerics.dt_factor: 0.25}
    models: [uvlm]
