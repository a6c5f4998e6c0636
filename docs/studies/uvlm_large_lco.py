"""The UVLM's unstable orbit beside its large symmetric LCO, shot from the strip model's, and where its two sides go.

``strip``: the strip wing's large-LCO branch, followed from 9 m/s down through its fold and up the unstable
branch (:func:`analysis.wing.orbits.wing_orbit_branch`), its unstable orbit shot at each of ``--speeds``
from the nearest branch point (:func:`analysis.wing.orbits.continue_wing_orbit`); one ``strip-unstable-U.nc``
each, with the orbit's solver state on the section (pitch maximum).
``uvlm``: at ``--U``, Newton--Picard on the UVLM's stepped period map from that strip orbit's structural
state and period (no marching: the orbit is unstable). The UVLM state is the large LCO's own at its pitch
maximum (reached from alpha0 = 0.3 rad), with the Hamming history's structural rows replaced by the strip
orbit's; its wake and the rest are unknowns of the shooting like the structural state. Then the orbit is
pushed by +-``--push`` (scaled units, 0.1 = 1e-3 rad of pitch) along the eigenvector of its largest real
multiplier and both sides are marched ``--t-end`` s; the pitch over the last 5 s says where each went.
Writes ``uvlm-unstable-U.nc`` (orbit, multipliers, both sides' pitch histories) and prints JSON.
``--seed uvlm-unstable-U0.nc`` starts from the UVLM orbit at another speed instead (its whole state).
``--dt-factor F`` shoots it on another time step, dt = F c / (n_chord U) (the model's default 0.5).
``branch``: pseudo-arclength continuation in U of a shot UVLM orbit (``--orbit uvlm-unstable-U.nc``, or the
``--out`` of an earlier ``branch``, to resume) towards ``--to``, through folds, with its multipliers
(:func:`analysis.stability.continuation.continue_orbits`, Newton--Picard); the branch goes to ``--out``.nc and its
last orbit to ``--out``-last.nc (the orbit file's layout, to resume from).
``join``: chunks of ``branch``, each resumed from the last, as one branch dataset (a chunk's first point, the
previous chunk's last, once; each chunk's special points with their point index along the joined branch).
``lco``: the LCO marched onto from ``--alpha0`` at ``--U`` and shot (Newton--Picard), written as an orbit file
``uvlm-lco-U.nc`` for ``branch``: the small LCO about the static branch from the default 0.01 rad.
``ramp``: the large LCO marched at ``--from`` m/s, then its state marched at each of ``--speeds`` with the
same time step; the pitch half-range over 5 s windows says whether it stays (above the fold) or decays.

Run: python docs/studies/uvlm_large_lco.py strip --speeds 24 28 32 --out /tmp/uvlm-lco
     python docs/studies/uvlm_large_lco.py uvlm --U 24 --out /tmp/uvlm-lco
     python docs/studies/uvlm_large_lco.py branch --orbit /tmp/uvlm-lco/uvlm-unstable-30.nc --to 34 --out /tmp/uvlm-lco/up
     python docs/studies/uvlm_large_lco.py join --branches /tmp/uvlm-lco/down-{1..7}.nc --out /tmp/uvlm-lco/down.nc
     python docs/studies/uvlm_large_lco.py ramp --speeds 8.9 8.82 8.79 8.75
     python docs/studies/uvlm_large_lco.py orbits --out /tmp/uvlm-lco   (the shot orbits for the diagram)
(from the repository root with PYTHONPATH=. so that this checkout's packages are imported)
"""

from __future__ import annotations

import argparse
import dataclasses
import json
import sys
import time
from pathlib import Path

import numpy as np
import xarray as xr

from analysis.stability.continuation import continue_orbits, symmetric_problem
from analysis.stability.linear import active_mask
from analysis.stability.periodic import ShootingFailure, approach_orbit, attach_multipliers, shoot
from analysis.wing.orbits import (
    ALPHA_DOT_INDEX,
    NEWTON_SUBSPACE,
    continue_wing_orbit,
    orbit_extent,
    wing_orbit,
    wing_orbit_branch,
    wing_orbit_problem,
    wing_period_map,
)
from analysis.wing.stability import wing_dynamics
from solver import Parameters
from solver.integrator import IntegrationFailure
from solver.io import json_safe, write_dataset
from solver.symmetry import mirror_signs


