"""The strip wing's large symmetric LCO: its unstable branch followed far past the fold, and
whether that unstable orbit separates the basins (docs/studies/strip-large-lco.md).

``branch``: pseudo-arclength continuation (``analysis.stability.continuation.continue_orbits``)
in chunks: the first marched onto the large LCO at ``--start`` m/s from a pitch of 0.3 rad,
each later one resumed from the last point of the previous chunk (its state, tangent,
Newton subspace, and the first chunk's template and scales, so that the scaled unknowns and
the arclength are the same). Each chunk writes its branch dataset (CHUNK.nc) and its points'
states (CHUNK.pkl).

``boundary``: at the point of a chunk nearest each speed, the unstable orbit shot again, its
dense monodromy matrix, and for each multiplier outside the unit circle the state pushed by
``+-eps`` (scaled, the largest of h, h_dot, alpha, alpha_dot set to 1) along its eigenvector,
marched ``--march`` s; the last fifth of the march tells where each side went. For comparison,
marches as long from ``h = 0``, ``alpha = --alpha0`` at the same speeds (the solver's own step).

``symmetry``: at the point nearest each speed, the orbit shot on a map of an even number of steps per
period, and the eigenvalues lambda of ``H(x) = -Phi_{T/2}(x)``, half a period followed by the
wing's reflection (every state negated: the strip model's loads are linear, its springs
odd). On an orbit with the symmetry ``x(t + T/2) = -x(t)``, ``H(x) = x`` and each Floquet
multiplier is ``mu = lambda^2``; a multiplier through +1 with ``lambda`` through -1 is a
symmetry-breaking pitchfork of cycles (two mirror-image asymmetric orbits leave it), with
``lambda`` through +1 a symmetric one.

Run (from the repository root):
  python docs/studies/strip_large_lco.py branch --start 9 --points 45 --out /tmp/sl/chunk1
  python docs/studies/strip_large_lco.py branch --resume /tmp/sl/chunk1.pkl --points 42 --tol 1e-6 --out /tmp/sl/chunk2
  python docs/studies/strip_large_lco.py branch --resume /tmp/sl/chunk2.pkl --method dense --tol 1e-6 \
      --step 0.05 --min-step 1e-4 --points 150 --out /tmp/sl/chunk3
  python docs/studies/strip_large_lco.py boundary --chunk /tmp/sl/chunk2.pkl --speeds 24 28 32 --out /tmp/sl/boundary.json
  python docs/studies/strip_large_lco.py symmetry --chunk /tmp/sl/chunk2.pkl --speeds 26 29
"""

from __future__ import annotations

import argparse
import json
import pickle
import sys
import time

import numpy as np

from analysis.stability.continuation import continue_orbits
from analysis.stability.periodic import _dense_monodromy, shoot
from analysis.wing.orbits import ALPHA_DOT_INDEX, wing_orbit, wing_orbit_problem, wing_period_map
from analysis.wing.stability import wing_dynamics
from solver import Parameters

T0 = time.time()


def log(message: str) -> None:
    print(f"[{time.time() - T0:7.1f}s] {message}", file=sys.stderr, flush=True)


def branch(a: argparse.Namespace) -> None:
    params = Parameters()
    options = dict(p_min=a.umin, p_max=a.umax, tol=a.tol, step=a.step, max_step=a.max_step, min_step=a.min_step,
                   max_points=a.points, locate_tol=1e-3, max_period=a.max_period, method=a.method, log=log)
    if a.resume is None:
        orbit, pm = wing_orbit(params, a.start, aero="strip", initial_state=(0.0, 0.0, 0.3, 0.0), transient=8.0,
                               returns=1, tol=a.tol, method="newton-picard", multipliers="ritz", log=log)
        setup = {"template": pm.state_at(orbit.x, orbit.period), "steps": pm.steps, "scales": pm.scales}
        problem = wing_orbit_problem(params, setup["template"], setup["steps"], "strip", scales=setup["scales"])
        result = continue_orbits(problem, orbit.x, orbit.period, a.start, direction=-1,
                                 basis=orbit.subspace if a.method == "newton-picard" else None, **options)
    else:
        previous = pickle.load(open(a.resume, "rb"))
        setup = previous["setup"]
        last = previous["points"][-1]
        problem = wing_orbit_problem(params, setup["template"], setup["steps"], "strip", scales=setup["scales"])
        result = continue_orbits(problem, last["x"], last["period"], last["U"], tangent=last["tangent"],
                                 basis=last["subspace"] if a.method == "newton-picard" else None,
                                 period_scale=previous["period_scale"], state_weight=previous["state_weight"],
                                 **options)
    points = [{"U": pt.parameter, "period": pt.period, "x": pt.orbit.x, "tangent": pt.tangent,
               "subspace": pt.orbit.subspace, "amplitude": pt.amplitude, "multipliers": pt.nontrivial}
              for pt in result.points]
    with open(a.out + ".pkl", "wb") as f:
        pickle.dump({"setup": setup, "points": points, "period_scale": result.period_scale,
                     "state_weight": result.state_weight}, f)
    result.dataset().to_netcdf(a.out + ".nc")
    log(f"status {result.status}: {result.reason}; {result.evaluations} period maps")
    for sp in result.special_points:
        log(f"{sp.kind} at U = {sp.parameter:.6f} m/s, T = {sp.period:.6f} s, multiplier {sp.multiplier:.4f}")


