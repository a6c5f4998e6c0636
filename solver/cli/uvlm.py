"""``python -m solver polar`` and ``python -m solver prescribed``: the UVLM on its own."""

from __future__ import annotations

import argparse
import math
import sys
import time

import numpy as np

from ..io import provenance, write_dataset
from ..parameters import WakeSettings
from ..uvlm import RectangularWing, prescribed, steady
from .main import output_path


def _angles_deg(text: str) -> np.ndarray:
    """``start:stop:step`` (inclusive stop) or a comma list, in degrees."""
    try:
        if ":" in text:
            start, stop, step = (float(v) for v in text.split(":"))
            if step <= 0:
                raise ValueError
            angles = np.arange(start, stop + 0.5 * step, step)
        else:
            angles = np.array([float(v) for v in text.split(",")])
    except ValueError:
        raise argparse.ArgumentTypeError(
            f"--alpha must be START:STOP:STEP (STEP > 0) or a comma list of degrees, got {text!r}") from None
    if not (np.all(np.isfinite(angles)) and np.all(np.abs(angles) < 90.0)):
        raise argparse.ArgumentTypeError(f"--alpha must lie in (-90, 90) degrees, got {text!r}")
    return angles


def _optional_int(text: str) -> int | None:
    return None if text.lower() in ("none", "inf") else int(text)


def _wing_options(parser: argparse.ArgumentParser, n_chord: int, n_span: int) -> None:
    g = parser.add_argument_group("wing")
    g.add_argument("--aspect-ratio", type=float, required=True, help="span / chord (full span), > 0")
    g.add_argument("--chord", type=float, default=1.0, help="chord c in m (default 1)")
    g.add_argument("--n-chord", type=int, default=n_chord, help=f"chordwise panels (default {n_chord})")
    g.add_argument("--n-span", type=int, default=n_span, help=f"panels across the whole span (default {n_span})")
    g.add_argument("--camber", default="flat", help="flat, NACAmpxx or NACA2p0xx mean line (default flat)")
    g.add_argument("--spacing", choices=("uniform", "cosine"), default="uniform", help="panel spacing (default uniform)")
    g.add_argument("--full-span", action="store_true",
                   help="model the whole span instead of a half with its mirror image (needed for odd --n-span)")
    g.add_argument("--U", type=float, default=1.0, help="free-stream speed in m/s (default 1)")
    g.add_argument("--rho", type=float, default=1.225, help="air density in kg/m^3 (default 1.225)")
    g.add_argument("--out", required=True, type=output_path, help="netCDF file to write (atomically)")


def _wing(args) -> RectangularWing:
    if not (math.isfinite(args.aspect_ratio) and args.aspect_ratio > 0):
        raise ValueError(f"--aspect-ratio must be a finite number > 0, got {args.aspect_ratio}")
    return RectangularWing(args.chord, args.aspect_ratio * args.chord, args.n_chord, args.n_span,
                           camber=args.camber, spacing=args.spacing, symmetric=not args.full_span)


def _polar(args) -> int:
    wing = _wing(args)
    ds = steady(wing, np.radians(args.alpha), U=args.U, rho=args.rho,
                x_ref=None if args.x_ref is None else args.x_ref * wing.chord)
    ds = ds.assign_coords(alpha_deg=("alpha", np.degrees(ds.alpha.values)))
    ds["alpha_deg"].attrs.update(units="degree", long_name="angle of attack")
    ds.attrs.update(provenance(vars_of(args)))
    write_dataset(ds, args.out)
    return 0


