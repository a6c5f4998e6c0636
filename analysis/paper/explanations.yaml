# One sentence per result row of the reproduction table that differs from the paper: what
# the readings study (docs/fidelity.md, on the default and the R1 + R8 calibration) shows
# would close it, or that no reading in it does. The table adds the
# sentence to the row's note whenever the row does not read "agrees". Evidence of that study,
# not of the run that makes the table: rerun the study when the model changes.
R2: >-
  The readings study moves U_H from 20.89 to 28.9 m/s; R8's effective density alone puts it at
  21.92 m/s (+2.4 %; 21.45 m/s by time marching), and no numerical choice moves it by more than
  0.1 m/s (docs/fidelity.md).
R3: >-
  R8's density brings the static plunge at 22 m/s from 0.0100 to 0.0066 m (the paper's 0.0058),
  but it moves the Hopf speed to 21.92 m/s, so its 22 m/s run is still unsettled at 40 s
  (docs/fidelity.md).
R4: >-
  Both readings run in full give a falling mean plunge past U_H, and no reading of the study
  was found that makes it rise.
R5: >-
  The paper's attractor, the period-1 LCO about the branch near 2.2 Hz, exists here at 24 m/s
  (stability column) but is unstable from the first period doubling on, so no initial state
  settles on it; the upper-branch start reaches the large symmetric LCO, which coexists with it
  (reached from 0.3 rad at every speed from 10 to 40 m/s), after a chaotic transient (R7's
  lifetimes at 24 m/s), and no reading of the study keeps a period-1 LCO about the branch stable
  to 24 m/s (docs/fidelity.md).
R6: >-
  In every reading of the study the first period doubling comes 0.75-1.2 m/s past that
  reading's Hopf speed (Floquet; the paper's is 3.6 m/s past), so no reading reproduces period 2
  at 25 m/s (docs/fidelity.md).
R8: >-
  No reading of the study restabilises the static branches below 32.68 m/s (R8's density with
  x_alpha = 0.2), and at 38 m/s, where they are stable, 34 of 35 initial states reach the large
  LCO: no reading makes the wing static at 32 m/s (docs/fidelity.md).
R9: >-
  At 19 m/s (U_s) the pitch decays at 0.021 1/s, so the gust runs are run to 600 s and settle
  by about 490 s (sweeps.gust.long_runs); a run that settles elsewhere is a lasting effect the
  study has no reading to remove.
R10: >-
  At 21 m/s every gust run settles (sweeps.gust.long_runs: the LCO born at U_H grows for about a
  minute) on its own branch: up to 15 % no gust moves this small LCO (pitch 0.041 to 0.064 rad,
  mean 0.052 rad) across, and the calibrated reading's runs do not jump up to 15 % either
  (docs/fidelity.md).
R11: >-
  Neither reading run in full jumps at 22 m/s (the default's runs up to 15 %; the calibrated
  reading's do not settle there), and the study has no reading that was run to R11.
R13: >-
  The calibrated reading keeps the period number in every settled gust run; the default's
  changes sit at 22-24 m/s, where its motion is chaotic (transient or not).
R14: >-
  The default's 24 m/s runs are transient chaos, so its slopes there are samples; the calibrated
  reading has too few settled runs at 22 m/s; no reading was found that makes the change larger
  at 24 m/s.