def log(message: str) -> None:
    print(f"[{time.process_time():7.1f} cpu s] {message}", file=sys.stderr, flush=True)


def _orbit_dataset(orbit, period_map, U: float, aero: str, how: str) -> xr.Dataset:
    """One orbit: period, multipliers, extent, residual, and its solver state on the section."""
    state = period_map.state_at(orbit.x, orbit.period)
    extent = orbit_extent(orbit, period_map)
    mu = np.asarray(orbit.multipliers)
    ds = xr.Dataset(
        {"state_vector": ("entry", state.vector(), {"units": "1", "long_name": "solver State.vector() on the "
                                                    "section alpha_dot = 0 (layout: State.vector_layout)"}),
         "history_y": (("row", "component"), state.history.y[:, :4],
                       {"units": "1", "long_name": "Hamming history rows y, newest first: h (m), h_dot (m/s), "
                        "alpha (rad), alpha_dot (rad/s)"}),
         "history_f": (("rate_row", "component"), state.history.f[:, :4],
                       {"units": "1", "long_name": "Hamming history rows f = dy/dt of the same components (SI /s)"}),
         "multiplier_real": ("multiplier", mu.real, {"units": "1", "long_name": "Floquet multiplier, real part"}),
         "multiplier_imag": ("multiplier", mu.imag, {"units": "1", "long_name": "Floquet multiplier, imaginary part"})},
        attrs={"Conventions": "CF-1.10", "aero": aero, "U": U, "U_units": "m s-1", "period": orbit.period,
               "period_units": "s", "steps_per_period": period_map.steps, "residual": orbit.residual,
               "newton_iterations": orbit.iterations, "period_map_evaluations": orbit.evaluations,
               "structural_state": state.structural.tolist(),
               "structural_state_units": "m, m s-1, rad, rad s-1 (h, h_dot, alpha, alpha_dot)",
               "how": how, **{f"{k}{'_m' if k.startswith('h') else '_rad'}": v for k, v in extent.items()}})
    return ds


def cmd_strip(args: argparse.Namespace) -> int:
    params = Parameters()
    t0 = time.process_time()
    branch = wing_orbit_branch(params, 9.0, aero="strip", U_min=5.0, U_max=max(args.speeds) + 1.5, direction=-1,
                               tol=args.tol, max_step=args.max_step, max_points=args.max_points, log=log)
    cost = time.process_time() - t0
    out = Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    write_dataset(branch.dataset(), out / "strip-large-lco-branch.nc")
    folds = [sp.parameter for sp in branch.special_points if sp.kind == "fold"]
    first_fold = next((i for i, sp in enumerate(branch.special_points) if sp.kind == "fold"), None)
    after = branch.special_points[first_fold].after_point if first_fold is not None else 0
    summary = {"branch_points": len(branch.points), "branch_cpu_s": cost, "folds": folds, "orbits": []}
    for U in args.speeds:
        unstable = [pt for pt in branch.points[after + 1:] if pt.unstable > 0]
        # the start on the secant through the two branch points nearest U (second order in the gap)
        nearest, other = sorted(unstable, key=lambda pt: abs(pt.parameter - U))[:2]
        maps = [branch.problem.period_map_at(pt.parameter, 1) for pt in (nearest, other)]
        orbit, new_map = continue_wing_orbit(nearest.orbit, maps[0], params, U, aero="strip", tol=1e-9,
                                             method="newton-picard", multipliers="ritz",
                                             previous=(other.orbit, maps[1]), log=log)
        ds = _orbit_dataset(orbit, new_map, U, "strip", f"shot from the secant through the branch points at "
                            f"{nearest.parameter:.4f} and {other.parameter:.4f} m/s")
        write_dataset(ds, out / f"strip-unstable-{U:g}.nc")
        summary["orbits"].append({"U": U, "period": orbit.period, "residual": orbit.residual,
                                  "multipliers": np.round(np.asarray(orbit.multipliers)[:4], 4).tolist(),
                                  **{k: ds.attrs[k] for k in ds.attrs if k.startswith(("alpha_", "h_"))}})
    print(json.dumps(json_safe(summary), indent=1))
    return 0


