"""Far-wake policy convergence study (writes docs/figures/wake_convergence.png and a table).

The motion is this project's: an LCO-like pitch-plunge of the default wing
(c = 0.27 m, b = 1.3 m full span, 4 x 12 panels, symmetric) at U = 24 m/s and
f = 2.2 Hz (reduced frequency k = pi f c / U = 0.078), pivot at 0.35 c:

    alpha(t) = 0.05 + 0.10 sin(2 pi f t)   rad
    h(t)     = 0.01 + 0.01 sin(2 pi f t - 1)  m

Each policy (free rows, max rows, core radius, time step) is compared with an
untruncated free wake over the last two cycles of a 2.5 s run: the error is
max |C - C_ref| / max |C_ref| for CL and CM.

Run: python docs/studies/wake_convergence.py [--quick]
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from solver.uvlm import RectangularWing, prescribed

HERE = Path(__file__).resolve().parent
OUT = HERE.parent / "figures"
CACHE = HERE / "cache"

C, SPAN, U, F = 0.27, 1.3, 24.0, 2.2
OMEGA = 2 * np.pi * F


def motion(t: float):
    return (0.01 + 0.01 * np.sin(OMEGA * t - 1.0), 0.01 * OMEGA * np.cos(OMEGA * t - 1.0),
            0.05 + 0.10 * np.sin(OMEGA * t), 0.10 * OMEGA * np.cos(OMEGA * t))


def run(free_rows, max_rows, dt_factor=1.0, core_radius=None, t_end=2.5, n_chord=4, n_span=12):
    key = f"fr{free_rows}_mr{max_rows}_dt{dt_factor}_rc{core_radius}_T{t_end}_{n_chord}x{n_span}"
    path = CACHE / f"{key}.npz"
    if path.exists():
        d = np.load(path)
        return {k: d[k] for k in d.files}
    wing = RectangularWing(C, SPAN, n_chord, n_span)
    dt = dt_factor * C / (n_chord * U)
    start = time.perf_counter()
    # The exact far field (every row induces), as the study was measured; the lumped far
    # field (wake.lump_ratio) is measured in benchmarks/far_wake.py.
    ds = prescribed(wing, motion, U, dt, t_end, pivot=0.35 * C, free_rows=free_rows, max_rows=max_rows,
                    lump_ratio=0.0, core_radius=core_radius)
    wall = time.perf_counter() - start
    res = {"time": ds.time.values, "CL": ds.CL.values, "CM": ds.CM.values, "wall": np.array(wall)}
    CACHE.mkdir(exist_ok=True)
    np.savez(path, **res)
    return res


def error(res, ref, name, t_from):
    t = ref["time"]
    sel = t >= t_from
    other = np.interp(t[sel], res["time"], res[name])
    return float(np.max(np.abs(other - ref[name][sel])) / np.max(np.abs(ref[name][sel])))


def default_lattice_check(t_end: float = 2.5) -> list[dict]:
    """The chosen policy on the default 4 x 14 lattice at the default dt_factor 0.5 (a row
    is then c/8): 160 rows kept against 320 and 640 (the untruncated reference of the main
    study showed 320 rows at c/4 within 0.008 % of it, so 640 rows at c/8 stands in for it)."""
    ref = run(10, 640, dt_factor=0.5, t_end=t_end, n_span=14)
    t_from = t_end - 2 / F
    rows = []
    for mr in (80, 160, 320):
        res = run(10, mr, dt_factor=0.5, t_end=t_end, n_span=14)
        rows.append({"free_rows": 10, "max_rows": mr, "dt_factor": 0.5, "lattice": "4x14", "reference_max_rows": 640,
                     "err_CL": error(res, ref, "CL", t_from), "err_CM": error(res, ref, "CM", t_from)})
        print(rows[-1], flush=True)
    return rows


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__)
    parser.add_argument("--t-end", type=float, default=2.5)
    parser.add_argument("--default-check-only", action="store_true")
    args = parser.parse_args()
    if args.default_check_only:
        data = json.loads((HERE / "wake_convergence.json").read_text())
        data["default_lattice_check"] = default_lattice_check(args.t_end)
        (HERE / "wake_convergence.json").write_text(json.dumps(data, indent=1))
        return
    t_end = args.t_end
    t_from = t_end - 2 / F
    ref = run(None, None, t_end=t_end)
    rows = []
    cases = [(fr, mr) for fr in (10, 20, 40, 80) for mr in (80, 160, 320, None) if mr is None or mr > fr]
    cases += [(0, 80), (2, 40), (5, 20), (5, 40), (5, 80), (10, 20), (10, 40), (20, 40)]
    for fr, mr in cases:
        res = run(fr, mr, t_end=t_end)
        rows.append({"free_rows": fr, "max_rows": mr, "err_CL": error(res, ref, "CL", t_from),
                     "err_CM": error(res, ref, "CM", t_from), "wall_s": float(res["wall"])})
        print(rows[-1], flush=True)
    print("reference wall", float(ref["wall"]))
    (HERE / "wake_convergence.json").write_text(json.dumps({"reference_wall_s": float(ref["wall"]), "rows": rows,
                                                           "default_lattice_check": default_lattice_check(t_end)},
                                                          indent=1))




def plot() -> None:
    """docs/figures/wake_convergence.png from wake_convergence.json."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    data = json.loads((HERE / "wake_convergence.json").read_text())
    fig, ax = plt.subplots(figsize=(6, 4))
    for fr in sorted({r["free_rows"] for r in data["rows"]}):
        rows = sorted((r for r in data["rows"] if r["free_rows"] == fr and r["max_rows"] is not None),
                      key=lambda r: r["max_rows"])
        if rows:
            ax.loglog([r["max_rows"] for r in rows], [100 * r["err_CL"] for r in rows], "o-", label=f"{fr} free rows")
    ax.axhline(0.5, color="k", ls="--", label="0.5 % requirement")
    ax.set_xlabel("rows kept (max_rows); one row = U dt = c/4")
    ax.set_ylabel("max |CL - CL_ref| / max |CL_ref|  (%)")
    ax.set_title("Far-wake policy vs untruncated free wake, U = 24 m/s, f = 2.2 Hz")
    ax.legend()
    fig.tight_layout()
    OUT.mkdir(exist_ok=True)
    fig.savefig(OUT / "wake_convergence.png", dpi=120)


if __name__ == "__main__":
    main()
    plot()
