"""First look at the coupled wing (issue 3 §5): the response at the paper's speeds.

For U = 15, 19.5, 21, 22, 24, 25, 26, 27 and 32 m/s and both signs of the initial
pitch (alpha0 = +-0.01 rad), a 20 s UVLM run with the default config, analysed by
``analysis.analyse_run``. Writes the runs to results/runs/first-look/ (resumable: a
finished run is not redone) and the table to docs/studies/first-look.md.

Run: python docs/studies/first_look.py [--t-end 20] [--jobs 2]
"""

from __future__ import annotations

import argparse
import json
import subprocess
import sys
from concurrent.futures import ThreadPoolExecutor
from pathlib import Path

import xarray as xr

from analysis import analyse_run

ROOT = Path(__file__).resolve().parents[2]
RUNS = ROOT / "results" / "runs" / "first-look"
SPEEDS = (15.0, 19.5, 21.0, 22.0, 24.0, 25.0, 26.0, 27.0, 32.0)
PAPER = {
    15.0: "decays to zero (R1)", 19.5: "static, small (R1-R2)", 21.0: "static branch (R2)",
    22.0: "LCO about alpha_s = 0.057 rad, h_s = 0.0058 m (R3)", 24.0: "period-1 LCO, 2.2 Hz (R5)",
    25.0: "period-2 (R6)", 26.0: "period-4 (R6)", 27.0: "chaotic (R7)",
    32.0: "static, alpha_s = 0.157 rad, h_s = 0.032 m (R8)",
}


def run_file(U: float, sign: int, t_end: float) -> Path:
    return RUNS / f"U{U:g}_alpha0{'+' if sign > 0 else '-'}_T{t_end:g}.nc"


def run(U: float, sign: int, t_end: float) -> Path:
    path = run_file(U, sign, t_end)
    if not path.exists():
        subprocess.run([sys.executable, "-m", "solver", "simulate", "--config", str(ROOT / "config" / "config.yaml"),
                        "--set", f"U={U}", "--set", f"initial_state.alpha={0.01 * sign}", "--t-end", str(t_end),
                        "--out", str(path), "--quiet"], check=False)
    return path


def row(path: Path) -> dict:
    ds = xr.open_dataset(path)
    result = analyse_run(ds)
    amp = result.amplitudes or {}
    return {"U": float(ds.U), "alpha0": float(ds.attrs.get("initial_state.alpha", float("nan"))),
            "status": ds.attrs["status"], "regime": result.classification.regime,
            "mean_alpha": result.mean_alpha, "mean_h": result.mean_h,
            "alpha_max": amp.get("alpha_max"), "alpha_min": amp.get("alpha_min"),
            "h_max": amp.get("h_max"), "h_min": amp.get("h_min"), "frequency": result.frequency,
            "wall_s": ds.attrs.get("wall_time", None)}


def fmt(v, digits=4):
    if v is None:
        return "-"
    try:
        return f"{v:.{digits}g}"
    except (TypeError, ValueError):
        return str(v)


def main() -> None:
    parser = argparse.ArgumentParser(description=__doc__.splitlines()[0])
    parser.add_argument("--t-end", type=float, default=20.0)
    parser.add_argument("--jobs", type=int, default=2)
    args = parser.parse_args()
    RUNS.mkdir(parents=True, exist_ok=True)
    cases = [(U, s) for U in SPEEDS for s in (1, -1)]
    with ThreadPoolExecutor(args.jobs) as pool:
        paths = list(pool.map(lambda c: run(c[0], c[1], args.t_end), cases))
    rows = [row(p) for p in paths if p.exists()]
    (Path(__file__).parent / "first_look.json").write_text(json.dumps(rows, indent=1, default=str))
    lines = ["| U (m/s) | alpha0 (rad) | regime | mean alpha (rad) | alpha min / max (rad) | mean h (m) | "
             "h min / max (m) | f (Hz) | paper |", "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(f"| {r['U']:g} | {r['alpha0']:+g} | {r['regime']} | {fmt(r['mean_alpha'])} | "
                     f"{fmt(r['alpha_min'])} / {fmt(r['alpha_max'])} | {fmt(r['mean_h'])} | "
                     f"{fmt(r['h_min'])} / {fmt(r['h_max'])} | {fmt(r['frequency'], 3)} | {PAPER[r['U']]} |")
    (Path(__file__).parent / "first_look_table.md").write_text("\n".join(lines) + "\n")
    print("\n".join(lines))




def plot(t_end: float = 20.0) -> None:
    """docs/figures/first_look.png: alpha(t) and h(t) at every speed (alpha0 = +0.01 rad)."""
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(len(SPEEDS), 2, figsize=(10, 1.6 * len(SPEEDS)), sharex=True)
    for row, U in enumerate(SPEEDS):
        path = run_file(U, 1, t_end)
        if not path.exists():
            continue
        ds = xr.open_dataset(path)
        axes[row, 0].plot(ds.time, ds.alpha, lw=0.6)
        axes[row, 1].plot(ds.time, ds.h, lw=0.6, color="k")
        axes[row, 0].set_ylabel(f"{U:g} m/s\nalpha (rad)")
        axes[row, 1].set_ylabel("h (m, down)")
    for ax in axes[-1]:
        ax.set_xlabel("t (s)")
    fig.suptitle("First look: UVLM wing, alpha0 = +0.01 rad (cf. the paper's Fig. 6)")
    fig.tight_layout()
    fig.savefig(ROOT / "docs" / "figures" / "first_look.png", dpi=100)


if __name__ == "__main__":
    main()
    plot()