def _largest_real_direction(period_map, orbit, epsilon: float = 1e-6) -> tuple[np.ndarray, float]:
    """Eigenvector of the largest real multiplier by Rayleigh--Ritz on the orbit's Newton subspace, scaled so that
    its largest structural entry (h, h_dot, alpha, alpha_dot of the current step) is 1."""
    V, x, T = orbit.subspace, orbit.x, orbit.period
    base = period_map(x, T)
    W = np.column_stack([(period_map(x + epsilon * V[:, k], T) - base) / epsilon for k in range(V.shape[1])])
    values, Y = np.linalg.eig(V.T @ W)
    real = np.flatnonzero(np.abs(values.imag) <= 1e-9 * np.maximum(1.0, np.abs(values)))
    k = int(real[np.argmax(values.real[real])])
    v = (V @ Y[:, k]).real
    return v / v[:4][int(np.argmax(np.abs(v[:4])))], float(values[k].real)


def _march(period_map, x: np.ndarray, period: float, t_end: float) -> tuple[np.ndarray, np.ndarray]:
    """Time (s) and [h, h_dot, alpha, alpha_dot] every step, from the scaled state ``x``, for ``t_end`` s."""
    dynamics = period_map.dynamics(period)
    state = period_map.state_at(x, period)
    samples = [state.structural]
    for _ in range(int(round(t_end / dynamics.dt))):
        state, _ = dynamics.step(state)
        samples.append(state.structural)
    return np.arange(len(samples)) * dynamics.dt, np.asarray(samples)


def cmd_uvlm(args: argparse.Namespace) -> int:
    params, U, out = Parameters().updated({"numerics.dt_factor": args.dt_factor}), args.U, Path(args.out)
    source = xr.open_dataset(args.seed or out / f"strip-unstable-{U:g}.nc")
    t0 = time.process_time()
    dynamics = wing_dynamics(params, U, "uvlm")
    lco, lco_period, _ = approach_orbit(dynamics, dynamics.initial_state([0.0, 0.0, 0.3, 0.0]),
                                        section=ALPHA_DOT_INDEX, direction=-1, sample=dynamics.dt,
                                        transient=args.transient, returns=1, max_time=args.transient + 10.0)
    if source.attrs["aero"] == "uvlm":  # a UVLM orbit at another speed: its whole state (same layout)
        seed = lco.with_vector(source["state_vector"].values)
    else:  # the strip orbit's structural Hamming rows in the large LCO's UVLM state
        seed = lco.copy()
        seed.history.y[:, :4] = source["history_y"].values
        seed.history.f[:, :4] = source["history_f"].values
        seed.history.te[:] = 0.0
    T0 = float(source.attrs["period"])
    period_map = wing_period_map(params, U, seed, int(round(T0 / dynamics.dt)), "uvlm")
    summary = {"U": U, "seed": f"{source.attrs['aero']} orbit at {source.attrs['U']:g} m/s", "seed_period": T0,
               "seed_structural": source.attrs["structural_state"],
               "large_lco_period": lco_period}
    try:
        orbit = shoot(period_map, period_map.scaled(seed), T0, section=ALPHA_DOT_INDEX, tol=args.tol,
                      method="newton-picard", subspace=args.subspace, floquet=False, parameter=U, log=log)
    except (ShootingFailure, IntegrationFailure) as exc:  # a Newton step far off the orbit can blow the wake up
        summary.update(converged=False, reason=str(exc), cpu_s=time.process_time() - t0)
        print(json.dumps(json_safe(summary), indent=1))
        return 1
    attach_multipliers(period_map, orbit, 8, method="ritz")
    shot_cpu = time.process_time() - t0
    ds = _orbit_dataset(orbit, period_map, U, "uvlm",
                        f"Newton-Picard from the {source.attrs['aero']} wing's unstable orbit at {source.attrs['U']:g} m/s")
    direction, mu = _largest_real_direction(period_map, orbit)
    sides = {}
    for sign, name in ((1.0, "plus"), (-1.0, "minus")):
        t, y = _march(period_map, orbit.x + sign * args.push * direction, orbit.period, args.t_end)
        last = t >= t[-1] - 5.0
        alpha = y[last, 2]
        sides[name] = {"alpha_amplitude": float(0.5 * (alpha.max() - alpha.min())), "alpha_mean": float(alpha.mean()),
                       "h_mean": float(y[last, 0].mean())}
        ds[f"alpha_{name}"] = ("time", y[:, 2], {"units": "rad", "long_name": f"pitch after a push of "
                                                 f"{sign * args.push:+g} along the unstable eigenvector"})
    ds = ds.assign_coords(time=("time", t, {"units": "s", "long_name": "time after the push"}))
    ds.attrs.update(push=args.push, push_multiplier=mu, **{f"{k}_{q}": v for k, d in sides.items() for q, v in d.items()})
    write_dataset(ds, out / f"uvlm-unstable-{U:g}.nc")
    summary.update(converged=True, period=orbit.period, residual=orbit.residual, iterations=orbit.iterations,
                   period_maps=orbit.evaluations, shot_cpu_s=shot_cpu, cpu_s=time.process_time() - t0,
                   multipliers=[[round(m.real, 5), round(m.imag, 5)] for m in np.asarray(orbit.multipliers)[:6]],
                   push_multiplier=mu, sides=sides,
                   **{k: ds.attrs[k] for k in ds.attrs if k.startswith(("alpha_m", "h_m"))})
    print(json.dumps(json_safe(summary), indent=1))
    return 0


