"""The strip wing's large symmetric LCO: its unstable branch followed far past the fold, and
whether that unstable orbit separates the basins (docs/studies/strip-large-lco.md).

``branch``: pseudo-arclength continuation (``analysis.stability.continuation.continue_orbits``)
in chunks: the first marched onto the large LCO at ``--start`` m/s from a pitch of 0.3 rad,
each later one resumed from the last point of the previous chunk (its state, tangent,
Newton subspace, and the first chunk's template and scales, so that the scaled unknowns and
the arclength are the same). Each chunk writes its branch dataset (CHUNK.nc) and its points'
states (CHUNK.pkl).

``branch --symmetric``: the same continuation of the symmetric orbit (``x(t + T/2) = -x(t)``) as a fixed point
of the reflected half-period map ``H(x) = -Phi_{T/2}(x)`` (``symmetry`` below). Its multipliers ``lambda`` are the
square roots of the Floquet multipliers (``mu = lambda^2``), so a multiplier of 6,732 is a ``lambda`` of 82 and
the Newton steps are conditioned by that; the map costs half a period. Along this branch a ``fold`` is a fold of
the symmetric cycles (``lambda`` through +1) and a ``period-doubling`` of H is a symmetry-breaking pitchfork
(``lambda`` through -1). CHUNK.nc holds whole orbits (``OrbitBranch.dataset``: the period, ``mu``, the pitchfork as
a branch point, amplitudes and means over the whole orbit); CHUNK.pkl holds H's points (half periods, ``lambda``)
and each row's ``h_amplitude``, the largest ``|h|``. With ``--switch-points``, the pitchfork's asymmetric orbits go
to CHUNK-asymmetric.nc.

``branch --segments M`` (with ``--method dense``): multiple shooting over M segments of the (half) period, for
the branch past the point where single shooting's residual stalls above the tolerance (lambda ~ 2e4 at 89 m/s). A
chunk resumed on another segment count starts by a correction at its last point's speed.

``regrid``: the time step along a branch is its first point's (the steps per period are fixed, so ``dt_factor``
drifts with U: 4.6 at 66.58 m/s on the symmetric branch from 9 m/s, against the default 0.5). At the point of a
chunk nearest each speed, the orbit shot again with the default time step
(``round(T / dt)`` steps; a symmetric chunk's on H with half of them), its period, pitch amplitude and leading
multipliers against the branch's.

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
  python docs/studies/strip_large_lco.py branch --symmetric --start 9 --points 150 --tol 1e-7 --out /tmp/sl/sym
  python docs/studies/strip_large_lco.py branch --resume /tmp/sl/sym.pkl --method dense --tol 1e-7 --points 60 --out /tmp/sl/sym2
  python docs/studies/strip_large_lco.py branch --resume /tmp/sl/sym3.pkl --method dense --segments 8 --tol 1e-8 \
      --step 0.1 --max-step 2.0 --min-step 1e-4 --umax 250 --points 200 --out /tmp/sl/ms1
  python docs/studies/strip_large_lco.py regrid --chunk /tmp/sl/sym --speeds 20 30 45 53 60 66.5
  python docs/studies/strip_large_lco.py boundary --chunk /tmp/sl/chunk2.pkl --speeds 24 28 32 --out /tmp/sl/boundary.json
  python docs/studies/strip_large_lco.py symmetry --chunk /tmp/sl/chunk2.pkl --speeds 26 29
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import pickle
import sys
import time

import numpy as np

from analysis.stability.continuation import continue_orbits, switch_at_doubling, symmetric_problem
from analysis.stability.periodic import _dense_monodromy, attach_multipliers, shoot
from analysis.wing.orbits import ALPHA_DOT_INDEX, wing_orbit, wing_orbit_problem, wing_period_map
from analysis.wing.stability import wing_dynamics
from solver import Parameters

T0 = time.time()


def log(message: str) -> None:
    print(f"[{time.time() - T0:7.1f}s] {message}", file=sys.stderr, flush=True)


def strip_symmetric_problem(params, template, half_steps: int, scales):
    """The strip wing's symmetric orbits as fixed points of ``H = -Phi_{T/2}`` (``period``: T / 2;
    :func:`analysis.stability.continuation.symmetric_problem`, every state odd under the reflection)."""
    return symmetric_problem(wing_orbit_problem(params, template, half_steps, "strip", scales=scales))


def branch(a: argparse.Namespace) -> None:
    params = Parameters()
    options = dict(p_min=a.umin, p_max=a.umax, tol=a.tol, step=a.step, max_step=a.max_step, min_step=a.min_step,
                   max_points=a.points, locate_tol=1e-3, max_period=a.max_period, method=a.method,
                   segments=a.segments, log=log)
    if a.resume is None:
        orbit, pm = wing_orbit(params, a.start, aero="strip", initial_state=(0.0, 0.0, 0.3, 0.0), transient=8.0,
                               returns=1, tol=a.tol, method="newton-picard", multipliers="ritz", log=log)
        setup = {"template": pm.state_at(orbit.x, orbit.period), "steps": pm.steps, "scales": pm.scales,
                 "symmetric": a.symmetric}
        if a.symmetric:  # the orbit on a map of an even number of steps, then half of it reflected
            half_steps = (pm.steps + 1) // 2
            whole = wing_period_map(params, a.start, setup["template"], 2 * half_steps, "strip", scales=pm.scales)
            orbit = shoot(whole, whole.scaled(setup["template"]), orbit.period, section=ALPHA_DOT_INDEX, tol=a.tol,
                          method="newton-picard", floquet=False)
            setup.update(template=whole.state_at(orbit.x, orbit.period), steps=half_steps)
            problem = strip_symmetric_problem(params, setup["template"], half_steps, setup["scales"])
            orbit = shoot(problem.period_map_at(a.start, 1), orbit.x, 0.5 * orbit.period, section=ALPHA_DOT_INDEX,
                          tol=0.01 * a.tol, method="newton-picard", floquet=False)  # H's fixed point, tight: its subspace
            result = continue_orbits(problem, orbit.x, orbit.period, a.start, direction=-1, basis=orbit.subspace,
                                     **options)
        else:
            problem = wing_orbit_problem(params, setup["template"], setup["steps"], "strip", scales=setup["scales"])
            result = continue_orbits(problem, orbit.x, orbit.period, a.start, direction=-1,
                                     basis=orbit.subspace if a.method == "newton-picard" else None, **options)
    else:
        previous = pickle.load(open(a.resume, "rb"))
        setup = previous["setup"]
        last = previous["points"][-1]
        problem = (strip_symmetric_problem(params, setup["template"], setup["steps"], setup["scales"])
                   if setup.get("symmetric") else
                   wing_orbit_problem(params, setup["template"], setup["steps"], "strip", scales=setup["scales"]))
        # a chunk on as many segments goes on along its tangent; from another count the first point is
        # corrected at the last one's speed and the branch goes on the way it went
        same = previous.get("segments", 1) == a.segments
        result = continue_orbits(problem, last["x"], last["period"], last["U"],
                                 tangent=last["tangent"] if same else None,
                                 direction=1 if last["tangent"][-1] >= 0 else -1,
                                 basis=last["subspace"] if a.method == "newton-picard" else None,
                                 period_scale=previous["period_scale"], state_weight=previous["state_weight"],
                                 **options)
    points = [{"U": pt.parameter, "period": pt.period, "x": pt.orbit.x, "tangent": pt.tangent, "unknowns": pt.unknowns,
               "subspace": pt.orbit.subspace, "amplitude": pt.amplitude, "multipliers": pt.nontrivial,
              "iterations": pt.orbit.iterations,
              # a symmetric orbit's plunge amplitude (half its range, the whole orbit's) is its largest |h|
              **({"h_amplitude": pt.amplitude["h"]} if setup.get("symmetric") else {})}
              for pt in result.points]
    with open(a.out + ".pkl", "wb") as f:
        pickle.dump({"setup": setup, "points": points, "period_scale": result.period_scale,
                     "state_weight": result.state_weight, "segments": result.segments}, f)
    result.dataset().to_netcdf(a.out + ".nc")
    log(f"status {result.status}: {result.reason}; {result.evaluations} period maps")
    for sp in result.special_points:
        log(f"{sp.kind} at U = {sp.parameter:.6f} m/s, T = {sp.period:.6f} s, multiplier {sp.multiplier:.4f}")
    pitchforks = [sp for sp in result.special_points if sp.kind == "period doubling"]
    if a.symmetric and a.switch_points and pitchforks:  # onto the asymmetric orbits of the first pitchfork
        switched = switch_at_doubling(result, pitchforks[0], **{**options, "max_points": a.switch_points})
        switched.dataset().to_netcdf(a.out + "-asymmetric.nc")
        log(f"asymmetric branch from {pitchforks[0].parameter:.6f} m/s: status {switched.status}: {switched.reason}")
        for pt in switched.points:
            log(f"  U = {pt.parameter:.5f} m/s, T = {pt.period:.6f} s, alpha mean {pt.mean['alpha']:+.5f} amplitude "
                f"{pt.amplitude['alpha']:.5f} rad, h mean {pt.mean['h']:+.5f} m, unstable {pt.unstable}, "
                f"|mu| {np.round(np.abs(pt.nontrivial[:3]), 3).tolist()}")


def regrid(a: argparse.Namespace) -> None:
    params = Parameters()
    chunk = pickle.load(open(a.chunk + ".pkl", "rb"))
    setup, factor = chunk["setup"], 2 if chunk["setup"].get("symmetric") else 1
    rows = []
    for U in a.speeds:
        near = min(chunk["points"], key=lambda p: abs(p["U"] - U))
        U, T = near["U"], factor * near["period"]
        first = wing_period_map(params, U, setup["template"], setup["steps"], "strip", scales=setup["scales"])
        start = first.state_at(near["x"], near["period"])
        steps = int(round(T / factor / params.time_step(U)))  # a symmetric chunk: the half period's steps

        def period_map_at(speed: float, returns: int, start=start, steps=steps):
            # the corrector to 1e-11: at 45 m/s and up the default 1e-12 is below the Hamming iteration's floor
            return wing_period_map(params, speed, start, returns * steps, "strip", scales=setup["scales"],
                                   corrector_tol=1e-11)

        problem = dataclasses.replace(wing_orbit_problem(params, start, steps, "strip", scales=setup["scales"]),
                                      period_map_at=period_map_at)
        pm = (symmetric_problem(problem) if factor == 2 else problem).period_map_at(U, 1)
        orbit = shoot(pm, pm.scaled(start), T / factor, section=ALPHA_DOT_INDEX, tol=1e-8, method="newton-picard",
                      floquet=False)
        attach_multipliers(pm, orbit, 6, method="ritz")
        state, alpha = pm.state_at(orbit.x, orbit.period), [float(start.structural[2])]
        dynamics = pm.dynamics(orbit.period)
        for _ in range(steps):
            state, _ = dynamics.step(state)
            alpha.append(float(state.structural[2]))
        mu = np.sort(np.abs(orbit.multipliers) ** factor)[::-1]
        branch_mu = np.sort(np.abs(np.asarray(near["multipliers"])) ** factor)[::-1]
        row = {"U": U, "branch_steps": factor * setup["steps"],
               "branch_dt_factor": T / (factor * setup["steps"]) / params.time_step(U) * params.numerics.dt_factor,
               "steps": factor * steps, "branch_period": T, "period": factor * orbit.period,
               "branch_alpha_amplitude": near["amplitude"]["alpha"], "alpha_amplitude": 0.5 * (max(alpha) - min(alpha)),
               "branch_mu": branch_mu[:3].tolist(), "mu": mu[:3].tolist(), "residual": orbit.residual,
               "iterations": orbit.iterations}
        rows.append(row)
        log(json.dumps(row))
    print(json.dumps(rows, indent=1))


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
        half = strip_symmetric_problem(params, start, half_steps, setup["scales"]).period_map_at(U, 1)

        def reflected_half(x, period):
            return half(x, 0.5 * period)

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
    b.add_argument("--segments", type=int, default=1,
                   help="multiple shooting over this many segments of the (half) period (with --method dense)")
    b.add_argument("--symmetric", action="store_true",
                   help="continue the symmetric orbit on the reflected half-period map (first chunk; resumed chunks "
                        "keep their first chunk's choice)")
    b.add_argument("--switch-points", type=int, default=0,
                   help="with --symmetric: follow the asymmetric orbits of the first pitchfork (lambda = -1) "
                        "for this many points (written to CHUNK-asymmetric.nc)")
    b.add_argument("--out", required=True, help="CHUNK (CHUNK.nc and CHUNK.pkl are written)")
    b.set_defaults(func=branch)
    r = sub.add_parser("regrid")
    r.add_argument("--chunk", required=True, help="CHUNK (CHUNK.pkl) whose points bracket the speeds")
    r.add_argument("--speeds", type=float, nargs="+", required=True)
    r.set_defaults(func=regrid)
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
