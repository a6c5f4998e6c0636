"""Figures and numbers of docs/verification.md (issue 2 §4), and the paper's Figs. 4-5.

Run from the repository root:  python docs/studies/verification.py
Writes docs/figures/verification_*.png, fig04_polar.png, fig05_heave.png and
docs/studies/verification.json (the numbers quoted in docs/verification.md).
"""

from __future__ import annotations

import json
from pathlib import Path

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402
import numpy as np  # noqa: E402

from solver.theory import KUSSNER_TABLE, THEODORSEN_TABLE, WAGNER_TABLE, helmbold_lift_slope, kussner, wagner_jones  # noqa: E402
from solver.uvlm import RectangularWing, prescribed, steady  # noqa: E402
from solver.verification import TWO_D_SPAN, gust_2d, heave_2d, impulsive_start, lift_slope  # noqa: E402

FIG = Path(__file__).resolve().parents[1] / "figures"
NUMBERS: dict = {}


def lift_slopes() -> None:
    lattices = [(4, 16), (8, 32), (16, 64), (32, 128)]
    fig, ax = plt.subplots(figsize=(6, 4))
    NUMBERS["lift_slope"] = {}
    for ar in (1.7, 4.0, 4.81, 9.6):
        slopes = np.array([lift_slope(ar, nc, ns) for nc, ns in lattices])
        d = np.abs(np.diff(slopes))
        order = np.log2(d[:-1] / d[1:])
        extrapolated = slopes[-1] - d[-1] / (2 ** order[-1] - 1)
        helmbold = float(helmbold_lift_slope(ar))
        NUMBERS["lift_slope"][str(ar)] = {"slopes": slopes.tolist(), "observed_order": order.tolist(),
                                          "extrapolated": extrapolated, "helmbold": helmbold,
                                          "below_helmbold_percent": 100 * (helmbold - extrapolated) / helmbold}
        h = 1 / np.array([nc for nc, _ in lattices])
        ax.plot(h, slopes / helmbold, "o-", label=f"AR {ar}: p = {order[-1]:.2f}")
    ax.set_xlabel("chordwise panel size / chord")
    ax.set_ylabel(r"$C_{L\alpha}$ / Helmbold")
    ax.set_xlim(left=0)
    ax.legend()
    ax.set_title("Steady lift slope under refinement (n_span = 4 n_chord)")
    fig.tight_layout()
    fig.savefig(FIG / "verification_lift_slope.png", dpi=120)
    plt.close(fig)


def wagner() -> None:
    fig, ax = plt.subplots(figsize=(6, 4))
    s_fine = np.linspace(0, 10, 400)
    ax.plot(s_fine, wagner_jones(s_fine), "k-", lw=2, label="Wagner (Jones)")
    ax.plot(list(WAGNER_TABLE), list(WAGNER_TABLE.values()), "ks", label="Wagner, tabulated")
    NUMBERS["wagner"] = {}
    for ar, nc, ns in ((4, 8, 16), (8, 8, 24), (12, 8, 32), (20, 8, 40), (TWO_D_SPAN, 32, 2)):
        s, ratio = impulsive_start(ar, nc, ns)
        label = "2-D limit" if ar == TWO_D_SPAN else f"AR {ar}"
        ax.plot(s[1:], ratio[1:], label=label)
        NUMBERS["wagner"][label] = {str(v): float(np.interp(v, s, ratio)) for v in WAGNER_TABLE}
    ax.set_xlabel("s = U t / b")
    ax.set_ylabel(r"$C_L(t) / C_{L,steady}$")
    ax.set_ylim(0.4, 1.05)
    ax.legend()
    ax.set_title(r"Impulsive start, $\alpha$ = 5$^\circ$ (cf. Katz & Plotkin Figs. 13.34-35)")
    fig.tight_layout()
    fig.savefig(FIG / "verification_wagner.png", dpi=120)
    plt.close(fig)


def theodorsen() -> None:
    ks = sorted(THEODORSEN_TABLE)
    results = [heave_2d(k) for k in ks]
    NUMBERS["theodorsen"] = {str(k): {"amplitude_ratio": abs(u) / abs(t), "phase_error_deg": float(np.degrees(np.angle(u / t)))}
                             for k, (u, t) in zip(ks, results)}
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(9, 3.5))
    a1.plot(ks, [abs(u) for u, _ in results], "o", label="UVLM (2-D limit)")
    a1.plot(ks, [abs(t) for _, t in results], "k-", label="Theodorsen")
    a1.set_xlabel("k")
    a1.set_ylabel("|CL| for h0 = 0.01 c")
    a1.legend()
    a2.plot(ks, [np.degrees(np.angle(u)) for u, _ in results], "o")
    a2.plot(ks, [np.degrees(np.angle(t)) for _, t in results], "k-")
    a2.set_xlabel("k")
    a2.set_ylabel("phase of CL relative to h (deg)")
    fig.suptitle("Heaving flat plate against Theodorsen")
    fig.tight_layout()
    fig.savefig(FIG / "verification_theodorsen.png", dpi=120)
    plt.close(fig)