def _template(params, U: float, transient: float, vector: np.ndarray):
    """A UVLM state in the layout of an orbit file's ``state_vector`` (the wake at its cap): the large LCO
    marched ``transient`` s from alpha0 = 0.3 rad at ``U``, its vector replaced by ``vector``."""
    dynamics = wing_dynamics(params, U, "uvlm")
    state = dynamics.advance(dynamics.initial_state([0.0, 0.0, 0.3, 0.0]), round(transient / dynamics.dt) * dynamics.dt)
    return state.with_vector(vector)


def cmd_branch(args: argparse.Namespace) -> int:
    params = Parameters()
    with xr.open_dataset(args.orbit) as source:
        U, T, steps = float(source.attrs["U"]), float(source.attrs["period"]), int(source.attrs["steps_per_period"])
        vector = source["state_vector"].values.copy()
    t0 = time.process_time()
    state = _template(params, U, args.transient, vector)
    first_map = wing_period_map(params, U, state, steps, "uvlm")
    problem = wing_orbit_problem(params, state, steps, "uvlm", scales=first_map.scales)
    if args.symmetric:  # the orbit as a fixed point of the mirror after half a period (steps // 2 of them)
        problem = symmetric_problem(wing_orbit_problem(params, state, steps // 2, "uvlm", scales=first_map.scales),
                                    mirror_signs(state)[active_mask(state)])
        T = 0.5 * T
    branch = continue_orbits(problem, first_map.scaled(state), T, U, p_min=min(U, args.to), p_max=max(U, args.to),
                             direction=1 if args.to > U else -1, tol=args.tol, step=args.step, max_step=args.max_step,
                             min_step=args.min_step, max_points=args.max_points, locate_tol=1e-3,
                             method="newton-picard", subspace=args.subspace, log=log)
    cost = time.process_time() - t0
    ds = branch.dataset()
    ds.attrs.update(aero_model="uvlm", start=f"{args.orbit} ({U:g} m/s)", cpu_s=cost,
                    command="python docs/studies/uvlm_large_lco.py branch")
    write_dataset(ds, f"{args.out}.nc")
    last = branch.points[-1]
    orbit, last_map = last.orbit, problem.period_map_at(last.parameter, 1)
    if args.symmetric:  # the last orbit as a whole one, so that a resumed branch halves it again
        orbit = dataclasses.replace(orbit, period=2.0 * orbit.period, multipliers=orbit.multipliers ** 2)
        last_map = wing_period_map(params, last.parameter, state, 2 * (steps // 2), "uvlm", scales=first_map.scales)
    write_dataset(_orbit_dataset(orbit, last_map, last.parameter, "uvlm", f"last point of {args.out}.nc"),
                  f"{args.out}-last.nc")
    whole = 2 if args.symmetric else 1  # a symmetric branch's points hold half periods and lambda = sqrt(mu)
    summary = {"start": U, "points": len(branch.points), "status": branch.status, "reason": branch.reason,
               "period_maps": branch.evaluations, "cpu_s": cost,
               "special_points": [{"kind": sp.kind, "U": sp.parameter, "period": sp.period, "located": sp.located}
                                  for sp in branch.special_points],
               "rows": [{"U": round(pt.parameter, 5), "T": round(whole * pt.period, 6),
                         "alpha": round(pt.amplitude.get("alpha", float("nan")), 4),
                         "h": round(pt.amplitude.get("h", float("nan")), 4), "unstable": pt.unstable,
                         "mu": np.round(np.abs(pt.nontrivial[:3]) ** whole, 3).tolist(), "it": pt.orbit.iterations,
                         # on H, the signed lambda: > 0 along a symmetric direction, < 0 an antisymmetric one
                         **({"lambda": [[round(v.real, 4), round(v.imag, 4)] for v in pt.nontrivial[:3]]}
                            if args.symmetric else {})}
                        for pt in branch.points]}
    print(json.dumps(json_safe(summary), indent=1))
    return 0


def cmd_lco(args: argparse.Namespace) -> int:
    """The LCO marched onto from ``alpha0`` at ``U``, shot on its own stepped period map: an orbit
    file ``OUT/uvlm-lco-U.nc`` that ``branch`` starts from (the small LCO about the static branch)."""
    t0 = time.process_time()
    orbit, period_map = wing_orbit(Parameters(), args.U, aero="uvlm", initial_state=(0.0, 0.0, args.alpha0, 0.0),
                                   transient=args.transient, returns=1, tol=args.tol, method="newton-picard",
                                   multipliers="ritz", log=log)
    target = Path(args.out) / f"uvlm-lco-{args.U:g}.nc"
    how = f"marched {args.transient:g} s from alpha0 = {args.alpha0:g} rad, then shot"
    write_dataset(_orbit_dataset(orbit, period_map, args.U, "uvlm", how), target)
    log(f"wrote {target}: T = {orbit.period:.8g} s, |mu| {np.round(np.abs(orbit.nontrivial()[:3]), 4).tolist()}, "
        f"{time.process_time() - t0:.0f} CPU s")
    return 0


def cmd_join(args: argparse.Namespace) -> int:
    chunks = [xr.load_dataset(path) for path in args.branches]
    parts = [chunks[0]] + [chunk.isel(point=slice(1, None)) for chunk in chunks[1:]]
    width = max(part.sizes["multiplier"] for part in parts)
    parts = [part.drop_dims("special").pad(multiplier=(0, width - part.sizes["multiplier"])) for part in parts]
    joined = xr.concat(parts, dim="point", data_vars="minimal", coords="minimal", compat="override")
    # each chunk's special points, their point index counted along the joined branch
    specials, offset = [], 0
    for chunk in chunks:
        names = [name for name in chunk.data_vars if name.startswith("special_")]
        special = chunk[names].copy()
        special["special_after_point"] = special["special_after_point"] + offset
        if chunk.sizes["special"]:  # an empty one has no kinds to concatenate (its dtype is not a string's)
            specials.append(special)
        offset += chunk.sizes["point"] - 1
    joined = joined.merge(xr.concat(specials, dim="special", data_vars="all") if specials
                          else chunks[0][[name for name in chunks[0].data_vars if name.startswith("special_")]])
    last = chunks[-1].attrs
    joined.attrs.update(status=last["status"], status_reason=last["status_reason"], last_point=joined.sizes["point"] - 1,
                        last_U=last["last_U"], last_period=last["last_period"],
                        period_map_evaluations=sum(int(c.attrs["period_map_evaluations"]) for c in chunks),
                        cpu_s=sum(float(c.attrs["cpu_s"]) for c in chunks), chunks=len(chunks),
                        label=args.label)
    write_dataset(joined, args.out)
    log(f"wrote {args.out}: {joined.sizes['point']} points, U {float(joined.U[0]):.4f} -> {float(joined.U[-1]):.4f} m/s")
    return 0


def cmd_ramp(args: argparse.Namespace) -> int:
    """The large LCO marched at ``--from`` (from alpha0 = 0.3 rad), then its state marched at each of ``--speeds``
    with the same time step (``numerics.dt_factor`` scaled by U / U0): above the fold it stays, below it decays."""
    params = Parameters()
    t0 = time.process_time()
    start = wing_dynamics(params, args.start, "uvlm")
    state = start.advance(start.initial_state([0.0, 0.0, 0.3, 0.0]), round(args.transient / start.dt) * start.dt)
    result = {"from": args.start, "transient": args.transient, "runs": []}
    for U in args.speeds:
        factor = params.numerics.dt_factor * U / args.start
        dynamics = wing_dynamics(params.updated({"numerics.dt_factor": factor}), U, "uvlm")
        current = state.copy()
        current.history.dt = dynamics.dt
        alpha = [current.structural[2]]
        for _ in range(int(round(args.t_end / dynamics.dt))):
            current, _ = dynamics.step(current)
            alpha.append(current.structural[2])
        alpha = np.asarray(alpha)
        per_window = int(round(5.0 / dynamics.dt))
        windows = [float(0.5 * np.ptp(alpha[i:i + per_window])) for i in range(0, alpha.size - per_window + 1, per_window)]
        result["runs"].append({"U": U, "dt_factor": factor, "alpha_amplitude_by_5s": np.round(windows, 4).tolist()})
        log(f"U = {U:g} m/s: {np.round(windows, 4).tolist()}")
    result["cpu_s"] = time.process_time() - t0
    print(json.dumps(json_safe(result), indent=1))
    return 0


def cmd_orbits(args: argparse.Namespace) -> int:
    """The shot orbits ``uvlm-unstable-U.nc`` as one dataset in the layout of a ``continue``
    branch (U, period, pitch amplitude and mean, multipliers), for ``figure bifurcation_diagram
    --continued``: points, not a continued curve."""
    files = sorted(Path(args.out).glob("uvlm-unstable-*.nc"), key=lambda f: float(f.stem.split("-")[-1]))
    rows = []
    for path in files:
        with xr.open_dataset(path) as ds:
            mu = ds["multiplier_real"].values + 1j * ds["multiplier_imag"].values
            rows.append((float(ds.attrs["U"]), float(ds.attrs["period"]),
                         0.5 * (float(ds.attrs["alpha_max_rad"]) - float(ds.attrs["alpha_min_rad"])),
                         float(ds.attrs["alpha_mean_rad"]), np.abs(mu)))
    if not rows:
        raise SystemExit(f"no uvlm-unstable-U.nc in {args.out}")
    width = max(r[4].size for r in rows)
    modulus = np.full((len(rows), width), np.nan)
    for i, r in enumerate(rows):
        modulus[i, :r[4].size] = r[4]
    out = xr.Dataset(
        {"period": ("point", [r[1] for r in rows], {"units": "s", "long_name": "orbit period"}),
         "alpha_amplitude": ("point", [r[2] for r in rows], {"units": "rad", "long_name": "half the pitch range"}),
         "alpha_mean": ("point", [r[3] for r in rows], {"units": "rad", "long_name": "mean pitch"}),
         "multiplier_modulus": (("point", "multiplier"), modulus, {"units": "1", "long_name": "|Floquet multiplier|"})},
        coords={"U": ("point", [r[0] for r in rows], {"units": "m s-1", "long_name": "free-stream speed"})},
        attrs={"Conventions": "CF-1.10", "parameter": "U", "aero_model": "uvlm",
               "label": "unstable orbits shot from the strip model's",
               "title": "The UVLM's unstable large-LCO partner, shot speed by speed (docs/studies/uvlm_large_lco.py)"})
    target = Path(args.out) / "uvlm-unstable-orbits.nc"
    write_dataset(out, target)
    log(f"wrote {target}: {len(rows)} orbits at {[r[0] for r in rows]} m/s")
    return 0


def main() -> int:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    sub = parser.add_subparsers(dest="command", required=True)
    p = sub.add_parser("strip", help="the strip wing's branch and its unstable orbits at --speeds")
    p.add_argument("--speeds", type=float, nargs="+", default=[24.0, 28.0, 32.0], help="m/s")
    p.add_argument("--max-step", type=float, default=1.0, help="largest scaled arclength step (default 1)")
    p.add_argument("--max-points", type=int, default=250, help="most branch points (default 250)")
    p.add_argument("--tol", type=float, default=1e-6,
                   help="the branch's corrector tolerance (scaled residual; default 1e-6: the branch only "
                        "carries the orbit to the speeds, where it is shot to 1e-9)")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_strip)
    p = sub.add_parser("uvlm", help="the UVLM's unstable orbit at --U from the strip one, pushed both ways")
    p.add_argument("--U", type=float, required=True, help="m/s")
    p.add_argument("--transient", type=float, default=6.0, help="s marched onto the large LCO for the seed's wake")
    p.add_argument("--seed", default=None, help="the orbit dataset to start from (default OUT/strip-unstable-U.nc; "
                   "a uvlm-unstable-U0.nc: the UVLM orbit at another speed, state and period)")
    p.add_argument("--tol", type=float, default=1e-8, help="shooting tolerance, scaled residual")
    p.add_argument("--subspace", type=int, default=NEWTON_SUBSPACE["uvlm"],
                   help=f"Newton-Picard subspace (default the UVLM's, {NEWTON_SUBSPACE['uvlm']})")
    p.add_argument("--dt-factor", type=float, default=Parameters().numerics.dt_factor,
                   help="the time step's factor, dt = dt_factor c / (n_chord U) (default the model's)")
    p.add_argument("--push", type=float, default=0.5, help="scaled push along the unstable eigenvector")
    p.add_argument("--t-end", type=float, default=25.0, help="s marched after each push")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_uvlm)
    p = sub.add_parser("branch", help="pseudo-arclength continuation in U of a shot UVLM orbit towards --to")
    p.add_argument("--orbit", required=True, help="uvlm-unstable-U.nc, or an earlier branch's OUT-last.nc")
    p.add_argument("--to", type=float, required=True, help="m/s: the branch stops where U leaves [U, --to]")
    p.add_argument("--transient", type=float, default=6.0, help="s marched for the state's layout (default 6)")
    p.add_argument("--tol", type=float, default=1e-8, help="corrector tolerance, scaled residual (default 1e-8)")
    p.add_argument("--step", type=float, default=0.5, help="first scaled arclength step (default 0.5)")
    p.add_argument("--max-step", type=float, default=3.0, help="largest step (default 3)")
    p.add_argument("--min-step", type=float, default=0.005, help="smallest step (default 0.005)")
    p.add_argument("--max-points", type=int, default=20, help="most points (default 20)")
    p.add_argument("--subspace", type=int, default=NEWTON_SUBSPACE["uvlm"],
                   help=f"Newton-Picard subspace (default {NEWTON_SUBSPACE['uvlm']})")
    p.add_argument("--symmetric", action="store_true",
                   help="continue on the mirror after half a period (solver.symmetry.mirror_signs); the datasets "
                        "hold whole orbits")
    p.add_argument("--out", required=True, help="OUT: OUT.nc (the branch) and OUT-last.nc (its last orbit)")
    p.set_defaults(func=cmd_branch)
    p = sub.add_parser("lco", help="the LCO marched onto from --alpha0 at --U, shot: an orbit file for branch")
    p.add_argument("--U", type=float, required=True, help="m/s")
    p.add_argument("--alpha0", type=float, default=0.01, help="rad, the initial pitch (default 0.01)")
    p.add_argument("--transient", type=float, default=15.0, help="s marched before shooting (default 15)")
    p.add_argument("--tol", type=float, default=1e-8, help="shooting tolerance, scaled residual")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_lco)
    p = sub.add_parser("join", help="chunks of branch, each resumed from the last, as one branch dataset")
    p.add_argument("--branches", nargs="+", required=True, help="the chunks' OUT.nc, in order")
    p.add_argument("--label", default="unstable partner, continued",
                   help="the branch's name in the diagram's legend (default 'unstable partner, continued')")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_join)
    p = sub.add_parser("ramp", help="the large LCO's state from --from marched at each of --speeds")
    p.add_argument("--from", dest="start", type=float, default=9.3, help="m/s (default 9.3)")
    p.add_argument("--transient", type=float, default=15.0, help="s marched at --from (default 15)")
    p.add_argument("--speeds", type=float, nargs="+", required=True, help="m/s")
    p.add_argument("--t-end", type=float, default=40.0, help="s marched at each speed (default 40)")
    p.set_defaults(func=cmd_ramp)
    p = sub.add_parser("orbits", help="the shot uvlm-unstable-U.nc of --out as one branch-layout dataset")
    p.add_argument("--out", required=True)
    p.set_defaults(func=cmd_orbits)
    args = parser.parse_args()
    return args.func(args)


if __name__ == "__main__":
    sys.exit(main())
