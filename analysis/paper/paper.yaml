# The paper's numbers (Ghommem et al. 2012; docs/model.md, the paper's results), as data for the comparisons.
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

# The verdict rule of each row of the reproduction table (analysis/paper/reproduction.py computes
# the verdict from the row's own cells by exactly this rule and prints it in the row's note).
# claim: the paper's words; figure: what the claim rests on; rule: when the row reads agrees,
# agrees in kind at another speed, differs or not judged. A tolerance is half a unit of the last
# digit the paper prints (19 m/s: 0.5; 21.4 m/s: 0.05), since the paper's value is known no better.
rows:
  R1:
    claim: "the zero solution remains stable until a critical value of U = U_s = 19 m/s is reached. At this speed, a static bifurcation (supercritical pitchfork bifurcation) occurs"
    figure: Fig. 7
    tolerance: 0.5        # m/s
    rule: "agrees when the pitchfork speed (the stability machinery's where it ran, else the time-marched one) is within 0.5 m/s of 19 m/s; differs otherwise"
  R2:
    claim: "These two nontrivial solutions lose stability at U = 21.4 m/s. At this speed, the wing undergoes a Hopf bifurcation leading to limit cycle oscillations"
    figure: Figs. 7, 8
    tolerance: 0.05       # m/s
    rule: "agrees when U_H (the eigenvalues' where they ran, else the time-marched onset: the zero crossing of the fitted growth rate over U) is within 0.05 m/s of 21.4 m/s; differs otherwise"
  R3:
    claim: "At U = 22 m/s, the wing starts oscillating around alpha_s = 0.057 rad and h_s = 0.0058 m"
    figure: Fig. 6
    tolerance_alpha: 0.0005   # rad
    tolerance_h: 0.00005      # m
    rule: "agrees when the upper-branch run at 22 m/s oscillates about the branch (not a fixed point, mean pitch of the branch's sign) with |mean pitch| within 0.0005 rad of 0.057 rad and |mean plunge| within 0.00005 m of 0.0058 m; not judged when the run has not settled; differs otherwise"
  R4:
    claim: "as the speed is increased beyond 21.4 m/s, the mean value of the pitch motion decreases while that of the plunge motion increases"
    figure: Figs. 7, 8
    rule: "read on the paper's axes, where the upper branch has pitch and plunge of one sign (its text gives alpha_s and h_s > 0 together at 22 and 32 m/s): agrees when, over the upper branch's settled runs past U_H up to 25 m/s, the least-squares slope of |mean pitch| against U is negative and that of |mean plunge| positive, each by more than twice its standard error; not judged with fewer than 3 runs or a slope within twice its error; differs otherwise. The other reading, Eq. 1's plunge positive down (the upper branch's mean plunge is then -|h|), is shown beside it"
  R5:
    claim: "At U = 24 m/s ... the response is periodic. Furthermore, we observe that the power spectrum of the pitch angle exhibits a peak near f = 2.2 Hz and smaller peaks at its second and third harmonics"
    figure: Fig. 9(a-d)
    tolerance: 0.05       # Hz
    rule: "agrees when the upper-branch run at 24 m/s is period-1 about the branch with its dominant frequency within 0.05 Hz of 2.2 Hz; agrees in kind at another speed when it is not, but the stability machinery has the period-1 LCO about the branch stable from U_H to its first period doubling, its Hopf frequency within 0.05 Hz of 2.2 Hz (that range named); not judged when the run has not settled; differs otherwise"
  R6:
    claim: "As the flow speed is increased to U = 25 m/s, the motion is characterized by a period doubling ... At U = 26 m/s, another period doubling takes place"
    figure: Fig. 9(e-l)
    rule: "agrees when the upper-branch run at 25 m/s is period-2 (at 26 m/s period-4); agrees in kind at another speed when it is not, but a Floquet multiplier of the LCO born at U_H crosses -1 (for period 4: a second crossing, on the doubled orbit) at another speed (named); not judged when the run has not settled; differs otherwise"
  R7:
    claim: "the motions are characterized as chaotic. This characterization is based on the aperiodic attractor at U = 27 m/s ... the separation grows exponentially in the range 7 s < time < 15 s. Thus, there is a positive Lyapunov exponent"
    figure: Figs. 9(m-p), 10
    rule: "agrees when at 27 m/s the lifetimes find a chaotic attractor and an exponent positive by more than twice its standard error on an aperiodic set (Benettin on the lifetimes' survivors, or on a trajectory still aperiodic through its window); a twin-separation slope is shown, fitted only after the reference run left its initial state, and is not enough alone; agrees in kind at another speed when that holds at another speed of the lifetimes (named); not judged without lifetimes at 27 m/s; differs otherwise"
  R8:
    claim: "when the flow speed is increased to U = 32 m/s the wing experiences initial oscillations and then settles down to a static equilibrium (alpha_s = 0.157 rad and h_s = 0.032 m)"
    figure: Fig. 11
    tolerance_alpha: 0.0005   # rad
    tolerance_h: 0.0005       # m
    rule: "agrees when the upper-branch run at 32 m/s settles on a fixed point off zero with |alpha| within 0.0005 rad of 0.157 rad and |h| within 0.0005 m of 0.032 m; agrees in kind at another speed when it does not, but an upper-branch run past U_H settles on a fixed point off zero at another speed (named); not judged when the run has not settled; differs otherwise"
  R9:
    claim: "the gust does not affect the response of the system as both motions are damped for all gust values"
    figure: Fig. 13
    rule: "agrees when every gust run at 19 m/s of the paper's amplitudes (5, 8, 10 %) settles back on the no-gust run's state; not judged when one of them or the no-gust run has not settled; differs otherwise"
  R10:
    claim: "the gust affects the system's response only when its value is large, about U_gust = 13 % U. Furthermore, we note that the static equilibrium points ... change from positive to negative value"
    figure: Fig. 14
    rule: "agrees when at 21 m/s the 5 and 10 % gusts leave the wing on its branch and the 13 % gust moves it to the other; not judged when one of these runs or the no-gust run has not settled; differs otherwise"
  R11:
    claim: "At U = 22 m/s, the gust changes the system's response from oscillating about positive mean pitch and plunge values to one that oscillates about negative mean values for gust amplitudes of about 10 %"
    figure: Fig. 15
    rule: "agrees when at 22 m/s the 5 and 8 % gusts leave the wing on its branch and the 10 % gust moves it to the other; not judged when one of these runs or the no-gust run has not settled; differs otherwise"
  R12:
    claim: "At a higher speed U = 24 m/s, similar variations in the response are observed but at lower gust amplitudes"
    figure: Fig. 16
    rule: "agrees when the smallest gust amplitude that moves the wing to the other branch is lower at 24 m/s than at 22 m/s; not judged when either speed has no such run (the claim compares two jumping amplitudes); differs otherwise"
  R13:
    claim: "the gust impacts the response of the wing by changing the mean values of the pitch and plunge motions without affecting the type of equilibrium over different regions"
    figure: Figs. 13-16
    rule: "agrees when every settled gust run keeps the period number of the no-gust run at its speed; not judged with no settled gust run; differs otherwise"
  R14:
    claim: "increasing k_alpha2 reduces both of the static deflections and amplitudes of limit cycle oscillations ... the change is much more pronounced at the larger speeds"
    figure: Figs. 17-19
    rule: "agrees when at 22 and 24 m/s the least-squares slopes of |mean pitch| and of the pitch amplitude against k_alpha2 are negative (the amplitude's where it was measured) and the range of |mean pitch| over the k_alpha2 grid is larger at 24 m/s; not judged with fewer than 2 settled runs at either speed; differs otherwise"
