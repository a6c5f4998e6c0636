# The paper's numbers (Ghommem et al. 2012; MODEL.md section 6), as data for the comparisons.
# Speeds in m/s, frequencies in Hz, pitch in rad, plunge magnitudes in m.
divergence_speed: 19.0          # R1, U_s
hopf_speed: 21.4                # R2, U_H
hopf_frequency: 2.2             # R5's LCO frequency near the Hopf (the paper gives no f_H of its own)
period_doubling_speed: 25.0     # R6, period 2
period_four_speed: 26.0         # R6, period 4
chaos_speed: 27.0               # R7
static_points:                  # R3 (oscillation about this state at 22 m/s) and R8 (static at 32 m/s)
  - {U: 22.0, alpha: 0.057, h: 0.0058}
  - {U: 32.0, alpha: 0.157, h: 0.032}
static_stable_at: 32.0          # R8: the wing is static (the branch is stable) at this speed