def settled(dynamics, state, duration: float) -> tuple[dict, object]:
    """Mean and amplitude (half the range) of alpha and h over the last fifth of a march."""
    steps = int(round(duration / dynamics.dt))
    alpha, h = np.empty(steps), np.empty(steps)
    for i in range(steps):
        state = dynamics.advance(state, dynamics.dt)
        vector = state.vector()
        alpha[i], h[i] = vector[2], vector[0]
    tail = slice(int(0.8 * steps), None)
    return {"alpha_mean": float(alpha[tail].mean()), "alpha_amplitude": float(0.5 * np.ptp(alpha[tail])),
            "h_mean": float(h[tail].mean()), "h_amplitude": float(0.5 * np.ptp(h[tail]))}, state


def describe(row: dict) -> str:
    return (f"alpha mean {row['alpha_mean']:+.4f} amplitude {row['alpha_amplitude']:.4f} rad, "
            f"h mean {row['h_mean']:+.4f} amplitude {row['h_amplitude']:.4f} m")


def boundary(a: argparse.Namespace) -> None:
    params = Parameters()
    chunk = pickle.load(open(a.chunk, "rb"))
    setup = chunk["setup"]
    results = []
    for U in a.speeds:
        near = min(chunk["points"], key=lambda p: abs(p["U"] - U))
        U = near["U"]  # the branch's own point: a start shot at another speed may lie outside Newton's reach
        pm = wing_period_map(params, U, setup["template"], setup["steps"], "strip", scales=setup["scales"])
        orbit = shoot(pm, near["x"], near["period"], section=ALPHA_DOT_INDEX, tol=1e-9, method="dense", floquet=False)
        M, _ = _dense_monodromy(pm, orbit.x, orbit.period, 1e-6)
        mu, vectors = np.linalg.eig(M)
        order = np.argsort(-np.abs(mu))
        mu, vectors = mu[order], vectors[:, order]
        log(f"U = {U} m/s: T = {orbit.period:.6f} s, residual {orbit.residual:.2g}, multipliers {np.round(mu[:4], 4)}")
        dynamics = pm.dynamics(orbit.period)
        # the trivial multiplier (+1, along the flow) is not outside; a real pair above 1 + 1e-3 is
        for k in [k for k in range(mu.size) if abs(mu[k]) > 1.0 + 1e-3]:
            v = np.real(vectors[:, k])
            v = v / np.max(np.abs(v[:4]))
            for eps in a.eps:
                for sign in (1, -1):
                    row, _ = settled(dynamics, pm.state_at(orbit.x + sign * eps * v, orbit.period), a.march)
                    row.update(U=U, start="pushed", period=orbit.period, multiplier=[mu[k].real, mu[k].imag],
                               eps=sign * eps, orbit_alpha_amplitude=near["amplitude"]["alpha"])
                    results.append(row)
                    log(f"  mu = {mu[k]:.4g}, eps = {sign * eps:+g}: last {0.2 * a.march:g} s {describe(row)}")
        for alpha0 in a.alpha0:
            marched = wing_dynamics(params, U, "strip")
            row, _ = settled(marched, marched.initial_state([0.0, 0.0, alpha0, 0.0]), a.march)
            row.update(U=U, start="alpha0", alpha0=alpha0)
            results.append(row)
            log(f"  from alpha0 = {alpha0:+g} rad: last {0.2 * a.march:g} s {describe(row)}")
    with open(a.out, "w") as f:
        json.dump(results, f, indent=1)