def _prescribed(args) -> int:
    wing = _wing(args)
    k = args.reduced_frequency
    if not (math.isfinite(k) and k >= 0):
        raise ValueError(f"--reduced-frequency must be a finite number >= 0, got {k}")
    omega = 2.0 * k * args.U / wing.chord
    h0, a0, a1 = args.plunge_amplitude, math.radians(args.alpha), math.radians(args.pitch_amplitude)

    def motion(t: float):
        s, c = math.sin(omega * t), math.cos(omega * t)
        # Pitch leads plunge by --phase degrees.
        phase = math.radians(args.phase)
        return (h0 * s, h0 * omega * c, a0 + a1 * math.sin(omega * t + phase), a1 * omega * math.cos(omega * t + phase))

    dt = args.dt if args.dt is not None else wing.chord / (wing.n_chord * args.U)
    if args.t_end is not None:
        t_end = args.t_end
    elif omega > 0:
        t_end = args.periods * 2 * math.pi / omega
    else:
        t_end = 20 * wing.chord / args.U
    started = time.monotonic()
    last = [started]

    def progress(step: int, total: int) -> None:
        now = time.monotonic()
        if not args.quiet and (now - last[0] > 1.0 or step == total):
            last[0] = now
            eta = (now - started) / step * (total - step)
            print(f"step {step}/{total} ({100 * step / total:.0f} %), ETA {eta:.0f} s", file=sys.stderr)

    ds = prescribed(wing, motion, args.U, dt, t_end, rho=args.rho,
                    pivot=None if args.pivot is None else args.pivot * wing.chord,
                    free_rows=args.free_rows, max_rows=args.max_rows, core_radius=args.core_radius,
                    progress=progress)
    ds.attrs.update(provenance(vars_of(args)))
    ds.attrs.update(omega=omega, reduced_frequency=k)
    write_dataset(ds, args.out)
    return 0


def vars_of(args) -> dict:
    return {k: v for k, v in vars(args).items() if k not in ("func", "command") and not callable(v)}


def register(subparsers) -> None:
    p = subparsers.add_parser("polar", help="steady CL, CDi, CM against alpha",
                              description="Steady UVLM polar of a thin rectangular wing (straight wake).")
    _wing_options(p, 8, 32)
    p.add_argument("--alpha", type=_angles_deg, default=_angles_deg("0:8:1"),
                   help="angles of attack in degrees: START:STOP:STEP (inclusive) or a comma list (default 0:8:1)")
    p.add_argument("--x-ref", type=float, default=None,
                   help="moment reference as a fraction of the chord from the leading edge (default 0.25)")
    p.set_defaults(func=_polar)

    p = subparsers.add_parser("prescribed", help="UVLM with prescribed pitch/plunge motion",
                              description="Impulsively started UVLM run with h(t) = H sin(w t) (m, positive down) "
                                          "and alpha(t) = A0 + A1 sin(w t + phase), w = 2 k U / c.")
    _wing_options(p, 4, 12)
    p.add_argument("--alpha", type=float, default=0.0, help="mean pitch A0 in degrees (default 0)")
    p.add_argument("--pitch-amplitude", type=float, default=0.0, help="pitch amplitude A1 in degrees (default 0)")
    p.add_argument("--plunge-amplitude", type=float, default=0.0, help="plunge amplitude H in m (default 0)")
    p.add_argument("--phase", type=float, default=0.0, help="phase of pitch ahead of plunge in degrees (default 0)")
    p.add_argument("--reduced-frequency", type=float, default=0.0, help="k = w c / (2 U), >= 0 (default 0)")
    p.add_argument("--pivot", type=float, default=None,
                   help="pitch axis and moment reference, fraction of the chord from the leading edge (default 0.25)")
    p.add_argument("--dt", type=float, default=None, help="time step in s (default c / (n_chord U))")
    p.add_argument("--t-end", type=float, default=None, help="end time in s (default --periods periods)")
    p.add_argument("--periods", type=float, default=3.0, help="periods to run when --t-end is not given (default 3)")
    p.add_argument("--free-rows", type=_optional_int, default=WakeSettings.free_rows,
                   help=f"wake rows that roll up freely, or none for all (default {WakeSettings.free_rows})")
    p.add_argument("--max-rows", type=_optional_int, default=WakeSettings.max_rows,
                   help=f"wake rows kept before truncation, or none (default {WakeSettings.max_rows})")
    p.add_argument("--core-radius", type=float, default=None,
                   help="Vatistas n=2 vortex core radius in m (default 5 %% of the smallest panel side)")
    p.add_argument("--quiet", action="store_true", help="no progress on stderr")
    p.set_defaults(func=_prescribed)