def gusts() -> None:
    fig, (a1, a2) = plt.subplots(1, 2, figsize=(10, 3.8))
    s_fine = np.linspace(0, 10, 400)
    a1.plot(s_fine, kussner(s_fine), "k-", lw=2, label="Kussner (fit)")
    a1.plot(list(KUSSNER_TABLE), list(KUSSNER_TABLE.values()), "ks", label="tabulated")
    NUMBERS["kussner"] = {}
    for nc in (16, 32, 64):
        s, ratio = gust_2d(lambda p: (p >= 0).astype(float), n_chord=nc)
        a1.plot(s, ratio, label=f"UVLM {nc} panels")
        NUMBERS["kussner"][str(nc)] = {str(v): float(np.interp(v, s, ratio)) for v in KUSSNER_TABLE}
    a1.set_xlabel("s = U t / b")
    a1.set_ylabel(r"$C_L / (2\pi w_0/U)$")
    a1.set_title("Sharp-edged gust")
    a1.legend()
    length = 8.0

    def profile(p):
        return np.where((p >= 0) & (p <= length), 0.5 * (1 - np.cos(2 * np.pi * p / length)), 0.0)

    s, ratio = gust_2d(profile, s_end=16.0)
    sigma = np.linspace(0, 16, 16001)
    dw = np.gradient(profile(sigma), sigma)
    duhamel = np.array([np.trapezoid(dw[sigma <= v] * kussner(v - sigma[sigma <= v]), sigma[sigma <= v]) for v in s])
    NUMBERS["one_minus_cosine"] = {"max_error_over_peak": float(np.max(np.abs(ratio - duhamel)) / duhamel.max())}
    a2.plot(s, duhamel, "k-", lw=2, label="Kussner convolution")
    a2.plot(s, ratio, label="UVLM 32 panels")
    a2.set_xlabel("s = U t / b")
    a2.set_title("1-cos gust, length 4 c")
    a2.legend()
    fig.tight_layout()
    fig.savefig(FIG / "verification_gusts.png", dpi=120)
    plt.close(fig)


def paper_fig04() -> None:
    wing = RectangularWing(1.0, 1.7, 8, 32, camber="NACA23012")
    alphas = np.radians(np.arange(0, 8.5, 1))
    ds = steady(wing, alphas)
    flat = steady(RectangularWing(1.0, 1.7, 8, 32), alphas)
    fig, ax = plt.subplots(figsize=(5, 4))
    ax.plot(np.degrees(alphas), ds.CL, "o-", label="UVLM, NACA 23012 mean line")
    ax.plot(np.degrees(alphas), flat.CL, "--", label="UVLM, flat plate")
    ax.set_xlabel(r"$\alpha$ (deg)")
    ax.set_ylabel(r"$C_L$")
    ax.set_title("Fig. 4: rectangular wing, AR 1.7")
    ax.legend()
    fig.tight_layout()
    fig.savefig(FIG / "fig04_polar.png", dpi=120)
    plt.close(fig)
    NUMBERS["fig04"] = {"CL": ds.CL.values.tolist(), "alpha_deg": np.degrees(alphas).tolist()}


def paper_fig05() -> None:
    wing = RectangularWing(1.0, 4.0, 4, 13, symmetric=False)
    fig, ax = plt.subplots(figsize=(6, 4))
    alpha = np.radians(5.0)
    for k in (0.1, 0.3, 0.5):
        omega = 2 * k
        h0 = 0.1
        period = 2 * np.pi / omega
        ds = prescribed(wing, lambda t: (h0 * np.sin(omega * t), h0 * omega * np.cos(omega * t), alpha, 0.0),
                        1.0, 0.25, 2 * period)
        t = ds.time.values
        last = t >= period
        ax.plot(np.degrees(omega * t[last] - 2 * np.pi) , ds.CL.values[last], label=f"k = {k}")
    ax.set_xlabel(r"$\omega t$ (deg), second cycle")
    ax.set_ylabel(r"$C_L$")
    ax.set_title(r"Fig. 5: heaving AR 4 wing, 4 x 13, $\alpha$ = 5$^\circ$, h = 0.1 c sin $\omega t$")
    ax.legend()
    fig.tight_layout()
    fig.savefig(FIG / "fig05_heave.png", dpi=120)
    plt.close(fig)


def main() -> None:
    FIG.mkdir(parents=True, exist_ok=True)
    for job in (lift_slopes, wagner, theodorsen, gusts, paper_fig04, paper_fig05):
        job()
        print(job.__name__, "done", flush=True)
    (Path(__file__).resolve().parent / "verification.json").write_text(json.dumps(NUMBERS, indent=1))


if __name__ == "__main__":
    main()
