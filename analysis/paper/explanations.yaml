# One sentence per result row of the reproduction table that does not agree with the paper: what
# the readings study (docs/fidelity.md) and the two readings run in full (the default and R8's
# effective density, config/calibrated.yaml) measured about it, each claim with its count. The
# table adds the sentence to the row's note whenever its verdict is not "agrees". Evidence of
# that study, not of the run that makes the table: rerun the study when the model changes.
R2: >-
  Of the study's 28 UVLM readings, 18 have a Hopf of the static branches, at 20.89 to 28.86 m/s;
  R8's effective density puts it at 21.92 m/s (+2.4 %), and the 7 numerical readings (lattice,
  wake, vortex core, time step) move it by at most 0.1 m/s (docs/fidelity.md).
R3: >-
  In the other reading run in full (R8's density) the static plunge at 22 m/s is 0.0066 m (the
  paper's 0.0058, the default's 0.0100), but its Hopf speed moves to 21.92 m/s and its 22 m/s run
  is still unsettled at 40 s (docs/fidelity.md).
R4: >-
  Both readings run in full give a falling |mean plunge| past U_H; the study's other readings
  were not run by time marching.
R5: >-
  In both readings run in full the period-1 LCO about the branch near 2.2 Hz exists at 24 m/s
  (stability column) but is unstable from the first period doubling on; in all 18 UVLM readings
  of the study with a Hopf that doubling comes within 2.34 m/s of U_H, so
  none keeps the LCO stable 2.6 m/s past U_H as the paper's 24 m/s orbit is (docs/fidelity.md).
R6: >-
  In all 18 UVLM readings of the study with a Hopf the first period
  doubling comes 0.67 to 2.34 m/s past that reading's Hopf speed, where the paper's is 3.6 m/s
  past; in the strip model 4 of 10 keep period 1 to U_H + 3 m/s or to a depression of 0.35
  (docs/fidelity.md).
R7: >-
  The lifetimes were measured in the two readings run in full; in both, every run at 27 m/s
  settles within 8 s (docs/fidelity.md).
R8: >-
  None of the study's 28 UVLM readings restabilises the static branches below 32 m/s (the
  lowest, 32.68 m/s, is R8's density with x_alpha = 0.2), and at 38 m/s, where the default's
  branches are stable, 34 of 35 initial states of its basin map reach the large LCO
  (docs/fidelity.md).
R9: >-
  At 19 m/s (U_s) the pitch returns to rest at about 0.021 1/s, so the gust runs there run long
  (sweeps.gust.long_runs) and stop once settled.
R10: >-
  At 21 m/s every settled gust run of both readings run in full stays on its own branch up to
  15 %: no gust moves the small LCO born at U_H across (docs/fidelity.md).
R11: >-
  Neither reading run in full jumps at 22 m/s (the default's runs up to 15 %; the calibrated
  reading's do not settle there), and no other reading of the study was run through the gusts.
R12: >-
  No gust run at 22 m/s jumps in either reading run in full (R11), so there is one jumping
  amplitude to compare, not two.
R13: >-
  The calibrated reading keeps the period number in 27 of 27 settled gust runs; the default's
  runs that change it sit at 22-24 m/s, where the lifetimes find its motion chaotic (transient
  or not).
R14: >-
  The default's 24 m/s runs are transient chaos, so its slopes there are samples; the
  calibrated reading has too few settled runs at 22 m/s; no other reading of the study was run
  through the stiffness sweep.