def symmetry(a: argparse.Namespace) -> None:
    params = Parameters()
    chunk = pickle.load(open(a.chunk, "rb"))
    setup = chunk["setup"]
    half_steps = (setup["steps"] + 1) // 2
    for U in a.speeds:
        near = min(chunk["points"], key=lambda p: abs(p["U"] - U))
        U = near["U"]  # the branch's own point: a start shot at another speed may lie outside Newton's reach
        first = wing_period_map(params, U, setup["template"], setup["steps"], "strip", scales=setup["scales"])
        start = first.state_at(near["x"], near["period"])
        whole = wing_period_map(params, U, start, 2 * half_steps, "strip", scales=setup["scales"])
        orbit = shoot(whole, whole.scaled(start), near["period"], section=ALPHA_DOT_INDEX, tol=1e-8, method="dense",
                      floquet=False)
        half = wing_period_map(params, U, start, half_steps, "strip", scales=setup["scales"])

        def reflected_half(x, period):
            return -half(x, 0.5 * period)

        asymmetry = float(np.max(np.abs(reflected_half(orbit.x, orbit.period) - orbit.x)))
        H, _ = _dense_monodromy(reflected_half, orbit.x, orbit.period, 1e-6)
        M, _ = _dense_monodromy(whole, orbit.x, orbit.period, 1e-6)
        lam = np.linalg.eigvals(H)
        lam = lam[np.argsort(-np.abs(lam))]
        mu = np.linalg.eigvals(M)
        mu = mu[np.argsort(-np.abs(mu))]
        log(f"U = {U} m/s: T = {orbit.period:.6f} s, |H(x) - x| = {asymmetry:.2g} (scaled), lambda "
            f"{np.round(lam[:4], 4)}, lambda^2 {np.round(lam[:4] ** 2, 4)}, mu {np.round(mu[:4], 4)}")


def main() -> None:
    ap = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="command", required=True)
    b = sub.add_parser("branch")
    b.add_argument("--start", type=float, default=9.0, help="m/s, the march onto the large LCO (first chunk)")
    b.add_argument("--resume", help="CHUNK.pkl of the previous chunk")
    b.add_argument("--umin", type=float, default=5.0)
    b.add_argument("--umax", type=float, default=150.0)
    b.add_argument("--points", type=int, default=40)
    b.add_argument("--tol", type=float, default=1e-8)
    b.add_argument("--step", type=float, default=0.1)
    b.add_argument("--max-step", type=float, default=1.0)
    b.add_argument("--min-step", type=float, default=1e-3)
    b.add_argument("--max-period", type=float, default=5.0, help="s: stop there (a homoclinic approach)")
    b.add_argument("--method", choices=("newton-picard", "dense"), default="newton-picard")
    b.add_argument("--out", required=True, help="CHUNK (CHUNK.nc and CHUNK.pkl are written)")
    b.set_defaults(func=branch)
    c = sub.add_parser("boundary")
    c.add_argument("--chunk", required=True, help="CHUNK.pkl whose points bracket the speeds")
    c.add_argument("--speeds", type=float, nargs="+", default=[24.0, 28.0, 32.0])
    c.add_argument("--eps", type=float, nargs="+", default=[1e-3, 1e-2])
    c.add_argument("--march", type=float, default=60.0, help="s marched from each pushed state")
    c.add_argument("--alpha0", type=float, nargs="*", default=[0.01, -0.01, 0.05, 0.1],
                   help="rad: initial pitches of the comparison marches")
    c.add_argument("--out", required=True)
    c.set_defaults(func=boundary)
    d = sub.add_parser("symmetry")
    d.add_argument("--chunk", required=True, help="CHUNK.pkl whose points bracket the speeds")
    d.add_argument("--speeds", type=float, nargs="+", default=[26.0, 29.0])
    d.set_defaults(func=symmetry)
    a = ap.parse_args()
    a.func(a)


if __name__ == "__main__":
    main()
